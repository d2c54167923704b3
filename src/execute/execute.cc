#include "execute/execute.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "execute/limits.h"
#include "geometry/exact.h"
#include "io/task_ranges.h"
#include "sim/random.h"

namespace fmp::execute {

namespace {

using fmp::v1::Motion;
using fmp::v1::TrialOutcome;

// Get-sensory-information (thesis 4.5.1): the robot's measured configuration and force, and the
// simulator's truth (a real robot: its own measurement) for judging the trial.
struct Sensing {
  sim::Measured measured;
  sim::Truth truth;
  graph::Config config() const { return {measured.config[0], measured.config[1], measured.config[2]}; }
};

Sensing GetSensoryInformation(sim::TrialRobot& robot) {
  Sensing s;
  s.measured = robot.Read();
  s.truth = robot.truth();
  return s;
}

// Execute-motion (thesis 4.5.1): the commanded velocity held for one control period with the
// damping of the robot's force controller, and Get-sensory-information after it, in one step of the
// robot (one round trip over a link).
Sensing ExecuteMotion(sim::TrialRobot& robot, const sim::PeriodCommand& command) {
  sim::StepResult r = robot.Step(command);
  Sensing s;
  s.measured = r.measured;
  s.truth = r.truth;
  return s;
}

fmp::v1::Configuration ConfigurationOf(const geometry::Pose& p) {
  fmp::v1::Configuration c;
  c.set_x(p.x), c.set_y(p.y), c.set_phi_rad(p.phi_rad);
  return c;
}

// |f| of a measured generalized force (f_x N, f_y N, tau N*mm) in q (tau / rho).
double MagnitudeQ(const std::array<double, 3>& f, double rho) {
  return std::sqrt(f[0] * f[0] + f[1] * f[1] + (f[2] / rho) * (f[2] / rho));
}

// One trial: the robot, its sensing, the estimate and the running figures.
class Trial {
 public:
  Trial(const Executor& ex, sim::TrialRobot& robot, bool keep)
      : ex_(ex), f_(ex.follower()), robot_(robot), keep_(keep), estimate_(ex.estimate_model()) {}

  TrialResult Run(int trial, std::uint64_t seed);

 private:
  static double EstimateBound(const Executor& ex) {
    const auto& m = ex.follower().commands();
    return m.motions_size() > 0 ? m.motions(0).tcf().identify_radius_mm() : 0;
  }
  void TaskExecution();
  bool FollowMotion(int i);
  bool SupportLost(int i, const Motion& m, bool* supported, graph::Config* last_supported);
  bool DoneWithoutProgress(int i, int k, const Motion& m, const Motion& original, const graph::Config& c) const;
  void SetAccommodation(const Motion& m);
  bool FollowPositionPath(int i);
  bool Advance(const motion::Vec3& velocity, int i);
  void EstimateParameters(const std::vector<int>& contacts);
  void EstimateParametersAt(const std::vector<int>& contacts, const graph::Config& measured);
  std::vector<int> NextKeptContacts(int i) const;
  std::vector<int> LoadedContacts(const Motion& m, const graph::Config& c) const;
  motion::Vec3 Command(const Motion& m, const Motion& original, const graph::Config& c, bool untold) const;
  // The measured configuration in the nominal C-space of the motion's static object (W_j(c),
  // Estimate-parameters), or as measured without the estimate.
  graph::Config Nominal() const {
    return ex_.options().estimate && ex_.options().mode == Mode::kPlan ? estimate_.Apply(s_.config(), object_)
                                                                       : s_.config();
  }
  // The static object of a motion's contacts (kept, expected, goal, start), or the goal's object.
  int MotionObject(const Motion& m) const;
  bool Fail(TrialOutcome outcome, int motion, const std::string& detail);
  // Motion i timed out in period k.
  bool TimedOut(int i, int k) {
    return Fail(fmp::v1::TRIAL_OUTCOME_TIMEOUT, i, "after " + std::to_string(k) + " periods");
  }
  TrialResult RobotFailed(const Error& e);
  TrialResult Finish();
  bool Jammed(int i);
  // A motion starts its windows anew (jam, stall, stop): the periods of the motion before say
  // nothing about this one's progress (a motion reversing the one before it nets no displacement
  // over a window that spans both).
  void StartWindows();
  bool Stalled(const Motion& m, int k) const;
  double Magnitude(const std::array<double, 3>& f) const { return MagnitudeQ(f, f_.rho()); }
  bool NoProgress(const Motion& m) const;
  // Each of the last `periods` configurations (measured, or the truth's real ones) stayed within
  // kGoalStopFraction of the motion's step per period (times kGoalStopPeriods) of the window's first
  // one of the same phase modulo `stride`: stride 1, M stood still; stride 2, M flipped between two
  // poses in alternate periods.
  bool Still(const std::deque<graph::Config>& configs, const Motion& m, int periods, int stride) const;
  bool Stopped(const std::deque<graph::Config>& configs, const Motion& m) const {
    return Still(configs, m, kGoalStopPeriods, 1);
  }
  bool Flipping(const std::deque<graph::Config>& configs, const Motion& m) const {
    return Still(configs, m, kFlipPeriods, 2);
  }
  // Motion i is the last one and the task's goal is a contact.
  bool IntoContactGoal(int i) const { return execute::IntoContactGoal(f_, i); }
  // A contact's force felt: the measured force (in q) at least m's TCF minimum.
  bool Felt(const Motion& m) const { return Magnitude(s_.measured.force) >= m.tcf().min_force_n(); }
  bool InContactDomain(const Motion& m, const graph::Config& c) const;
  // Within the contact domain of the motion's arc end: its TCC cylinder widened by the worlds'
  // deviations (eps_pr + eps_s + eps_m, scaled), the orientation also by that radius over rho.
  bool NearArcEnd(const Motion& m, const graph::Config& c) const;
  // Over the last kBlockedPeriods periods the measured configuration got less than kStallFraction
  // of what was commanded (|v| T in q, summed) away from where it was, and something was commanded.
  bool Blocked() const;
  // What was commanded over the last kBlockedPeriods periods (|v| T in q, summed).
  double Asked() const;
  // Over the last kBlockedPeriods periods at most kMinBlockedAskMm (q) was commanded in all: the
  // law's pull and the accommodation's press cancel.
  bool Idle() const;
  // Motion i (following m) has spent its budget in period k: the motion into a contact goal with its
  // contacts' force felt, M still seating (not stopped: FollowMotion ends a stopped one), its seat
  // budget.
  bool OverBudget(int i, int k, int budget, const Motion& m) const {
    const bool seating = IntoContactGoal(i) && Felt(m);
    return k >= (seating ? SeatBudget(budget) : budget);
  }
  bool LeftWorkspace() const;
  void Judge();
  int Budget(const Motion& m) const {
    const double length = f_.ArcLength(m);
    return PeriodBudget(length, m.speed_mm_s(), f_.commands().control_period_s());
  }

