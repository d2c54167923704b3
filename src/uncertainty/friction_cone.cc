#include "uncertainty/friction_cone.h"

#include <cmath>
#include <stdexcept>

namespace fmp::uncertainty {

using cspace::Vec2;

ContactFrame FrameOf(const cspace::ContactDef& c, Vec2 p, double phi, double rho) {
  ContactFrame f;
  switch (c.proto.type()) {
    case fmp::v1::Contact::TYPE_B: {
      // Manipulated vertex a0 on static edge [b0, b1]: the reaction on M is along the static
      // edge's outward normal, at the vertex.
      f.r = geometry::Rotate(phi, c.a0);
      f.point = p + f.r;
      Vec2 d = c.b1 - c.b0;
      double len = geometry::Norm(d);
      f.normal = {d.y / len, -d.x / len};
      break;
    }
    case fmp::v1::Contact::TYPE_A: {
      // Static vertex b0 on manipulated edge [a0, a1]: the reaction on M is along the inward
      // normal of M's edge (pointing into M), at the static vertex.
      f.point = c.b0;
      f.r = c.b0 - p;
      Vec2 d = geometry::Rotate(phi, c.a1 - c.a0);
      double len = geometry::Norm(d);
      f.normal = {-d.y / len, d.x / len};
      break;
    }
    default:
      throw std::invalid_argument("FrameOf: a workspace bound has no contact frame");
  }
  f.tangent = {-f.normal.y, f.normal.x};
  f.N = {f.normal.x, f.normal.y, geometry::Cross(f.r, f.normal) / rho};
  f.T = {f.tangent.x, f.tangent.y, geometry::Cross(f.r, f.tangent) / rho};
  return f;
}

std::array<Vec3, 2> FrictionConeEdges(const ContactFrame& f, double mu) {
  std::array<Vec3, 2> e;
  for (int k = 0; k < 3; ++k) {
    e[0][k] = f.N[k] + mu * f.T[k];
    e[1][k] = f.N[k] - mu * f.T[k];
  }
  return e;
}

}  // namespace fmp::uncertainty
