#include "cspace/events.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "common/error.h"
#include "cspace/cedge.h"
#include "cspace/model.h"
#include "cspace/tolerances.h"

namespace fmp::cspace {
namespace {

// A homogeneous cubic form in (c, s, u=1): coefficient of c^i s^j u^(3-i-j) at p[i][j].
struct Cubic {
  double p[4][4] = {};
};

// A linear form a c + b s + k u.
struct Linear {
  double c, s, k;
};

// Re-expresses a*cos(phi) + b*sin(phi) + k in psi = phi - center.
Linear Shift(const Trig& t, double center) {
  double cc = std::cos(center), sc = std::sin(center);
  return {t.c * cc + t.s * sc, -t.c * sc + t.s * cc, t.k};
}

// Product of three linear forms, accumulated with a sign.
void AddProduct(Cubic* out, double sign, const Linear& x, const Linear& y, const Linear& z) {
  const double lx[3] = {x.c, x.s, x.k}, ly[3] = {y.c, y.s, y.k}, lz[3] = {z.c, z.s, z.k};
  // basis index 0 -> c, 1 -> s, 2 -> u
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int d = 0; d < 3; ++d) {
        int ci = (a == 0) + (b == 0) + (d == 0);
        int si = (a == 1) + (b == 1) + (d == 1);
        out->p[ci][si] += sign * lx[a] * ly[b] * lz[d];
      }
}

using Poly = std::vector<double>;  // coefficients, lowest power first

Poly Mul(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

Poly Pow(const Poly& a, int n) {
  Poly r{1.0};
  for (int i = 0; i < n; ++i) r = Mul(r, a);
  return r;
}

// Whether the polynomial (lowest power first, degree deg) vanishes at z to kKnownRootResidual
// of its coefficients' size (sum |p_k| max(1, |z|)^k, which does not vanish with z).
bool VanishesAt(const Poly& p, int deg, double z) {
  double value = 0, size = 0;
  const double zs = std::fmax(1.0, std::fabs(z));
  for (int k = deg; k >= 0; --k) {
    value = value * z + p[k];
    size = size * zs + std::fabs(p[k]);
  }
  return std::fabs(value) <= kKnownRootResidual * size;
}

// p / (t - z), the remainder dropped: by synthetic division for |z| <= 1, else on the reversed
// polynomial (root 1 / z), so that the recurrence does not amplify the rounding by |z| per step.
Poly DivideByRoot(const Poly& p, int deg, double z) {
  Poly q(deg, 0.0);
  if (std::fabs(z) <= 1) {
    q[deg - 1] = p[deg];
    for (int k = deg - 1; k >= 1; --k) q[k - 1] = p[k] + z * q[k];
    return q;
  }
  // p(t) = t^deg r(1/t) with r_k = p_(deg-k); r(u) = (u - 1/z) s(u), and then
  // p(t) = (t - z) (-1/z) t^(deg-1) s(1/t): q_k = -s_(deg-1-k) / z.
  Poly r(deg + 1), sq(deg, 0.0);
  for (int k = 0; k <= deg; ++k) r[k] = p[deg - k];
  const double w = 1 / z;
  sq[deg - 1] = r[deg];
  for (int k = deg - 1; k >= 1; --k) sq[k - 1] = r[k] + w * sq[k];
  for (int k = 0; k < deg; ++k) q[k] = -sq[deg - 1 - k] * w;
  return q;
}

// Divides the polynomial by (t - z) as often as it vanishes at z (a multiple root at a closed-form
// orientation). Returns how often; *deg drops by as much.
int DeflateKnownRoot(Poly* p, int* deg, double z) {
  int times = 0;
  for (; *deg >= 1 && VanishesAt(*p, *deg, z); --*deg, ++times) *p = DivideByRoot(*p, *deg, z);
  return times;
}

Poly Derivative(const Poly& p) {
  Poly d(p.size() > 1 ? p.size() - 1 : 1, 0.0);
  for (size_t k = 1; k < p.size(); ++k) d[k - 1] = k * p[k];
  return d;
}

// (value, size) of the polynomial at z, size = sum |p_k| max(1, |z|)^k (as VanishesAt).
std::pair<double, double> EvalWithSize(const Poly& p, double z) {
  double value = 0, size = 0;
  const double zs = std::fmax(1.0, std::fabs(z));
  for (size_t k = p.size(); k-- > 0;) {
    value = value * z + p[k];
    size = size * zs + std::fabs(p[k]);
  }
  return {value, size};
}

// A root t of p where p' vanishes too (to kMultipleRootSlope of its size) is a double root,
// found by the eigenvalues and Newton's polish only to ~sqrt(eps) (1e-8 rad): it is the root of
// p' there, simple, which Newton locates to the rounding. Returns t unchanged otherwise, or when
// the refined point is not a root of p (to kKnownRootResidual) or lies farther than
// kMultipleRootMove (rad) away.
double RefineDoubleRoot(const Poly& p, double t) {
  const Poly d = Derivative(p), dd = Derivative(d);
  auto [slope, slope_size] = EvalWithSize(d, t);
  if (!(std::fabs(slope) <= kMultipleRootSlope * slope_size)) return t;
  double u = t;
  for (int it = 0; it < 30; ++it) {
    const double f = EvalWithSize(d, u).first, df = EvalWithSize(dd, u).first;
    if (df == 0) break;
    const double step = f / df;
    u -= step;
    if (!(std::fabs(step) > kNewtonStepRelative * (1 + std::fabs(u)))) break;
  }
  if (!std::isfinite(u) || std::fabs(2 * std::atan(u) - 2 * std::atan(t)) > kMultipleRootMove) return t;
  auto [value, size] = EvalWithSize(p, u);
  return std::fabs(value) <= kKnownRootResidual * size ? u : t;
}

// The Taylor coefficients a_k = p^(k)(z) / k! of p (degree deg) at z, by repeated synthetic
// division, with bounds err_k on their error: what the coefficients' own errors coef_err become
// (the same shift applied to them at |z|, linear and positive), plus the rounding of the shift
// (gamma_(2 deg) times the shift of |p| at |z|, where nothing cancels).
void TaylorAt(const Poly& p, int deg, double z, const Poly& coef_err, Poly* a, Poly* err) {
  Poly b(p.begin(), p.begin() + deg + 1), s(deg + 1), e(coef_err.begin(), coef_err.begin() + deg + 1);
  for (int j = 0; j <= deg; ++j) s[j] = std::fabs(p[j]);
  const double az = std::fabs(z);
  for (int k = 0; k < deg; ++k)
    for (int j = deg - 1; j >= k; --j) {
      b[j] += z * b[j + 1];
      s[j] += az * s[j + 1];
      e[j] += az * e[j + 1];
    }
  const double gamma = 2.2 * deg * std::numeric_limits<double>::epsilon();
  *a = b;
  err->resize(deg + 1);
  for (int j = 0; j <= deg; ++j) (*err)[j] = e[j] + gamma * s[j];
}

// A cluster of roots at z: the least m >= 1 such that z is a root of multiplicity m to
// the coefficients' precision (a_0 .. a_(m-1) vanish within their error bounds: the cluster
// cannot be told from a multiple root at z), and for it the least radius r <= r_max (on a grid of
// ratio 2^(1/4)) for which Pellet's inequality |a_m| r^m > sum_(k != m) |a_k| r^k holds at z,
// every |a_k| taken on the safe side of its error bound: then p has exactly m roots, counted with
// multiplicity, in the disc |t - z| < r. For fixed m the inequality holds on one
// interval of r (its sign pattern changes twice), so the least r is the grid's first hit from
// below. A multiple root that the rounding of the input split into m roots a few 1e-8 rad apart
// (l-peg scaled by 0.01) is certified here as one cluster.
bool ClusterAt(const Poly& p, int deg, double z, const Poly& coef_err, double r_max, int* m, double* r) {
  Poly a, err;
  TaylorAt(p, deg, z, coef_err, &a, &err);
  Poly hi(deg + 1), lo(deg + 1);  // |a_k| bounded above and below
  for (int k = 0; k <= deg; ++k) {
    hi[k] = std::fabs(a[k]) + err[k];
    lo[k] = std::fmax(0.0, std::fabs(a[k]) - err[k]);
  }
  constexpr int kGrid = 240;  // r_max 2^(-k/4): down to 1e-18 r_max
  static const std::array<double, kGrid + 1> kGridRatio = [] {
    std::array<double, kGrid + 1> ratio;
    for (int g = 0; g <= kGrid; ++g) ratio[g] = std::exp2(-0.25 * g);
    return ratio;
  }();
  for (int mm = 1; mm <= deg; ++mm) {
    // Only a root of multiplicity mm to the coefficients' precision: a_0 .. a_(mm-1) vanish
    // within their bounds (a_(mm-1) certainly nonzero leaves at most mm - 1 roots at z).
    if (lo[mm - 1] > 0) break;
    if (lo[mm] == 0) continue;
    double best = -1;
    for (int g = kGrid; g >= 0; --g) {
      const double rr = r_max * kGridRatio[g];
      double others = 0, rk = 1, lead = 0;
      for (int k = 0; k <= deg; ++k, rk *= rr) {
        if (k == mm)
          lead = lo[k] * rk;
        else
          others += hi[k] * rk;
      }
      if (lead > others * (1 + kPelletMargin)) {
        best = rr;
        break;
      }
    }
    if (best > 0) {
      *m = mm;
      *r = best;
      return true;
    }
  }
  return false;
}

// The eigenvalues of the companion matrix of the polynomial (lowest power first, degree deg >= 1,
// poly[deg] != 0): its roots. The same algorithm on either matrix type (the same bits); one of at
// most kCompanionOnStack rows (a triple determinant has degree 6, a triangle's area 12) keeps
// the solver's work space out of the heap.
constexpr int kCompanionOnStack = 16;
using CompanionOnStack = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kCompanionOnStack, kCompanionOnStack>;

template <typename Matrix>
std::vector<std::complex<double>> CompanionEigenvalues(const Poly& poly, int deg) {
  Matrix comp = Matrix::Zero(deg, deg);
  for (int i = 1; i < deg; ++i) comp(i, i - 1) = 1;
  for (int i = 0; i < deg; ++i) comp(i, deg - 1) = -poly[i] / poly[deg];
  Eigen::EigenSolver<Matrix> solver(comp, /*computeEigenvectors=*/false);
  const auto& values = solver.eigenvalues();
  return std::vector<std::complex<double>>(values.data(), values.data() + values.size());
}

// Certifies the cluster of roots at a known orientation psi (ClusterAt on a polynomial that the
// caller may build centred there): its multiplicity m and disc radius (rad).
using Certify = std::function<bool(double psi, int* m, double* rad)>;

// Real roots t of the polynomial (lowest power first), as psi = 2 atan(t), by the eigenvalues of
// its companion matrix; empty when it vanishes identically (max coefficient <= zero_below).
// `known_psi`: closed-form orientations (|psi| <= 3, |t| <= 14) where the polynomial may have a
// multiple root. A root there is found only to about eps^(1 / multiplicity) by any double
// method (5e-6 rad for a triple root), and the rounding of the input may split it into several
// roots that far apart; so where the polynomial vanishes at a known orientation (to
// kKnownRootResidual), the cluster of its roots there is certified (ClusterAt, a disc of at most
// kRootClusterRad), divided out, and returned as that orientation, in *exact_psi (once per
// multiplicity), and in *clusters (psi, the disc's radius in rad) when m >= 2; the other roots come from the
// quotient. Without such a disc the root is divided out as often as the quotient vanishes there
// (DeflateKnownRoot). `coef_err`: bounds on the coefficients' errors (default: their rounding).
std::vector<double> RealPsiRoots(Poly poly, double zero_below, bool* identically_zero,
                                 const std::vector<double>& known_psi = {}, std::vector<double>* exact_psi = nullptr,
                                 Poly coef_err = {}, std::vector<std::pair<double, double>>* clusters = nullptr,
                                 const Certify& certify = nullptr, std::vector<double>* certified_psi = nullptr) {
  double max_coef = 0;
  for (double c : poly) max_coef = std::fmax(max_coef, std::fabs(c));
  std::vector<double> psis;
  *identically_zero = max_coef <= zero_below;
  if (*identically_zero) return psis;
  int deg = static_cast<int>(poly.size()) - 1;
  while (deg > 0 && std::fabs(poly[deg]) <= kTripleDegreeDrop * max_coef) --deg;
  poly.resize(deg + 1);
  constexpr double kU = std::numeric_limits<double>::epsilon();
  if (coef_err.size() < poly.size()) {
    coef_err.assign(poly.size(), 0.0);
    for (int k = 0; k <= deg; ++k) coef_err[k] = 4 * (deg + 1) * kU * std::fabs(poly[k]);
  }
  // Certified on the polynomial itself (its clusters at two orientations do not interact), divided
  // on the quotient so far.
  const Poly orig = poly, orig_err = coef_err;
  const int orig_deg = deg;
  std::vector<std::pair<double, double>> discs;  // (t, radius in t) of the certified clusters
  std::vector<double> done;
  // Ascending orientations (as the callers give them): the nearest one done is the last.
  const bool ascending = std::is_sorted(known_psi.begin(), known_psi.end());
  for (double psi : known_psi) {
    if (!(std::fabs(psi) <= 3)) continue;  // t = tan(psi / 2) stays below ~14
    bool seen = false;                     // one orientation given twice (within kPhiTolerance) is one
    if (ascending)
      seen = !done.empty() && std::fabs(done.back() - psi) <= kPhiTolerance;
    else
      for (double d : done) seen = seen || std::fabs(d - psi) <= kPhiTolerance;
    if (seen) continue;
    done.push_back(psi);
    const double z = std::tan(0.5 * psi), dt_dpsi = 0.5 * (1 + z * z);
    if (deg < 1 || !VanishesAt(orig, orig_deg, z)) continue;
    int m = 0, times = 0;
    double r = 0;
    double rad = 0;  // the disc's radius in rad
    bool certified = false;
    if (certify) {
      certified = certify(psi, &m, &rad);
      r = rad * dt_dpsi;
    } else {
      certified = ClusterAt(orig, orig_deg, z, orig_err, kRootClusterRad * dt_dpsi, &m, &r);
      rad = r / dt_dpsi;
    }
    if (certified && m <= deg) {
      for (; times < m; ++times, --deg) poly = DivideByRoot(poly, deg, z);
      discs.push_back({z, r});
      if (clusters && m >= 2) clusters->push_back({psi, rad});
      if (certified_psi) certified_psi->push_back(psi);
    } else {
      times = DeflateKnownRoot(&poly, &deg, z);
    }
    if (exact_psi)
      for (int k = 0; k < times; ++k) exact_psi->push_back(psi);
  }
  if (deg < 1) return psis;
  const std::vector<std::complex<double>> eigenvalues = deg <= kCompanionOnStack
                                                            ? CompanionEigenvalues<CompanionOnStack>(poly, deg)
                                                            : CompanionEigenvalues<Eigen::MatrixXd>(poly, deg);
  for (int i = 0; i < deg; ++i) {
    std::complex<double> z = eigenvalues[i];
    if (std::fabs(z.imag()) > kTripleRealRoot * (1 + std::abs(z))) continue;
    // A quotient's root inside a certified disc is what is left of that cluster's division.
    bool in_disc = false;
    for (const auto& [t0, r] : discs) in_disc = in_disc || std::abs(z - t0) < r;
    if (in_disc) continue;
    psis.push_back(2 * std::atan(z.real()));
  }
  return psis;
}

// Whether the polynomial (lowest power first) certainly has no root, real or complex, with
// |t| <= r: its constant term outweighs the rest there, |p0| > sum |pk| r^k, with a margin for
// the rounding of the sum (kNoRootMargin). Most triangles of a slab are far from degenerate and pass this test,
// which spares them the companion matrix's eigenvalues.
bool NoRootNearZero(const Poly& p, double r) {
  double rest = 0, rk = 1;
  for (size_t k = 1; k < p.size(); ++k) {
    rk *= r;
    rest += std::fabs(p[k]) * rk;
  }
  return std::fabs(p[0]) > (1 + kNoRootMargin) * rest;
}

// A trigonometric polynomial in psi as p(t) / (1 + t^2)^n, t = tan(psi / 2).
struct TPoly {
  Poly p{0.0};
  int n = 0;
};

TPoly FromLinear(const Linear& l) {  // c cos + s sin + k
  return {{l.c + l.k, 2 * l.s, l.k - l.c}, 1};
}

TPoly Raise(const TPoly& a, int n) {
  TPoly r = a;
  for (; r.n < n; ++r.n) r.p = Mul(r.p, {1, 0, 1});
  return r;
}

TPoly operator*(const TPoly& a, const TPoly& b) { return {Mul(a.p, b.p), a.n + b.n}; }

TPoly Combine(const TPoly& a, const TPoly& b, double sign) {
  const int n = std::max(a.n, b.n);
  TPoly x = Raise(a, n), y = Raise(b, n);
  Poly r(std::max(x.p.size(), y.p.size()), 0.0);
  for (size_t i = 0; i < x.p.size(); ++i) r[i] += x.p[i];
  for (size_t i = 0; i < y.p.size(); ++i) r[i] += sign * y.p[i];
  return {r, n};
}
TPoly operator+(const TPoly& a, const TPoly& b) { return Combine(a, b, 1); }
TPoly operator-(const TPoly& a, const TPoly& b) { return Combine(a, b, -1); }

// A C-edge's local point as (X, Y) / D, trigonometric polynomials in psi = phi - center.
struct RationalPoint {
  TPoly x, y, d;
};

RationalPoint PointOf(const Model& model, const CEdgeDef& e, double center) {
  const Frame& f = model.frame();
  if (e.kind == fmp::v1::CEdge::KIND_VERTEX_VERTEX) {  // s - R(phi) m
    Vec2 sp = f.ToLocal(e.static_point), m = f.ToLocalPart(e.manipulated_point);
    return {FromLinear(Shift({-m.x, m.y, sp.x}, center)), FromLinear(Shift({-m.y, -m.x, sp.y}, center)), {{1.0}, 0}};
  }
  const Face& a = model.contacts()[e.contact_a].local.face;
  const Face& b = model.contacts()[e.contact_b].local.face;
  TPoly a11 = FromLinear(Shift(a.nx, center)), a12 = FromLinear(Shift(a.ny, center)),
        h1 = FromLinear(Shift(a.h, center));
  TPoly a21 = FromLinear(Shift(b.nx, center)), a22 = FromLinear(Shift(b.ny, center)),
        h2 = FromLinear(Shift(b.h, center));
  return {h1 * a22 - a12 * h2, a11 * h2 - h1 * a21, a11 * a22 - a12 * a21};
}

TPoly CrossOf(const RationalPoint& p, const RationalPoint& q) { return p.x * q.y - p.y * q.x; }

double Det3(const Face& f1, const Face& f2, const Face& f3, double phi) {
  double m[3][3] = {{f1.nx.At(phi), f1.ny.At(phi), f1.h.At(phi)},
                    {f2.nx.At(phi), f2.ny.At(phi), f2.h.At(phi)},
                    {f3.nx.At(phi), f3.ny.At(phi), f3.h.At(phi)}};
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

double FaceScale(const Face& f) {
  return std::fabs(f.nx.c) + std::fabs(f.nx.s) + std::fabs(f.nx.k) + std::fabs(f.ny.c) + std::fabs(f.ny.s) +
         std::fabs(f.ny.k) + std::fabs(f.h.c) + std::fabs(f.h.s) + std::fabs(f.h.k);
}

// Bounding box of the arc of centre c, radius r, angles [t0, t1] (t1 - t0 <= 2 pi).
void AddArc(geometry::BBox* box, Vec2 c, double r, double t0, double t1) {
  box->Add(c + r * Vec2{std::cos(t0), std::sin(t0)});
  box->Add(c + r * Vec2{std::cos(t1), std::sin(t1)});
  for (int k = -8; k <= 8; ++k) {
    double t = k * M_PI / 2;
    if (t > t0 && t < t1) box->Add(c + r * Vec2{std::cos(t), std::sin(t)});
  }
}

// Box swept by the contact's segment over [lo, hi] (in the frame of g).
geometry::BBox SweptBox(fmp::v1::Contact::Type type, const ContactGeometry& c, double lo, double hi) {
  geometry::BBox box;
  auto moving = [&](Vec2 b, Vec2 a) {  // p = b - R(phi) a
    double r = geometry::Norm(a);
    double t = std::atan2(-a.y, -a.x);  // angle of -a
    AddArc(&box, b, r, t + lo, t + hi);
  };
  switch (type) {
    case fmp::v1::Contact::TYPE_B:
      moving(c.b0, c.a0);
      moving(c.b1, c.a0);
      break;
    case fmp::v1::Contact::TYPE_A:
      moving(c.b0, c.a0);
      moving(c.b0, c.a1);
      break;
    default:
      box.Add(c.b0);
      box.Add(c.b1);
  }
  return box;
}

}  // namespace

bool CertifyRootCluster(const std::vector<double>& poly, const std::vector<double>& coef_err, double z, double r_max,
                        int* m, double* r) {
  const int deg = static_cast<int>(poly.size()) - 1;
  if (deg < 1 || coef_err.size() != poly.size()) return false;
  return ClusterAt(poly, deg, z, coef_err, r_max, m, r);
}

namespace {

// The triple-contact determinant det [N1 h1; N2 h2; N3 h3](phi) as a polynomial of degree <= 6 in
// t = tan((phi - center) / 2) (times (1 + t^2)^3), lowest power first, and bounds on its
// coefficients' errors: the same sum of products taken with every term's magnitude, where nothing
// cancels, times kTripleCoefficientRounding units of rounding (of the faces, the shift to the
// centre and the products).
void TriplePolynomial(const Face& f1, const Face& f2, const Face& f3, double center, Poly* poly, Poly* coef_err) {
  Linear r[3][3];
  const Face* f[3] = {&f1, &f2, &f3};
  for (int i = 0; i < 3; ++i) {
    r[i][0] = Shift(f[i]->nx, center);
    r[i][1] = Shift(f[i]->ny, center);
    r[i][2] = Shift(f[i]->h, center);
  }
  // det = sum over permutations of sign * r0[p0] r1[p1] r2[p2]
  Cubic cubic, cubic_abs;
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {1, 0, 2}, {2, 1, 0}};
  const double signs[6] = {1, 1, 1, -1, -1, -1};
  auto abs_linear = [](const Linear& l) { return Linear{std::fabs(l.c), std::fabs(l.s), std::fabs(l.k)}; };
  for (int k = 0; k < 6; ++k) {
    AddProduct(&cubic, signs[k], r[0][perms[k][0]], r[1][perms[k][1]], r[2][perms[k][2]]);
    AddProduct(&cubic_abs, 1, abs_linear(r[0][perms[k][0]]), abs_linear(r[1][perms[k][1]]),
               abs_linear(r[2][perms[k][2]]));
  }
  // c = (1 - t^2)/(1 + t^2), s = 2t/(1 + t^2): multiply through by (1 + t^2)^3. The products of
  // those numerators, (1 - t^2)^i (2t)^j (1 + t^2)^(3-i-j), are the same for every triple.
  static const std::array<std::array<Poly, 4>, 4> kTerms = [] {
    std::array<std::array<Poly, 4>, 4> terms;
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; i + j <= 3; ++j)
        terms[i][j] = Mul(Mul(Pow({1, 0, -1}, i), Pow({0, 2}, j)), Pow({1, 0, 1}, 3 - i - j));
    return terms;
  }();
  poly->assign(7, 0.0);
  Poly poly_abs(7, 0.0);
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; i + j <= 3; ++j) {
      if (cubic_abs.p[i][j] == 0) continue;
      const Poly& term = kTerms[i][j];
      for (size_t d = 0; d < term.size(); ++d) {
        (*poly)[d] += cubic.p[i][j] * term[d];
        poly_abs[d] += cubic_abs.p[i][j] * std::fabs(term[d]);
      }
    }
  coef_err->assign(7, 0.0);
  for (int d = 0; d < 7; ++d)
    (*coef_err)[d] = kTripleCoefficientRounding * std::numeric_limits<double>::epsilon() * poly_abs[d];
}

