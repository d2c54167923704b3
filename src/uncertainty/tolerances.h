// Every tolerance of the uncertainty evaluation (DESIGN.md section 3, thesis 4.3.1), named and
// stated in one place with its unit. The bounds themselves (eps_pr, eps_s, ...) come from the task;
// these only absorb double-precision rounding, and each is applied in the conservative direction
// (a contact is compatible a little further out, a sign is "uncertain" a little earlier).
#pragma once

namespace fmp::uncertainty {

// A contact is compatible with a configuration when its feature lies within the uncertainty
// radius plus this slack (mm): the rounding of placing a polygon in double precision.
constexpr double kCompatibleSlackMm = 1e-9;

// A sign test on a quantity of size S (a dot product of unit-scale vectors, the bound of an
// interval) counts as zero within kSignTolerance * (1 + S): such a value is "either sign" and
// puts a command in its border's band.
constexpr double kSignTolerance = 1e-12;

// Phase-1 simplex of the force-domain intersection test: pivots smaller than this are zero, and
// the two cones meet when the artificial residual is at most kLpFeasibility (generators are
// scaled to unit length first).
constexpr double kLpPivot = 1e-11;
constexpr double kLpFeasibility = 1e-9;

// The interval evaluation of the motion-region borders splits the deviation box at most this many
// times (2^depth boxes) before it calls a command's sense uncertain.
constexpr int kBandSplitDepth = 6;

// The enclosure of a situation's reactions under a command (load_bound.h) splits the deviation box
// (4 dimensions per contact) uniformly kLoadUniformDepth times (2^depth boxes, for a tight cone),
// and at most kLoadSplitDepth times where a load may vanish before it gives up (the whole G'_S).
constexpr int kLoadUniformDepth = 4;
constexpr int kLoadSplitDepth = 10;
// ... and gives up (the whole G'_S) after this many enclosures of one situation.
constexpr int kLoadEnclosureBudget = 256;
// The cone of the reactions' enclosures is reduced to its extreme rays by a central projection
// onto a plane; it is used only when every point lies at least this cosine inside (pointed cone).
constexpr double kConeProjection = 1e-6;

// Arc-Evaluation samples configurations at most eps_pr apart in q; with eps_pr below this (mm)
// the spacing is this instead (eps_pr = 0 would need infinitely many).
constexpr double kMinArcStepMm = 1e-3;

// A plan arc ends at the task's contact goal when its end lies within kAtGoalRelative (1 + S) mm of
// the goal (S the task's scale) and kAtGoalRad in phi (planning::Evaluator::EndsAtContactGoal).
constexpr double kAtGoalRelative = 1e-9;
constexpr double kAtGoalRad = 1e-9;

// The spatial index of the basic contacts (contact_domain.cc) uses cells at least this large (mm),
// so that a tiny object over a large scene does not make a grid of billions of cells.
constexpr double kMinIndexCellMm = 1e-3;

// Two lines with unit directions whose cross product is below this (dimensionless) are parallel:
// they have no single intersection point (the CCD boundary tests then use the other primitives).
constexpr double kParallelLines = 1e-14;

// A line or circle that misses a circle by at most kTangentSlack (relative: times 1 + r^2, mm^2,
// on h^2 = r^2 - d^2) touches it: rounding of a tangency must not lose the touching point.
constexpr double kTangentSlack = 1e-9;

// Gaussian elimination of the damper's small systems (n <= 3, entries of unit scale): a pivot
// below this (dimensionless) is zero and the system singular.
constexpr double kDamperPivot = 1e-13;

// The weights of a reaction on three cone generators (damper.cc, jamming) are non-negative when
// they exceed -kNegativeWeight (N): the rounding of a weight that is exactly zero.
constexpr double kNegativeWeight = 1e-9;

// The simplex's ratio test (force_domain.cc): ratios within this (absolute, generators scaled to
// unit length) are a tie, broken by the lower basis index (Bland's rule, so it cannot cycle).
constexpr double kLpRatioTie = 1e-15;

// The placement model's pair test samples M's rotation relative to the static object at this step
// (rad), each sample widened by the lever's sweep over half a step.
constexpr double kPairRotationStepRad = 1e-3;
// The most rotation samples of one placement pair test (PairAboutPivot).
constexpr int kMaxPairRotationSamples = 64;

}  // namespace fmp::uncertainty
