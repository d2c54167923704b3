// The structural validator of a trace artefact (proto/trace.proto): trials in order from
// first_trial with an outcome, the motion a failure started on within the commands' motions, series
// of trials the trace holds with time not decreasing. See io/validate.h.
#include <string>

#include "common/error.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckIndex;
using internal::Violation;

namespace {

void ValidateSummary(const fmp::v1::TrialSummary& s, int i, int first, int motions, const std::string& path) {
  const std::string where = "trial " + std::to_string(i);
  if (s.trial() != first + i)
    Violation(path, where, "trial is " + std::to_string(s.trial()) + ", expected " + std::to_string(first + i));
  if (s.outcome() == fmp::v1::TRIAL_OUTCOME_UNSPECIFIED) Violation(path, where, "outcome is unspecified");
  CheckIndex(path, where, "motion", s.motion(), motions, "motions", /*allow_none=*/true);
  if (s.periods() < 0) Violation(path, where, "periods is " + std::to_string(s.periods()) + ", not >= 0");
  if (!(s.time_s() >= 0)) Violation(path, where, "time_s is " + Num(s.time_s()) + ", not >= 0");
  if (!(s.peak_force_n() >= 0)) Violation(path, where, "peak_force_n is " + Num(s.peak_force_n()) + ", not >= 0");
}

void ValidateSeries(const fmp::v1::TrialSeries& series, int k, int first, int trials, int motions,
                    const std::string& path) {
  const std::string where = "series " + std::to_string(k);
  if (series.trial() < first || series.trial() - first >= trials)
    Violation(path, where, "trial is " + std::to_string(series.trial()) + ", not one of the trace's trials " +
                               std::to_string(first) + " .. " + std::to_string(first + trials - 1));
  double t = 0;
  for (int j = 0; j < series.samples_size(); ++j) {
    const auto& s = series.samples(j);
    const std::string at = where + " sample " + std::to_string(j);
    CheckIndex(path, at, "motion", s.motion(), motions, "motions");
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
  if (trace.first_trial() < 0) Violation(path, "", "first_trial is " + std::to_string(trace.first_trial()) + ", not >= 0");
  const int first = trace.first_trial();
  for (int i = 0; i < trace.trials_size(); ++i) ValidateSummary(trace.trials(i), i, first, trace.motions(), path);
  for (int k = 0; k < trace.series_size(); ++k)
    ValidateSeries(trace.series(k), k, first, trace.trials_size(), trace.motions(), path);
}

}  // namespace fmp::io
