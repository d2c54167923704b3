// sim-bench: simulated control periods per second on peg-in-hole insertions (target: a full
// insertion of ~300 control periods in under 5 ms).
//
//   sim-bench [TASK] [--worlds N] [--seed S] [--repeats R]
//
// For each of N sampled worlds (seeds S, S+1, ...) of TASK (default samples/peg-in-hole) the peg
// starts 1 mm above the hole's mouth, off the hole's axis by 3 mm and turned by 0.02 rad, and is
// driven for 300 periods by a simple compliant law in the real frame (down at the task's nominal
// speed, toward the hole's axis and back to the goal orientation), through contact with the
// block's top, the fall into the hole, sliding down its wall, to the hole's bottom. Each insertion
// is timed R times in thread CPU time (the best is kept; one thread). Prints one Markdown table.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/task.h"
#include "sim/physics.h"
#include "sim/world.h"

namespace {

using namespace fmp;

// CPU time of this thread (s): the machines are shared, so wall time would time the neighbours.
double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Run {
  int periods = 0, contact_periods = 0, sub_steps = 0, events = 0;
  double seconds = 0;
  double final_dy = 0;
  double max_depth = 0;
  bool stalled = false;
};

Run Insert(const sim::World& w, double speed) {
  sim::QuasiStatic physics(w);
  geometry::Pose goal = w.goal;
  // The hole's axis turned with the block (its rigid displacement).
  double beta = w.goal_object >= 0 ? w.static_motion[w.goal_object].phi_rad : 0;
  geometry::Vec2 start = geometry::Vec2{goal.x, goal.y} + geometry::Rotate(beta, {3.0, 30.0});
  geometry::Pose p{start.x, start.y, goal.phi_rad + 0.01};
  Run r;
  double t0 = CpuSeconds();
  for (int k = 0; k < 300; ++k) {
    double rho = w.rho_mm_per_rad;
    geometry::Vec2 d = geometry::Rotate(-beta, {p.x - goal.x, p.y - goal.y});
    // Above the mouth: toward the axis; inside the hole: against its left wall, sliding down.
    double lateral = d.y > 28.5 ? -std::copysign(std::min(2.0, 4 * std::fabs(d.x)), d.x) : -1.0;
    geometry::Vec2 v = geometry::Rotate(beta, {lateral, -speed});
    sim::Vec3 vc{v.x, v.y, rho * 20.0 * (goal.phi_rad - p.phi_rad)};
    sim::Advance a = physics.Run(p, vc, w.period_s);
    p = a.pose;
    ++r.periods;
    r.stalled = r.stalled || a.stalled;
    r.sub_steps += a.sub_steps;
    r.events += a.events;
    r.max_depth = std::max(r.max_depth, a.max_depth_mm);
    if (a.response.kind != sim::MotionKind::kFree) ++r.contact_periods;
  }
  r.seconds = CpuSeconds() - t0;
  r.final_dy = geometry::Rotate(-beta, {p.x - goal.x, p.y - goal.y}).y;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string task_path = std::string(FMP_SOURCE_DIR) + "/samples/peg-in-hole/task.txtpb";
  int worlds = 20, repeats = 5;
  unsigned long long seed = 1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--worlds" && i + 1 < argc)
      worlds = std::atoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::atoi(argv[++i]);
    else if (!a.empty() && a[0] != '-')
      task_path = a;
    else {
      std::fprintf(stderr, "sim-bench: error: unknown option '%s'\n", a.c_str());
      return 2;
    }
  }
  io::TaskModel task = io::LoadTask(task_path);
  double speed = task.proto.control().nominal_speed_mm_s() > 0 ? task.proto.control().nominal_speed_mm_s() : 5.0;
  std::printf(
      "| seed | periods | in contact | sub-steps | events | end above goal along the axis (mm) | max depth (mm) | "
      "stalled | best of %d (ms) | periods/s |\n",
      repeats);
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  double total_s = 0, worst_ms = 0;
  long total_periods = 0;
  for (int i = 0; i < worlds; ++i) {
    sim::World w = sim::SampleWorld(task, seed + i);
    Run best;
    best.seconds = INFINITY;
    for (int k = 0; k < repeats; ++k) {
      Run r = Insert(w, speed);
      if (r.seconds < best.seconds) best = r;
    }
    total_s += best.seconds;
    total_periods += best.periods;
    worst_ms = std::max(worst_ms, 1e3 * best.seconds);
    std::printf("| %llu | %d | %d | %d | %d | %.6f | %.2g | %s | %.3f | %.0f |\n", seed + i, best.periods,
                best.contact_periods, best.sub_steps, best.events, best.final_dy, best.max_depth,
                best.stalled ? "yes" : "no", 1e3 * best.seconds, best.periods / best.seconds);
  }
  std::printf("\nmean insertion %.3f ms, worst %.3f ms, %.0f periods/s over %d worlds\n", 1e3 * total_s / worlds,
              worst_ms, total_periods / total_s, worlds);
  return 0;
}
