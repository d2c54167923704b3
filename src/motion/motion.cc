#include "motion/motion.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "common/error.h"
#include "cspace/cedge.h"
#include "io/task_ranges.h"
#include "io/validate.h"
#include "motion/tolerances.h"
#include "planning/plan_path.h"
#include "planning/references.h"
#include "uncertainty/force_domain.h"
#include "uncertainty/friction_cone.h"

namespace fmp::motion {

// What cmd-gen writes is what the commands' readers accept (io/validate_commands.cc).
static_assert(kFeltEpsFFactor * io::kMaxForceN <= io::kMaxTerminationForceN &&
                  kFeltDesiredFraction * io::kMaxForceN <= io::kMaxTerminationForceN,
              "TCF's force of a task in range exceeds what the commands' validator accepts");

namespace {

using fmp::v1::Motion;
using fmp::v1::PlanArc;

std::string PolygonName(const fmp::v1::Task& task, int object) {
  if (object < 0 || object >= task.static_objects_size()) return "static[" + std::to_string(object) + "]";
  const std::string& n = task.static_objects(object).name();
  return n.empty() ? "static[" + std::to_string(object) + "]" : n;
}

std::string ContactName(const fmp::v1::Task& task, const fmp::v1::Contact& c) {
  const std::string m = task.manipulated_object().name().empty() ? "manipulated" : task.manipulated_object().name();
  if (c.type() == fmp::v1::Contact::TYPE_A)
    return "vertex " + std::to_string(c.static_vertex()) + " of `" + PolygonName(task, c.static_object()) +
           "` on edge " + std::to_string(c.manipulated_edge()) + " of `" + m + "`";
  if (c.type() == fmp::v1::Contact::TYPE_B)
    return "vertex " + std::to_string(c.manipulated_vertex()) + " of `" + m + "` on edge " +
           std::to_string(c.static_edge()) + " of `" + PolygonName(task, c.static_object()) + "`";
  return "workspace bound " + fmp::v1::Contact::Bound_Name(c.bound());
}

bool IsForceContact(const cspace::Model& model, int c) {
  return model.contacts()[c].proto.type() != fmp::v1::Contact::TYPE_BOUND;
}

fmp::v1::WatchedContact Watched(const cspace::Model& model, const fmp::v1::Task& task, int c) {
  fmp::v1::WatchedContact w;
  w.set_contact(c);
  w.set_name(ContactName(task, model.contacts()[c].proto));
  return w;
}

// The contacts an arc keeps (planning::ArcContacts: an item's, a C-edge's two, a flat arc's two),
// those with a force.
std::vector<int> KeptContacts(const cspace::Model& model, const PlanArc& arc) {
  std::vector<int> kept = planning::ArcContacts(arc);
  kept.erase(std::remove_if(kept.begin(), kept.end(), [&](int c) { return !IsForceContact(model, c); }), kept.end());
  return kept;
}

graph::Config ConfigOf(const fmp::v1::Configuration& c) { return {c.x(), c.y(), c.phi_rad()}; }

double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Whether a cone edge of a kept contact dips below the tangent plane at c (e . N <= 0 in q).
bool ConeEdgeDips(const cspace::Model& model, const std::vector<int>& kept, const graph::Config& c, double mu,
                  double rho) {
  for (int k : kept) {
    auto frame = uncertainty::FrameOf(model.contacts()[k], {c.x, c.y}, c.phi, rho);
    for (const Vec3& e : uncertainty::FrictionConeEdges(frame, mu))
      if (Dot(e, frame.N) <= 0) return true;
  }
  return false;
}

using planning::ContactsAt;

// Adds to `contacts` every force contact holding at c on the face of one of them (planning::OnFaceOf).
void AddSameFaceContacts(const cspace::Model& model, const graph::Config& c, double rho, std::vector<int>* contacts) {
  const std::vector<int> given = *contacts;
  for (int k : ContactsAt(model, c))
    if (IsForceContact(model, k) && std::find(given.begin(), given.end(), k) == given.end() &&
        planning::OnFaceOf(model, k, given, c, rho))
      contacts->push_back(k);
}

Motion MotionOf(const fmp::v1::Plan& plan, const io::TaskModel& task, const cspace::Model& model, int a) {
  const PlanArc& arc = plan.arcs(a);
  const double scale = plan.uncertainty_scale() > 0 ? plan.uncertainty_scale() : 1;
  Motion m;
  m.set_plan_arc(a);
  m.set_type(arc.label() == fmp::v1::ARC_LABEL_COMPLIANT ? Motion::TYPE_COMPLIANT : Motion::TYPE_GUARDED);
  m.set_guaranteed(arc.label() == fmp::v1::ARC_LABEL_COMPLIANT || arc.label() == fmp::v1::ARC_LABEL_GUARDED);
  m.set_label(arc.label());
  m.set_space(arc.space());
  m.set_kind(arc.kind());
  *m.mutable_cedges() = arc.cedges();
  *m.mutable_from_at() = arc.from_at();
  *m.mutable_to_at() = arc.to_at();
  *m.mutable_from() = arc.from();
  *m.mutable_to() = arc.to();
  const auto& control = task.proto.control();
  m.set_speed_mm_s(control.nominal_speed_mm_s() > 0 ? control.nominal_speed_mm_s() : 5);
  m.set_into_contact_goal(task.goal_in_contact && a + 1 == plan.arcs_size());
  m.set_orientation_held(arc.orientation_held());
  m.set_until_support_lost(arc.until_support_lost());
  m.set_desired_force_n(control.desired_force_n() > 0 ? control.desired_force_n() : 5);
  const std::vector<int> kept = KeptContacts(model, arc);
  for (int c : kept) *m.add_kept_contacts() = Watched(model, task.proto, c);
  const double mu = task.friction.mu_min;
  m.set_accommodation(!kept.empty() && !ConeEdgeDips(model, kept, ConfigOf(arc.from()), mu, plan.rho_mm_per_rad()) &&
                      !ConeEdgeDips(model, kept, ConfigOf(arc.to()), mu, plan.rho_mm_per_rad()));
  std::set<int> watched;
  for (const auto& e : arc.cedges())
    for (int c : {e.contact_a(), e.contact_b()})
      if (IsForceContact(model, c)) watched.insert(c);
  for (int c : watched) *m.add_watched_contacts() = Watched(model, task.proto, c);
  for (int c : ContactsAt(model, ConfigOf(arc.from()))) *m.add_start_contacts() = Watched(model, task.proto, c);
  // The goal's contact situation: the contacts the next arc keeps; at the plan's end, those that
  // hold at a goal in contact. (Not every contact touching the arc's end: at a critical
  // orientation more faces meet than the path goes on with.)
  std::vector<int> goal = a + 1 < plan.arcs_size() ? KeptContacts(model, plan.arcs(a + 1))
                          : task.goal_in_contact   ? ContactsAt(model, ConfigOf(arc.to()))
                                                   : std::vector<int>{};
  // A guarded move into contact followed by a free arc (a patch that touches a face and leaves it
  // at once): its goal is the contacts holding at its end, so that TCF ends it there (and
  // Estimate-parameters learns from the touch) before the free arc leaves.
  if (goal.empty() && arc.label() == fmp::v1::ARC_LABEL_GUARDED && a + 1 < plan.arcs_size())
    for (int c : ContactsAt(model, ConfigOf(arc.to())))
      if (IsForceContact(model, c)) goal.push_back(c);
  auto* tcc = m.mutable_tcc();
  *tcc->mutable_goal() = arc.to();
  tcc->set_radius_mm(std::max(kMinTccRadiusMm, task.eps_pr_mm * scale));
  tcc->set_half_height_rad(std::max(kMinTccHalfHeightRad, task.eps_phir_rad * scale));
  for (int c : goal) *tcc->add_goal_contacts() = Watched(model, task.proto, c);
  auto* tcf = m.mutable_tcf();
  tcf->set_eps_f_n(task.eps_f_n * scale);
  tcf->set_identify_radius_mm(task.eps_pr_mm + task.eps_s_mm + task.eps_m_mm);
  tcf->set_min_force_n(std::max(kFeltEpsFFactor * task.eps_f_n * scale, kFeltDesiredFraction * m.desired_force_n()));
  // TCF ends the motion when the goal has a contact the arc does not keep (thesis 4.5.1), but for
  // one on the line of a kept contact (a flush section of a face going on into the next: its force
  // is the kept contacts' own, nothing to feel; the motion ends where its arc does, TCC).
  const graph::Config end = ConfigOf(arc.to());
  bool more = std::any_of(goal.begin(), goal.end(), [&](int c) {
    return std::find(kept.begin(), kept.end(), c) == kept.end() &&
           !planning::OnFaceOf(model, c, kept, end, plan.rho_mm_per_rad());
  });
  // The goal's contact situation: the kept contacts and the new ones (a C-edge between two items).
  if (more) {
    // With the face's other contact: where the goal holds one contact of an edge flush on an edge
    // at the arc's end, whichever end of that edge touches first is an arrival Arc-Evaluation
    // allowed (its goal is every contact holding at the end); their forces differ only in torque.
    AddSameFaceContacts(model, ConfigOf(arc.to()), plan.rho_mm_per_rad(), &goal);
    std::set<int> situation(kept.begin(), kept.end());
    situation.insert(goal.begin(), goal.end());
    for (int c : situation) *tcf->add_expected_contacts() = Watched(model, task.proto, c);
  }
  return m;
}

// The distance of f to the cone of the generators (ConeDistance).
double ConeResidual(const std::vector<Vec3>& g, const Vec3& f) { return ConeDistance(g, f); }

std::vector<int> Contacts(const google::protobuf::RepeatedPtrField<fmp::v1::WatchedContact>& w) {
  std::vector<int> out;
  for (const auto& c : w) out.push_back(c.contact());
  return out;
}

bool TccHolds(const fmp::v1::Tcc& tcc, const graph::Config& c) {
  return std::hypot(c.x - tcc.goal().x(), c.y - tcc.goal().y()) <= tcc.radius_mm() &&
         std::abs(c.phi - tcc.goal().phi_rad()) <= tcc.half_height_rad();
}

}  // namespace

fmp::v1::Commands GenerateCommands(const fmp::v1::Plan& plan, const std::string& path) {
  if (plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE)
    throw Error(ExitCode::kDataError, path, "the plan is NON_FEASIBLE: it has no arcs to command");
  io::TaskModel task = io::ValidateTask(plan.task(), path, /*warn=*/false);
  io::CheckRecordedUncertaintyScale(task, plan.uncertainty_scale() > 0 ? plan.uncertainty_scale() : 1, path,
                                    "uncertainty_scale");
  cspace::Model model(task);
  planning::CheckPlanReferences(plan, path, model);
  fmp::v1::Commands out;
  *out.mutable_task() = plan.task();
  out.set_flag(plan.flag());
  out.set_rho_mm_per_rad(plan.rho_mm_per_rad());
  const auto& d = task.proto.control().damping();
  for (int i = 0; i < 3; ++i) out.add_damping(d.size() == 3 ? d[i] : 1.0);
  out.set_control_period_s(task.proto.control().control_period_s() > 0 ? task.proto.control().control_period_s()
                                                                       : 0.032);
  out.set_mu(task.friction.mu_min);
  out.set_uncertainty_scale(plan.uncertainty_scale() > 0 ? plan.uncertainty_scale() : 1);
  for (int a = 0; a < plan.arcs_size(); ++a) *out.add_motions() = MotionOf(plan, task, model, a);
  return out;
}

Follower::Follower(const fmp::v1::Commands& commands, const std::string& path)
    : commands_(commands), task_(io::ValidateTask(commands.task(), path, /*warn=*/false)), model_(task_) {
  planning::CheckCommandsReferences(commands_, path, model_);
  // The recorded scale within the ranges before the contact index is built at it (a scale of 1e308
  // made the bounds infinite).
  const double scale = commands_.uncertainty_scale() > 0 ? commands_.uncertainty_scale() : 1;
  io::CheckRecordedUncertaintyScale(task_, scale, path, "uncertainty_scale");
  index_ = std::make_unique<uncertainty::ContactIndex>(
      model_, uncertainty::Bounds::FromTask(io::ScaleUncertainty(task_, scale)));
  index_of_.assign(model_.contacts().size(), -1);
  for (int i = 0; i < static_cast<int>(index_->contacts().size()); ++i) index_of_[index_->contacts()[i].id] = i;
  for (const auto& m : commands_.motions()) {
    const graph::CellArc arc = ArcOf(m);
    lengths_.push_back(graph::ArcLength(model_, arc, rho()));
    std::vector<graph::Config>& samples = samples_.emplace_back();
    for (int k = 0; k <= kLocateSamples; ++k) samples.push_back(graph::AtArc(model_, arc, double(k) / kLocateSamples));
  }
}

int Follower::IndexContact(int model_contact) const {
  return model_contact >= 0 && model_contact < static_cast<int>(index_of_.size()) ? index_of_[model_contact] : -1;
}

std::vector<Vec3> Follower::ReactionGenerators(const std::vector<int>& contacts, const graph::Config& c) const {
  std::vector<uncertainty::ForceRange> ranges;
  std::vector<Vec3> out;
  const double mu_max = std::max(bounds().mu_max, commands_.mu());
  for (int k : contacts) {
    const int i = IndexContact(k);
    if (i >= 0) {
      ranges.push_back(uncertainty::ForceRangeOf(*index_, i, {c.x, c.y, c.phi}));
    } else if (k >= 0 && k < static_cast<int>(model_.contacts().size()) && IsForceContact(model_, k)) {
      const auto frame = uncertainty::FrameOf(model_.contacts()[k], {c.x, c.y}, c.phi, rho());
      for (const Vec3& e : uncertainty::FrictionConeEdges(frame, mu_max)) out.push_back(e);
    }
  }
  for (const Vec3& g : uncertainty::ReactionCone(ranges, bounds()).generators) out.push_back(g);
  return out;
}

double Follower::NoiseQ() const {
  const uncertainty::Bounds& b = bounds();
  return std::hypot(b.eps_f_n, b.eps_tau_nmm / rho());
}

bool InForceDomain(const Follower& f, const std::vector<int>& contacts, const graph::Config& c, const Vec3& force_q) {
  const std::vector<Vec3> g = f.ReactionGenerators(contacts, c);
  if (g.empty()) return false;
  return ConeDistance(g, force_q) <= kConeResidualFraction * std::sqrt(Dot(force_q, force_q)) + f.NoiseQ();
}

int Follower::OwnArc(const Motion& m) const {
  const int i = m.plan_arc();
  if (i < 0 || i >= commands_.motions_size()) return -1;
  const Motion& own = commands_.motions(i);
  return own.from_at().SerializeAsString() == m.from_at().SerializeAsString() &&
                 own.to_at().SerializeAsString() == m.to_at().SerializeAsString() &&
                 own.cedges_size() == m.cedges_size()
             ? i
             : -1;
}

double Follower::ArcLength(const Motion& m) const {
  const int i = OwnArc(m);
  return i >= 0 ? lengths_[i] : graph::ArcLength(model_, ArcOf(m), rho());
}

const std::vector<graph::Config>* Follower::LocateSamples(const Motion& m) const {
  const int i = OwnArc(m);
  return i >= 0 ? &samples_[i] : nullptr;
}

graph::CellArc ArcOf(const Motion& m) {
  graph::CellArc arc;
  arc.cell_kind = m.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE ? graph::CellKind::kCEdge
                  : m.space() == PlanArc::SPACE_FREE         ? graph::CellKind::kPrism
                                                             : graph::CellKind::kItem;
  for (const auto& e : m.cedges()) arc.cedges.push_back(cspace::FromProto(e));
  arc.from = m.from_at();
  arc.to = m.to_at();
  return arc;
}

namespace {

// The parameter of the arc's point closest in q to c.
double Locate(const cspace::Model& model, const graph::CellArc& arc, const graph::Config& c, double rho,
              const std::vector<graph::Config>* samples) {
  auto dist = [&](double s) { return graph::QDistance(graph::AtArc(model, arc, s), c, rho); };
  // The first scan over the arc's samples (the Follower's, computed once, or evaluated now).
  auto sample = [&](int i) {
    return samples ? graph::QDistance((*samples)[i], c, rho) : dist(double(i) / kLocateSamples);
  };
  int best = 0;
  double best_d = sample(0);
  for (int i = 1; i <= kLocateSamples; ++i) {
    double d = sample(i);
    if (d < best_d) best_d = d, best = i;
  }
  double lo = std::max(0.0, (best - 1.0) / kLocateSamples), hi = std::min(1.0, (best + 1.0) / kLocateSamples);
  // Golden-section search, one new evaluation per step.
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo), da = dist(a), db = dist(b);
  for (int it = 0; it < kLocateGoldenSteps; ++it) {
    if (da < db) {
      hi = b, b = a, db = da;
      a = hi - g * (hi - lo), da = dist(a);
    } else {
      lo = a, a = b, da = db;
      b = lo + g * (hi - lo), db = dist(b);
    }
  }
  return (lo + hi) / 2;
}

Vec3 Q(const graph::Config& c, double rho) { return {c.x, c.y, rho * c.phi}; }

}  // namespace

