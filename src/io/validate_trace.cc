// The structural validator of a trace artefact (proto/trace.proto): trials in order from
// first_trial with an outcome, the motion a failure started on within the commands' motions, series
// of trials the trace holds with time not decreasing, every configuration in a task's range and
// every force, time and tolerance within the ranges a trial can reach (so that the renderers draw
// finite pictures). See io/validate.h.
#include <cmath>
#include <string>

#include "common/error.h"
#include "io/task_ranges.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckConfiguration;
using internal::CheckIndex;
using internal::CheckNonNegative;
using internal::Violation;

namespace {

// The largest force a trace may record, N: a trial stops at the first period whose contact force
// exceeds its limit (at most kMaxForceN), and one period's penetration times the simulator's
// stiffness stays far below this.
constexpr double kMaxRecordedForceN = 1e9;
// The fastest command a trace may record (mm/s, and rad/s for the turn): the law's speed plus
// presses of recorded forces under the least damping a task may declare.
constexpr double kMaxRecordedSpeed = kMaxRecordedForceN / kMinDampingNsPerMm;
// The longest time a trace may record, s: a trial's period budget (far below 1e9 periods) times
// the longest control period.
constexpr double kMaxRecordedTimeS = 1e10;

// |f| <= limit (the unit: " N", " N*mm").
void CheckForce(const std::string& path, const std::string& where, const std::string& field, double f,
                double limit = kMaxRecordedForceN, const std::string& unit = " N") {
  if (!(std::fabs(f) <= limit))
    Violation(path, where, field + " is " + Num(f) + unit + ", beyond " + Num(limit) + unit);
}

void CheckTime(const std::string& path, const std::string& where, const std::string& field, double t) {
  if (!(t >= 0 && t <= kMaxRecordedTimeS))
    Violation(path, where, field + " is " + Num(t) + " s, not in [0, " + Num(kMaxRecordedTimeS) + "] s");
}

void ValidateSummary(const fmp::v1::TrialSummary& s, int i, int first, int motions, const std::string& path) {
  const std::string where = "trial " + std::to_string(i);
  if (s.trial() != first + i)
    Violation(path, where, "trial is " + std::to_string(s.trial()) + ", expected " + std::to_string(first + i));
  if (s.outcome() == fmp::v1::TRIAL_OUTCOME_UNSPECIFIED) Violation(path, where, "outcome is unspecified");
  CheckIndex(path, where, "motion", s.motion(), motions, "motions", /*allow_none=*/true);
  if (s.periods() < 0) Violation(path, where, "periods is " + std::to_string(s.periods()) + ", not >= 0");
  CheckTime(path, where, "time_s", s.time_s());
  if (!(s.peak_force_n() >= 0)) Violation(path, where, "peak_force_n is " + Num(s.peak_force_n()) + ", not >= 0");
  CheckForce(path, where, "peak_force_n", s.peak_force_n());
  CheckNonNegative(path, where, "goal_error_mm", s.goal_error_mm());
  CheckNonNegative(path, where, "goal_error_rad", s.goal_error_rad());
  CheckConfiguration(path, where, "final_real", s.final_real());
  CheckConfiguration(path, where, "world_goal", s.world_goal());
  fmp::v1::Configuration estimate;
  estimate.set_x(s.estimate_x_mm()), estimate.set_y(s.estimate_y_mm()), estimate.set_phi_rad(s.estimate_phi_rad());
  CheckConfiguration(path, where, "estimate", estimate);
}

void ValidateSample(const fmp::v1::TraceSample& s, const std::string& at, int motions, const std::string& path) {
  CheckIndex(path, at, "motion", s.motion(), motions, "motions");
  CheckTime(path, at, "t_s", s.t_s());
  fmp::v1::Configuration measured, real;
  measured.set_x(s.x_mm()), measured.set_y(s.y_mm()), measured.set_phi_rad(s.phi_rad());
  real.set_x(s.real_x_mm()), real.set_y(s.real_y_mm()), real.set_phi_rad(s.real_phi_rad());
  CheckConfiguration(path, at, "measured", measured);
  CheckConfiguration(path, at, "real", real);
  CheckForce(path, at, "fx_n", s.fx_n());
  CheckForce(path, at, "fy_n", s.fy_n());
  CheckForce(path, at, "tau_nmm", s.tau_nmm(), kMaxRecordedForceN * kMaxCoordinateMm, " N*mm");  // at most that far
  CheckForce(path, at, "force_n", s.force_n());
  CheckForce(path, at, "real_fx_n", s.real_fx_n());
  CheckForce(path, at, "real_fy_n", s.real_fy_n());
  CheckForce(path, at, "real_tau_nmm", s.real_tau_nmm(), kMaxRecordedForceN * kMaxCoordinateMm, " N*mm");
  CheckForce(path, at, "cmd_vx_mm_s", s.cmd_vx_mm_s(), kMaxRecordedSpeed, " mm/s");
  CheckForce(path, at, "cmd_vy_mm_s", s.cmd_vy_mm_s(), kMaxRecordedSpeed, " mm/s");
  CheckForce(path, at, "cmd_omega_rad_s", s.cmd_omega_rad_s(), kMaxRecordedSpeed, " rad/s");
  if (s.real_contacts() < 0)
    Violation(path, at, "real_contacts is " + std::to_string(s.real_contacts()) + ", not >= 0");
}

void ValidateSeries(const fmp::v1::TrialSeries& series, int k, int first, int trials, int motions,
                    const std::string& path) {
  const std::string where = "series " + std::to_string(k);
  if (series.trial() < first || series.trial() - first >= trials)
    Violation(path, where,
              "trial is " + std::to_string(series.trial()) + ", not one of the trace's trials " +
                  std::to_string(first) + " .. " + std::to_string(first + trials - 1));
  double t = 0;
  for (int j = 0; j < series.samples_size(); ++j) {
    const auto& s = series.samples(j);
    const std::string at = where + " sample " + std::to_string(j);
    ValidateSample(s, at, motions, path);
    if (s.t_s() < t) Violation(path, at, "t_s is " + Num(s.t_s()) + ", before the previous sample's " + Num(t));
    t = s.t_s();
  }
}

}  // namespace

