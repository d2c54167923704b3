// Arcs in cells (thesis eq. 4.3-4.6, reparameterized by s in [0, 1], DESIGN.md section 8): a point
// of a C-prism or C-item in cell coordinates, the conversion from a configuration to them, the
// configuration at s along an arc, and its length in q = (x, y, rho * phi).
#pragma once

#include <vector>

#include "cspace/cedge.h"
#include "cspace/model.h"
#include "graph.pb.h"

namespace fmp::graph {

using cspace::Vec2;

struct Config {
  double x = 0, y = 0, phi = 0;  // mm, mm, rad
};

// Distance in q between two configurations.
double QDistance(const Config& a, const Config& b, double rho);

enum class CellKind { kPrism, kItem, kCEdge };

// The number of C-edges that span a cell of the kind: 3 (prism), 2 (item), 1 (C-edge).
int CEdgeCount(CellKind kind);

struct CellArc {
  CellKind cell_kind = CellKind::kPrism;
  std::vector<cspace::CEdgeDef> cedges;  // 3 (prism), 2 (item), 1 (C-edge)
  fmp::v1::CellPoint from, to;
};

// The configuration at a cell point (cedges: CEdgeCount(kind) of them).
// The cell point (alpha, beta, phi).
inline fmp::v1::CellPoint MakeCellPoint(double alpha, double beta, double phi) {
  fmp::v1::CellPoint p;
  p.set_alpha(alpha);
  p.set_beta(beta);
  p.set_phi(phi);
  return p;
}

Config AtCellPoint(const cspace::Model& model, CellKind kind, const cspace::CEdgeDef* cedges,
                   const fmp::v1::CellPoint& p);
Config AtCellPoint(const cspace::Model& model, CellKind kind, const std::vector<cspace::CEdgeDef>& cedges,
                   const fmp::v1::CellPoint& p);
// The configuration at s in [0, 1] along the arc.
Config AtArc(const cspace::Model& model, const CellArc& arc, double s);

// Arc lengths by a fixed-cost quadrature (no allocation): the polyline through the arc's points at
// s = k / kLengthSegments, k = 0 .. kLengthSegments, and through every second of them, combined by
// Richardson extrapolation ((4 L_fine - L_coarse) / 3: the polyline's error is O(h^2) on a smooth
// arc, the combination's O(h^4)). Exact on an arc at constant phi (a straight segment in q). The
// arc is sampled from its lower end (phi, then alpha, then beta) whichever way it is given, so
// that both directions of an arc have the same length, bit for bit.
constexpr int kLengthSegments = 8;

// The C-edges of a cell evaluated at the sample orientations of the arcs between phi_lo and
// phi_hi (phi_lo <= phi_hi): what every arc of the cell between those orientations shares, so
// that a reader computing the lengths of many arcs of one cell (graph::GraphIndex) evaluates them
// once.
struct LengthSamples {
  double phi_lo = 0, phi_hi = 0;
  double phi[kLengthSegments + 1] = {};
  Vec2 e[kLengthSegments + 1][3];  // [sample][C-edge]
};
void SampleCEdges(const cspace::Model& model, CellKind kind, const cspace::CEdgeDef* cedges, double phi_lo,
                  double phi_hi, LengthSamples* out);
// Whether an arc from `from` to `to` is sampled from `to` (its lower end is `to`).
bool SampledReversed(const fmp::v1::CellPoint& from, const fmp::v1::CellPoint& to);
// The length of the arc from `from` to `to` in a cell of `kind`, its C-edges sampled for
// [min(from.phi, to.phi), max(...)].
double ArcLengthFrom(const LengthSamples& samples, CellKind kind, const fmp::v1::CellPoint& from,
                     const fmp::v1::CellPoint& to, double rho);
// Length in q (SampleCEdges and ArcLengthFrom in one).
double ArcLength(const cspace::Model& model, const CellArc& arc, double rho);
// The polyline through the arc's points at s = k / segments (AtArc), k = 0 .. segments: a coarse
// length (Arc-Evaluation's first guess of its step).
double PolylineLength(const cspace::Model& model, const CellArc& arc, double rho, int segments);

// Cell coordinates of the point p at phi in a prism (alpha, beta) or an item (alpha: the
// projection onto the segment).
fmp::v1::CellPoint PrismPoint(const cspace::Model& model, const cspace::CEdgeDef* cedges, Vec2 p, double phi);
fmp::v1::CellPoint PrismPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                              double phi);
fmp::v1::CellPoint ItemPoint(const cspace::Model& model, const cspace::CEdgeDef* cedges, Vec2 p, double phi);
fmp::v1::CellPoint ItemPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                             double phi);

}  // namespace fmp::graph
