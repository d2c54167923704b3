#include "graph/arcs.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "graph/tolerances.h"

namespace fmp::graph {

double QDistance(const Config& a, const Config& b, double rho) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   rho * rho * (a.phi - b.phi) * (a.phi - b.phi));
}

int CEdgeCount(CellKind kind) { return kind == CellKind::kPrism ? 3 : kind == CellKind::kItem ? 2 : 1; }

namespace {

// The point of cell coordinates (alpha, beta) among the cell's C-edge points e at one orientation.
Vec2 CellPointAmong(CellKind kind, const Vec2* e, double alpha, double beta) {
  if (kind == CellKind::kPrism) return e[0] + alpha * (e[1] - e[0]) + beta * (e[2] - e[0]);
  if (kind == CellKind::kItem) return e[0] + alpha * (e[1] - e[0]);
  return e[0];
}

// a + s (b - a), exactly a at s = 0 and b at s = 1, and never outside [a, b] by rounding (an
// arc ending on the end of the phi range must not end 1 ulp outside it: tests/planning's property test).
double Lerp(double a, double b, double s) {
  if (s >= 1) return b;
  double v = a + s * (b - a);
  return std::fmin(std::fmax(v, std::fmin(a, b)), std::fmax(a, b));
}

}  // namespace

Config AtCellPoint(const cspace::Model& model, CellKind kind, const cspace::CEdgeDef* cedges,
                   const fmp::v1::CellPoint& p) {
  const double phi = p.phi();
  const cspace::Angle angle(phi);
  Vec2 e[3];
  for (int k = 0; k < CEdgeCount(kind); ++k) e[k] = cspace::Evaluate(model, cedges[k], angle);
  const Vec2 q = CellPointAmong(kind, e, p.alpha(), p.beta());
  return {q.x, q.y, phi};
}

Config AtCellPoint(const cspace::Model& model, CellKind kind, const std::vector<cspace::CEdgeDef>& cedges,
                   const fmp::v1::CellPoint& p) {
  return AtCellPoint(model, kind, cedges.data(), p);
}

Config AtArc(const cspace::Model& model, const CellArc& arc, double s) {
  fmp::v1::CellPoint p;
  p.set_alpha(Lerp(arc.from.alpha(), arc.to.alpha(), s));
  p.set_beta(Lerp(arc.from.beta(), arc.to.beta(), s));
  p.set_phi(Lerp(arc.from.phi(), arc.to.phi(), s));
  return AtCellPoint(model, arc.cell_kind, arc.cedges, p);
}

void SampleCEdges(const cspace::Model& model, CellKind kind, const cspace::CEdgeDef* cedges, double phi_lo,
                  double phi_hi, LengthSamples* out) {
  out->phi_lo = phi_lo;
  out->phi_hi = phi_hi;
  const int n = CEdgeCount(kind);
  for (int k = 0; k <= kLengthSegments; ++k) {
    out->phi[k] = Lerp(phi_lo, phi_hi, double(k) / kLengthSegments);
    if (k > 0 && out->phi[k] == out->phi[k - 1]) {  // at constant phi: evaluated once
      for (int i = 0; i < n; ++i) out->e[k][i] = out->e[k - 1][i];
      continue;
    }
    const cspace::Angle angle(out->phi[k]);
    for (int i = 0; i < n; ++i) out->e[k][i] = cspace::Evaluate(model, cedges[i], angle);
  }
}

bool SampledReversed(const fmp::v1::CellPoint& from, const fmp::v1::CellPoint& to) {
  return std::make_tuple(to.phi(), to.alpha(), to.beta()) < std::make_tuple(from.phi(), from.alpha(), from.beta());
}

double ArcLengthFrom(const LengthSamples& samples, CellKind kind, const fmp::v1::CellPoint& from,
                     const fmp::v1::CellPoint& to, double rho) {
  const bool reversed = SampledReversed(from, to);
  const fmp::v1::CellPoint& a = reversed ? to : from;
  const fmp::v1::CellPoint& b = reversed ? from : to;
  Config q[kLengthSegments + 1];
  for (int k = 0; k <= kLengthSegments; ++k) {
    const double s = double(k) / kLengthSegments;
    const Vec2 p = CellPointAmong(kind, samples.e[k], Lerp(a.alpha(), b.alpha(), s), Lerp(a.beta(), b.beta(), s));
    q[k] = {p.x, p.y, samples.phi[k]};
  }
  double fine = 0, coarse = 0;
  for (int k = 0; k < kLengthSegments; ++k) fine += QDistance(q[k], q[k + 1], rho);
  for (int k = 0; k < kLengthSegments; k += 2) coarse += QDistance(q[k], q[k + 2], rho);
  return (4 * fine - coarse) / 3;
}

