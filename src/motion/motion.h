// Motion commands (thesis 4.4 and 4.5.1; DESIGN.md section 5): GenerateCommands turns a plan into
// one motion per arc (proto/commands.proto); ComputeMotion and Terminate are the thesis'
// Compute-motion() and Terminate(), which the executor (src/execute) runs every control period.
//
// Velocity law (4.4.1, eq. 4.3 / 4.5 re-anchored): every control period the measured configuration
// is located on the nominal C-arc (its closest point, parameter s*), and the commanded velocity
// carries it in one period to the arc's point one step of speed * period further (clamped at the
// arc's end): the arc's tangent from the measured configuration, so that a deviation is corrected
// in the same period. Accommodation (4.4.2): on an arc in contact v_f = -B^-1 f_d sum_k e_k with
// e_k the cone edge of kept contact k opposing the tangential motion (eq. 4.7 one contact, 4.8 two
// with beta_i = beta_j = f_d): under the damper the reaction is then f_d e_k, i.e. the normal
// reaction of each kept contact is f_d. v_f is zero where a cone edge dips below the tangent plane
// (Motion.accommodation false).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "commands.pb.h"
#include "cspace/model.h"
#include "graph/arcs.h"
#include "io/task.h"
#include "plan.pb.h"
#include "uncertainty/contact_domain.h"

namespace fmp::motion {

using Vec3 = std::array<double, 3>;

// A force is felt (TCF) when its magnitude is at least max(kFeltEpsFFactor * eps_f,
// kFeltDesiredFraction * f_d), N: above the sensing noise, below the accommodation's force.
constexpr double kFeltEpsFFactor = 2.0;
constexpr double kFeltDesiredFraction = 0.2;
// A force lies in a cone of cone edges when its residual off the cone is at most this fraction of
// its magnitude plus eps_f (dimensionless).
constexpr double kConeResidualFraction = 1e-3;
// The TCC cylinder is at least this wide (mm) and high (rad), so that a zero uncertainty still
// lets the motion end (the velocity law reaches the goal to rounding).
constexpr double kMinTccRadiusMm = 1e-4;
constexpr double kMinTccHalfHeightRad = 1e-6;
// A motion ended by TCF presses into its new contacts once the measured configuration is this
// close (in q, mm) to its arc's end.
constexpr double kAtEndMm = 1e-3;
// The final tangent of an arc (the motion into a contact goal past its end) is taken over this
// last fraction of the arc's parameter.
constexpr double kTangentStep = 1e-6;
// Kept contacts' generalized normals (unit) whose part independent of the others is below this are
// not another direction (a flat edge's two ends).
constexpr double kNormalIndependence = 1e-6;
// Expected new contacts whose unit normals (world) agree within this angle (rad) lie on one face
// (an edge flush on it): PressVelocity presses them together with f_d, not with f_d each. Faces
// of the tasks differ by degrees (chamfers 30-45 deg); the normals of one flush contact differ by
// the measured orientation's error (eps_phir, 1.7e-3 rad for the samples) at most.
constexpr double kFlushNormalRad = 0.01;
// The closest point of the arc to the measured configuration: the arc sampled at this many
// pieces, then refined by golden section.
constexpr int kLocateSamples = 64;
// The velocity law's pull (in q) is at most this many times the motion's speed: a motion that starts
// off its arc (the motion before ended where the world's contact stopped it, short of or past the
// nominal end) comes back onto it over a few periods instead of in one. Pulled back in one period
// (0.5 to 0.85 mm, up to 1.7 deg), a free arc whose part still touched the pocket's walls pressed
// them with 21 to 30 N against the 20 N limit (l-peg drawn wider, 5 of 1,000 worlds); at twice the
// speed the pull into a face is at most 2 f_d under the damper, the accommodation's 2 f_d on top
// of it within the default limit of 4 f_d.
constexpr double kMaxLawSpeedFactor = 2.0;
// Golden-section steps after the sampling: the bracket of 2 / kLocateSamples shrinks by 0.618 per
// step, to 1e-12 of the arc in 50.
constexpr int kLocateGoldenSteps = 50;

// cmd-gen: the commands of a plan (its task read from the plan). path is for messages.
fmp::v1::Commands GenerateCommands(const fmp::v1::Plan& plan, const std::string& path);

// The motions in words (cmd-gen --explain).
std::string ExplainCommands(const fmp::v1::Commands& commands);

// The commands with the contact model of their task, for ComputeMotion and Terminate.
class Follower {
 public:
  Follower(const fmp::v1::Commands& commands, const std::string& path);
  Follower(const Follower&) = delete;  // the contact index refers to the model
  Follower& operator=(const Follower&) = delete;
  const fmp::v1::Commands& commands() const { return commands_; }
  const cspace::Model& model() const { return model_; }
  const io::TaskModel& task() const { return task_; }
  double rho() const { return commands_.rho_mm_per_rad(); }
  // The length in q (graph::ArcLength) of a motion's nominal arc, computed once: the arc of plan arc
  // m.plan_arc() (a resumed motion keeps its arc), or computed now for a motion of another arc.
  double ArcLength(const fmp::v1::Motion& m) const;
  // The nominal arc's configurations at s = k / kLocateSamples, k = 0 .. kLocateSamples (Locate's
  // first scan), computed once for the arc of plan arc m.plan_arc(); null for a motion of another arc.
  const std::vector<graph::Config>* LocateSamples(const fmp::v1::Motion& m) const;
  // The bounds the plan was made for: the task's uncertainty declaration times the commands'
  // uncertainty scale (uncertainty::Bounds of io::ScaleUncertainty), and its contact index.
  const uncertainty::Bounds& bounds() const { return index_->bounds(); }
  const uncertainty::ContactIndex& index() const { return *index_; }
  // The index contact of a model contact (-1: none, e.g. a workspace bound).
  int IndexContact(int model_contact) const;
  // The generators of the cone of every reaction the contacts (model indices) can produce at the
  // observed configuration c over every deviation of the bounds (uncertainty::ReactionCone of their
  // force ranges: normals turned as the declaration lets their edges turn, contact points anywhere
  // in their disks): the Generalized Force Domain without the sensing error. A contact the index
  // does not hold gives its nominal friction cone at mu_max.
  std::vector<std::array<double, 3>> ReactionGenerators(const std::vector<int>& contacts, const graph::Config& c) const;
  // The largest sensing error of a reading in q: |(e_f, e_tau / rho)| <= sqrt(eps_f^2 + (eps_tau / rho)^2).
  double NoiseQ() const;

