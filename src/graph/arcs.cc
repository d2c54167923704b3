#include "graph/arcs.h"

#include <cmath>

namespace fmp::graph {

double QDistance(const Config& a, const Config& b, double rho) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   rho * rho * (a.phi - b.phi) * (a.phi - b.phi));
}

Config AtCellPoint(const cspace::Model& model, CellKind kind, const std::vector<cspace::CEdgeDef>& cedges,
                   const fmp::v1::CellPoint& p) {
  const double phi = p.phi();
  Vec2 e1 = cspace::Evaluate(model, cedges[0], phi);
  Vec2 q = e1;
  if (kind == CellKind::kPrism) {
    Vec2 e2 = cspace::Evaluate(model, cedges[1], phi), e3 = cspace::Evaluate(model, cedges[2], phi);
    q = e1 + p.alpha() * (e2 - e1) + p.beta() * (e3 - e1);
  } else if (kind == CellKind::kItem) {
    Vec2 e2 = cspace::Evaluate(model, cedges[1], phi);
    q = e1 + p.alpha() * (e2 - e1);
  }
  return {q.x, q.y, phi};
}

namespace {
// a + s (b - a), exactly a at s = 0 and b at s = 1, and never outside [a, b] by rounding (an
// arc ending on the end of the phi range must not end 1 ulp outside it: tests/planning's property test).
double Lerp(double a, double b, double s) {
  if (s >= 1) return b;
  double v = a + s * (b - a);
  return std::fmin(std::fmax(v, std::fmin(a, b)), std::fmax(a, b));
}
}  // namespace

Config AtArc(const cspace::Model& model, const CellArc& arc, double s) {
  fmp::v1::CellPoint p;
  p.set_alpha(Lerp(arc.from.alpha(), arc.to.alpha(), s));
  p.set_beta(Lerp(arc.from.beta(), arc.to.beta(), s));
  p.set_phi(Lerp(arc.from.phi(), arc.to.phi(), s));
  return AtCellPoint(model, arc.cell_kind, arc.cedges, p);
}

double ArcLength(const cspace::Model& model, const CellArc& arc, double rho, int segments) {
  double len = 0;
  Config prev = AtArc(model, arc, 0);
  for (int k = 1; k <= segments; ++k) {
    Config c = AtArc(model, arc, double(k) / segments);
    len += QDistance(prev, c, rho);
    prev = c;
  }
  return len;
}

fmp::v1::CellPoint PrismPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                              double phi) {
  Vec2 e1 = cspace::Evaluate(model, cedges[0], phi), e2 = cspace::Evaluate(model, cedges[1], phi),
       e3 = cspace::Evaluate(model, cedges[2], phi);
  Vec2 u = e2 - e1, v = e3 - e1, w = p - e1;
  double det = geometry::Cross(u, v);
  fmp::v1::CellPoint out;
  out.set_alpha(geometry::Cross(w, v) / det);
  out.set_beta(geometry::Cross(u, w) / det);
  out.set_phi(phi);
  return out;
}

fmp::v1::CellPoint ItemPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                             double phi) {
  Vec2 e1 = cspace::Evaluate(model, cedges[0], phi), e2 = cspace::Evaluate(model, cedges[1], phi);
  Vec2 d = e2 - e1;
  fmp::v1::CellPoint out;
  double len2 = geometry::Dot(d, d);
  out.set_alpha(len2 > 0 ? geometry::Dot(p - e1, d) / len2 : 0.5);
  out.set_phi(phi);
  return out;
}

}  // namespace fmp::graph