  const Executor& ex_;
  const motion::Follower& f_;
  sim::TrialRobot& robot_;
  bool keep_;
  OffsetEstimate estimate_;
  sim::TrialWorld world_;
  Sensing s_;
  // The damping the robot is commanded with: the current motion's accommodation (SetAccommodation).
  std::array<double, 3> damping_{};
  TrialResult out_;
  int periods_ = 0;
  int object_ = 0;                    // the static object whose frame the current motion runs in
  int contact_run_ = 0;               // consecutive periods with a loaded contact
  std::deque<graph::Config> recent_;  // the last kJamPeriods + 1 measured configurations
  std::deque<graph::Config> real_;    // the last kGoalStopPeriods + 1 real ones (the truth; judging only)
  std::deque<double> asked_;          // |v| T (q, mm) commanded in the last kBlockedPeriods periods
  bool failed_ = false;
  // The last motion, into a contact goal, stopped blocked (Jammed): the trial is judged there.
  bool blocked_ = false;
  std::shared_ptr<Error> robot_error_;
};

TrialResult Trial::Run(int trial, std::uint64_t seed) {
  auto& sum = out_.summary;
  sum.set_trial(trial);
  sum.set_motion(-1);
  out_.series.set_trial(trial);
  sim::TrialSpec spec;
  spec.world_seed = TrialSeed(seed, trial);
  spec.nominal = ex_.options().nominal;
  spec.shape_errors = ex_.options().shape_errors;
  spec.real_start = f_.task().initial;
  sum.set_world_seed(spec.world_seed);
  try {
    world_ = robot_.Reset(spec);
  } catch (const Error& e) {
    return RobotFailed(e);
  }
  *sum.mutable_world_goal() = ConfigurationOf(world_.goal);
  if (world_.status != sim::WorldStatus::kFeasible) {
    sum.set_outcome(fmp::v1::TRIAL_OUTCOME_INFEASIBLE);
    sum.set_detail(std::string(sim::WorldStatusName(world_.status)) +
                   (world_.status_detail.empty() ? "" : ": " + world_.status_detail));
    return out_;
  }
  try {
    s_ = GetSensoryInformation(robot_);
    TaskExecution();
  } catch (const Error& e) {
    return RobotFailed(e);
  }
  if (!failed_) Judge();
  return Finish();
}

// The trial stopped by a failure of the robot itself (the connection lost, no answer within the
// robot's timeout): what was measured so far is kept; RunTrials starts no other trial.
TrialResult Trial::RobotFailed(const Error& e) {
  auto& sum = out_.summary;
  sum.set_outcome(fmp::v1::TRIAL_OUTCOME_ROBOT_FAILURE);
  sum.set_detail((e.file().empty() ? "" : e.file() + ": ") + e.what());
  robot_error_ = std::make_shared<Error>(e);
  return Finish();
}

TrialResult Trial::Finish() {
  auto& sum = out_.summary;
  sum.set_time_s(s_.measured.t_s);
  sum.set_periods(periods_);
  *sum.mutable_final_real() = ConfigurationOf(s_.truth.real);
  // The estimate in the goal's object's frame (its translation, and the orientation's offset).
  const int g = ex_.goal_object();
  sum.set_estimates(estimate_.rows());
  sum.set_estimate_x_mm(estimate_.x(g));
  sum.set_estimate_y_mm(estimate_.y(g));
  sum.set_estimate_phi_rad(estimate_.theta(g) + estimate_.psi());
  out_.robot_error = robot_error_;
  return out_;
}

// Task-execution (thesis 4.5.1): every motion of the solution sequence until its termination
// condition holds; the baseline follows the same arcs as a position-controlled path.
void Trial::TaskExecution() {
  const int n = f_.commands().motions_size();
  for (int i = 0; i < n; ++i) {
    const bool ok = ex_.options().mode == Mode::kPosition ? FollowPositionPath(i) : FollowMotion(i);
    if (!ok) return;
  }
  // At a contact goal the robot stops and M comes to rest (the judge asks for it at rest over these
  // periods: a part that goes on moving without a command, or a robot whose arm does, is not seated).
  if (world_.goal_in_contact)
    for (int k = 0; k < kGoalStopPeriods; ++k)
      if (!Advance({0, 0, 0}, n - 1)) return;
}

// One motion: DO Compute-motion, Execute-motion, Get-sensory-information, Estimate-parameters
// WHILE Terminate() != TRUE (thesis 4.5.1). Terminate is asked first, so that a motion whose goal
// already holds (e.g. a contact kept from the previous one) commands nothing. A guarded motion
// stopped by a contact it can comply with resumes compliant there (thesis 4.4).
bool Trial::FollowMotion(int i) {
  StartWindows();
  Motion resumed;
  const Motion* m = &f_.commands().motions(i);
  SetAccommodation(*m);
  object_ = MotionObject(*m);
  const int budget = Budget(*m);
  const Motion* original = m;
  bool supported = false;  // until_support_lost: the kept contacts' force felt in this motion
  graph::Config last_supported;
  for (int k = 0;; ++k) {
    const graph::Config c = Nominal();
    if (original->until_support_lost() && SupportLost(i, *original, &supported, &last_supported)) return true;
    // A motion resumed on a contact met on its way goes back to its own law once the contact is
    // lost (no force felt): its arc leads away from the face.
    if (m != original && !Felt(*m)) m = original;
    motion::Termination t = motion::Terminate(f_, *m, c, s_.measured.force);
    using V = motion::Termination::Verdict;
    // The motion into a contact goal ends when M has stopped with the force in the goal's domain:
    // a compliant slide that loads a goal contact on the way goes on (the planner's promise for
    // it, planning::ConfigurationVerdict::into_goal).
    // Stopped is also a part flipping between two poses in alternate periods for kFlipPeriods (the
    // press and the seat's reaction trading a tilt), which no further press seats.
    if (t.verdict == V::kDone && t.by == "TCF" && IntoContactGoal(i) && !Stopped(recent_, *m) && !Flipping(recent_, *m))
      t.verdict = V::kContinue;
    // Stopped with a contact felt but its force outside the goal's domain (seated a little turned,
    // or held short), it is judged where it stopped: pressing on only winds up the force loop,
    // whose alter mode integrates the command (a peg seated 0.35 degrees turned, outside the goal's
    // domain by more than eps_f = 0.05 N, was pressed from 8 to 20.7 N in six periods, before the
    // jam window could end the motion).
    if (t.verdict == V::kContinue && IntoContactGoal(i) && Felt(*m) && Stopped(recent_, *m)) {
      blocked_ = true;
      return true;
    }
    if (t.verdict == V::kDone) {
      if (t.by == "TCF") EstimateParameters(LoadedContacts(*m, c));
      return true;
    }
    if (t.verdict == V::kComply) {
      resumed = motion::Resumed(*m, t);
      m = &resumed;
      EstimateParameters({t.contact});
      continue;
    }
    if (t.verdict == V::kUnexpectedContact && original->type() == Motion::TYPE_COMPLIANT && t.contact >= 0 &&
        original->kept_contacts_size() == 0) {
      // A COMPLIANT arc's motion complies with the new contacts it meets (commands.proto): resumed
      // keeping the identified contact (thesis 4.4). Resumed on one and then told another (a vertex
      // on the face's end and the face's end on M's edge give the same force to within the torque
      // noise), it complies with the one now identified: the label holds for every contact the arc
      // can meet.
      resumed = motion::Resumed(*original, t);
      m = &resumed;
      EstimateParameters({t.contact});
      continue;
    }
    // Nor is a contact the force does not tell (two at once, or the torque within its noise): the
    // damper complies with whatever it is and the motion goes on (on a COMPLIANT arc, as its label
    // promises; on an AMBIGUOUS one as well, the trial's outcome then tells whether it held). The
    // jam, force and period limits still end a motion the contact stops.
    const bool untold = t.verdict == V::kUnexpectedContact && original->type() == Motion::TYPE_COMPLIANT &&
                        t.contact < 0 && original->kept_contacts_size() == 0;
    if (untold) t.verdict = V::kContinue;
    if (t.verdict == V::kUnexpectedContact) return Fail(fmp::v1::TRIAL_OUTCOME_UNEXPECTED_CONTACT, i, t.name);
    if (DoneWithoutProgress(i, k, *m, *original, c)) return true;
    if (OverBudget(i, k, budget, *m)) return TimedOut(i, k);
    motion::Vec3 v = Command(*m, *original, c, untold);
    // Stalled short of the arc's end (at the end Compute-motion presses on by itself: pressed twice,
    // the motion into block-in-corner's corner reached 3.6 f_d while it waited for M to rest).
    // Nor into a contact goal, which Compute-motion seats by itself once a contact is felt.
    if (Stalled(*m, k) && !original->until_support_lost() &&
        !(m->into_contact_goal() && m->tcf().expected_contacts_size() > 0 && m->kept_contacts_size() == 0) &&
        graph::QDistance(c, graph::AtArc(f_.model(), motion::ArcOf(*m), 1), f_.rho()) > motion::kAtEndMm) {
      const motion::Vec3 press = motion::PressVelocity(f_, *m, c);
      v[0] += press[0], v[1] += press[1], v[2] += press[2] / f_.rho();
    }
    if (!Advance(v, i)) return false;
  }
}

// Compute-motion's command for m (following original) at c. On a COMPLIANT free arc that met a
// contact, away from the arc's end (near it, M stopped there is done, and the guarded move that
// follows expects the face it met: sliding on along the tangent took peg-in-hole's plan at x1.189
// off it) and where the law's translation presses against the force felt (into the face met),
// the motion goes on as the arc was judged instead: translated along its tangent at speed, with
// the accommodation's press into the contact where the motion was resumed keeping it (the force
// told it), without the law's pull back onto an arc that runs into the face the world holds
// nearer. The pull, across the arc, has a part along the face against the slide: with the contact
// untold, peg-in-hole's block standing 6 mm higher, it cancelled the slide along the top face and
// pressed the peg into it, inside the friction cone; with the contact told and kept, l-peg's key
// entering the mouth on a lip 0.72 mm nearer slid down the lip's face at 1.1 mm/s under the
// accommodation's 5 N along the cone's edge, and stuck with the reaction 12 degrees off the face's
// nominal normal: inside the cone (11.3 degrees) of the world's face, turned by at least 0.7 degree.
// A pull along or off the face stays: it keeps M on its arc (without it a pocket's key drifted off
// a short arc past the lip and met a contact the next guarded motion did not expect). The law
// still holds the orientation: with the tangent's turn the contact's torque turned the peg 12
// degrees about its corner as it slid (the doubled peg-in-hole).
motion::Vec3 Trial::Command(const Motion& m, const Motion& original, const graph::Config& c, bool untold) const {
  motion::Vec3 v = motion::ComputeMotion(f_, m, c, s_.measured.force);
  const bool free_arc = original.type() == Motion::TYPE_COMPLIANT && original.kept_contacts_size() == 0;
  const bool kept = &m != &original && m.kept_contacts_size() > 0;  // resumed on the contact met
  if (!free_arc || !(kept || (untold && m.kept_contacts_size() == 0)) || NearArcEnd(m, c)) return v;
  motion::Vec3 law = v;  // the law's own command, without the accommodation's press
  if (kept) {
    Motion bare = m;
    bare.set_accommodation(false);
    law = motion::ComputeMotion(f_, bare, c, s_.measured.force);
  }
  if (law[0] * s_.measured.force[0] + law[1] * s_.measured.force[1] < 0) {
    const motion::Vec3 along = motion::TangentMotion(f_, m, c);
    v[0] = along[0], v[1] = along[1];
  }
  return v;
}

// A motion that ends when its support is lost (its face ends where the world's does, e.g. a
// slide off an edge into a hole): done once the force felt so far is gone; the configuration
// where it was last felt lies where the next motion's contacts take over (Estimate-parameters).
// supported, last_supported: whether and where motion i's (m's) support was felt so far in it.
bool Trial::SupportLost(int i, const Motion& m, bool* supported, graph::Config* last_supported) {
  const bool felt = Felt(m);
  if (felt) *supported = true, *last_supported = s_.config();
  if (*supported && !felt) {
    // Where the support was last felt, M stood on its face and at the next one's: both hold.
    std::vector<int> rows = NextKeptContacts(i);
    for (const auto& w : m.kept_contacts()) rows.push_back(w.contact());
    EstimateParametersAt(rows, *last_supported);
    return true;
  }
  return false;
}

// Motion i, following m (its own law, or resumed on a contact) in period k at c, is done though it
// makes no progress: stalled in its arc's contact domain, or blocked near its arc's end.
bool Trial::DoneWithoutProgress(int i, int k, const Motion& m, const Motion& original, const graph::Config& c) const {
  // A slide that ends where its support is lost ends only so (SupportLost), and no motion is done
  // before kStallPeriods have shown whether it progresses.
  if (original.until_support_lost() || k < kStallPeriods) return false;
  if (NoProgress(m) && InContactDomain(m, c)) return true;
  // A motion near its arc's end whose command has vanished: the law pulls M back onto the nominal
  // faces and the accommodation presses it into faces that the world holds further out (its kept
  // contacts lost), and the two cancel. Nothing moves it again, and its budget ran out (l-peg's
  // turn on a C-edge, 0.43 mm from its end in free space): it is done there, and the next motion
  // goes on from where M stands.
  if (NoProgress(m) && Idle() && NearArcEnd(m, c)) return true;
  // A motion blocked near its arc's end (the velocity law asks for motion and M does not move: a
  // face within the deviations stands where the nominal arc ends, whatever the force it takes) is
  // done there, but for a guarded move (TCF ends it) and the last motion to a free goal, whose
  // tolerance is the task's.
  return m.tcf().expected_contacts_size() == 0 &&
         !(i + 1 == f_.commands().motions_size() && !f_.task().goal_in_contact) && Blocked() && NearArcEnd(m, c);
}

// The motion's accommodation (DESIGN.md section 5): the commands' damping, with an infinite b_phi
// where the motion holds the orientation.
void Trial::SetAccommodation(const Motion& m) {
  const auto& d = f_.commands().damping();
  const std::array<double, 3> b = {d.size() == 3 ? d[0] : 1, d.size() == 3 ? d[1] : 1,
                                   m.orientation_held() ? INFINITY
                                   : d.size() == 3      ? d[2]
                                                        : 1};
  damping_ = b;
}

// A motion ended by TCF that stopped short of its arc's end (the expected contact met early in this
// world, the velocity law's step then too small to feel it): the guarded move presses on (thesis
// 4.4, "until contact is felt").
bool Trial::Stalled(const Motion& m, int k) const {
  return m.tcf().expected_contacts_size() > 0 && k >= kStallPeriods && NoProgress(m);
}

// The measured configuration moved less than kStallFraction of the motion's step in each of the
// last kStallPeriods periods.
bool Trial::NoProgress(const Motion& m) const {
  if (int(recent_.size()) <= kStallPeriods) return false;
  const graph::Config& before = recent_[recent_.size() - 1 - kStallPeriods];
  const double asked = m.speed_mm_s() * f_.commands().control_period_s() * kStallPeriods;
  return graph::QDistance(before, recent_.back(), f_.rho()) < kStallFraction * asked;
}

bool Trial::Still(const std::deque<graph::Config>& configs, const Motion& m, int periods, int stride) const {
  if (int(configs.size()) <= periods) return false;
  const double asked = m.speed_mm_s() * f_.commands().control_period_s();
  const size_t first = configs.size() - 1 - periods;
  for (size_t k = first + 1; k < configs.size(); ++k)
    if (graph::QDistance(configs[first + (k - first) % stride], configs[k], f_.rho()) >=
        kGoalStopFraction * asked * kGoalStopPeriods)
      return false;
  return true;
}

// TCC in contact space (thesis 4.5.1): the goal's Termination Configuration Domain is its Contact
// Configuration Domain, wider than the eps_pr x eps_phir cylinder the commands state by the static
// and manipulated deviations. A motion in contact (or to a contact goal) that has stopped (the real
// C-arc ends here: the velocity law cannot carry it further) within that domain, the goal's contacts
// loaded (the measured force in their Generalized Force Domain; none for a contact arc ending in
// free space), is done.
bool Trial::NearArcEnd(const Motion& m, const graph::Config& c) const {
  const double scale = f_.commands().uncertainty_scale() > 0 ? f_.commands().uncertainty_scale() : 1;
  const auto& g = m.tcc().goal();
  const double radius = m.tcc().radius_mm() + m.tcf().identify_radius_mm() * scale;
  if (std::hypot(c.x - g.x(), c.y - g.y()) > radius) return false;
  // The orientation widened by eps_phir and by that radius in q (rho dphi): along a contact arc that
  // turns M as it moves, a face met early by its deviation stops M at another orientation (l-peg's
  // arc 20, turning 10 degrees over 2.8 mm: 0.02 degree off at 0.008 mm from its end).
  const double phi_slack = m.tcc().half_height_rad() + f_.task().eps_phir_rad * scale + radius / f_.rho();
  return std::abs(c.phi - g.phi_rad()) <= phi_slack;
}

bool Trial::InContactDomain(const Motion& m, const graph::Config& c) const {
  if (m.tcf().expected_contacts_size() > 0 || (m.tcc().goal_contacts_size() == 0 && m.kept_contacts_size() == 0))
    return false;
  if (!NearArcEnd(m, c)) return false;
  if (!Felt(m)) return false;
  std::vector<int> goal;
  for (const auto& w : m.tcc().goal_contacts()) goal.push_back(w.contact());
  if (goal.empty()) return true;  // a contact arc ending in free space, stopped at its real end
  const motion::Vec3 fq{s_.measured.force[0], s_.measured.force[1], s_.measured.force[2] / f_.rho()};
  return motion::InForceDomain(f_, goal, c, fq);
}

// The position baseline: the motion's nominal arc as a path in time (speed along it in q), the
// velocity carrying the measured configuration to the path's point of the next period; no
// accommodation, no force termination, no compliance. Done when the path's time is over and the
// measured configuration lies in the TCC cylinder of the arc's end.
bool Trial::FollowPositionPath(int i) {
  StartWindows();
  const Motion& m = f_.commands().motions(i);
  const graph::CellArc arc = motion::ArcOf(m);
  const double T = f_.commands().control_period_s();
  const double length = f_.ArcLength(m);
  const int steps = PositionSteps(length, m.speed_mm_s(), T);
  for (int k = 0;; ++k) {
    const graph::Config c = s_.config();
    const auto& g = m.tcc().goal();
    if (k >= steps && std::hypot(c.x - g.x(), c.y - g.y()) <= m.tcc().radius_mm() &&
        std::abs(c.phi - g.phi_rad()) <= m.tcc().half_height_rad())
      return true;
    if (k - kSlackPeriods >= steps) return TimedOut(i, k);
    const graph::Config p = graph::AtArc(f_.model(), arc, std::min(1.0, double(k + 1) / steps));
    if (!Advance({(p.x - c.x) / T, (p.y - c.y) / T, (p.phi - c.phi) / T}, i)) return false;
  }
}

// Execute-motion, Get-sensory-information, and the failure conditions seen in the new state.
bool Trial::Advance(const motion::Vec3& velocity, int i) {
  s_ = ExecuteMotion(robot_, {velocity, damping_});
  const double T = f_.commands().control_period_s(), rho = f_.rho();
  asked_.push_back(
      T * std::sqrt(velocity[0] * velocity[0] + velocity[1] * velocity[1] + rho * rho * velocity[2] * velocity[2]));
  if (int(asked_.size()) > kBlockedPeriods) asked_.pop_front();
  ++periods_;
  real_.push_back({s_.truth.real.x, s_.truth.real.y, s_.truth.real.phi_rad});
  if (int(real_.size()) > kGoalStopPeriods + 1) real_.pop_front();
  auto& sum = out_.summary;
  sum.set_peak_force_n(std::max(sum.peak_force_n(), s_.truth.contact_force_n));
  if (keep_) {
    auto* p = out_.series.add_samples();
    p->set_t_s(s_.measured.t_s);
    p->set_x_mm(s_.measured.config[0]), p->set_y_mm(s_.measured.config[1]), p->set_phi_rad(s_.measured.config[2]);
    p->set_fx_n(s_.measured.force[0]), p->set_fy_n(s_.measured.force[1]), p->set_tau_nmm(s_.measured.force[2]);
    p->set_real_x_mm(s_.truth.real.x), p->set_real_y_mm(s_.truth.real.y), p->set_real_phi_rad(s_.truth.real.phi_rad);
    p->set_force_n(s_.truth.contact_force_n);
    p->set_motion(i);
    p->set_cmd_vx_mm_s(velocity[0]), p->set_cmd_vy_mm_s(velocity[1]), p->set_cmd_omega_rad_s(velocity[2]);
    p->set_real_fx_n(s_.truth.reaction[0]), p->set_real_fy_n(s_.truth.reaction[1]);
    p->set_real_tau_nmm(s_.truth.reaction[2]);
    p->set_real_contacts(s_.truth.contacts);
  }
  if (s_.truth.contact_force_n > ex_.limits().max_force_n)
    return Fail(fmp::v1::TRIAL_OUTCOME_EXCESSIVE_FORCE, i, "contact force " + Num(s_.truth.contact_force_n) + " N");
  if (LeftWorkspace()) return Fail(fmp::v1::TRIAL_OUTCOME_LEFT_WORKSPACE, i, "");
  if (Jammed(i)) {
    // Into a contact goal a jam is where the robot stops: blocked, M may be seated (the judge says).
    if (i + 1 == f_.commands().motions_size() && world_.goal_in_contact) {
      blocked_ = true;
      return false;
    }
    return Fail(fmp::v1::TRIAL_OUTCOME_JAMMED, i, "");
  }
  return true;
}

void Trial::StartWindows() {
  contact_run_ = 0;
  recent_.clear();
  recent_.push_back(s_.config());
  asked_.clear();
}

double Trial::Asked() const {
  double asked = 0;
  for (double a : asked_) asked += a;
  return asked;
}

bool Trial::Blocked() const {
  if (int(asked_.size()) < kBlockedPeriods || int(recent_.size()) <= kBlockedPeriods) return false;
  const double asked = Asked();
  const double moved = graph::QDistance(recent_[recent_.size() - 1 - kBlockedPeriods], recent_.back(), f_.rho());
  return asked > kMinBlockedAskMm && moved < kStallFraction * asked;
}

bool Trial::Idle() const { return int(asked_.size()) >= kBlockedPeriods && Asked() <= kMinBlockedAskMm; }

bool Trial::Jammed(int i) {
  contact_run_ = s_.truth.contacts > 0 ? contact_run_ + 1 : 0;
  recent_.push_back(s_.config());
  if (int(recent_.size()) > kJamPeriods + 1) recent_.pop_front();
  if (contact_run_ < kJamPeriods || int(recent_.size()) <= kJamPeriods) return false;
  const Motion& m = f_.commands().motions(i);
  const double asked = m.speed_mm_s() * f_.commands().control_period_s() * kJamPeriods;
  // The path travelled, not the net displacement: a part that turns back within the window (the
  // press at a stall reversing a tilt) has moved.
  double path = 0;
  for (size_t k = 1; k < recent_.size(); ++k) path += graph::QDistance(recent_[k - 1], recent_[k], f_.rho());
  return path < kJamFraction * asked;
}

// The real reference point outside the task's workspace, widened by the estimate's bound (the
// worlds' deviations), or phi outside its range widened by eps_phir.
bool Trial::LeftWorkspace() const {
  const io::TaskModel& task = f_.task();
  const double margin = EstimateBound(ex_) + kMinWorkspaceMarginMm;
  const geometry::Pose& r = s_.truth.real;
  if (r.x < task.x_min - margin || r.x > task.x_max + margin || r.y < task.y_min - margin || r.y > task.y_max + margin)
    return true;
  const double phi_margin = task.eps_phir_rad + motion::kMinTccHalfHeightRad;
  return !task.full_circle && (r.phi_rad < task.phi_min - phi_margin || r.phi_rad > task.phi_max + phi_margin);
}

// Estimate-parameters (thesis 4.5.1; docs/EXECUTION.md): the identified contacts' faces hold the
// measured configuration.
void Trial::EstimateParameters(const std::vector<int>& contacts) { EstimateParametersAt(contacts, s_.config()); }

void Trial::EstimateParametersAt(const std::vector<int>& contacts, const graph::Config& measured) {
  if (!ex_.options().estimate || ex_.options().mode != Mode::kPlan) return;
  for (int k : contacts)
    if (k >= 0 && k < int(f_.model().contacts().size())) estimate_.AddContact(f_.model().contacts()[k], measured);
}

// The contacts of m's expected situation that the force felt at c says are loaded: those without
// which the rest of the situation cannot produce it (to the sensing error, over every deviation
// of the plan's bounds). A contact of the situation that the force does not need may be apart in
// this world (a guarded move onto a face with the orientation held meets a face turned by the
// world with one end of the flush pair, the other a few tenths of a millimetre off): its row
// would tell Estimate-parameters a distance that does not hold.
std::vector<int> Trial::LoadedContacts(const Motion& m, const graph::Config& c) const {
  const double rho = f_.rho();
  const motion::Vec3 fq{s_.measured.force[0], s_.measured.force[1], s_.measured.force[2] / rho};
  std::vector<int> expected, loaded;
  for (const auto& w : m.tcf().expected_contacts()) expected.push_back(w.contact());
  for (size_t k = 0; k < expected.size(); ++k) {
    std::vector<int> others = expected;
    others.erase(others.begin() + k);
    if (!motion::InForceDomain(f_, others, c, fq)) loaded.push_back(expected[k]);
  }
  return loaded;
}

// The contacts motion i + 1 keeps (none after the last).
std::vector<int> Trial::NextKeptContacts(int i) const {
  std::vector<int> out;
  if (i + 1 < f_.commands().motions_size())
    for (const auto& w : f_.commands().motions(i + 1).kept_contacts()) out.push_back(w.contact());
  return out;
}

int Trial::MotionObject(const Motion& m) const {
  for (const auto* list :
       {&m.kept_contacts(), &m.tcf().expected_contacts(), &m.tcc().goal_contacts(), &m.start_contacts()})
    for (const auto& w : *list) {
      const int k = w.contact();
      if (k < 0 || k >= int(f_.model().contacts().size())) continue;
      const auto& c = f_.model().contacts()[k].proto;
      if (c.type() == fmp::v1::Contact::TYPE_A || c.type() == fmp::v1::Contact::TYPE_B) return c.static_object();
    }
  return ex_.goal_object();
}

bool Trial::Fail(TrialOutcome outcome, int i, const std::string& detail) {
  failed_ = true;
  auto& sum = out_.summary;
  sum.set_outcome(outcome);
  sum.set_detail(detail);
  const Motion& m = f_.commands().motions(i);
  sum.set_motion(i);
  sum.set_plan_arc(m.plan_arc());
  sum.set_guaranteed(m.guaranteed());
  sum.set_label(m.label());
  const geometry::Pose& r = s_.truth.real;
  sum.set_goal_error_mm(std::hypot(r.x - world_.goal.x, r.y - world_.goal.y));
  sum.set_goal_error_rad(std::abs(r.phi_rad - world_.goal.phi_rad));
  return false;
}

// Every motion done: success when M is at the world's goal within the tolerance (the force limit
// held, or the trial would have stopped); for a contact goal, when M is at rest, touches every static
// edge the nominal goal touches, in the world's geometry (io/contact_goal.h; the robot's Truth), and,
// where the world's goal is carried rigidly (sim::TrialWorld::goal_carried), is within the tolerance
// of it (DESIGN.md section 6). With shape errors no rigid motion carries the goal: the edges decide.
void Trial::Judge() {
  auto& sum = out_.summary;
  const geometry::Pose& r = s_.truth.real;
  const double mm = std::hypot(r.x - world_.goal.x, r.y - world_.goal.y);
  const double rad = std::abs(r.phi_rad - world_.goal.phi_rad);
  sum.set_goal_error_mm(mm);
  sum.set_goal_error_rad(rad);
  const int last = f_.commands().motions_size() - 1;
  const std::string where = Num(mm) + " mm, " + Num(rad * 180 / M_PI) + " deg from the goal";
  const bool within = mm <= ex_.limits().goal_tolerance_mm && rad <= ex_.limits().goal_tolerance_rad;
  if (world_.goal_in_contact) {
    // Seated: at rest (a part still turning on its way is not), touching every goal edge, and where
    // the world's goal is carried rigidly, within the tolerance of it (DESIGN.md section 6). A
    // motion into the goal that stopped blocked and left M unseated is a jam.
    const auto outcome = blocked_ ? fmp::v1::TRIAL_OUTCOME_JAMMED : fmp::v1::TRIAL_OUTCOME_OFF_GOAL;
    const std::string blocked = blocked_ ? "blocked, " : "";
    if (!Stopped(real_, f_.commands().motions(last))) {
      Fail(outcome, last, blocked + "not at rest at the contact goal (" + where + ")");
    } else if (!s_.truth.goal_contacts_held) {
      Fail(outcome, last, blocked + "not touching every edge of the contact goal (" + where + ")");
    } else if (world_.goal_carried && !within) {
      Fail(outcome, last, blocked + "touching every goal edge, but " + where);
    } else {
      sum.set_outcome(fmp::v1::TRIAL_OUTCOME_SUCCESS);
    }
    return;
  }
  if (within) {
    sum.set_outcome(fmp::v1::TRIAL_OUTCOME_SUCCESS);
    return;
  }
  Fail(fmp::v1::TRIAL_OUTCOME_OFF_GOAL, last, where);
}

}  // namespace

bool IntoContactGoal(const motion::Follower& f, int i) {
  return f.task().goal_in_contact && i + 1 == f.commands().motions_size();
}

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kPlan:
      return "plan";
    case Mode::kPosition:
      return "position";
    case Mode::kNominalCompliant:
      return "nominal-compliant";
  }
  return "?";
}

