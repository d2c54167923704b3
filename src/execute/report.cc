#include "execute/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace fmp::execute {

namespace {

// The q-th quantile (0..1) of values by the nearest-rank method; 0 when empty.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const int rank = std::max(1, int(std::ceil(q * v.size())));
  return v[std::min<int>(rank, v.size()) - 1];
}

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else
      out += c;
  }
  return out + "\"";
}

std::string JsonNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string OutcomeName(fmp::v1::TrialOutcome o) {
  switch (o) {
    case fmp::v1::TRIAL_OUTCOME_SUCCESS:
      return "success";
    case fmp::v1::TRIAL_OUTCOME_JAMMED:
      return "jammed";
    case fmp::v1::TRIAL_OUTCOME_UNEXPECTED_CONTACT:
      return "unexpected contact";
    case fmp::v1::TRIAL_OUTCOME_EXCESSIVE_FORCE:
      return "excessive force";
    case fmp::v1::TRIAL_OUTCOME_TIMEOUT:
      return "timeout";
    case fmp::v1::TRIAL_OUTCOME_LEFT_WORKSPACE:
      return "left the workspace";
    case fmp::v1::TRIAL_OUTCOME_OFF_GOAL:
      return "off the goal";
    case fmp::v1::TRIAL_OUTCOME_INFEASIBLE:
      return "infeasible";
    case fmp::v1::TRIAL_OUTCOME_ROBOT_FAILURE:
      return "robot failure";
    default:
      return "unspecified";
  }
}

namespace {

// The counts of a report whose settings (mode, estimate, scale, limits) are set: every trial's
// summary, in trial order.
Report Tally(Report r, int first_trial, const std::vector<const fmp::v1::TrialSummary*>& trials) {
  r.first_trial = first_trial;
  r.trials = int(trials.size());
  for (int o = fmp::v1::TRIAL_OUTCOME_JAMMED; o <= fmp::v1::TRIAL_OUTCOME_OFF_GOAL; ++o)
    r.causes[OutcomeName(fmp::v1::TrialOutcome(o))] = 0;
  std::map<int, FailureSite> sites;
  std::vector<double> times, forces;
  for (const fmp::v1::TrialSummary* t : trials) {
    const auto& s = *t;
    if (s.outcome() == fmp::v1::TRIAL_OUTCOME_INFEASIBLE) {
      ++r.infeasible;
      continue;
    }
    ++r.feasible;
    forces.push_back(s.peak_force_n());
    if (s.outcome() == fmp::v1::TRIAL_OUTCOME_SUCCESS || s.outcome() == fmp::v1::TRIAL_OUTCOME_OFF_GOAL) ++r.completed;
    if (s.outcome() == fmp::v1::TRIAL_OUTCOME_SUCCESS) {
      ++r.successes;
      times.push_back(s.time_s());
      continue;
    }
    ++r.failures;
    r.causes[OutcomeName(s.outcome())]++;
    if (int(r.first_failures.size()) < kListedFailures)
      r.first_failures.push_back({s.trial(), OutcomeName(s.outcome())});
    FailureSite& site = sites[s.motion()];
    site.motion = s.motion(), site.plan_arc = s.plan_arc(), site.guaranteed = s.guaranteed();
    site.label = fmp::v1::ArcLabel_Name(s.label());
    site.causes[OutcomeName(s.outcome())]++;
    ++site.count;
    if (!s.guaranteed()) ++r.failures_on_unguaranteed;
  }
  for (auto& [k, site] : sites) r.sites.push_back(site);
  r.success_interval = Wilson(r.successes, r.feasible);
  r.time_median_s = Quantile(times, 0.5), r.time_p95_s = Quantile(times, 0.95);
  r.force_median_n = Quantile(forces, 0.5);
  r.force_max_n = forces.empty() ? 0 : *std::max_element(forces.begin(), forces.end());
  return r;
}

}  // namespace

