// The reader's view of a graph artefact (proto/graph.proto, schema version 2) over the cspace it
// was built from: every arc, written or implied by its cell's nodes, by its index (the numbering
// of graph.proto), with its end nodes, its cell, the nodes' coordinates in it and its length; the
// arcs at each node, for the search (graph/search.h). What the artefact leaves out because it
// follows from the cspace (a node's cell coordinates, an arc's length) is computed here, by the
// rules graph.proto states; graph-build writes nothing a reader would compute differently.
//
// The arc lengths (the search's costs) are computed once, cell by cell, when the index is built:
// graph::ArcLength's quadrature with each cell's C-edges evaluated once per sample orientation
// (arcs.h, LengthSamples). The memory is a few integers per node and cell and one double per arc;
// the arcs themselves are not materialized.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "cspace/query.h"
#include "graph.pb.h"
#include "graph/arcs.h"

namespace fmp::graph {

// What SubGraphIndex::TargetBound leaves out of the distance to the targets, mm: far more than
// the rounding of a node's stored configuration against the configurations of its arcs' ends
// (evaluated from its cell coordinates, about 1e-12 of the coordinates), far less than any arc.
constexpr double kLowerBoundSlackMm = 1e-6;

// Which graph: the Cf-graph over C-prisms or the Cc-graph over C-items.
enum class Space { kFree, kContact };

struct ArcInfo {
  fmp::v1::Arc::Kind kind = fmp::v1::Arc::KIND_IN_CELL;
  int from = -1, to = -1;  // node indices; an in-cell arc's `from` is the smaller
  int cell = -1;           // the prism or item; for KIND_ALONG_CEDGE the C-edge
  int written = -1;        // the index into SubGraph.arcs; -1 for an in-cell arc
};

// A range of node indices.
struct NodeRange {
  const int* first = nullptr;
  const int* last = nullptr;
  const int* begin() const { return first; }
  const int* end() const { return last; }
  int size() const { return static_cast<int>(last - first); }
  int operator[](int k) const { return first[k]; }
};

// A cell's node coordinates by graph.proto's rules: the k-th cell of `node` (Node.cells(k)).
// For a validated graph (io::ValidateGraphFor) of this cspace.
fmp::v1::CellPoint NodeCellPoint(const cspace::CSpaceIndex& index, Space space, const fmp::v1::Node& node, int k);

// The C-edges of prism or item `cell` of the cspace.
std::vector<cspace::CEdgeDef> PrismCEdges(const fmp::v1::CSpace& cs, int prism);
std::vector<cspace::CEdgeDef> ItemCEdges(const fmp::v1::CSpace& cs, int item);

class SubGraphIndex {
 public:
  // g and index must outlive the SubGraphIndex; g is a subgraph of a graph validated against
  // index's cspace (io::ValidateGraphFor). Without `lengths`, cost() and ForEachArc's costs are 0
  // (a reader that draws or counts arcs).
  SubGraphIndex(const cspace::CSpaceIndex& index, const fmp::v1::SubGraph& g, Space space, bool lengths = true);

  Space space() const { return space_; }
  const cspace::CSpaceIndex& cspace_index() const { return index_; }
  const fmp::v1::SubGraph& proto() const { return g_; }
  int num_nodes() const { return g_.nodes_size(); }
  int num_arcs() const { return num_arcs_; }
  int num_cells() const { return static_cast<int>(cell_begin_.size()) - 1; }
  const fmp::v1::Node& node(int n) const { return g_.nodes(n); }
  // The nodes of a cell (prism or item), in increasing index.
  NodeRange CellNodes(int cell) const {
    return {cell_node_.data() + cell_begin_[cell], cell_node_.data() + cell_begin_[cell + 1]};
  }

  ArcInfo arc(int a) const;
  double cost(int a) const { return cost_.empty() ? 0 : cost_[a]; }
  // The node's coordinates in one of its cells (-1 when it is not in that cell: never for an arc's
  // node in the arc's cell).
  fmp::v1::CellPoint At(int node, int cell) const;
  // Where arc a starts and ends in its cell's coordinates (an arc along a C-edge: (0, 0, phi)).
  fmp::v1::CellPoint FromAt(int a) const;
  fmp::v1::CellPoint ToAt(int a) const;
  // The arc's cell kind and C-edges, from its `from` to its `to` (reversed: the other way).
  CellArc ArcOf(int a, bool reversed = false) const;

