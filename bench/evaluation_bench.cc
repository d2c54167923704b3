// The cost of motion evaluation (thesis 4.3.1): per Configuration-Evaluation (median,
// p95) on the configurations Arc-Evaluation visits, per Arc-Evaluation, and the time to evaluate
// every Cf-arc of every sample's graph, in thread CPU time. One thread; every sample of samples/ with its own
// uncertainties; the best of --repeat runs for the totals. Prints a Markdown table.
//
//   evaluation-bench SAMPLES_DIR [--repeat N]
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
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
  double arc_median_us = 0, arc_p95_us = 0, all_arcs_s = 0;
  int ambiguous = 0, guarded = 0, compliant = 0;
};

Row Measure(const std::string& name, const std::string& path, int repeat) {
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
  std::vector<double> per_config;
  double best_total = INFINITY;
  for (int r = 0; r < repeat; ++r) {
    std::vector<double> times;
    auto start = Clock::now();
    for (const auto& cmd : commands) {
      auto t0 = Clock::now();
      fmp::planning::ConfigurationVerdict v = ev.ConfigurationEvaluation(cmd.c, cmd.v_t);
      auto t1 = Clock::now();
      times.push_back(Seconds(t0, t1) * 1e6);
      if (v.situations.size() > 1000000) std::abort();  // keep v alive
    }
    double total = Seconds(start, Clock::now());
    if (total < best_total) best_total = total, per_config = times;
  }
  row.configs = static_cast<long>(commands.size());
  row.config_median_us = Quantile(per_config, 0.5);
  row.config_p95_us = Quantile(per_config, 0.95);
  row.configs_per_s = commands.size() / best_total;

  std::vector<double> per_arc;
  double best_arcs = INFINITY;
  for (int r = 0; r < repeat; ++r) {
    std::vector<double> times;
    int amb = 0, gua = 0, com = 0;
    auto start = Clock::now();
    for (const auto& arc : arcs) {
      auto t0 = Clock::now();
      fmp::planning::ArcVerdict v = ev.ArcEvaluation(arc);
      times.push_back(Seconds(t0, Clock::now()) * 1e6);
      amb += v.label == fmp::planning::Label::kAmbiguous;
      gua += v.label == fmp::planning::Label::kGuarded;
      com += v.label == fmp::planning::Label::kCompliant;
    }
    double total = Seconds(start, Clock::now());
    if (total < best_arcs) best_arcs = total, per_arc = times, row.ambiguous = amb, row.guarded = gua, row.compliant = com;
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
  std::printf("| sample | Cf-arcs | configurations | Configuration-Evaluation median / p95 (us) | configurations/s | "
              "Arc-Evaluation median / p95 (us) | all Cf-arcs (s) | AMBIGUOUS / GUARDED / COMPLIANT |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
  double all = 0;
  long configs = 0;
  double config_time = 0;
  for (const std::string& s : samples) {
    Row r = Measure(s, std::string(argv[1]) + "/" + s + "/task.txtpb", repeat);
    all += r.all_arcs_s;
    configs += r.configs;
    config_time += r.configs / r.configs_per_s;
    std::printf("| %s | %d | %ld | %.2f / %.2f | %.0f | %.0f / %.0f | %.3f | %d / %d / %d |\n", r.sample.c_str(), r.cf_arcs,
                r.configs, r.config_median_us, r.config_p95_us, r.configs_per_s, r.arc_median_us, r.arc_p95_us,
                r.all_arcs_s, r.ambiguous, r.guarded, r.compliant);
  }
  std::printf("| all | | %ld | | %.0f | | %.3f | |\n", configs, configs / config_time, all);
  return 0;
}
