#include "simcheck/simcheck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "io/contact_goal.h"
#include "sim/random.h"
#include "uncertainty/force_domain.h"

namespace fmp::simcheck {
namespace {

using planning::Configuration;
using planning::ConfigurationVerdict;
using planning::Evaluator;
using planning::Label;
using planning::SituationVerdict;
using uncertainty::Situation;
using Vec3 = std::array<double, 3>;

std::string V3(const Vec3& v);

double Norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

Configuration ConfigOf(const geometry::Pose& p) { return {p.x, p.y, p.phi_rad}; }

std::string SimLabel(const sim::Contact& c, int edge) {
  const std::string so = std::to_string(c.static_object);
  if (c.type == sim::Contact::Type::kA)
    return "A s" + so + "v" + std::to_string(c.static_vertex) + "/m" + std::to_string(edge);
  return "B m" + std::to_string(c.manipulated_vertex) + "/s" + so + "e" + std::to_string(edge);
}

int FindLabel(const Evaluator& ev, const std::string& label) {
  const auto& contacts = ev.index().contacts();
  for (size_t k = 0; k < contacts.size(); ++k)
    if (contacts[k].label == label) return static_cast<int>(k);
  return -1;
}

// The q-distance of the real configuration to the nominal trajectory, the line c_o + s v_t.
double ErrorAt(const ConfigurationVerdict& v, const Configuration& real, double rho) {
  Vec3 d = {real.x - v.c.x, real.y - v.c.y, rho * (real.phi - v.c.phi)};
  double vv = v.v_t[0] * v.v_t[0] + v.v_t[1] * v.v_t[1] + v.v_t[2] * v.v_t[2];
  double s = (d[0] * v.v_t[0] + d[1] * v.v_t[1] + d[2] * v.v_t[2]) / vv;
  return Norm({d[0] - s * v.v_t[0], d[1] - s * v.v_t[1], d[2] - s * v.v_t[2]});
}

int SituationIndex(const ConfigurationVerdict& v, const std::vector<int>& contacts) {
  for (size_t k = 0; k < v.situations.size(); ++k)
    if (v.situations[k].situation.contacts == contacts) return static_cast<int>(k);
  return -1;
}

// Identification by force: the reaction in its cone (noise-free), and the force the force loop
// would sense (the reaction at magnitude max(|R|, f_d), plus this reading's noise) in the
// situation's domain and in no domain disjoint from it.
void JudgeForce(const Evaluator& ev, const ConfigurationVerdict& v, const sim::MotionOutcome& o, double rho,
                WorldCheck* w) {
  const SituationVerdict& s = v.situations[w->situation];
  const Vec3 R = o.first_contact_reaction_q;
  const double n = Norm(R);
  if (n == 0 || !o.first_contact_force) return;
  w->judged_force = true;
  w->reaction_in_cone = uncertainty::ConeContains(ev.ReactionConeOf(v.c, s.situation, v.v_t).generators, R);
  const auto& sensed = *o.first_contact_force;
  const double scale = std::max(1.0, ev.bounds().desired_force_n / n);
  w->sensed_noise_free = {scale * R[0], scale * R[1], scale * R[2]};
  Vec3 F = {scale * R[0] + sensed[0] - R[0], scale * R[1] + sensed[1] - R[1], scale * R[2] + sensed[2] / rho - R[2]};
  const uncertainty::ForceDomain& own = s.gfd.generators.empty() ? ev.ForceDomainOf(v.c, s.situation, v.v_t) : s.gfd;
  w->identified = uncertainty::DomainContains(own, F);
  for (size_t k = 0; k < v.situations.size() && w->identified; ++k) {
    if (static_cast<int>(k) == w->situation) continue;
    const uncertainty::ForceDomain other = v.situations[k].gfd.generators.empty()
                                               ? ev.ForceDomainOf(v.c, v.situations[k].situation, v.v_t)
                                               : v.situations[k].gfd;
    if (!uncertainty::DomainsMeet(own, other) && uncertainty::DomainContains(other, F)) w->identified = false;
  }
}

// The real configuration and velocity in the nominal frame of the static object touched (the
// frame the task, its goal and the planner's model live in, carried with that object as the
// world's goal is): g_nominal = static_motion^-1 * g * grip_from_nominal, so that the object
// touches the nominal face there. The error to the nominal trajectory is measured in this frame.
void InTouchedFrame(const sim::World& world, int object, const geometry::Pose& g, const Vec3& v_q, Configuration* c,
                    Vec3* v) {
  const double rho = world.rho_mm_per_rad;
  const geometry::Pose S = world.static_motion.at(object), G = world.grip_from_nominal;
  geometry::Pose n = sim::Compose(sim::Inverse(S), sim::Compose(g, G));
  *c = ConfigOf(n);
  // The velocity of the point g(G.t), turned by S^-1.
  const double w = v_q[2] / rho;
  geometry::Vec2 r = geometry::Rotate(g.phi_rad, {G.x, G.y});
  geometry::Vec2 p = {v_q[0] - w * r.y, v_q[1] + w * r.x};
  geometry::Vec2 q = geometry::Rotate(-S.phi_rad, p);
  *v = {q.x, q.y, v_q[2]};
}

// The motion of a compliant situation: the evaluation's own check, and neither sticking where a
// slide was predicted nor jamming where no world may jam.
constexpr const char* kErrorNotReduced = "the observed motion does not reduce the error";

std::string JudgeMotion(const Evaluator& ev, const ConfigurationVerdict& v, const sim::World& world,
                        const sim::MotionOutcome& o, const WorldCheck& w, std::string* error_disagreement) {
  const SituationVerdict& s = v.situations[w.situation];
  if (!s.evaluated || !s.compliant()) return "";
  Configuration c_real;
  Vec3 v_real;
  InTouchedFrame(world, o.first_contact_states.at(0).contact.static_object, o.first_contact_real,
                 o.first_contact_velocity_q, &c_real, &v_real);
  std::string d = planning::CheckObservedMotion(ev, v, w.situation, c_real, v_real);
  if (!d.empty()) {
    const double rho = ev.bounds().rho_mm_per_rad;
    d += "; c - c_real " + V3({v.c.x - c_real.x, v.c.y - c_real.y, rho * (v.c.phi - c_real.phi)}) + ", v_real " +
         V3(v_real);
    // Condition 2 (error-corrective) is the seed's nominal condition, not an outer bound
    // (docs/EVALUATION.md): reported apart, never hidden.
    if (d.rfind(kErrorNotReduced, 0) == 0) {
      *error_disagreement = d;
      d.clear();
    }
    if (!d.empty()) return d;
  }
  if (o.first_contact_kind == sim::MotionKind::kJammed) return "jammed";
  for (const planning::ContactVerdict& c : s.contacts) {
    if (c.region.leaves > 0 || c.region.mode == uncertainty::ContactMode::kStick) continue;
    for (size_t k = 0; k < w.contacts.size(); ++k)
      if (w.contacts[k] == c.contact && o.first_contact_states[k].mode == sim::ContactState::Mode::kSticking)
        return ev.index().contacts()[c.contact].label + ": predicted " + uncertainty::ContactModeName(c.region.mode) +
               ", observed sticking";
  }
  return "";
}

}  // namespace

std::string Contradiction(const ConfigurationVerdict& v, const WorldCheck& w) {
  // The contact identification is an outer bound whatever the label: counted before the label's
  // promise is asked for.
  if (w.kind == WorldCheck::Kind::kOutsideModel)
    return "the contact that occurred is not in C of the configuration where it occurred";
  if (v.label == Label::kAmbiguous) return "";
  if (w.kind != WorldCheck::Kind::kInCompatible && w.kind != WorldCheck::Kind::kBeyond) return "";
  if (!w.motion_disagreement.empty()) return w.motion_disagreement;
  if (v.label == Label::kGuarded && w.judged_force && !w.reaction_in_cone)
    return "the reaction lies outside the situation's reaction cone";
  if (v.label == Label::kGuarded && w.judged_force && !w.identified)
    return "the sensed force does not identify the contact";
  return "";
}

namespace {

// The loaded contacts of the first loaded period, as index contacts (sorted; -1: unknown to the
// model), their labels and states in the same order.
bool MapContacts(const Evaluator& ev, const io::TaskModel& task, WorldCheck* w) {
  const sim::MotionOutcome& o = w->outcome;
  std::vector<std::pair<int, size_t>> order;  // index contact, position in first_contact_states
  bool unknown = false;
  for (size_t k = 0; k < o.first_contact_states.size(); ++k) {
    int i = IndexContactOf(ev, task, o.first_contact_states[k].contact);
    unknown = unknown || i < 0;
    order.push_back({i, k});
  }
  std::sort(order.begin(), order.end());
  std::vector<sim::ContactState> states;
  for (const auto& [i, k] : order) {
    w->contacts.push_back(i);
    const sim::Contact& c = o.first_contact_states[k].contact;
    w->contact_labels.push_back(
        i >= 0 ? ev.index().contacts()[i].label
               : SimLabel(c, c.type == sim::Contact::Type::kA ? c.manipulated_edge : c.static_edge));
    states.push_back(o.first_contact_states[k]);
  }
  w->outcome.first_contact_states = states;
  return !unknown;
}

// Judges the contact against the verdict v that covers the configuration where it occurred.
void Classify(const Evaluator& ev, const ConfigurationVerdict& v, const sim::World& world, bool known, bool at_c_o,
              WorldCheck* w) {
  w->situation = known ? SituationIndex(v, w->contacts) : -1;
  if (w->situation < 0) {
    w->kind = WorldCheck::Kind::kOutsideModel;
    return;
  }
  w->kind = at_c_o ? WorldCheck::Kind::kInCompatible : WorldCheck::Kind::kBeyond;
  w->judged_compliant = v.situations[w->situation].evaluated && v.situations[w->situation].compliant();
  JudgeForce(ev, v, w->outcome, ev.bounds().rho_mm_per_rad, w);
  w->motion_disagreement = JudgeMotion(ev, v, world, w->outcome, *w, &w->error_disagreement);
}

// Pairs of worlds that force sensing cannot tell apart although their contacts are situations not
// related by inclusion (SimulationCheck::confusable_pairs).
void FindConfusablePairs(const uncertainty::Bounds& b, SimulationCheck* s) {
  auto related = [](std::vector<int> a, std::vector<int> c) {
    std::sort(a.begin(), a.end());
    std::sort(c.begin(), c.end());
    return std::includes(a.begin(), a.end(), c.begin(), c.end()) ||
           std::includes(c.begin(), c.end(), a.begin(), a.end());
  };
  const double df = 2 * b.eps_f_n, dtau = 2 * b.eps_tau_nmm / b.rho_mm_per_rad;
  for (size_t i = 0; i < s->checks.size(); ++i)
    for (size_t j = i + 1; j < s->checks.size(); ++j) {
      const WorldCheck &a = s->checks[i], &c = s->checks[j];
      if (!a.judged_force || !c.judged_force || related(a.contacts, c.contacts)) continue;
      const Vec3 &fa = a.sensed_noise_free, &fc = c.sensed_noise_free;
      if (std::fabs(fa[0] - fc[0]) > df || std::fabs(fa[1] - fc[1]) > df || std::fabs(fa[2] - fc[2]) > dtau) continue;
      if (s->confusable_pairs++ == 0) s->confusable_a = static_cast<int>(i), s->confusable_b = static_cast<int>(j);
    }
}

}  // namespace

const char* WorldKindName(WorldCheck::Kind k) {
  switch (k) {
    case WorldCheck::Kind::kUnrealizable:
      return "unrealizable";
    case WorldCheck::Kind::kNoContact:
      return "no-contact";
    case WorldCheck::Kind::kInCompatible:
      return "contact-in-C";
    case WorldCheck::Kind::kBeyond:
      return "contact-beyond-c_o";
    case WorldCheck::Kind::kOutsideModel:
      return "contact-outside-model";
  }
  return "?";
}

int IndexContactOf(const Evaluator& ev, const io::TaskModel& task, const sim::Contact& c) {
  const bool a = c.type == sim::Contact::Type::kA;
  int edge = a ? c.manipulated_edge : c.static_edge;
  const size_t n = a ? task.manipulated.ring.size() : task.statics.at(c.static_object).ring.size();
  // A collinear vertex takes no part in contacts: the model's edge starts further back.
  for (size_t back = 0; back < n; ++back) {
    int k = FindLabel(ev, SimLabel(c, edge));
    if (k >= 0) return k;
    edge = (edge + static_cast<int>(n) - 1) % static_cast<int>(n);
  }
  return -1;
}

WorldCheck CheckWorld(const Evaluator& ev, const io::TaskModel& task, const ConfigurationVerdict& v,
                      const sim::World& world, const SimCheckOptions& options) {
  WorldCheck w;
  w.seed = world.seed;
  sim::SimulateOptions so;
  so.back_off = true;
  so.max_back_off_mm = options.max_back_off_mm;
  w.outcome = sim::SimulateCommandedMotion(world, {v.c.x, v.c.y, v.c.phi}, v.v_t, options.horizon_s, so);
  const sim::MotionOutcome& o = w.outcome;
  if (o.status != sim::MotionOutcome::Status::kSimulated) {
    w.kind = WorldCheck::Kind::kUnrealizable;
    return w;
  }
  if (!o.contact_occurred) {
    w.kind = WorldCheck::Kind::kNoContact;
    return w;
  }
  // The observed configuration at the first contact (the world's sensing offset added back). A
  // verdict covers its configuration to the spacing of Arc-Evaluation; a contact further away is
  // judged by the verdict at the configuration where it occurred (docs/EVALUATION.md).
  w.c_1 = ConfigOf(sim::Observed(world, o.first_contact_real));
  const double rho = ev.bounds().rho_mm_per_rad;
  const Vec3 d = {w.c_1.x - v.c.x, w.c_1.y - v.c.y, rho * (w.c_1.phi - v.c.phi)};
  const bool at_c_o = Norm(d) <= planning::ArcSpacing(ev.bounds());
  const bool known = MapContacts(ev, task, &w);
  ConfigurationVerdict v_1;
  if (!at_c_o) v_1 = ev.ConfigurationEvaluation(w.c_1, v.v_t, {}, /*full=*/true);
  const ConfigurationVerdict& judged = at_c_o ? v : v_1;
  w.judged_label = judged.label;
  Classify(ev, judged, world, known, at_c_o, &w);
  // The error in the touched object's nominal frame (InTouchedFrame).
  if (!o.first_contact_states.empty()) {
    const int object = o.first_contact_states.front().contact.static_object;
    Configuration first, end;
    Vec3 unused;
    InTouchedFrame(world, object, o.first_contact_real, {0, 0, 0}, &first, &unused);
    InTouchedFrame(world, object, o.real_end, {0, 0, 0}, &end, &unused);
    w.error_first_mm = ErrorAt(v, first, rho);
    w.error_end_mm = ErrorAt(v, end, rho);
  }
  w.error_shrank = w.error_end_mm < w.error_first_mm;
  MeasureGoal(world, ev.bounds().eps_pr_mm, ev.bounds().eps_phir_rad, &w);
  if (w.goal_measured)
    w.ended_touching_goal = io::TouchesEveryEdge(geometry::Place(w.outcome.real_end, world.manipulated), world.statics,
                                                 io::GoalEdges(task), io::kGoalEdgeTouchMm);
  w.contradiction = Contradiction(judged, w);
  return w;
}

void MeasureGoal(const sim::World& world, double eps_pr_mm, double eps_phir_rad, WorldCheck* w) {
  if (!world.goal_in_contact || world.status != sim::WorldStatus::kFeasible) return;
  const geometry::Pose& end = w->outcome.real_end;
  w->goal_measured = true;
  w->goal_distance_mm = std::hypot(end.x - world.goal.x, end.y - world.goal.y);
  w->goal_dphi_rad = std::fabs(std::remainder(end.phi_rad - world.goal.phi_rad, 2 * M_PI));
  w->ended_at_goal = w->goal_distance_mm <= eps_pr_mm && w->goal_dphi_rad <= eps_phir_rad;
  w->ended_stopped = w->outcome.final_kind == sim::MotionKind::kJammed;
}

SimulationCheck CheckBySimulation(const Evaluator& ev, const io::TaskModel& task, const ConfigurationVerdict& v,
                                  int worlds, std::uint64_t seed, const SimCheckOptions& options) {
  auto judged_promise = [](const WorldCheck& w) { return w.judged_label != Label::kAmbiguous; };
  // The worlds are drawn inside the bounds the evaluation used (--uncertainty-scale included).
  io::TaskModel within = task;
  const uncertainty::Bounds& b = ev.bounds();
  within.eps_pr_mm = b.eps_pr_mm;
  within.eps_phir_rad = b.eps_phir_rad;
  within.deviation = b.statics.model;
  within.eps_s_mm = b.statics.eps_mm;
  within.theta_s_rad = b.statics.theta_rad;
  within.sigma_s_mm = b.statics.sigma_mm;
  within.eps_m_mm = b.manipulated.eps_mm;
  within.theta_m_rad = b.manipulated.theta_rad;
  within.sigma_m_mm = b.manipulated.sigma_mm;
  within.friction.mu_min = b.mu_min;
  within.friction.mu_max = b.mu_max;
  within.eps_f_n = b.eps_f_n;
  within.eps_tau_nmm = b.eps_tau_nmm;
  SimulationCheck s;
  s.label = v.label;
  s.target = worlds;
  s.max_draws = options.max_draws > 0 ? options.max_draws : kDrawsPerJudgedWorld * worlds;
  sim::SampleOptions sample;
  sample.shape_errors = options.shape_errors;
  sample.only = options.only;
  for (int k = 0; k < s.max_draws && s.judged < s.target; ++k) {
    sim::World world = sim::SampleWorld(within, sim::DeriveSeed(seed, static_cast<std::uint64_t>(k)), sample);
    ++s.worlds;
    // A world whose goal is not free or not a contact is a world of the bounds: the verdict speaks
    // for it. With keep_goal_not_contact a contact goal that no longer touches is measured too (with
    // shape errors its goal is the nominal one: no rigid part carries it).
    const bool goal_infeasible =
        world.status == sim::WorldStatus::kGoalNotFree || world.status == sim::WorldStatus::kGoalNotContact;
    const bool measure_goal =
        !goal_infeasible || (options.keep_goal_not_contact && world.status == sim::WorldStatus::kGoalNotContact);
    if (goal_infeasible) world.status = sim::WorldStatus::kFeasible;
    WorldCheck w = CheckWorld(ev, task, v, world, options);
    if (!measure_goal) w.goal_measured = w.ended_at_goal = w.ended_stopped = w.ended_touching_goal = false;
    s.judged += w.kind != WorldCheck::Kind::kUnrealizable;
    s.goal_infeasible += goal_infeasible && w.kind != WorldCheck::Kind::kUnrealizable;
    ++s.count[static_cast<int>(w.kind)];
    s.backed_off += w.outcome.backed_off_mm > 0;
    s.judged_force += w.judged_force;
    s.identified += w.judged_force && w.identified;
    s.error_shrank += w.kind == WorldCheck::Kind::kInCompatible && w.error_shrank;
    s.contradictions += !w.contradiction.empty();
    s.error_not_reduced += judged_promise(w) && !w.error_disagreement.empty();
    const bool contact = w.kind != WorldCheck::Kind::kUnrealizable && w.kind != WorldCheck::Kind::kNoContact;
    s.stopped += contact && w.goal_measured && w.ended_stopped;
    s.stopped_at_goal += contact && w.goal_measured && w.ended_stopped && w.ended_at_goal;
    s.stopped_touching_goal += contact && w.goal_measured && w.ended_stopped && w.ended_touching_goal;
    s.checks.push_back(std::move(w));
  }
  FindConfusablePairs(ev.bounds(), &s);
  return s;
}

namespace {

std::string Fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::isfinite(x) ? x : 0.0);
  return buf;
}
std::string V3(const Vec3& v) { return "(" + Fmt(v[0]) + ", " + Fmt(v[1]) + ", " + Fmt(v[2]) + ")"; }
std::string J3(const Vec3& v) { return "[" + Fmt(v[0]) + ", " + Fmt(v[1]) + ", " + Fmt(v[2]) + "]"; }
std::string Labels(const WorldCheck& w) {
  std::string out;
  for (size_t k = 0; k < w.contact_labels.size(); ++k) out += (k ? ", " : "") + w.contact_labels[k];
  return w.contact_labels.size() == 1 ? out : "{" + out + "}";
}
std::string Verdict(const SimulationCheck& s) {
  if (s.label == Label::kAmbiguous)
    return s.confirms() ? "no promise (AMBIGUOUS)" : "CONTRADICTS the model (a contact outside it, AMBIGUOUS)";
  return s.confirms() ? "confirms the verdict" : "CONTRADICTS the verdict";
}

}  // namespace

