// `render commands`: a picture of the motion commands (cmd-gen, thesis 4.4 and 4.5.1): over the
// task (workspace box, static objects, M at the initial and goal configurations), each motion's
// nominal C-arc as the reference point's trace (<polyline class="motion compliant|guarded">, a
// not-guaranteed motion also "not-guaranteed", dotted), its TCC termination domain at the arc's
// end (<circle class="tcc">: the eps_pr circle, the x-y projection of the eps_pr x eps_phir
// cylinder) and, on contact arcs with accommodation, the direction of the accommodation velocity
// v_f at the arc's middle (<line class="accommodation">, a fixed length: a direction).
#pragma once

#include <string>

#include "commands.pb.h"

namespace fmp::render {

struct CommandsOptions {
  double width_px = 900;
  int samples_per_arc = 32;  // pieces of each arc's trace
  double arrow_px = 18;      // length of a v_f arrow
};

// The SVG document. path names the commands in errors.
std::string RenderCommands(const fmp::v1::Commands& commands, const std::string& path, const CommandsOptions& options);

}  // namespace fmp::render
