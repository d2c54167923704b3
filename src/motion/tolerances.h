// Tolerances of the motion commands (src/motion) that are not beside the code that owns them in
// motion.h: named, with their unit and reason.
#pragma once

namespace fmp::motion {

// The Gram systems of unit generators (at most 3 x 3: ConeDistance's fit on its passive set) are
// solved by Gauss-Jordan; a pivot below this (dimensionless) is zero and the generators dependent.
constexpr double kGramPivot = 1e-12;
// ConeDistance (Lawson-Hanson NNLS) ends when no generator's gradient exceeds this times (1 + |f|).
constexpr double kNnlsGradient = 1e-12;

// Two contacts holding at an arc's end are one face's (an edge of M flush on an edge of S: its two
// vertex-on-edge contacts) when their unit normals' dot product is at least this (dimensionless;
// 1 - 1e-9 is a turn of about 0.003 degrees, the rounding of the arcs' ends).
constexpr double kSameFaceNormalDot = 1 - 1e-9;

}  // namespace fmp::motion
