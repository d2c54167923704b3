// `render graph`: the Cf-graph (graph.proto) over the slice of its decomposition at an
// orientation. The slice is drawn as `render slice` draws it (RenderSlice); over it, the Cf-nodes
// of the prisms of the slab shown (a node belongs to the prisms listed in its cells): a node at the
// slab's mid-orientation as a filled dot (<circle class="cf-node mid">), a slab-overlap node on the
// slab's lower or upper boundary as a ring (<circle class="cf-node overlap">), each at its (x, y);
// and the Cf-arcs in those prisms as straight segments between their nodes' (x, y)
// (<line class="cf-arc">): a projection onto the slice, not the arcs' true shape.
#pragma once

#include <string>

#include "cspace/query.h"
#include "graph.pb.h"
#include "render/slice.h"

namespace fmp::render {

struct GraphSummary {
  int slab = -1;
  int nodes = 0;          // drawn
  int overlap_nodes = 0;  // of them, slab-overlap nodes
  int arcs = 0;           // drawn
};

// The SVG document. index holds the cspace read from cspace_path; graph (read from graph_path)
// must have been built from it (the caller checks the lineage). options as for RenderSlice
// (phi_rad, width, view, ids); its overlay, title, extra_line and extra_legend are set here.
std::string RenderGraph(const cspace::CSpaceIndex& index, const std::string& cspace_path, const fmp::v1::Graph& graph,
                        const std::string& graph_path, SliceOptions options, GraphSummary* summary = nullptr);

}  // namespace fmp::render
