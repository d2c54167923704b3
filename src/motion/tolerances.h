// Tolerances of the motion commands (src/motion) that are not beside the code that owns them in
// motion.h: named, with their unit and reason.
#pragma once

namespace fmp::motion {

// The Gram systems of unit generators (at most 3 x 3: ConeDistance's fit on its passive set) are
// solved by Gauss-Jordan; a pivot below this (dimensionless) is zero and the generators dependent.
constexpr double kGramPivot = 1e-12;
// ConeDistance (Lawson-Hanson NNLS) ends when no generator's gradient exceeds this times (1 + |f|).
constexpr double kNnlsGradient = 1e-12;

}  // namespace fmp::motion