// The press is f_d per new contact face: new contacts whose normals agree within
// kFlushNormalRad (an edge flush on a face: its two vertices on the face, the face's vertex on the
// edge) are one contact, pressed with f_d along the mean of their unit generalized normals. With
// f_d for each label, block-in-corner's corner (four new labels, two faces) was pressed with 4 f_d,
// above the force limit.
bool GoalOnOneFace(const Follower& f, const Motion& m, const graph::Config& measured) {
  std::optional<cspace::Vec2> first;
  for (const auto& ec : m.tcf().expected_contacts()) {
    const auto frame =
        uncertainty::FrameOf(f.model().contacts()[ec.contact()], {measured.x, measured.y}, measured.phi, f.rho());
    if (!first)
      first = frame.normal;
    else if (geometry::Dot(*first, frame.normal) < std::cos(kFlushNormalRad))
      return false;
  }
  return true;
}

Vec3 PressVelocity(const Follower& f, const Motion& m, const graph::Config& measured) {
  // Which contacts lie on one face is the goal situation's: their normals are compared at the arc's
  // end, not at the measured configuration. Compared there, a part seated 0.55 to 0.6 degrees
  // tilted (shape errors) had its edge flush on the floor counted as one face and as two in
  // alternate periods (kFlushNormalRad = 0.57 degrees): the press doubled and halved, the part
  // rocked, and the motion into its contact goal never stopped.
  const graph::Config end = graph::AtArc(f.model(), ArcOf(m), 1);
  std::vector<std::pair<cspace::Vec2, Vec3>> faces;  // (normal at the end, sum of unit generalized normals)
  for (const auto& ec : m.tcf().expected_contacts()) {
    bool is_kept = false;
    for (const auto& kc : m.kept_contacts()) is_kept |= kc.contact() == ec.contact();
    if (is_kept) continue;
    const cspace::ContactDef& contact = f.model().contacts()[ec.contact()];
    auto frame = uncertainty::FrameOf(contact, {measured.x, measured.y}, measured.phi, f.rho());
    const cspace::Vec2 at_end = uncertainty::FrameOf(contact, {end.x, end.y}, end.phi, f.rho()).normal;
    const double norm = std::sqrt(Dot(frame.N, frame.N));
    auto face = std::find_if(faces.begin(), faces.end(), [&](const auto& fc) {
      return geometry::Dot(fc.first, at_end) >= std::cos(kFlushNormalRad);
    });
    if (face == faces.end()) face = faces.insert(faces.end(), {at_end, Vec3{}});
    for (int d = 0; d < 3; ++d) face->second[d] += frame.N[d] / norm;
  }
  Vec3 v{};
  for (const auto& [normal, n] : faces) {
    const double norm = std::sqrt(Dot(n, n));
    if (!(norm > 0)) continue;
    for (int d = 0; d < (m.orientation_held() ? 2 : 3); ++d)
      v[d] -= m.desired_force_n() * n[d] / norm / f.commands().damping(d);
  }
  return v;
}

