#include "planning/references.h"

#include <cmath>

#include "common/error.h"
#include "cspace/cedge.h"
#include "graph/arcs.h"
#include "planning/plan_path.h"
#include "planning/tolerances.h"

namespace fmp::planning {

namespace {

using google::protobuf::RepeatedPtrField;

[[noreturn]] void Refuse(const std::string& path, const std::string& where, const std::string& what) {
  throw Error(ExitCode::kDataError, path, where + ": " + what);
}

void CheckContact(const cspace::Model& model, int c, const std::string& field, const std::string& where,
                  const std::string& path) {
  const int n = static_cast<int>(model.contacts().size());
  if (c < 0 || c >= n)
    Refuse(path, where,
           field + " names contact " + std::to_string(c) + ", not an index into the " + std::to_string(n) +
               " contacts of its task");
}

void CheckCEdges(const cspace::Model& model, const RepeatedPtrField<fmp::v1::CEdge>& cedges, const std::string& where,
                 const std::string& path) {
  for (int k = 0; k < cedges.size(); ++k)
    if (std::string bad = cspace::CEdgeMismatch(model, cedges.Get(k)); !bad.empty())
      Refuse(path, where + ": cedges[" + std::to_string(k) + "]", bad);
}

// Within the task's workspace and phi range (kRecordedWorkspaceSlackRelative, kRecordedPhiSlackRad).
void CheckInWorkspace(const io::TaskModel& t, const fmp::v1::Configuration& c, const std::string& field,
                      const std::string& where, const std::string& path) {
  const double slack = kRecordedWorkspaceSlackRelative * (1 + t.scale_mm);
  if (!(c.x() >= t.x_min - slack && c.x() <= t.x_max + slack && c.y() >= t.y_min - slack && c.y() <= t.y_max + slack))
    Refuse(path, where,
           field + " (" + Num(c.x()) + ", " + Num(c.y()) + ") mm is outside the workspace [" + Num(t.x_min) + ", " +
               Num(t.x_max) + "] x [" + Num(t.y_min) + ", " + Num(t.y_max) + "] mm");
  if (!(c.phi_rad() >= t.phi_min - kRecordedPhiSlackRad && c.phi_rad() <= t.phi_max + kRecordedPhiSlackRad))
    Refuse(path, where,
           field + ".phi_rad " + Num(c.phi_rad()) + " is outside the phi range [" + Num(t.phi_min) + ", " +
               Num(t.phi_max) + "] rad");
}

// The arc's recorded ends are the configurations its cell gives at its cell points.
void CheckEnds(const cspace::Model& model, const graph::CellArc& arc, const fmp::v1::Configuration& from,
               const fmp::v1::Configuration& to, const std::string& where, const std::string& path) {
  const double tol = kEndMatchRelative * (1 + model.task().scale_mm);
  for (const auto& [s, c, field] : {std::tuple{0.0, &from, "from"}, std::tuple{1.0, &to, "to"}}) {
    const graph::Config at = graph::AtArc(model, arc, s);
    if (!(std::fabs(at.x - c->x()) <= tol && std::fabs(at.y - c->y()) <= tol &&
          std::fabs(at.phi - c->phi_rad()) <= kEndMatchRelative))
      Refuse(path, where,
             std::string(field) + " (" + Num(c->x()) + ", " + Num(c->y()) + ", " + Num(c->phi_rad()) +
                 ") is not where its cell's C-edges put it (" + Num(at.x) + ", " + Num(at.y) + ", " + Num(at.phi) +
                 ")");
  }
}

void CheckWatched(const cspace::Model& model, const RepeatedPtrField<fmp::v1::WatchedContact>& w,
                  const std::string& field, const std::string& where, const std::string& path) {
  for (const auto& c : w) CheckContact(model, c.contact(), field, where, path);
}

graph::CellArc ArcOfMotion(const fmp::v1::Motion& m) {
  fmp::v1::PlanArc pa;
  pa.set_space(m.space());
  pa.set_kind(m.kind());
  *pa.mutable_cedges() = m.cedges();
  *pa.mutable_from_at() = m.from_at();
  *pa.mutable_to_at() = m.to_at();
  return CellArcOf(pa);
}

}  // namespace

void CheckPlanReferences(const fmp::v1::Plan& plan, const std::string& path, const cspace::Model& model) {
  for (int a = 0; a < plan.arcs_size(); ++a) {
    const fmp::v1::PlanArc& arc = plan.arcs(a);
    const std::string where = "arc " + std::to_string(a);
    CheckCEdges(model, arc.cedges(), where, path);
    for (int c : arc.flat_contacts()) CheckContact(model, c, "flat_contacts", where, path);
    CheckInWorkspace(model.task(), arc.from(), "from", where, path);
    CheckInWorkspace(model.task(), arc.to(), "to", where, path);
    CheckEnds(model, CellArcOf(arc), arc.from(), arc.to(), where, path);
  }
}

void CheckCommandsReferences(const fmp::v1::Commands& commands, const std::string& path, const cspace::Model& model) {
  for (int i = 0; i < commands.motions_size(); ++i) {
    const fmp::v1::Motion& m = commands.motions(i);
    const std::string where = "motion " + std::to_string(i);
    CheckCEdges(model, m.cedges(), where, path);
    CheckWatched(model, m.kept_contacts(), "kept_contacts", where, path);
    CheckWatched(model, m.watched_contacts(), "watched_contacts", where, path);
    CheckWatched(model, m.start_contacts(), "start_contacts", where, path);
    CheckWatched(model, m.tcc().goal_contacts(), "tcc.goal_contacts", where, path);
    CheckWatched(model, m.tcf().expected_contacts(), "tcf.expected_contacts", where, path);
    CheckInWorkspace(model.task(), m.from(), "from", where, path);
    CheckInWorkspace(model.task(), m.to(), "to", where, path);
    CheckInWorkspace(model.task(), m.tcc().goal(), "tcc.goal", where, path);
    CheckEnds(model, ArcOfMotion(m), m.from(), m.to(), where, path);
  }
}

}  // namespace fmp::planning
