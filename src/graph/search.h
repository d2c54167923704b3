// Minimum-cost search over a graph whose arcs can be removed (the Search-Graph of thesis 4.3.2,
// Dijkstra), ready for Find-Path's loop that removes ambiguous arcs and searches again.
#pragma once

#include <utility>
#include <vector>

#include "graph.pb.h"

namespace fmp::graph {

class SearchGraph {
 public:
  explicit SearchGraph(const fmp::v1::SubGraph& g);

  void RemoveArc(int arc) { removed_[arc] = true; }
  bool IsRemoved(int arc) const { return removed_[arc]; }
  int num_nodes() const { return static_cast<int>(adj_.size()); }

  struct Result {
    bool found = false;
    double cost = 0;
    int source = -1;            // index into the sources given
    int target = -1;            // index into the targets given
    std::vector<int> nodes;     // visited nodes, source node first
    std::vector<int> arcs;      // arcs between them
    std::vector<bool> forward;  // whether arcs[k] is traversed from its `from` to its `to`
  };

  // Minimum of (source cost + path cost + target cost) over the given sources and targets
  // (node, cost). Ties are broken by node index, so the result is deterministic.
  Result ShortestPath(const std::vector<std::pair<int, double>>& sources,
                      const std::vector<std::pair<int, double>>& targets) const;

  // Connected component of every node over the arcs not removed (components numbered from 0 in
  // order of their smallest node).
  std::vector<int> Components() const;

 private:
  struct Edge {
    int to, arc;
    double cost;
    bool forward;
  };
  std::vector<std::vector<Edge>> adj_;
  std::vector<bool> removed_;
};

}  // namespace fmp::graph
