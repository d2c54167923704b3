// The structural validator of a plan artefact (proto/plan.proto): every arc with the C-edges its
// cell has (3 for a prism, 2 for an item or a flat arc, 1 along a C-edge), a flat arc two
// different contacts, cell points in their cell, configurations in a task's range, patches over
// existing arcs, every cell index within the sizes of the cspace the plan records (and those
// equal to the cspace's where a reader has it). What the C-edges refer to, against the contact
// model of its task: planning/references.h. See io/validate.h.
#include <algorithm>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckArcEnds;
using internal::CheckCEdgeFields;
using internal::CheckConfiguration;
using internal::CheckCount;
using internal::CheckIndex;
using internal::Violation;

namespace {

int ExpectedCEdges(const fmp::v1::PlanArc& arc) {
  if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return 1;
  return arc.space() == fmp::v1::PlanArc::SPACE_FREE ? 3 : 2;
}

// The cells an arc's `cell` indexes: the cspace's C-edges (along a C-edge), prisms (free) or items.
int CellsOf(const fmp::v1::Plan& plan, const fmp::v1::PlanArc& arc, std::string* of) {
  if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return *of = "C-edges", plan.cspace_cedges();
  if (arc.space() == fmp::v1::PlanArc::SPACE_FREE) return *of = "prisms", plan.cspace_prisms();
  return *of = "items", plan.cspace_items();
}

void ValidateFlat(const fmp::v1::PlanArc& arc, const std::string& where, const std::string& path) {
  if (arc.kind() == fmp::v1::Arc::KIND_FLAT) {
    if (arc.space() != fmp::v1::PlanArc::SPACE_CONTACT) Violation(path, where, "is flat but not in contact space");
    CheckCount(path, where, "flat_contacts", arc.flat_contacts_size(), 2);
    if (arc.flat_contacts(0) == arc.flat_contacts(1))
      Violation(path, where, "flat_contacts names contact " + std::to_string(arc.flat_contacts(0)) + " twice");
  } else if (arc.flat_contacts_size() > 0) {
    Violation(path, where, "names flat_contacts but is not a flat arc");
  }
}

void ValidateArcEnds(const fmp::v1::PlanArc& arc, const std::string& where, const std::string& path) {
  CheckArcEnds(path, where, arc.space() == fmp::v1::PlanArc::SPACE_FREE, arc.from_at(), arc.to_at(), arc.from(),
               arc.to());
  if (arc.has_deciding()) CheckConfiguration(path, where, "deciding", arc.deciding());
}

void ValidateArc(const fmp::v1::Plan& plan, int a, const std::string& path) {
  const fmp::v1::PlanArc& arc = plan.arcs(a);
  const std::string where = "arc " + std::to_string(a);
  if (arc.space() == fmp::v1::PlanArc::SPACE_UNSPECIFIED) Violation(path, where, "space is unspecified");
  if (arc.kind() == fmp::v1::Arc::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
  if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE && arc.space() != fmp::v1::PlanArc::SPACE_CONTACT)
    Violation(path, where, "runs along a C-edge but is not in contact space");
  ValidateFlat(arc, where, path);
  CheckCount(path, where, "cedges", arc.cedges_size(), ExpectedCEdges(arc));
  CheckCEdgeFields(path, where, arc.cedges());
  if (arc.graph_arc() < -1) Violation(path, where, "graph_arc is " + std::to_string(arc.graph_arc()) + ", below -1");
  if (arc.cell() < 0) Violation(path, where, "cell is " + std::to_string(arc.cell()) + ", not a cell index");
  std::string of;
  const int cells = CellsOf(plan, arc, &of);
  CheckIndex(path, where, "cell", arc.cell(), cells, of + " of its cspace");
  if (arc.has_patch()) CheckIndex(path, where, "patch", arc.patch(), plan.patches_size(), "patches");
  if (!(arc.cost() >= 0)) Violation(path, where, "cost is " + Num(arc.cost()) + ", not >= 0");
  ValidateArcEnds(arc, where, path);
}

void ValidatePatch(const fmp::v1::Plan& plan, int p, const std::string& path) {
  const fmp::v1::Patch& patch = plan.patches(p);
  const std::string where = "patch " + std::to_string(p);
  // The run it replaces is arcs of the Cf path Find-Patches worked on (the best Cf iteration), not of
  // the final plan: a patch may replace more path arcs than it has.
  int path_arcs = 0;
  for (const auto& it : plan.iterations())
    if (it.patch() < 0) path_arcs = std::max(path_arcs, it.arcs());
  CheckIndex(path, where, "first_arc", patch.first_arc(), path_arcs, "arcs of the Cf path");
  CheckIndex(path, where, "last_arc", patch.last_arc(), path_arcs, "arcs of the Cf path");
  if (patch.last_arc() < patch.first_arc()) Violation(path, where, "last_arc is before first_arc");
  const std::string items = "items of its cspace";
  CheckIndex(path, where, "entry_item", patch.entry_item(), plan.cspace_items(), items, /*allow_none=*/true);
  CheckIndex(path, where, "exit_item", patch.exit_item(), plan.cspace_items(), items, /*allow_none=*/true);
}

// The plan's record of its cspace's sizes (a plan made before it was recorded has none and no arcs
// can be checked: it is refused, as one made by another version).
void ValidateCSpaceSizes(const fmp::v1::Plan& plan, const std::string& path) {
  if (plan.cspace_prisms() < 0 || plan.cspace_items() < 0 || plan.cspace_cedges() < 0)
    Violation(path, "", "cspace_prisms, cspace_items or cspace_cedges is negative");
  if (plan.arcs_size() > 0 && plan.cspace_prisms() == 0)
    Violation(path, "", "records no cspace_prisms but has arcs (was it made by another version of plan-synth?)");
  const std::string prisms = "prisms of its cspace";
  CheckIndex(path, "", "initial_cell", plan.initial_cell(), plan.cspace_prisms(), prisms, /*allow_none=*/true);
  CheckIndex(path, "", "goal_cell", plan.goal_cell(), plan.cspace_prisms(), prisms, /*allow_none=*/true);
}

// The plan's record of its path's ends: the cells of its first and last arc.
void ValidatePathEnds(const fmp::v1::Plan& plan, const std::string& path) {
  if (plan.arcs_size() == 0 || plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE) return;
  if (plan.arcs(0).space() == fmp::v1::PlanArc::SPACE_FREE && plan.initial_cell() != plan.arcs(0).cell())
    Violation(path, "",
              "initial_cell is " + std::to_string(plan.initial_cell()) + ", but arc 0 is in prism " +
                  std::to_string(plan.arcs(0).cell()));
  const auto& last = plan.arcs(plan.arcs_size() - 1);
  if (last.space() == fmp::v1::PlanArc::SPACE_FREE && plan.goal_cell() != last.cell())
    Violation(path, "",
              "goal_cell is " + std::to_string(plan.goal_cell()) + ", but the last arc is in prism " +
                  std::to_string(last.cell()));
}

bool SameCEdge(const fmp::v1::CEdge& a, const fmp::v1::CEdge& b) {
  return a.kind() == b.kind() && a.contact_a() == b.contact_a() && a.contact_b() == b.contact_b() &&
         a.static_point().x() == b.static_point().x() && a.static_point().y() == b.static_point().y() &&
         a.manipulated_point().x() == b.manipulated_point().x() &&
         a.manipulated_point().y() == b.manipulated_point().y();
}

// The C-edges of an arc's cell in the cspace (the cell in range: ValidatePlanFor checked the sizes).
std::vector<int> CellCEdges(const fmp::v1::CSpace& cs, const fmp::v1::PlanArc& arc) {
  if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return {arc.cell()};
  const auto& cedges =
      arc.space() == fmp::v1::PlanArc::SPACE_FREE ? cs.prisms(arc.cell()).cedges() : cs.items(arc.cell()).cedges();
  return {cedges.begin(), cedges.end()};
}

}  // namespace

