#include "uncertainty/damper.h"

#include <cmath>

#include "uncertainty/force_domain.h"
#include "uncertainty/tolerances.h"

namespace fmp::uncertainty {

double Dot3(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

namespace {

Vec3 Add(Vec3 a, const Vec3& b, double s = 1) {
  for (int k = 0; k < 3; ++k) a[k] += s * b[k];
  return a;
}
Vec3 Mul(const Vec3& A, const Vec3& v) { return {A[0] * v[0], A[1] * v[1], A[2] * v[2]}; }
double Norm3(const Vec3& v) { return std::sqrt(Dot3(v, v)); }

// Solves the n x n system M x = b (n <= 3) by Gaussian elimination with partial pivoting; false if
// singular.
bool Solve(std::vector<std::vector<double>> M, std::vector<double> b, std::vector<double>* x) {
  const size_t n = b.size();
  for (size_t c = 0; c < n; ++c) {
    size_t p = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::fabs(M[r][c]) > std::fabs(M[p][c])) p = r;
    if (std::fabs(M[p][c]) < kDamperPivot) return false;
    std::swap(M[p], M[c]);
    std::swap(b[p], b[c]);
    for (size_t r = c + 1; r < n; ++r) {
      double f = M[r][c] / M[c][c];
      for (size_t k = c; k < n; ++k) M[r][k] -= f * M[c][k];
      b[r] -= f * b[c];
    }
  }
  x->assign(n, 0);
  for (size_t c = n; c-- > 0;) {
    double s = b[c];
    for (size_t k = c + 1; k < n; ++k) s -= M[c][k] * (*x)[k];
    (*x)[c] = s / M[c][c];
  }
  return true;
}

// One assignment of modes (no two contacts in contact with one sticking: that is a jam): the
// reaction directions W_j and constraint rows C_k, solved for the multipliers, then checked.
bool TryModes(const std::vector<DamperContact>& cs, const std::vector<ContactMode>& modes, const Vec3& v_c,
              const Vec3& A, double scale, DamperSolution* out) {
  std::vector<Vec3> W, C;
  std::vector<int> owner;
  for (size_t i = 0; i < cs.size(); ++i) {
    const DamperContact& c = cs[i];
    switch (modes[i]) {
      case ContactMode::kLeave:
        break;
      case ContactMode::kSlidePositive:
      case ContactMode::kSlideNegative: {
        double s = modes[i] == ContactMode::kSlidePositive ? 1 : -1;
        W.push_back(Add(c.N, c.T, -s * c.mu));  // friction opposes the slip
        C.push_back(c.N);
        owner.push_back(static_cast<int>(i));
        break;
      }
      case ContactMode::kStick:
        W.push_back(c.N);
        W.push_back(c.T);
        C.push_back(c.N);
        C.push_back(c.T);
        owner.push_back(static_cast<int>(i));
        owner.push_back(static_cast<int>(i));
        break;
    }
  }
  std::vector<double> lambda;
  if (!W.empty()) {
    std::vector<std::vector<double>> M(C.size(), std::vector<double>(W.size()));
    std::vector<double> rhs(C.size());
    for (size_t k = 0; k < C.size(); ++k) {
      for (size_t j = 0; j < W.size(); ++j) M[k][j] = Dot3(C[k], Mul(A, W[j]));
      rhs[k] = -Dot3(C[k], v_c);
    }
    if (!Solve(M, rhs, &lambda)) return false;
  }
  const double tol = kSignTolerance * 1e3 * scale;
  DamperSolution s;
  s.modes = modes;
  s.reactions.assign(cs.size(), {0, 0, 0});
  s.velocity = v_c;
  size_t j = 0;
  for (size_t i = 0; i < cs.size(); ++i) {
    const DamperContact& c = cs[i];
    if (modes[i] == ContactMode::kLeave) continue;
    if (modes[i] == ContactMode::kStick) {
      double ln = lambda[j], lt = lambda[j + 1];
      // A held contact carries a positive normal reaction (zero is the leaving mode).
      if (!(ln > tol) || std::fabs(lt) > c.mu * ln + tol) return false;
      s.reactions[i] = Add(Mul({ln, ln, ln}, c.N), Mul({lt, lt, lt}, c.T));
      j += 2;
    } else {
      if (!(lambda[j] > tol)) return false;
      s.reactions[i] = Mul({lambda[j], lambda[j], lambda[j]}, W[j]);
      ++j;
    }
    s.velocity = Add(s.velocity, Mul(A, s.reactions[i]));
  }
  for (size_t i = 0; i < cs.size(); ++i) {
    double vn = Dot3(cs[i].N, s.velocity), vt = Dot3(cs[i].T, s.velocity);
    if (modes[i] == ContactMode::kLeave && vn < -tol) return false;
    if (modes[i] == ContactMode::kSlidePositive && !(vt > tol)) return false;
    if (modes[i] == ContactMode::kSlideNegative && !(vt < -tol)) return false;
  }
  *out = s;
  return true;
}

}  // namespace

std::string ContactModeName(ContactMode m) {
  switch (m) {
    case ContactMode::kLeave:
      return "leave";
    case ContactMode::kSlidePositive:
      return "slide+";
    case ContactMode::kSlideNegative:
      return "slide-";
    case ContactMode::kStick:
      return "stick";
  }
  return "?";
}

std::string DamperSolution::Describe() const {
  if (jam) return "jam";
  if (modes.size() == 1) return modes[0] == ContactMode::kStick ? "stick (pivot)" : ContactModeName(modes[0]);
  bool l0 = modes[0] == ContactMode::kLeave, l1 = modes[1] == ContactMode::kLeave;
  if (l0 && l1) return "leave both";
  if (!l0 && !l1)
    return "slide along the C-edge (" + ContactModeName(modes[0]) + ", " + ContactModeName(modes[1]) + ")";
  int kept = l0 ? 1 : 0;
  return "break contact " + std::to_string(l0 ? 1 : 2) + ", " +
         (modes[kept] == ContactMode::kStick ? std::string("stick (pivot)") : ContactModeName(modes[kept])) +
         " at contact " + std::to_string(kept + 1);
}

Vec3 StopReaction(const Vec3& v_c, const Vec3& A) {
  return {-v_c[0] / A[0], -v_c[1] / A[1], A[2] == 0 ? 0.0 : -v_c[2] / A[2]};
}

bool MayStop(const std::vector<Vec3>& reactions, const Vec3& v_c, const Vec3& A) {
  if (A[2] != 0) return ConeContains(reactions, StopReaction(v_c, A));
  std::vector<Vec3> planar = reactions;
  for (Vec3& g : planar) g[2] = 0;
  return ConeContains(planar, StopReaction(v_c, A));
}

std::vector<DamperSolution> SolveDamper(const std::vector<DamperContact>& cs, const Vec3& v_c, const Vec3& A) {
  std::vector<DamperSolution> out;
  const double scale = Norm3(v_c) * (1 + Norm3(A));
  const ContactMode all[4] = {ContactMode::kLeave, ContactMode::kSlidePositive, ContactMode::kSlideNegative,
                              ContactMode::kStick};
  DamperSolution s;
  if (cs.size() == 1) {
    for (ContactMode m : all)
      if (TryModes(cs, {m}, v_c, A, scale, &s)) out.push_back(s);
    return out;
  }
  // The orientation held (A[2] == 0): only the translation complies, and two contacts whose
  // translational normals are parallel (an edge flush on a face) constrain it as one: the motion is
  // that of the first (the load shared between them is not determined, and not needed).
  const bool held = A[2] == 0;
  if (held && std::fabs(cs[0].N[0] * cs[1].N[1] - cs[0].N[1] * cs[1].N[0]) <= kParallelNormals &&
      cs[0].N[0] * cs[1].N[0] + cs[0].N[1] * cs[1].N[1] > 0) {
    for (ContactMode m : all)
      if (TryModes({cs[0]}, {m}, v_c, A, scale, &s)) {
        s.modes = {m, m};
        s.reactions = {s.reactions[0], {0, 0, 0}};
        out.push_back(s);
      }
    return out;
  }
  for (ContactMode m0 : all)
    for (ContactMode m1 : all) {
      bool held0 = m0 != ContactMode::kLeave, held1 = m1 != ContactMode::kLeave;
      if (held0 && held1 && (m0 == ContactMode::kStick || m1 == ContactMode::kStick)) continue;  // jam, below
      if (TryModes(cs, {m0, m1}, v_c, A, scale, &s)) out.push_back(s);
    }
  // Jam: v_o = 0, so R = -B v_c must lie in the sum of the two friction cones (with the orientation
  // held, in the translations: the robot supplies any torque).
  Vec3 need = StopReaction(v_c, A);
  std::vector<Vec3> gens;
  for (const DamperContact& c : cs) {
    gens.push_back(Add(c.N, c.T, c.mu));
    gens.push_back(Add(c.N, c.T, -c.mu));
  }
  if (held)
    for (Vec3& g : gens) g[2] = 0;
  if (ConeContains(gens, need)) {
    DamperSolution j;
    j.jam = true;
    j.modes = {ContactMode::kStick, ContactMode::kStick};
    j.velocity = {0, 0, 0};
    j.reactions.assign(2, {0, 0, 0});
    // Two-generator decomposition: need = a e0+ + b e0- + c e1+ + d e1-; find it by trying each
    // triple of generators (Caratheodory in R^3).
    for (int skip = 0; skip < 4; ++skip) {
      std::vector<int> idx;
      for (int k = 0; k < 4; ++k)
        if (k != skip) idx.push_back(k);
      std::vector<std::vector<double>> M(3, std::vector<double>(3));
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M[r][c] = gens[idx[c]][r];
      std::vector<double> w;
      if (!Solve(M, {need[0], need[1], need[2]}, &w)) continue;
      if (w[0] < -kNegativeWeight || w[1] < -kNegativeWeight || w[2] < -kNegativeWeight) continue;
      for (int c = 0; c < 3; ++c)
        j.reactions[idx[c] / 2] = Add(j.reactions[idx[c] / 2], gens[idx[c]], std::max(0.0, w[c]));
      break;
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace fmp::uncertainty
