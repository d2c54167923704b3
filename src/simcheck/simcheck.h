// The check of the evaluation by simulation (DESIGN.md section 6): a verdict of
// Configuration-Evaluation (thesis 4.3.1) at an observed configuration c_o under a command v_t is
// a promise about every world inside the task's bounds; this module runs v_t from c_o in sampled
// worlds (sim::SampleWorld, sim::SimulateCommandedMotion) and says, world by world, whether what
// happened agrees with the promise (docs/EVALUATION.md, "The check by simulation"):
//  - COMPLIANT: the contact that occurs (if any) is one of C(c_o), and the motion complies (the
//    predicted sense of sliding and of rotation at each contact, no sticking, no jamming) and
//    reduces the error (planning::CheckObservedMotion);
//  - GUARDED: every contact of C(c_o) that occurs is identified by its force (the sensed force
//    lies in its own force domain and in no domain disjoint from it), and compliant situations
//    move as predicted;
//  - AMBIGUOUS: nothing is promised; what happened is reported.
// A contact is judged by the verdict of the configuration where it occurred: c_o's when that is
// within the Arc-Evaluation spacing of c_o, else Configuration-Evaluation at that configuration
// c_1 (a backed-off start, or a contact after free travel). Condition 2 (error-corrective) is
// reported apart: it is the seed's nominal condition, not an outer bound (docs/EVALUATION.md).
// The glue between fmp::sim (the independent physics) and fmp::planning (the evaluation): the
// physics core knows nothing of the planner.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/task.h"
#include "planning/evaluation.h"
#include "sim/simulate_motion.h"