void ValidatePlan(const fmp::v1::Plan& plan, const std::string& path) {
  if (plan.flag() == fmp::v1::PLAN_FLAG_UNSPECIFIED) Violation(path, "", "flag is unspecified");
  if (plan.arcs_size() > 0 && !(plan.rho_mm_per_rad() > 0))
    Violation(path, "", "rho_mm_per_rad is " + Num(plan.rho_mm_per_rad()) + ", not > 0");
  if (!(plan.cost() >= 0)) Violation(path, "", "cost is " + Num(plan.cost()) + ", not >= 0");
  if (!(plan.uncertainty_scale() >= 0))
    Violation(path, "", "uncertainty_scale is " + Num(plan.uncertainty_scale()) + ", not >= 0");
  if (plan.has_confirmation()) {
    const auto& c = plan.confirmation();
    if (c.worlds() < 0 || c.judged() < 0 || c.judged() > c.worlds() || c.successes() < 0 || c.successes() > c.judged())
      Violation(path, "confirmation",
                "worlds " + std::to_string(c.worlds()) + ", judged " + std::to_string(c.judged()) + ", successes " +
                    std::to_string(c.successes()) + ": not 0 <= successes <= judged <= worlds");
    if (c.first_failed_arc() < -1 || c.first_failed_arc() >= plan.arcs_size())
      Violation(path, "confirmation",
                "first_failed_arc is " + std::to_string(c.first_failed_arc()) + ", not -1 or a plan arc (0 .. " +
                    std::to_string(plan.arcs_size() - 1) + ")");
    if (c.first_failed_trial() < -1 || c.first_failed_trial() >= std::max(1, c.worlds()))
      Violation(path, "confirmation",
                "first_failed_trial is " + std::to_string(c.first_failed_trial()) + ", not -1 or a trial of the " +
                    std::to_string(c.worlds()) + " run");
  }
  if (plan.initial_cell() < -1) Violation(path, "", "initial_cell is " + std::to_string(plan.initial_cell()));
  if (plan.goal_cell() < -1) Violation(path, "", "goal_cell is " + std::to_string(plan.goal_cell()));
  ValidateCSpaceSizes(plan, path);
  for (int a = 0; a < plan.arcs_size(); ++a) ValidateArc(plan, a, path);
  ValidatePathEnds(plan, path);
  for (int n : plan.cf_nodes())
    if (n < 0) Violation(path, "", "cf_nodes holds " + std::to_string(n) + ", not a node index");
  for (int p = 0; p < plan.patches_size(); ++p) ValidatePatch(plan, p, path);
}

