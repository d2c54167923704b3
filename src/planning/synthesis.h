// plan-synth's algorithm. This first form finds the nominal path (thesis 4.3.2, Path-Synthesis
// steps 1-3: connect the initial and goal configurations to the Cf-graph inside their C-prisms,
// search the minimum-cost path); the uncertainty evaluation of its arcs (Arc-Evaluation, 4.3.1),
// Find-Path's removal loop and Find-Patches come with the uncertainty module, and plan.proto
// already has their fields.
#pragma once

#include "cspace/query.h"
#include "graph.pb.h"
#include "io/task.h"
#include "plan.pb.h"

namespace fmp::planning {

// The nominal plan: flag FREE with its arcs labelled UNEVALUATED, or NON_FEASIBLE with an
// explanation. No header (the tool adds it).
fmp::v1::Plan SynthesizeNominal(const io::TaskModel& task, const cspace::CSpaceIndex& index,
                                const fmp::v1::Graph& graph);

}  // namespace fmp::planning
