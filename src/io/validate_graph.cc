// The structural validator of a graph artefact (proto/graph.proto, schema version 2): nodes of a
// kind the subgraph holds, with the cells their kind implies; written arcs along C-edges or flat,
// between existing nodes; unjoined pairs of nodes of one cell, in order. Against its cspace: every
// cell and C-edge it names exists, and what readers derive from the cspace is defined (a side
// middle's prisms share a side, a C-edge node lies on an end of its items, a slab-end node at an end
// of its cells' slabs, a flat arc's nodes in its item, the implied arcs countable). See
// io/validate.h. The checks build their messages only for a violation: a valid graph is walked
// once, nothing copied.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "common/error.h"
#include "io/task.h"
#include "io/validate.h"

namespace fmp::io {

using fmp::v1::Arc;
using fmp::v1::Node;
using internal::CheckCount;
using internal::CheckIndex;
using internal::Violation;

namespace {

// The in-cell arcs a graph may imply (graph.proto), a bound on the memory of its readers' view
// (one length per arc, graph/index.h): 2^27 arcs, about 1 GiB of lengths; the largest benchmark
// case implies about 5 million.
constexpr int64_t kMaxImpliedArcs = int64_t{1} << 27;

std::string NodeWhere(const char* name, int n) { return std::string(name) + " node " + std::to_string(n); }
std::string ArcWhere(const char* name, int a) { return std::string(name) + " arc " + std::to_string(a); }
std::string UnjoinedWhere(const char* name, int u) { return std::string(name) + " unjoined pair " + std::to_string(u); }

bool InRange(long index, int size) { return index >= 0 && index < size; }

// The cells a node of this kind lies in: exactly `cells`, or at least one (a flat node) for -1.
int CellsOfKind(Node::Kind kind) {
  switch (kind) {
    case Node::KIND_ITEM_MIDDLE:
      return 1;
    case Node::KIND_FLAT_MIDDLE:
    case Node::KIND_FLAT_END:
      return -1;
    default:
      return 2;
  }
}

bool KindInSubGraph(Node::Kind kind, bool contact) {
  if (kind == Node::KIND_SLAB_OVERLAP) return true;
  return contact ? kind != Node::KIND_SIDE_MIDDLE && kind != Node::KIND_UNSPECIFIED : kind == Node::KIND_SIDE_MIDDLE;
}

void ValidateNode(const Node& node, int n, const char* name, bool contact, const std::string& path) {
  if (!KindInSubGraph(node.kind(), contact))
    Violation(path, NodeWhere(name, n),
              node.kind() == Node::KIND_UNSPECIFIED
                  ? "kind is unspecified"
                  : "is a " + Node::Kind_Name(node.kind()) + " node in the " + name + "-graph");
  const int cells = CellsOfKind(node.kind());
  if (cells > 0 && node.cells_size() != cells) CheckCount(path, NodeWhere(name, n), "cells", node.cells_size(), cells);
  if (node.cells_size() == 0) Violation(path, NodeWhere(name, n), "lies in no cell");
  for (int k = 0; k < node.cells_size(); ++k) {
    if (node.cells(k) < 0)
      Violation(path, NodeWhere(name, n), "cells holds " + std::to_string(node.cells(k)) + ", not a cell index");
    for (int j = 0; j < k; ++j)
      if (node.cells(j) == node.cells(k))
        Violation(path, NodeWhere(name, n), "cells names cell " + std::to_string(node.cells(k)) + " twice");
  }
  // Its configuration within a task's range (|x|, |y| <= kMaxCoordinateMm, |phi| bounded).
  if (!(std::fabs(node.x()) <= kMaxCoordinateMm && std::fabs(node.y()) <= kMaxCoordinateMm &&
        std::fabs(node.phi()) <= kMaxConfigurationPhiRad)) {
    fmp::v1::Configuration c;
    c.set_x(node.x()), c.set_y(node.y()), c.set_phi_rad(node.phi());
    internal::CheckConfiguration(path, NodeWhere(name, n), "", c);
  }
}

// A written arc is along a C-edge or flat, in the Cc-graph; a flat arc names two different
// contacts and the other item, any other arc none.
void ValidateArc(const Arc& arc, int a, const char* name, bool contact, int nodes, const std::string& path) {
  if (arc.kind() != Arc::KIND_ALONG_CEDGE && arc.kind() != Arc::KIND_FLAT)
    Violation(path, ArcWhere(name, a),
              arc.kind() == Arc::KIND_UNSPECIFIED
                  ? "kind is unspecified"
                  : "is a written " + Arc::Kind_Name(arc.kind()) + " arc (in-cell arcs follow from the nodes' cells)");
  if (!contact) Violation(path, ArcWhere(name, a), "is a " + Arc::Kind_Name(arc.kind()) + " arc outside the Cc-graph");
  if (!InRange(arc.from(), nodes))
    CheckIndex(path, ArcWhere(name, a), "from", arc.from(), nodes, std::string(name) + " nodes");
  if (!InRange(arc.to(), nodes))
    CheckIndex(path, ArcWhere(name, a), "to", arc.to(), nodes, std::string(name) + " nodes");
  if (arc.from() == arc.to())
    Violation(path, ArcWhere(name, a), "joins node " + std::to_string(arc.from()) + " to itself");
  if (arc.cell() < 0)
    Violation(path, ArcWhere(name, a), "cell is " + std::to_string(arc.cell()) + ", not a cell index");
  if (arc.kind() != Arc::KIND_FLAT) {
    if (arc.flat_contacts_size() > 0) Violation(path, ArcWhere(name, a), "names flat_contacts but is not a flat arc");
    return;
  }
  if (arc.flat_contacts_size() != 2) CheckCount(path, ArcWhere(name, a), "flat_contacts", arc.flat_contacts_size(), 2);
  if (arc.flat_contacts(0) == arc.flat_contacts(1))
    Violation(path, ArcWhere(name, a),
              "flat_contacts names contact " + std::to_string(arc.flat_contacts(0)) + " twice");
  if (arc.flat_item() < 0)
    Violation(path, ArcWhere(name, a), "flat_item is " + std::to_string(arc.flat_item()) + ", not an item index");
}

bool NodeInCell(const Node& node, int cell) {
  return std::find(node.cells().begin(), node.cells().end(), cell) != node.cells().end();
}

// Unjoined pairs: two different nodes of the cell, a < b, in increasing (cell, a, b).
void ValidateUnjoined(const fmp::v1::SubGraph& g, const char* name, const std::string& path) {
  for (int u = 0; u < g.unjoined_size(); ++u) {
    const fmp::v1::NodePair& p = g.unjoined(u);
    if (!InRange(p.a(), g.nodes_size()))
      CheckIndex(path, UnjoinedWhere(name, u), "a", p.a(), g.nodes_size(), std::string(name) + " nodes");
    if (!InRange(p.b(), g.nodes_size()))
      CheckIndex(path, UnjoinedWhere(name, u), "b", p.b(), g.nodes_size(), std::string(name) + " nodes");
    if (!(p.a() < p.b()))
      Violation(path, UnjoinedWhere(name, u),
                "a " + std::to_string(p.a()) + " is not below b " + std::to_string(p.b()));
    if (!NodeInCell(g.nodes(p.a()), p.cell()) || !NodeInCell(g.nodes(p.b()), p.cell()))
      Violation(path, UnjoinedWhere(name, u),
                "nodes " + std::to_string(p.a()) + " and " + std::to_string(p.b()) + " are not both in cell " +
                    std::to_string(p.cell()));
    if (u > 0) {
      const fmp::v1::NodePair& q = g.unjoined(u - 1);
      if (!(std::make_tuple(q.cell(), q.a(), q.b()) < std::make_tuple(p.cell(), p.a(), p.b())))
        Violation(path, UnjoinedWhere(name, u), "is not after the pair before it (increasing cell, a, b)");
    }
  }
}

void ValidateSubGraph(const fmp::v1::SubGraph& g, const char* name, bool contact, const std::string& path) {
  for (int n = 0; n < g.nodes_size(); ++n) ValidateNode(g.nodes(n), n, name, contact, path);
  for (int a = 0; a < g.arcs_size(); ++a) ValidateArc(g.arcs(a), a, name, contact, g.nodes_size(), path);
  ValidateUnjoined(g, name, path);
}

const fmp::v1::Slab& SlabOfCell(const fmp::v1::CSpace& cs, bool contact, int cell) {
  return cs.slabs(contact ? cs.items(cell).slab() : cs.prisms(cell).slab());
}

bool ShareSide(const fmp::v1::Prism& a, const fmp::v1::Prism& b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.cedges(i) == b.cedges((j + 1) % 3) && a.cedges((i + 1) % 3) == b.cedges(j)) return true;
  return false;
}

// What graph/index.h derives from the cspace for this node is defined.
void ValidateNodeFor(const Node& node, int n, const char* name, bool contact, const fmp::v1::CSpace& cs,
                     const std::string& path) {
  switch (node.kind()) {
    case Node::KIND_SIDE_MIDDLE: {
      const auto& a = cs.prisms(node.cells(0));
      const auto& b = cs.prisms(node.cells(1));
      if (a.slab() != b.slab() || !ShareSide(a, b))
        Violation(path, NodeWhere(name, n),
                  "a side middle of prisms " + std::to_string(node.cells(0)) + " and " + std::to_string(node.cells(1)) +
                      ", which share no side");
      const fmp::v1::Slab& s = cs.slabs(a.slab());
      if (!(node.phi() >= s.phi_begin() - kCellPhiSlackRad && node.phi() <= s.phi_end() + kCellPhiSlackRad))
        Violation(path, NodeWhere(name, n),
                  "phi " + Num(node.phi()) + " is outside the slab [" + Num(s.phi_begin()) + ", " + Num(s.phi_end()) +
                      "] of its prisms " + std::to_string(node.cells(0)) + " and " + std::to_string(node.cells(1)));
      return;
    }
    case Node::KIND_CEDGE_SHARED:
      if (!InRange(node.cedge(), cs.cedges_size()))
        CheckIndex(path, NodeWhere(name, n), "cedge", node.cedge(), cs.cedges_size(), "C-edges of the cspace");
      for (int c : node.cells()) {
        const auto& e = cs.items(c).cedges();
        if (std::find(e.begin(), e.end(), node.cedge()) == e.end())
          Violation(path, NodeWhere(name, n),
                    "C-edge " + std::to_string(node.cedge()) + " is not an end of item " + std::to_string(c));
      }
      return;
    case Node::KIND_SLAB_OVERLAP:
    case Node::KIND_FLAT_MIDDLE:
    case Node::KIND_FLAT_END: {
      // At an end of each cell's slab (or, across the wrap of a full circle, at an end of the range).
      const bool wrap = cs.full_circle() && (node.phi() == cs.phi_min() || node.phi() == cs.phi_max());
      for (int c : node.cells()) {
        const fmp::v1::Slab& s = SlabOfCell(cs, contact, c);
        if (!wrap && node.phi() != s.phi_begin() && node.phi() != s.phi_end())
          Violation(path, NodeWhere(name, n),
                    "phi " + Num(node.phi()) + " is not an end of cell " + std::to_string(c) + "'s slab [" +
                        Num(s.phi_begin()) + ", " + Num(s.phi_end()) + "]");
      }
      return;
    }
    default:
      return;
  }
}

// Cells of the subgraph's nodes, arcs and unjoined pairs against `cells` of the cspace (arcs along
// a C-edge against its C-edges), and what readers derive from them.
void ValidateCells(const fmp::v1::SubGraph& g, const char* name, bool contact, const fmp::v1::CSpace& cs,
                   const std::string& path) {
  const int cells = contact ? cs.items_size() : cs.prisms_size();
  const std::string of = contact ? "items of the cspace" : "prisms of the cspace";
  std::vector<int64_t> nodes_in(cells, 0);
  for (int n = 0; n < g.nodes_size(); ++n) {
    const Node& node = g.nodes(n);
    for (int c : node.cells()) {
      if (!InRange(c, cells)) CheckIndex(path, NodeWhere(name, n), "cells", c, cells, of);
      ++nodes_in[c];
    }
    ValidateNodeFor(node, n, name, contact, cs, path);
  }
  for (int a = 0; a < g.arcs_size(); ++a) {
    const Arc& arc = g.arcs(a);
    if (arc.kind() == Arc::KIND_ALONG_CEDGE) {
      if (!InRange(arc.cell(), cs.cedges_size()))
        CheckIndex(path, ArcWhere(name, a), "cell", arc.cell(), cs.cedges_size(), "C-edges of the cspace");
      for (int end : {arc.from(), arc.to()})
        if (g.nodes(end).kind() != Node::KIND_CEDGE_SHARED || g.nodes(end).cedge() != arc.cell())
          Violation(path, ArcWhere(name, a),
                    "runs along C-edge " + std::to_string(arc.cell()) + ", but node " + std::to_string(end) +
                        " is not a node on it");
      continue;
    }
    if (!InRange(arc.cell(), cells)) CheckIndex(path, ArcWhere(name, a), "cell", arc.cell(), cells, of);
    if (!InRange(arc.flat_item(), cells)) CheckIndex(path, ArcWhere(name, a), "flat_item", arc.flat_item(), cells, of);
    for (int c : arc.flat_contacts())
      if (!InRange(c, cs.contacts_size()))
        CheckIndex(path, ArcWhere(name, a), "flat_contacts", c, cs.contacts_size(), "contacts of the cspace");
    for (int end : {arc.from(), arc.to()})
      if (!NodeInCell(g.nodes(end), arc.cell()))
        Violation(path, ArcWhere(name, a),
                  "node " + std::to_string(end) + " is not in its item " + std::to_string(arc.cell()));
  }
  for (int u = 0; u < g.unjoined_size(); ++u)
    if (!InRange(g.unjoined(u).cell(), cells))
      CheckIndex(path, UnjoinedWhere(name, u), "cell", g.unjoined(u).cell(), cells, of);
  int64_t implied = 0;
  for (int64_t k : nodes_in) implied += k * (k - 1) / 2;
  if (implied - g.unjoined_size() > kMaxImpliedArcs)
    Violation(path, std::string(name) + "-graph",
              "its cells' nodes imply " + std::to_string(implied - g.unjoined_size()) + " in-cell arcs, more than " +
                  std::to_string(kMaxImpliedArcs) + " (a reader's limit)");
}

}  // namespace

