// Motion evaluation under uncertainty: the algorithms of thesis section 4.3.1, each under its
// own name, over the uncertainty model of src/uncertainty (DESIGN.md section 3):
//   Compliant-Configuration (one contact; a situation of several)  CompliantContact / CompliantConfiguration
//   Distinguishable-Configuration                                   DistinguishableConfiguration
//   Configuration-Evaluation                                        ConfigurationEvaluation
//   Arc-Evaluation                                                  ArcEvaluation
// (Contact-Identification and Compatible-Configuration are uncertainty::ContactIndex.)
//
// A COMPLIANT or GUARDED verdict is a promise about every world inside the bounds: compatible
// contacts and force domains are outer bounds, motion regions inner bounds (docs/EVALUATION.md).
// Results are structured so that a caller can check them: for a configuration, every compatible
// situation with its contacts, whether it is compliant or why not, the nominal contact
// configuration c_A it was judged at and the resulting motion predicted there, its force domain;
// whether the set is distinguishable, or which pair of force domains overlaps and where.
#pragma once

#include <string>
#include <vector>

#include "graph/arcs.h"
#include "graph/index.h"
#include "io/contact_goal.h"
#include "io/task.h"
#include "plan.pb.h"
#include "planning/plan_path.h"
#include "uncertainty/contact_domain.h"
#include "uncertainty/damper.h"
#include "uncertainty/force_domain.h"
#include "uncertainty/load_bound.h"
#include "uncertainty/motion_region.h"