  // A lower bound on the cost of any path from a node to the nearest of `targets` (graph/search.h):
  // the distance in q to the targets' bounding box in q (no arc is shorter than the straight line
  // between its ends: the length's quadrature never is), across the wrap of a full circle the
  // shorter way round, less kLowerBoundSlackMm for the rounding of the nodes' stored configurations
  // against their arcs' cell coordinates.
  class Bound {
   public:
    double operator()(int n) const;

   private:
    friend class SubGraphIndex;
    const SubGraphIndex* g_ = nullptr;
    double lo_[3] = {}, hi_[3] = {};  // x, y, phi (rad)
    bool empty_ = true;
  };
  Bound TargetBound(const std::vector<int>& targets) const;

  // Calls f(arc, other node, cost, forward) for every arc at node n (forward: n is its `from`):
  // the in-cell arcs of each of its cells, then the written arcs.
  template <typename F>
  void ForEachArc(int n, F&& f) const {
    for (int k = node_begin_[n]; k < node_begin_[n + 1]; ++k) {
      const int cell = node_cell_[k], i = node_pos_[k];
      const int base = cell_begin_[cell], size = cell_begin_[cell + 1] - base;
      for (int j = 0; j < size; ++j) {
        if (j == i) continue;
        const int a = InCellArc(cell, std::min(i, j), std::max(i, j), size);
        if (a >= 0) f(a, cell_node_[base + j], cost(a), i < j);
      }
    }
    for (int k = written_begin_[n]; k < written_begin_[n + 1]; ++k) {
      const int a = written_at_[k];
      const fmp::v1::Arc& w = g_.arcs(a);
      f(a, w.from() == n ? w.to() : w.from(), cost(a), w.from() == n);
    }
  }

 private:
  // The arc joining the nodes at positions i < j of a cell of `size` nodes, or -1 (unjoined).
  int InCellArc(int cell, int i, int j, int size) const {
    const int64_t pair = PairIndex(i, j, size);
    int64_t skipped = 0;
    for (int u = unjoined_begin_[cell]; u < unjoined_begin_[cell + 1]; ++u) {
      if (unjoined_[u] == pair) return -1;
      if (unjoined_[u] < pair) ++skipped;
    }
    return static_cast<int>(g_.arcs_size() + cell_arc_begin_[cell] + pair - skipped);
  }
  static int64_t PairIndex(int64_t i, int64_t j, int64_t size) { return i * size - i * (i + 1) / 2 + (j - i - 1); }
  fmp::v1::CellPoint AtPosition(int node, int k) const;  // k: the index into the node's cells
  // The constructor's steps (index.cc): the incidences, the unjoined pairs and each cell's first
  // in-cell arc, the written arcs at each node, the arc lengths (all, and one cell's).
  void IndexIncidences(int cells);
  void IndexUnjoined(int cells);
  void IndexWrittenArcs();
  void ComputeLengths();
  void InCellLengths(int cell, std::vector<fmp::v1::CellPoint>* at, std::vector<LengthSamples>* samples);

  const cspace::CSpaceIndex& index_;
  const fmp::v1::SubGraph& g_;
  Space space_;
  // Node n's cells and its position among each one's nodes: [node_begin_[n], node_begin_[n + 1]).
  std::vector<int> node_begin_, node_cell_, node_pos_;
  // Cell c's nodes: [cell_begin_[c], cell_begin_[c + 1]) of cell_node_.
  std::vector<int> cell_begin_, cell_node_;
  // The first in-cell arc of each cell, counted from the first in-cell arc (cells + 1 entries).
  std::vector<int64_t> cell_arc_begin_;
  // Each cell's unjoined pairs (PairIndex, increasing): [unjoined_begin_[c], unjoined_begin_[c + 1]).
  std::vector<int> unjoined_begin_;
  std::vector<int64_t> unjoined_;
  // The written arcs at each node.
  std::vector<int> written_begin_, written_at_;
  int num_arcs_ = 0;
  std::vector<double> cost_;  // empty without lengths
};

// Both subgraphs; the Cc-graph's index is built when first asked for (a plan that needs no patch
// never builds it).
class GraphIndex {
 public:
  GraphIndex(const cspace::CSpaceIndex& index, const fmp::v1::Graph& graph) : index_(index), graph_(graph) {}
  const fmp::v1::Graph& proto() const { return graph_; }
  const SubGraphIndex& cf() const;
  const SubGraphIndex& cc() const;

 private:
  const cspace::CSpaceIndex& index_;
  const fmp::v1::Graph& graph_;
  mutable std::unique_ptr<SubGraphIndex> cf_, cc_;
};

}  // namespace fmp::graph
