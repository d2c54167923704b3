// The tolerances of graph-build beyond those of the C-space (cspace/tolerances.h), named and
// stated in one place.
#pragma once

namespace fmp::graph {

// Flat contacts (Arc.KIND_FLAT): a point lies on a flat section, and two flat nodes are one, when
// within kOnFlat (1 + |p|) mm, p the point in world mm (the precision of C-edge points evaluated
// in double precision; the same scale as cspace::kLocateContact). Two C-items' sections at a
// parallel orientation form a flat section when they lie on one line (cspace::OverlapLength, to
// cspace::kSameLine) and overlap by more than cspace::kMinOverlapLength.
constexpr double kOnFlat = 1e-9;
// Only sections whose directions agree within this angle (rad) are tested for a flat section: a
// prefilter, wider than the collinearity the test itself requires (both ends within kSameLine
// (1 + L_a) of a's line) for every section longer than 2e-6 (1 + L_a) mm; a flat section of a
// shorter one (not 2 micrometres on a part of 1 mm) is left out.
constexpr double kFlatPrefilterRad = 1e-3;

}  // namespace fmp::graph
