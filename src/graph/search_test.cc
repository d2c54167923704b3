// Dijkstra with removable arcs, checked against a brute-force search (Floyd-Warshall) on small
// random graphs.
#include "graph/search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace fmp::graph {
namespace {

fmp::v1::SubGraph RandomGraph(std::mt19937& rng, int n, int m) {
  fmp::v1::SubGraph g;
  for (int i = 0; i < n; ++i) g.add_nodes();
  std::uniform_int_distribution<int> node(0, n - 1);
  std::uniform_real_distribution<double> cost(0.1, 10.0);
  for (int k = 0; k < m; ++k) {
    auto* a = g.add_arcs();
    a->set_from(node(rng));
    a->set_to(node(rng));
    a->set_cost(cost(rng));
  }
  return g;
}

// All-pairs shortest distances over the arcs not removed.
std::vector<std::vector<double>> FloydWarshall(const fmp::v1::SubGraph& g, const std::vector<bool>& removed) {
  const int n = g.nodes_size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, inf));
  for (int i = 0; i < n; ++i) d[i][i] = 0;
  for (int a = 0; a < g.arcs_size(); ++a) {
    if (removed[a]) continue;
    int u = g.arcs(a).from(), v = g.arcs(a).to();
    d[u][v] = std::min(d[u][v], g.arcs(a).cost());
    d[v][u] = std::min(d[v][u], g.arcs(a).cost());
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
  return d;
}

TEST(SearchGraphTest, MatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(20261214);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 12;
    fmp::v1::SubGraph g = RandomGraph(rng, n, n + trial % 20);
    SearchGraph search(g);
    std::vector<bool> removed(g.arcs_size(), false);
    std::bernoulli_distribution drop(0.2);
    for (int a = 0; a < g.arcs_size(); ++a)
      if (drop(rng)) {
        removed[a] = true;
        search.RemoveArc(a);
      }
    auto d = FloydWarshall(g, removed);
    std::uniform_int_distribution<int> node(0, n - 1);
    std::uniform_real_distribution<double> extra(0.0, 3.0);
    std::vector<std::pair<int, double>> sources = {{node(rng), extra(rng)}, {node(rng), extra(rng)}};
    std::vector<std::pair<int, double>> targets = {{node(rng), extra(rng)}, {node(rng), extra(rng)}};
    double best = std::numeric_limits<double>::infinity();
    for (auto [s, cs] : sources)
      for (auto [t, ct] : targets) best = std::min(best, cs + d[s][t] + ct);
    SearchGraph::Result r = search.ShortestPath(sources, targets);
    if (std::isinf(best)) {
      EXPECT_FALSE(r.found) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(r.found) << "trial " << trial;
    EXPECT_NEAR(r.cost, best, 1e-9) << "trial " << trial;
    // The reported path is a real walk over arcs that were not removed, with the reported cost.
    double walked = sources[r.source].second + targets[r.target].second;
    ASSERT_EQ(r.nodes.front(), sources[r.source].first);
    ASSERT_EQ(r.nodes.back(), targets[r.target].first);
    for (size_t k = 0; k < r.arcs.size(); ++k) {
      const auto& a = g.arcs(r.arcs[k]);
      EXPECT_FALSE(removed[r.arcs[k]]);
      int from = r.forward[k] ? a.from() : a.to(), to = r.forward[k] ? a.to() : a.from();
      EXPECT_EQ(from, r.nodes[k]);
      EXPECT_EQ(to, r.nodes[k + 1]);
      walked += a.cost();
    }
    EXPECT_NEAR(walked, r.cost, 1e-9) << "trial " << trial;
  }
}

TEST(SearchGraphTest, ComponentsFollowRemainingArcs) {
  fmp::v1::SubGraph g;
  for (int i = 0; i < 4; ++i) g.add_nodes();
  auto arc = [&](int u, int v) {
    auto* a = g.add_arcs();
    a->set_from(u);
    a->set_to(v);
    a->set_cost(1);
  };
  arc(0, 1);
  arc(1, 2);
  arc(2, 3);
  SearchGraph search(g);
  EXPECT_EQ(search.Components(), (std::vector<int>{0, 0, 0, 0}));
  search.RemoveArc(1);
  EXPECT_EQ(search.Components(), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_FALSE(search.ShortestPath({{0, 0}}, {{3, 0}}).found);
}

}  // namespace
}  // namespace fmp::graph