Report Summarize(const Executor& executor, const std::vector<TrialResult>& results) {
  Report r;
  r.mode = ModeName(executor.options().mode);
  r.estimate = executor.options().estimate && executor.options().mode == Mode::kPlan;
  r.estimate_rotation = r.estimate && executor.options().estimate_rotation;
  r.uncertainty_scale = WorldScale(executor.follower().commands(), executor.options());
  r.limits = executor.limits();
  std::vector<const fmp::v1::TrialSummary*> trials;
  for (const auto& t : results) trials.push_back(&t.summary);
  return Tally(r, results.empty() ? 0 : results.front().summary.trial(), trials);
}

Report Summarize(const fmp::v1::Trace& trace) {
  Report r;
  r.mode = trace.mode();
  r.estimate = trace.estimate();
  r.estimate_rotation = trace.estimate_rotation();
  r.uncertainty_scale = trace.uncertainty_scale();
  r.limits.max_force_n = trace.max_force_n();
  r.limits.goal_tolerance_mm = trace.goal_tolerance_mm();
  r.limits.goal_tolerance_rad = trace.goal_tolerance_rad();
  std::vector<const fmp::v1::TrialSummary*> trials;
  for (const auto& s : trace.trials()) trials.push_back(&s);
  return Tally(r, trace.first_trial(), trials);
}

std::string ReportText(const Report& r) {
  std::ostringstream out;
  out << "execute: " << r.trials << " trials";
  if (r.first_trial > 0) out << ", " << r.first_trial << " .. " << r.first_trial + r.trials - 1;
  out << " (" << r.mode
      << (r.estimate
              ? (r.estimate_rotation ? ", Estimate-parameters on" : ", Estimate-parameters on (translation only)")
              : "")
      << ", worlds at uncertainty x" << r.uncertainty_scale << ")\n";
  out << "infeasible worlds: " << r.infeasible << " (not counted)\n";
  const double rate = r.feasible > 0 ? double(r.successes) / r.feasible : 0;
  if (r.feasible == 0)
    out << "success: no rate: every one of the " << r.trials << " worlds is infeasible, no trial ran\n";
  else
    out << "success: " << r.successes << " of " << r.feasible << " = " << Fmt("%.1f", 100 * rate)
        << " % (Wilson 95 %: " << Fmt("%.1f", 100 * r.success_interval.lo) << " .. "
        << Fmt("%.1f", 100 * r.success_interval.hi) << " %)\n";
  out << "every motion terminated: " << r.completed << " of " << r.feasible << " (success or off the goal)\n";
  out << "failures: " << r.failures;
  for (const auto& [name, n] : r.causes)
    if (n > 0) out << "; " << name << " " << n;
  out << "\n";
  out << "time to goal (s): median " << Fmt("%.3f", r.time_median_s) << ", p95 " << Fmt("%.3f", r.time_p95_s) << "\n";
  out << "peak force (N): median " << Fmt("%.3f", r.force_median_n) << ", max " << Fmt("%.3f", r.force_max_n)
      << " (limit " << Fmt("%.3g", r.limits.max_force_n) << ")\n";
  out << "goal tolerance: " << Fmt("%.4g", r.limits.goal_tolerance_mm) << " mm, "
      << Fmt("%.4g", r.limits.goal_tolerance_rad * 180 / M_PI) << " deg\n";
  if (r.failures > 0) {
    out << "failures started on arcs that are not guaranteed: " << r.failures_on_unguaranteed << " of " << r.failures
        << "\n";
    for (const auto& s : r.sites) {
      out << "  motion " << s.motion << " (plan arc " << s.plan_arc << ", " << s.label
          << (s.guaranteed ? "" : ", NOT GUARANTEED") << "): " << s.count;
      for (const auto& [name, n] : s.causes) out << "; " << name << " " << n;
      out << "\n";
    }
    out << "first failed trials (execute --trial K replays one alone):";
    for (const auto& f : r.first_failures)
      out << (&f == &r.first_failures.front() ? " " : ", ") << f.trial << " " << f.outcome;
    out << "\n";
  }
  return out.str();
}

