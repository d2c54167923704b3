#include "uncertainty/motion_region.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "uncertainty/interval.h"
#include "uncertainty/tolerances.h"

namespace fmp::uncertainty {

namespace {

using interval::DotA;
using interval::DotV;
using interval::Frame;
using interval::I;
using interval::Point;

// The deviation box.
struct Box {
  double lo[4], hi[4];  // theta, r_x, r_y, mu
};

// The damper quantities over a box for command v (see motion_region.h).
Frame FrameOver(const Box& b, double rho) {
  return interval::FrameOver(b.lo[0], b.hi[0], {b.lo[1], b.hi[1]}, {b.lo[2], b.hi[2]}, rho);
}

// The sign of f over the whole box: +1, -1, or 0 when it may be either (after splitting).
int SignOver(const std::function<I(const Box&)>& f, const Box& box, const double* scale, int depth) {
  const int sign = interval::Sign(f(box));
  if (sign != 0) return sign;
  if (depth == 0) return 0;
  int dim = 0;
  double widest = -1;
  for (int k = 0; k < 4; ++k) {
    double w = (box.hi[k] - box.lo[k]) * scale[k];
    if (w > widest) widest = w, dim = k;
  }
  if (widest <= 0) return 0;
  Box a = box, b = box;
  a.hi[dim] = b.lo[dim] = 0.5 * (box.lo[dim] + box.hi[dim]);
  int sa = SignOver(f, a, scale, depth - 1);
  if (sa == 0) return 0;
  return SignOver(f, b, scale, depth - 1) == sa ? sa : 0;
}

// The box of the deviations a contact's force range allows: (theta, r_x, r_y, mu).
Box RangeBox(const ForceRange& range, const Bounds& bounds) {
  Box box;
  box.lo[0] = range.theta0 - range.dtheta;
  box.hi[0] = range.theta0 + range.dtheta;
  box.lo[1] = range.r0.x - range.r_slack;
  box.hi[1] = range.r0.x + range.r_slack;
  box.lo[2] = range.r0.y - range.r_slack;
  box.hi[2] = range.r0.y + range.r_slack;
  box.lo[3] = bounds.mu_min;
  box.hi[3] = bounds.mu_max;
  return box;
}

// Sliding with sense s: the direction E = N - s mu T of the reaction, over the box's mu.
void SlideDirection(const Frame& f, const Box& b, double s, I* e) {
  I mu = {b.lo[3], b.hi[3]};
  for (int k = 0; k < 3; ++k) e[k] = f.N[k] - s * (mu * f.T[k]);
}

// Sticking (the contact point fixed): the rotation of v plus the accommodation of the reaction
// (lambda_n N + lambda_t T) that stops the contact point's motion.
I StickRotation(const Frame& f, const Vec3& v, const Vec3& A) {
  I nan = DotA(f.N, f.N, A), nat = DotA(f.N, f.T, A), tat = DotA(f.T, f.T, A);
  I nv = DotV(f.N, v), tv = DotV(f.T, v);
  I det = nan * tat - nat * nat;
  I ln = (Point(0) - nv * tat + tv * nat) / det, lt = (Point(0) - tv * nan + nv * nat) / det;
  return Point(v[2]) + A[2] * (ln * f.N[2] + lt * f.T[2]);
}

}  // namespace

DamperContact ContactAt(double theta, cspace::Vec2 r, double mu, double rho) {
  cspace::Vec2 n = {std::cos(theta), std::sin(theta)}, t = {-n.y, n.x};
  return {{n.x, n.y, geometry::Cross(r, n) / rho}, {t.x, t.y, geometry::Cross(r, t) / rho}, mu};
}

std::string MotionRegion::Describe() const {
  if (in_pi_t_benign())
    return "in D_pi_t (leaves, or presses and " + ContactModeName(mode) +
           (rotation_zero  ? ", no rotation)"
            : rotation > 0 ? ", rotation +)"
                           : ", rotation -)");
  if (in_pi_t()) return "in D_pi_t (presses or leaves, depending on the deviations)";
  std::string s = leaves > 0 ? "leaves" : "presses";
  if (leaves < 0)
    s += mode_known ? ", " + std::string(mode == ContactMode::kStick ? "sticks (pivots)" : ContactModeName(mode))
                    : ", in D_pi_f (slides either way or sticks, depending on the deviations)";
  if (leaves > 0 || mode_known)
    s += rotation_zero  ? ", no rotation"
         : rotation > 0 ? ", rotation +"
         : rotation < 0 ? ", rotation -"
                        : ", in D_pi_r0 (rotation either way)";
  return s;
}

MotionRegion ClassifyCommand(const ForceRange& range, const Vec3& v, const Bounds& bounds) {
  const double rho = bounds.rho_mm_per_rad;
  const Vec3 A = bounds.accommodation;
  const Box box = RangeBox(range, bounds);
  const double r = geometry::Norm(range.r0) + range.r_slack;
  const double scale[4] = {1 + r / rho, 1 / rho, 1 / rho, 1};
  const int depth = kBandSplitDepth;
  MotionRegion m;

  m.leaves = SignOver([&](const Box& b) { return DotV(FrameOver(b, rho).N, v); }, box, scale, depth);
  // The commanded rotation itself: leaving, or with the orientation held.
  const bool held = A[2] == 0;
  auto own_rotation = [&] {
    m.rotation_zero = std::fabs(v[2]) <= kSignTolerance;
    m.rotation = v[2] > kSignTolerance ? 1 : v[2] < -kSignTolerance ? -1 : 0;
  };
  if (m.leaves > 0) {
    own_rotation();
    return m;
  }
  // In D_pi_t the pressing worlds are classified too (over the whole box: a sense found there holds
  // in every world that presses).

  // Sliding with sense s: E = N - s mu T (SlideDirection), v_o = v - (N.v / N.AE) AE.
  auto denom = [&](double s) {
    return [&, s](const Box& b) {
      Frame f = FrameOver(b, rho);
      I e[3];
      SlideDirection(f, b, s, e);
      return DotA(f.N, e, A);
    };
  };
  auto slip = [&](double s) {
    return [&, s](const Box& b) {
      Frame f = FrameOver(b, rho);
      I e[3];
      SlideDirection(f, b, s, e);
      return DotV(f.T, v) - DotV(f.N, v) * DotA(f.T, e, A) / DotA(f.N, e, A);
    };
  };
  auto rot_slide = [&](double s) {
    return [&, s](const Box& b) {
      Frame f = FrameOver(b, rho);
      I e[3];
      SlideDirection(f, b, s, e);
      return Point(v[2]) - DotV(f.N, v) * (A[2] * e[2]) / DotA(f.N, e, A);
    };
  };
  auto rot_stick = [&](const Box& b) { return StickRotation(FrameOver(b, rho), v, A); };

  if (SignOver(denom(1), box, scale, depth) > 0 && SignOver(slip(1), box, scale, depth) > 0) {
    m.mode_known = true;
    m.mode = ContactMode::kSlidePositive;
    if (held)
      own_rotation();
    else
      m.rotation = SignOver(rot_slide(1), box, scale, depth);
  } else if (SignOver(denom(-1), box, scale, depth) > 0 && SignOver(slip(-1), box, scale, depth) < 0) {
    m.mode_known = true;
    m.mode = ContactMode::kSlideNegative;
    if (held)
      own_rotation();
    else
      m.rotation = SignOver(rot_slide(-1), box, scale, depth);
  } else if (SignOver(denom(1), box, scale, depth) > 0 && SignOver(denom(-1), box, scale, depth) > 0 &&
             SignOver(slip(1), box, scale, depth) < 0 && SignOver(slip(-1), box, scale, depth) > 0) {
    m.mode_known = true;
    m.mode = ContactMode::kStick;
    if (held)
      own_rotation();
    else
      m.rotation = SignOver(rot_stick, box, scale, depth);
  }
  return m;
}

}  // namespace fmp::uncertainty
