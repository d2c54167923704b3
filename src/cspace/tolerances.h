// Every tolerance of the C-space construction, named and stated in one place. Decisions on the
// slice (union, labels, triangulation) are exact (geometry/free_slice.h); these tolerances only
// govern the closed-form curves evaluated in double precision.
#pragma once

namespace fmp::cspace {

// Critical orientations are found to this precision (rad), and candidates closer than it are
// one orientation (DESIGN.md section 2: "find them to 1e-9 rad").
constexpr double kPhiTolerance = 1e-9;

// A 2x2 face system is singular when |det| <= kSingularDet * |N1| |N2|.
constexpr double kSingularDet = 1e-12;

// A slice vertex is the vertex-vertex point b - R(phi) a when within this distance, relative to
// 1 + |vertex| (mm).
constexpr double kVertexMatch = 1e-7;

// A triple-contact root is an event where the meeting point lies within this distance (relative
// to 1 + |point|, mm) of the three contact segments and is not deeper than it inside an obstacle
// piece.
constexpr double kEventOnSegment = 1e-7;

// A triple-contact root this close (rad) to a closed-form parallel orientation, where the
// determinant also vanishes, is that orientation (a multiple root is only found to ~1e-8 rad).
constexpr double kSnapToParallel = 1e-6;

// A structure change found by bisection this close (rad) to a closed-form parallel orientation is
// attributed to the rounding of cos(phi), sin(phi) near it (CSpaceStats.rounding_orientations).
constexpr double kRoundingBand = 1e-7;

// A mid-slab triangle whose evaluated area is <= 0 but within kSliverArea * (L^2 + (1 + |p|) L)
// (L its longest side, |p| the size of its coordinates, mm) is a sliver below double precision,
// left out of the decomposition (CSpaceStats.sliver_triangles).
constexpr double kSliverArea = 1e-12;

// Samples per slab at which every triangle's signed area is checked to keep its sign.
constexpr int kAreaSamples = 32;

// Sections of prisms at a slab boundary overlap when their common area exceeds this (mm^2);
// C-items overlap when their common length exceeds kMinOverlapLength (mm).
constexpr double kMinOverlapArea = 1e-9;
constexpr double kMinOverlapLength = 1e-9;

// cspace-query sample draws free configurations at least this far (mm) from the contact and
// bound sides of their prism, so that an exact check on the placed polygons, made in double
// precision, can tell them from contacts; slivers thinner than that get fewer samples.
constexpr double kSampleMargin = 1e-9;

// A queried configuration within this distance (mm, relative to 1 + |p|) of a C-item is reported
// on the contact; within it of a C-prism's section it belongs to that prism (on a side shared by
// two prisms, or on a slab boundary, it belongs to all of them).
constexpr double kLocateContact = 1e-9;

}  // namespace fmp::cspace
