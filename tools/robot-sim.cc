// robot-sim TASK --listen ADDRESS [--seed S]: the simulated robot (src/sim) served as Cap'n
// Proto messages on a socket (proto/robot.capnp; robot_rpc/server.h, docs/ROBOT-RPC.md), so that execute --robot
// ADDRESS drives it across a process boundary, as it would a driver for a real robot.
#include <cmath>
#include <csignal>
#include <iostream>

#include "common/cli.h"
#include "io/task.h"
#include "io/task_ranges.h"
#include "robot_rpc/address.h"
#include "robot_rpc/server.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "robot-sim";
  spec.summary = "Serve the simulated robot of a task over a socket (Cap'n Proto messages).";
  spec.usage = "[options] TASK --listen ADDRESS";
  spec.description =
      "ADDRESS is unix:PATH or tcp:HOST:PORT (tcp:127.0.0.1:0 picks a free port). Once listening,\n"
      "prints `robot-sim: listening on ADDRESS` (the address as bound) on stderr (unless --quiet);\n"
      "serves until SIGTERM or SIGINT, then exits 0 and removes its Unix socket. Every client\n"
      "that shakes hands with the task's digest and control period gets a robot of its own: each\n"
      "Reset draws the trial's world (the world execute draws in process for the same trial), and\n"
      "a trial runs as in sim::InProcessTrialRobot. --seed S adds S to every trial's world seed\n"
      "(0: the very worlds of the in-process robot; the nominal world takes no seed). Protocol,\n"
      "timeouts and faults: docs/ROBOT-RPC.md.\n"
      "Exit codes: 0 on SIGTERM or SIGINT, 1 for a bad --listen address or --seed, 3 when it\n"
      "cannot listen (a live server or a file that is not a socket at the path, a port in use).";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.options = {
      {"listen", 0, "ADDRESS", "where to listen: unix:PATH or tcp:HOST:PORT (required)", ""},
      {"seed", 0, "S", "added to every trial's world seed", "0"},
      {"uncertainty-scale", 0, "K",
       "serve worlds drawn at the task's uncertainty times K (as plan-synth and execute --uncertainty-scale; the "
       "handshake's task digest names the scaled task)",
       "1"},
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    if (!args.Has("listen")) fmp::UsageError("--listen ADDRESS is required");
    std::string address = args.Get("listen");
    fmp::robot_rpc::ParseAddress(address);  // a bad address is a usage error before the task is read
    fmp::robot_rpc::ServerOptions options;
    options.seed_offset = static_cast<std::uint64_t>(args.GetInt("seed", 0, 9223372036854775807L));
    options.verbose = args.verbose();
    double scale = 1;
    if (args.Has("uncertainty-scale")) {
      scale = args.GetDouble("uncertainty-scale");
      if (!(scale > 0) || !std::isfinite(scale))
        fmp::UsageError("option --uncertainty-scale expects a finite factor > 0, got '" +
                        args.Get("uncertainty-scale") + "'");
    }
    fmp::io::TaskModel task = fmp::io::LoadTask(args.positional()[0]);
    fmp::io::CheckUncertaintyScale(task, scale, "--uncertainty-scale");
    task = fmp::io::ScaleUncertainty(task, scale);
    std::signal(SIGPIPE, SIG_IGN);
    fmp::robot_rpc::ServeUntilSignal(task, address, options, [&](const std::string& bound) {
      if (!args.quiet())
        std::cerr << spec.name << ": listening on " << bound << " (task " << fmp::robot_rpc::TaskDigest(task)
                  << ", period " << fmp::robot_rpc::TaskPeriod(task) << " s)" << std::endl;
    });
    if (args.verbose()) std::cerr << spec.name << ": stopped\n";
    return 0;
  });
}