Vec3 ComputeMotion(const Follower& f, int index, const graph::Config& measured, const Vec3& force) {
  return ComputeMotion(f, f.commands().motions(index), measured, force);
}

namespace {

// Unit vectors spanning `normals` (Gram-Schmidt; one dependent on those before it adds nothing).
std::vector<Vec3> OrthonormalBasis(const std::vector<Vec3>& normals) {
  std::vector<Vec3> basis;
  for (Vec3 n : normals) {
    for (const Vec3& b : basis) {
      const double k = Dot(n, b);
      for (int d = 0; d < 3; ++d) n[d] -= k * b[d];
    }
    const double norm = std::sqrt(Dot(n, n));
    if (norm > kNormalIndependence) basis.push_back({n[0] / norm, n[1] / norm, n[2] / norm});
  }
  return basis;
}

// The law's pull onto the nominal arc off the faces of the contacts the commanded motion keeps
// removed: across a kept face the accommodation's press decides where M is, not the nominal arc.
// (A face the world turns away from the arc: the pull back onto the arc unloaded the press, by the
// face's slope times the speed, until the support was lost on the face a few mm into the slide.)
// Only the commanded motion's contacts (a free arc resumed on a contact it met leaves it again as
// its arc goes on), on one face (one contact, or an edge flush on an edge), with the orientation
// held: across the face in translation, the turn the robot's. (Along the generalized normals of a
// turning motion the turn's correction went too, and l-peg's key, sliding on the lip's corner while
// it turns, never reached its arc's end in two shape-error worlds; in the nominal world the turn's
// pull pressed the key 16 % over f_d.)
void PullNotOffKeptFaces(const Follower& f, const Motion& m, const graph::Config& measured, Vec3* v) {
  const int a = m.plan_arc();
  if (!m.orientation_held() || a < 0 || a >= f.commands().motions_size() || f.commands().motions(a).plan_arc() != a)
    return;
  std::vector<Vec3> normals;
  for (int c : Contacts(f.commands().motions(a).kept_contacts())) {
    const auto frame = uncertainty::FrameOf(f.model().contacts()[c], {measured.x, measured.y}, measured.phi, f.rho());
    normals.push_back({frame.normal.x, frame.normal.y, 0});
  }
  // A flat arc's two contacts are one face (an edge flush on an edge), its normal their mean: held
  // off flush (the world's face turned by up to theta_s, the sensing's drift), their normals span
  // two directions, and the pull off the face came back: where Estimate-parameters had just moved
  // the nominal face, the first period of the slide pulled the peg 1.7 mm up off it and the
  // support was "lost" at once (peg-in-hole-double, 3 of 1,000 worlds).
  std::vector<Vec3> basis;
  if (m.kind() == fmp::v1::Arc::KIND_FLAT && normals.size() == 2)
    basis = OrthonormalBasis({{normals[0][0] + normals[1][0], normals[0][1] + normals[1][1], 0}});
  else
    basis = OrthonormalBasis(normals);
  if (basis.size() != 1) return;  // one face (a contact, or an edge flush on an edge)
  const double k = Dot(*v, basis[0]);
  if (k > 0)
    for (int d = 0; d < 3; ++d) (*v)[d] -= k * basis[0][d];
}

// The accommodation's velocity v limited across the faces of the kept and the departed contacts
// to the motion's speed into them, and not pulled off the kept ones (PullNotOffKeptFaces).
void LimitIntoFaces(const Follower& f, const Motion& m, const graph::Config& measured, Vec3* v) {
  // In contact the accommodation presses across the faces (thesis 4.4.2); the law corrects a
  // deviation within one period, but not faster than the motion's speed into the face of a kept or
  // departed contact: a motion that starts off its arc (its expected contact met early in the
  // world, so the motion before ended there) pulled the part onto the nominal face, into the real
  // one, at tens of mm/s (an L key 0.85 mm off its arc pressed the pocket's walls with 20-30 N in
  // its first period).
  std::vector<Vec3> normals;  // the kept and the departed contacts'
  std::vector<int> faces = Contacts(m.kept_contacts());
  for (int c : Contacts(m.start_contacts())) faces.push_back(c);
  // With the orientation held, across the faces in translation (the turn is the robot's): along
  // the generalized normals a clamped pull across two contacts of one flush edge, whose normals
  // differ in torque only, came out as a turn that tipped the held part by 1.5 degrees.
  for (int c : faces) {
    const auto frame = uncertainty::FrameOf(f.model().contacts()[c], {measured.x, measured.y}, measured.phi, f.rho());
    normals.push_back(m.orientation_held() ? Vec3{frame.normal.x, frame.normal.y, 0} : frame.N);
  }
  for (const Vec3& b : OrthonormalBasis(normals)) {
    const double k = Dot(*v, b), limit = -m.speed_mm_s();
    if (k < limit)
      for (int d = 0; d < 3; ++d) (*v)[d] -= (k - limit) * b[d];
  }
  PullNotOffKeptFaces(f, m, measured, v);
}

// The velocity at speed along the arc's tangent at parameter s (at most 1 - kTangentStep: past
// the arc's end its final tangent), into v; without the turn where pressed past the end.
void AlongTangent(const Follower& f, const Motion& m, const graph::CellArc& arc, double s, bool pressed_past_end,
                  Vec3* v) {
  // The motion into a contact goal: along the arc's tangent at the measured configuration's place
  // on it, at speed (DESIGN.md section 5; the command Arc-Evaluation judged the arc under), and
  // past the arc's end along its final tangent, until M stops: no pull back onto the nominal arc,
  // which a contact met early (the world's goal off the nominal one) would turn into a press.
  // A motion that ends when its support is lost goes on past its arc's end the same way.
  // Past its end a guarded motion into a contact goal is pressed along its goal contacts' normals
  // (below) and not carried on along the tangent: an arc that turns M into a face flush (l-peg's
  // key seated on the pocket's bottom) touched with one vertex first, and the tangent's turn
  // carried on pivoted the key up off the bottom about that vertex.
  const double rho = f.rho();
  const double at = std::min(s, 1 - kTangentStep);
  const Vec3 p0 = Q(graph::AtArc(f.model(), arc, at), rho);
  const Vec3 p1 = Q(graph::AtArc(f.model(), arc, at + kTangentStep), rho);
  const Vec3 d{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double n = std::sqrt(Dot(d, d));
  if (n > 0) *v = {m.speed_mm_s() * d[0] / n, m.speed_mm_s() * d[1] / n, m.speed_mm_s() * d[2] / n};
  if (pressed_past_end) (*v)[2] = 0;  // the tangent's translation goes on, its turn does not
}

// v with the guarded move's press into the new contacts added (PressVelocity), its part against
// the press removed unless the motion is into a contact goal.
void PressOn(const Follower& f, const Motion& m, const graph::Config& measured, bool pressed_past_end, Vec3* v) {
  // At (or past) the arc's end and the expected contact not felt yet: a guarded move presses on
  // along the normals of the new contacts (thesis 4.4: "until contact is felt"),
  // with the force f_d under the damper, and the velocity law no longer pulls it back onto the
  // arc's end along that press: where the world's face lies beyond the nominal one, the pull
  // (a gain of 1 / T) held the part f_d / B x T short of the end's press, 0.16 mm, and the
  // contact was never made.
  Vec3 press = PressVelocity(f, m, measured);
  // Past its end, the press into a contact goal is a translation: the contacts' own torque turns M
  // flush through the accommodation (a press with the summed normals' torque rocked a key on one
  // vertex of a bottom turned by 0.1 degree, never at rest).
  if (pressed_past_end) press[2] = 0;
  const double pp = Dot(press, press);
  if (!m.into_contact_goal() && pp > 0 && Dot(*v, press) < 0) {
    const double k = Dot(*v, press) / pp;
    for (int d = 0; d < 3; ++d) (*v)[d] -= k * press[d];
  }
  for (int d = 0; d < 3; ++d) (*v)[d] += press[d];
}

// Accommodation, thesis 4.4.2 (eq. 4.7 / 4.8): v_f = -B^-1 f_d sum_k e_k, with e_k the edge of
// kept contact k's friction cone least along v.
Vec3 AccommodationVelocity(const Follower& f, const Motion& m, const graph::Config& measured, const Vec3& v) {
  Vec3 vf{};
  for (const auto& kc : m.kept_contacts()) {
    auto frame =
        uncertainty::FrameOf(f.model().contacts()[kc.contact()], {measured.x, measured.y}, measured.phi, f.rho());
    auto edges = uncertainty::FrictionConeEdges(frame, f.commands().mu());
    const Vec3& e = Dot(edges[0], v) <= Dot(edges[1], v) ? edges[0] : edges[1];
    // With the orientation held only x and y comply: the torque part is the robot's.
    for (int d = 0; d < (m.orientation_held() ? 2 : 3); ++d)
      vf[d] -= m.desired_force_n() * e[d] / f.commands().damping(d);
  }
  return vf;
}

}  // namespace

Vec3 TangentMotion(const Follower& f, const Motion& m, const graph::Config& measured) {
  const graph::CellArc arc = ArcOf(m);
  const double s = Locate(f.model(), arc, measured, f.rho(), f.LocateSamples(m));
  Vec3 v{};
  AlongTangent(f, m, arc, s, /*pressed_past_end=*/false, &v);
  if (m.accommodation()) {
    const Vec3 vf = AccommodationVelocity(f, m, measured, v);
    for (int d = 0; d < 3; ++d) v[d] += vf[d];
  }
  return {v[0], v[1], v[2] / f.rho()};
}

Vec3 ComputeMotion(const Follower& f, const Motion& m, const graph::Config& measured, const Vec3& force) {
  const double rho = f.rho(), T = f.commands().control_period_s();
  const graph::CellArc arc = ArcOf(m);
  const double length = f.ArcLength(m);
  const double s = Locate(f.model(), arc, measured, rho, f.LocateSamples(m));
  const double step = length > 0 ? m.speed_mm_s() * T / length : 1;
  Vec3 target = Q(graph::AtArc(f.model(), arc, std::min(1.0, s + step)), rho);
  const Vec3 here = Q(measured, rho);
  Vec3 v{(target[0] - here[0]) / T, (target[1] - here[1]) / T, (target[2] - here[2]) / T};
  if (m.accommodation() && m.kept_contacts_size() > 0) LimitIntoFaces(f, m, measured, &v);
  // After the limit into the kept faces: capped before it, a pull across a kept face (removed by
  // the limit) took the slide's speed along the face down with it.
  const double pull = std::sqrt(Dot(v, v)), most = kMaxLawSpeedFactor * m.speed_mm_s();
  if (pull > most)
    for (double& d : v) d *= most / pull;
  // A guarded motion into a contact goal seats M once it is past its arc's end or a contact is felt
  // (the world's goal met early): pressed along the goal contacts' normals (PressOn), a translation,
  // and not carried on along the tangent: an arc that turns M into a face flush (l-peg's key seated
  // on the pocket's bottom) touched with one vertex first, and the tangent's turn carried on (even
  // only up to the end's orientation) rocked or pivoted the key about that vertex.
  // Only a motion from free space: one that keeps contacts goes on along its tangent as the
  // command it was judged under (a flat slide into a corner pressed the wall with the press alone
  // and its force stayed inside the floor's friction cone widened by the deviations: TCF never fired).
  // And only a goal on one face (its contacts' normals within kFlushNormalRad): into a corner the
  // tangent goes on until M stops, the walls turning it (a sticky corner pressed by the walls'
  // normals alone stuck short of it in 5 of 300 worlds).
  // A guarded motion resumed on a contact met on its way (ResumedGuarded) feels that contact all
  // along: it is seated so once past its arc's end, where its tangent's turn carried on wedged a
  // peg pressed on one wall of its hole against the other.
  const bool seat = m.into_contact_goal() && m.tcf().expected_contacts_size() > 0;
  const bool pressed_past_end =
      seat && ((m.kept_contacts_size() == 0 &&
                (s >= 1 - kTangentStep || std::hypot(force[0], force[1]) >= m.tcf().min_force_n())) ||
               (ResumedGuarded(m) && s >= 1 - kTangentStep));
  // A motion that ends where its support is lost goes at speed through its last step and on past
  // its end: the law's pull onto the end slows it there to a speed friction holds (peg-in-hole's
  // slide on the top face stuck 0.012 mm short of its end, 11 N pressed, where the world's hole lay
  // 2 mm further on).
  if (m.into_contact_goal() || (m.until_support_lost() && s + step >= 1))
    AlongTangent(f, m, arc, s, pressed_past_end, &v);
  const bool at_end = graph::QDistance(measured, graph::AtArc(f.model(), arc, 1), rho) <= kAtEndMm;
  // Not a motion that ends where its support is lost: it ends by losing a contact, not by meeting
  // one, and a press into the next arc's contacts held the slide back from where the world's
  // support ends.
  if (m.tcf().expected_contacts_size() > 0 && !m.until_support_lost() &&
      (at_end || pressed_past_end || (!m.into_contact_goal() && s >= 1 - kTangentStep))) {
    PressOn(f, m, measured, pressed_past_end, &v);
  }
  if (m.accommodation()) {
    const Vec3 vf = AccommodationVelocity(f, m, measured, v);
    for (int d = 0; d < 3; ++d) v[d] += vf[d];
  }
  return {v[0], v[1], v[2] / rho};
}

// Lawson and Hanson's NNLS (Solving Least Squares Problems, 1974, ch. 23) on the unit generators:
// the passive set P grows by the generator of the largest gradient, the unconstrained fit on P is
// taken as far as the coefficients stay non-negative, and a generator whose coefficient reaches 0
// leaves P. In 3 dimensions P holds at most 3 independent generators.
double ConeDistance(const std::vector<Vec3>& generators, const Vec3& f) {
  std::vector<Vec3> g;
  for (const Vec3& v : generators) {
    const double n = std::sqrt(Dot(v, v));
    if (n > 0) g.push_back({v[0] / n, v[1] / n, v[2] / n});
  }
  const int n = static_cast<int>(g.size());
  std::vector<double> x(n, 0.0);
  std::vector<char> passive(n, 0);
  auto residual = [&] {
    Vec3 r = f;
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) r[d] -= x[i] * g[i][d];
    return r;
  };
  // The unconstrained least-squares fit of f by the passive generators (normal equations, at most
  // 3 x 3, Gauss-Jordan with partial pivoting); false when they are dependent.
  auto fit = [&](std::vector<double>* z) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (passive[i]) idx.push_back(i);
    const int k = static_cast<int>(idx.size());
    if (k > 3) return false;
    double G[3][4] = {};
    for (int r = 0; r < k; ++r) {
      for (int c = 0; c < k; ++c) G[r][c] = Dot(g[idx[r]], g[idx[c]]);
      G[r][3] = Dot(g[idx[r]], f);
    }
    for (int p = 0; p < k; ++p) {
      int piv = p;
      for (int r = p + 1; r < k; ++r)
        if (std::abs(G[r][p]) > std::abs(G[piv][p])) piv = r;
      if (std::abs(G[piv][p]) < kGramPivot) return false;
      for (int c = 0; c < 4; ++c) std::swap(G[p][c], G[piv][c]);
      for (int r = 0; r < k; ++r)
        if (r != p) {
          const double q = G[r][p] / G[p][p];
          for (int c = 0; c < 4; ++c) G[r][c] -= q * G[p][c];
        }
    }
    z->assign(n, 0.0);
    for (int r = 0; r < k; ++r) (*z)[idx[r]] = G[r][3] / G[r][r];
    return true;
  };
  const double tol = kNnlsGradient * (1 + std::sqrt(Dot(f, f)));
  for (int outer = 0; outer < 3 * n + 3; ++outer) {
    const Vec3 r = residual();
    int enter = -1;
    double best = tol;
    for (int i = 0; i < n; ++i)
      if (!passive[i] && Dot(g[i], r) > best) best = Dot(g[i], r), enter = i;
    if (enter < 0) break;
    passive[enter] = 1;
    bool entered = false;
    for (int inner = 0; inner < n + 1; ++inner) {
      std::vector<double> z;
      if (!fit(&z)) {  // dependent on the passive set: it adds nothing
        passive[enter] = 0;
        break;
      }
      entered = true;
      double alpha = 1;
      for (int i = 0; i < n; ++i)
        if (passive[i] && z[i] <= 0) alpha = std::min(alpha, x[i] / (x[i] - z[i]));
      for (int i = 0; i < n; ++i) x[i] += alpha * (z[i] - x[i]);
      if (alpha >= 1) break;
      for (int i = 0; i < n; ++i)
        if (passive[i] && x[i] <= 0) passive[i] = 0, x[i] = 0;
    }
    if (!entered) break;
  }
  const Vec3 r = residual();
  return std::min(std::sqrt(Dot(r, r)), std::sqrt(Dot(f, f)));
}