double ArcLength(const cspace::Model& model, const CellArc& arc, double rho) {
  LengthSamples samples;
  SampleCEdges(model, arc.cell_kind, arc.cedges.data(), std::fmin(arc.from.phi(), arc.to.phi()),
               std::fmax(arc.from.phi(), arc.to.phi()), &samples);
  return ArcLengthFrom(samples, arc.cell_kind, arc.from, arc.to, rho);
}

double PolylineLength(const cspace::Model& model, const CellArc& arc, double rho, int segments) {
  double len = 0;
  Config prev = AtArc(model, arc, 0);
  for (int k = 1; k <= segments; ++k) {
    Config c = AtArc(model, arc, double(k) / segments);
    len += QDistance(prev, c, rho);
    prev = c;
  }
  return len;
}

fmp::v1::CellPoint PrismPoint(const cspace::Model& model, const cspace::CEdgeDef* cedges, Vec2 p, double phi) {
  const cspace::Angle angle(phi);
  Vec2 e1 = cspace::Evaluate(model, cedges[0], angle), e2 = cspace::Evaluate(model, cedges[1], angle),
       e3 = cspace::Evaluate(model, cedges[2], angle);
  Vec2 u = e2 - e1, v = e3 - e1, w = p - e1;
  double det = geometry::Cross(u, v);
  fmp::v1::CellPoint out;
  out.set_phi(phi);
  if (std::fabs(det) > kDegeneratePrismRelative * (geometry::Dot(u, u) + geometry::Dot(v, v))) {
    out.set_alpha(geometry::Cross(w, v) / det);
    out.set_beta(geometry::Cross(u, w) / det);
    return out;
  }
  // A prism whose section is a segment (or a point) at phi, where its C-edges meet (at a slab's end):
  // the point's place along the longest side, in that side's cell coordinates.
  struct Side {
    Vec2 a, b;
    double alpha_a, beta_a, alpha_b, beta_b;
  } sides[3] = {{e1, e2, 0, 0, 1, 0}, {e1, e3, 0, 0, 0, 1}, {e2, e3, 1, 0, 0, 1}};
  const Side* longest = &sides[0];
  for (const Side& side : sides)
    if (geometry::Dot(side.b - side.a, side.b - side.a) >
        geometry::Dot(longest->b - longest->a, longest->b - longest->a))
      longest = &side;
  const Vec2 d = longest->b - longest->a;
  const double len2 = geometry::Dot(d, d);
  const double t = len2 > 0 ? std::clamp(geometry::Dot(p - longest->a, d) / len2, 0.0, 1.0) : 0.5;
  out.set_alpha(longest->alpha_a + t * (longest->alpha_b - longest->alpha_a));
  out.set_beta(longest->beta_a + t * (longest->beta_b - longest->beta_a));
  return out;
}

fmp::v1::CellPoint PrismPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                              double phi) {
  return PrismPoint(model, cedges.data(), p, phi);
}

fmp::v1::CellPoint ItemPoint(const cspace::Model& model, const cspace::CEdgeDef* cedges, Vec2 p, double phi) {
  const cspace::Angle angle(phi);
  Vec2 e1 = cspace::Evaluate(model, cedges[0], angle), e2 = cspace::Evaluate(model, cedges[1], angle);
  Vec2 d = e2 - e1;
  fmp::v1::CellPoint out;
  double len2 = geometry::Dot(d, d);
  out.set_alpha(len2 > 0 ? geometry::Dot(p - e1, d) / len2 : 0.5);
  out.set_phi(phi);
  return out;
}

fmp::v1::CellPoint ItemPoint(const cspace::Model& model, const std::vector<cspace::CEdgeDef>& cedges, Vec2 p,
                             double phi) {
  return ItemPoint(model, cedges.data(), p, phi);
}

}  // namespace fmp::graph