Limits LimitsOf(const io::TaskModel& task) {
  const auto& c = task.proto.control();
  const double fd = c.desired_force_n() > 0 ? c.desired_force_n() : 5;
  Limits l;
  l.max_force_n = c.max_force_n() > 0 ? c.max_force_n() : kMaxForceFactor * fd;
  const io::GoalTolerance tolerance = io::GoalToleranceOf(task.proto, task.eps_pr_mm, task.eps_phir_rad);
  l.goal_tolerance_mm = tolerance.mm;
  l.goal_tolerance_rad = tolerance.rad;
  return l;
}

double WorldScale(const fmp::v1::Commands& commands, const Options& options) {
  if (options.world_scale > 0) return options.world_scale;
  return commands.uncertainty_scale() > 0 ? commands.uncertainty_scale() : 1;
}

io::TaskModel WorldTask(const fmp::v1::Commands& commands, const std::string& path, double scale) {
  Options o;
  o.world_scale = scale;
  const io::TaskModel task = io::ValidateTask(commands.task(), path, /*warn=*/false);
  const double k = WorldScale(commands, o);
  if (scale > 0)
    io::CheckUncertaintyScale(task, k, "--uncertainty-scale");
  else
    io::CheckRecordedUncertaintyScale(task, k, path, "uncertainty_scale");
  return io::ScaleUncertainty(task, k);
}

