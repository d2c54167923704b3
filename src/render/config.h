// `render config`: a picture of one Configuration-Evaluation (thesis 4.3.1; motion-eval's
// verdict): the static objects, the manipulated object at the observed configuration c_o (solid),
// the commanded velocity (an arrow at the reference point), each compatible contact situation as
// a ghost of the object at its nominal contact configuration c_A (dashed; green when compliant,
// red when not), and at each basic contact its force domain: the directions in the plane that the
// contact's reactions can take over every deviation (a wedge; the planar projection of G'), and
// a title with the verdict.
#pragma once

#include <string>

#include "planning/evaluation.h"

namespace fmp::render {

struct ConfigOptions {
  double width_px = 900;
};

std::string RenderConfig(const io::TaskModel& task, const planning::Evaluator& ev,
                         const planning::ConfigurationVerdict& verdict, const ConfigOptions& options);

}  // namespace fmp::render
