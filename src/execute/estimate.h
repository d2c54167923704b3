// Estimate-parameters (thesis 4.5.1; the thesis' section 3.5 is not available, docs/EXECUTION.md
// "Estimate-parameters"): where the static objects really are relative to the measured
// configurations, from the contacts identified so far, in the model the task's uncertainty
// declaration states (io::TaskModel::deviation) and nothing more.
//
// Model. Each static object j is displaced rigidly (a translation t_j, which also carries the
// sensing offset and M's displacement in the gripper at the goal's orientation, and a rotation
// theta_j about the object's vertex centroid p_j); M is displaced in the gripper by g (M's frame:
// where M has turned from the goal's orientation phi_g, its displacement turns with it); the measured
// orientation is offset by psi (the sensing error and M's rotation in the gripper); and on top of
// that every vertex may deviate by its shape allowance (a static vertex by d_b, world frame; a
// vertex of M by d_a, M's frame). The nominal configuration of a measured c touching object j is, to
// first order,
//   W_j(c) = (c_xy - t_j - theta_j J (c_xy - p_j) + (R(c_phi) - R(phi_g)) g, c_phi - theta_j - psi),
// J the rotation by +90 degrees, and at an identified contact of object j W_j(c) lies on the
// contact's nominal C-face up to the shape errors of its two touching points (the vertex, and the
// edge's point interpolated between its two vertices):
//   n . t_j + theta_j (n . J (c_xy - p_j) + dg/dphi) + psi dg/dphi - ((R(c_phi) - R(phi_g))^T n) . g
//     + n . d_b - (R(c_phi)^T n) . d_a = g(c),
// g(c) the signed distance of c to the face at fixed phi, n its unit normal at c's orientation.
//
// Each unknown has the bound the declaration allows (EstimateModel: t_j within eps_pr + eps_s +
// eps_m; theta_j within theta_s under placement, within the rigid rotation 2 asin(eps_s / 2 r_j)
// that moves no vertex by more than eps_s under per-vertex; g within eps_m; psi within eps_phir
// plus theta_m or the grip's rigid rotation; a vertex's shape error within sigma_s, sigma_m under
// placement, eps_s, eps_m under per-vertex). A rigid motion alone is the estimate when it explains
// every row (to kRigidResidualMm) and the rows over-determine it: independent shape errors agree
// with one rigid motion only by coincidence. Otherwise the estimate is the smallest in those bounds'
// units that satisfies every row (the maximum-a-posteriori estimate of Gaussian priors with those
// scales): a residual is fitted as a rigid motion only as far as shape errors within their
// allowance do not explain it more cheaply (the same vertex seen again, or an edge seen at two
// points, adds nothing the vertex's own deviation does not explain). Conservative: a row farther
// than the bound (every deviation together) from its face is refused, and every parameter is
// clamped to its bound. The executor runs the remaining motions at W_j(c), j the object of the
// motion's contacts.
#pragma once

#include <vector>

#include "cspace/model.h"
#include "geometry/types.h"
#include "graph/arcs.h"
#include "io/task.h"

namespace fmp::execute {

// dg/dphi by central differences of this step, rad.
constexpr double kPhiStepRad = 1e-6;
// A row holds to this (mm): the first-order model's error and rounding, far below any allowance.
constexpr double kRowNoiseMm = 1e-4;
// A rigid motion explains the rows when its fit leaves none farther than this (mm): the first-order
// model's error (theta |t| + theta^2 L: 4e-4 mm for 0.002 rad, 0.16 mm and 30 mm) with a margin,
// far below a shape allowance.
constexpr double kRigidResidualMm = 2e-3;
// Two rows are the same contact seen again at the same place when their distances and coefficients
// agree to this (the coefficients of the rotations, mm per rad, scaled by kSameRowLeverRad).
constexpr double kSameRowMm = 1e-3;
constexpr double kSameRowLeverRad = 1e-3;
// A pivot below this (rows scaled to unit norm) does not add to the rows' rank.
constexpr double kRankPivot = 1e-6;
// A bound below this (mm, or rad) is no freedom: its parameter is fixed at zero. A millionth of
// kRowNoiseMm, nothing the rows could tell; below 1e-154 the prior 1 / bound^2 overflowed to inf
// (a task's sigma_m_mm of 1e-300, within its range) and filled the estimate with NaN.
constexpr double kNegligibleBound = 1e-10;

// What the declaration lets the estimate fit (docs/EXECUTION.md "Estimate-parameters").
struct EstimateModel {
  std::vector<geometry::Vec2> pivots;  // each static object's vertex centroid
  std::vector<double> translation_mm;  // bound of |t_j|
  std::vector<double> rotation_rad;    // bound of |theta_j| (0: not estimated)
  double grip_mm = 0;                  // bound of |g| (0: not estimated)
  double goal_phi_rad = 0;             // phi_g: the orientation at which t_j carries g
  double phi_rad = 0;                  // bound of |psi| (0: not estimated)
  double static_shape_mm = 0;          // a static vertex's shape allowance (0: none)
  double manipulated_shape_mm = 0;     // a vertex of M's shape allowance (0: none)
  double row_bound_mm = 0;             // a row farther than this from its face is refused
};
// The model of a task's declaration (the task at the plan's uncertainty scale). rotation: estimate
// the rotations (false: translations only, execute --translation-only).
EstimateModel EstimateModelOf(const io::TaskModel& task, bool rotation = true);

class OffsetEstimate {
 public:
  explicit OffsetEstimate(EstimateModel model);
  // The measured configuration lies on the contact's face (def). False (nothing added) when the
  // face is a point (vertex on vertex) or the row is farther than the bound from it.
  bool AddContact(const cspace::ContactDef& def, const graph::Config& measured);
  // The measured configuration in the nominal C-space of static object j: W_j(c).
  graph::Config Apply(const graph::Config& measured, int object) const;
  int rows() const { return static_cast<int>(rows_.size()); }
  double x(int object) const { return u_[3 * object]; }
  double y(int object) const { return u_[3 * object + 1]; }
  double theta(int object) const { return u_[3 * object + 2]; }
  double psi() const { return u_[Common()]; }
  geometry::Vec2 grip() const { return {u_[Common() + 1], u_[Common() + 2]}; }
  int objects() const { return static_cast<int>(model_.pivots.size()); }

 private:
  // u_: t_x, t_y, theta of each object, then psi, g_x, g_y.
  int Common() const { return 3 * objects(); }
  struct Row {
    int object = -1;
    double a[6] = {};  // coefficients of t_x, t_y, theta (of its object), psi, g_x, g_y
    std::vector<std::pair<int, geometry::Vec2>> shape;  // (vertex, coefficient of its shape error)
    double g = 0;
  };
  struct Vertex {  // a vertex whose shape error a row sees
    bool manipulated = false;
    int object = -1;
    geometry::Vec2 at;  // nominal: world (static), M's frame (manipulated)
  };
  int VertexOf(bool manipulated, int object, geometry::Vec2 at);
  double Fit(bool shape, std::vector<double>* u, int* rank) const;
  static int Rank(std::vector<std::vector<double>> rows, size_t columns);
  int DistinctRows() const;
  bool WithinBounds(const std::vector<double>& u) const;
  void Solve();
  EstimateModel model_;
  std::vector<Row> rows_;
  std::vector<Vertex> vertices_;
  std::vector<double> u_;
};

}  // namespace fmp::execute