// Whether p(u) is certainly not zero given its coefficients' error bounds (plus the rounding of
// the evaluation, gamma_(2 deg) of sum |p_k| |u|^k).
bool ResolvedFromZero(const Poly& p, const Poly& coef_err, double u) {
  double value = 0, bound = 0, size = 0;
  const double au = std::fabs(u);
  for (size_t k = p.size(); k-- > 0;) {
    value = value * u + p[k];
    bound = bound * au + (k < coef_err.size() ? coef_err[k] : 0.0);
    size = size * au + std::fabs(p[k]);
  }
  const double gamma = 2.2 * 2 * p.size() * std::numeric_limits<double>::epsilon();
  return std::fabs(value) > bound + gamma * size;
}

}  // namespace

std::vector<double> TripleRoots(const Face& f1, const Face& f2, const Face& f3, double lo, double hi,
                                const std::vector<double>& parallel, std::vector<std::pair<double, double>>* clusters,
                                std::vector<double>* certified) {
  const double center = 0.5 * (lo + hi);
  Poly poly, coef_err;
  TriplePolynomial(f1, f2, f3, center, &poly, &coef_err);
  // A cluster at a known orientation is certified on the polynomial centred there (t0 = 0: no
  // Taylor shift to amplify the coefficients' errors by |t0|^k).
  Certify certify = [&](double psi, int* m, double* rad) {
    Poly p, e;
    TriplePolynomial(f1, f2, f3, center + psi, &p, &e);
    // The orientation itself is a rounded closed form (atan2 and a sum of angles: a few ulps off
    // the exact one, as pi / 2 is): a root exactly there is one within dt of t = 0, so a_0 may be
    // a_1 dt (rot90 of a task: a_0 = 1.8e-28 against a bound of 5e-31 made the cluster uncertified
    // and DeflateKnownRoot merged a true event 3e-6 rad away into it).
    const double dt = 2 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, std::fabs(center + psi));
    e[0] += (std::fabs(p[1]) + e[1]) * dt;
    double r = 0;
    if (!ClusterAt(p, 6, 0.0, e, 0.5 * kRootClusterRad, m, &r)) return false;
    *rad = 2 * r;  // t = tan(psi / 2) ~ psi / 2 at 0
    return true;
  };
  const double scale = FaceScale(f1) * FaceScale(f2) * FaceScale(f3);
  std::vector<double> roots;
  bool zero = false;
  std::vector<double> known, exact, resolved;
  std::vector<std::pair<double, double>> found;
  // Parallel orientations up to kRootClusterRad beyond the range's ends too: a multiple root at a
  // range end that is also a parallel orientation (+-90 deg for axis-parallel edges) splits, in a
  // turned or scaled task, into roots on both sides of it.
  for (double par : parallel)
    if (par >= lo - kRootClusterRad && par <= hi + kRootClusterRad) known.push_back(par - center);
  std::vector<double> psis =
      RealPsiRoots(poly, kTripleIdenticallyZero * scale, &zero, known, &exact, coef_err, &found, certify, &resolved);
  if (zero) return roots;                                  // vanishes identically: concurrent faces
  for (double psi : exact) roots.push_back(center + psi);  // exact: no polish
  if (clusters)
    for (const auto& [psi, rad] : found) clusters->push_back({center + psi, rad});
  if (certified)
    for (double psi : resolved) certified->push_back(center + psi);
  // A degree drop means a root at t = infinity, psi = pi: outside any range narrower than 2 pi
  // around the centre, and the wrap point of a full circle, which is a slab end anyway.
  for (double psi : psis) {
    double phi = center + psi;
    // Newton polish on f(phi) directly.
    for (int it = 0; it < 8; ++it) {
      double h = kTripleNewtonStep;
      double fv = Det3(f1, f2, f3, phi);
      double df = (Det3(f1, f2, f3, phi + h) - Det3(f1, f2, f3, phi - h)) / (2 * h);
      if (df == 0) break;
      double step = fv / df;
      phi -= step;
      if (std::fabs(step) < kTripleNewtonStop) break;
    }
    const double t = std::tan(0.5 * (phi - center));
    const double u = RefineDoubleRoot(poly, t);
    // A root relocated to its derivative's root only where the polynomial's value there is within
    // its error bound (a double root that rounding split): a value resolved from zero there means
    // two or more distinct roots around a point where the slope only turns (e.g. the roots
    // at 0 and +-delta of t (a + b t^2) would move to +-delta / sqrt(3)).
    if (u != t && !ResolvedFromZero(poly, coef_err, u)) phi = center + 2 * std::atan(u);
    if (phi > lo && phi < hi) roots.push_back(phi);
  }
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  return roots;
}

