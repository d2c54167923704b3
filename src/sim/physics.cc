#include "sim/physics.h"

#include <Eigen/Dense>
#include <cmath>

#include "sim/lcp.h"
#include "sim/tolerances.h"

namespace fmp::sim {
namespace {

using geometry::Pose;

Eigen::Vector3d E(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 V(const Eigen::Vector3d& v) { return {v(0), v(1), v(2)}; }

// |a - b| <= tol |a| (the generalized normals and tangents have |.| >= 1).
bool Close(const Vec3& a, const Vec3& b, double tol) {
  double d = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  return d <= tol * std::hypot(a[0], a[1], a[2]);
}

double Speed(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// An upper bound of the speed of any point of M (mm/s) under v in q.
double PointSpeedBound(const Scene& s, const Vec3& v) {
  return std::hypot(v[0], v[1]) + std::fabs(v[2] / s.rho_mm_per_rad) * s.m_radius_mm;
}

// Whether x = sum a_i g_i with a_i >= 0 for some one, two or three of the generators g
// (Caratheodory in R^3), up to tol relative to |x|.
bool InConeOf(const std::vector<Eigen::Vector3d>& g, const Eigen::Vector3d& x, double tol) {
  const int n = static_cast<int>(g.size());
  auto fits = [&](const Eigen::MatrixXd& cols) {
    Eigen::VectorXd a = cols.colPivHouseholderQr().solve(x);
    return a.minCoeff() >= -tol && (cols * a - x).norm() <= tol * x.norm();
  };
  for (int i = 0; i < n; ++i) {
    if (fits(g[i])) return true;
    for (int j = i + 1; j < n; ++j) {
      Eigen::MatrixXd two(3, 2);
      two << g[i], g[j];
      if (fits(two)) return true;
      for (int k = j + 1; k < n; ++k) {
        Eigen::Matrix3d three;
        three << g[i], g[j], g[k];
        if (std::fabs(three.determinant()) > kConeBasisDeterminant && fits(three)) return true;
      }
    }
  }
  return false;
}

// Wedging: the cone spanned by the loaded contacts' edges N +- mu T contains a line, i.e. some
// edge's opposite lies in the cone of the others.
bool Wedged(const std::vector<ContactState>& contacts, double mu) {
  std::vector<Eigen::Vector3d> edges;
  for (const ContactState& s : contacts) {
    if (s.mode == ContactState::Mode::kSeparating) continue;
    edges.push_back(E(s.contact.N) + mu * E(s.contact.T));
    edges.push_back(E(s.contact.N) - mu * E(s.contact.T));
  }
  for (size_t k = 0; k < edges.size(); ++k) {
    std::vector<Eigen::Vector3d> others = edges;
    others.erase(others.begin() + k);
    if (InConeOf(others, -edges[k], kConeMembership)) return true;
  }
  return false;
}

}  // namespace

bool IsWedged(const Response& response, double mu) {
  return response.kind == MotionKind::kJammed && Wedged(response.contacts, mu);
}

const char* ContactModeName(ContactState::Mode m) {
  switch (m) {
    case ContactState::Mode::kSeparating:
      return "separating";
    case ContactState::Mode::kSticking:
      return "sticking";
    case ContactState::Mode::kSlidingPositive:
      return "sliding+";
    case ContactState::Mode::kSlidingNegative:
      return "sliding-";
  }
  return "?";
}

const char* MotionKindName(MotionKind k) {
  switch (k) {
    case MotionKind::kFree:
      return "free";
    case MotionKind::kSliding:
      return "sliding";
    case MotionKind::kPivoting:
      return "pivoting";
    case MotionKind::kJammed:
      return "jammed";
  }
  return "?";
}

Vec3 ToQ(const std::array<double, 3>& v, double rho) { return {v[0], v[1], rho * v[2]}; }
std::array<double, 3> FromQ(const Vec3& v, double rho) { return {v[0], v[1], v[2] / rho}; }

Pose ScrewMotion(const Pose& pose, const Vec3& v, double rho, double h) {
  double w = v[2] / rho, theta = w * h;
  // p' = p + h [ (sin th / th) v + ((1 - cos th) / th) z x v ], by series near th = 0.
  double a, b;
  if (std::fabs(theta) < kScrewSeriesRad) {
    a = 1 - theta * theta / 6;
    b = theta / 2 - theta * theta * theta / 24;
  } else {
    a = std::sin(theta) / theta;
    b = (1 - std::cos(theta)) / theta;
  }
  return {pose.x + h * (a * v[0] - b * v[1]), pose.y + h * (a * v[1] + b * v[0]), pose.phi_rad + theta};
}

QuasiStatic::QuasiStatic(const World& world) : QuasiStatic(Scene::Of(world), world.damping, world.mu) {}

QuasiStatic::QuasiStatic(Scene scene, Vec3 damping, double mu) : scene_(std::move(scene)), damping_(damping), mu_(mu) {}

namespace {

// The contacts of the friction LCP and their groups of one generalized tangent T.
struct ContactGroups {
  std::vector<int> used;         // the contacts in the LCP
  std::vector<int> group_of;     // each contact's group (-1: not in the LCP)
  std::vector<int> group_first;  // a contact of each group (its T)
  int m() const { return static_cast<int>(used.size()); }
  int g() const { return static_cast<int>(group_first.size()); }
};

// The contacts in the LCP (those whose N, or with the orientation held its translational part,
// repeats no earlier one's) grouped by their T.
ContactGroups GroupContacts(const std::vector<Contact>& contacts, bool held) {
  const int k = static_cast<int>(contacts.size());
  auto same_normal = [&](const Vec3& a, const Vec3& b) {
    return held ? Close({a[0], a[1], 0}, {b[0], b[1], 0}, kSameNormal) : Close(a, b, kSameNormal);
  };
  ContactGroups out;
  out.group_of.assign(k, -1);
  for (int i = 0; i < k; ++i) {
    bool repeat = false;
    for (int j : out.used) repeat = repeat || same_normal(contacts[i].N, contacts[j].N);
    if (repeat) continue;
    out.used.push_back(i);
    for (size_t g = 0; g < out.group_first.size() && out.group_of[i] < 0; ++g)
      if (Close(contacts[i].T, contacts[out.group_first[g]].T, kSameTangent)) out.group_of[i] = g;
    if (out.group_of[i] < 0) {
      out.group_of[i] = static_cast<int>(out.group_first.size());
      out.group_first.push_back(i);
    }
  }
  return out;
}

// The LCP w = M z + q of the grouped contacts under the command vc and the damper's inverse A,
// and the force directions G (N_i, T_g, -T_g) of its first m + 2 g unknowns.
struct FrictionLcp {
  Eigen::MatrixXd G, M;
  Eigen::VectorXd q;
};

FrictionLcp BuildFrictionLcp(const std::vector<Contact>& contacts, const ContactGroups& groups,
                             const Eigen::Vector3d& A, const Vec3& vc, double mu) {
  const int m = groups.m(), g = groups.g();
  FrictionLcp lcp;
  lcp.G.resize(3, m + 2 * g);
  for (int i = 0; i < m; ++i) lcp.G.col(i) = E(contacts[groups.used[i]].N);
  for (int j = 0; j < g; ++j) {
    lcp.G.col(m + j) = E(contacts[groups.group_first[j]].T);
    lcp.G.col(m + g + j) = -E(contacts[groups.group_first[j]].T);
  }
  const int n = m + 3 * g;
  lcp.M = Eigen::MatrixXd::Zero(n, n);
  lcp.M.topLeftCorner(m + 2 * g, m + 2 * g) = lcp.G.transpose() * A.asDiagonal() * lcp.G;
  for (int j = 0; j < g; ++j) {
    lcp.M(m + j, m + 2 * g + j) = lcp.M(m + g + j, m + 2 * g + j) = 1;
    lcp.M(m + 2 * g + j, m + j) = lcp.M(m + 2 * g + j, m + g + j) = -1;
  }
  for (int i = 0; i < m; ++i) lcp.M(m + 2 * g + groups.group_of[groups.used[i]], i) = mu;
  lcp.q = Eigen::VectorXd::Zero(n);
  lcp.q.head(m + 2 * g) = lcp.G.transpose() * E(vc);
  return lcp;
}

// Each contact's reactions, slip and mode from the LCP's solution z and the resulting velocity v
// (a loaded contact sticks or slides), and from them the motion's kind, into r.
void ClassifyContacts(const std::vector<Contact>& contacts, const ContactGroups& groups, const LcpResult& lcp,
                      const Eigen::Vector3d& v, const Vec3& vc, const Vec3& damping, bool held, Response* r) {
  const int k = static_cast<int>(contacts.size()), m = groups.m(), g = groups.g();
  std::vector<double> lambda_n(k, 0.0), group_n(g, 0.0);
  if (lcp.solved) {
    for (int i = 0; i < m; ++i) {
      lambda_n[groups.used[i]] = lcp.z(i);
      group_n[groups.group_of[groups.used[i]]] += lcp.z(i);
    }
  }
  double rest = kRestSpeed * (1 + Speed(vc));
  const Eigen::Vector3d B(damping[0], damping[1], held ? 0.0 : damping[2]);
  double load = kLoadedReaction * (1 + (B.asDiagonal() * E(vc)).norm());
  bool loaded = false, sticking = false;
  for (int i = 0; i < k; ++i) {
    ContactState s;
    s.contact = contacts[i];
    s.lambda_n = lambda_n[i];
    int gi = groups.group_of[i];
    if (lcp.solved && gi >= 0 && group_n[gi] > 0) {
      s.lambda_t = (lcp.z(m + gi) - lcp.z(m + g + gi)) * lambda_n[i] / group_n[gi];
    }
    s.slip_mm_s = E(contacts[i].T).dot(v);
    if (s.lambda_n > load) {
      loaded = true;
      if (std::fabs(s.slip_mm_s) <= rest) {
        s.mode = ContactState::Mode::kSticking;
        sticking = true;
      } else {
        s.mode = s.slip_mm_s > 0 ? ContactState::Mode::kSlidingPositive : ContactState::Mode::kSlidingNegative;
      }
    }
    r->contacts.push_back(s);
  }
  if (!loaded)
    r->kind = MotionKind::kFree;
  else if (v.norm() <= rest)
    r->kind = MotionKind::kJammed;
  else
    r->kind = sticking ? MotionKind::kPivoting : MotionKind::kSliding;
}

}  // namespace

// The planar friction LCP (physics.h). Unknowns: lambda_n per contact, and per group of contacts
// that share one generalized tangent T (the two ends of an edge-edge contact: same line, so the
// same T) lambda_+, lambda_- (the group's tangential reaction lambda_+ - lambda_- along T) and
// beta (its sliding speed):
//   w_n = N.v >= 0 _|_ lambda_n,  w_+ = T.v + beta >= 0 _|_ lambda_+,
//   w_- = -T.v + beta >= 0 _|_ lambda_-,
//   w_beta = mu sum_group lambda_n - lambda_+ - lambda_- >= 0 _|_ beta,
// with v = v_c + A (sum lambda_n N + sum_groups (lambda_+ - lambda_-) T). With one T for the
// group this is exactly the per-contact Coulomb law (every member slips at T.v); solving it per
// contact instead would leave the LCP degenerate, and near-parallel edges nearly so, which costs
// Lemke its precision. A contact whose N repeats an earlier one's (the same vertex on two
// collinear edges) adds nothing and carries no force.
Response QuasiStatic::SolveContacts(const std::vector<Contact>& contacts, const Vec3& vc, const Vec3& damping) const {
  // An infinite b_phi holds the orientation: the rotation is commanded, only x and y comply, and the
  // robot supplies any torque, so two contacts whose translational normals agree (the two ends of
  // an edge flush on a face) constrain the motion as one.
  const bool held = !std::isfinite(damping[2]);
  const Eigen::Vector3d A(1 / damping[0], 1 / damping[1], held ? 0.0 : 1 / damping[2]);
  const ContactGroups groups = GroupContacts(contacts, held);
  const FrictionLcp problem = BuildFrictionLcp(contacts, groups, A, vc, mu_);
  const LcpResult lcp = SolveLcp(problem.M, problem.q);

  Response r;
  r.solved = lcp.solved;
  Eigen::Vector3d reaction = Eigen::Vector3d::Zero();
  if (lcp.solved && problem.q.size() > 0) reaction = problem.G * lcp.z.head(problem.G.cols());
  Eigen::Vector3d v = E(vc) + A.asDiagonal() * reaction;
  if (!lcp.solved) v.setZero();
  r.velocity_q = V(v);
  r.reaction_q = V(reaction);
  r.reaction_power = reaction.dot(v);
  ClassifyContacts(contacts, groups, lcp, v, vc, damping, held, &r);
  return r;
}

Response QuasiStatic::Solve(const Pose& pose, const Vec3& commanded_q) const {
  return Solve(pose, commanded_q, damping_);
}

Response QuasiStatic::Solve(const Pose& pose, const Vec3& commanded_q, const Vec3& damping) const {
  return SolveContacts(FindContacts(scene_, pose, kContactDistanceMm), commanded_q, damping);
}

// Post-stabilisation: the loaded contacts, which the screw motion carries off their edge line at
// second order in the step (and rounding over many steps), are put back on it along the damper
// metric, dq = -A J^T (J A J^T)^+ g over their gaps g.
Pose QuasiStatic::Project(Pose pose, const std::vector<ContactState>& loaded, const Vec3& damping) const {
  if (loaded.empty()) return pose;
  Eigen::Vector3d A(1 / damping[0], 1 / damping[1], std::isfinite(damping[2]) ? 1 / damping[2] : 0.0);
  for (int pass = 0; pass < kProjectionPasses; ++pass) {
    // Every loaded contact is a row, the ones already on their line with target 0 too: moving
    // one contact onto its line must not push another off (or into the other object).
    std::vector<Contact> now;
    double worst = 0;
    for (const ContactState& s : loaded) {
      now.push_back(Reevaluate(scene_, s.contact, pose));
      worst = std::max(worst, std::fabs(now.back().gap_mm));
    }
    if (worst <= kProjectionDoneFraction * kPenetrationToleranceMm) return pose;
    Eigen::MatrixXd J(now.size(), 3);
    Eigen::VectorXd g(now.size());
    for (size_t i = 0; i < now.size(); ++i) {
      J.row(i) = E(now[i].N).transpose();
      g(i) = now[i].gap_mm;
    }
    Eigen::MatrixXd JA = J * A.asDiagonal();
    Eigen::VectorXd y = (JA * J.transpose()).completeOrthogonalDecomposition().solve(g);
    Eigen::Vector3d dq = -(JA.transpose() * y);
    pose = {pose.x + dq(0), pose.y + dq(1), pose.phi_rad + dq(2) / scene_.rho_mm_per_rad};
  }
  return pose;
}

// The motion over h: a straight line in configuration space (the robot holds its configuration
// velocity; free motion follows the planner's straight C-arcs), except while a contact sticks, when
// M turns about it: the screw about the instantaneous centre, which is that contact point, keeps
// it fixed exactly where the straight line would drift off at second order.
Pose QuasiStatic::Move(const Pose& pose, const Response& r, double h, const Vec3& damping) const {
  std::vector<ContactState> loaded;
  for (const ContactState& s : r.contacts) {
    if (s.mode != ContactState::Mode::kSeparating) loaded.push_back(s);
  }
  const Vec3& v = r.velocity_q;
  Pose next = r.kind == MotionKind::kPivoting
                  ? ScrewMotion(pose, v, scene_.rho_mm_per_rad, h)
                  : Pose{pose.x + h * v[0], pose.y + h * v[1], pose.phi_rad + h * v[2] / scene_.rho_mm_per_rad};
  return Project(next, loaded, damping);
}

Advance QuasiStatic::Run(const Pose& start, const Vec3& vc, double dt) const { return Run(start, vc, dt, damping_); }

Advance QuasiStatic::Run(const Pose& start, const Vec3& vc, double dt, const Vec3& damping) const {
  Advance out;
  out.pose = start;
  double t = 0;
  while (t < dt && out.sub_steps < kMaxSubSteps) {
    ++out.sub_steps;
    Response r = Solve(out.pose, vc, damping);
    if (!r.solved) ++out.lcp_failures;
    out.max_reaction_power = std::max(out.max_reaction_power, r.reaction_power);
    double speed = PointSpeedBound(scene_, r.velocity_q);
    double h = dt - t;
    if (speed * h <= kEventLocationMm * kRestStepFraction) {  // at rest
      t = dt;
      break;
    }
    Pose end = Move(out.pose, r, h, damping);
    double depth = PenetrationDepth(scene_, end);
    if (depth <= kPenetrationToleranceMm) {
      out.pose = end;
      out.max_depth_mm = std::max(out.max_depth_mm, depth);
      t = dt;
      break;
    }
    // A contact event: bisect for the last sub-step length that keeps within the tolerance.
    double lo = 0, hi = h;
    Pose lo_pose = out.pose;
    while (speed * (hi - lo) > kEventLocationMm) {
      double mid = 0.5 * (lo + hi);
      Pose p = Move(out.pose, r, mid, damping);
      double d = PenetrationDepth(scene_, p);
      if (d <= kPenetrationToleranceMm) {
        lo = mid, lo_pose = p;
        out.max_depth_mm = std::max(out.max_depth_mm, d);
      } else {
        hi = mid;
      }
    }
    ++out.events;
    if (lo == 0) {
      out.stalled = true;
      break;
    }
    out.pose = lo_pose;
    t += lo;
  }
  out.simulated_s = t;
  out.response = Solve(out.pose, vc, damping);
  return out;
}

}  // namespace fmp::sim
