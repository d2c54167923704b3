// Dijkstra with removable arcs, checked against a brute-force search (Floyd-Warshall) on small
// random graphs.
#include "graph/search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace fmp::graph {
namespace {

struct TestArc {
  int from, to;
  double cost;
};

std::vector<TestArc> RandomArcs(std::mt19937& rng, int n, int m) {
  std::uniform_int_distribution<int> node(0, n - 1);
  std::uniform_real_distribution<double> cost(0.1, 10.0);
  std::vector<TestArc> arcs;
  for (int k = 0; k < m; ++k) {
    const int from = node(rng), to = node(rng);
    arcs.push_back({from, to, cost(rng)});
  }
  return arcs;
}

EdgeList ListOf(int n, const std::vector<TestArc>& arcs) {
  EdgeList g(n);
  for (const TestArc& a : arcs) g.AddArc(a.from, a.to, a.cost);
  return g;
}

// All-pairs shortest distances over the arcs not removed.
std::vector<std::vector<double>> FloydWarshall(int n, const std::vector<TestArc>& arcs,
                                               const std::vector<bool>& removed) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, inf));
  for (int i = 0; i < n; ++i) d[i][i] = 0;
  for (size_t a = 0; a < arcs.size(); ++a) {
    if (removed[a]) continue;
    int u = arcs[a].from, v = arcs[a].to;
    d[u][v] = std::min(d[u][v], arcs[a].cost);
    d[v][u] = std::min(d[v][u], arcs[a].cost);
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
    const std::vector<TestArc> arcs = RandomArcs(rng, n, n + trial % 20);
    const EdgeList g = ListOf(n, arcs);
    SearchGraph<EdgeList> search(g);
    std::vector<bool> removed(arcs.size(), false);
    std::bernoulli_distribution drop(0.2);
    for (int a = 0; a < static_cast<int>(arcs.size()); ++a)
      if (drop(rng)) {
        removed[a] = true;
        search.RemoveArc(a);
      }
    auto d = FloydWarshall(n, arcs, removed);
    std::uniform_int_distribution<int> node(0, n - 1);
    std::uniform_real_distribution<double> extra(0.0, 3.0);
    std::vector<std::pair<int, double>> sources = {{node(rng), extra(rng)}, {node(rng), extra(rng)}};
    std::vector<std::pair<int, double>> targets = {{node(rng), extra(rng)}, {node(rng), extra(rng)}};
    double best = std::numeric_limits<double>::infinity();
    for (auto [s, cs] : sources)
      for (auto [t, ct] : targets) best = std::min(best, cs + d[s][t] + ct);
    SearchResult r = search.ShortestPath(sources, targets);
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
      const TestArc& a = arcs[r.arcs[k]];
      EXPECT_FALSE(removed[r.arcs[k]]);
      int from = r.forward[k] ? a.from : a.to, to = r.forward[k] ? a.to : a.from;
      EXPECT_EQ(from, r.nodes[k]);
      EXPECT_EQ(to, r.nodes[k + 1]);
      walked += a.cost;
    }
    EXPECT_NEAR(walked, r.cost, 1e-9) << "trial " << trial;
  }
}

TEST(SearchGraphTest, ComponentsFollowRemainingArcs) {
  EdgeList g(4);
  g.AddArc(0, 1, 1);
  g.AddArc(1, 2, 1);
  g.AddArc(2, 3, 1);
  SearchGraph<EdgeList> search(g);
  EXPECT_EQ(search.Components(), (std::vector<int>{0, 0, 0, 0}));
  search.RemoveArc(1);
  EXPECT_EQ(search.Components(), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_FALSE(search.ShortestPath({{0, 0}}, {{3, 0}}).found);
}

}  // namespace
}  // namespace fmp::graph