std::vector<double> TriangleAreaRoots(const Model& model, const std::array<const CEdgeDef*, 3>& e, double lo,
                                      double hi) {
  const double center = 0.5 * (lo + hi);
  RationalPoint p[3];
  for (int k = 0; k < 3; ++k) p[k] = PointOf(model, *e[k], center);
  // 2 area = p1 x p2 + p2 x p0 + p0 x p1; times D0 D1 D2: D0 (P1 x P2) + D1 (P2 x P0) + D2 (P0 x P1).
  TPoly num = p[0].d * CrossOf(p[1], p[2]) + p[1].d * CrossOf(p[2], p[0]) + p[2].d * CrossOf(p[0], p[1]);
  if (NoRootNearZero(num.p, std::tan(0.25 * (hi - lo)))) return {};
  bool zero = false;
  std::vector<double> roots;
  // The slab's ends are events, where a triangle may degenerate (at a parallel orientation, with
  // a double root): those roots are divided out, so that none is found next to an end.
  for (double psi : RealPsiRoots(num.p, 0.0, &zero, {lo - center, hi - center}))
    if (center + psi > lo && center + psi < hi) roots.push_back(center + psi);
  std::sort(roots.begin(), roots.end());
  return roots;
}

namespace {

// The candidate critical orientations of a model (CriticalCandidates), found in named steps.
class CandidateFinder {
 public:
  CandidateFinder(const Model& model, CandidateStats* stats, const CandidateBudget& budget)
      : model_(model), st_(*stats), budget_(budget), lo_(model.phi_min()), hi_(model.phi_max()) {}

