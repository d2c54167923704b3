#include "graph/search.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace fmp::graph {

SearchGraph::SearchGraph(const fmp::v1::SubGraph& g) : adj_(g.nodes_size()), removed_(g.arcs_size(), false) {
  for (int a = 0; a < g.arcs_size(); ++a) {
    const auto& arc = g.arcs(a);
    adj_[arc.from()].push_back({arc.to(), a, arc.cost(), true});
    adj_[arc.to()].push_back({arc.from(), a, arc.cost(), false});
  }
}

SearchGraph::Result SearchGraph::ShortestPath(const std::vector<std::pair<int, double>>& sources,
                                              const std::vector<std::pair<int, double>>& targets) const {
  const int n = num_nodes();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, inf);
  std::vector<int> prev_edge_node(n, -1), prev_arc(n, -1), origin(n, -1);
  std::vector<bool> prev_forward(n, false);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int i = 0; i < static_cast<int>(sources.size()); ++i) {
    auto [node, cost] = sources[i];
    if (cost < dist[node] || (cost == dist[node] && i < origin[node])) {
      dist[node] = cost;
      origin[node] = i;
      queue.push({cost, node});
    }
  }
  std::vector<bool> done(n, false);
  while (!queue.empty()) {
    auto [d, u] = queue.top();
    queue.pop();
    if (done[u] || d > dist[u]) continue;
    done[u] = true;
    for (const Edge& e : adj_[u]) {
      if (removed_[e.arc]) continue;
      double nd = d + e.cost;
      if (nd < dist[e.to]) {
        dist[e.to] = nd;
        prev_edge_node[e.to] = u;
        prev_arc[e.to] = e.arc;
        prev_forward[e.to] = e.forward;
        origin[e.to] = origin[u];
        queue.push({nd, e.to});
      }
    }
  }
  Result r;
  double best = inf;
  for (int j = 0; j < static_cast<int>(targets.size()); ++j) {
    auto [node, cost] = targets[j];
    if (dist[node] + cost < best) {
      best = dist[node] + cost;
      r.target = j;
    }
  }
  if (r.target < 0) return r;
  r.found = true;
  r.cost = best;
  int v = targets[r.target].first;
  r.source = origin[v];
  std::vector<int> nodes{v}, arcs;
  std::vector<bool> fwd;
  while (prev_arc[v] >= 0) {
    arcs.push_back(prev_arc[v]);
    fwd.push_back(prev_forward[v]);
    v = prev_edge_node[v];
    nodes.push_back(v);
  }
  std::reverse(nodes.begin(), nodes.end());
  std::reverse(arcs.begin(), arcs.end());
  std::reverse(fwd.begin(), fwd.end());
  r.nodes = nodes;
  r.arcs = arcs;
  r.forward = fwd;
  return r;
}

std::vector<int> SearchGraph::Components() const {
  const int n = num_nodes();
  std::vector<int> comp(n, -1);
  int next = 0;
  for (int s = 0; s < n; ++s) {
    if (comp[s] >= 0) continue;
    std::vector<int> stack{s};
    comp[s] = next;
    while (!stack.empty()) {
      int u = stack.back();
      stack.pop_back();
      for (const Edge& e : adj_[u])
        if (!removed_[e.arc] && comp[e.to] < 0) {
          comp[e.to] = next;
          stack.push_back(e.to);
        }
    }
    ++next;
  }
  return comp;
}

}  // namespace fmp::graph
