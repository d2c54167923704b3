// Minimum-cost search over a graph whose arcs can be removed (the Search-Graph of thesis 4.3.2,
// Dijkstra), ready for Find-Path's loop that removes ambiguous arcs and searches again.
//
// The search reads its graph through four calls: num_nodes(), num_arcs(), ForEachArc(n, f), which
// calls f(arc, other node, cost, forward) for every arc at node n (forward: n is the arc's
// `from`), and TargetBound(targets), a function of a node giving a lower bound on the cost of any
// path from it to the nearest of the target nodes, which never decreases by more than an arc's
// cost along it (consistent; 0 is one). With a non-zero bound the search is A* (Hart, Nilsson and
// Raphael 1968): it expands the nodes in the order of cost so far plus the bound, and finds a
// minimum-cost path having expanded fewer. graph::SubGraphIndex (graph/index.h) is the graph of
// an artefact (its bound: the distance in q to the targets' bounding box, as no arc is shorter
// than the straight line between its ends); EdgeList below a graph given arc by arc.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace fmp::graph {

// A graph given as a list of undirected arcs (from, to, cost).
class EdgeList {
 public:
  explicit EdgeList(int nodes) : at_(nodes) {}
  // Adds an arc, numbered in the order of the calls.
  int AddArc(int from, int to, double cost) {
    const int a = static_cast<int>(arcs_.size());
    arcs_.push_back({from, to, cost});
    at_[from].push_back(a);
    if (to != from) at_[to].push_back(a);
    return a;
  }
  int num_nodes() const { return static_cast<int>(at_.size()); }
  int num_arcs() const { return static_cast<int>(arcs_.size()); }
  // Node positions for a lower bound: the Euclidean distance between them (0 without positions).
  void SetPosition(int n, double x, double y) {
    if (xy_.empty()) xy_.assign(at_.size(), {0, 0});
    xy_[n] = {x, y};
  }
  std::function<double(int)> TargetBound(const std::vector<int>& targets) const {
    return [this, targets](int n) {
      double b = xy_.empty() ? 0 : std::numeric_limits<double>::infinity();
      for (int t : targets)
        if (!xy_.empty()) b = std::min(b, std::hypot(xy_[n].first - xy_[t].first, xy_[n].second - xy_[t].second));
      return b;
    };
  }
  template <typename F>
  void ForEachArc(int n, F&& f) const {
    for (int a : at_[n]) {
      const Arc& arc = arcs_[a];
      f(a, arc.from == n ? arc.to : arc.from, arc.cost, arc.from == n);
    }
  }

 private:
  struct Arc {
    int from, to;
    double cost;
  };
  std::vector<Arc> arcs_;
  std::vector<std::vector<int>> at_;
  std::vector<std::pair<double, double>> xy_;
};

struct SearchResult {
  bool found = false;
  double cost = 0;
  int source = -1;            // index into the sources given
  int target = -1;            // index into the targets given
  std::vector<int> nodes;     // visited nodes, source node first
  std::vector<int> arcs;      // arcs between them
  std::vector<bool> forward;  // whether arcs[k] is traversed from its `from` to its `to`
};

template <typename Graph>
class SearchGraph {
 public:
  using Result = SearchResult;

  // g must outlive the search.
  explicit SearchGraph(const Graph& g) : g_(g), removed_(g.num_arcs(), false) {}

  void RemoveArc(int arc) { removed_[arc] = true; }
  bool IsRemoved(int arc) const { return removed_[arc]; }
  int num_nodes() const { return g_.num_nodes(); }

  // Minimum of (source cost + path cost + target cost) over the given sources and targets
  // (node, cost). Ties are broken by node index, so the result is deterministic.
  Result ShortestPath(const std::vector<std::pair<int, double>>& sources,
                      const std::vector<std::pair<int, double>>& targets) const {
    if (sources.empty() || targets.empty()) return Result();  // nothing to search from or for
    Expand(sources, targets);
    Result r = PathTo(targets);
    Reset();
    return r;
  }

