// graph-build's algorithm: the Cf-graph over C-prisms and the Cc-graph over C-items of a
// decomposition (thesis 4.1 and 4.3.2; DESIGN.md section 4).
#pragma once

#include "cspace/query.h"
#include "graph.pb.h"

namespace fmp::graph {

// The graph of a decomposition. The result has no header (the tool adds it).
fmp::v1::Graph BuildGraph(const cspace::CSpaceIndex& index);

// The C-edges of prism or item `cell` of the cspace.
std::vector<cspace::CEdgeDef> PrismCEdges(const fmp::v1::CSpace& cs, int prism);
std::vector<cspace::CEdgeDef> ItemCEdges(const fmp::v1::CSpace& cs, int item);

}  // namespace fmp::graph