  std::vector<Candidate> Run() {
    out_.push_back({lo_, fmp::v1::CRITICAL_KIND_RANGE_END, {}, false, 0, {}});
    out_.push_back({hi_, fmp::v1::CRITICAL_KIND_RANGE_END, {}, false, 0, {}});
    ParallelOrientations();
    ActiveContacts();
    CheckSlabWork();
    // In the task-local frame: the workspace is [-1, 1] on its larger side, margins dimensionless.
    const geometry::Box& wb = model_.local_box();
    workspace_.Add({wb.xmin, wb.ymin});
    workspace_.Add({wb.xmax, wb.ymax});
    CheckTripleBudget();
    for (int ch = 0; ch < Chunks(); ++ch) TriplesOfChunk(ch);
    return Merged();
  }

 private:
  struct Cluster {
    double phi, rad;
    std::array<int, 3> contacts;
  };

  // All representatives phi + 2 pi k strictly inside the range.
  void AddInRange(double phi, fmp::v1::CriticalKind kind, const std::vector<int>& contacts) {
    const double k0 = std::ceil((lo_ - phi) / (2 * M_PI)) - 1;
    for (double k = k0; k <= k0 + 3; ++k) {
      const double v = phi + 2 * M_PI * k;
      if (v > lo_ + kPhiTolerance && v < hi_ - kPhiTolerance) out_.push_back({v, kind, contacts, false, 0, {}});
    }
  }

