#include "simcheck/sweep.h"

#include <cmath>
#include <cstdio>

#include "sim/random.h"

namespace fmp::simcheck {
namespace {

using planning::Configuration;
using Vec3 = std::array<double, 3>;

constexpr int kTries = 50;  // draws per configuration before giving up on one

Vec3 Scaled(const Vec3& v, double speed) {
  double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return n > 0 ? Vec3{speed * v[0] / n, speed * v[1] / n, speed * v[2] / n} : Vec3{speed, 0, 0};
}

Vec3 RandomDirection(sim::Prng& prng) {
  for (;;) {
    Vec3 v = {prng.Uniform(-1, 1), prng.Uniform(-1, 1), prng.Uniform(-1, 1)};
    double n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (n2 > 1e-6 && n2 <= 1) return v;
  }
}

bool Admissible(const io::TaskModel& task, const Configuration& c) {
  if (c.x < task.x_min || c.x > task.x_max || c.y < task.y_min || c.y > task.y_max) return false;
  if (!task.full_circle && (c.phi < task.phi_min || c.phi > task.phi_max)) return false;
  return io::CheckPlacementExact(task, {c.x, c.y, c.phi}).state != io::PlacementCheck::State::kPenetrating;
}

// Near a static feature: a random basic contact, a nominal contact configuration of it at a random
// orientation, displaced within the contact's uncertainty radius; the command along its tangent
// (either way, pressing a little), straight into it, or random.
bool NearContact(const io::TaskModel& task, const planning::Evaluator& ev, sim::Prng& prng, Configuration* c, Vec3* v) {
  const auto& contacts = ev.index().contacts();
  if (contacts.empty()) return false;
  const double speed = ev.bounds().nominal_speed_mm_s;
  int k = static_cast<int>(prng.Uniform01() * contacts.size()) % static_cast<int>(contacts.size());
  double phi_lo = task.full_circle ? -M_PI : task.phi_min, phi_hi = task.full_circle ? M_PI : task.phi_max;
  double phi = prng.Uniform01() < 0.5 ? prng.Uniform(phi_lo, phi_hi) : std::clamp(0.0, phi_lo, phi_hi);
  Configuration p = {prng.Uniform(task.x_min, task.x_max), prng.Uniform(task.y_min, task.y_max), phi};
  Configuration c_A = ev.index().NearestContactConfiguration(k, p);
  double R = ev.index().Radius(k);
  geometry::Vec2 d = prng.InDisk(R);
  *c = {c_A.x + d.x, c_A.y + d.y, c_A.phi + prng.Uniform(-1, 1) * ev.bounds().eps_phir_rad};
  if (!Admissible(task, *c)) return false;
  uncertainty::DamperContact dc = ev.DamperContactAt(k, c_A, 0);
  double u = prng.Uniform01();
  if (u < 1.0 / 3) {
    double side = prng.Uniform01() < 0.5 ? -1 : 1, press = prng.Uniform(0, 0.5);
    *v = Scaled({side * dc.T[0] - press * dc.N[0], side * dc.T[1] - press * dc.N[1], side * dc.T[2] - press * dc.N[2]},
                speed);
  } else if (u < 2.0 / 3) {
    *v = Scaled({-dc.N[0], -dc.N[1], -dc.N[2]}, speed);
  } else {
    *v = Scaled(RandomDirection(prng), speed);
  }
  return true;
}

// On a free arc of a plan: the command along its tangent, or random.
bool OnArc(const io::TaskModel& task, const planning::Evaluator& ev, const FreeArc& a, sim::Prng& prng,
           Configuration* c, Vec3* v) {
  const double rho = ev.bounds().rho_mm_per_rad, s = prng.Uniform01();
  *c = {a.from.x + s * (a.to.x - a.from.x), a.from.y + s * (a.to.y - a.from.y),
        a.from.phi + s * (a.to.phi - a.from.phi)};
  if (!Admissible(task, *c)) return false;
  Vec3 t = {a.to.x - a.from.x, a.to.y - a.from.y, rho * (a.to.phi - a.from.phi)};
  *v = Scaled(prng.Uniform01() < 0.7 ? t : RandomDirection(prng), ev.bounds().nominal_speed_mm_s);
  return true;
}

// The motion-eval command line that reproduces world k (drawn k-th, judged j-th) of a configuration:
// its last world is that one.
std::string Line(const Configuration& c, const Vec3& v, double rho, std::uint64_t seed, int k, int j) {
  char buf[360];
  std::snprintf(
      buf, sizeof buf,
      "--config %.17g,%.17g,%.17g --velocity %.17g,%.17g,%.17g --simulate %d --max-draws %d --seed %llu: ", c.x, c.y,
      c.phi * 180 / M_PI, v[0], v[1], v[2] / rho * 180 / M_PI, j, k + 1, static_cast<unsigned long long>(seed));
  return buf;
}

}  // namespace

SweepResult Sweep(const io::TaskModel& task, const planning::Evaluator& ev, const SweepOptions& options) {
  SweepResult r;
  for (int i = 0; i < options.configurations; ++i) {
    sim::Prng prng(sim::DeriveSeed(options.seed, static_cast<std::uint64_t>(i)));
    Configuration c;
    Vec3 v;
    bool found = false;
    for (int t = 0; t < kTries && !found; ++t) {
      if (!options.arcs.empty() && prng.Uniform01() < options.arc_fraction) {
        const FreeArc& a =
            options.arcs[static_cast<size_t>(prng.Uniform01() * options.arcs.size()) % options.arcs.size()];
        found = OnArc(task, ev, a, prng, &c, &v);
      } else {
        found = NearContact(task, ev, prng, &c, &v);
      }
    }
    if (!found) continue;
    planning::ConfigurationVerdict verdict = ev.ConfigurationEvaluation(c, v, {}, /*full=*/true);
    std::uint64_t world_seed = sim::DeriveSeed(options.seed, 1000000 + static_cast<std::uint64_t>(i));
    SimulationCheck s = CheckBySimulation(ev, task, verdict, options.worlds, world_seed, options.check);
    ++r.configurations;
    r.worlds += s.worlds;
    r.judged += s.judged;
    r.goal_infeasible += s.goal_infeasible;
    r.short_of_target += s.judged < s.target;
    ++r.by_label[static_cast<int>(verdict.label)];
    r.contradicted_by_label[static_cast<int>(verdict.label)] += !s.confirms();
    for (int k = 0; k < 5; ++k) r.kinds[k] += s.count[k];
    r.identified += s.identified;
    r.judged_force += s.judged_force;
    int judged = 0;
    for (size_t k = 0; k < s.checks.size(); ++k) {
      const WorldCheck& w = s.checks[k];
      judged += w.kind != WorldCheck::Kind::kUnrealizable;
      if (w.kind == WorldCheck::Kind::kInCompatible || w.kind == WorldCheck::Kind::kBeyond)
        ++r.contact_worlds_judged_by[static_cast<int>(w.judged_label)];
      if (w.situation >= 0 && w.judged_label != planning::Label::kAmbiguous && w.judged_compliant)
        ++r.compliant_contact_worlds;
      if (!w.error_disagreement.empty() && w.judged_label != planning::Label::kAmbiguous)
        r.error_not_reduced.push_back(planning::LabelName(w.judged_label) + " " +
                                      Line(c, v, ev.bounds().rho_mm_per_rad, world_seed, static_cast<int>(k), judged) +
                                      w.error_disagreement);
      if (!s.checks[k].contradiction.empty())
        r.contradictions.push_back(planning::LabelName(w.judged_label) + " " +
                                   Line(c, v, ev.bounds().rho_mm_per_rad, world_seed, static_cast<int>(k), judged) +
                                   s.checks[k].contradiction);
    }
  }
  return r;
}

std::string SweepText(const std::string& name, const SweepResult& r) {
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "%s: configurations %d (COMPLIANT %d, GUARDED %d, AMBIGUOUS %d), worlds judged %ld of %ld drawn (%ld with "
      "the goal not free or not a contact; %d configurations short of their target): no contact %ld, "
      "contact in C %ld, beyond c_o %ld, outside the model %ld, unrealizable %ld; contact worlds judged by "
      "COMPLIANT %ld, GUARDED %ld, AMBIGUOUS %ld; identified %ld of %ld, "
      "contradicted configurations: COMPLIANT %d, GUARDED %d, AMBIGUOUS %d; contradicting worlds %zu; error not "
      "reduced in %zu "
      "of %ld worlds at a compliant situation\n",
      name.c_str(), r.configurations, r.by_label[0], r.by_label[1], r.by_label[2], r.judged, r.worlds,
      r.goal_infeasible, r.short_of_target, r.kinds[1], r.kinds[2], r.kinds[3], r.kinds[4], r.kinds[0],
      r.contact_worlds_judged_by[0], r.contact_worlds_judged_by[1], r.contact_worlds_judged_by[2], r.identified,
      r.judged_force, r.contradicted_by_label[0], r.contradicted_by_label[1], r.contradicted_by_label[2],
      r.contradictions.size(), r.error_not_reduced.size(), r.compliant_contact_worlds);
  return buf;
}

}  // namespace fmp::simcheck
