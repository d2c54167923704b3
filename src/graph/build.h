// graph-build's algorithm: the Cf-graph over C-prisms and the Cc-graph over C-items of a
// decomposition (thesis 4.1 and 4.3.2; DESIGN.md section 4), in the form proto/graph.proto stores
// (nodes once each, in-cell arcs implied by their cells); graph/index.h is the readers' view.
#pragma once

#include "cspace/query.h"
#include "graph.pb.h"
#include "graph/index.h"

namespace fmp::graph {

// The graph of a decomposition. The result has no header (the tool adds it).
fmp::v1::Graph BuildGraph(const cspace::CSpaceIndex& index);

}  // namespace fmp::graph
