// The structural validator of a commands artefact (proto/commands.proto): every motion with a
// type, the C-edges its cell has, 0..2 kept contacts, positive speed, force and TCC bounds within
// the ranges of a task's values (io/task_ranges.h), cell points in their cell, configurations in a
// task's range, and its plan arc in order. Against the contact model of its task (motion::Follower,
// cspace/references.h): every contact index and C-edge. See io/validate.h.
#include <string>

#include "common/error.h"
#include "io/task_ranges.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckArcEnds;
using internal::CheckCEdgeFields;
using internal::CheckConfiguration;
using internal::CheckCount;
using internal::CheckNonNegative;
using internal::Violation;

namespace {

int ExpectedCEdges(const fmp::v1::Motion& m) {
  if (m.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return 1;
  return m.space() == fmp::v1::PlanArc::SPACE_FREE ? 3 : 2;
}

// A positive value at most hi (a range of io/task_ranges.h), with its unit.
void CheckPositive(const std::string& path, const std::string& where, const std::string& field, double v, double hi,
                   const std::string& unit) {
  if (!(v > 0)) Violation(path, where, field + " is " + Num(v) + ", not > 0");
  if (!(v <= hi)) Violation(path, where, field + " is " + Num(v) + unit + ", above " + Num(hi) + unit);
}

void CheckWatched(const google::protobuf::RepeatedPtrField<fmp::v1::WatchedContact>& w, const std::string& field,
                  const std::string& where, const std::string& path) {
  for (const auto& c : w)
    if (c.contact() < 0) Violation(path, where, field + " names contact " + std::to_string(c.contact()));
}

void ValidateMotionEnds(const fmp::v1::Motion& m, const std::string& where, const std::string& path) {
  CheckArcEnds(path, where, m.space() == fmp::v1::PlanArc::SPACE_FREE, m.from_at(), m.to_at(), m.from(), m.to());
  CheckConfiguration(path, where, "tcc.goal", m.tcc().goal());
  CheckCEdgeFields(path, where, m.cedges());
}

void ValidateTermination(const fmp::v1::Motion& m, const std::string& where, const std::string& path) {
  CheckPositive(path, where, "tcc.radius_mm", m.tcc().radius_mm(), kMaxCoordinateMm, " mm");
  CheckPositive(path, where, "tcc.half_height_rad", m.tcc().half_height_rad(), kMaxConfigurationPhiRad, " rad");
  CheckPositive(path, where, "tcf.min_force_n", m.tcf().min_force_n(), kMaxTerminationForceN, " N");
  CheckNonNegative(path, where, "tcf.eps_f_n", m.tcf().eps_f_n());
  CheckNonNegative(path, where, "tcf.identify_radius_mm", m.tcf().identify_radius_mm());
  if (!(m.tcf().identify_radius_mm() <= kMaxCoordinateMm))
    Violation(path, where,
              "tcf.identify_radius_mm is " + Num(m.tcf().identify_radius_mm()) + " mm, above " + Num(kMaxCoordinateMm) +
                  " mm");
}

void ValidateMotion(const fmp::v1::Motion& m, int i, const std::string& path) {
  const std::string where = "motion " + std::to_string(i);
  if (m.type() == fmp::v1::Motion::TYPE_UNSPECIFIED) Violation(path, where, "type is unspecified");
  if (m.space() == fmp::v1::PlanArc::SPACE_UNSPECIFIED) Violation(path, where, "space is unspecified");
  if (m.kind() == fmp::v1::Arc::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
  if (m.plan_arc() != i)
    Violation(path, where, "plan_arc is " + std::to_string(m.plan_arc()) + ", expected " + std::to_string(i));
  CheckCount(path, where, "cedges", m.cedges_size(), ExpectedCEdges(m));
  if (m.kept_contacts_size() > 2)
    Violation(path, where, "kept_contacts has " + std::to_string(m.kept_contacts_size()) + " entries, at most 2");
  CheckPositive(path, where, "speed_mm_s", m.speed_mm_s(), kMaxSpeedMmS, " mm/s");
  CheckPositive(path, where, "desired_force_n", m.desired_force_n(), kMaxForceN, " N");
  ValidateTermination(m, where, path);
  ValidateMotionEnds(m, where, path);
  CheckWatched(m.kept_contacts(), "kept_contacts", where, path);
  CheckWatched(m.watched_contacts(), "watched_contacts", where, path);
  CheckWatched(m.start_contacts(), "start_contacts", where, path);
  CheckWatched(m.tcc().goal_contacts(), "tcc.goal_contacts", where, path);
  CheckWatched(m.tcf().expected_contacts(), "tcf.expected_contacts", where, path);
}

}  // namespace

void ValidateCommands(const fmp::v1::Commands& commands, const std::string& path) {
  if (commands.flag() == fmp::v1::PLAN_FLAG_UNSPECIFIED) Violation(path, "", "flag is unspecified");
  CheckPositive(path, "", "rho_mm_per_rad", commands.rho_mm_per_rad(), kMaxRhoMmPerRad, " mm/rad");
  CheckCount(path, "", "damping", commands.damping_size(), 3);
  for (double b : commands.damping())
    if (!(b >= kMinDampingNsPerMm && b <= kMaxDampingNsPerMm))
      Violation(path, "",
                "damping holds " + Num(b) + " N*s/mm, not in [" + Num(kMinDampingNsPerMm) + ", " +
                    Num(kMaxDampingNsPerMm) + "] N*s/mm");
  if (!(commands.control_period_s() >= kMinControlPeriodS && commands.control_period_s() <= kMaxControlPeriodS))
    Violation(path, "",
              "control_period_s is " + Num(commands.control_period_s()) + " s, not in [" + Num(kMinControlPeriodS) +
                  ", " + Num(kMaxControlPeriodS) + "] s");
  if (!(commands.mu() >= 0 && commands.mu() <= kMaxFriction))
    Violation(path, "", "mu is " + Num(commands.mu()) + ", not in [0, " + Num(kMaxFriction) + "]");
  // 0: made before the scale was recorded, read as 1 (commands.proto).
  CheckNonNegative(path, "", "uncertainty_scale", commands.uncertainty_scale());
  for (int i = 0; i < commands.motions_size(); ++i) ValidateMotion(commands.motions(i), i, path);
}

}  // namespace fmp::io
