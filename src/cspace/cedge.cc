#include "cspace/cedge.h"

#include <cmath>
#include <vector>

#include "common/error.h"
#include "cspace/tolerances.h"

namespace fmp::cspace {
namespace {

// The static vertices (world) and manipulated vertices (object frame) a contact involves, in the
// frame of g.
void Features(const ContactGeometry& c, fmp::v1::Contact::Type type, std::vector<Vec2>* statics,
              std::vector<Vec2>* manips) {
  switch (type) {
    case fmp::v1::Contact::TYPE_A:
      statics->push_back(c.b0);
      manips->push_back(c.a0);
      manips->push_back(c.a1);
      break;
    case fmp::v1::Contact::TYPE_B:
      statics->push_back(c.b0);
      statics->push_back(c.b1);
      manips->push_back(c.a0);
      break;
    default:
      break;
  }
}

bool Contains(const std::vector<Vec2>& v, Vec2 p) {
  for (Vec2 q : v)
    if (q == p) return true;
  return false;
}

}  // namespace

bool SolveFaces(const Face& a, const Face& b, double phi, Vec2* p) { return SolveFaces(a, b, Angle(phi), p); }

bool SolveFaces(const Face& a, const Face& b, const Angle& phi, Vec2* p) {
  const double c = phi.cos, s = phi.sin;
  double a11 = a.nx.At(c, s), a12 = a.ny.At(c, s), a21 = b.nx.At(c, s), a22 = b.ny.At(c, s);
  double h1 = a.h.At(c, s), h2 = b.h.At(c, s);
  double det = a11 * a22 - a12 * a21;
  double scale = std::hypot(a11, a12) * std::hypot(a21, a22);
  if (std::fabs(det) <= kSingularDet * scale) return false;
  p->x = (h1 * a22 - a12 * h2) / det;
  p->y = (a11 * h2 - h1 * a21) / det;
  return true;
}

// At an orientation where the two faces are parallel, the slice vertex of a C-edge that ends
// there (a slab boundary) is the limit of the 2x2 solution: both Cramer numerators vanish with the
// determinant (the vertex stays in the bounded workspace), so by l'Hopital's rule the limit is the
// ratio of their derivatives. Without it a section at such a boundary has NaN vertices (and
// the slab-overlap nodes NaN coordinates).
bool SolveFacesLimit(const Face& a, const Face& b, double phi, Vec2* p) { return SolveFacesLimit(a, b, Angle(phi), p); }

bool SolveFacesLimit(const Face& a, const Face& b, const Angle& phi, Vec2* p) {
  const double c = phi.cos, s = phi.sin;
  double a11 = a.nx.At(c, s), a12 = a.ny.At(c, s), a21 = b.nx.At(c, s), a22 = b.ny.At(c, s);
  double h1 = a.h.At(c, s), h2 = b.h.At(c, s);
  double d11 = a.nx.Derivative(c, s), d12 = a.ny.Derivative(c, s), d21 = b.nx.Derivative(c, s),
         d22 = b.ny.Derivative(c, s), dh1 = a.h.Derivative(c, s), dh2 = b.h.Derivative(c, s);
  double ddet = d11 * a22 + a11 * d22 - d12 * a21 - a12 * d21;
  double scale = std::hypot(a11, a12) * std::hypot(a21, a22);
  if (std::fabs(ddet) <= kSingularDet * scale) return false;  // a double root: no limit by one step
  p->x = (dh1 * a22 + h1 * d22 - d12 * h2 - a12 * dh2) / ddet;
  p->y = (d11 * h2 + a11 * dh2 - dh1 * a21 - h1 * d21) / ddet;
  return std::isfinite(p->x) && std::isfinite(p->y);
}

CEdgeDef MakeCEdge(const Model& model, int contact_a, int contact_b, double phi, Vec2 vertex) {
  CEdgeDef e;
  e.contact_a = contact_a;
  e.contact_b = contact_b;
  const ContactDef& ca = model.contacts()[contact_a];
  const ContactDef& cb = model.contacts()[contact_b];
  bool bound_a = ca.proto.type() == fmp::v1::Contact::TYPE_BOUND;
  bool bound_b = cb.proto.type() == fmp::v1::Contact::TYPE_BOUND;
  if (bound_a && bound_b) {
    e.kind = fmp::v1::CEdge::KIND_BOUND_CORNER;
    return e;
  }
  if (bound_a || bound_b) {
    e.kind = fmp::v1::CEdge::KIND_FACE_BOUND;
    return e;
  }
  // World features (what the C-edge records) and the same features in the local frame (what is
  // compared with the local slice vertex), index by index.
  std::vector<Vec2> sa, ma, sb, mb, lsa, lma, lsb, lmb;
  Features(ca, ca.proto.type(), &sa, &ma);
  Features(cb, cb.proto.type(), &sb, &mb);
  Features(ca.local, ca.proto.type(), &lsa, &lma);
  Features(cb.local, cb.proto.type(), &lsb, &lmb);
  auto vertex_vertex = [&](Vec2 s, Vec2 m) {
    e.kind = fmp::v1::CEdge::KIND_VERTEX_VERTEX;
    e.static_point = s;
    e.manipulated_point = m;
    return e;
  };
  // A vertex-vertex contact: a static vertex and a manipulated vertex of both contacts that meet
  // at the slice vertex. Vertices are compared by coordinates, so touching static objects that
  // share a vertex are handled too.
  const double tol = kVertexMatch;  // local frame
  for (size_t i = 0; i < sa.size(); ++i) {
    if (!Contains(sb, sa[i])) continue;
    for (size_t j = 0; j < ma.size(); ++j) {
      if (!Contains(mb, ma[j])) continue;
      if (geometry::Norm(lsa[i] - geometry::Rotate(phi, lma[j]) - vertex) <= tol) return vertex_vertex(sa[i], ma[j]);
    }
  }
  // Two faces parallel at phi (two type B contacts of one manipulated vertex on collinear static
  // edges of different objects, where one's segment ends along the other's): the 2x2 system is
  // singular, and the slice vertex is the manipulated vertex at the end of a static edge, a
  // vertex-vertex point of features from either contact (overlapping static objects with
  // collinear sides: without this, a NaN triangle in the middle of a slab).
  Vec2 solved;
  if (!SolveFaces(ca.local.face, cb.local.face, phi, &solved)) {
    const std::vector<Vec2>* statics[2][2] = {{&sa, &lsa}, {&sb, &lsb}};
    const std::vector<Vec2>* manips[2][2] = {{&ma, &lma}, {&mb, &lmb}};
    for (const auto& st : statics)
      for (size_t i = 0; i < st[0]->size(); ++i)
        for (const auto& mn : manips)
          for (size_t j = 0; j < mn[0]->size(); ++j)
            if (geometry::Norm((*st[1])[i] - geometry::Rotate(phi, (*mn[1])[j]) - vertex) <= tol)
              return vertex_vertex((*st[0])[i], (*mn[0])[j]);
  }
  e.kind = fmp::v1::CEdge::KIND_FACE_FACE;
  return e;
}

Vec2 Evaluate(const Model& model, const CEdgeDef& e, double phi) { return Evaluate(model, e, Angle(phi)); }

Vec2 Evaluate(const Model& model, const CEdgeDef& e, const Angle& phi) {
  if (e.kind == fmp::v1::CEdge::KIND_VERTEX_VERTEX) {
    // geometry::Rotate(phi, m), from the angle's cosine and sine.
    const Vec2 m = e.manipulated_point;
    return e.static_point - Vec2{phi.cos * m.x - phi.sin * m.y, phi.sin * m.x + phi.cos * m.y};
  }
  const Face& a = model.contacts()[e.contact_a].face;
  const Face& b = model.contacts()[e.contact_b].face;
  Vec2 p;
  if (!SolveFaces(a, b, phi, &p) && !SolveFacesLimit(a, b, phi, &p)) return {NAN, NAN};
  return p;
}

Vec2 EvaluateLocal(const Model& model, const CEdgeDef& e, double phi) { return EvaluateLocal(model, e, Angle(phi)); }

Vec2 EvaluateLocal(const Model& model, const CEdgeDef& e, const Angle& phi) {
  const Frame& f = model.frame();
  if (e.kind == fmp::v1::CEdge::KIND_VERTEX_VERTEX) {
    // geometry::Rotate(phi, m), from the angle's cosine and sine.
    const Vec2 m = f.ToLocalPart(e.manipulated_point);
    return f.ToLocal(e.static_point) - Vec2{phi.cos * m.x - phi.sin * m.y, phi.sin * m.x + phi.cos * m.y};
  }
  const Face& a = model.contacts()[e.contact_a].local.face;
  const Face& b = model.contacts()[e.contact_b].local.face;
  Vec2 p;
  if (!SolveFaces(a, b, phi, &p) && !SolveFacesLimit(a, b, phi, &p)) return {NAN, NAN};
  return p;
}

Vec2 Derivative(const Model& model, const CEdgeDef& e, double phi) {
  if (e.kind == fmp::v1::CEdge::KIND_VERTEX_VERTEX) {
    Vec2 m = e.manipulated_point;
    double c = std::cos(phi), s = std::sin(phi);
    // d/dphi of -R(phi) m = -(-s m.x - c m.y, c m.x - s m.y)
    return {s * m.x + c * m.y, -c * m.x + s * m.y};
  }
  // N p = h  =>  N p' = h' - N' p.
  const Face& a = model.contacts()[e.contact_a].face;
  const Face& b = model.contacts()[e.contact_b].face;
  Vec2 p = Evaluate(model, e, phi);
  Face d;
  d.nx = {0, 0, a.nx.At(phi)};
  d.ny = {0, 0, a.ny.At(phi)};
  d.h = {0, 0, a.h.Derivative(phi) - a.nx.Derivative(phi) * p.x - a.ny.Derivative(phi) * p.y};
  Face d2;
  d2.nx = {0, 0, b.nx.At(phi)};
  d2.ny = {0, 0, b.ny.At(phi)};
  d2.h = {0, 0, b.h.Derivative(phi) - b.nx.Derivative(phi) * p.x - b.ny.Derivative(phi) * p.y};
  Vec2 v;
  if (!SolveFaces(d, d2, 0, &v)) return {NAN, NAN};
  return v;
}

std::string CEdgeMismatch(const Model& model, const fmp::v1::CEdge& e) {
  const int n = static_cast<int>(model.contacts().size());
  for (const auto& [c, field] : {std::pair{e.contact_a(), "contact_a"}, std::pair{e.contact_b(), "contact_b"}})
    if (c < 0 || c >= n)
      return std::string(field) + " is " + std::to_string(c) + ", not an index into the " + std::to_string(n) +
             " contacts of its task";
  const ContactDef& ca = model.contacts()[e.contact_a()];
  const ContactDef& cb = model.contacts()[e.contact_b()];
  const int bounds =
      (ca.proto.type() == fmp::v1::Contact::TYPE_BOUND) + (cb.proto.type() == fmp::v1::Contact::TYPE_BOUND);
  const bool kind_fits =
      bounds == 2   ? e.kind() == fmp::v1::CEdge::KIND_BOUND_CORNER
      : bounds == 1 ? e.kind() == fmp::v1::CEdge::KIND_FACE_BOUND
                    : e.kind() == fmp::v1::CEdge::KIND_VERTEX_VERTEX || e.kind() == fmp::v1::CEdge::KIND_FACE_FACE;
  if (!kind_fits)
    return "kind " + fmp::v1::CEdge::Kind_Name(e.kind()) + " does not fit contacts " + std::to_string(e.contact_a()) +
           " and " + std::to_string(e.contact_b()) + " (" + std::to_string(bounds) + " of them workspace bounds)";
  if (e.kind() != fmp::v1::CEdge::KIND_VERTEX_VERTEX) return "";
  std::vector<Vec2> statics, manips;
  Features(ca, ca.proto.type(), &statics, &manips);
  Features(cb, cb.proto.type(), &statics, &manips);
  const Vec2 s{e.static_point().x(), e.static_point().y()}, m{e.manipulated_point().x(), e.manipulated_point().y()};
  if (!Contains(statics, s))
    return "static_point (" + Num(s.x) + ", " + Num(s.y) + ") is not a static vertex of contacts " +
           std::to_string(e.contact_a()) + " and " + std::to_string(e.contact_b());
  if (!Contains(manips, m))
    return "manipulated_point (" + Num(m.x) + ", " + Num(m.y) + ") is not a manipulated vertex of contacts " +
           std::to_string(e.contact_a()) + " and " + std::to_string(e.contact_b());
  return "";
}

CEdgeDef FromProto(const fmp::v1::CEdge& p) {
  CEdgeDef e;
  e.kind = p.kind();
  e.contact_a = p.contact_a();
  e.contact_b = p.contact_b();
  e.static_point = {p.static_point().x(), p.static_point().y()};
  e.manipulated_point = {p.manipulated_point().x(), p.manipulated_point().y()};
  return e;
}

fmp::v1::CEdge ToProto(const CEdgeDef& e) {
  fmp::v1::CEdge p;
  p.set_kind(e.kind);
  p.set_contact_a(e.contact_a);
  p.set_contact_b(e.contact_b);
  if (e.kind == fmp::v1::CEdge::KIND_VERTEX_VERTEX) {
    p.mutable_static_point()->set_x(e.static_point.x);
    p.mutable_static_point()->set_y(e.static_point.y);
    p.mutable_manipulated_point()->set_x(e.manipulated_point.x);
    p.mutable_manipulated_point()->set_y(e.manipulated_point.y);
  }
  return p;
}

}  // namespace fmp::cspace
