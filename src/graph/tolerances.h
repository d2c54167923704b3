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
// Only sections whose directions agree within kFlatPrefilterRad (rad) and whose lines' offsets
// from the task's centre agree within kFlatPrefilterOffset (1 + size) mm (size: the task-local
// frame's unit, half the workspace's larger side) are tested for a flat section: a prefilter, wider
// than the collinearity the test itself requires (both ends within kSameLine (1 + L_a) of a's
// line) for sections longer than about 1e-3 (1 + size) mm, whose directions the rounding of their
// ends (1e-12 of the coordinates) cannot turn by 1e-6 rad; a flat section of a shorter one is left
// out.
constexpr double kFlatPrefilterRad = 1e-6;
constexpr double kFlatPrefilterOffset = 1e-6;

// A prism's section at phi is a triangle while |det| of its sides exceeds this fraction of their
// squared lengths (dimensionless): below it the section is a segment or a point (its C-edges meet,
// at a slab's end) and a point's cell coordinates are taken along its longest side.
constexpr double kDegeneratePrismRelative = 1e-12;

}  // namespace fmp::graph
