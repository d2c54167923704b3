#include "execute/estimate.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fmp::execute {

namespace {

// The signed distance of (x, y) to the contact's face line at phi (normal n to its left), and n.
bool FaceDistance(const cspace::ContactDef& def, double x, double y, double phi, double* g, double* nx, double* ny) {
  cspace::Vec2 p0, p1;
  def.Segment(phi, &p0, &p1);
  const double tx = p1.x - p0.x, ty = p1.y - p0.y, len = std::hypot(tx, ty);
  if (!(len > 0)) return false;
  *nx = -ty / len, *ny = tx / len;
  *g = *nx * (x - p0.x) + *ny * (y - p0.y);
  return true;
}

geometry::Vec2 Centroid(const geometry::Ring& ring) {
  geometry::Vec2 c;
  for (const geometry::Vec2& v : ring) c = c + v;
  return (1.0 / ring.size()) * c;
}

double MaxDistance(const geometry::Ring& ring, geometry::Vec2 from) {
  double r = 0;
  for (const geometry::Vec2& v : ring) r = std::max(r, geometry::Norm(v - from));
  return r;
}

// The rotation about a centroid that moves no vertex within r of it by more than eps.
double RigidRotation(double eps, double r) { return r > 0 ? 2 * std::asin(std::min(1.0, eps / (2 * r))) : 0; }

// Solves M x = b (n x n, symmetric positive definite here: Gauss elimination with partial pivoting).
std::vector<double> SolveDense(std::vector<double> M, std::vector<double> b) {
  const size_t n = b.size();
  for (size_t p = 0; p < n; ++p) {
    size_t piv = p;
    for (size_t r = p + 1; r < n; ++r)
      if (std::abs(M[r * n + p]) > std::abs(M[piv * n + p])) piv = r;
    if (piv != p) {
      for (size_t c = 0; c < n; ++c) std::swap(M[p * n + c], M[piv * n + c]);
      std::swap(b[p], b[piv]);
    }
    const double d = M[p * n + p];
    if (d == 0) continue;
    for (size_t r = p + 1; r < n; ++r) {
      const double q = M[r * n + p] / d;
      if (q == 0) continue;
      for (size_t c = p; c < n; ++c) M[r * n + c] -= q * M[p * n + c];
      b[r] -= q * b[p];
    }
  }
  std::vector<double> x(n, 0.0);
  for (size_t i = n; i-- > 0;) {
    double s = b[i];
    for (size_t c = i + 1; c < n; ++c) s -= M[i * n + c] * x[c];
    x[i] = M[i * n + i] != 0 ? s / M[i * n + i] : 0;
  }
  return x;
}

}  // namespace

EstimateModel EstimateModelOf(const io::TaskModel& task, bool rotation) {
  EstimateModel m;
  const bool placement = task.deviation == io::DeviationModel::kPlacement;
  const geometry::Ring& ring_m = task.manipulated.ring;
  const geometry::Vec2 centre_m = Centroid(ring_m);
  const double r_m = MaxDistance(ring_m, centre_m);    // M's vertices about its centroid
  const double lever_m = MaxDistance(ring_m, {0, 0});  // ... and about the reference point
  // M's rotation in the gripper about its centroid moves the reference point too.
  const double grip_rotation = placement ? task.theta_m_rad : RigidRotation(task.eps_m_mm, r_m);
  const double grip_shift = 2 * std::sin(grip_rotation / 2) * geometry::Norm(centre_m);
  double largest_static = 0;
  for (const io::PolygonModel& s : task.statics) {
    const geometry::Vec2 c = Centroid(s.ring);
    const double r = MaxDistance(s.ring, c);
    largest_static = std::max(largest_static, r);
    m.pivots.push_back(c);
    m.translation_mm.push_back(task.eps_pr_mm + task.eps_s_mm + task.eps_m_mm + grip_shift);
    m.rotation_rad.push_back(!rotation ? 0 : placement ? task.theta_s_rad : RigidRotation(task.eps_s_mm, r));
  }
  m.grip_mm = task.eps_m_mm;
  m.goal_phi_rad = task.goal.phi_rad;
  m.phi_rad = rotation ? task.eps_phir_rad + grip_rotation : 0;
  m.static_shape_mm = placement ? task.sigma_s_mm : task.eps_s_mm;
  m.manipulated_shape_mm = placement ? task.sigma_m_mm : task.eps_m_mm;
  m.row_bound_mm = task.eps_pr_mm + io::VertexDeviationMm(task, true, largest_static) +
                   io::VertexDeviationMm(task, false, r_m) + lever_m * task.eps_phir_rad;
  return m;
}