int64_t GraphArcCount(const fmp::v1::SubGraph& g) {
  std::vector<int> cells;
  for (const Node& n : g.nodes()) cells.insert(cells.end(), n.cells().begin(), n.cells().end());
  std::sort(cells.begin(), cells.end());
  int64_t arcs = g.arcs_size() - int64_t{g.unjoined_size()};
  for (size_t i = 0; i < cells.size();) {
    size_t j = i;
    while (j < cells.size() && cells[j] == cells[i]) ++j;
    const int64_t k = static_cast<int64_t>(j - i);
    arcs += k * (k - 1) / 2;
    i = j;
  }
  return arcs;
}

void ValidateGraph(const fmp::v1::Graph& graph, const std::string& path) {
  if (!(graph.rho_mm_per_rad() > 0))
    Violation(path, "", "rho_mm_per_rad is " + Num(graph.rho_mm_per_rad()) + ", not > 0");
  ValidateSubGraph(graph.cf(), "Cf", /*contact=*/false, path);
  ValidateSubGraph(graph.cc(), "Cc", /*contact=*/true, path);
}

void ValidateGraphFor(const fmp::v1::Graph& graph, const std::string& graph_path, const fmp::v1::CSpace& cs) {
  ValidateCells(graph.cf(), "Cf", /*contact=*/false, cs, graph_path);
  ValidateCells(graph.cc(), "Cc", /*contact=*/true, cs, graph_path);
}

}  // namespace fmp::io