bool InCones(const Follower& f, const std::vector<int>& contacts, const graph::Config& c, const Vec3& force_q,
             double mu, double tolerance_n) {
  std::vector<Vec3> g;
  for (int k : contacts) {
    auto frame = uncertainty::FrameOf(f.model().contacts()[k], {c.x, c.y}, c.phi, f.rho());
    for (const Vec3& e : uncertainty::FrictionConeEdges(frame, mu)) g.push_back(e);
  }
  if (g.empty()) return false;
  const double magnitude = std::sqrt(Dot(force_q, force_q));
  return ConeResidual(g, force_q) <= kConeResidualFraction * magnitude + tolerance_n;
}

namespace {

double SegmentDistance(const cspace::ContactDef& def, const graph::Config& c) {
  cspace::Vec2 p0, p1;
  def.Segment(c.phi, &p0, &p1);
  const double dx = p1.x - p0.x, dy = p1.y - p0.y, len2 = dx * dx + dy * dy;
  const double t = std::clamp(len2 > 0 ? ((c.x - p0.x) * dx + (c.y - p0.y) * dy) / len2 : 0.0, 0.0, 1.0);
  return std::hypot(c.x - p0.x - t * dx, c.y - p0.y - t * dy);
}

// The ring position of a polygon's vertex given by its index in the task (-1: a collinear vertex).
int RingPosition(const cspace::SimplePolygon& polygon, int original) {
  const auto it = std::find(polygon.original.begin(), polygon.original.end(), original);
  return it == polygon.original.end() ? -1 : static_cast<int>(it - polygon.original.begin());
}

}  // namespace

