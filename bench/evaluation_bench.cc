// The cost of motion evaluation (thesis 4.3.1): per Configuration-Evaluation (median, p95) on the
// configurations Arc-Evaluation visits, per Arc-Evaluation, and the time to evaluate every Cf-arc of
// every sample's graph, in thread CPU time. One thread; every sample of samples/ with its own
// uncertainties; the best of --repeat runs for the totals. Prints a Markdown table.
//
// The clocks time batches, not calls: the rates and totals come from one clock reading before and
// one after the whole set (a thread CPU clock costs about 1 us a reading here, as much as a cheap
// evaluation); the per-call medians and 95th percentiles from a separate pass timing each call,
// less the clock's own cost (the median of back-to-back readings, printed).
//
//   evaluation-bench SAMPLES_DIR [--repeat N]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "cspace/decompose.h"
#include "cspace/query.h"
#include "graph/build.h"
#include "io/task.h"
#include "planning/evaluation.h"

namespace {

// Thread CPU time: the machine is shared, and the target is per core.
struct Clock {
  using time_point = double;
  static double now() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }
};

double Seconds(double a, double b) { return b - a; }

// What one pair of readings of the clock costs, s: the median over many back-to-back pairs.
double ClockCost() {
  std::vector<double> pairs;
  for (int k = 0; k < 20000; ++k) {
    const double t0 = Clock::now();
    pairs.push_back(Clock::now() - t0);
  }
  std::nth_element(pairs.begin(), pairs.begin() + pairs.size() / 2, pairs.end());
  return pairs[pairs.size() / 2];
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

struct Row {
  std::string sample;
  int cf_arcs = 0;
  long configs = 0;
  double config_median_us = 0, config_p95_us = 0, configs_per_s = 0;
  double timed_configs_per_s = 0;  // from the per-call pass, its clock cost subtracted
  double arc_median_us = 0, arc_p95_us = 0, all_arcs_s = 0;
  int ambiguous = 0, guarded = 0, compliant = 0;
};

Row Measure(const std::string& name, const std::string& path, int repeat, double clock_cost) {
  fmp::io::TaskModel task = fmp::io::LoadTask(path);
  fmp::v1::CSpace cs = fmp::cspace::BuildCSpace(task);
  fmp::cspace::CSpaceIndex index(cs, path);
  fmp::v1::Graph graph = fmp::graph::BuildGraph(index);
  fmp::planning::Evaluator ev(index.model(), fmp::uncertainty::Bounds::FromTask(task));
  const double rho = ev.bounds().rho_mm_per_rad;
  Row row;
  row.sample = name;
  const fmp::graph::SubGraphIndex cf(index, graph.cf(), fmp::graph::Space::kFree, /*lengths=*/false);
  row.cf_arcs = cf.num_arcs();
  std::vector<fmp::graph::CellArc> arcs;
  for (int a = 0; a < cf.num_arcs(); ++a) arcs.push_back(cf.ArcOf(a));

  // Configuration-Evaluation on the configurations of every Cf-arc, eps_pr apart (as Arc-Evaluation
  // spaces them), v_t the arc's tangent.
  std::vector<fmp::planning::Command> commands;
  const double step = std::max(ev.bounds().eps_pr_mm, 1e-3);
  for (const auto& arc : arcs) {
    int n = std::max(1, static_cast<int>(std::ceil(fmp::graph::ArcLength(index.model(), arc, rho) / step)));
    for (int k = 0; k <= n; ++k) {
      fmp::graph::Config c = fmp::graph::AtArc(index.model(), arc, double(k) / n);
      commands.push_back({{c.x, c.y, c.phi}, fmp::planning::ArcTangent(index.model(), arc, double(k) / n, rho)});
    }
  }
  // The rate: one clock pair around the whole set, best of `repeat`.
  double best_total = INFINITY;
  for (int r = 0; r < repeat; ++r) {
    const double start = Clock::now();
    size_t kept = 0;
    for (const auto& cmd : commands) kept += ev.ConfigurationEvaluation(cmd.c, cmd.v_t).situations.size();
    const double total = Seconds(start, Clock::now());
    if (kept > (size_t{1} << 60)) std::abort();  // keep the verdicts alive
    best_total = std::min(best_total, total);
  }
  // The per-call distribution: each call timed, the clock's own cost taken off.
  std::vector<double> per_config;
  double timed_total = 0;
  for (const auto& cmd : commands) {
    const double t0 = Clock::now();
    fmp::planning::ConfigurationVerdict v = ev.ConfigurationEvaluation(cmd.c, cmd.v_t);
    const double t = std::max(0.0, Seconds(t0, Clock::now()) - clock_cost);
    if (v.situations.size() > 1000000) std::abort();  // keep v alive
    per_config.push_back(t * 1e6);
    timed_total += t;
  }
  row.configs = static_cast<long>(commands.size());
  row.config_median_us = Quantile(per_config, 0.5);
  row.config_p95_us = Quantile(per_config, 0.95);
  row.configs_per_s = commands.size() / best_total;
  row.timed_configs_per_s = timed_total > 0 ? commands.size() / timed_total : 0;

  double best_arcs = INFINITY;
  for (int r = 0; r < repeat; ++r) {
    int amb = 0, gua = 0, com = 0;
    const double start = Clock::now();
    for (const auto& arc : arcs) {
      fmp::planning::ArcVerdict v = ev.ArcEvaluation(arc);
      amb += v.label == fmp::planning::Label::kAmbiguous;
      gua += v.label == fmp::planning::Label::kGuarded;
      com += v.label == fmp::planning::Label::kCompliant;
    }
    const double total = Seconds(start, Clock::now());
    if (total < best_arcs) best_arcs = total, row.ambiguous = amb, row.guarded = gua, row.compliant = com;
  }
  std::vector<double> per_arc;
  for (const auto& arc : arcs) {
    const double t0 = Clock::now();
    fmp::planning::ArcVerdict v = ev.ArcEvaluation(arc);
    per_arc.push_back(std::max(0.0, Seconds(t0, Clock::now()) - clock_cost) * 1e6);
    if (v.configurations < 0) std::abort();
  }
  row.arc_median_us = Quantile(per_arc, 0.5);
  row.arc_p95_us = Quantile(per_arc, 0.95);
  row.all_arcs_s = best_arcs;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: evaluation-bench SAMPLES_DIR [--repeat N]\n");
    return 1;
  }
  int repeat = 3;
  if (argc == 4 && std::string(argv[2]) == "--repeat") repeat = std::max(1, std::atoi(argv[3]));
  std::vector<std::string> samples;
  for (const auto& e : std::filesystem::directory_iterator(argv[1]))
    if (std::filesystem::exists(e.path() / "task.txtpb")) samples.push_back(e.path().filename().string());
  std::sort(samples.begin(), samples.end());
  const double clock_cost = ClockCost();
  std::printf("Thread CPU clock: %.3f us per pair of readings (subtracted from the per-call times).\n\n",
              clock_cost * 1e6);
  std::printf(
      "| sample | Cf-arcs | configurations | Configuration-Evaluation median / p95 (us) | configurations/s | "
      "configurations/s timed per call | Arc-Evaluation median / p95 (us) | all Cf-arcs (s) | "
      "AMBIGUOUS / GUARDED / COMPLIANT |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
  double all = 0;
  long configs = 0;
  double config_time = 0, timed_time = 0;
  for (const std::string& s : samples) {
    Row r = Measure(s, std::string(argv[1]) + "/" + s + "/task.txtpb", repeat, clock_cost);
    all += r.all_arcs_s;
    configs += r.configs;
    config_time += r.configs / r.configs_per_s;
    timed_time += r.timed_configs_per_s > 0 ? r.configs / r.timed_configs_per_s : 0;
    std::printf("| %s | %d | %ld | %.2f / %.2f | %.0f | %.0f | %.0f / %.0f | %.3f | %d / %d / %d |\n", r.sample.c_str(),
                r.cf_arcs, r.configs, r.config_median_us, r.config_p95_us, r.configs_per_s, r.timed_configs_per_s,
                r.arc_median_us, r.arc_p95_us, r.all_arcs_s, r.ambiguous, r.guarded, r.compliant);
  }
  std::printf("| all | | %ld | | %.0f | %.0f | | %.3f | |\n", configs, configs / config_time,
              timed_time > 0 ? configs / timed_time : 0, all);
  return 0;
}
