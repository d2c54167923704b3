// The command-line values that several tools share, parsed here so that the library takes typed
// values: --config and --velocity (motion-eval CSPACE, render config) and --uncertainty-scale
// (plan-synth, motion-eval, render config). Bad text is a usage error (exit 1) naming the option
// and the value; what the value means for the task is the library's to check.
#pragma once

#include <string>

#include "common/cli.h"
#include "planning/evaluation.h"

namespace fmp::tools {

// --uncertainty-scale K: a finite factor >= 0; absent or empty: 1.
double UncertaintyScaleOption(const Args& args);

// --config X,Y,PHI_DEG and --velocity VX,VY,WZ_DEG_S: three finite numbers each (mm, mm, deg and
// mm/s, mm/s, deg/s), the velocity not zero. Returned in radians, with the configuration's name for
// messages ("--config 80,40,0").
struct CommandOptions {
  planning::Configuration c;               // mm, mm, rad
  planning::Vec3 velocity_rad_s{0, 0, 0};  // mm/s, mm/s, rad/s
  std::string what;
};
CommandOptions ParseCommandOptions(const Args& args);

// The full evaluation of the command given by --config, --velocity and --uncertainty-scale on the
// cspace read from `path`.
planning::CommandEvaluation EvaluateCommandOptions(const Args& args, const fmp::v1::CSpace& cspace,
                                                   const std::string& path, bool into_goal = false);

}  // namespace fmp::tools
