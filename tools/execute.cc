// execute COMMANDS --trials N --seed S: the commands run in N sampled worlds (thesis 4.5;
// execute/execute.h, docs/EXECUTION.md).
#include "execute/execute.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "common/cli.h"
#include "execute/limits.h"
#include "execute/merge.h"
#include "execute/report.h"
#include "io/artefact.h"
#include "robot_rpc/client.h"
#include "sim/simulated_robot.h"

namespace {

// The progress bar, on stderr only when it is a terminal, redrawn until every trial is done.
void ShowProgress(const std::atomic<int>& done, int n, const std::atomic<bool>& finished) {
  while (!finished.load()) {
    const int k = done.load();
    const int width = 40, filled = n > 0 ? width * k / n : width;
    std::fprintf(stderr, "\rexecute: [%s%s] %d/%d", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), k, n);
    std::fflush(stderr);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::fprintf(stderr, "\r%*s\r", 60, "");
}

double NonNegative(const fmp::Args& args, const std::string& name) {
  const double v = args.GetDouble(name);
  if (v < 0) fmp::UsageError("option --" + name + " expects a number >= 0, got '" + args.Get(name) + "'");
  return v;
}

fmp::execute::Mode ModeOf(const fmp::Args& args) {
  if (!args.Has("baseline")) return fmp::execute::Mode::kPlan;
  const std::string b = args.Get("baseline");
  if (b == "position") return fmp::execute::Mode::kPosition;
  if (b == "nominal-compliant") return fmp::execute::Mode::kNominalCompliant;
  fmp::UsageError("option --baseline expects position or nominal-compliant, got '" + b + "'");
}

// execute --merge SHARD...: the shards' traces joined (execute/merge.h), the merged trace to -o and
// the report of the merged trials on stdout, as the whole run would print them.
int Merge(const fmp::ToolSpec& spec, const fmp::Args& args) {
  for (const auto& o : spec.options)
    if (o.long_name != "merge" && o.long_name != "json" && args.Has(o.long_name))
      fmp::UsageError("option --" + o.long_name +
                      " does not apply to --merge (the shards' traces hold their run's options)");
  std::vector<fmp::execute::Shard> shards;
  for (const std::string& path : args.positional()) {
    shards.push_back({path, {}});
    fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_TRACE, &shards.back().trace);
  }
  const fmp::v1::Trace merged = fmp::execute::MergeShards(shards);
  if (args.output() != "-")
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(merged, fmp::io::Format::kBinary), true);
  const fmp::execute::Report report = fmp::execute::Summarize(merged);
  std::cout << (args.Has("json") ? fmp::execute::ReportJson(report) : fmp::execute::ReportText(report));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "execute";
  spec.summary = "Run motion commands in many sampled worlds and report how often they succeed.";
  spec.usage = "[options] COMMANDS --trials N [--seed S] [--first-trial K | --trial K] [-o TRACE] | --merge SHARD...";
  spec.description =
      "Task-execution (thesis 4.5.1) of the commands (cmd-gen) in N independent worlds drawn within\n"
      "the task's uncertainty times the plan's uncertainty scale (trial k's world seed is derived\n"
      "from S and k: the results do not depend on --threads). Prints the success rate with its Wilson\n"
      "95 % interval, the failure causes, the infeasible worlds (not counted), time to goal, peak\n"
      "force and the motion (plan arc) each failure started on; --json prints the same as JSON.\n"
      "-o writes the trace (every trial's summary, the time series of the first --keep trials) to a\n"
      "file; the report is on stdout, so -o - is a usage error. A run is refused before it starts\n"
      "(exit 2) when its trials could take more than --max-periods control periods or their kept\n"
      "series more than --max-trace-mb MiB (docs/EXECUTION.md \"Budgets\").\n"
      "--baseline position follows the same arcs position-controlled; --baseline nominal-compliant\n"
      "runs the commands of a free path (plan-synth --nominal) with compliance.\n"
      "--first-trial K --trials N runs trials K .. K+N-1 of the run (a shard); --merge joins the shards'\n"
      "traces into the whole run's (the same trace payload and report); --trial K reruns trial K alone,\n"
      "as in the whole run, and keeps its time series. docs/EXECUTION.md.";
  spec.min_positional = 1;
  spec.max_positional = -1;
  spec.has_output = true;
  spec.options = {
      {"trials", 0, "N", "the number of trials (worlds), >= 1", "100"},
      {"first-trial", 0, "K", "the index of the first trial: run trials K .. K+N-1 of the run (a shard; default 0)",
       ""},
      {"trial", 0, "K", "rerun trial K of the run alone, keeping its time series (not with --trials, --first-trial)",
       ""},
      {"merge", 0, "", "join the traces of shards (the positional arguments) into the whole run's trace and report",
       ""},
      {"seed", 0, "S", "the seed the worlds are derived from", "1"},
      {"threads", 0, "T", "worker threads, each with its own robot, >= 1", "2"},
      {"keep", 0, "K", "keep the time series of the first K trials in the trace", "10"},
      {"json", 0, "", "print the report as JSON", ""},
      {"baseline", 0, "KIND", "position or nominal-compliant instead of the plan's commands", ""},
      {"no-estimate", 0, "", "no Estimate-parameters (the contacts do not refine the world)", ""},
      {"translation-only", 0, "", "Estimate-parameters estimates the translation only, not the rotation", ""},
      {"nominal", 0, "", "every trial in the task's nominal world (no deviation)", ""},
      {"shape-errors", 0, "", "independent vertex deviations instead of rigid displacements", ""},
      {"uncertainty-scale", 0, "K", "draw the worlds at K times the task's bounds, not at the plan's scale", ""},
      {"goal-tolerance-mm", 0, "MM", "success tolerance, instead of the task's control.goal_tolerance_mm", ""},
      {"goal-tolerance-deg", 0, "DEG", "success tolerance, instead of the task's control.goal_tolerance_*", ""},
      {"robot", 0, "ADDRESS",
       "drive the robot served at ADDRESS (unix:PATH or tcp:HOST:PORT: robot-sim, or a real robot's driver) instead of "
       "the in-process simulator; exit 3 when it cannot connect, loses the connection or a call goes unanswered (the "
       "trace of the trials run so far is still written), 5 for a robot serving another task, 4 for another protocol "
       "version, 2 for another control period or a call the robot refused",
       ""},
      {"robot-timeout", 0, "S",
       "with --robot: a call unanswered for S seconds (at most 3600) means the robot stopped answering (default: two "
       "control periods)",
       ""},
      {"max-periods", 0, "N", "refuse a run whose trials could take more than N control periods in all (0: no limit)",
       "1e8"},
      {"max-trace-mb", 0, "MB",
       "refuse a run whose kept time series and summaries could take more than MB MiB (0: no limit)", "256"},
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    if (args.output_given() && args.output() == "-")
      fmp::UsageError("-o - would mix the binary trace with the report on stdout; write the trace to a file");
    if (args.Has("merge")) return Merge(spec, args);
    if (args.positional().size() != 1)
      fmp::UsageError("expected one COMMANDS file, got " + std::to_string(args.positional().size()) +
                      " (several traces are merged with --merge)");
    const std::string& path = args.positional()[0];
    fmp::execute::TrialRange range{0, int(args.GetInt("trials", 1, 100000000))};
    int keep = int(args.GetInt("keep", 0, 100000000));
    if (args.Has("trial")) {
      if (args.Has("trials") || args.Has("first-trial"))
        fmp::UsageError("option --trial runs one trial: not with --trials or --first-trial");
      range = {int(args.GetInt("trial", 0, 2147483646L)), 1};
      keep = range.first + 1;
    } else if (args.Has("first-trial")) {
      range.first = int(args.GetInt("first-trial", 0, 2147483647L - range.count));
    }
    const int trials = range.count;
    const long seed = args.GetInt("seed", 0, 2147483647L);
    const int threads = int(args.GetInt("threads", 1, 256));
    fmp::execute::Options options;
    options.mode = ModeOf(args);
    options.estimate = !args.Has("no-estimate");
    options.estimate_rotation = !args.Has("translation-only");
    options.nominal = args.Has("nominal");
    options.shape_errors = args.Has("shape-errors");

    auto tolerance = [&](const std::string& name) {
      const double v = args.GetDouble(name);
      if (!(v > 0) || !std::isfinite(v))
        fmp::UsageError("option --" + name + " expects a finite value > 0, got '" + args.Get(name) + "'");
      return v;
    };
    if (args.Has("uncertainty-scale")) {
      const double k = args.GetDouble("uncertainty-scale");
      if (!(k > 0) || !std::isfinite(k))
        fmp::UsageError("option --uncertainty-scale expects a finite factor > 0, got '" +
                        args.Get("uncertainty-scale") + "'");
      options.world_scale = k;
    }
    if (args.Has("goal-tolerance-mm")) options.goal_tolerance_mm = tolerance("goal-tolerance-mm");
    if (args.Has("goal-tolerance-deg"))
      options.goal_tolerance_rad = tolerance("goal-tolerance-deg") / 180 * M_PI;  // no overflow
    fmp::v1::Commands commands;
    const std::string commands_digest = fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_COMMANDS, &commands);
    const fmp::execute::Executor executor(commands, path, options);
    const fmp::io::TaskModel world_task = fmp::execute::WorldTask(commands, path, options.world_scale);
    fmp::execute::CheckOptions(options, world_task);
    fmp::execute::CheckRun(executor, path, trials, keep, NonNegative(args, "max-periods"),
                           NonNegative(args, "max-trace-mb"));
    // The trials' robots: in process, or (--robot ADDRESS) robot-sim or a real robot's driver over
    // Cap'n Proto (robot_rpc), which must serve world_task: the handshake compares its digest.
    fmp::execute::RobotFactory factory = [&world_task] {
      return std::make_unique<fmp::sim::InProcessTrialRobot>(world_task);
    };
    if (args.Has("robot")) {
      fmp::robot_rpc::ConnectOptions connect;
      if (args.Has("robot-timeout")) {
        connect.call_timeout_s = args.GetDouble("robot-timeout");
        if (!(connect.call_timeout_s > 0) || !(connect.call_timeout_s <= fmp::execute::kMaxRobotTimeoutS))
          fmp::UsageError("option --robot-timeout expects a time in (0, 3600] s, got '" + args.Get("robot-timeout") +
                          "'");
      }
      factory = fmp::robot_rpc::RemoteRobotFactory(args.Get("robot"), world_task, connect);
    } else if (args.Has("robot-timeout")) {
      fmp::UsageError("option --robot-timeout needs --robot");
    }

    std::atomic<int> done{0};
    std::atomic<bool> finished{false};
    std::thread progress;
    if (!args.quiet() && ::isatty(STDERR_FILENO))
      progress = std::thread(ShowProgress, std::cref(done), trials, std::cref(finished));
    std::vector<fmp::execute::TrialResult> results;
    std::shared_ptr<fmp::Error> robot_error;
    try {
      results =
          fmp::execute::RunTrials(executor, factory, range, std::uint64_t(seed), threads, keep, &done, &robot_error);
    } catch (...) {
      finished = true;
      if (progress.joinable()) progress.join();
      throw;
    }
    finished = true;
    if (progress.joinable()) progress.join();

    if (args.output() != "-") {
      fmp::v1::Trace trace = fmp::execute::MakeTrace(executor, results, std::uint64_t(seed), range.first);
      *trace.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_TRACE, spec.name, args.Effective());
      fmp::io::AddInput(trace.mutable_header(), "commands", fmp::v1::ARTEFACT_KIND_COMMANDS, path, commands_digest);
      fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(trace, fmp::io::Format::kBinary), true);
    }
    // The robot failed (--robot: connection lost, no answer): that trial was stopped and no other
    // started; the trace of the trials run so far is written, nothing on stdout, the robot's error.
    if (robot_error) {
      const int run = int(results.size());
      throw fmp::Error(robot_error->code(), robot_error->file(),
                       std::string(robot_error->what()) + " (trial " + std::to_string(range.first + run - 1) +
                           " stopped; " + std::to_string(run) + " of " + std::to_string(trials) + " trials run" +
                           (args.output() != "-" ? ", their trace written to " + args.output() : "") + ")");
    }
    const fmp::execute::Report report = fmp::execute::Summarize(executor, results);
    std::cout << (args.Has("json") ? fmp::execute::ReportJson(report) : fmp::execute::ReportText(report));
    return 0;
  });
}
