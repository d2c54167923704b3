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

struct CellArc {
  CellKind cell_kind = CellKind::kPrism;
  std::vector<cspace::CEdgeDef> cedges;  // 3 (prism), 2 (item), 1 (C-edge)
  fmp::v1::CellPoint from, to;
};

// The configuration at a cell point.
Config AtCellPoint(const cspace::Model& model, CellKind kind, const std::vector<cspace::CEdgeDef>& cedges,
                   const fmp::v1::CellPoint& p);
// The configuration at s in [0, 1] along the arc.
Config AtArc(const cspace::Model& model, const CellArc& arc, double s);
// Length in q, by a polyline of `segments` pieces.
double ArcLength(const cspace::Model& model, const CellArc& arc, double rho, int segments = 64);

// Cell coordinates of the point p at phi in a prism (alpha, beta) or an item (alpha: the
// projection onto the segment).
fmp::v1::CellPoint PrismPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                              double phi);
fmp::v1::CellPoint ItemPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                             double phi);

}  // namespace fmp::graph
