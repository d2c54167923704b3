// robot-rpc-bench: the control round trip over the robot protocol (target:
// ample room inside the 32 ms control period).
//
//   robot-rpc-bench [TASK] [--robot-sim PATH] [--trials N] [--seed S]
//
// Starts robot-sim (default: beside this program) on a Unix socket (with the shared lane, then
// without it: docs/ROBOT-RPC.md "The shared lane") and on tcp 127.0.0.1 (port 0), one after the other, and drives N
// trials of 300 periods each (world seeds S, S+1, ...) of TASK (default samples/peg-in-hole) with the proportional law
// of the robot_rpc tests (from above and beside the hole onto the block and into it: free motion and contact). Each
// period's round trip is timed in wall time (what the control loop waits for): `step` (command + read in one call) and,
// separately, `command` then `read` (two calls). The same periods in process give the simulation's own share. Prints
// one Markdown table: median, 99th percentile and maximum in microseconds, and the 99th percentile as a share of the
// control period.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "io/task.h"
#include "robot_rpc/client.h"
#include "robot_rpc/server.h"
#include "sim/simulated_robot.h"

extern char** environ;

namespace {

using namespace fmp;
using Clock = std::chrono::steady_clock;

constexpr int kPeriodsPerTrial = 300;

std::array<double, 3> Policy(const sim::TrialWorld& world, const sim::Measured& m) {
  double dx = world.goal.x - m.config[0], dy = world.goal.y - 3.0 - m.config[1];
  double scale = std::min(1.0, 10.0 / std::max(1e-9, std::hypot(2 * dx, 2 * dy)));
  return {2 * dx * scale, 2 * dy * scale, 2 * (world.goal.phi_rad - m.config[2])};
}

sim::TrialSpec Spec(std::uint64_t seed) {
  sim::TrialSpec spec;
  spec.world_seed = seed;
  spec.real_start = {25, 40, 0.02};
  return spec;
}

// Runs the trials, timing `period` (one control period: returns the new measurement).
std::vector<double> TimeTrials(sim::TrialRobot& robot, int trials, std::uint64_t seed,
                               const std::function<sim::Measured(const std::array<double, 3>&)>& period) {
  std::vector<double> us;
  for (int t = 0; t < trials; ++t) {
    sim::TrialWorld world = robot.Reset(Spec(seed + t));
    sim::Measured m = robot.Read();
    for (int k = 0; k < kPeriodsPerTrial; ++k) {
      auto start = Clock::now();
      m = period(Policy(world, m));
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    }
  }
  return us;
}

struct Row {
  std::string transport, calls;
  std::vector<double> us;
};

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(std::ceil(q * v.size())) - 1;
  return v[std::min(i, v.size() - 1)];
}

// robot-sim in a child process; its ready line gives the address as bound.
struct RobotSim {
  pid_t pid = -1;
  std::string address;
  RobotSim(const std::string& exe, const std::string& task, const std::string& listen) {
    int fds[2];
    if (pipe(fds) != 0) std::exit(3);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<std::string> args = {exe, task, "--listen", listen};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
      std::fprintf(stderr, "robot-rpc-bench: error: %s: cannot start it\n", exe.c_str());
      std::exit(3);
    }
    close(fds[1]);
    std::string line;
    char c;
    while (read(fds[0], &c, 1) == 1 && c != '\n') line.push_back(c);
    close(fds[0]);
    std::size_t at = line.find("listening on ");
    if (at == std::string::npos) {
      std::fprintf(stderr, "robot-rpc-bench: error: robot-sim did not start: %s\n", line.c_str());
      std::exit(3);
    }
    address = line.substr(at + 13, line.find(' ', at + 13) - at - 13);
  }
  ~RobotSim() {
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
};

void Measure(const std::string& exe, const io::TaskModel& task, const std::string& listen, const std::string& transport,
             int trials, std::uint64_t seed, std::vector<Row>& rows, bool shared_lane = true) {
  RobotSim server(exe, task.path, listen);
  robot_rpc::ConnectOptions options;
  options.shared_lane = shared_lane;
  robot_rpc::RemoteTrialRobot robot(server.address, robot_rpc::TaskDigest(task), robot_rpc::TaskPeriod(task), options);
  rows.push_back(
      {transport, "step (command + read + truth)", TimeTrials(robot, trials, seed, [&](const std::array<double, 3>& v) {
         return robot.Step({v, {}}).measured;
       })});
  rows.push_back({transport, "command, then read", TimeTrials(robot, trials, seed, [&](const std::array<double, 3>& v) {
                    robot.Command({v, {}});
                    return robot.Read();
                  })});
}

}  // namespace

int main(int argc, char** argv) {
  std::string task_path = std::string(FMP_SOURCE_DIR) + "/samples/peg-in-hole/task.txtpb";
  std::string self(4096, '\0');
  ssize_t n = readlink("/proc/self/exe", self.data(), self.size());
  self.resize(n > 0 ? n : 0);
  std::string exe = self.substr(0, self.rfind('/') + 1) + "robot-sim";
  int trials = 10;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--robot-sim" && i + 1 < argc)
      exe = argv[++i];
    else if (a == "--trials" && i + 1 < argc)
      trials = std::atoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!a.empty() && a[0] != '-')
      task_path = a;
    else {
      std::fprintf(stderr, "usage: robot-rpc-bench [TASK] [--robot-sim PATH] [--trials N] [--seed S]\n");
      return 1;
    }
  }
  if (trials < 1) trials = 1;
  io::TaskModel task = io::LoadTask(task_path);
  double period = robot_rpc::TaskPeriod(task);
  std::vector<Row> rows;
  {
    sim::InProcessTrialRobot local(task);
    rows.push_back(
        {"in process", "command, then read", TimeTrials(local, trials, seed, [&](const std::array<double, 3>& v) {
           local.Command({v, {}});
           return local.Read();
         })});
  }
  char dir[] = "/tmp/robot-rpc-bench.XXXXXX";
  if (!mkdtemp(dir)) return 3;
  Measure(exe, task, std::string("unix:") + dir + "/robot.sock", "unix socket, shared lane", trials, seed, rows);
  Measure(exe, task, std::string("unix:") + dir + "/robot.sock", "unix socket, no lane", trials, seed, rows,
          /*shared_lane=*/false);
  rmdir(dir);
  Measure(exe, task, "tcp:127.0.0.1:0", "tcp 127.0.0.1", trials, seed, rows);

  std::printf(
      "Control round trip, %s: %d trials x %d periods (world seeds %llu..%llu), wall time, "
      "one client; control period %.0f ms.\n\n",
      task.proto.name().c_str(), trials, kPeriodsPerTrial, static_cast<unsigned long long>(seed),
      static_cast<unsigned long long>(seed + trials - 1), period * 1e3);
  std::printf("| transport | calls per period | periods | median (us) | p99 (us) | max (us) | p99 / period |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %s | %s | %zu | %.1f | %.1f | %.1f | %.2f %% |\n", r.transport.c_str(), r.calls.c_str(), r.us.size(),
                Quantile(r.us, 0.5), Quantile(r.us, 0.99), *std::max_element(r.us.begin(), r.us.end()),
                100 * Quantile(r.us, 0.99) * 1e-6 / period);
  return 0;
}