std::vector<int> FlushPartners(const Follower& f, int k, const graph::Config& c, double radius_mm) {
  const cspace::Model& model = f.model();
  std::vector<int> out;
  if (k < 0 || k >= static_cast<int>(model.contacts().size())) return out;
  const fmp::v1::Contact& p = model.contacts()[k].proto;
  if (p.type() != fmp::v1::Contact::TYPE_A && p.type() != fmp::v1::Contact::TYPE_B) return out;
  const int o = p.static_object();
  const cspace::SimplePolygon& s = model.statics()[o];
  const cspace::SimplePolygon& m = model.manipulated();
  const int ns = static_cast<int>(s.ring.size()), nm = static_cast<int>(m.ring.size());
  // The (static edge, manipulated edge) pairs that meet at the contact, as ring positions.
  std::vector<std::pair<int, int>> pairs;
  if (p.type() == fmp::v1::Contact::TYPE_B) {
    const int l = RingPosition(s, p.static_edge()), j = RingPosition(m, p.manipulated_vertex());
    if (l < 0 || j < 0) return out;
    pairs = {{l, j}, {l, (j + nm - 1) % nm}};
  } else {
    const int i = RingPosition(s, p.static_vertex()), e = RingPosition(m, p.manipulated_edge());
    if (i < 0 || e < 0) return out;
    pairs = {{i, e}, {(i + ns - 1) % ns, e}};
  }
  for (const auto& [l, e] : pairs) {
    // Flush: the edges antiparallel at c to within kFlushNormalRad.
    const cspace::Vec2 ds = s.ring[(l + 1) % ns] - s.ring[l];
    const cspace::Vec2 dm = geometry::Rotate(c.phi, m.ring[(e + 1) % nm] - m.ring[e]);
    if (std::atan2(std::fabs(geometry::Cross(ds, dm)), -geometry::Dot(ds, dm)) > kFlushNormalRad) continue;
    const int sv[2] = {s.original[l], s.original[(l + 1) % ns]}, mv[2] = {m.original[e], m.original[(e + 1) % nm]};
    for (int q = 0; q < 2; ++q)
      for (int id : {model.ContactA(o, sv[q], m.original[e]), model.ContactB(o, s.original[l], mv[q])})
        if (id != cspace::Model::kNoContact && id != k && std::find(out.begin(), out.end(), id) == out.end() &&
            SegmentDistance(model.contacts()[id], c) <= radius_mm)
          out.push_back(id);
  }
  return out;
}

