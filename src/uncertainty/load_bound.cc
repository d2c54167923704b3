#include "uncertainty/load_bound.h"

#include <algorithm>
#include <cmath>

#include "uncertainty/interval.h"
#include "uncertainty/motion_region.h"
#include "uncertainty/tolerances.h"

namespace fmp::uncertainty {

namespace {

using interval::DotA;
using interval::DotV;
using interval::I;
using interval::Point;
using interval::Sign;

// The deviations: per contact the normal's direction theta, the contact point (r_x, r_y) and the
// friction multiplier f of W = N + f T (f unused when the contact sticks).
constexpr int kPerContact = 4;
constexpr int kMaxDims = 2 * kPerContact;
struct Box {
  double lo[kMaxDims], hi[kMaxDims];
};

struct Frame {
  I N[3], T[3], W[3];
};

// The frame (interval::FrameOver) and W of the contact whose deviations start at box dimension at.
Frame FrameOver(const Box& b, int at, double rho) {
  const interval::Frame nt =
      interval::FrameOver(b.lo[at], b.hi[at], {b.lo[at + 1], b.hi[at + 1]}, {b.lo[at + 2], b.hi[at + 2]}, rho);
  const I f = {b.lo[at + 3], b.hi[at + 3]};
  Frame out;
  for (int k = 0; k < 3; ++k) {
    out.N[k] = nt.N[k];
    out.T[k] = nt.T[k];
    out.W[k] = out.N[k] + f * out.T[k];
  }
  return out;
}

I NonNegative(I v) { return {std::max(0.0, v.lo), std::max(0.0, v.hi)}; }

enum class Law { kSlide, kStick, kPair };

// An enclosure of the reaction's direction over a box: R along sum_i c_i V_i with the intervals
// c_i >= 0 of one sign convention. status: +1 a valid enclosure, 0 undecided (split), -1 no world
// of the box loads the situation.
struct Piece {
  int status = 0;
  I R[3];
};

// sense[i] (pairs): +1 / -1 contact i slides with that sense of slip T . v_o (f_i = -sense mu; a box
// whose slip has the other sign for every world holds no such world), 0 any f_i (it may stick).
Piece Enclose(Law law, const Box& b, const Vec3& v_t, const Bounds& bounds, const int* sense, bool last) {
  const double rho = bounds.rho_mm_per_rad;
  const Vec3& A = bounds.accommodation;
  Piece p;
  auto combine = [&](I cj, const I* Vj, I ck, const I* Vk) {
    for (int k = 0; k < 3; ++k) p.R[k] = cj * Vj[k] + ck * Vk[k];
    p.status = 1;
  };
  Frame j = FrameOver(b, 0, rho);
  if (law == Law::kSlide) {  // R = l W, l > 0
    combine(Point(1), j.W, Point(0), j.W);
    return p;
  }
  if (law == Law::kStick) {  // (l_n, l_t) = -adj(G) c / det G, det G > 0 (a Gram matrix); l_n > 0
    I c_n = DotV(j.N, v_t), c_t = DotV(j.T, v_t);
    I g_nn = DotA(j.N, j.N, A), g_nt = DotA(j.N, j.T, A), g_tt = DotA(j.T, j.T, A);
    I ln = Point(0) - (c_n * g_tt - c_t * g_nt), lt = Point(0) - (c_t * g_nn - c_n * g_nt);
    const int s = Sign(ln);
    if (s < 0) return p.status = -1, p;
    if (s == 0 && !last) return p;
    combine(NonNegative(ln), j.N, lt, j.T);
    return p;
  }
  Frame k = FrameOver(b, kPerContact, rho);
  I bj = DotV(j.N, v_t), bk = DotV(k.N, v_t);
  I qj = bj * DotA(k.N, k.W, A) - bk * DotA(j.N, k.W, A);  // l_j = -q_j / det
  I qk = bk * DotA(j.N, j.W, A) - bj * DotA(k.N, j.W, A);  // l_k = -q_k / det
  const int sj = Sign(qj), sk = Sign(qk);
  if (sj != 0 && sk != 0 && sj != sk) return p.status = -1, p;  // the loads have opposite signs
  int s = sj != 0 ? sj : sk;
  // l = -q / det > 0: q has the sign opposite to det's; and the senses of slip, v_o = v_t + A R with
  // R = -(q_j W_j + q_k W_k) / det: det T_i . v_o = det T_i . v_t - T_i . A (q_j W_j + q_k W_k).
  const I det = DotA(j.N, j.W, A) * DotA(k.N, k.W, A) - DotA(j.N, k.W, A) * DotA(k.N, j.W, A);
  const int sd = Sign(det);
  if (s != 0 && sd == s) return p.status = -1, p;
  if (sense[0] != 0 || sense[1] != 0) {
    if (sd == 0 && !last) return p;
    if (sd != 0) {
      I R[3];
      for (int c = 0; c < 3; ++c) R[c] = qj * j.W[c] + qk * k.W[c];
      const Frame* f[2] = {&j, &k};
      for (int i = 0; i < 2; ++i) {
        if (sense[i] == 0) continue;
        const int slip = Sign(det * DotV(f[i]->T, v_t) - DotA(f[i]->T, R, A)) * sd;
        if (slip == -sense[i]) return p.status = -1, p;
      }
    }
  }
  if ((sj == 0 || sk == 0) && !last) return p;
  if (s == 0) return p;  // both may vanish: no enclosure excludes the origin
  if (s < 0) qj = Point(0) - qj, qk = Point(0) - qk;
  combine(NonNegative(qj), j.W, NonNegative(qk), k.W);
  return p;
}

struct Collector {
  Law law;
  const Vec3& v_t;
  const Bounds& bounds;
  int dims;
  double scale[kMaxDims];
  std::vector<Vec3> corners;
  bool failed = false;
  int evaluations = 0;
  int sense[2] = {0, 0};

