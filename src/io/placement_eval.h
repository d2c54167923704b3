// The independent configuration oracle behind placement-check: how one configuration (x, y, phi) of
// the manipulated object relates to the static objects and to the workspace, decided by exact
// polygon intersection on the placed polygons (geometry/exact.h), never by the C-space
// decomposition. The soundness and coverage checks of cspace-build (tests/cspace/) compare the
// decomposition against it, so it must not share code with src/cspace/.
//
// Input lines: `[word...] <x> <y> <phi>` (mm, mm, rad): the configuration is the last three
// numbers of the line, earlier words are echoed back. Blank lines and lines whose first word
// starts with '#' are skipped. Output lines: `[word...] <class> <overlap_area_mm2> <distance_mm>`,
// numbers printed with %.17g.
#pragma once

#include <array>
#include <istream>
#include <string>

#include "geometry/types.h"
#include "io/task.h"

namespace fmp::io {

enum class PlacementClass {
  kFree,         // inside the workspace and no common point with any static object
  kTouching,     // inside the workspace, touches a static object, interiors disjoint
  kPenetrating,  // inside the workspace, interiors overlap a static object
  kOutside,      // the reference point is outside the x/y box or phi outside the phi range
};
// "free", "touching", "penetrating", "outside".
const char* PlacementClassName(PlacementClass c);

struct PlacementEvaluation {
  PlacementClass config_class = PlacementClass::kFree;
  // How the placed object relates to the static objects, whatever the workspace says (for an
  // `outside` configuration this is still computed).
  bool touching = false;
  bool penetrating = false;
  double overlap_area_mm2 = 0;  // sum over the static objects of the exact intersection area
  double distance_mm = 0;       // min boundary distance to the static objects; 0 when in contact
};

// Whether the reference point lies in the closed x/y box and phi in the closed phi range (any
// phi for a full-circle range). Exact comparisons, no tolerance.
bool InsideWorkspace(const TaskModel& task, const geometry::Pose& world_from_object);

// Evaluates one configuration. For a full-circle range phi is first wrapped to [-pi, pi] with
// std::remainder (as LoadTask does for the initial and goal configurations).
PlacementEvaluation EvaluatePlacement(const TaskModel& task, geometry::Pose world_from_object);

// The workspace as LoadTask reads it, one line for scripts (numbers %.17g):
// `x XMIN XMAX y YMIN YMAX phi PHIMIN PHIMAX full_circle 0|1 rho RHO\n` (mm, rad, mm/rad).
std::string WorkspaceLine(const TaskModel& task);

struct PlacementCounts {
  std::array<long, 4> per_class{};  // indexed by PlacementClass
  long total = 0;
};

// Reads every line of `in` (named `input_name` in messages), evaluates each configuration and
// returns the whole output text. A malformed line throws fmp::Error (kDataError):
// `line N: expected three numbers x y phi, got '...'`; nothing is returned then.
std::string EvaluatePlacementLines(const TaskModel& task, std::istream& in, const std::string& input_name,
                                   PlacementCounts* counts);

}  // namespace fmp::io