std::string SimulationText(const Evaluator& ev, const SimulationCheck& s) {
  (void)ev;
  std::string out = "simulation: " + std::to_string(s.judged) + " worlds judged of " + std::to_string(s.worlds) +
                    " drawn (target " + std::to_string(s.target) + ", at most " + std::to_string(s.max_draws) +
                    " draws; " + std::to_string(s.goal_infeasible) +
                    " judged with their goal not free or not a contact): ";
  for (int k = 0; k < 5; ++k)
    out +=
        std::string(k ? ", " : "") + WorldKindName(static_cast<WorldCheck::Kind>(k)) + " " + std::to_string(s.count[k]);
  out += "; backed off " + std::to_string(s.backed_off) + "; identified by force " + std::to_string(s.identified) +
         " of " + std::to_string(s.judged_force) + "; error shrank " + std::to_string(s.error_shrank) + " of " +
         std::to_string(s.count[static_cast<int>(WorldCheck::Kind::kInCompatible)]) + "\n";
  for (const WorldCheck& w : s.checks) {
    if (w.kind == WorldCheck::Kind::kNoContact || w.kind == WorldCheck::Kind::kUnrealizable) continue;
    out += "  world " + std::to_string(w.seed) + ": " + WorldKindName(w.kind) + " " + Labels(w);
    if (w.situation >= 0) out += " [" + std::to_string(w.situation) + "]";
    if (w.kind == WorldCheck::Kind::kBeyond)
      out +=
          " (at " + V3({w.c_1.x, w.c_1.y, w.c_1.phi * 180 / M_PI}) + ": " + planning::LabelName(w.judged_label) + ")";
    out += std::string(" ") + sim::MotionKindName(w.outcome.first_contact_kind) + " v_o " +
           V3(w.outcome.first_contact_velocity_q) + ", error " + Fmt(w.error_first_mm) + " -> " + Fmt(w.error_end_mm) +
           " mm";
    if (w.judged_force) out += w.identified ? ", identified" : ", NOT identified";
    if (w.goal_measured)
      out += std::string("; ended ") + (w.ended_stopped ? "stopped " : "moving ") + Fmt(w.goal_distance_mm) + " mm, " +
             Fmt(w.goal_dphi_rad * 180 / M_PI) + " deg from the world's goal (" +
             (w.ended_at_goal ? "inside" : "OUTSIDE") + " the goal domain, " +
             (w.ended_touching_goal ? "touching" : "NOT touching") + " every goal edge)";
    if (!w.contradiction.empty()) out += "; CONTRADICTION: " + w.contradiction;
    if (!w.error_disagreement.empty()) out += "; error not reduced (condition 2 is nominal): " + w.error_disagreement;
    out += "\n";
  }
  if (s.confusable_pairs > 0) {
    const WorldCheck &a = s.checks[s.confusable_a], &c = s.checks[s.confusable_b];
    out += "force sensing cannot tell apart " + std::to_string(s.confusable_pairs) + " pairs of worlds, e.g. world " +
           std::to_string(a.seed) + " " + Labels(a) + " sensing " + V3(a.sensed_noise_free) + " and world " +
           std::to_string(c.seed) + " " + Labels(c) + " sensing " + V3(c.sensed_noise_free) +
           " (q: N, N, N mm / rho)\n";
  }
  if (s.stopped > 0)
    out += "stopped at the end: " + std::to_string(s.stopped) + " contact worlds, " +
           std::to_string(s.stopped_at_goal) +
           " of them inside the goal domain (eps_pr, eps_phir of the world's goal), " +
           std::to_string(s.stopped_touching_goal) + " touching every goal edge\n";
  out += "simulation " + Verdict(s) + " (" + std::to_string(s.contradictions) +
         " contradictions; error not reduced in " + std::to_string(s.error_not_reduced) +
         " worlds, condition 2 is nominal" +
         (s.judged < s.target ? "; only " + std::to_string(s.judged) + " of " + std::to_string(s.target) +
                                    " worlds judged in " + std::to_string(s.worlds) + " draws"
                              : "") +
         ")\n";
  return out;
}

