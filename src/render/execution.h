// Pictures of execute's trace (thesis 4.5; docs/EXECUTION.md "Pictures"):
//   `render execution`: one kept trial as an SVG animation (SMIL, no script, no external
//   resource): over the task's static objects (nominal: the trace does not keep the world's
//   displacements), M at its real configuration moving (<g class="object"> with one
//   <animateTransform> key frame per kept sample), the measured force as an arrow at the reference
//   point (<line class="force-arrow">, animated with the same key frames), the reference point's
//   real path, the world's goal; below, a plot over time of the measured force magnitude (x, y
//   part; <polyline class="plot force">) and of the distance of the real reference point to the
//   world's goal (<polyline class="plot distance">), one point per sample, with the motion
//   boundaries (<line class="motion-boundary">) and the trial's outcome in the title.
//   `render trials`: the final real positions of all trials (<circle class="trial OUTCOME">,
//   one per trial, OUTCOME as in OutcomeClass), M's outline at its final pose for up to
//   TrialsOptions::max_outlines trials, the world goals as small crosses, a legend with the
//   count of each outcome.
#pragma once

#include <string>

#include "trace.pb.h"

namespace fmp::render {

// The class (and legend name) of an outcome: "success", "off-goal", "jammed",
// "unexpected-contact", "excessive-force", "timeout", "left-workspace", "robot-failure",
// "infeasible" ("unspecified" for 0).
std::string OutcomeClass(fmp::v1::TrialOutcome outcome);

struct ExecutionOptions {
  int trial = -1;  // the trial drawn; -1: the first kept one
  double width_px = 900;
  double plot_height_px = 220;
  double seconds_per_s = 1;  // playback: animation seconds per simulated second (at least 2 s in all)
};

// `render execution`. Throws fmp::Error kDataError (file: path) when the trial was not kept (the
// message names the kept ones) or the trace keeps none.
std::string RenderExecution(const fmp::v1::Trace& trace, const std::string& path, const ExecutionOptions& options);

struct TrialsOptions {
  bool around_task = false;  // false: zoom around the goal region; true: the whole task
  double width_px = 900;
  int max_outlines = 200;  // M's outline at the final pose for the first this many trials
};

// `render trials`.
std::string RenderTrials(const fmp::v1::Trace& trace, const std::string& path, const TrialsOptions& options);

}  // namespace fmp::render
