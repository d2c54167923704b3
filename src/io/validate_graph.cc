// The structural validator of a graph artefact (proto/graph.proto): every arc between existing
// nodes, one cell coordinate per cell of a node, cell points in their cell, costs >= 0; against
// its cspace, every cell and C-edge it names exists and every cell point's phi lies in its cell's
// slab; a flat arc names two contacts and the other item. See io/validate.h.
#include <string>

#include "common/error.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckCount;
using internal::CheckIndex;
using internal::Violation;

namespace {

// A flat arc (KIND_FLAT) is a Cc-arc with two different contacts and the other item; any other
// arc names none.
void ValidateFlatArc(const fmp::v1::Arc& arc, const std::string& name, const std::string& where,
                     const std::string& path) {
  if (arc.kind() != fmp::v1::Arc::KIND_FLAT) {
    if (arc.flat_contacts_size() > 0) Violation(path, where, "names flat_contacts but is not a flat arc");
    return;
  }
  if (name != "Cc") Violation(path, where, "is a flat arc outside the Cc-graph");
  CheckCount(path, where, "flat_contacts", arc.flat_contacts_size(), 2);
  if (arc.flat_contacts(0) == arc.flat_contacts(1))
    Violation(path, where, "flat_contacts names contact " + std::to_string(arc.flat_contacts(0)) + " twice");
  if (arc.flat_item() < 0) Violation(path, where, "flat_item is " + std::to_string(arc.flat_item()) + ", not an item index");
}

// Every cell point of the subgraph's nodes and arcs in its cell (barycentrics in [0, 1]), every
// node's configuration in a task's range.
void ValidatePoints(const fmp::v1::SubGraph& g, const std::string& name, const std::string& path) {
  const bool prisms = name == "Cf";
  for (int n = 0; n < g.nodes_size(); ++n) {
    const fmp::v1::Node& node = g.nodes(n);
    const std::string where = name + " node " + std::to_string(n);
    for (int k = 0; k < node.at_size(); ++k)
      internal::CheckCellPoint(path, where, "at[" + std::to_string(k) + "]", node.at(k), prisms);
    fmp::v1::Configuration c;
    c.set_x(node.x()), c.set_y(node.y()), c.set_phi_rad(node.phi());
    internal::CheckConfiguration(path, where, "", c);
  }
  for (int a = 0; a < g.arcs_size(); ++a) {
    const fmp::v1::Arc& arc = g.arcs(a);
    const std::string where = name + " arc " + std::to_string(a);
    internal::CheckCellPoint(path, where, "from_at", arc.from_at(), prisms);
    internal::CheckCellPoint(path, where, "to_at", arc.to_at(), prisms);
  }
}

void ValidateSubGraph(const fmp::v1::SubGraph& g, const std::string& name, const std::string& path) {
  for (int n = 0; n < g.nodes_size(); ++n) {
    const fmp::v1::Node& node = g.nodes(n);
    const std::string where = name + " node " + std::to_string(n);
    if (node.kind() == fmp::v1::Node::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
    if (node.cells_size() == 0) Violation(path, where, "lies in no cell");
    if (node.at_size() != node.cells_size())
      Violation(path, where,
                "at has " + std::to_string(node.at_size()) + " entries, expected one per cell (" +
                    std::to_string(node.cells_size()) + ")");
    for (int c : node.cells())
      if (c < 0) Violation(path, where, "cells holds " + std::to_string(c) + ", not a cell index");
  }
  for (int a = 0; a < g.arcs_size(); ++a) {
    const fmp::v1::Arc& arc = g.arcs(a);
    const std::string where = name + " arc " + std::to_string(a);
    if (arc.kind() == fmp::v1::Arc::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
    CheckIndex(path, where, "from", arc.from(), g.nodes_size(), name + " nodes");
    CheckIndex(path, where, "to", arc.to(), g.nodes_size(), name + " nodes");
    if (arc.cell() < 0) Violation(path, where, "cell is " + std::to_string(arc.cell()) + ", not a cell index");
    if (!(arc.cost() >= 0)) Violation(path, where, "cost is " + Num(arc.cost()) + ", not >= 0");
    ValidateFlatArc(arc, name, where, path);
  }
}

// Cells of the subgraph's nodes and arcs against `cells` of the cspace (arcs along a C-edge
// against its C-edges).
void ValidateCells(const fmp::v1::SubGraph& g, const std::string& name, int cells, const std::string& of,
                   const fmp::v1::CSpace& cs, const std::string& path) {
  for (int n = 0; n < g.nodes_size(); ++n) {
    const std::string where = name + " node " + std::to_string(n);
    for (int c : g.nodes(n).cells()) CheckIndex(path, where, "cells", c, cells, of + " of the cspace");
    if (g.nodes(n).kind() == fmp::v1::Node::KIND_CEDGE_SHARED)
      CheckIndex(path, where, "cedge", g.nodes(n).cedge(), cs.cedges_size(), "C-edges of the cspace");
  }
  for (int a = 0; a < g.arcs_size(); ++a) {
    const fmp::v1::Arc& arc = g.arcs(a);
    const std::string where = name + " arc " + std::to_string(a);
    if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE)
      CheckIndex(path, where, "cell", arc.cell(), cs.cedges_size(), "C-edges of the cspace");
    else
      CheckIndex(path, where, "cell", arc.cell(), cells, of + " of the cspace");
    if (arc.kind() == fmp::v1::Arc::KIND_FLAT) {
      CheckIndex(path, where, "flat_item", arc.flat_item(), cells, of + " of the cspace");
      for (int c : arc.flat_contacts()) CheckIndex(path, where, "flat_contacts", c, cs.contacts_size(), "contacts of the cspace");
    }
  }
}

// Every cell point's phi within its cell's slab (kCellPhiSlackRad), against the cspace.
void ValidateSlabPhis(const fmp::v1::SubGraph& g, const std::string& name, const fmp::v1::CSpace& cs,
                      const std::string& path) {
  const bool prisms = name == "Cf";
  auto slab_of = [&](int cell) { return prisms ? cs.prisms(cell).slab() : cs.items(cell).slab(); };
  auto check = [&](const std::string& where, const std::string& field, int cell, double phi) {
    const fmp::v1::Slab& slab = cs.slabs(slab_of(cell));
    if (!(phi >= slab.phi_begin() - kCellPhiSlackRad && phi <= slab.phi_end() + kCellPhiSlackRad))
      Violation(path, where,
                field + ".phi is " + Num(phi) + ", outside the slab [" + Num(slab.phi_begin()) + ", " +
                    Num(slab.phi_end()) + "] of its cell " + std::to_string(cell));
  };
  for (int n = 0; n < g.nodes_size(); ++n)
    for (int k = 0; k < g.nodes(n).cells_size(); ++k)
      check(name + " node " + std::to_string(n), "at[" + std::to_string(k) + "]", g.nodes(n).cells(k),
            g.nodes(n).at(k).phi());
  for (int a = 0; a < g.arcs_size(); ++a) {
    const fmp::v1::Arc& arc = g.arcs(a);
    if (arc.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) continue;  // its cell is a C-edge
    check(name + " arc " + std::to_string(a), "from_at", arc.cell(), arc.from_at().phi());
    check(name + " arc " + std::to_string(a), "to_at", arc.cell(), arc.to_at().phi());
  }
}

}  // namespace

void ValidateGraph(const fmp::v1::Graph& graph, const std::string& path) {
  if (!(graph.rho_mm_per_rad() > 0))
    Violation(path, "", "rho_mm_per_rad is " + Num(graph.rho_mm_per_rad()) + ", not > 0");
  ValidateSubGraph(graph.cf(), "Cf", path);
  ValidateSubGraph(graph.cc(), "Cc", path);
  ValidatePoints(graph.cf(), "Cf", path);
  ValidatePoints(graph.cc(), "Cc", path);
}

void ValidateGraphFor(const fmp::v1::Graph& graph, const std::string& graph_path, const fmp::v1::CSpace& cs) {
  ValidateCells(graph.cf(), "Cf", cs.prisms_size(), "prisms", cs, graph_path);
  ValidateCells(graph.cc(), "Cc", cs.items_size(), "items", cs, graph_path);
  ValidateSlabPhis(graph.cf(), "Cf", cs, graph_path);
  ValidateSlabPhis(graph.cc(), "Cc", cs, graph_path);
}

}  // namespace fmp::io