namespace fmp::planning {

using uncertainty::Configuration;
using uncertainty::Situation;
using uncertainty::Vec3;

enum class Label { kCompliant, kGuarded, kAmbiguous };
std::string LabelName(Label label);  // "COMPLIANT", "GUARDED", "AMBIGUOUS"
fmp::v1::ArcLabel ToArcLabel(Label label);

// Why a contact or situation is not compliant (kNone: it is).
enum class Reason {
  kNone,
  kBandT,                // v_t in D_pi_t: it may press into the contact or leave it
  kBandF,                // v_t in D_pi_f: the sliding sense (or sticking) depends on the deviations
  kBandR0,               // v_t in D_pi_r0: the rotation sense depends on the deviations
  kSticks,               // the object sticks (pivots about the contact point) for every deviation
  kErrorNotReduced,      // the compliant motion at c_A does not reduce the distance to the nominal one
  kContactNotCompliant,  // (situations) one of its contacts is not compliant
  kJams,                 // (two contacts) the object may stop: -B v_t in the outer bound of the cones' sum
  kRegionsDiffer,        // (two contacts) the contacts' motion regions or the joint motion disagree
  kAmbiguousMotion,      // the damper has several consistent solutions at c_A
};
std::string ReasonText(Reason reason);

// Compliant-Configuration(c_o, C_i, v_t) for one basic contact.
struct ContactVerdict {
  int contact = -1;                                 // index into ContactIndex::contacts()
  uncertainty::ForceRange range;                    // what the deviations allow at c_o
  uncertainty::MotionRegion region;                 // where v_t lies, robustly
  Configuration c_A;                                // the nominal contact configuration judged at
  std::vector<uncertainty::DamperSolution> motion;  // the resulting motion at c_A (mu nominal)
  Vec3 v_N = {0, 0, 0};                             // the compliant motion at c_A (v_t when leaving)
  double d1 = 0, d2_rate = 0;                       // |c_o - c_A| (mm) and d/dt of it along (v_t, v_N)
  bool on_trajectory = false;  // condition 2: M moves on along the nominal trajectory, the error not growing
  Reason reason = Reason::kNone;
  bool compliant() const { return reason == Reason::kNone; }
};

// Compliant-Configuration(c, C_S, v_t) for a situation, with what the checker needs.
struct SituationVerdict {
  Situation situation;
  std::vector<ContactVerdict> contacts;             // one per basic contact of the situation
  std::vector<uncertainty::DamperSolution> motion;  // the joint resulting motion at c_A (pairs)
  Configuration c_A;                                // nominal configuration of the situation
  uncertainty::ForceDomain gfd;                     // G'_S under v_t (outer bound)
  Reason reason = Reason::kNone;
  bool evaluated = false;  // compliance evaluated (Configuration-Evaluation stops at the first no)
  bool compliant() const { return reason == Reason::kNone; }
};

struct ConfigurationVerdict {
  Configuration c;
  Vec3 v_t = {0, 0, 0};
  Vec3 v_nominal = {0, 0, 0};  // the motion along the nominal trajectory (Evaluator::NominalMotion)
  Label label = Label::kCompliant;
  std::vector<SituationVerdict> situations;  // C(c), every one evaluated when `full`
  bool distinguishability_known = false;     // evaluated (always when full, or when needed)
  bool distinguishable = true;
  int overlap_a = -1, overlap_b = -1;  // indices into situations: a pair whose G' meet
  Vec3 overlap_force = {0, 0, 0};      // a generalized force in both
  // Both situations of the overlapping pair may stop the object (v_o = 0): the reaction -B v_t is in
  // the reactions of each under the command, so no sensed force can tell them apart.
  bool overlap_both_stop = false;
  int first_non_compliant = -1;  // index into situations
  // The motion ends at the task's contact goal: a pair of situations each of which reaches the goal
  // (touches every goal edge, io/contact_goal.h) or cannot stop the object need not be told apart
  // (docs/EVALUATION.md "The motion into a contact goal"); goal_pairs_exempted counts the pairs so
  // excused (motion-eval's report prints it).
  bool into_goal = false;
  int goal_pairs_exempted = 0;
  // Arc-Evaluation: the arc's own goal (index ids: the contacts holding at its end and the arc's
  // own). Two situations both within it need not be told apart either: a guarded stop in either is
  // the stop the motion is for (TCF ends it on any of them).
  std::vector<int> arc_goal;
  // Arc-Evaluation: a non-compliant situation that can stop the motion short of the arc's own goal
  // (its contacts not among those holding at the arc's end nor the arc's own, or among them but
  // met farther from the end than they reach, short of a next motion): the guarded motion would stop there with no
  // recovery plan, so the configuration counts as AMBIGUOUS (docs/EVALUATION.md "A guarded stop
  // must be the arc's own goal"). Index into situations, or -1.
  int stop_outside_goal = -1;
};

struct ArcVerdict {
  Label label = Label::kCompliant;
  int configurations = 0;  // evaluated (up to the deciding one)
  // What they cost: each configuration counted once per contact situation compatible with it (at
  // least once): the unit of EvaluationBudget, as a configuration near k contacts takes about k
  // situations' evaluations.
  double work = 0;
  int deciding = -1;             // index of the first AMBIGUOUS (or, for GUARDED, first GUARDED) one
  double deciding_s = 0;         // its arc parameter
  ConfigurationVerdict decided;  // its evaluation (in full with `explain`)
  // A GUARDED arc whose end TCF cannot feel: the final tangent leaves (or runs along) this contact
  // of the end (an index id, ContactIndex::contacts()), so in a world where the end lies a little further on, M
  // passes the nominal end without loading it (e.g. a corner of M reaching a corner of a static
  // object from below its top face). The arc is AMBIGUOUS (docs/EVALUATION.md "A guarded stop
  // must be felt"). -1: none.
  int unfelt_end_contact = -1;
};

class Evaluator {
 public:
  Evaluator(const cspace::Model& model, const uncertainty::Bounds& bounds);

  const uncertainty::ContactIndex& index() const { return index_; }
  const uncertainty::Bounds& bounds() const { return index_.bounds(); }

