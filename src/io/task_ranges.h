// The physical range of every value of a task beyond its geometry (docs/TASKS.md "The range a
// task must lie in", docs/ROBUSTNESS.md): the uncertainty bounds, friction, forces and control parameters a
// real planar assembly can have. io::ValidateTask refuses a task beyond them (kDataError, naming
// the field, its value and the limit), so that no stage meets a value that overflows its arithmetic
// or its work (an uncertainty of 1e308 mm, a control period of 1e-9 s); the same ranges hold for
// the task an uncertainty scale makes (plan-synth, motion-eval, execute, robot-sim
// --uncertainty-scale; the scale a commands artefact records).
//
// A new task value gets its range here, in the same form: a named limit with its unit and reason,
// checked by CheckTaskRanges and named in docs/TASKS.md.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "io/task.h"

namespace fmp::io {

// Lengths of uncertainty (eps_pr, eps_s, eps_m, sigma_s, sigma_m) and the goal tolerance are at most
// the task's size (TaskSizeMm): an uncertainty beyond the whole task bounds nothing.
// Rotations of uncertainty (eps_phir, theta_s, theta_m) are at most a quarter turn (rad): beyond it
// the orientation is not known at all, and the evaluation's work grows with the rotation (at 180
// deg motion-eval takes 10 times as long as at 90 deg on peg-in-hole).
constexpr double kMaxRotationUncertaintyRad = M_PI / 2;
// The goal's orientation tolerance is at most a half turn (rad): every orientation is within it.
constexpr double kMaxGoalToleranceRad = M_PI;
// Coulomb friction coefficients (dimensionless) are at most this: beyond it the contact of rigid
// parts is not Coulomb friction (dry metals and plastics: 0.1 to 1.5).
constexpr double kMaxFriction = 10;
// Forces (f_d, the force limit, eps_f), N: from a millinewton (below any force sensor's
// resolution) to 10 kN (beyond any fine-motion task). Torques (eps_tau, N*mm) up to kMaxForceN
// times the task's size.
constexpr double kMinForceN = 1e-3;
constexpr double kMaxForceN = 1e4;
// The force a motion's termination asks for (TCF's min_force_n, a multiple of eps_f or f_d:
// motion.h) is at most this, N.
constexpr double kMaxTerminationForceN = 10 * kMaxForceN;
// The damping matrix B's diagonal (thesis eq. 4.1), N*s/mm: the accommodation A f_d = f_d / b of the
// default f_d (5 N) between 5e-3 and 5e3 mm/s.
constexpr double kMinDampingNsPerMm = 1e-3;
constexpr double kMaxDampingNsPerMm = 1e3;
// The control period, s: 10 microseconds (a 100 kHz loop) to 10 s.
constexpr double kMinControlPeriodS = 1e-5;
constexpr double kMaxControlPeriodS = 10;
// The nominal speed, mm/s: at most 10 m/s (faster than any robot's fine motion) ...
constexpr double kMaxSpeedMmS = 1e4;
// ... and at least so fast that a motion across the task's size takes at most this many control
// periods (a motion's period budget, execute's kBudgetFactor times it, stays far within an int).
constexpr double kMaxPeriodsAcrossTask = 1e6;
// The environment stiffness estimate k_m, N/mm: at most that of steel on steel (1e7).
constexpr double kMaxStiffnessNPerMm = 1e7;
// The control defaults (task.proto Control) where a field is 0.
constexpr double kDefaultSpeedMmS = 5;
constexpr double kDefaultControlPeriodS = 0.032;

// The task's size, mm: the diagonal of the bounding box of its workspace box and static objects (in
// the workspace frame), plus the diameter of the manipulated object about its reference point.
// Translation invariant, unlike its scale S.
double TaskSizeMm(const TaskModel& t);

// A value beyond its range: the field as the task names it, its value in the field's unit, and the
// limit with its reason ("it must be at most 201 mm (the task's size: ...)").
struct RangeViolation {
  std::string field;
  double value = 0;
  std::string unit;  // " mm", " deg", "" (dimensionless), ...
  std::string limit;
};

// The first uncertainty bound of t times k (ScaleUncertainty's bounds, the friction range about
// its middle) beyond its range, or nullopt.
std::optional<RangeViolation> UncertaintyBeyondRange(const TaskModel& t, double k);

// Every value of t within its range (uncertainty, friction, control), or kDataError at path:
// "field 'uncertainty.eps_s_mm' is 1e+308 mm; it must be at most 201 mm (the task's size: ...)".
void CheckTaskRanges(const TaskModel& t, const std::string& path);

// The task's uncertainty times k (an option, e.g. "--uncertainty-scale") within the ranges, or a
// usage error: "option --uncertainty-scale 1e+08 makes field 'uncertainty.eps_s_mm' 5e+08 mm; it
// must be at most ...". k must be finite and >= 0 (the caller's check).
void CheckUncertaintyScale(const TaskModel& t, double k, const std::string& option);
// The same for a scale an artefact records (its field `field` at path): kDataError.
void CheckRecordedUncertaintyScale(const TaskModel& t, double k, const std::string& path, const std::string& field);

// Warns (on stderr) about static objects whose interiors overlap, or one of which lies inside
// another: legal (the obstacle is their union), but rarely what was meant.
void WarnOverlappingStatics(const TaskModel& t, const std::string& path);

}  // namespace fmp::io