namespace {

// The contact (among those whose face is within identify_radius_mm) whose friction cone (mu_max)
// fits the force best, or the best pair when no single one fits to the tolerance; -1 if none near.
int Identify(const Follower& f, const Motion& m, const graph::Config& c, const Vec3& fq, std::string* name) {
  const double mu = std::max(f.task().friction.mu_max, f.commands().mu());
  auto edges = [&](int k) {
    auto frame = uncertainty::FrameOf(f.model().contacts()[k], {c.x, c.y}, c.phi, f.rho());
    auto e = uncertainty::FrictionConeEdges(frame, mu);
    return std::vector<Vec3>{e[0], e[1]};
  };
  std::vector<int> near;
  for (int k = 0; k < static_cast<int>(f.model().contacts().size()); ++k)
    if (IsForceContact(f.model(), k) && SegmentDistance(f.model().contacts()[k], c) <= m.tcf().identify_radius_mm())
      near.push_back(k);
  auto label = [&](int k) { return ContactName(f.task().proto, f.model().contacts()[k].proto); };
  int best = -1;
  double best_r = INFINITY;
  for (int k : near) {
    double r = ConeResidual(edges(k), fq);
    if (r < best_r) best_r = r, best = k;
  }
  *name = best < 0 ? "an unidentified contact" : label(best);
  // The contact point may be off the nominal one by identify_radius_mm: a torque error up to
  // |f| * radius, i.e. |f| * radius / rho in q.
  const double tolerance =
      (kConeResidualFraction + m.tcf().identify_radius_mm() / f.rho()) * std::sqrt(Dot(fq, fq)) + m.tcf().eps_f_n();
  if (best < 0 || best_r <= tolerance) return best;
  for (size_t a = 0; a < near.size(); ++a)
    for (size_t b = a + 1; b < near.size(); ++b) {
      std::vector<Vec3> g = edges(near[a]);
      for (const Vec3& e : edges(near[b])) g.push_back(e);
      double r = ConeResidual(g, fq);
      if (r < best_r - tolerance) best_r = r, best = int(near[a]), *name = label(near[a]) + " and " + label(near[b]);
    }
  return best;
}

}  // namespace