 private:
  fmp::v1::Commands commands_;
  io::TaskModel task_;
  cspace::Model model_;
  std::unique_ptr<uncertainty::ContactIndex> index_;
  std::vector<int> index_of_;  // model contact -> index contact
  // The motion's own arc (plan arc m.plan_arc(), a resumed motion keeping it), or -1.
  int OwnArc(const fmp::v1::Motion& m) const;
  std::vector<double> lengths_;                      // per motion
  std::vector<std::vector<graph::Config>> samples_;  // per motion: LocateSamples
};

// The motion's nominal C-arc, evaluable with graph::AtArc.
graph::CellArc ArcOf(const fmp::v1::Motion& motion);

// Compute-motion (thesis 4.4): the commanded velocity (x mm/s, y mm/s, phi rad/s) at the measured
// configuration (x mm, y mm, phi rad) and generalized force (f_x N, f_y N, tau N*mm).
Vec3 ComputeMotion(const Follower& f, int motion, const graph::Config& measured, const Vec3& force);
// The same for a motion of the executor's own (e.g. a guarded motion resumed compliant, thesis 4.4).
Vec3 ComputeMotion(const Follower& f, const fmp::v1::Motion& motion, const graph::Config& measured, const Vec3& force);
// The command a free arc is judged under (Arc-Evaluation): along the arc's tangent at the measured
// configuration's place on it, at the motion's speed, without the law's pull back onto the arc;
// with the accommodation's press into the contacts the motion keeps (thesis eq. 4.7 / 4.8), where
// it keeps any (a free arc resumed on a contact it met).
Vec3 TangentMotion(const Follower& f, const fmp::v1::Motion& motion, const graph::Config& measured);

// The guarded press (in q: x, y mm/s, rho * phi mm/s) along the normals of the motion's expected
// new contacts, f_d under the damper per face they lie on (kFlushNormalRad): what a motion ended by TCF adds at its
// arc's end (and what the executor adds when the motion stalls short of it, the contact met early: docs/EXECUTION.md).
// Whether the expected contacts of a motion all lie on one face (their normals within
// kFlushNormalRad at the measured configuration): a goal seated flush, not a corner.
bool GoalOnOneFace(const Follower& f, const fmp::v1::Motion& m, const graph::Config& measured);
Vec3 PressVelocity(const Follower& f, const fmp::v1::Motion& motion, const graph::Config& measured);

struct Termination {
  enum class Verdict {
    kContinue,
    kDone,               // by TCC or TCF
    kComply,             // guarded motion stopped by a contact it can comply with: resume compliant
    kUnexpectedContact,  // a contact neither kept nor expected (contact, name)
  } verdict = Verdict::kContinue;
  std::string by;  // "TCC" or "TCF" when done
  // The contact identified (-1: none or unidentified); with kContinue, a contact the motion keeps
  // or expects whose force is not (yet) in the goal's domain: never complied with.
  int contact = -1;
  std::string name;  // its name, or "an unidentified contact"
};
const char* VerdictName(Termination::Verdict v);

// Terminate (thesis 4.5.1) with TCC and TCF of the motion.
Termination Terminate(const Follower& f, int motion, const graph::Config& measured, const Vec3& force);
Termination Terminate(const Follower& f, const fmp::v1::Motion& motion, const graph::Config& measured,
                      const Vec3& force);

// A guarded motion stopped by a contact it can comply with (Terminate: kComply), resumed as a
// compliant motion keeping the identified contact, accommodation on (thesis 4.4).
fmp::v1::Motion Resumed(const fmp::v1::Motion& guarded, const Termination& t);
// Whether the motion is a guarded one resumed so (its type COMPLIANT, while its arc's label, which
// gave the planned motion its type, is not); its kept contacts are then part of the goal's contact
// situation that Terminate's TCF tells.
bool ResumedGuarded(const fmp::v1::Motion& m);

// The contacts that are one touch with contact k at c: on a pair of a static and a manipulated
// edge that meet at k and lie flush at c (antiparallel within kFlushNormalRad), a vertex of either
// edge on the other, within radius_mm of meeting at c. Along a flush overlap the reaction acts
// anywhere, and which end carries it turns on a rotation far below the orientation's error.
std::vector<int> FlushPartners(const Follower& f, int k, const graph::Config& c, double radius_mm);

// The distance (Euclidean, in the units of x) of x to the cone the generators span (0 inside it).
double ConeDistance(const std::vector<Vec3>& generators, const Vec3& x);

// Whether the force (in q) lies in the Generalized Force Domain of the contacts' situation at c
// (thesis 4.5.1, TCF: "the measured force belongs to the GFD of the goal's contact situation"):
// within the sensing error (Follower::NoiseQ, and kConeResidualFraction of |F| for rounding) of the
// cone of Follower::ReactionGenerators.
bool InForceDomain(const Follower& f, const std::vector<int>& contacts, const graph::Config& c, const Vec3& force_q);

// Whether the force (in q: f_x, f_y, tau / rho) lies in the friction cones (mu) of the contacts
// at the configuration, to the tolerance: the GFD test of TCF.
bool InCones(const Follower& f, const std::vector<int>& contacts, const graph::Config& c, const Vec3& force_q,
             double mu, double tolerance_n);

}  // namespace fmp::motion