  // Compliant-Configuration(c_o, C_i, v_t), thesis 4.3.1, one contact: v_t outside the bands
  // D_pi_t, D_pi_f, D_pi_r0 and the compliant motion v_N at c_A error-corrective.
  // v_nominal: the motion along the nominal trajectory, against which the error's growth is measured
  // (condition 2): v_t without the accommodation's press into an arc's nominal contacts
  // (NominalMotion); v_t itself for a bare command.
  ContactVerdict CompliantContact(const Configuration& c_o, int contact, const Vec3& v_t) const;
  ContactVerdict CompliantContact(const Configuration& c_o, int contact, const Vec3& v_t, const Vec3& v_nominal) const;
  // Condition 2's rate of growth of the error e = c_o - c_A: M at c_A moving at v_N, the nominal
  // configuration c_o at v_nominal (the distance to the nominal trajectory, docs/EVALUATION.md).
  static double ErrorRate(const Vec3& e, const Vec3& v_N, const Vec3& v_nominal);
  // Compliant-Configuration(c, C_S, v_t), thesis 4.3.1, several contacts: compliant at each and
  // in the same motion region at all (docs/EVALUATION.md: our reading).
  SituationVerdict CompliantConfiguration(const Configuration& c, const Situation& s, const Vec3& v_t) const;
  SituationVerdict CompliantConfiguration(const Configuration& c, const Situation& s, const Vec3& v_t,
                                          const Vec3& v_nominal) const;
  // Distinguishable-Configuration(c, C(c)), thesis 4.3.1 eq. 4.2 (the set, DESIGN.md section 8).
  bool DistinguishableConfiguration(ConfigurationVerdict* verdict) const;
  // Configuration-Evaluation(c, v_t), thesis 4.3.1. nominal: the situation c is nominally in
  // (contact-space arcs), left out of C(c). full: evaluate every situation and the
  // distinguishability even when the first non-compliant one decides.
  // into_goal: the motion ends at the task's contact goal (ConfigurationVerdict::into_goal).
  ConfigurationVerdict ConfigurationEvaluation(const Configuration& c, const Vec3& v_t,
                                               const std::vector<int>& nominal = {}, bool full = false,
                                               bool into_goal = false, const std::vector<int>& arc_goal = {},
                                               bool supported = false, const std::vector<int>& departed = {}) const;
  // Arc-Evaluation(A), thesis 4.3.1: configurations of the arc at most eps_pr apart in q (DESIGN.md
  // section 8), v_t the arc's tangent at each; AMBIGUOUS at the first ambiguous one, else GUARDED
  // if any is guarded, else COMPLIANT. nominal as above (model contact ids).
  // explain: evaluate the deciding configuration in full (every situation, every force domain) for
  // a report; otherwise `decided` holds what Configuration-Evaluation needed to decide (the
  // situations up to the first non-compliant one, the overlapping pair), which is cheaper.
  // until_support_lost: the motion ends when its nominal contacts lose their force (a slide that
  // ends where its face really ends, DESIGN.md section 5): it may go on past the arc's end along
  // its final tangent by the contacts' reach, and only situations that hold one of its nominal
  // contacts can occur on it (without them the support is lost, and the motion over).
  // departed_model: contacts released by an earlier support-lost event that cannot recur (PlanArc
  // departed_contacts): situations holding them are left out.
  ArcVerdict ArcEvaluation(const graph::CellArc& arc, const std::vector<int>& nominal_model_contacts = {},
                           bool explain = false, bool into_goal = false, bool until_support_lost = false,
                           const std::vector<int>& departed_model = {}) const;
  // A plan arc (its cell's C-edges are in it; contact-space arcs keep their contacts). An arc that
  // ends at the goal of a task with goal_in_contact is the motion into the goal (into_goal).
  ArcVerdict ArcEvaluation(const fmp::v1::PlanArc& arc, bool explain = false) const;
  // Arc a of a Cf- or Cc-graph, traversed from its `from` node to its `to` node (a search that
  // uses it backwards evaluates the reverse).
  ArcVerdict ArcEvaluation(const graph::SubGraphIndex& g, int a, bool reverse = false, bool explain = false) const;