std::string SimulationJson(const Evaluator& ev, const SimulationCheck& s) {
  (void)ev;
  std::string out = "{\"worlds\": " + std::to_string(s.worlds) + ", \"judged\": " + std::to_string(s.judged) +
                    ", \"target\": " + std::to_string(s.target) + ", \"max_draws\": " + std::to_string(s.max_draws) +
                    ", \"goal_infeasible\": " + std::to_string(s.goal_infeasible) + ", \"counts\": {";
  for (int k = 0; k < 5; ++k)
    out += std::string(k ? ", " : "") + planning::JsonQuote(WorldKindName(static_cast<WorldCheck::Kind>(k))) + ": " +
           std::to_string(s.count[k]);
  out += "}, \"backed_off\": " + std::to_string(s.backed_off) + ", \"identified\": " + std::to_string(s.identified) +
         ", \"judged_force\": " + std::to_string(s.judged_force) +
         ", \"error_shrank\": " + std::to_string(s.error_shrank) +
         ", \"contradictions\": " + std::to_string(s.contradictions) +
         ", \"error_not_reduced\": " + std::to_string(s.error_not_reduced) +
         ", \"confusable_pairs\": " + std::to_string(s.confusable_pairs) +
         ", \"stopped\": " + std::to_string(s.stopped) + ", \"stopped_at_goal\": " + std::to_string(s.stopped_at_goal) +
         ", \"stopped_touching_goal\": " + std::to_string(s.stopped_touching_goal) + ", \"confirms\": " +
         (s.label == Label::kAmbiguous && s.confirms() ? "null" : (s.confirms() ? "true" : "false")) +
         ", \"results\": [";
  for (size_t k = 0; k < s.checks.size(); ++k) {
    const WorldCheck& w = s.checks[k];
    out += std::string(k ? ", " : "") + "{\"seed\": " + std::to_string(w.seed) +
           ", \"kind\": " + planning::JsonQuote(WorldKindName(w.kind)) +
           ", \"backed_off_mm\": " + Fmt(w.outcome.backed_off_mm) + ", \"contacts\": [";
    for (size_t c = 0; c < w.contact_labels.size(); ++c)
      out += std::string(c ? ", " : "") + planning::JsonQuote(w.contact_labels[c]);
    out += "], \"situation\": " + std::to_string(w.situation) +
           ", \"first_motion\": " + planning::JsonQuote(sim::MotionKindName(w.outcome.first_contact_kind)) +
           ", \"first_velocity_q\": " + J3(w.outcome.first_contact_velocity_q) +
           ", \"final_motion\": " + planning::JsonQuote(sim::MotionKindName(w.outcome.final_kind)) +
           ", \"mean_velocity_q\": " + J3(w.outcome.mean_velocity_q) +
           ", \"error_first_mm\": " + Fmt(w.error_first_mm) + ", \"error_end_mm\": " + Fmt(w.error_end_mm) +
           ", \"error_shrank\": " + (w.error_shrank ? "true" : "false") +
           ", \"c_1\": " + J3({w.c_1.x, w.c_1.y, w.c_1.phi}) +
           ", \"reaction_q\": " + J3(w.outcome.first_contact_reaction_q) +
           ", \"reaction_in_cone\": " + (w.reaction_in_cone ? "true" : "false") +
           ", \"force_judged\": " + (w.judged_force ? "true" : "false") +
           ", \"identified\": " + (w.identified ? "true" : "false") +
           ", \"contradiction\": " + planning::JsonQuote(w.contradiction) +
           ", \"error_not_reduced\": " + planning::JsonQuote(w.error_disagreement);
    if (w.goal_measured)
      out += std::string(", \"goal\": {\"distance_mm\": ") + Fmt(w.goal_distance_mm) +
             ", \"dphi_deg\": " + Fmt(w.goal_dphi_rad * 180 / M_PI) +
             ", \"stopped\": " + (w.ended_stopped ? "true" : "false") +
             ", \"inside\": " + (w.ended_at_goal ? "true" : "false") +
             ", \"touching\": " + (w.ended_touching_goal ? "true" : "false") + "}";
    out += "}";
  }
  return out + "]}";
}

}  // namespace fmp::simcheck