  // Parallel edges: phi = beta_l + pi - gamma_j, where M's edge j (outward normal angle gamma_j
  // in its frame) lies flush against S's edge l (outward normal angle beta_l). parallel_ holds
  // them all, and those up to kRootClusterRad beyond the range's ends (a multiple root there is
  // divided out of the triple determinants, and roots snap to it; a candidate within
  // kPhiTolerance of one is at_parallel), one value per orientation (several edge pairs turn
  // parallel at once, in a turned task 1e-16 rad apart).
  void ParallelOrientations() {
    const geometry::Ring& m = model_.manipulated().ring;
    for (int o = 0; o < static_cast<int>(model_.statics().size()); ++o) {
      const geometry::Ring& s = model_.statics()[o].ring;
      for (size_t l = 0; l < s.size(); ++l) {
        const Vec2 d = s[(l + 1) % s.size()] - s[l];
        const double beta = std::atan2(-d.x, d.y);
        for (size_t j = 0; j < m.size(); ++j) {
          const Vec2 e = m[(j + 1) % m.size()] - m[j];
          const double phi = beta + M_PI - std::atan2(-e.x, e.y);
          ++st_.parallel;
          const double k0 = std::ceil((lo_ - phi) / (2 * M_PI)) - 1;
          for (double k = k0; k <= k0 + 3; ++k) {
            const double v = phi + 2 * M_PI * k;
            if (v >= lo_ - kRootClusterRad && v <= hi_ + kRootClusterRad) parallel_.push_back(v);
          }
          AddInRange(phi, fmp::v1::CRITICAL_KIND_PARALLEL,
                     {model_.ContactB(o, static_cast<int>(l), static_cast<int>(j)),
                      model_.ContactA(o, static_cast<int>(l), static_cast<int>(j))});
        }
      }
    }
    std::sort(parallel_.begin(), parallel_.end());
    parallel_.erase(
        std::unique(parallel_.begin(), parallel_.end(), [](double a, double b) { return b - a <= kPhiTolerance; }),
        parallel_.end());
  }