namespace fmp::simcheck {

struct SimCheckOptions {
  double horizon_s = 0.25;                         // how long v_t is held (rounded up to control periods)
  double max_back_off_mm = 20;                     // a penetrating real start is moved back along -v_t at most this far
  bool shape_errors = false;                       // sim::SampleOptions::shape_errors
  sim::WorldKind only = sim::WorldKind::kNominal;  // sim::SampleOptions::only
  // Simulate the worlds whose contact goal penetrates or no longer touches (WorldStatus::
  // kGoalNotContact; with shape_errors, almost every world) instead of counting them unrealizable;
  // their goal stays sim::World::goal (the nominal one when no rigid motion carries it). For the
  // measurement of where a motion into a contact goal stops (WorldCheck::goal_distance_mm).
  bool keep_goal_not_contact = false;
  // CheckBySimulation draws worlds until `worlds` are judged (realizable: simulated from c_o) or
  // this many are drawn (0: kDrawsPerJudgedWorld times `worlds`).
  int max_draws = 0;
};
// The default cap on draws per world to judge: with shape errors most worlds of a tight task are
// not realizable from c_o (a real start inside a deviated object that backing off cannot free).
constexpr int kDrawsPerJudgedWorld = 20;

// What one sampled world did under the command, and how it bears on the verdict.
struct WorldCheck {
  std::uint64_t seed = 0;  // the world's seed: sim::DeriveSeed(S, k)
  enum class Kind {
    kUnrealizable,  // the world is infeasible, or the real start penetrates and backing off failed
    kNoContact,     // no contact within the horizon: the commanded motion, confirms trivially
    kInCompatible,  // it occurred at c_o (c_1 within the Arc-Evaluation spacing) and is in C(c_o)
    kBeyond,        // it occurred at c_1 away from c_o and is in C(c_1): judged by the verdict at c_1
    kOutsideModel,  // it is not in C of the configuration where it occurred, or unknown to the model
  } kind = Kind::kNoContact;
  sim::MotionOutcome outcome;
  std::vector<int> contacts;                // the loaded contacts at the first loaded period (index contacts)
  std::vector<std::string> contact_labels;  // their labels (the sim's, for unknown ones)
  int situation = -1;                       // index into the judged verdict's situations
  planning::Label judged_label = planning::Label::kCompliant;  // the verdict judged by (at c_o or c_1)
  bool judged_compliant = false;  // the situation that occurred is compliant in that verdict
  planning::Configuration c_1;    // the observed configuration at the first loaded period
  // Identification: the noise-free reaction lies in the reaction cone of the situation; the force
  // the force loop would sense (the reaction at magnitude max(|R|, f_d) plus this reading's noise)
  // lies in its force domain and in no domain disjoint from it.
  bool judged_force = false;
  bool reaction_in_cone = false;
  bool identified = false;
  // The force the force loop would sense without noise (the reaction at magnitude max(|R|, f_d)),
  // q units (N, N, N mm / rho); set with judged_force.
  std::array<double, 3> sensed_noise_free = {0, 0, 0};
  std::string motion_disagreement;  // planning::CheckObservedMotion, sticking, jamming ("" agrees)
  // CheckObservedMotion's "does not reduce the error": condition 2 of Compliant-Configuration is
  // the seed's nominal condition, not an outer bound (docs/EVALUATION.md), so it is reported here
  // and not as a contradiction.
  std::string error_disagreement;
  // The q-distance of the real configuration (in the touched object's nominal frame) to the
  // nominal trajectory, the line c_o + s v_t: at the first loaded period and at the end.
  double error_first_mm = 0, error_end_mm = 0;
  bool error_shrank = false;
  // For a task whose goal is a contact (io::TaskModel::goal_in_contact): where the motion ended
  // relative to the world's goal (sim::World::goal, the nominal goal carried with the static
  // object it touches), in the gripper frame: |dx, dy| (mm) and |dphi| (rad), and whether that
  // is inside the goal domain (eps_pr x eps_phir of the bounds the evaluation used), and whether
  // the object was stopped there (jammed at the end). Measured, never a contradiction: no verdict
  // promises the goal (docs/EVALUATION.md, "Stopped at the goal").
  bool goal_measured = false;
  double goal_distance_mm = 0, goal_dphi_rad = 0;
  bool ended_at_goal = false, ended_stopped = false;
  // ... and whether M ends touching every static edge of the contact goal in this world's
  // geometry (io/contact_goal.h: the success criterion of a contact goal).
  bool ended_touching_goal = false;
  std::string contradiction;  // "" when the world confirms the verdict
};
const char* WorldKindName(WorldCheck::Kind k);

struct SimulationCheck {
  planning::Label label = planning::Label::kCompliant;
  int worlds = 0;  // drawn
  int target = 0;  // worlds to judge
  int max_draws = 0;
  int judged = 0;  // realizable worlds (every kind but kUnrealizable)
  // Judged worlds whose goal is not free (or not a contact) in that world: still worlds of the
  // bounds, and simulated for the verdict (their goal is not measured).
  int goal_infeasible = 0;
  int count[5] = {0, 0, 0, 0, 0};  // by WorldCheck::Kind
  int backed_off = 0;              // worlds whose real start was backed off to the contact
  int identified = 0, judged_force = 0;
  int error_shrank = 0;
  int contradictions = 0;
  int error_not_reduced = 0;  // worlds with an error_disagreement under a COMPLIANT or GUARDED verdict
  // Evidence that force sensing cannot tell situations apart (an AMBIGUOUS verdict's second half,
  // shown by the physics rather than by the domains): pairs of worlds whose first contacts are
  // situations not related by inclusion and whose noise-free sensed forces differ by at most the
  // sum of two readings' noise (2 eps_f per force component, 2 eps_tau in torque), so that one
  // reading could come from either. The first such pair, as indices into checks.
  int confusable_pairs = 0;
  int confusable_a = -1, confusable_b = -1;
  // Contact worlds of a contact-goal task that ended stopped (jammed), and of those the ones
  // inside the goal domain (WorldCheck::ended_at_goal).
  int stopped = 0, stopped_at_goal = 0;
  int stopped_touching_goal = 0;  // ... and the ones touching every goal edge (ended_touching_goal)
  std::vector<WorldCheck> checks;
  bool confirms() const { return contradictions == 0; }  // AMBIGUOUS: no contact outside the model
};

// The basic contact of the evaluator's index that a simulated contact is (-1: none). The sim
// numbers an edge by its first ring vertex; the model by its first non-collinear one.
int IndexContactOf(const planning::Evaluator& ev, const io::TaskModel& task, const sim::Contact& c);

// Where a motion ended relative to the world's goal: sets w's goal_* fields when the task's goal
// is a contact (eps_pr_mm and eps_phir_rad: the goal domain's radius and half-height).
void MeasureGoal(const sim::World& world, double eps_pr_mm, double eps_phir_rad, WorldCheck* w);

// What in a judged world contradicts the verdict v that judged it ("" when nothing does): a contact
// outside the model whatever the label (the contact identification is an outer bound); under a
// COMPLIANT or GUARDED verdict also a compliant situation moving otherwise than predicted, and under
// GUARDED a contact not identified by its force.
std::string Contradiction(const planning::ConfigurationVerdict& v, const WorldCheck& w);

// One world: simulate v.v_t from v.c and judge it against the verdict v (evaluated in full).
WorldCheck CheckWorld(const planning::Evaluator& ev, const io::TaskModel& task, const planning::ConfigurationVerdict& v,
                      const sim::World& world, const SimCheckOptions& options = {});

// Worlds k = 0, 1, ... sampled with seed sim::DeriveSeed(seed, k) until `worlds` are judged or
// options.max_draws are drawn. A world whose goal is not free (or not a contact) in it is a world of
// the bounds all the same: simulated for the verdict, its goal not measured (unless
// keep_goal_not_contact); only a world that is not realizable from c_o is not judged.
SimulationCheck CheckBySimulation(const planning::Evaluator& ev, const io::TaskModel& task,
                                  const planning::ConfigurationVerdict& v, int worlds, std::uint64_t seed,
                                  const SimCheckOptions& options = {});

// Reports for motion-eval --simulate: text (a summary, one line per world that made contact
// and every contradiction) and JSON (one object).
std::string SimulationText(const planning::Evaluator& ev, const SimulationCheck& s);
std::string SimulationJson(const planning::Evaluator& ev, const SimulationCheck& s);

}  // namespace fmp::simcheck