namespace {

// The model with every bound below kNegligibleBound set to 0 (not estimated).
EstimateModel WithoutNegligibleBounds(EstimateModel m) {
  const auto fix = [](double& bound) {
    if (bound < kNegligibleBound) bound = 0;
  };
  for (double& b : m.translation_mm) fix(b);
  for (double& b : m.rotation_rad) fix(b);
  fix(m.grip_mm), fix(m.phi_rad), fix(m.static_shape_mm), fix(m.manipulated_shape_mm);
  return m;
}

}  // namespace

OffsetEstimate::OffsetEstimate(EstimateModel model)
    : model_(WithoutNegligibleBounds(std::move(model))), u_(3 * model_.pivots.size() + 3, 0.0) {}

int OffsetEstimate::VertexOf(bool manipulated, int object, geometry::Vec2 at) {
  for (size_t k = 0; k < vertices_.size(); ++k) {
    const Vertex& v = vertices_[k];
    if (v.manipulated == manipulated && v.object == object && v.at.x == at.x && v.at.y == at.y)
      return static_cast<int>(k);
  }
  vertices_.push_back({manipulated, object, at});
  return static_cast<int>(vertices_.size() - 1);
}

bool OffsetEstimate::AddContact(const cspace::ContactDef& def, const graph::Config& c) {
  const int object = def.proto.static_object();
  if (object < 0 || object >= objects()) return false;
  const bool type_a = def.proto.type() == fmp::v1::Contact::TYPE_A;
  if (!type_a && def.proto.type() != fmp::v1::Contact::TYPE_B) return false;
  double g, nx, ny;
  if (!FaceDistance(def, c.x, c.y, c.phi, &g, &nx, &ny) || std::abs(g) > model_.row_bound_mm) return false;
  double gp, gm, n1, n2;
  if (!FaceDistance(def, c.x, c.y, c.phi + kPhiStepRad, &gp, &n1, &n2) ||
      !FaceDistance(def, c.x, c.y, c.phi - kPhiStepRad, &gm, &n1, &n2))
    return false;
  const double dg_dphi = (gp - gm) / (2 * kPhiStepRad);
  const geometry::Vec2 p = model_.pivots[object], n{nx, ny};
  // n . J (c - p_j) with J (v_x, v_y) = (-v_y, v_x): the rotation's lever.
  const double lever = nx * -(c.y - p.y) + ny * (c.x - p.x);
  Row r;
  r.object = object;
  r.a[0] = nx, r.a[1] = ny, r.a[2] = lever + dg_dphi, r.a[3] = dg_dphi;
  // -((R(c_phi) - R(phi_g))^T n) . g
  const geometry::Vec2 turned = geometry::Rotate(-c.phi, n) - geometry::Rotate(-model_.goal_phi_rad, n);
  r.a[4] = -turned.x, r.a[5] = -turned.y;
  r.g = g;
  // g = n . (c + R a - b) for the touching points a (of M) and b (static): their shape errors enter
  // as n . d_b - (R^T n) . d_a, the edge's point interpolated between its two vertices.
  const geometry::Vec2 m_n = geometry::Rotate(-c.phi, n);  // R(phi)^T n
  auto share = [](geometry::Vec2 q, geometry::Vec2 e0, geometry::Vec2 e1) {
    const geometry::Vec2 d = e1 - e0;
    const double len2 = geometry::Dot(d, d);
    return len2 > 0 ? std::clamp(geometry::Dot(q - e0, d) / len2, 0.0, 1.0) : 0.0;
  };
  if (!type_a) {  // M's vertex a0 on the static edge [b0, b1]
    const double s =
        share({c.x + geometry::Rotate(c.phi, def.a0).x, c.y + geometry::Rotate(c.phi, def.a0).y}, def.b0, def.b1);
    if (model_.static_shape_mm > 0) {
      r.shape.push_back({VertexOf(false, object, def.b0), (1 - s) * n});
      r.shape.push_back({VertexOf(false, object, def.b1), s * n});
    }
    if (model_.manipulated_shape_mm > 0) r.shape.push_back({VertexOf(true, -1, def.a0), -1.0 * m_n});
  } else {  // the static vertex b0 on M's edge [a0, a1]
    const double s = share(geometry::Rotate(-c.phi, def.b0 - geometry::Vec2{c.x, c.y}), def.a0, def.a1);
    if (model_.static_shape_mm > 0) r.shape.push_back({VertexOf(false, object, def.b0), n});
    if (model_.manipulated_shape_mm > 0) {
      r.shape.push_back({VertexOf(true, -1, def.a0), -(1 - s) * m_n});
      r.shape.push_back({VertexOf(true, -1, def.a1), -s * m_n});
    }
  }
  rows_.push_back(r);
  Solve();
  return true;
}

