#include "planning/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/error.h"
#include "cspace/cedge.h"
#include "graph/build.h"
#include "io/task_ranges.h"
#include "planning/plan_path.h"
#include "planning/tolerances.h"
#include "uncertainty/tolerances.h"

namespace fmp::planning {

using uncertainty::ContactMode;
using uncertainty::DamperContact;
using uncertainty::DamperSolution;
using uncertainty::Dot3;

namespace {

bool Subset(const Situation& a, const Situation& b) {
  return a.contacts.size() < b.contacts.size() &&
         std::includes(b.contacts.begin(), b.contacts.end(), a.contacts.begin(), a.contacts.end());
}

Vec3 Q(const Configuration& a, const Configuration& b, double rho) {
  return {a.x - b.x, a.y - b.y, rho * (a.phi - b.phi)};
}

}  // namespace

std::string LabelName(Label label) {
  switch (label) {
    case Label::kCompliant:
      return "COMPLIANT";
    case Label::kGuarded:
      return "GUARDED";
    case Label::kAmbiguous:
      return "AMBIGUOUS";
  }
  return "?";
}

fmp::v1::ArcLabel ToArcLabel(Label label) {
  switch (label) {
    case Label::kCompliant:
      return fmp::v1::ARC_LABEL_COMPLIANT;
    case Label::kGuarded:
      return fmp::v1::ARC_LABEL_GUARDED;
    case Label::kAmbiguous:
      return fmp::v1::ARC_LABEL_AMBIGUOUS;
  }
  return fmp::v1::ARC_LABEL_UNSPECIFIED;
}

std::string ReasonText(Reason reason) {
  switch (reason) {
    case Reason::kNone:
      return "compliant";
    case Reason::kBandT:
      return "v_t in D_pi_t: it may press into the contact or leave it";
    case Reason::kBandF:
      return "v_t in D_pi_f: it may slide either way or stick";
    case Reason::kBandR0:
      return "v_t in D_pi_r0: the rotation may go either way";
    case Reason::kSticks:
      return "the object sticks (pivots about the contact point)";
    case Reason::kErrorNotReduced:
      return "the compliant motion does not reduce the error";
    case Reason::kContactNotCompliant:
      return "not compliant at one of its contacts";
    case Reason::kJams:
      return "the object may jam (both contacts can stop it)";
    case Reason::kRegionsDiffer:
      return "the contacts' motion regions disagree";
    case Reason::kAmbiguousMotion:
      return "the damper has several consistent motions";
  }
  return "?";
}

Evaluator::Evaluator(const cspace::Model& model, const uncertainty::Bounds& bounds)
    : index_(model, bounds), locator_(model), goal_edges_(io::GoalEdges(model.task())) {
  of_model_contact_.assign(model.contacts().size(), -1);
  for (int k = 0; k < static_cast<int>(index_.contacts().size()); ++k) of_model_contact_[index_.contacts()[k].id] = k;
  const io::TaskModel& task = model.task();
  goal_tolerance_ = io::GoalToleranceOf(task.proto, task.eps_pr_mm, task.eps_phir_rad);
}

// The task edges a basic contact touches: type B its static edge, from its first vertex to the
// next vertex of the model's polygon (collinear task vertices between them included: one edge);
// type A the two edges that meet at its static vertex.
bool Evaluator::ReachesGoal(const Situation& s, const Configuration& c) const {
  if (goal_edges_.empty()) return false;
  // Where the situation holds M near c, within the tolerance of the goal: a stop held by another
  // contact short of it, or tilted (a key's stem leaning on the pocket's mouth while its foot
  // touches the floor), is not M seated at the goal.
  const io::TaskModel& goal_task = index_.model().task();
  // A situation of three contacts holds at one orientation only: where it is, is best told by the
  // pair of its contacts whose configuration at c's orientation lies nearest c (the pair of the
  // first two alone put a peg wedged on the hole's bottom at the mouth's height).
  Configuration at = NominalContactConfiguration(c, s);
  if (s.contacts.size() == 3) {
    const double rho = bounds().rho_mm_per_rad;
    double best = INFINITY;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) {
        cspace::Vec2 p;
        if (!cspace::SolveFaces(index_.Def(s.contacts[a]).face, index_.Def(s.contacts[b]).face, c.phi, &p)) continue;
        const Configuration here{p.x, p.y, c.phi};
        const Vec3 e = Q(c, here, rho);
        if (Dot3(e, e) < best) best = Dot3(e, e), at = here;
      }
  }
  if (std::hypot(at.x - goal_task.goal.x, at.y - goal_task.goal.y) > goal_tolerance_.mm ||
      std::fabs(std::remainder(at.phi - goal_task.goal.phi_rad, 2 * M_PI)) > goal_tolerance_.rad)
    return false;
  const cspace::Model& model = index_.model();
  std::vector<bool> touched(goal_edges_.size(), false);
  for (int k : s.contacts) {
    const fmp::v1::Contact& c = index_.Def(k).proto;
    const int o = c.static_object();
    if (o < 0 || o >= static_cast<int>(model.task().statics.size())) continue;
    const int n = static_cast<int>(model.task().statics[o].ring.size());
    std::vector<int> edges;  // task edges (first vertices)
    if (c.type() == fmp::v1::Contact::TYPE_A) {
      edges = {(c.static_vertex() + n - 1) % n, c.static_vertex()};
    } else if (c.type() == fmp::v1::Contact::TYPE_B) {
      const std::vector<int>& orig = model.statics()[o].original;
      const int m = static_cast<int>(orig.size());
      for (int i = 0; i < m; ++i)
        if (orig[i] == c.static_edge())
          for (int v = orig[i]; v != orig[(i + 1) % m]; v = (v + 1) % n) edges.push_back(v);
    }
    for (size_t g = 0; g < goal_edges_.size(); ++g)
      for (int e : edges) touched[g] = touched[g] || (goal_edges_[g].object == o && goal_edges_[g].vertex == e);
  }
  return std::all_of(touched.begin(), touched.end(), [](bool t) { return t; });
}

bool Evaluator::EndsAtContactGoal(const fmp::v1::PlanArc& pa) const {
  const io::TaskModel& task = index_.model().task();
  if (!task.goal_in_contact || goal_edges_.empty()) return false;
  return AtContactGoal({pa.to().x(), pa.to().y(), pa.to().phi_rad()});
}

bool Evaluator::AtContactGoal(const Configuration& c) const {
  if (!index_.model().task().goal_in_contact || goal_edges_.empty()) return false;
  const std::vector<int> here = IndexContacts(locator_.At({c.x, c.y, c.phi}));
  return !here.empty() && ReachesGoal({here}, c);
}