  // The contacts that can bound the free space: type A at a convex static vertex, type B at a
  // convex manipulated vertex, and the four bounds.
  void ActiveContacts() {
    for (int id = 0; id < static_cast<int>(model_.contacts().size()); ++id) {
      const auto& p = model_.contacts()[id].proto;
      if (p.type() == fmp::v1::Contact::TYPE_A) {
        const auto& sp = model_.statics()[p.static_object()];
        const auto k = std::find(sp.original.begin(), sp.original.end(), p.static_vertex()) - sp.original.begin();
        if (!sp.convex_vertex[k]) continue;
      } else if (p.type() == fmp::v1::Contact::TYPE_B) {
        const auto& mp = model_.manipulated();
        const auto k = std::find(mp.original.begin(), mp.original.end(), p.manipulated_vertex()) - mp.original.begin();
        if (!mp.convex_vertex[k]) continue;
      }
      active_.push_back(id);
    }
  }

  // The slab work, known now: every parallel orientation in the range bounds a slab, and each
  // slab's slices are built from the active contacts.
  void CheckSlabWork() const {
    const long slabs = static_cast<long>(out_.size() - 1), contacts = static_cast<long>(active_.size());
    const long slab_work = slabs * contacts;
    if (budget_.max_slab_work > 0 && slab_work > budget_.max_slab_work)
      throw Error(ExitCode::kDataError, budget_.file,
                  "the decomposition needs at least " + std::to_string(slabs) + " slabs of " +
                      std::to_string(contacts) + " contacts each (slab work " + std::to_string(slab_work) +
                      "), more than the budget --max-slab-work " + std::to_string(budget_.max_slab_work) +
                      "; raise --max-slab-work to build it");
  }