// The unknowns (the parameters with a bound; with shape, the shape error of every vertex seen)
// that satisfy the rows to kRowNoiseMm and are smallest in units of their bounds, from the normal
// equations of the whitened problem: the rigid parameters into *u, and the largest residual of a
// row the rigid parameters alone leave.
double OffsetEstimate::Fit(bool shape, std::vector<double>* u, int* rank) const {
  std::vector<int> param;     // the parameters with a bound: index into u_
  std::vector<double> prior;  // 1 / bound^2
  for (int j = 0; j < objects(); ++j) {
    for (int d = 0; d < 2; ++d)
      if (model_.translation_mm[j] > 0)
        param.push_back(3 * j + d), prior.push_back(1 / std::pow(model_.translation_mm[j], 2));
    if (model_.rotation_rad[j] > 0)
      param.push_back(3 * j + 2), prior.push_back(1 / std::pow(model_.rotation_rad[j], 2));
  }
  if (model_.phi_rad > 0) param.push_back(Common()), prior.push_back(1 / std::pow(model_.phi_rad, 2));
  for (int d = 1; d <= 2; ++d)
    if (model_.grip_mm > 0) param.push_back(Common() + d), prior.push_back(1 / std::pow(model_.grip_mm, 2));
  // Then two unknowns per vertex seen (its shape error's x and y).
  const size_t np = param.size(), n = np + (shape ? 2 * vertices_.size() : 0);
  std::vector<double> M(n * n, 0.0), b(n, 0.0);
  for (size_t i = 0; i < np; ++i) M[i * n + i] += prior[i];
  for (size_t k = 0; shape && k < vertices_.size(); ++k) {
    const double sigma = vertices_[k].manipulated ? model_.manipulated_shape_mm : model_.static_shape_mm;
    for (int d = 0; d < 2; ++d) M[(np + 2 * k + d) * (n + 1)] += 1 / (sigma * sigma);
  }
  const double w = 1 / (kRowNoiseMm * kRowNoiseMm);
  std::vector<std::vector<double>> rigid_rows;  // each row's coefficients of the parameters
  std::vector<double> a(n);
  for (const Row& r : rows_) {
    std::fill(a.begin(), a.end(), 0.0);
    for (size_t i = 0; i < np; ++i) {
      const int q = param[i];
      if (q >= Common())
        a[i] = r.a[3 + q - Common()];
      else if (q / 3 == r.object)
        a[i] = r.a[q % 3];
    }
    rigid_rows.emplace_back(a.begin(), a.begin() + np);
    if (shape)
      for (const auto& [k, coef] : r.shape) a[np + 2 * k] += coef.x, a[np + 2 * k + 1] += coef.y;
    for (size_t i = 0; i < n; ++i) {
      if (a[i] == 0) continue;
      for (size_t j = 0; j < n; ++j) M[i * n + j] += w * a[i] * a[j];
      b[i] += w * a[i] * r.g;
    }
  }
  const std::vector<double> x = SolveDense(M, b);
  u->assign(u_.size(), 0.0);
  for (size_t i = 0; i < np; ++i) (*u)[param[i]] = x[i];
  double worst = 0;
  for (size_t r = 0; r < rows_.size(); ++r) {
    double fit = 0;
    for (size_t i = 0; i < np; ++i) fit += rigid_rows[r][i] * x[i];
    worst = std::max(worst, std::abs(fit - rows_[r].g));
  }
  if (rank) *rank = Rank(rigid_rows, np);
  return worst;
}

