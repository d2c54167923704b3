// Every tolerance of the C-space construction, named and stated in one place. Decisions on the
// slice (union, labels, triangulation) are exact (geometry/free_slice.h); these tolerances only
// govern the closed-form curves evaluated in double precision.
//
// Units: a length tolerance is dimensionless, relative to the task's size: it applies in
// the task-local frame (cspace::Frame: centred on the workspace, unit = half its larger side), or,
// in world mm, multiplied by Frame::size. Angles are in rad, coefficient tests relative to the
// coefficients' own scale. None depends on where the task stands.
#pragma once

namespace fmp::cspace {

// A polygon vertex within kCollinearRelative times the polygon's largest |coordinate| of the
// segment joining its neighbours (and between them) is collinear: it takes no part in contacts,
// as an exactly collinear one (the model's SimplePolygon). Far above the rounding of a scaled
// input (1e-16 relative), far below every other tolerance.
constexpr double kCollinearRelative = 1e-12;

// Critical orientations are found to this precision (rad), and candidates closer than it are
// one orientation (DESIGN.md section 2: "find them to 1e-9 rad").
constexpr double kPhiTolerance = 1e-9;

// A 2x2 face system is singular when |det| <= kSingularDet * |N1| |N2|.
constexpr double kSingularDet = 1e-12;

// A slice vertex is the vertex-vertex point b - R(phi) a when within this distance (relative to
// the task size).
constexpr double kVertexMatch = 1e-7;

// A triple-contact root is an event where the meeting point lies within this distance (relative
// to the task size) of the three contact segments and is not deeper than it inside an obstacle
// piece.
constexpr double kEventOnSegment = 1e-7;

// The triple-contact determinant (a polynomial of degree <= 6 in tan(psi/2), from the local faces)
// vanishes identically when its largest coefficient is <= kTripleIdenticallyZero times the product
// of the three faces' coefficient sums (FaceScale, dimensionless in the local frame); its degree
// drops while the leading coefficient is <= kTripleDegreeDrop times the largest; an eigenvalue of
// its companion matrix is a real root when |imag| <= kTripleRealRoot (1 + |z|); Newton's polish
// uses central differences of step kTripleNewtonStep (rad) and stops below kTripleNewtonStop (rad).
constexpr double kTripleIdenticallyZero = 1e-11;
constexpr double kTripleDegreeDrop = 1e-14;
constexpr double kTripleRealRoot = 1e-6;
constexpr double kTripleNewtonStep = 1e-7;
constexpr double kTripleNewtonStop = 1e-13;

// A triple root near a parallel orientation snaps to it when the determinant there is <= this
// times the product of the FaceScales (local frame).
constexpr double kSnapDeterminant = 1e-12;

// Candidate triples: swept boxes (local frame) are kept when within kSweptBoxWorkspaceMargin of
// the workspace, and are neighbours when within kSweptBoxMargin of each other (relative to the
// task size).
constexpr double kSweptBoxWorkspaceMargin = 1e-6;
constexpr double kSweptBoxMargin = 1e-9;

// The slab certification: the structure is compared at the middle and kStructureProbe (rad, at
// most a quarter of the slab) from each end; a structure change, or a triangle's sign change, is
// located by bisection to kBisectPhi (rad), resp. kBisectTrianglePhi (rad).
constexpr double kStructureProbe = 1e-8;
constexpr double kBisectPhi = 1e-10;
constexpr double kBisectTrianglePhi = 1e-11;

// A polynomial (triple determinant or triangle area, in t = tan(psi/2)) has a root at a
// closed-form orientation t0 (a parallel orientation, a slab end) when |p(t0)| <= kKnownRootResidual
// * sum |p_k| max(1, |t0|)^k (relative to its coefficients); it is divided out as often as that holds, so that a
// multiple root there (found only to eps^(1/m) rad otherwise: 5e-6 rad for m = 3) is exact.
constexpr double kKnownRootResidual = 1e-10;

// A triple-contact root where the polynomial's derivative vanishes to kMultipleRootSlope of its
// coefficients' size is a double root, relocated as the derivative's root if that lies within
// kMultipleRootMove (rad) and is a root to kKnownRootResidual (RefineDoubleRoot).
constexpr double kMultipleRootSlope = 1e-6;
constexpr double kMultipleRootMove = 1e-6;

// A multiple root at a closed-form orientation that the rounding of the input (a task scaled by
// 0.01, turned by 30 deg) split into several real roots up to ~1e-7 rad apart is one root there
// when a disc of at most kRootClusterRad (rad) around it holds exactly that many roots, certified
// by Pellet's theorem on the polynomial's Taylor coefficients with their error bounds (events.cc
// ClusterAt). The coefficients of a triple determinant are taken to be exact to
// kTripleCoefficientRounding units of rounding of the sum of their terms' magnitudes.
// cspace-build --verify-slabs does not probe inside such a disc (it probes just beyond), and the
// structure probe of a slab end lies beyond it (docs/DECISIONS.md "Root clusters").
constexpr double kRootClusterRad = 1e-6;
constexpr double kTripleCoefficientRounding = 32;

// A triple-contact root this close (rad) to a closed-form parallel orientation, where the
// determinant also vanishes, is that orientation (a multiple root is only found to ~1e-8 rad).
constexpr double kSnapToParallel = 1e-6;

// Within this distance (rad) of a closed-form parallel orientation a slice made with R(phi)
// rounded in double is not decisive (cos phi rounds to 1 for |phi| < 1.05e-8 near phi = 0): no
// slab end is probed there (the probe goes just beyond it), --verify-slabs slices it under an
// exact rotation instead, and a sign change that only the fixed area samples see there counts in
// CSpaceStats.rounding_orientations.
constexpr double kRoundingBand = 1e-7;

// cspace-build --verify-slabs slices each slab end within kRoundingBand of a parallel orientation
// under an exact rotation at kBandProbes points, kRoundingBand / 10^(k + 1/2) (k = 0, 1, ...) from
// that orientation: 3.2e-8 rad (mid-band) and 3.2e-9 rad (where cos rounds to exactly 1 near
// phi = 0). Each costs about one slice (drafted-800: 666 such ends, ~65 ms each).
constexpr int kBandProbes = 2;

// A mid-slab triangle whose area evaluated in the local frame is <= 0 but within
// kSliverArea * (L^2 + (1 + |p|) L) (L its longest side, |p| the size of its coordinates, both
// local) is a sliver below double precision, left out of the decomposition
// (CSpaceStats.sliver_triangles).
constexpr double kSliverArea = 1e-12;

// A triangle's area polynomial (TriangleAreaRoots) certainly has no root inside the slab when its
// constant term exceeds the sum of the other terms' bounds by this relative margin (for the
// rounding of that sum); only the others get their roots computed.
constexpr double kNoRootMargin = 1e-9;

// Fixed samples per slab at which every triangle's signed area is checked to keep its sign, an
// assertion after the algebraic check (TriangleAreaRoots): a sign change only they find counts in
// CSpaceStats.bisection_orientations (rounding_orientations within kRoundingBand of a parallel
// orientation, where the area is at the level of the rounding of cos and sin).
constexpr int kAreaSamples = 32;

// Sections of prisms at a slab boundary overlap when their common area exceeds this (mm^2);
// C-items overlap when their common length exceeds kMinOverlapLength (mm). (World mm: the graph
// builder applies the same area test to its nodes, src/graph/build.cc.) Two segments lie on one
// line when the second is within kSameLine (1 + |first|) (mm) of the first's line.
constexpr double kMinOverlapArea = 1e-9;
// The triangle-overlap prefilter (sections.cc SeparatedBySide): a triangle whose vertices lie
// outside a side of the other by more than kClipSeparation x the side's length (L1) x the largest
// coordinate (dimensionless; ~1000x the rounding of the points the clipping cuts) has no overlap.
constexpr double kClipSeparation = 1e-12;
constexpr double kMinOverlapLength = 1e-9;
constexpr double kSameLine = 1e-9;

// cspace-query sample draws free configurations at least this far from the contact and bound
// sides of their prism (relative: times 1 + |p|, p in world mm, the precision of the placed
// polygons' coordinates), so that an exact check on the placed polygons, made in double
// precision, can tell them from contacts; slivers thinner than that get fewer samples.
constexpr double kSampleMargin = 1e-9;

// A queried configuration within this distance (relative: times 1 + |p|, p in world mm) of a
// C-item is reported on the contact; within it of a C-prism's section it belongs to that prism (on
// a side shared by two prisms, or on a slab boundary, it belongs to all of them).
constexpr double kLocateContact = 1e-9;

// Newton's iteration on a polynomial in t = tan(psi/2) stops once its step is below this (relative:
// times 1 + |t|): the unit roundoff of t, below which a step changes nothing.
constexpr double kNewtonStepRelative = 1e-16;

// Pellet's test (ClusterAt, events.cc) accepts a disc only when the leading term exceeds the sum of
// the others by this relative margin, so that a rounding-level tie never certifies a cluster.
constexpr double kPelletMargin = 1e-12;

}  // namespace fmp::cspace