  // The force domain G'_S of a situation at c under the command v_t: the whole G'_S, or, with
  // bounds().force_domains_under_command (off by default: see bounds.h), reduced to what the loads
  // v_t imposes allow (uncertainty/load_bound.h).
  uncertainty::ForceDomain ForceDomainOf(const Configuration& c, const Situation& s, const Vec3& v_t) const;
  // The reactions (no sensing error) of situation s at c under v_t, the cone ForceDomainOf widens.
  uncertainty::ForceDomain ReactionConeOf(const Configuration& c, const Situation& s, const Vec3& v_t) const;
  // The nominal configuration at which situation s occurs nearest c (one contact: on its face;
  // two: where both faces meet, else the first's): where a simulator can place the object to
  // check the predicted motion of a SituationVerdict.
  Configuration NominalContactConfiguration(const Configuration& c, const Situation& s) const;
  // Whether situation s touches every static edge the contact goal touches (io::GoalEdges): a
  // type B contact touches its edge, a type A contact the two edges at its static vertex. False
  // when the task's goal is free.
  // ... and, near configuration c, holds M within the goal's tolerance of the goal (io::GoalToleranceOf:
  // a part seated anywhere within the clearance the user accepts; one held tilted, or short of the
  // goal, by another contact is not at the goal).
  bool ReachesGoal(const Situation& s, const Configuration& c) const;
  // Whether every non-compliant situation of a GUARDED verdict is a stop at the arc's own goal:
  // its contacts among `allowed` (index ids: those holding at the arc's end and the arc's own),
  // and either all of them the arc's own (`nominal`), or the verdict's configuration within their
  // reach (ContactIndex::Radius, in q) of the arc's `end` (where no world's end can lie, a stop on
  // the end's contacts is a stop short of it: the next motion starts at the end), or the arc the
  // motion into a contact goal (no next motion). Or, on the motion into a contact goal, a
  // situation that reaches the goal or cannot stop M. Otherwise the verdict becomes AMBIGUOUS with
  // stop_outside_goal set. Evaluates every situation's compliance it needs.
  void RequireStopsAtGoal(ConfigurationVerdict* verdict, const std::vector<int>& allowed,
                          const std::vector<int>& nominal, const graph::Config& end) const;
  // Whether plan arc pa ends at the task's contact goal: its end reaches the goal (AtContactGoal).
  bool EndsAtContactGoal(const fmp::v1::PlanArc& pa) const;
  // ArcVerdict::unfelt_end_contact of a GUARDED arc (nominal_model: the contacts kept along it).
  int UnfeltEndContact(const graph::CellArc& arc, const std::vector<int>& nominal_model) const;
  // Whether the contacts holding at configuration c (planning::ContactsAt) reach the contact goal
  // there (ReachesGoal): c is one of the goal's configurations, within its tolerance.
  bool AtContactGoal(const Configuration& c) const;
  // The goal's success tolerance (io::GoalToleranceOf of the task as written).
  const io::GoalTolerance& goal_tolerance() const { return goal_tolerance_; }
  // The basic contacts holding at a configuration (planning::ContactsAt, by a grid).
  const ContactLocator& locator() const { return locator_; }
  // The damper contact of basic contact k at a nominal contact configuration.
  uncertainty::DamperContact DamperContactAt(int contact, const Configuration& c_A, double mu) const;

 private:
  std::vector<int> IndexContacts(const std::vector<int>& model_contacts) const;
  bool HoldsFlat(const SituationVerdict& v, const Situation& s) const;
  SituationVerdict CompliantTriple(const Configuration& c, SituationVerdict v, const Vec3& v_t,
                                   const Vec3& v_nominal) const;
  Vec3 CommandAlong(const Vec3& t, const Configuration& c, const std::vector<int>& nominal) const;
  // The command's motion along the nominal trajectory: v_t without CommandAlong's press into the
  // nominal contacts (v_t itself without them).
  Vec3 NominalMotion(const Vec3& v_t, const Configuration& c, const std::vector<int>& nominal) const;
  // Adds sign times the accommodation's press into the nominal contacts at c (B^-1 f_d along each
  // one's unit generalized normal, thesis eq. 4.7) to *v.
  void AddPress(const Configuration& c, const std::vector<int>& nominal, double sign, Vec3* v) const;
  uncertainty::ContactIndex index_;
  ContactLocator locator_;
  std::vector<int> of_model_contact_;     // model contact id -> index, or -1
  std::vector<io::TaskEdge> goal_edges_;  // io::GoalEdges of the task (empty: a free goal)
  io::GoalTolerance goal_tolerance_;      // of the task as written
};

// The spacing in q (mm) of the configurations Arc-Evaluation evaluates on an arc: eps_pr (DESIGN.md
// section 8), at least uncertainty::kMinArcStepMm. A verdict speaks for its configuration to this
// distance (the check by simulation, src/simcheck).
double ArcSpacing(const uncertainty::Bounds& bounds);

// The work of Arc-Evaluations, bounded (plan-synth and motion-eval PLAN --max-configurations):
// an arc costs at most its length in q over ArcSpacing, plus one, configurations; one that would
// take the total past the budget is refused before it is evaluated (kDataError at path, naming the
// option). A long arc in q comes of a large rho (phi weighs rho mm per rad) or of a small eps_pr.
constexpr double kDefaultMaxConfigurations = 1e7;
class EvaluationBudget {
 public:
  explicit EvaluationBudget(double max_configurations) : max_(max_configurations) {}
  // Charges the arc's configurations (`what` names it in the message); max <= 0: no limit.
  void Charge(const Evaluator& ev, const graph::CellArc& arc, const std::string& path, const std::string& what);
  // After the arc's evaluation: its work (ArcVerdict::work) replaces the configurations charged for
  // it, so that the next Charge refuses once the evaluations together did more than the budget.
  void Settle(double charged, double work) { used_ += work - charged; }
  double last_charge() const { return last_; }
  double used() const { return used_; }