  // Connected component of every node over the arcs not removed (components numbered from 0 in
  // order of their smallest node).
  std::vector<int> Components() const {
    const int n = num_nodes();
    std::vector<int> comp(n, -1);
    int next = 0;
    std::vector<int> stack;
    for (int s = 0; s < n; ++s) {
      if (comp[s] >= 0) continue;
      stack.assign(1, s);
      comp[s] = next;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        g_.ForEachArc(u, [&](int arc, int v, double, bool) {
          if (!removed_[arc] && comp[v] < 0) {
            comp[v] = next;
            stack.push_back(v);
          }
        });
      }
      ++next;
    }
    return comp;
  }

 private:
  // What a search knows of each node: its least cost so far, the node, arc and direction it was
  // reached by from there, the index of the source it came from, its bound to the nearest target
  // (computed when first reached) and its own cost as a target. Sized to the graph once and reset
  // after each search at the nodes it touched only: a search on a large graph reaches few of its
  // nodes, and filling every label for every search of static-drafted-800's million nodes was most
  // of plan-synth's time. (So one SearchGraph serves one search at a time.)
  struct Labels {
    std::vector<double> dist, bound, target_cost;
    std::vector<int> prev_node, prev_arc, origin;
    std::vector<char> prev_forward, touched;
    std::vector<int> touched_nodes;
  };

  void Touch(int v) const {
    if (!l_.touched[v]) l_.touched[v] = 1, l_.touched_nodes.push_back(v);
  }

  void Reset() const {
    const double inf = std::numeric_limits<double>::infinity();
    for (int v : l_.touched_nodes) {
      l_.dist[v] = inf, l_.bound[v] = -1, l_.target_cost[v] = inf;
      l_.prev_node[v] = -1, l_.prev_arc[v] = -1, l_.origin[v] = -1;
      l_.prev_forward[v] = 0, l_.touched[v] = 0;
    }
    l_.touched_nodes.clear();
  }

  // The labels (l_) of a search from the sources towards the targets, both non-empty (Search-Graph,
  // thesis 4.3.2): Dijkstra over the arcs not removed, A* with the graph's TargetBound, until no
  // node left can improve the best total over the targets.
  void Expand(const std::vector<std::pair<int, double>>& sources,
              const std::vector<std::pair<int, double>>& targets) const {
    const int n = num_nodes();
    const double inf = std::numeric_limits<double>::infinity();
    if (static_cast<int>(l_.dist.size()) != n) {
      l_.dist.assign(n, inf), l_.bound.assign(n, -1), l_.target_cost.assign(n, inf);
      l_.prev_node.assign(n, -1), l_.prev_arc.assign(n, -1), l_.origin.assign(n, -1);
      l_.prev_forward.assign(n, 0), l_.touched.assign(n, 0);
      l_.touched_nodes.clear();
    }
    Labels& l = l_;
    std::vector<int> target_nodes;
    for (const auto& t : targets) target_nodes.push_back(t.first);
    const auto target_bound = g_.TargetBound(target_nodes);
    auto bound_of = [&](int v) {
      if (l.bound[v] < 0) Touch(v), l.bound[v] = target_bound(v);
      return l.bound[v];
    };
    struct Entry {
      double key, cost;  // cost so far plus the bound; cost so far
      int node;
      bool operator>(const Entry& o) const { return key != o.key ? key > o.key : node > o.node; }
    };
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (int i = 0; i < static_cast<int>(sources.size()); ++i) {
      auto [node, cost] = sources[i];
      if (cost < l.dist[node] || (cost == l.dist[node] && i < l.origin[node])) {
        Touch(node);
        l.dist[node] = cost;
        l.origin[node] = i;
        queue.push({cost + bound_of(node), cost, node});
      }
    }
    // The best total over the targets so far: once every node left is farther than it (by its
    // key, a lower bound on any total through it), nothing can improve the result; a node whose
    // key is exactly that total is still expanded, so that ties come out as a complete search's.
    for (auto [node, cost] : targets) Touch(node), l.target_cost[node] = std::min(l.target_cost[node], cost);
    double best_total = inf;
    while (!queue.empty()) {
      const Entry e = queue.top();
      if (e.key > best_total) break;
      queue.pop();
      const int u = e.node;
      const double d = e.cost;
      if (d > l.dist[u]) continue;  // reached at a lower cost since
      best_total = std::min(best_total, d + l.target_cost[u]);
      g_.ForEachArc(u, [&](int arc, int v, double cost, bool forward) {
        if (removed_[arc]) return;
        const double nd = d + cost;
        if (nd < l.dist[v]) {
          Touch(v);
          l.dist[v] = nd;
          l.prev_node[v] = u;
          l.prev_arc[v] = arc;
          l.prev_forward[v] = forward;
          l.origin[v] = l.origin[u];
          queue.push({nd + bound_of(v), nd, v});
        }
      });
    }
  }

  // The least-cost path the labels give to the targets (the first of equal totals), traced back
  // from its target to its source; not found when no target was reached.
  Result PathTo(const std::vector<std::pair<int, double>>& targets) const {
    const Labels& l = l_;
    Result r;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < static_cast<int>(targets.size()); ++j) {
      auto [node, cost] = targets[j];
      if (l.dist[node] + cost < best) {
        best = l.dist[node] + cost;
        r.target = j;
      }
    }
    if (r.target < 0) return r;
    r.found = true;
    r.cost = best;
    int v = targets[r.target].first;
    r.source = l.origin[v];
    r.nodes.push_back(v);
    while (l.prev_arc[v] >= 0) {
      r.arcs.push_back(l.prev_arc[v]);
      r.forward.push_back(l.prev_forward[v]);
      v = l.prev_node[v];
      r.nodes.push_back(v);
    }
    std::reverse(r.nodes.begin(), r.nodes.end());
    std::reverse(r.arcs.begin(), r.arcs.end());
    std::reverse(r.forward.begin(), r.forward.end());
    return r;
  }

  const Graph& g_;
  std::vector<bool> removed_;
  mutable Labels l_;
};

}  // namespace fmp::graph
