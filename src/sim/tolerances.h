// Every tolerance of the simulator (src/sim), named and stated in one place with its unit. The
// simulator decides contact and penetration in double precision on the placed polygons; these
// constants say how far that decision may be from the exact one (docs/SIMULATION.md).
#pragma once

namespace fmp::sim {

// A vertex within this distance (mm) of an edge of the other object (its perpendicular foot on
// the edge) is in contact with it: the contact takes part in the complementarity problem.
constexpr double kContactDistanceMm = 1e-5;

// No step ever ends with a vertex deeper than this (mm) inside the other object: a step that
// would is cut at the contact event (time of impact by bisection).
constexpr double kPenetrationToleranceMm = 1e-6;

// The contact event is located by bisection on the step length until the remaining interval moves
// no point of M by more than this (mm); the new contact is then within kContactDistanceMm.
constexpr double kEventLocationMm = 2e-6;

// A vertex whose neighbouring vertices lie no deeper than kApplicabilityMm (mm) below the other
// object's edge line is applicable to it (DESIGN.md section 2: the neighbouring edges of the
// touching vertex stay outside the other object). Larger than the contact distance, so that an
// edge-edge contact whose far end sits inside the penetration tolerance keeps both its ends.
constexpr double kApplicabilityMm = 2 * kContactDistanceMm;

// Complementarity (Lemke): a pivot element below this (relative to the largest entry of its
// column) is zero; a complementarity residual below kLcpResidual times the size of the problem
// (1 + |q| + |M z|, mm/s) is accepted. Near-parallel contacts (an edge-edge contact at a slight
// angle) make the problem nearly degenerate and cost the tableau ~1e-8 of relative precision.
constexpr double kLcpPivot = 1e-12;
constexpr double kLcpResidual = 1e-6;
constexpr int kLcpMaxPivots = 200;
// Where Lemke's method fails in floating point, problems of at most this many unknowns are solved
// by enumerating their complementary bases (2^n small solves; lcp.h).
constexpr int kLcpEnumerateMax = 12;
// Where neither finds a verified solution (redundant contacts make M singular), Lemke's method on M
// plus this (relative to 1 + its largest entry) times the identity: a compliance far below the
// residual the solution is then verified to against M itself.
constexpr double kLcpRegularization = 1e-9;

// Contacts whose generalized normals differ by at most kSameNormal (relative) are one constraint;
// contacts whose generalized tangents differ by at most kSameTangent (relative; the ends of an
// edge-edge contact share the tangent exactly, near-parallel edges nearly) share one friction
// variable in the LCP (physics.cc).
constexpr double kSameNormal = 1e-9;
constexpr double kSameTangent = 1e-7;

// Motion classification: a velocity in q below kRestSpeed * (1 + |v_c|) (mm/s) is rest (jam);
// a contact whose tangential speed is below that is sticking.
constexpr double kRestSpeed = 1e-7;

// Sub-steps of one simulated interval: at most this many contact events per control period
// before the step gives up (the object is then left where it is and the event is reported).
constexpr int kMaxSubSteps = 64;

// Post-stabilisation of the active contacts after a sub-step (a vertex sliding along an edge
// while rotating leaves the edge line at second order): at most this many Gauss-Newton passes.
constexpr int kProjectionPasses = 3;

// Lemke's ratio test: two ratios within kLcpRatioTie (relative: times 1 + |ratio|) are a tie, broken
// in favour of the artificial variable, then lexicographically; entries of the lexicographic rule
// within kLcpRatioTie (absolute) are equal. ~500 units of rounding: a tie that rounding split must
// not decide the pivot.
constexpr double kLcpRatioTie = 1e-13;

// InConeOf (physics.cc): three cone generators whose determinant is below this (dimensionless:
// generalized normals and tangents are of unit scale) are dependent and give no basis; a vector is
// in a cone when its non-negative weights reproduce it within kConeMembership (relative).
constexpr double kConeBasisDeterminant = 1e-12;
constexpr double kConeMembership = 1e-9;

// ScrewMotion: below this rotation in one step (rad) sin(th)/th and (1 - cos th)/th are taken from
// their series (the closed forms lose their digits to cancellation there).
constexpr double kScrewSeriesRad = 1e-6;

// A contact is loaded when its normal reaction exceeds kLoadedReaction (relative: times 1 + the
// damper's force of the command, N); below it the reaction is the LCP solution's rounding.
constexpr double kLoadedReaction = 1e-12;

// Post-stabilisation stops once every loaded contact's gap is within this fraction of
// kPenetrationToleranceMm; a sub-step is "at rest" when its point speed times the remaining time
// moves M by less than this fraction of kEventLocationMm (dimensionless fractions).
constexpr double kProjectionDoneFraction = 1e-3;
constexpr double kRestStepFraction = 1e-3;

// A horizon that is a whole number of control periods up to rounding is that many periods, not
// one more (dimensionless, in periods).
constexpr double kPeriodRounding = 1e-9;

// The tracking error of a simulated motion counts as zero below this (mm): both zero is "shrank".
constexpr double kZeroErrorMm = 1e-9;

}  // namespace fmp::sim
