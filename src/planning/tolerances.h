// Every tolerance of the planning module (Arc-Evaluation and Path-Synthesis, thesis 4.3), named and
// stated in one place with its unit. The uncertainty bounds come from the task; these only absorb
// double-precision rounding (src/uncertainty/tolerances.h holds the evaluation's own).
#pragma once

namespace fmp::planning {

// An arc's tangent at parameter s is the central difference of AtArc over s +- kTangentStepS
// (dimensionless, s in [0, 1]): small against the arc, large against the rounding of AtArc.
constexpr double kTangentStepS = 1e-6;

// Arc-Evaluation halves its parameter step until consecutive configurations are at most eps_pr
// apart in q, but not below this (dimensionless, in s): a step that small is a point of the arc.
constexpr double kMinArcStepS = 1e-12;

// A guarded arc's end is felt where its final tangent runs into each contact beginning there: the
// cosine between the tangent and the contact's inward generalized normal (q: mm, rho rad) is at least
// kArrivalCos (dimensionless; about 0.6 degrees from running along the face).
constexpr double kArrivalCos = 0.01;

// A configuration's phi lies in the task's range when it is within kPhiRangeSlackRad (rad) of it:
// the rounding of a degree value given on the command line.
constexpr double kPhiRangeSlackRad = 1e-12;

// Configurations an artefact records (a plan's or a commands artefact's arcs, planning/references.h)
// lie within the task's workspace and phi range to these slacks, relative to 1 + the task's scale S
// (mm) and in rad: the rounding of a point computed on a workspace bound.
constexpr double kRecordedWorkspaceSlackRelative = 1e-6;
constexpr double kRecordedPhiSlackRad = 1e-6;
// An arc's recorded end configuration matches the one its cell gives (graph::AtArc, which made it)
// to this distance, relative to 1 + S (mm; rad for phi): the same computation gives the same
// doubles, the slack is for another build's rounding.
constexpr double kEndMatchRelative = 1e-9;

// CheckObservedMotion (the simulator's check of a verdict): observed and predicted motion agree
// within kObservedMotionRelative (relative: times 1 + |v_t|, mm/s in q).
constexpr double kObservedMotionRelative = 1e-6;

// Reports (motion-eval's JSON, plan-synth's explanation) print a value below this in magnitude as
// 0: it is the rounding of a zero, and "-3.1e-17" would read as a result.
constexpr double kPrintedZero = 1e-12;

// Find-Patches: where every move into (out of) contact of a run's patches is ambiguous, a patch may
// replace up to this many path arcs more, before (after) the run, one at a time. A count, not a
// tolerance; it bounds the patches tried per run to K + 1 times the square of --patch-candidates.
constexpr int kPatchWidenArcs = 4;
// An error across the nominal trajectory below this (mm, in q) is none: the rounding of a
// configuration computed on the trajectory (Evaluator::ErrorRate).
constexpr double kOnTrajectoryMm = 1e-9;
// ... and a rate of its growth below this times the nominal speed is none either (mm/s per mm/s).
constexpr double kOnTrajectoryRate = 1e-9;
// Two contacts whose faces' normals at a configuration agree to this (cosine) are one face's
// (OnFaceOf: an edge of M flush on an edge of S, or a flush section of a face that goes on into the
// next along the same line); 1 - 1e-9 is a turn of about 0.003 degrees, the rounding of the arcs'
// ends.
constexpr double kSameFaceNormalDot = 1 - 1e-9;

}  // namespace fmp::planning