  // Chunks of at most 5 degrees, so that swept boxes stay tight.
  int Chunks() const { return std::max(1, static_cast<int>(std::ceil((hi_ - lo_) / (5 * M_PI / 180)))); }

  // The contacts whose swept boxes meet over chunk ch of the range: adj[u] holds the neighbours of
  // u with a larger id, sorted.
  std::map<int, std::vector<int>> ChunkAdjacency(int ch) const {
    const int chunks = Chunks();
    const double a = lo_ + (hi_ - lo_) * ch / chunks, b = lo_ + (hi_ - lo_) * (ch + 1) / chunks;
    std::vector<std::pair<geometry::BBox, int>> boxes;
    for (int id : active_) {
      const ContactDef& c = model_.contacts()[id];
      geometry::BBox bx = SweptBox(c.proto.type(), c.local, a, b);
      if (bx.Overlaps(workspace_, kSweptBoxWorkspaceMargin)) boxes.push_back({bx, id});
    }
    std::sort(boxes.begin(), boxes.end(), [](const auto& x, const auto& y) { return x.first.xmin < y.first.xmin; });
    std::map<int, std::vector<int>> adj;
    for (size_t i = 0; i < boxes.size(); ++i)
      for (size_t j = i + 1; j < boxes.size() && boxes[j].first.xmin <= boxes[i].first.xmax + kSweptBoxMargin; ++j)
        if (boxes[i].first.Overlaps(boxes[j].first, kSweptBoxMargin)) {
          const int u = std::min(boxes[i].second, boxes[j].second), v = std::max(boxes[i].second, boxes[j].second);
          adj[u].push_back(v);
        }
    for (auto& [u, vs] : adj) std::sort(vs.begin(), vs.end());
    return adj;
  }

  // The budget on triples, before any is tested: the pairs of neighbours of each contact, over the
  // chunks, bound the triples enumerated (and the enumeration's own cost).
  // The chunks' adjacencies are kept for TriplesOfChunk.
  void CheckTripleBudget() {
    if (budget_.max_triples <= 0) return;
    long bound = 0;
    for (int ch = 0; ch < Chunks(); ++ch) {
      chunk_adjacency_.push_back(ChunkAdjacency(ch));
      for (const auto& [u, vs] : chunk_adjacency_.back()) bound += static_cast<long>(vs.size()) * (vs.size() - 1) / 2;
    }
    if (bound > budget_.max_triples)
      throw Error(ExitCode::kDataError, budget_.file,
                  "up to " + std::to_string(bound) + " contact triples to enumerate for critical orientations (" +
                      std::to_string(active_.size()) + " contacts), more than the budget --max-triples " +
                      std::to_string(budget_.max_triples) + "; raise --max-triples to build it");
  }

  // Every triple of mutually neighbouring contacts of the chunk, once over the range.
  void TriplesOfChunk(int ch) {
    const bool kept = ch < static_cast<int>(chunk_adjacency_.size());
    const std::map<int, std::vector<int>> computed = kept ? std::map<int, std::vector<int>>() : ChunkAdjacency(ch);
    const std::map<int, std::vector<int>>& adj = kept ? chunk_adjacency_[ch] : computed;
    for (const auto& [u, vs] : adj)
      for (size_t x = 0; x < vs.size(); ++x) {
        auto it = adj.find(vs[x]);
        if (it == adj.end()) continue;
        for (size_t y = x + 1; y < vs.size(); ++y) {
          const int v = vs[x], w = vs[y];
          if (!std::binary_search(it->second.begin(), it->second.end(), w)) continue;
          const std::array<int, 3> key{u, v, w};
          if (done_.insert(key).second) TripleEvents(key);
        }
      }
  }