std::uint64_t TrialSeed(std::uint64_t seed, int trial) { return sim::DeriveSeed(seed, std::uint64_t(trial)); }

namespace {

// The static object nearest to M placed at the task's goal (the one the world's goal is carried
// with, sim/world.h).
int GoalObject(const io::TaskModel& task) {
  const geometry::Ring placed = geometry::Place(task.goal, task.manipulated.ring);
  int best = 0;
  double best_d = INFINITY;
  for (size_t k = 0; k < task.statics.size(); ++k) {
    const double d = geometry::Classify(placed, task.statics[k].ring) != geometry::Overlap::kSeparate
                         ? 0
                         : geometry::BoundaryDistance(placed, task.statics[k].ring);
    if (d < best_d) best_d = d, best = static_cast<int>(k);
  }
  return best;
}

}  // namespace

Executor::Executor(const fmp::v1::Commands& commands, const std::string& path, const Options& options)
    : follower_(commands, path),
      options_(options),
      limits_(LimitsOf(follower_.task())),
      estimate_model_(EstimateModelOf(
          io::ScaleUncertainty(follower_.task(), commands.uncertainty_scale() > 0 ? commands.uncertainty_scale() : 1),
          options.estimate_rotation)),
      goal_object_(GoalObject(follower_.task())) {
  if (options.goal_tolerance_mm > 0) limits_.goal_tolerance_mm = options.goal_tolerance_mm;
  if (options.goal_tolerance_rad > 0) limits_.goal_tolerance_rad = options.goal_tolerance_rad;
  if (commands.motions_size() == 0) throw Error(ExitCode::kDataError, path, "the commands hold no motion");
  if (options.mode == Mode::kNominalCompliant)
    for (const auto& m : commands.motions())
      if (m.space() != fmp::v1::PlanArc::SPACE_FREE)
        throw Error(ExitCode::kDataError, path,
                    "--baseline nominal-compliant runs a free path, but motion " + std::to_string(m.plan_arc()) +
                        " is in contact: pass the commands of a `plan-synth --nominal` plan");
}