std::vector<int> Evaluator::IndexContacts(const std::vector<int>& model_contacts) const {
  std::vector<int> out;
  for (int id : model_contacts)
    if (id >= 0 && id < static_cast<int>(of_model_contact_.size()) && of_model_contact_[id] >= 0)
      out.push_back(of_model_contact_[id]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

DamperContact Evaluator::DamperContactAt(int contact, const Configuration& c_A, double mu) const {
  uncertainty::ContactFrame f =
      uncertainty::FrameOf(index_.Def(contact), {c_A.x, c_A.y}, c_A.phi, bounds().rho_mm_per_rad);
  return {f.N, f.T, mu};
}

Configuration Evaluator::NominalContactConfiguration(const Configuration& c, const Situation& s) const {
  if (s.contacts.size() == 2) {
    cspace::Vec2 p;
    if (cspace::SolveFaces(index_.Def(s.contacts[0]).face, index_.Def(s.contacts[1]).face, c.phi, &p))
      return {p.x, p.y, c.phi};
  }
  return index_.NearestContactConfiguration(s.contacts[0], c);
}

namespace {
std::vector<uncertainty::ForceRange> RangesOf(const uncertainty::ContactIndex& index, const Configuration& c,
                                              const Situation& s) {
  std::vector<uncertainty::ForceRange> ranges;
  for (int k : s.contacts) ranges.push_back(uncertainty::ForceRangeOf(index, k, c));
  return ranges;
}
}  // namespace

uncertainty::ForceDomain Evaluator::ForceDomainOf(const Configuration& c, const Situation& s, const Vec3& v_t) const {
  if (!bounds().force_domains_under_command)
    return uncertainty::GeneralizedForceDomain(RangesOf(index_, c, s), bounds());
  return uncertainty::GeneralizedForceDomainUnder(RangesOf(index_, c, s), v_t, bounds());
}

uncertainty::ForceDomain Evaluator::ReactionConeOf(const Configuration& c, const Situation& s, const Vec3& v_t) const {
  if (!bounds().force_domains_under_command) return uncertainty::ReactionCone(RangesOf(index_, c, s), bounds());
  return uncertainty::ReactionConeUnder(RangesOf(index_, c, s), v_t, bounds());
}

namespace {

// The part of a across the nominal trajectory, whose direction is u (|u| > 0).
Vec3 Across(const Vec3& a, const Vec3& u) {
  const double k = Dot3(a, u) / Dot3(u, u);
  return {a[0] - k * u[0], a[1] - k * u[1], a[2] - k * u[2]};
}

}  // namespace

// Condition 2 of Compliant-Configuration, the error reduced: how fast the distance between the
// actual trajectory (at c_A, moving at v_N) and the nominal one (at c_o, moving at v_nominal)
// grows, d2 - d1 per unit time, with e = c_o - c_A and d1 = |e|. Our reading (docs/EVALUATION.md
// "The error is a distance to the nominal trajectory"): where M moves on along the nominal
// trajectory's direction (v_N . v_nominal > 0), the distance to the trajectory, the path, across
// its direction: a motion slowed by friction along its path, or behind its nominal place on it,
// stays on it. On the trajectory (no error across it) the error grows at |v_N - v_nominal| across
// it. Otherwise the distance to the nominal configuration itself.
double Evaluator::ErrorRate(const Vec3& e, const Vec3& v_N, const Vec3& v_nominal) {
  const Vec3 dv = {v_nominal[0] - v_N[0], v_nominal[1] - v_N[1], v_nominal[2] - v_N[2]};
  if (Dot3(v_nominal, v_nominal) > 0 && Dot3(v_N, v_nominal) > 0) {
    const Vec3 e_across = Across(e, v_nominal), dv_across = Across(dv, v_nominal);
    const double d1 = std::sqrt(Dot3(e_across, e_across));
    return d1 > kOnTrajectoryMm ? Dot3(e_across, dv_across) / d1 : std::sqrt(Dot3(dv_across, dv_across));
  }
  const double d1 = std::sqrt(Dot3(e, e));
  return d1 > 0 ? Dot3(e, dv) / d1 : std::sqrt(Dot3(dv, dv));
}

// Compliant-Configuration(c_o, C_i, v_t), thesis 4.3.1 (one contact).
ContactVerdict Evaluator::CompliantContact(const Configuration& c_o, int contact, const Vec3& v_t) const {
  return CompliantContact(c_o, contact, v_t, v_t);
}

ContactVerdict Evaluator::CompliantContact(const Configuration& c_o, int contact, const Vec3& v_t,
                                           const Vec3& v_nominal) const {
  ContactVerdict v;
  v.contact = contact;
  v.range = uncertainty::ForceRangeOf(index_, contact, c_o);
  // Partition the dual plane considering uncertainty: is v_t in D_pi_t, D_pi_f or D_pi_r0?
  v.region = uncertainty::ClassifyCommand(v.range, v_t, bounds());
  v.c_A = index_.NearestContactConfiguration(contact, c_o);
  v.motion =
      uncertainty::SolveDamper({DamperContactAt(contact, v.c_A, bounds().mu_nominal)}, v_t, bounds().accommodation);
  const double rho = bounds().rho_mm_per_rad;
  Vec3 e = Q(c_o, v.c_A, rho);
  v.d1 = std::sqrt(Dot3(e, e));
  // In D_pi_t (a command along the face: it may press into the contact or leave it) the command
  // is compliant when both outcomes are benign (the revised reading, docs/EVALUATION.md): leaving
  // moves M along v_t, pressing slides it with one sense (and one sense of rotation) in every world
  // that presses, without moving it away from the nominal one.
  const bool along_face = v.region.in_pi_t_benign();
  if (v.region.in_pi_t() && !along_face) return v.reason = Reason::kBandT, v;
  if (v.region.leaves > 0) {
    v.v_N = v_t;  // the contact breaks at once: the motion is the commanded one
    return v;
  }
  if (v.region.in_pi_f()) return v.reason = Reason::kBandF, v;
  if (v.region.mode == ContactMode::kStick) return v.reason = Reason::kSticks, v;
  if (v.region.in_pi_r0()) return v.reason = Reason::kBandR0, v;
  if (along_face) {
    // At c_A (on the face) the command is tangent or leaves; pressing elsewhere slides along the
    // face: the error is not increased (d2 <= d1), and the motion is v_t's own where it leaves.
    const DamperSolution* pressed = nullptr;
    for (const DamperSolution& d : v.motion)
      if (d.modes[0] == v.region.mode) pressed = &d;
    v.v_N = pressed ? pressed->velocity : v_t;
    const Vec3 dv = {v_nominal[0] - v.v_N[0], v_nominal[1] - v.v_N[1], v_nominal[2] - v.v_N[2]};
    v.d2_rate = v.d1 > 0 ? Dot3(e, dv) / v.d1 : 0;
    if (v.d2_rate > uncertainty::kSignTolerance * (1 + std::sqrt(Dot3(v_t, v_t)))) v.reason = Reason::kErrorNotReduced;
    return v;
  }
  if (v.motion.size() != 1 || v.motion[0].modes[0] != v.region.mode) return v.reason = Reason::kAmbiguousMotion, v;
  // Error-corrective: c'_o = c_o + eps v_nominal, c'_A = c_A + eps v_N, d2 < d1 as eps -> 0+, the
  // distance to the nominal trajectory (ErrorRate). On the trajectory (no error across it) the error
  // grows at the speed at which v_N leaves it: reading d1 = 0 as "no error to reduce" whatever v_N
  // labelled pocket-field's contact arcs GUARANTEED, and its plan then succeeded in 0 to 33 of 100
  // sampled worlds (docs/EVALUATION.md). M moving on along the trajectory and on it keeps the error
  // from growing (to kOnTrajectoryRate of the nominal speed: the rounding of the motions).
  v.v_N = v.motion[0].velocity;
  v.d2_rate = ErrorRate(e, v.v_N, v_nominal);
  if (v.d2_rate <= kOnTrajectoryRate * std::sqrt(Dot3(v_nominal, v_nominal)) && Dot3(v.v_N, v_nominal) > 0)
    v.on_trajectory = true;
  if (!(v.d2_rate < 0) && !v.on_trajectory) v.reason = Reason::kErrorNotReduced;
  return v;
}

// Two pressing contacts on one edge (type B on one static edge, or type A on one manipulated
// edge: a flat edge-edge contact) whose robust rotation senses differ: each contact alone would
// turn the object INTO the other one, for every deviation, so neither can hold alone and both stay
// (a jam is excluded apart): the object slides flat, as the joint motion checked next says. With
// contact i held, the other contact point's normal velocity is omega_i Cross(d_ij, N) (N the
// common reaction direction, d_ij = r_j - r_i); it presses when that is negative. Robust when
// |Cross(d, N0)| exceeds what the contact points' disks and the normal's turn can change.
bool Evaluator::HoldsFlat(const SituationVerdict& v, const Situation& s) const {
  const uncertainty::BasicContact &a = index_.contacts()[s.contacts[0]], &b = index_.contacts()[s.contacts[1]];
  const bool same_edge =
      a.type_a == b.type_a && a.static_object == b.static_object &&
      (a.type_a ? a.manipulated_feature == b.manipulated_feature && a.static_feature != b.static_feature
                : a.static_feature == b.static_feature && a.manipulated_feature != b.manipulated_feature);
  if (!same_edge) return false;
  const uncertainty::ForceRange &fa = v.contacts[0].range, &fb = v.contacts[1].range;
  const cspace::Vec2 d = fb.r0 - fa.r0, n = {std::cos(fa.theta0), std::sin(fa.theta0)};
  const double cross = geometry::Cross(d, n);
  const double margin = fa.r_slack + fb.r_slack + geometry::Norm(d) * std::sin(std::max(fa.dtheta, fb.dtheta));
  if (!(std::fabs(cross) > margin)) return false;
  const int wa = v.contacts[0].region.rotation, wb = v.contacts[1].region.rotation;
  return wa * cross < 0 && wb * -cross < 0;
}

// Compliant-Configuration(c, C_S, v_t), thesis 4.3.1 (several contacts).
SituationVerdict Evaluator::CompliantConfiguration(const Configuration& c, const Situation& s, const Vec3& v_t) const {
  return CompliantConfiguration(c, s, v_t, v_t);
}

SituationVerdict Evaluator::CompliantConfiguration(const Configuration& c, const Situation& s, const Vec3& v_t,
                                                   const Vec3& v_nominal) const {
  SituationVerdict v;
  v.situation = s;
  v.evaluated = true;
  v.c_A = NominalContactConfiguration(c, s);
  for (int k : s.contacts) v.contacts.push_back(CompliantContact(c, k, v_t, v_nominal));
  if (s.contacts.size() == 1) {
    v.motion = v.contacts[0].motion;
    v.reason = v.contacts[0].reason;
    return v;
  }
  if (s.contacts.size() == 3) return CompliantTriple(c, v, v_t, v_nominal);
  std::vector<DamperContact> dcs;
  for (int k : s.contacts) dcs.push_back(DamperContactAt(k, v.c_A, bounds().mu_nominal));
  v.motion = uncertainty::SolveDamper(dcs, v_t, bounds().accommodation);
  for (const ContactVerdict& cv : v.contacts)
    if (!cv.compliant()) return v.reason = Reason::kContactNotCompliant, v;
  // The same motion region at every contact (our reading, docs/EVALUATION.md): no world jams, the
  // contacts that press rotate the object the same way, and the joint motion at c_A is one and
  // keeps each held contact's own sense of sliding.
  const auto &r0 = v.contacts[0].region, &r1 = v.contacts[1].region;
  // A jam needs the reaction -B v_t inside the sum of the two friction cones of the world; if it
  // is outside the outer bound of every world's sum, no world jams. Otherwise some may: not compliant.
  if (uncertainty::MayStop(uncertainty::ReactionCone({v.contacts[0].range, v.contacts[1].range}, bounds()).generators,
                           v_t, bounds().accommodation))
    return v.reason = Reason::kJams, v;
  if (r0.leaves < 0 && r1.leaves < 0 && r0.rotation != r1.rotation && !HoldsFlat(v, s))
    return v.reason = Reason::kRegionsDiffer, v;
  if (v.motion.size() != 1) return v.reason = Reason::kAmbiguousMotion, v;
  if (v.motion[0].jam) return v.reason = Reason::kJams, v;
  for (int i = 0; i < 2; ++i) {
    ContactMode m = v.motion[0].modes[i];
    if (m != ContactMode::kLeave && m != v.contacts[i].region.mode) return v.reason = Reason::kRegionsDiffer, v;
  }
  return v;
}

// Three contacts (beyond the thesis' one or two): all three held stop the object (three
// constraints on three velocities), so it moves only by breaking one, as one of its pairs: compliant
// when no world can jam it with all three and each of its pairs is compliant.
SituationVerdict Evaluator::CompliantTriple(const Configuration& c, SituationVerdict v, const Vec3& v_t,
                                            const Vec3& v_nominal) const {
  for (const ContactVerdict& cv : v.contacts)
    if (!cv.compliant()) return v.reason = Reason::kContactNotCompliant, v;
  std::vector<uncertainty::ForceRange> ranges;
  for (const ContactVerdict& cv : v.contacts) ranges.push_back(cv.range);
  if (uncertainty::MayStop(uncertainty::ReactionCone(ranges, bounds()).generators, v_t, bounds().accommodation))
    return v.reason = Reason::kJams, v;
  const std::vector<int>& k = v.situation.contacts;
  for (const Situation& pair : {Situation{{k[0], k[1]}}, Situation{{k[0], k[2]}}, Situation{{k[1], k[2]}}})
    if (!CompliantConfiguration(c, pair, v_t, v_nominal).compliant()) return v.reason = Reason::kRegionsDiffer, v;
  return v;
}

namespace {
// The pairs of a configuration's situations Distinguishable-Configuration tells apart, and what it
// asks of each situation (whether it reaches the goal, whether it may stop M, its force domain),
// each found once, when first asked.
// A pair is excused when related by inclusion (thesis eq. 4.2), or, on the motion into a contact
// goal (docs/EVALUATION.md "The motion into a contact goal"), when both are harmless. There the
// executor ends the motion once M has stopped with the force in a goal situation's domain
// (execute: Trial::FollowMotion) and success is the goal's edges touched (io/contact_goal.h): the
// one decision taken is "stopped: the goal". A situation is harmless when it reaches the goal or
// cannot stop M (the stop reaction -B v_t outside the outer bound of its reactions under v_t: M
// moves on in it). A situation that can stop M short of the goal must be told apart from every
// other one, even from a goal situation that contains it: inclusion does not excuse that pair
// (the stop would be taken for the goal).
class SituationPairs {
 public:
  SituationPairs(const Evaluator& ev, ConfigurationVerdict* verdict)
      : ev_(ev), verdict_(verdict), sit_(verdict->situations), goal_(sit_.size(), -1), stops_(sit_.size(), -1) {}

  bool Reaches(size_t i) {
    if (goal_[i] < 0) goal_[i] = ev_.ReachesGoal(sit_[i].situation, verdict_->c) ? 1 : 0;
    return goal_[i] == 1;
  }
  bool MayStop(size_t i) {
    const Vec3& v_t = verdict_->v_t;
    if (stops_[i] < 0)
      stops_[i] = uncertainty::MayStop(ev_.ReactionConeOf(verdict_->c, sit_[i].situation, v_t).generators, v_t,
                                       ev_.bounds().accommodation)
                      ? 1
                      : 0;
    return stops_[i] == 1;
  }
  bool Harmless(size_t i) { return Reaches(i) || !MayStop(i); }
  bool WithinGoal(size_t i) const {
    const std::vector<int>& own = verdict_->arc_goal;
    return !own.empty() && std::all_of(sit_[i].situation.contacts.begin(), sit_[i].situation.contacts.end(),
                                       [&](int c) { return std::binary_search(own.begin(), own.end(), c); });
  }
  bool HarmlessPair(size_t i, size_t j) {
    return (verdict_->into_goal && Harmless(i) && Harmless(j)) || (WithinGoal(i) && WithinGoal(j));
  }
  bool StopShort(size_t i, size_t j) {  // one a goal, the other a stop short of it
    return verdict_->into_goal && ((Reaches(i) && !Harmless(j)) || (Reaches(j) && !Harmless(i)));
  }
  bool Related(size_t i, size_t j) {
    if (StopShort(i, j)) return false;
    return Subset(sit_[i].situation, sit_[j].situation) || Subset(sit_[j].situation, sit_[i].situation);
  }
  const uncertainty::ForceDomain& Gfd(size_t i) {
    if (sit_[i].gfd.generators.empty() && !sit_[i].gfd.impossible)
      sit_[i].gfd = ev_.ForceDomainOf(verdict_->c, sit_[i].situation, verdict_->v_t);
    return sit_[i].gfd;
  }

 private:
  const Evaluator& ev_;
  const ConfigurationVerdict* verdict_;
  std::vector<SituationVerdict>& sit_;
  std::vector<int> goal_, stops_;  // per situation: -1 not yet asked, else 0 or 1
};
}  // namespace

// Distinguishable-Configuration(c, C(c)), thesis 4.3.1 eq. 4.2.
bool Evaluator::DistinguishableConfiguration(ConfigurationVerdict* verdict) const {
  verdict->distinguishability_known = true;
  verdict->distinguishable = true;
  auto& sit = verdict->situations;
  if (sit.size() < 2) return true;
  // Which pairs are excused (related by inclusion or harmless on the motion into a contact goal): SituationPairs.
  SituationPairs pairs(*this, verdict);
  // Two situations that share a basic contact (and neither holds the other) both hold its
  // reactions when neither domain is reduced under the command: they meet without a test.
  verdict->goal_pairs_exempted = 0;
  for (size_t i = 0; i < sit.size(); ++i)
    for (size_t j = i + 1; j < sit.size(); ++j)
      if (!pairs.Related(i, j) && pairs.HarmlessPair(i, j)) ++verdict->goal_pairs_exempted;
  for (size_t i = 0; i < sit.size(); ++i)
    for (size_t j = i + 1; j < sit.size(); ++j) {
      if (pairs.Related(i, j) || pairs.HarmlessPair(i, j)) continue;
      bool shares = false;
      for (int k : sit[i].situation.contacts)
        shares = shares || std::count(sit[j].situation.contacts.begin(), sit[j].situation.contacts.end(), k);
      if (!shares || pairs.Gfd(i).under_command || pairs.Gfd(j).under_command) continue;
      for (int k : sit[i].situation.contacts)
        if (std::count(sit[j].situation.contacts.begin(), sit[j].situation.contacts.end(), k)) {
          verdict->distinguishable = false;
          verdict->overlap_a = static_cast<int>(i);
          verdict->overlap_b = static_cast<int>(j);
          // A generator of G'_{k} is in both (each domain's generators include k's).
          verdict->overlap_force = ForceDomainOf(verdict->c, {{k}}, verdict->v_t).generators[0];
          return false;
        }
    }
  for (size_t i = 0; i < sit.size(); ++i)
    for (size_t j = i + 1; j < sit.size(); ++j) {
      if (pairs.Related(i, j) || pairs.HarmlessPair(i, j)) continue;
      Vec3 w;
      if (uncertainty::DomainsMeet(pairs.Gfd(i), pairs.Gfd(j), &w)) {
        verdict->distinguishable = false;
        verdict->overlap_a = static_cast<int>(i);
        verdict->overlap_b = static_cast<int>(j);
        verdict->overlap_force = w;
        verdict->overlap_both_stop = pairs.MayStop(i) && pairs.MayStop(j);
        return false;
      }
    }
  return true;
}

void Evaluator::RequireStopsAtGoal(ConfigurationVerdict* v, const std::vector<int>& allowed,
                                   const std::vector<int>& nominal, const graph::Config& end) const {
  if (v->label != Label::kGuarded) return;
  for (size_t k = 0; k < v->situations.size(); ++k) {
    SituationVerdict& s = v->situations[k];
    if (!s.evaluated) s = CompliantConfiguration(v->c, s.situation, v->v_t, v->v_nominal);
    if (s.compliant()) continue;
    auto all_in = [&](const std::vector<int>& set) {
      return std::all_of(s.situation.contacts.begin(), s.situation.contacts.end(),
                         [&](int c) { return std::find(set.begin(), set.end(), c) != set.end(); });
    };
    // The end's contacts met where the world's end may lie: within their reach of the nominal end.
    // Met farther away (the lip's top corner on l-peg's stem half way down the wall, 4 degrees
    // short of the end's turn), the stop is short of the goal: the next motion starts at the end.
    // The motion into a contact goal has no next motion: a stop on the goal's contacts is the
    // world's goal wherever it lies (execute judges it by the goal edges touched).
    double reach = 0;
    for (int c : s.situation.contacts) reach = std::max(reach, index_.Radius(c));
    const bool near_end = graph::QDistance({v->c.x, v->c.y, v->c.phi}, end, bounds().rho_mm_per_rad) <= reach;
    if (all_in(allowed) && (all_in(nominal) || v->into_goal || near_end)) continue;
    if (v->into_goal &&
        (ReachesGoal(s.situation, v->c) ||
         !uncertainty::MayStop(ReactionConeOf(v->c, s.situation, v->v_t).generators, v->v_t, bounds().accommodation)))
      continue;
    v->stop_outside_goal = static_cast<int>(k);
    v->label = Label::kAmbiguous;
    return;
  }
}

// Configuration-Evaluation(c, v_t), thesis 4.3.1.
ConfigurationVerdict Evaluator::ConfigurationEvaluation(const Configuration& c, const Vec3& v_t,
                                                        const std::vector<int>& nominal, bool full, bool into_goal,
                                                        const std::vector<int>& arc_goal, bool supported,
                                                        const std::vector<int>& departed) const {
  ConfigurationVerdict v;
  v.c = c;
  v.v_t = v_t;
  v.v_nominal = NominalMotion(v_t, c, nominal);
  v.into_goal = into_goal;
  v.arc_goal = arc_goal;
  for (const Situation& s : index_.CompatibleConfiguration(c, nominal)) {
    if (supported && std::none_of(s.contacts.begin(), s.contacts.end(),
                                  [&](int k) { return std::binary_search(nominal.begin(), nominal.end(), k); }))
      continue;  // without its support the motion has ended
    if (std::any_of(s.contacts.begin(), s.contacts.end(),
                    [&](int k) { return std::binary_search(departed.begin(), departed.end(), k); }))
      continue;  // released by an earlier event, and out of reach since
    SituationVerdict sv;
    sv.situation = s;
    v.situations.push_back(sv);
  }
  for (size_t k = 0; k < v.situations.size(); ++k) {
    if (v.first_non_compliant >= 0 && !full) break;
    v.situations[k] = CompliantConfiguration(c, v.situations[k].situation, v_t, v.v_nominal);
    if (full) v.situations[k].gfd = ForceDomainOf(c, v.situations[k].situation, v_t);
    if (!v.situations[k].compliant() && v.first_non_compliant < 0) v.first_non_compliant = static_cast<int>(k);
  }
  if (full || v.first_non_compliant >= 0) DistinguishableConfiguration(&v);
  if (v.first_non_compliant < 0)
    v.label = Label::kCompliant;
  else
    v.label = v.distinguishable ? Label::kGuarded : Label::kAmbiguous;
  if (v.label == Label::kAmbiguous && !full) return v;  // more situations cannot change it
  // Situations of three contacts could make a COMPLIANT set non-compliant or a distinguishable one
  // not (docs/EVALUATION.md): add them, and decide again.
  // (Every compatible pair makes triples, also those a supported motion leaves out: a triple with
  // its support can hold the pair without it.)
  std::vector<Situation> pairs;
  for (const Situation& s : index_.CompatibleConfiguration(c, nominal))
    if (s.contacts.size() == 2) pairs.push_back(s);
  if (pairs.size() < 3) return v;  // a triple needs its three pairs
  std::vector<Situation> triples = index_.CompatibleTriples(c, pairs);
  if (triples.empty()) return v;
  for (const Situation& t : triples) {
    if (supported && std::none_of(t.contacts.begin(), t.contacts.end(),
                                  [&](int k) { return std::binary_search(nominal.begin(), nominal.end(), k); }))
      continue;
    if (std::any_of(t.contacts.begin(), t.contacts.end(),
                    [&](int k) { return std::binary_search(departed.begin(), departed.end(), k); }))
      continue;
    SituationVerdict sv = CompliantConfiguration(c, t, v_t, v.v_nominal);
    if (full) sv.gfd = ForceDomainOf(c, t, v_t);
    if (!sv.compliant() && v.first_non_compliant < 0) v.first_non_compliant = static_cast<int>(v.situations.size());
    v.situations.push_back(sv);
  }
  for (SituationVerdict& s : v.situations)
    if (!s.evaluated && (full || v.first_non_compliant < 0))
      s = CompliantConfiguration(c, s.situation, v_t, v.v_nominal);
  if (full || v.first_non_compliant >= 0) DistinguishableConfiguration(&v);
  if (v.first_non_compliant < 0)
    v.label = Label::kCompliant;
  else
    v.label = v.distinguishable ? Label::kGuarded : Label::kAmbiguous;
  return v;
}

Vec3 ArcTangent(const cspace::Model& model, const graph::CellArc& arc, double s, double rho) {
  const double h = kTangentStepS;
  double s0 = std::max(0.0, s - h), s1 = std::min(1.0, s + h);
  graph::Config a = graph::AtArc(model, arc, s0), b = graph::AtArc(model, arc, s1);
  Vec3 d = {b.x - a.x, b.y - a.y, rho * (b.phi - a.phi)};
  double n = std::sqrt(Dot3(d, d));
  if (!(n > 0)) return {0, 0, 0};
  return {d[0] / n, d[1] / n, d[2] / n};
}

// Arc-Evaluation's command v_t at configuration c of an arc whose unit tangent there is t: t at the
// nominal speed (nominal: the arc's contacts, index ids).
Vec3 Evaluator::CommandAlong(const Vec3& t, const Configuration& c, const std::vector<int>& nominal) const {
  Vec3 v_t = {t[0] * bounds().nominal_speed_mm_s, t[1] * bounds().nominal_speed_mm_s,
              t[2] * bounds().nominal_speed_mm_s};
  // On a contact-space arc the command also presses into the nominal contacts with f_d
  // (the accommodation component, thesis eq. 4.7).
  AddPress(c, nominal, -1, &v_t);
  return v_t;
}

void Evaluator::AddPress(const Configuration& c, const std::vector<int>& nominal, double sign, Vec3* v) const {
  for (int k : nominal) {
    DamperContact dc = DamperContactAt(k, c, 0);
    double n = std::sqrt(Dot3(dc.N, dc.N));
    for (int i = 0; i < 3; ++i) (*v)[i] += sign * (bounds().accommodation[i] * bounds().desired_force_n * dc.N[i] / n);
  }
}

Vec3 Evaluator::NominalMotion(const Vec3& v_t, const Configuration& c, const std::vector<int>& nominal) const {
  Vec3 v = v_t;
  AddPress(c, nominal, 1, &v);
  return v;
}

namespace {
// Arc-Evaluation's march along the arc from s (prev: the configuration there) to the next configuration, at most
// `step` from prev in q: the step in s (ds) halves until it is (or is down to kMinArcStepS), and grows by a quarter
// after each configuration.
void StepAlongArc(const cspace::Model& model, const graph::CellArc& arc, double rho, double step, double* s, double* ds,
                  graph::Config* prev) {
  double next = std::min(1.0, *s + *ds);
  graph::Config c = graph::AtArc(model, arc, next);
  while (graph::QDistance(*prev, c, rho) > step && next - *s > kMinArcStepS) {
    *ds *= 0.5;
    next = std::min(1.0, *s + *ds);
    c = graph::AtArc(model, arc, next);
  }
  *s = next;
  *prev = c;
  *ds *= 1.25;
}
}  // namespace

// Arc-Evaluation(A), thesis 4.3.1.
ArcVerdict Evaluator::ArcEvaluation(const graph::CellArc& arc, const std::vector<int>& nominal_model, bool explain,
                                    bool into_goal, bool until_support_lost,
                                    const std::vector<int>& departed_model) const {
  const cspace::Model& model = index_.model();
  const double rho = bounds().rho_mm_per_rad;
  const double step = ArcSpacing(bounds());
  const std::vector<int> nominal = IndexContacts(nominal_model);
  // The arc's own goal: the contacts holding at its end, and its own (a guarded stop elsewhere has
  // no recovery plan).
  std::vector<int> allowed_model = locator_.At(graph::AtArc(model, arc, 1));
  allowed_model.insert(allowed_model.end(), nominal_model.begin(), nominal_model.end());
  const std::vector<int> allowed = IndexContacts(allowed_model);
  const std::vector<int> departed = IndexContacts(departed_model);
  ArcVerdict out;
  // A first guess of the step in s from a coarse length; the march below keeps every step <= `step`.
  const double length = graph::PolylineLength(model, arc, rho, 4);
  double s = 0, ds = length > step ? step / length : 1;
  graph::Config prev = graph::AtArc(model, arc, 0);
  bool guarded = false;
  // Past the end (until_support_lost): along the final tangent, up to the nominal contacts' reach.
  double beyond = 0, reach = 0;
  const Vec3 final_tangent = until_support_lost ? ArcTangent(model, arc, 1, rho) : Vec3{0, 0, 0};
  for (int k : nominal) reach = std::max(reach, index_.Radius(k));
  const graph::Config end = graph::AtArc(model, arc, 1);
  while (true) {
    // A configuration compatible with no contact is COMPLIANT whatever v_t: skip the tangent.
    const bool near = !index_.CompatibleContacts({prev.x, prev.y, prev.phi}).empty();
    Vec3 t = !near ? Vec3{0, 0, 0} : beyond > 0 ? final_tangent : ArcTangent(model, arc, s, rho);
    if (!near) ++out.configurations, out.work += 1;
    if (Dot3(t, t) > 0) {
      Configuration c = {prev.x, prev.y, prev.phi};
      const Vec3 v_t = CommandAlong(t, c, nominal);
      ++out.configurations;
      ConfigurationVerdict cv =
          ConfigurationEvaluation(c, v_t, nominal, false, into_goal, allowed, until_support_lost, departed);
      RequireStopsAtGoal(&cv, allowed, nominal, end);
      out.work += std::max<double>(1, cv.situations.size());
      if (cv.label == Label::kAmbiguous || (cv.label == Label::kGuarded && !guarded)) {
        out.deciding = out.configurations - 1;
        out.deciding_s = s;
        if (explain) {
          out.decided =
              ConfigurationEvaluation(c, v_t, nominal, true, into_goal, allowed, until_support_lost, departed);
          RequireStopsAtGoal(&out.decided, allowed, nominal, end);
        } else {
          out.decided = cv;
        }
        out.label = cv.label;
        if (cv.label == Label::kAmbiguous) return out;
        guarded = true;
      }
    }
    if (s >= 1) {
      if (!until_support_lost || beyond >= reach || !(Dot3(final_tangent, final_tangent) > 0)) break;
      beyond = std::min(reach, beyond + step);
      prev = {end.x + beyond * final_tangent[0], end.y + beyond * final_tangent[1],
              end.phi + beyond * final_tangent[2] / rho};
      continue;
    }
    StepAlongArc(model, arc, rho, step, &s, &ds, &prev);
  }
  if (out.label == Label::kGuarded && !until_support_lost) {
    out.unfelt_end_contact = UnfeltEndContact(arc, nominal_model);
    if (out.unfelt_end_contact >= 0) out.label = Label::kAmbiguous;
  }
  return out;
}

// The guarded stop at an arc's end is felt only where the motion runs into the contacts that begin
// there: each contact holding at the end and not kept along the arc must be met head on by the
// final tangent (its generalized normal against the tangent). A contact the tangent leaves or
// runs along carries no force when the world's end lies beyond the nominal one.
int Evaluator::UnfeltEndContact(const graph::CellArc& arc, const std::vector<int>& nominal_model) const {
  const cspace::Model& model = index_.model();
  const double rho = bounds().rho_mm_per_rad;
  const Vec3 t = ArcTangent(model, arc, 1, rho);
  const double norm_t = std::sqrt(Dot3(t, t));
  if (!(norm_t > 0)) return -1;
  const graph::Config end = graph::AtArc(model, arc, 1);
  const Configuration c{end.x, end.y, end.phi};
  for (int k : locator_.At(end)) {
    if (std::find(nominal_model.begin(), nominal_model.end(), k) != nominal_model.end()) continue;
    const int index = k < int(of_model_contact_.size()) ? of_model_contact_[k] : -1;
    if (index < 0) continue;
    const DamperContact dc = DamperContactAt(index, c, 0);
    const double norm_n = std::sqrt(Dot3(dc.N, dc.N));
    if (!(norm_n > 0)) continue;
    if (Dot3(dc.N, t) / (norm_n * norm_t) > -kArrivalCos) return index;
  }
  return -1;
}

ArcVerdict Evaluator::ArcEvaluation(const graph::SubGraphIndex& g, int a, bool reverse, bool explain) const {
  const graph::ArcInfo info = g.arc(a);
  const fmp::v1::CSpace& cs = g.cspace_index().cspace();
  std::vector<int> nominal;
  if (g.space() == graph::Space::kContact) {
    if (info.kind == fmp::v1::Arc::KIND_ALONG_CEDGE) {
      nominal = {cs.cedges(info.cell).contact_a(), cs.cedges(info.cell).contact_b()};
    } else if (info.kind == fmp::v1::Arc::KIND_FLAT) {
      // A flat Cc-arc's nominal situation: both flush contacts (at a parallel orientation, thesis eq. 4.8).
      const auto& flat = g.proto().arcs(info.written).flat_contacts();
      nominal.assign(flat.begin(), flat.end());
    } else {
      nominal = {cs.items(info.cell).contact()};
    }
  }
  return ArcEvaluation(g.ArcOf(a, reverse), nominal, explain);
}

ArcVerdict Evaluator::ArcEvaluation(const fmp::v1::PlanArc& pa, bool explain) const {
  return ArcEvaluation(CellArcOf(pa), ArcContacts(pa), explain, EndsAtContactGoal(pa), pa.until_support_lost(),
                       {pa.departed_contacts().begin(), pa.departed_contacts().end()});
}

}  // namespace fmp::planning

// ---- Reports.

namespace fmp::planning {

std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

}  // namespace fmp::planning

namespace fmp::planning {

namespace {

std::string F(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no inf or nan
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::fabs(v) < kPrintedZero ? 0.0 : v);
  return buf;
}
std::string V3(const Vec3& v) { return "(" + F(v[0]) + ", " + F(v[1]) + ", " + F(v[2]) + ")"; }
std::string J3(const Vec3& v) { return "[" + F(v[0]) + ", " + F(v[1]) + ", " + F(v[2]) + "]"; }
std::string Deg(double rad) { return F(rad * 180 / M_PI); }
std::string ConfigText(const Configuration& c) { return "(" + F(c.x) + ", " + F(c.y) + ", " + Deg(c.phi) + " deg)"; }
std::string ConfigJson(const Configuration& c) {
  return "{\"x\": " + F(c.x) + ", \"y\": " + F(c.y) + ", \"phi_deg\": " + F(c.phi * 180 / M_PI) + "}";
}
std::string MotionText(const std::vector<DamperSolution>& m) {
  if (m.empty()) return "no consistent motion";
  std::string s;
  for (const DamperSolution& d : m) s += (s.empty() ? "" : " | ") + d.Describe() + ", v_o = " + V3(d.velocity);
  return s;
}
std::string MotionJson(const std::vector<DamperSolution>& m) {
  std::string s = "[";
  for (size_t k = 0; k < m.size(); ++k) {
    const DamperSolution& d = m[k];
    s += std::string(k ? ", " : "") + "{\"motion\": " + JsonQuote(d.Describe()) + ", \"velocity\": " + J3(d.velocity) +
         ", \"reactions\": [";
    for (size_t r = 0; r < d.reactions.size(); ++r) s += std::string(r ? ", " : "") + J3(d.reactions[r]);
    s += "]}";
  }
  return s + "]";
}

}  // namespace

std::string SituationLabel(const Evaluator& ev, const Situation& s) {
  if (s.contacts.size() == 1) return ev.index().contacts()[s.contacts[0]].label;
  std::string out = "{";
  for (size_t k = 0; k < s.contacts.size(); ++k) out += (k ? ", " : "") + ev.index().contacts()[s.contacts[k]].label;
  return out + "}";
}

std::string VerdictText(const Evaluator& ev, const ConfigurationVerdict& v) {
  std::string out = "configuration " + ConfigText(v.c) + " velocity " + V3(v.v_t) + " (q: mm/s, mm/s, rho rad/s)\n";
  out += "compatible situations: " + std::to_string(v.situations.size()) + "\n";
  for (size_t k = 0; k < v.situations.size(); ++k) {
    const SituationVerdict& s = v.situations[k];
    out += "  [" + std::to_string(k) + "] " + SituationLabel(ev, s.situation) + ": ";
    if (!s.evaluated) {
      out += "not evaluated\n";
      continue;
    }
    out += s.compliant() ? "compliant" : "NOT compliant: " + ReasonText(s.reason);
    out += "\n";
    for (const ContactVerdict& c : s.contacts) {
      out += "      " + ev.index().contacts()[c.contact].label + ": " + c.region.Describe();
      if (!c.compliant()) out += "; " + ReasonText(c.reason);
      out += "; c_A " + ConfigText(c.c_A) + " at " + F(c.d1) + " mm\n";
    }
    out += "      motion at c_A: " + MotionText(s.motion) + "\n";
    if (s.gfd.impossible)
      out += "      force domain: none (no world loads this situation under the command)\n";
    else if (!s.gfd.generators.empty())
      out += "      force domain: cone of " + std::to_string(s.gfd.generators.size()) + " generators" +
             (s.gfd.under_command ? ", reduced under the command" : "") + "\n";
  }
  if (v.distinguishability_known) {
    if (v.distinguishable)
      out += "distinguishable: yes\n";
    else
      out += "distinguishable: no, the force domains of [" + std::to_string(v.overlap_a) + "] and [" +
             std::to_string(v.overlap_b) + "] overlap at F = " + V3(v.overlap_force) +
             (v.overlap_both_stop ? " (both may stop the object: -B v_t is a reaction of each)" : "") + "\n";
  }
  if (v.stop_outside_goal >= 0)
    out += "the guarded motion may stop at [" + std::to_string(v.stop_outside_goal) +
           "], which is not the arc's goal (no recovery plan): counted AMBIGUOUS\n";
  if (v.into_goal && v.distinguishability_known)
    out += "the motion into the contact goal: " + std::to_string(v.goal_pairs_exempted) +
           " pairs excused (each situation reaches the goal or cannot stop the object)\n";
  out += "verdict: " + LabelName(v.label) + "\n";
  return out;
}

std::string VerdictJson(const Evaluator& ev, const ConfigurationVerdict& v) {
  std::string out = "{\"configuration\": " + ConfigJson(v.c) + ", \"velocity_q\": " + J3(v.v_t) + ", \"situations\": [";
  for (size_t k = 0; k < v.situations.size(); ++k) {
    const SituationVerdict& s = v.situations[k];
    out += std::string(k ? ", " : "") + "{\"contacts\": [";
    for (size_t c = 0; c < s.situation.contacts.size(); ++c)
      out += std::string(c ? ", " : "") + JsonQuote(ev.index().contacts()[s.situation.contacts[c]].label);
    out += "], \"evaluated\": " + std::string(s.evaluated ? "true" : "false") +
           ", \"compliant\": " + (s.compliant() ? "true" : "false") +
           ", \"reason\": " + JsonQuote(ReasonText(s.reason)) + ", \"c_A\": " + ConfigJson(s.c_A) +
           ", \"per_contact\": [";
    for (size_t c = 0; c < s.contacts.size(); ++c) {
      const ContactVerdict& cv = s.contacts[c];
      out += std::string(c ? ", " : "") + "{\"contact\": " + JsonQuote(ev.index().contacts()[cv.contact].label) +
             ", \"region\": " + JsonQuote(cv.region.Describe()) +
             ", \"in_pi_t\": " + (cv.region.in_pi_t() ? "true" : "false") +
             ", \"in_pi_f\": " + (cv.region.in_pi_f() ? "true" : "false") +
             ", \"in_pi_r0\": " + (cv.region.in_pi_r0() ? "true" : "false") +
             ", \"compliant\": " + (cv.compliant() ? "true" : "false") +
             ", \"reason\": " + JsonQuote(ReasonText(cv.reason)) + ", \"c_A\": " + ConfigJson(cv.c_A) +
             ", \"distance_mm\": " + F(cv.d1) + ", \"v_N\": " + J3(cv.v_N) +
             ", \"normal_deg\": " + F(cv.range.theta0 * 180 / M_PI) +
             ", \"normal_spread_deg\": " + F(cv.range.dtheta * 180 / M_PI) + "}";
    }
    out += "], \"motion\": " + MotionJson(s.motion) + ", \"force_domain\": [";
    for (size_t g = 0; g < s.gfd.generators.size(); ++g) out += std::string(g ? ", " : "") + J3(s.gfd.generators[g]);
    out += "]}";
  }
  out += "]";
  if (v.distinguishability_known) {
    out += ", \"distinguishable\": " + std::string(v.distinguishable ? "true" : "false");
    if (!v.distinguishable)
      out += ", \"overlap\": [" + std::to_string(v.overlap_a) + ", " + std::to_string(v.overlap_b) +
             "], \"overlap_force\": " + J3(v.overlap_force);
  }
  return out + ", \"verdict\": " + JsonQuote(LabelName(v.label)) + "}";
}

std::string ArcVerdictText(const Evaluator& ev, int arc, const fmp::v1::PlanArc& pa, const ArcVerdict& v) {
  std::string out = "arc " + std::to_string(arc) + " " +
                    (pa.space() == fmp::v1::PlanArc::SPACE_CONTACT ? "contact" : "free") + " " + LabelName(v.label) +
                    " configurations " + std::to_string(v.configurations);
  if (v.deciding >= 0) {
    out += " decided at s=" + F(v.deciding_s) + " " + ConfigText(v.decided.c);
    if (v.decided.first_non_compliant >= 0) {
      const SituationVerdict& s = v.decided.situations[v.decided.first_non_compliant];
      out += " by " + SituationLabel(ev, s.situation) + ": " + ReasonText(s.reason);
    }
    if (!v.decided.distinguishable)
      out += "; force domains of " + SituationLabel(ev, v.decided.situations[v.decided.overlap_a].situation) + " and " +
             SituationLabel(ev, v.decided.situations[v.decided.overlap_b].situation) + " overlap" +
             (v.decided.overlap_both_stop ? " (both may stop the object: -B v_t is a reaction of each)" : "");
    else if (v.decided.stop_outside_goal >= 0)
      out += "; guarded, but it may stop at " +
             SituationLabel(ev, v.decided.situations[v.decided.stop_outside_goal].situation) +
             ", which is not the arc's goal (no recovery plan)";
  }
  if (v.unfelt_end_contact >= 0)
    out += "; guarded, but its end is not felt: the final tangent does not run into " +
           ev.index().contacts()[v.unfelt_end_contact].label +
           " (where the world's end lies beyond the nominal one, M passes it unloaded)";
  return out + "\n";
}

std::string ArcVerdictJson(const Evaluator& ev, int arc, const fmp::v1::PlanArc& pa, const ArcVerdict& v) {
  std::string out = "{\"arc\": " + std::to_string(arc) +
                    ", \"space\": " + JsonQuote(pa.space() == fmp::v1::PlanArc::SPACE_CONTACT ? "contact" : "free") +
                    ", \"label\": " + JsonQuote(LabelName(v.label)) +
                    ", \"configurations\": " + std::to_string(v.configurations);
  if (v.deciding >= 0) out += ", \"deciding_s\": " + F(v.deciding_s) + ", \"decided\": " + VerdictJson(ev, v.decided);
  return out + "}";
}

}  // namespace fmp::planning