// The rows' rank in the rigid parameters (scaled to unit rows, Gaussian elimination to
// kRankPivot): how many of them a rigid fit needs.
int OffsetEstimate::Rank(std::vector<std::vector<double>> rows, size_t columns) {
  for (auto& r : rows) {
    double norm = 0;
    for (double v : r) norm += v * v;
    norm = std::sqrt(norm);
    if (norm > 0)
      for (double& v : r) v /= norm;
  }
  int rank = 0;
  for (size_t c = 0; c < columns && rank < static_cast<int>(rows.size()); ++c) {
    size_t piv = rank;
    for (size_t r = rank; r < rows.size(); ++r)
      if (std::abs(rows[r][c]) > std::abs(rows[piv][c])) piv = r;
    if (std::abs(rows[piv][c]) < kRankPivot) continue;
    std::swap(rows[piv], rows[rank]);
    for (size_t r = rank + 1; r < rows.size(); ++r) {
      const double q = rows[r][c] / rows[rank][c];
      for (size_t k = c; k < columns; ++k) rows[r][k] -= q * rows[rank][k];
    }
    ++rank;
  }
  return rank;
}

bool OffsetEstimate::WithinBounds(const std::vector<double>& u) const {
  for (int j = 0; j < objects(); ++j)
    if (std::hypot(u[3 * j], u[3 * j + 1]) > model_.translation_mm[j] ||
        std::abs(u[3 * j + 2]) > model_.rotation_rad[j])
      return false;
  return std::abs(u[Common()]) <= model_.phi_rad && std::hypot(u[Common() + 1], u[Common() + 2]) <= model_.grip_mm;
}

// The estimate. A rigid motion alone explains the rows when its fit leaves every row within
// kRigidResidualMm, within the bounds of every parameter, and the rows over-determine it (more
// distinct rows than its rank): shape errors would agree with one rigid motion the bounds allow on
// every row only by coincidence, so the rigid fit is taken.
// Otherwise the shape errors take their share (the fit with every vertex's deviation).
void OffsetEstimate::Solve() {
  std::vector<double> u;
  int rank = 0;
  const double rigid_residual = Fit(false, &u, &rank);
  if (!(rigid_residual <= kRigidResidualMm && DistinctRows() > rank && WithinBounds(u)) &&
      (model_.static_shape_mm > 0 || model_.manipulated_shape_mm > 0))
    Fit(true, &u, nullptr);
  u_ = u;
  // Conservative: every parameter within its bound.
  for (int j = 0; j < objects(); ++j) {
    const double norm = std::hypot(u_[3 * j], u_[3 * j + 1]), bound = model_.translation_mm[j];
    if (norm > bound) u_[3 * j] *= bound / norm, u_[3 * j + 1] *= bound / norm;
    u_[3 * j + 2] = std::clamp(u_[3 * j + 2], -model_.rotation_rad[j], model_.rotation_rad[j]);
  }
  u_[Common()] = std::clamp(u_[Common()], -model_.phi_rad, model_.phi_rad);
  const double grip = std::hypot(u_[Common() + 1], u_[Common() + 2]);
  if (grip > model_.grip_mm) u_[Common() + 1] *= model_.grip_mm / grip, u_[Common() + 2] *= model_.grip_mm / grip;
}

// Rows that test something the others do not: a row whose coefficients (rigid and shape) and
// distance agree with an earlier one's to kSameRowMm is the same contact seen again at the same
// place.
int OffsetEstimate::DistinctRows() const {
  int distinct = 0;
  for (size_t i = 0; i < rows_.size(); ++i) {
    bool same = false;
    for (size_t j = 0; j < i && !same; ++j) {
      const Row &a = rows_[i], &b = rows_[j];
      if (a.object != b.object || a.shape.size() != b.shape.size() || std::abs(a.g - b.g) > kSameRowMm) continue;
      double d = 0;
      for (int k = 0; k < 6; ++k)
        d = std::max(d, std::abs(a.a[k] - b.a[k]) * (k == 2 || k == 3 ? kSameRowLeverRad : 1.0));
      for (size_t k = 0; k < a.shape.size(); ++k)
        d = std::max(
            d, a.shape[k].first != b.shape[k].first ? INFINITY : geometry::Norm(a.shape[k].second - b.shape[k].second));
      same = d <= kSameRowMm;
    }
    distinct += !same;
  }
  return distinct;
}

graph::Config OffsetEstimate::Apply(const graph::Config& c, int object) const {
  if (object < 0 || object >= objects()) return c;
  const double th = theta(object);
  const geometry::Vec2 p = model_.pivots[object];
  const geometry::Vec2 g = geometry::Rotate(c.phi, grip()) - geometry::Rotate(model_.goal_phi_rad, grip());
  return {c.x - x(object) + th * (c.y - p.y) + g.x, c.y - y(object) - th * (c.x - p.x) + g.y, c.phi - th - psi()};
}

}  // namespace fmp::execute