TrialResult Executor::RunTrial(sim::TrialRobot& robot, int trial, std::uint64_t seed, bool keep) const {
  Trial t(*this, robot, keep);
  return t.Run(trial, seed);
}

std::vector<TrialResult> RunTrials(const Executor& executor, const RobotFactory& factory, TrialRange range,
                                   std::uint64_t seed, int threads, int keep, std::atomic<int>* done,
                                   std::shared_ptr<Error>* robot_error) {
  const int n = std::max(0, range.count);
  std::vector<TrialResult> results(n);
  std::vector<char> ran(results.size(), 0);
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::shared_ptr<Error> first_robot_error;
  auto worker = [&] {
    try {
      std::unique_ptr<sim::TrialRobot> robot = factory();
      for (int i; (i = next.fetch_add(1)) < n;) {
        const int k = range.first + i;
        results[i] = executor.RunTrial(*robot, k, seed, k < keep);
        ran[i] = 1;
        if (done) done->fetch_add(1);
        if (results[i].robot_error) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!first_robot_error) first_robot_error = results[i].robot_error;
          next.store(n);
          return;
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(n);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (first_robot_error && robot_error) {
    // Every trial handed out ran to its end or to the failure, so the trials run are first .. first + m.
    int m = 0;
    while (m < n && ran[m]) ++m;
    results.resize(m);
    *robot_error = first_robot_error;
    return results;
  }
  if (error) std::rethrow_exception(error);
  if (first_robot_error) throw *first_robot_error;
  return results;
}

std::vector<TrialResult> RunTrials(const Executor& executor, const RobotFactory& factory, int n, std::uint64_t seed,
                                   int threads, int keep, std::atomic<int>* done, std::shared_ptr<Error>* robot_error) {
  return RunTrials(executor, factory, TrialRange{0, n}, seed, threads, keep, done, robot_error);
}

Interval Wilson(int k, int n, double z) {
  if (n <= 0) return {0, 1};
  const double p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace fmp::execute