// ---- One command, checked against its task.

namespace fmp::planning {

std::string DegreesText(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", rad * 180 / M_PI);
  return buf;
}

Command MakeCommand(const io::TaskModel& task, const Configuration& c, const Vec3& velocity_rad_s,
                    const std::string& path, const std::string& what) {
  const double phi = c.phi;
  auto outside = [&](const std::string& range) {
    throw Error(ExitCode::kDataError, path, what + " lies outside the workspace (" + range + ")");
  };
  if (c.x < task.x_min || c.x > task.x_max) outside("x range [" + Num(task.x_min) + ", " + Num(task.x_max) + "] mm");
  if (c.y < task.y_min || c.y > task.y_max) outside("y range [" + Num(task.y_min) + ", " + Num(task.y_max) + "] mm");
  if (!task.full_circle && (phi < task.phi_min - kPhiRangeSlackRad || phi > task.phi_max + kPhiRangeSlackRad))
    outside("phi range [" + DegreesText(task.phi_min) + ", " + DegreesText(task.phi_max) + "] deg");
  io::PlacementCheck p = io::CheckPlacementExact(task, {c.x, c.y, phi});
  if (p.state == io::PlacementCheck::State::kPenetrating)
    throw Error(ExitCode::kDataError, path, what + " penetrates " + task.statics[p.object].name);
  const Vec3& v = velocity_rad_s;
  return {c, {v[0], v[1], task.rho_mm_per_rad * v[2]}};
}

uncertainty::Bounds BoundsWithScale(const io::TaskModel& task, double scale) {
  io::CheckUncertaintyScale(task, scale, "--uncertainty-scale");
  return uncertainty::Bounds::FromTask(io::ScaleUncertainty(task, scale));
}

uncertainty::Bounds CommandBounds(const io::TaskModel& task, double scale, bool orientation_held,
                                  const fmp::v1::Localization* l) {
  uncertainty::Bounds b = BoundsWithScale(task, scale);
  if (l)
    b = b.Localized({l->static_point().x(), l->static_point().y()},
                    {l->manipulated_point().x(), l->manipulated_point().y()}, l->residual_mm());
  return orientation_held ? b.OrientationHeld() : b;
}

CommandEvaluation::CommandEvaluation(const fmp::v1::CSpace& cspace, const std::string& path, const Configuration& c,
                                     const Vec3& velocity_rad_s, const std::string& what, double scale, bool into_goal,
                                     bool orientation_held, const fmp::v1::Localization* localized)
    : task(io::ValidateTask(cspace.task(), path, /*warn=*/false)),
      command(MakeCommand(task, c, velocity_rad_s, path, what)),
      model(task),
      ev(model, CommandBounds(task, scale, orientation_held, localized)),
      verdict(ev.ConfigurationEvaluation(command.c, command.v_t, {}, /*full=*/true, into_goal)) {}

}  // namespace fmp::planning

