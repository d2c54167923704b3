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

// A vertex whose neighbouring edges leave the other object's edge line by no less than
// -kApplicabilityMm (mm) is applicable to it (DESIGN.md section 2: the neighbouring edges of the
// touching vertex stay outside the other object). Covers edge-edge contact up to rounding.
constexpr double kApplicabilityMm = 1e-7;

// Complementarity (Lemke): a pivot element below this (relative to the largest entry of its
// column) is zero; a complementarity residual below kLcpResidual (in the units of q velocity,
// mm/s, scaled by 1 + |v_c|) is accepted.
constexpr double kLcpPivot = 1e-12;
constexpr double kLcpResidual = 1e-8;
constexpr int kLcpMaxPivots = 200;

// Motion classification: a velocity in q below kRestSpeed * (1 + |v_c|) (mm/s) is rest (jam);
// a contact whose tangential speed is below that is sticking.
constexpr double kRestSpeed = 1e-9;

// Sub-steps of one simulated interval: at most this many contact events per control period
// before the step gives up (the object is then left where it is and the event is reported).
constexpr int kMaxSubSteps = 64;

// Post-stabilisation of the active contacts after a sub-step (a vertex sliding along an edge
// while rotating leaves the edge line at second order): at most this many Gauss-Newton passes.
constexpr int kProjectionPasses = 3;

}  // namespace fmp::sim
