// `render plan`: a picture of a plan (DESIGN.md section 4): the workspace box, the static objects
// (filled), the reference point's trace along every arc of the path (one <polyline class="trace
// free|contact"> per arc, sampled with graph::AtArc), the manipulated object at the end of every
// arc (the path's nodes, <polygon class="node-pose">, numbered 1..N-1) and, stronger, at the
// initial and goal configurations (<polygon class="manipulated">), a title (task name, flag,
// number of arcs, cost), a legend and a mm scale bar. A NON_FEASIBLE plan draws the task and puts
// the plan's explanation in the title area.
#pragma once

#include <string>

#include "plan.pb.h"

namespace fmp::render {

struct PlanOptions {
  double width_px = 900;
  int samples_per_arc = 32;  // pieces of each arc's trace
};

struct PlanSummary {
  int arcs = 0;
  int free_arcs = 0;
  int contact_arcs = 0;
  int labels = 0;          // node labels placed
  int labels_skipped = 0;  // left out for lack of room
};

// The SVG document. path names the plan in errors (its embedded task is validated).
std::string RenderPlan(const fmp::v1::Plan& plan, const std::string& path, const PlanOptions& options,
                       PlanSummary* summary = nullptr);

// "FREE", "GUARANTEED", "NON_GUARANTEED", "NON_FEASIBLE" (or "UNSPECIFIED").
std::string PlanFlagName(fmp::v1::PlanFlag flag);

}  // namespace fmp::render