// ---- For simulation checks.

namespace fmp::planning {
double ArcSpacing(const uncertainty::Bounds& b) { return std::max(b.eps_pr_mm, uncertainty::kMinArcStepMm); }

void EvaluationBudget::Charge(const Evaluator& ev, const graph::CellArc& arc, const std::string& path,
                              const std::string& what) {
  const double spacing = ArcSpacing(ev.bounds());
  const double length = graph::ArcLength(ev.index().model(), arc, ev.bounds().rho_mm_per_rad);
  const double configurations = std::ceil(length / spacing) + 1;
  if (max_ > 0 && !(used_ + configurations <= max_)) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "Arc-Evaluation of %s (%.3g mm in q, a configuration every %.3g mm) would take the "
                  "configurations evaluated (each once per contact situation compatible with it) to %.3g, more "
                  "than --max-configurations %.3g; raise it, or lower rho_mm_per_rad",
                  what.c_str(), length, spacing, used_ + configurations, max_);
    throw Error(ExitCode::kDataError, path, buf);
  }
  used_ += configurations;
  last_ = configurations;
}
}  // namespace fmp::planning

namespace fmp::planning {

std::string CheckObservedMotion(const Evaluator& ev, const ConfigurationVerdict& v, int situation,
                                const Configuration& c_real, const Vec3& v_observed) {
  const SituationVerdict& s = v.situations.at(situation);
  if (!s.evaluated || !s.compliant()) return "";  // nothing was promised
  const double tol = kObservedMotionRelative * (1 + std::sqrt(Dot3(v.v_t, v.v_t)));
  // A pair held flat (HoldsFlat: the contacts' rotation senses differ) predicts that both stay:
  // each contact's own sense of rotation is not a prediction then.
  const bool flat = s.contacts.size() == 2 && s.contacts[0].region.rotation != s.contacts[1].region.rotation;
  for (const ContactVerdict& c : s.contacts) {
    if (c.region.leaves > 0) continue;
    DamperContact dc = ev.DamperContactAt(c.contact, c_real, 0);
    const std::string name = ev.index().contacts()[c.contact].label;
    double slip = Dot3(dc.T, v_observed);
    if (c.region.mode == ContactMode::kSlidePositive && !(slip > -tol))
      return name + ": predicted slide+, observed slip " + F(slip);
    if (c.region.mode == ContactMode::kSlideNegative && !(slip < tol))
      return name + ": predicted slide-, observed slip " + F(slip);
    if (!flat && c.region.rotation != 0 && c.region.rotation * v_observed[2] < -tol)
      return name + ": predicted rotation " + std::string(c.region.rotation > 0 ? "+" : "-") + ", observed " +
             F(v_observed[2]);
  }
  // Condition 2 as the evaluation reads it (Evaluator::ErrorRate): the distance to the nominal
  // trajectory, the observed motion against the command's own along it.
  Vec3 e = Q(v.c, c_real, ev.bounds().rho_mm_per_rad);
  const double rate = Evaluator::ErrorRate(e, v_observed, v.v_nominal);
  if (Dot3(e, e) > 0 && rate > tol) return "the observed motion does not reduce the error (rate " + F(rate) + ")";
  return "";
}

}  // namespace fmp::planning