const char* VerdictName(Termination::Verdict v) {
  switch (v) {
    case Termination::Verdict::kContinue:
      return "continue";
    case Termination::Verdict::kDone:
      return "done";
    case Termination::Verdict::kComply:
      return "comply";
    case Termination::Verdict::kUnexpectedContact:
      return "unexpected contact";
  }
  return "?";
}

bool ResumedGuarded(const Motion& m) {
  return m.type() == Motion::TYPE_COMPLIANT && m.label() != fmp::v1::ARC_LABEL_COMPLIANT;
}

namespace {

// A guarded motion resumed compliant on a contact met on its way (Resumed) keeps pressing that
// contact at f_d as it reaches the goal's contacts: it arrives in the goal's contact situation
// with the kept contact, and the force that tells it lies in their joint domain (a peg pressed
// against the hole's wall as it meets the floor). Where the kept contact's edges lie flush, the
// wall pushes anywhere along their overlap: its flush partners are the same touch, kept too. So
// for such a motion the kept contacts' partners join *touch, and the touch joins *goal.
void ResumedGoal(const Follower& f, const Motion& m, const graph::Config& measured, std::vector<int>* touch,
                 std::vector<int>* goal) {
  if (!ResumedGuarded(m)) return;
  auto add = [](std::vector<int>* to, int k) {
    if (std::find(to->begin(), to->end(), k) == to->end()) to->push_back(k);
  };
  const std::vector<int> kept = *touch;
  for (int k : kept)
    for (int p : FlushPartners(f, k, measured, m.tcf().identify_radius_mm())) add(touch, p);
  for (int k : *touch) add(goal, k);
}

}  // namespace

Termination Terminate(const Follower& f, int index, const graph::Config& measured, const Vec3& force) {
  return Terminate(f, f.commands().motions(index), measured, force);
}

Motion Resumed(const Motion& guarded, const Termination& t) {
  Motion m = guarded;
  m.set_type(Motion::TYPE_COMPLIANT);
  auto* kc = m.add_kept_contacts();
  kc->set_contact(t.contact);
  kc->set_name(t.name);
  m.set_accommodation(true);
  return m;
}