  void Over(const Box& b, int depth) {
    if (failed) return;
    if (++evaluations > kLoadEnclosureBudget) return void(failed = true);
    const bool uniform = depth > kLoadSplitDepth - kLoadUniformDepth;
    Piece p = Enclose(law, b, v_t, bounds, sense, depth == 0);
    if (p.status < 0) return;
    if (p.status > 0 && !uniform) return Add(p);
    if (depth == 0) {
      failed = true;
      return;
    }
    int dim = 0;
    double widest = -1;
    for (int d = 0; d < dims; ++d)
      if ((b.hi[d] - b.lo[d]) * scale[d] > widest) widest = (b.hi[d] - b.lo[d]) * scale[d], dim = d;
    if (!(widest > 0)) return p.status > 0 ? Add(p) : void(failed = true);
    Box a = b, c = b;
    a.hi[dim] = c.lo[dim] = 0.5 * (b.lo[dim] + b.hi[dim]);
    Over(a, depth - 1);
    Over(c, depth - 1);
  }
  void Add(const Piece& p) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p.R[k].lo) || !std::isfinite(p.R[k].hi)) return void(failed = true);
    for (int corner = 0; corner < 8; ++corner)
      corners.push_back(
          {corner & 1 ? p.R[0].hi : p.R[0].lo, corner & 2 ? p.R[1].hi : p.R[1].lo, corner & 4 ? p.R[2].hi : p.R[2].lo});
  }
};

void SetContact(Box* b, double* scale, int at, const ForceRange& f, double f_lo, double f_hi, double rho) {
  b->lo[at] = f.theta0 - f.dtheta;
  b->hi[at] = f.theta0 + f.dtheta;
  b->lo[at + 1] = f.r0.x - f.r_slack;
  b->hi[at + 1] = f.r0.x + f.r_slack;
  b->lo[at + 2] = f.r0.y - f.r_slack;
  b->hi[at + 2] = f.r0.y + f.r_slack;
  b->lo[at + 3] = f_lo;
  b->hi[at + 3] = f_hi;
  const double r = geometry::Norm(f.r0) + f.r_slack;
  scale[at] = 1 + r / rho;
  scale[at + 1] = scale[at + 2] = 1 / rho;
  scale[at + 3] = 1 + r / rho;
}

