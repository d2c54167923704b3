// The structural validator of a plan artefact (proto/plan.proto): every arc with the C-edges its
// cell has (3 for a prism, 2 for an item or a flat arc, 1 along a C-edge), a flat arc two
// different contacts, patches over existing arcs; against the contact model of its task, every
// contact its C-edges and flat arcs name exists. See io/validate.h.
#include <string>

#include "common/error.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckCount;
using internal::CheckIndex;
using internal::Violation;

namespace {

int ExpectedCEdges(const fmp::v1::PlanArc& arc) {
  if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return 1;
  return arc.space() == fmp::v1::PlanArc::SPACE_FREE ? 3 : 2;
}

void ValidateArc(const fmp::v1::Plan& plan, int a, const std::string& path) {
  const fmp::v1::PlanArc& arc = plan.arcs(a);
  const std::string where = "arc " + std::to_string(a);
  if (arc.space() == fmp::v1::PlanArc::SPACE_UNSPECIFIED) Violation(path, where, "space is unspecified");
  if (arc.kind() == fmp::v1::Arc::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
  if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE && arc.space() != fmp::v1::PlanArc::SPACE_CONTACT)
    Violation(path, where, "runs along a C-edge but is not in contact space");
  if (arc.kind() == fmp::v1::Arc::KIND_FLAT) {
    if (arc.space() != fmp::v1::PlanArc::SPACE_CONTACT) Violation(path, where, "is flat but not in contact space");
    CheckCount(path, where, "flat_contacts", arc.flat_contacts_size(), 2);
    if (arc.flat_contacts(0) == arc.flat_contacts(1))
      Violation(path, where, "flat_contacts names contact " + std::to_string(arc.flat_contacts(0)) + " twice");
  } else if (arc.flat_contacts_size() > 0) {
    Violation(path, where, "names flat_contacts but is not a flat arc");
  }
  CheckCount(path, where, "cedges", arc.cedges_size(), ExpectedCEdges(arc));
  for (int k = 0; k < arc.cedges_size(); ++k) {
    const fmp::v1::CEdge& e = arc.cedges(k);
    const std::string edge = where + ": cedges[" + std::to_string(k) + "]";
    if (e.kind() == fmp::v1::CEdge::KIND_UNSPECIFIED) Violation(path, edge, "kind is unspecified");
    if (e.contact_a() < 0 || e.contact_b() < 0) Violation(path, edge, "names a negative contact");
  }
  if (arc.graph_arc() < -1) Violation(path, where, "graph_arc is " + std::to_string(arc.graph_arc()) + ", below -1");
  if (arc.cell() < 0) Violation(path, where, "cell is " + std::to_string(arc.cell()) + ", not a cell index");
  if (!(arc.cost() >= 0)) Violation(path, where, "cost is " + Num(arc.cost()) + ", not >= 0");
}

}  // namespace

void ValidatePlan(const fmp::v1::Plan& plan, const std::string& path) {
  if (plan.flag() == fmp::v1::PLAN_FLAG_UNSPECIFIED) Violation(path, "", "flag is unspecified");
  if (plan.arcs_size() > 0 && !(plan.rho_mm_per_rad() > 0))
    Violation(path, "", "rho_mm_per_rad is " + Num(plan.rho_mm_per_rad()) + ", not > 0");
  if (!(plan.cost() >= 0)) Violation(path, "", "cost is " + Num(plan.cost()) + ", not >= 0");
  for (int a = 0; a < plan.arcs_size(); ++a) ValidateArc(plan, a, path);
  for (int n : plan.cf_nodes())
    if (n < 0) Violation(path, "", "cf_nodes holds " + std::to_string(n) + ", not a node index");
  for (int p = 0; p < plan.patches_size(); ++p) {
    const fmp::v1::Patch& patch = plan.patches(p);
    const std::string where = "patch " + std::to_string(p);
    CheckIndex(path, where, "first_arc", patch.first_arc(), plan.arcs_size(), "arcs");
    CheckIndex(path, where, "last_arc", patch.last_arc(), plan.arcs_size(), "arcs");
    if (patch.last_arc() < patch.first_arc()) Violation(path, where, "last_arc is before first_arc");
  }
  if (plan.initial_cell() < -1) Violation(path, "", "initial_cell is " + std::to_string(plan.initial_cell()));
  if (plan.goal_cell() < -1) Violation(path, "", "goal_cell is " + std::to_string(plan.goal_cell()));
}

void ValidatePlanContacts(const fmp::v1::Plan& plan, const std::string& path, int contacts) {
  for (int a = 0; a < plan.arcs_size(); ++a)
    for (int k = 0; k < plan.arcs(a).cedges_size(); ++k) {
      const fmp::v1::CEdge& e = plan.arcs(a).cedges(k);
      const std::string where = "arc " + std::to_string(a) + ": cedges[" + std::to_string(k) + "]";
      CheckIndex(path, where, "contact_a", e.contact_a(), contacts, "contacts of its task");
      CheckIndex(path, where, "contact_b", e.contact_b(), contacts, "contacts of its task");
    }
  for (int a = 0; a < plan.arcs_size(); ++a)
    for (int c : plan.arcs(a).flat_contacts())
      CheckIndex(path, "arc " + std::to_string(a), "flat_contacts", c, contacts, "contacts of its task");
}

}  // namespace fmp::io