Termination Terminate(const Follower& f, const Motion& m, const graph::Config& measured, const Vec3& force) {
  const double rho = f.rho();
  const Vec3 fq{force[0], force[1], force[2] / rho};
  Termination t;
  // TCF (thesis 4.5.1): the measured force in the Generalized Force Domain of the goal's contact
  // situation, over every deviation the plan's bounds allow (InForceDomain: normals turned within
  // their edges' declared turn, contact points within their disks), to the sensing error.
  auto in = [&](const std::vector<int>& cs) { return InForceDomain(f, cs, measured, fq); };
  const std::vector<int> kept = Contacts(m.kept_contacts());
  const std::vector<int> expected = Contacts(m.tcf().expected_contacts());
  std::vector<int> touch = kept, goal = expected;
  ResumedGoal(f, m, measured, &touch, &goal);
  // Felt: above the sensing noise. The torque counts only beyond kFeltEpsFFactor times its noise
  // bound (eps_tau x the plan's scale): on a small part (rho of a few mm) eps_tau / rho alone
  // exceeds min_force_n, and every period in free space would feel "an unidentified contact".
  const double noise_scale = f.commands().uncertainty_scale() > 0 ? f.commands().uncertainty_scale() : 1;
  const double tau_beyond_noise =
      std::max(0.0, std::abs(force[2]) - kFeltEpsFFactor * f.task().eps_tau_nmm * noise_scale) / rho;
  const bool felt =
      std::sqrt(fq[0] * fq[0] + fq[1] * fq[1] + tau_beyond_noise * tau_beyond_noise) >= m.tcf().min_force_n();
  const std::vector<int> start = Contacts(m.start_contacts());
  // Only the kept (or departed) contacts loaded: the force in their own domain (the same test),
  // which the goal's domain contains; the new contact is felt once the force leaves it.
  const bool old_only = (!touch.empty() && in(touch)) || (!start.empty() && in(start));
  if (felt && !expected.empty() && in(goal) && !old_only) {
    t.verdict = Termination::Verdict::kDone;
    t.by = "TCF";
    return t;
  }
  if (!felt || old_only || in(goal)) {
    if (expected.empty() && TccHolds(m.tcc(), measured)) {
      t.verdict = Termination::Verdict::kDone;
      t.by = "TCC";
    }
    return t;
  }
  // A contact neither kept nor expected: which one (alone or with the kept ones).
  t.verdict = Termination::Verdict::kUnexpectedContact;
  t.name = "an unidentified contact";
  t.contact = Identify(f, m, measured, fq, &t.name);
  // A contact the motion keeps or expects is never complied with (nor failed on) as if it were
  // unexpected: its force is not in the goal's domain yet (a first noisy reading, the press still
  // building up), so the motion goes on. Resumed keeping its own expected contact, the force of
  // that contact would count as a kept contact's and TCF would never fire.
  if (t.contact >= 0 && (std::find(expected.begin(), expected.end(), t.contact) != expected.end() ||
                         std::find(kept.begin(), kept.end(), t.contact) != kept.end())) {
    t.verdict = Termination::Verdict::kContinue;
    return t;
  }
  // Thesis 4.4: a guarded motion meeting a contact on its cell's boundary resumes compliant there
  // when the commanded motion slides along it (not inside the negated cone: no sticking).
  if (t.contact >= 0 && m.type() == Motion::TYPE_GUARDED) {
    const Vec3 v = ComputeMotion(f, m, measured, force);
    if (m.orientation_held()) {
      // Only the translation complies: the contact stops M when -B v's translation lies in its cone's.
      std::vector<Vec3> g;
      auto frame = uncertainty::FrameOf(f.model().contacts()[t.contact], {measured.x, measured.y}, measured.phi, rho);
      for (Vec3 e : uncertainty::FrictionConeEdges(frame, f.commands().mu())) g.push_back({e[0], e[1], 0});
      const Vec3 vq{-v[0] * f.commands().damping(0), -v[1] * f.commands().damping(1), 0};
      if (ConeResidual(g, vq) > kConeResidualFraction * std::sqrt(Dot(vq, vq)))
        t.verdict = Termination::Verdict::kComply;
    } else {
      const Vec3 vq{-v[0] * f.commands().damping(0), -v[1] * f.commands().damping(1),
                    -v[2] * rho * f.commands().damping(2)};
      if (!InCones(f, {t.contact}, measured, vq, f.commands().mu(), 0)) t.verdict = Termination::Verdict::kComply;
    }
  }
  return t;
}

std::string ExplainCommands(const fmp::v1::Commands& cmds) {
  std::ostringstream out;
  out << "commands: " << fmp::v1::PlanFlag_Name(cmds.flag()) << ", " << cmds.motions_size() << " motions\n";
  auto list = [](const google::protobuf::RepeatedPtrField<fmp::v1::WatchedContact>& w) {
    std::string s;
    for (int i = 0; i < w.size(); ++i) s += (i ? " and " : "") + w[i].name();
    return s;
  };
  char buf[256];
  for (int i = 0; i < cmds.motions_size(); ++i) {
    const Motion& m = cmds.motions(i);
    out << "motion " << i << ": " << (m.type() == Motion::TYPE_COMPLIANT ? "compliant" : "guarded")
        << (m.guaranteed() ? ""
                           : std::string(" (NOT GUARANTEED: the arc is ") +
                                 (m.label() == fmp::v1::ARC_LABEL_AMBIGUOUS ? "AMBIGUOUS" : "UNEVALUATED") + ")")
        << " move along arc " << m.plan_arc() << (m.space() == PlanArc::SPACE_FREE ? " in free space" : " in contact");
    std::snprintf(buf, sizeof buf, " from (%.4f, %.4f, %.4f deg) to (%.4f, %.4f, %.4f deg) at %.3g mm/s", m.from().x(),
                  m.from().y(), m.from().phi_rad() * 180 / M_PI, m.to().x(), m.to().y(), m.to().phi_rad() * 180 / M_PI,
                  m.speed_mm_s());
    out << buf;
    if (m.kept_contacts_size() > 0) {
      out << ", keeping contact " << list(m.kept_contacts());
      std::snprintf(buf, sizeof buf, " (f_d %.3g N%s)", m.desired_force_n(),
                    m.accommodation() ? "" : ", no accommodation: a cone edge dips below the tangent plane");
      out << buf;
    }
    if (m.into_contact_goal() && m.tcf().expected_contacts_size() > 0) {
      std::snprintf(buf, sizeof buf,
                    ", on past the arc's end along its final tangent, until M stops with the force (at least %.3g N, "
                    "within the friction cones to %.3g N) of ",
                    m.tcf().min_force_n(), m.tcf().eps_f_n());
      out << buf << list(m.tcf().expected_contacts()) << ": the contact goal (every goal edge touched)";
    } else if (m.tcf().expected_contacts_size() > 0) {
      std::snprintf(buf, sizeof buf,
                    " until contact is felt (force at least %.3g N, within the friction cones to %.3g N) with ",
                    m.tcf().min_force_n(), m.tcf().eps_f_n());
      out << buf << list(m.tcf().expected_contacts()) << ", then comply";
    } else {
      std::snprintf(buf, sizeof buf, " until within %.3g mm and %.3g deg of the goal", m.tcc().radius_mm(),
                    m.tcc().half_height_rad() * 180 / M_PI);
      out << buf;
      if (m.tcc().goal_contacts_size() > 0) out << " in contact with " << list(m.tcc().goal_contacts());
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace fmp::motion