  // The roots of the triple's determinant where the three contacts meet on their segments, inside
  // the workspace and not deep inside an obstacle: triple-contact events.
  void TripleEvents(const std::array<int, 3>& key) {
    ++st_.triples_tested;
    const Face& f0 = model_.contacts()[key[0]].local.face;
    const Face& f1 = model_.contacts()[key[1]].local.face;
    const Face& f2 = model_.contacts()[key[2]].local.face;
    std::vector<std::pair<double, double>> found;
    std::vector<double> certified;
    const std::vector<double> roots = TripleRoots(f0, f1, f2, lo_, hi_, parallel_, &found, &certified);
    for (const auto& [phi, rad] : found) clusters_.push_back({phi, rad, key});
    // Not where this triple's cluster at par was certified (TripleRoots): the roots there are par
    // exactly, and a root outside the disc is a distinct one (a true triple event
    // 8.8e-7 rad from a flush pair would be snapped onto it).
    auto is_certified = [&](double par) {
      for (double c : certified)
        if (std::fabs(c - par) <= kPhiTolerance) return true;
      return false;
    };
    for (double phi : roots) {
      ++st_.triple_roots;
      if (!MeetOnSegments(key, phi)) continue;
      ++st_.triple_events;
      // A root at a parallel orientation is usually a multiple root, found only to about
      // sqrt(machine epsilon); the closed-form orientation is exact, so snap to it when the
      // determinant vanishes there too.
      const double fscale = FaceScale(f0) * FaceScale(f1) * FaceScale(f2);
      for (double par : parallel_)
        if (std::fabs(par - phi) <= kSnapToParallel && !is_certified(par) &&
            std::fabs(Det3(f0, f1, f2, par)) <= kSnapDeterminant * fscale) {
          phi = par;
          break;
        }
      AddInRange(phi, fmp::v1::CRITICAL_KIND_TRIPLE, {key[0], key[1], key[2]});
    }
  }

  // Whether the three contacts' segments meet at phi (their meeting point, from the
  // best-conditioned pair of faces, within kEventOnSegment of all three), inside the workspace
  // and not deeper than that inside an obstacle piece.
  bool MeetOnSegments(const std::array<int, 3>& key, double phi) const {
    const ContactDef* c[3] = {&model_.contacts()[key[0]], &model_.contacts()[key[1]], &model_.contacts()[key[2]]};
    const Face &f0 = c[0]->local.face, &f1 = c[1]->local.face, &f2 = c[2]->local.face;
    Vec2 p;
    if (!(SolveFaces(f0, f1, phi, &p) || SolveFaces(f0, f2, phi, &p) || SolveFaces(f1, f2, phi, &p))) return false;
    const double tol = kEventOnSegment;
    for (const ContactDef* cd : c) {
      Vec2 p0, p1;
      cd->local.Segment(phi, &p0, &p1);
      if (geometry::PointSegmentDistance(p, p0, p1) > tol) return false;
    }
    const geometry::Box& wb = model_.local_box();
    if (p.x < wb.xmin - tol || p.x > wb.xmax + tol || p.y < wb.ymin - tol || p.y > wb.ymax + tol) return false;
    return !model_.DeepInsideObstacle(phi, model_.frame().ToWorld(p), tol * model_.frame().size);
  }

  // The candidates sorted, those closer than the tolerance merged into the most exact (range
  // ends, then closed-form parallel orientations, then roots), each with its parallel flag and
  // the root clusters merged into it.
  std::vector<Candidate> Merged() {
    std::sort(out_.begin(), out_.end(), [](const Candidate& x, const Candidate& y) { return x.phi < y.phi; });
    auto rank = [](fmp::v1::CriticalKind k) {
      return k == fmp::v1::CRITICAL_KIND_RANGE_END ? 0 : k == fmp::v1::CRITICAL_KIND_PARALLEL ? 1 : 2;
    };
    std::vector<Candidate> merged;
    for (size_t i = 0; i < out_.size();) {
      size_t j = i;
      Candidate best = out_[i];
      for (; j < out_.size() && out_[j].phi - out_[i].phi <= kPhiTolerance; ++j)
        if (rank(out_[j].kind) < rank(best.kind)) best = out_[j];
      merged.push_back(best);
      i = j;
    }
    std::sort(clusters_.begin(), clusters_.end(), [](const Cluster& x, const Cluster& y) { return x.phi < y.phi; });
    for (Candidate& c : merged) {
      auto near = std::lower_bound(parallel_.begin(), parallel_.end(), c.phi - kPhiTolerance);
      c.at_parallel =
          c.kind == fmp::v1::CRITICAL_KIND_PARALLEL || (near != parallel_.end() && *near <= c.phi + kPhiTolerance);
      auto cl = std::lower_bound(clusters_.begin(), clusters_.end(), c.phi - kPhiTolerance,
                                 [](const Cluster& x, double phi) { return x.phi < phi; });
      for (; cl != clusters_.end() && cl->phi <= c.phi + kPhiTolerance; ++cl) {
        c.cluster_rad = std::max(c.cluster_rad, cl->rad);
        c.cluster_contacts.insert(c.cluster_contacts.end(), cl->contacts.begin(), cl->contacts.end());
      }
      std::sort(c.cluster_contacts.begin(), c.cluster_contacts.end());
      c.cluster_contacts.erase(std::unique(c.cluster_contacts.begin(), c.cluster_contacts.end()),
                               c.cluster_contacts.end());
    }
    return merged;
  }

  const Model& model_;
  CandidateStats& st_;
  const CandidateBudget& budget_;
  const double lo_, hi_;
  std::vector<Candidate> out_;
  std::vector<double> parallel_;
  std::vector<int> active_;
  geometry::BBox workspace_;
  std::set<std::array<int, 3>> done_;
  std::vector<Cluster> clusters_;
  std::vector<std::map<int, std::vector<int>>> chunk_adjacency_;  // by chunk (CheckTripleBudget)
};

}  // namespace

std::vector<Candidate> CriticalCandidates(const Model& model, CandidateStats* stats, const CandidateBudget& budget) {
  CandidateStats local;
  return CandidateFinder(model, stats ? stats : &local, budget).Run();
}

}  // namespace fmp::cspace