double Norm3(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross3(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Whether three generalized vectors of the contacts (N of each, or T of one: `tangent_of`) are
// independent in every world: their determinant keeps its sign over the deviation boxes (theta,
// r_x, r_y per contact), split where it may vanish.
bool IndependentOver(const double* lo, const double* hi, const double* scale, double rho, int tangent_of, int depth,
                     int* budget) {
  if (--*budget < 0) return false;
  I N[3][3];
  for (int i = 0; i < 3; ++i) {
    const int c = i == 2 && tangent_of >= 0 ? tangent_of : i;
    const interval::Frame f =
        interval::FrameOver(lo[3 * c], hi[3 * c], {lo[3 * c + 1], hi[3 * c + 1]}, {lo[3 * c + 2], hi[3 * c + 2]}, rho);
    std::copy(f.N, f.N + 3, N[i]);
    if (i == 2 && tangent_of >= 0) std::copy(f.T, f.T + 3, N[i]);
  }
  I det = N[0][0] * (N[1][1] * N[2][2] - N[1][2] * N[2][1]) - N[0][1] * (N[1][0] * N[2][2] - N[1][2] * N[2][0]) +
          N[0][2] * (N[1][0] * N[2][1] - N[1][1] * N[2][0]);
  if (Sign(det) != 0) return true;
  if (depth == 0) return false;
  const int dims = tangent_of >= 0 ? 6 : 9;
  int dim = 0;
  double widest = -1;
  for (int d = 0; d < dims; ++d)
    if ((hi[d] - lo[d]) * scale[d] > widest) widest = (hi[d] - lo[d]) * scale[d], dim = d;
  if (!(widest > 0)) return false;
  double a_hi[9], b_lo[9];
  std::copy(hi, hi + 9, a_hi);
  std::copy(lo, lo + 9, b_lo);
  a_hi[dim] = b_lo[dim] = 0.5 * (lo[dim] + hi[dim]);
  return IndependentOver(lo, a_hi, scale, rho, tangent_of, depth - 1, budget) &&
         IndependentOver(b_lo, hi, scale, rho, tangent_of, depth - 1, budget);
}

bool IndependentFor(const std::vector<ForceRange>& f, int tangent_of, const Bounds& bounds) {
  double lo[9] = {0}, hi[9] = {0}, scale[9] = {0};
  const double rho = bounds.rho_mm_per_rad;
  for (size_t i = 0; i < f.size() && i < 3; ++i) {
    lo[3 * i] = f[i].theta0 - f[i].dtheta, hi[3 * i] = f[i].theta0 + f[i].dtheta;
    lo[3 * i + 1] = f[i].r0.x - f[i].r_slack, hi[3 * i + 1] = f[i].r0.x + f[i].r_slack;
    lo[3 * i + 2] = f[i].r0.y - f[i].r_slack, hi[3 * i + 2] = f[i].r0.y + f[i].r_slack;
    scale[3 * i] = 1 + (geometry::Norm(f[i].r0) + f[i].r_slack) / rho;
    scale[3 * i + 1] = scale[3 * i + 2] = 1 / rho;
  }
  int budget = kLoadEnclosureBudget;
  return IndependentOver(lo, hi, scale, rho, tangent_of, kLoadSplitDepth, &budget);
}

// Three held contacts that stop the object in every world leave v_o = 0, so R = -B v_t: one ray,
// in the situation's reaction cone or the situation cannot occur under v_t.
ForceDomain TripleUnder(const std::vector<ForceRange>& contacts, const Vec3& v_t, const Bounds& bounds, bool* refined) {
  ForceDomain whole = ReactionCone(contacts, bounds);
  if (!ThreeHeldStop(contacts, bounds)) return whole;
  const Vec3& A = bounds.accommodation;
  const Vec3 stop = {-v_t[0] / A[0], -v_t[1] / A[1], -v_t[2] / A[2]};
  ForceDomain out;
  out.under_command = true;
  if (refined) *refined = true;
  if (!ConeContains(whole.generators, stop)) return out.impossible = true, out;
  out.generators = {stop};
  return out;
}

}  // namespace

bool ThreeHeldStop(const std::vector<ForceRange>& f, const Bounds& bounds) { return IndependentFor(f, -1, bounds); }

bool ExtremeRays(const std::vector<Vec3>& points, std::vector<Vec3>* rays) {
  rays->clear();
  Vec3 c = {0, 0, 0};
  for (const Vec3& p : points) {
    const double n = Norm3(p);
    if (!(n > 0)) return false;
    for (int k = 0; k < 3; ++k) c[k] += p[k] / n;
  }
  const double nc = Norm3(c);
  if (!(nc > 0)) return false;
  for (double& x : c) x /= nc;
  for (const Vec3& p : points)
    if (!(Dot(c, p) > kConeProjection * Norm3(p))) return false;
  // A basis of the plane c . x = 1; each point's central projection onto it, then its convex hull.
  Vec3 e1 = std::fabs(c[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  e1 = Cross3(c, e1);
  const double n1 = Norm3(e1);
  for (double& x : e1) x /= n1;
  const Vec3 e2 = Cross3(c, e1);
  struct P {
    double x, y;
  };
  std::vector<P> q;
  for (const Vec3& p : points) q.push_back({Dot(e1, p) / Dot(c, p), Dot(e2, p) / Dot(c, p)});
  std::sort(q.begin(), q.end(), [](const P& a, const P& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  // Andrew's monotone chain, keeping collinear points out (they are in the cone of the ends).
  auto turn = [](const P& o, const P& a, const P& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::vector<P> hull(2 * q.size());
  size_t h = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    while (h >= 2 && turn(hull[h - 2], hull[h - 1], q[i]) <= 0) --h;
    hull[h++] = q[i];
  }
  for (size_t i = q.size() - 1, t = h + 1; i-- > 0;) {
    while (h >= t && turn(hull[h - 2], hull[h - 1], q[i]) <= 0) --h;
    hull[h++] = q[i];
  }
  if (h > 1) --h;  // the last is the first
  for (size_t i = 0; i < h; ++i)
    rays->push_back({c[0] + hull[i].x * e1[0] + hull[i].y * e2[0], c[1] + hull[i].x * e1[1] + hull[i].y * e2[1],
                     c[2] + hull[i].x * e1[2] + hull[i].y * e2[2]});
  return true;
}

// Two loaded contacts are both held. Each slides with a sense of slip (f_i = -s_i mu), or its slip
// is zero: then v_o, normal to N_j, N_k and T_i, is zero (the jam: R = -B v_t) unless those three
// are dependent in some world (the object can pivot about contact i while the other slides), and
// only then is f_i left free in [-mu_max, mu_max]. Every combination of senses is enclosed, boxes
// whose slip has the other sense in every world dropped; the jam adds the ray -B v_t when the
// contacts' cones can hold it.
bool PairUnder(const std::vector<ForceRange>& contacts, const Vec3& v_t, const Bounds& bounds, Collector* col) {
  const double rho = bounds.rho_mm_per_rad;
  std::vector<int> senses[2];
  for (int i = 0; i < 2; ++i)
    senses[i] = IndependentFor(contacts, i, bounds) ? std::vector<int>{1, -1} : std::vector<int>{0};
  for (int sj : senses[0])
    for (int sk : senses[1]) {
      Box box;
      const int s[2] = {sj, sk};
      for (int i = 0; i < 2; ++i) {
        double lo = -bounds.mu_max, hi = bounds.mu_max;
        if (s[i] > 0) lo = -bounds.mu_max, hi = -bounds.mu_min;
        if (s[i] < 0) lo = bounds.mu_min, hi = bounds.mu_max;
        SetContact(&box, col->scale, i * kPerContact, contacts[i], lo, hi, rho);
      }
      col->sense[0] = sj, col->sense[1] = sk;
      col->evaluations = 0;
      col->Over(box, kLoadSplitDepth);
      if (col->failed) return false;
    }
  const Vec3& A = bounds.accommodation;
  const Vec3 stop = {-v_t[0] / A[0], -v_t[1] / A[1], -v_t[2] / A[2]};
  if (ConeContains(ReactionCone(contacts, bounds).generators, stop)) col->corners.push_back(stop);
  return true;
}

ForceDomain ReactionConeUnder(const std::vector<ForceRange>& contacts, const Vec3& v_t, const Bounds& bounds,
                              bool* refined) {
  if (refined) *refined = false;
  if (contacts.size() == 3) return TripleUnder(contacts, v_t, bounds, refined);
  if (contacts.empty() || contacts.size() > 3) return ReactionCone(contacts, bounds);
  const double rho = bounds.rho_mm_per_rad;
  Collector col{Law::kPair, v_t, bounds, 2 * kPerContact, {}, {}, false};
  Box box;
  if (contacts.size() == 1) {
    // One contact: only a sense of sliding or sticking that holds for every deviation says more.
    const MotionRegion m = ClassifyCommand(contacts[0], v_t, bounds);
    if (m.leaves >= 0 || !m.mode_known) return ReactionCone(contacts, bounds);
    double f_lo = -bounds.mu_max, f_hi = bounds.mu_max;
    if (m.mode == ContactMode::kSlidePositive) f_lo = -bounds.mu_max, f_hi = -bounds.mu_min;
    if (m.mode == ContactMode::kSlideNegative) f_lo = bounds.mu_min, f_hi = bounds.mu_max;
    col.law = m.mode == ContactMode::kStick ? Law::kStick : Law::kSlide;
    col.dims = col.law == Law::kStick ? kPerContact - 1 : kPerContact;
    SetContact(&box, col.scale, 0, contacts[0], f_lo, f_hi, rho);
    col.Over(box, kLoadSplitDepth);
  } else if (!PairUnder(contacts, v_t, bounds, &col)) {
    return ReactionCone(contacts, bounds);
  }
  ForceDomain out;
  if (col.failed) return ReactionCone(contacts, bounds);
  out.under_command = true;
  if (refined) *refined = true;
  if (col.corners.empty()) return out.impossible = true, out;  // no world loads it under v_t
  if (!ExtremeRays(col.corners, &out.generators)) return ReactionCone(contacts, bounds);
  return out;
}

ForceDomain GeneralizedForceDomainUnder(const std::vector<ForceRange>& contacts, const Vec3& v_t,
                                        const Bounds& bounds) {
  bool refined = false;
  ForceDomain out = SensedForceDomain(ReactionConeUnder(contacts, v_t, bounds, &refined), bounds);
  out.under_command = refined;
  out.impossible = out.generators.empty();
  if (refined && !out.impossible) out.whole = GeneralizedForceDomain(contacts, bounds).generators;
  return out;
}

}  // namespace fmp::uncertainty