 private:
  double max_;
  double used_ = 0;
  double last_ = 0;
};

// The tangent of an arc at s, in q = (x, y, rho phi), unit length.
Vec3 ArcTangent(const cspace::Model& model, const graph::CellArc& arc, double s, double rho);

}  // namespace fmp::planning

namespace fmp::planning {

// Reports for motion-eval (text: one block per configuration; JSON: one object), with every
// situation's contacts (labels), compliance or why not, the predicted motion and force domain.
std::string VerdictText(const Evaluator& ev, const ConfigurationVerdict& v);
// `s` as a JSON string literal (quotes and backslashes escaped), for every JSON report.
std::string JsonQuote(const std::string& s);
std::string VerdictJson(const Evaluator& ev, const ConfigurationVerdict& v);
// One line per plan arc: `arc <i> <space> <LABEL> configurations <n> [decided at s=... (x, y, phi_deg)]`.
std::string ArcVerdictText(const Evaluator& ev, int arc, const fmp::v1::PlanArc& pa, const ArcVerdict& v);
std::string ArcVerdictJson(const Evaluator& ev, int arc, const fmp::v1::PlanArc& pa, const ArcVerdict& v);
// "B m0/s0e3" or "{B m0/s0e3, A s0v4/m1}".
std::string SituationLabel(const Evaluator& ev, const Situation& s);

}  // namespace fmp::planning

namespace fmp::planning {

// One motion to evaluate: an observed configuration and a commanded velocity (q-coordinates).
struct Command {
  Configuration c;
  Vec3 v_t = {0, 0, 0};  // q-coordinates
};
// The command at configuration c (mm, mm, rad) with velocity (vx mm/s, vy mm/s, wz rad/s), checked
// against the task: data errors (exit 2, naming path, the configuration called `what` in the
// message) for a configuration outside the workspace or penetrating a static object. The velocity
// is taken as given (the caller refuses a zero one).
Command MakeCommand(const io::TaskModel& task, const Configuration& c, const Vec3& velocity_rad_s,
                    const std::string& path, const std::string& what);
// The task's bounds, every uncertainty times `scale` (a finite factor >= 0).
uncertainty::Bounds BoundsWithScale(const io::TaskModel& task, double scale);
// Degrees for messages, rounded to 12 digits (30, not 29.999999999999996).
std::string DegreesText(double rad);

// One command evaluated in full (every situation and the distinguishability), as motion-eval
// CSPACE and render config do it: the cspace's task (read from `path`), the command made by
// MakeCommand, the model and evaluator at BoundsWithScale(task, scale), and the verdict. Held
// together because the evaluator refers to the model and the model to the task.
// The bounds of a command's evaluation: the task's at the scale, located (PlanArc.localized) and with
// the orientation held when asked.
uncertainty::Bounds CommandBounds(const io::TaskModel& task, double scale, bool orientation_held,
                                  const fmp::v1::Localization* localized);

struct CommandEvaluation {
  CommandEvaluation(const fmp::v1::CSpace& cspace, const std::string& path, const Configuration& c,
                    const Vec3& velocity_rad_s, const std::string& what, double scale, bool into_goal = false,
                    bool orientation_held = false, const fmp::v1::Localization* localized = nullptr);
  io::TaskModel task;
  Command command;
  cspace::Model model;
  Evaluator ev;
  ConfigurationVerdict verdict;
};

}  // namespace fmp::planning

namespace fmp::planning {

// For `motion-eval --simulate`: after a simulator, in a sampled world where situation
// `situation` of v holds at the real configuration c_real, commanded v.v_t and observed the
// resulting velocity v_observed (q), whether that agrees with the verdict. Empty when it does, or
// when nothing was promised (a non-compliant situation); otherwise what disagrees: a contact's
// predicted sense of sliding or of rotation, or an error that grows.
std::string CheckObservedMotion(const Evaluator& ev, const ConfigurationVerdict& v, int situation,
                                const Configuration& c_real, const Vec3& v_observed);

}  // namespace fmp::planning