std::string ReportJson(const Report& r) {
  std::ostringstream out;
  out << "{\"mode\": " << Quote(r.mode) << ", \"estimate\": " << (r.estimate ? "true" : "false")
      << ", \"estimate_rotation\": " << (r.estimate_rotation ? "true" : "false")
      << ", \"uncertainty_scale\": " << JsonNumber(r.uncertainty_scale) << ", \"first_trial\": " << r.first_trial
      << ", \"trials\": " << r.trials << ", \"infeasible\": " << r.infeasible << ", \"feasible\": " << r.feasible
      << ", \"successes\": " << r.successes
      << ", \"success_rate\": " << JsonNumber(r.feasible > 0 ? double(r.successes) / r.feasible : 0)
      << ", \"wilson95\": [" << JsonNumber(r.success_interval.lo) << ", " << JsonNumber(r.success_interval.hi) << "]"
      << ", \"completed\": " << r.completed << ", \"failures\": " << r.failures << ", \"causes\": {";
  bool first = true;
  for (const auto& [name, n] : r.causes) out << (first ? "" : ", ") << Quote(name) << ": " << n, first = false;
  out << "}, \"time_to_goal_s\": {\"median\": " << JsonNumber(r.time_median_s)
      << ", \"p95\": " << JsonNumber(r.time_p95_s)
      << "}, \"peak_force_n\": {\"median\": " << JsonNumber(r.force_median_n)
      << ", \"max\": " << JsonNumber(r.force_max_n) << ", \"limit\": " << JsonNumber(r.limits.max_force_n)
      << "}, \"goal_tolerance\": {\"mm\": " << JsonNumber(r.limits.goal_tolerance_mm)
      << ", \"rad\": " << JsonNumber(r.limits.goal_tolerance_rad)
      << "}, \"failures_not_guaranteed\": " << r.failures_on_unguaranteed << ", \"failure_sites\": [";
  first = true;
  for (const auto& s : r.sites) {
    out << (first ? "" : ", ") << "{\"motion\": " << s.motion << ", \"plan_arc\": " << s.plan_arc
        << ", \"guaranteed\": " << (s.guaranteed ? "true" : "false") << ", \"label\": " << Quote(s.label)
        << ", \"count\": " << s.count << ", \"causes\": {";
    bool f2 = true;
    for (const auto& [name, n] : s.causes) out << (f2 ? "" : ", ") << Quote(name) << ": " << n, f2 = false;
    out << "}}";
    first = false;
  }
  out << "], \"first_failures\": [";
  first = true;
  for (const auto& f : r.first_failures) {
    out << (first ? "" : ", ") << "{\"trial\": " << f.trial << ", \"outcome\": " << Quote(f.outcome) << "}";
    first = false;
  }
  out << "]}\n";
  return out.str();
}

fmp::v1::Trace MakeTrace(const Executor& executor, const std::vector<TrialResult>& results, std::uint64_t seed,
                         int first_trial) {
  const auto& commands = executor.follower().commands();
  fmp::v1::Trace trace;
  *trace.mutable_task() = commands.task();
  trace.set_flag(commands.flag());
  trace.set_motions(commands.motions_size());
  trace.set_seed(seed);
  trace.set_mode(ModeName(executor.options().mode));
  trace.set_estimate(executor.options().estimate && executor.options().mode == Mode::kPlan);
  trace.set_estimate_rotation(trace.estimate() && executor.options().estimate_rotation);
  trace.set_nominal(executor.options().nominal);
  trace.set_shape_errors(executor.options().shape_errors);
  trace.set_uncertainty_scale(WorldScale(commands, executor.options()));
  trace.set_goal_tolerance_mm(executor.limits().goal_tolerance_mm);
  trace.set_goal_tolerance_rad(executor.limits().goal_tolerance_rad);
  trace.set_max_force_n(executor.limits().max_force_n);
  trace.set_first_trial(first_trial);
  for (const auto& r : results) {
    *trace.add_trials() = r.summary;
    if (r.series.samples_size() > 0) *trace.add_series() = r.series;
  }
  return trace;
}

}  // namespace fmp::execute
