#include "sim/simulate_motion.h"

#include <cmath>

#include "sim/contact.h"
#include "sim/simulated_robot.h"
#include "sim/tolerances.h"

namespace fmp::sim {
namespace {

using geometry::Pose;

Vec3 Q(const Pose& p, double rho) { return {p.x, p.y, rho * p.phi_rad}; }

// Distance from point c to the line start + s dir (all in q); to start for a zero direction.
double DistanceToLine(const Vec3& c, const Vec3& start, const Vec3& dir) {
  Vec3 d{c[0] - start[0], c[1] - start[1], c[2] - start[2]};
  double dd = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
  double s = dd > 0 ? (d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2]) / dd : 0;
  Vec3 e{d[0] - s * dir[0], d[1] - s * dir[1], d[2] - s * dir[2]};
  return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

bool SameContact(const Contact& a, const Contact& b) {
  return a.type == b.type && a.static_object == b.static_object && a.static_vertex == b.static_vertex &&
         a.static_edge == b.static_edge && a.manipulated_vertex == b.manipulated_vertex &&
         a.manipulated_edge == b.manipulated_edge;
}

void RecordContacts(const Response& r, double t, const std::array<double, 3>& sensed, const Pose& real,
                    MotionOutcome& out) {
  for (ContactSeen& seen : out.contacts) seen.last_mode = ContactState::Mode::kSeparating;
  for (const ContactState& s : r.contacts) {
    if (s.mode == ContactState::Mode::kSeparating) continue;
    ContactSeen* seen = nullptr;
    for (ContactSeen& c : out.contacts)
      if (SameContact(c.contact, s.contact)) seen = &c;
    if (!seen) {
      out.contacts.push_back({s.contact, t, s.mode, s.mode, 0});
      seen = &out.contacts.back();
    }
    seen->last_mode = s.mode;
    seen->max_lambda_n = std::max(seen->max_lambda_n, s.lambda_n);
  }
  if (!out.contact_occurred && r.kind != MotionKind::kFree) {
    out.contact_occurred = true;
    out.first_contact_kind = r.kind;
    out.first_contact_force = sensed;
    out.first_contact_real = real;
    out.first_contact_velocity_q = r.velocity_q;
    out.first_contact_reaction_q = r.reaction_q;
    for (const ContactState& s : r.contacts)
      if (s.mode != ContactState::Mode::kSeparating) out.first_contact_states.push_back(s);
  }
}

// The least s in (0, max] (to kEventLocationMm) at which start - s u is free, u = v_c / |v_c| in q;
// -1 when there is none.
double BackOff(const Scene& scene, const Pose& start, const Vec3& vc, double max_mm) {
  double n = std::sqrt(vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]);
  if (n == 0) return -1;
  double rho = scene.rho_mm_per_rad;
  auto at = [&](double s) {
    return Pose{start.x - s * vc[0] / n, start.y - s * vc[1] / n, start.phi_rad - s * vc[2] / (n * rho)};
  };
  auto free = [&](double s) { return PenetrationDepth(scene, at(s)) <= kPenetrationToleranceMm; };
  double hi = kEventLocationMm;
  while (!free(hi)) {
    if (hi >= max_mm) return -1;
    hi = std::min(2 * hi, max_mm);
  }
  double lo = hi / 2;
  if (free(lo)) return lo;
  while (hi - lo > kEventLocationMm) {
    double mid = 0.5 * (lo + hi);
    (free(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

const char* MotionStatusName(MotionOutcome::Status s) {
  switch (s) {
    case MotionOutcome::Status::kSimulated:
      return "simulated";
    case MotionOutcome::Status::kStartPenetrates:
      return "start-penetrates";
    case MotionOutcome::Status::kWorldInfeasible:
      return "world-infeasible";
  }
  return "?";
}

MotionOutcome SimulateCommandedMotion(const World& world, const Pose& observed, const Vec3& vc, double horizon_s,
                                      const SimulateOptions& options) {
  MotionOutcome out;
  const double rho = world.rho_mm_per_rad;
  out.real_start = out.real_end = Real(world, observed);
  out.observed_end = observed;
  if (world.status != WorldStatus::kFeasible) {
    out.status = MotionOutcome::Status::kWorldInfeasible;
    return out;
  }
  Scene scene = Scene::Of(world);
  if (PenetrationDepth(scene, out.real_start) > kPenetrationToleranceMm) {
    double s = options.back_off ? BackOff(scene, out.real_start, vc, options.max_back_off_mm) : -1;
    if (s < 0) {
      out.status = MotionOutcome::Status::kStartPenetrates;
      return out;
    }
    double n = std::sqrt(vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]);
    out.real_start = {out.real_start.x - s * vc[0] / n, out.real_start.y - s * vc[1] / n,
                      out.real_start.phi_rad - s * vc[2] / (n * rho)};
    out.backed_off_mm = s;
  }
  SimulatedRobot robot(world, out.real_start);
  Vec3 start = options.nominal_start_q.value_or(Q(observed, rho));
  Vec3 dir = options.nominal_direction_q.value_or(vc);
  out.error_start_mm = DistanceToLine(Q(Observed(world, out.real_start), rho), start, dir);
  out.periods = static_cast<int>(std::ceil(horizon_s / world.period_s - kPeriodRounding));
  std::array<double, 3> v = FromQ(vc, rho);
  for (int k = 0; k < out.periods; ++k) {
    robot.Command({v, {}});
    Measured m = robot.Read();
    const Advance& a = robot.last_advance();
    out.stalled = out.stalled || a.stalled;
    RecordContacts(a.response, m.t_s, m.force, robot.real_pose(), out);
    out.sensed_force = m.force;
    if (options.keep_trace) {
      out.trace.push_back({m.t_s, {m.config[0], m.config[1], m.config[2]}, m.force, a.response.kind});
    }
  }
  const Response& last = robot.last_advance().response;
  out.real_end = robot.real_pose();
  out.observed_end = Observed(world, out.real_end);
  out.final_kind = last.kind;
  out.final_wedged = IsWedged(last, world.mu);
  out.final_velocity_q = last.velocity_q;
  out.reaction_q = last.reaction_q;
  double w = last.velocity_q[2];
  out.rotation_sense = w > kRestSpeed ? 1 : (w < -kRestSpeed ? -1 : 0);
  double T = out.periods * world.period_s;
  Vec3 q0 = Q(out.real_start, rho), q1 = Q(out.real_end, rho);
  if (T > 0) out.mean_velocity_q = {(q1[0] - q0[0]) / T, (q1[1] - q0[1]) / T, (q1[2] - q0[2]) / T};
  out.error_end_mm = DistanceToLine(Q(out.observed_end, rho), start, dir);
  out.error_shrank =
      out.error_end_mm < out.error_start_mm || (out.error_end_mm <= kZeroErrorMm && out.error_start_mm <= kZeroErrorMm);
  out.max_depth_mm = robot.max_depth_mm();
  return out;
}

}  // namespace fmp::sim
