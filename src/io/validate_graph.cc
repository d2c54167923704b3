// The structural validator of a graph artefact (proto/graph.proto): every arc between existing
// nodes, one cell coordinate per cell of a node, costs >= 0; against its cspace, every cell and
// C-edge it names exists; a flat arc names two contacts and the other item. See io/validate.h.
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

}  // namespace

void ValidateGraph(const fmp::v1::Graph& graph, const std::string& path) {
  if (!(graph.rho_mm_per_rad() > 0))
    Violation(path, "", "rho_mm_per_rad is " + Num(graph.rho_mm_per_rad()) + ", not > 0");
  ValidateSubGraph(graph.cf(), "Cf", path);
  ValidateSubGraph(graph.cc(), "Cc", path);
}

void ValidateGraphFor(const fmp::v1::Graph& graph, const std::string& graph_path, const fmp::v1::CSpace& cs) {
  ValidateCells(graph.cf(), "Cf", cs.prisms_size(), "prisms", cs, graph_path);
  ValidateCells(graph.cc(), "Cc", cs.items_size(), "items", cs, graph_path);
}

}  // namespace fmp::io