void ValidateTrace(const fmp::v1::Trace& trace, const std::string& path) {
  if (trace.flag() == fmp::v1::PLAN_FLAG_UNSPECIFIED) Violation(path, "", "flag is unspecified");
  if (trace.motions() < 1) Violation(path, "", "motions is " + std::to_string(trace.motions()) + ", not >= 1");
  if (trace.mode() != "plan" && trace.mode() != "position" && trace.mode() != "nominal-compliant")
    Violation(path, "", "mode is '" + trace.mode() + "', not plan, position or nominal-compliant");
  if (!(trace.uncertainty_scale() >= 0))
    Violation(path, "", "uncertainty_scale is " + Num(trace.uncertainty_scale()) + ", not >= 0");
  CheckNonNegative(path, "", "goal_tolerance_mm", trace.goal_tolerance_mm());
  CheckNonNegative(path, "", "goal_tolerance_rad", trace.goal_tolerance_rad());
  CheckNonNegative(path, "", "max_force_n", trace.max_force_n());
  CheckForce(path, "", "max_force_n", trace.max_force_n());
  if (trace.first_trial() < 0)
    Violation(path, "", "first_trial is " + std::to_string(trace.first_trial()) + ", not >= 0");
  const int first = trace.first_trial();
  for (int i = 0; i < trace.trials_size(); ++i) ValidateSummary(trace.trials(i), i, first, trace.motions(), path);
  for (int k = 0; k < trace.series_size(); ++k)
    ValidateSeries(trace.series(k), k, first, trace.trials_size(), trace.motions(), path);
}

}  // namespace fmp::io