void ValidatePlanFor(const fmp::v1::Plan& plan, const std::string& plan_path, const fmp::v1::CSpace& cs) {
  auto same = [&](const char* field, int recorded, int actual) {
    if (recorded != actual)
      Violation(
          plan_path, "",
          std::string(field) + " is " + std::to_string(recorded) + ", but its cspace has " + std::to_string(actual));
  };
  same("cspace_prisms", plan.cspace_prisms(), cs.prisms_size());
  same("cspace_items", plan.cspace_items(), cs.items_size());
  same("cspace_cedges", plan.cspace_cedges(), cs.cedges_size());
  for (int a = 0; a < plan.arcs_size(); ++a) {
    const fmp::v1::PlanArc& arc = plan.arcs(a);
    const std::vector<int> cell_cedges = CellCEdges(cs, arc);
    for (int k = 0; k < arc.cedges_size() && k < static_cast<int>(cell_cedges.size()); ++k)
      if (!SameCEdge(arc.cedges(k), cs.cedges(cell_cedges[k])))
        Violation(plan_path, "arc " + std::to_string(a),
                  "cedges[" + std::to_string(k) + "] is not C-edge " + std::to_string(cell_cedges[k]) +
                      " of its cell " + std::to_string(arc.cell()) + " in the cspace");
  }
}

}  // namespace fmp::io
