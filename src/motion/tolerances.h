// Tolerances of the motion commands (src/motion) that are not beside the code that owns them in
// motion.h: named, with their unit and reason.
#pragma once

namespace fmp::motion {

// The accommodation's Gram system (eq. 4.8, at most 3 x 3 over generators of unit scale) is
// solved by Gauss-Jordan; a pivot below this (dimensionless) is zero and the generators dependent.
constexpr double kGramPivot = 1e-12;

}  // namespace fmp::motion
