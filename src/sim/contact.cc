#include "sim/contact.h"

#include <algorithm>
#include <cmath>

namespace fmp::sim {
namespace {

using geometry::Pose;
using geometry::Ring;
using geometry::Vec2;

int Next(const Ring& r, int i) { return (i + 1) % static_cast<int>(r.size()); }
int Prev(const Ring& r, int i) { return (i + static_cast<int>(r.size()) - 1) % static_cast<int>(r.size()); }

bool Convex(const Ring& r, int i) { return geometry::Cross(r[i] - r[Prev(r, i)], r[Next(r, i)] - r[i]) > 0; }

// Outward unit normal of edge (a, b) of a counter-clockwise ring.
Vec2 OutwardNormal(Vec2 a, Vec2 b) {
  Vec2 d = b - a;
  double L = geometry::Norm(d);
  return {d.y / L, -d.x / L};
}

void FillFrame(Contact& c, Vec2 reference, double rho) {
  Vec2 r = c.point - reference;
  Vec2 n = c.normal, t{-n.y, n.x};
  c.N = {n.x, n.y, geometry::Cross(r, n) / rho};
  c.T = {t.x, t.y, geometry::Cross(r, t) / rho};
}

// Vertex v (ring `vr`, index i) against edge (a, b) with outward normal eta of the other object:
// within distance of the edge segment, and applicable (v's neighbours stay on the outer side).
bool Touches(const Ring& vr, int i, Vec2 a, Vec2 b, double distance, double* gap) {
  Vec2 v = vr[i], d = b - a;
  double L2 = geometry::Dot(d, d);
  if (L2 <= 0) return false;
  Vec2 eta = OutwardNormal(a, b);
  double s = geometry::Dot(eta, v - a);
  if (std::fabs(s) > distance) return false;
  double slack = distance / std::sqrt(L2);
  double u = geometry::Dot(v - a, d) / L2;
  if (u < -slack || u > 1 + slack) return false;
  if (geometry::Dot(eta, vr[Prev(vr, i)] - v) < -kApplicabilityMm) return false;
  if (geometry::Dot(eta, vr[Next(vr, i)] - v) < -kApplicabilityMm) return false;
  *gap = s;
  return true;
}

bool Inside(const Ring& ring, Vec2 p) {
  bool in = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    if ((ring[i].y > p.y) != (ring[j].y > p.y) &&
        p.x < ring[j].x + (p.y - ring[j].y) * (ring[i].x - ring[j].x) / (ring[i].y - ring[j].y)) {
      in = !in;
    }
  }
  return in;
}

double DistanceToBoundary(const Ring& ring, Vec2 p) {
  double d = INFINITY;
  for (size_t i = 0; i < ring.size(); ++i) {
    d = std::min(d, geometry::PointSegmentDistance(p, ring[i], ring[(i + 1) % ring.size()]));
  }
  return d;
}

double DepthInside(const Ring& ring, const geometry::BBox& box, const Ring& points) {
  double depth = 0;
  for (Vec2 p : points) {
    if (p.x < box.xmin || p.x > box.xmax || p.y < box.ymin || p.y > box.ymax) continue;
    if (Inside(ring, p)) depth = std::max(depth, DistanceToBoundary(ring, p));
  }
  return depth;
}

}  // namespace

Scene Scene::Of(const World& world) {
  Scene s;
  s.statics = world.statics;
  for (const Ring& r : s.statics) s.static_boxes.push_back(geometry::BoundingBox(r));
  s.manipulated = world.manipulated;
  for (Vec2 v : s.manipulated) s.m_radius_mm = std::max(s.m_radius_mm, geometry::Norm(v));
  s.rho_mm_per_rad = world.rho_mm_per_rad;
  return s;
}

std::vector<Contact> FindContacts(const Scene& scene, const Pose& pose, double distance) {
  std::vector<Contact> out;
  Ring m = geometry::Place(pose, scene.manipulated);
  geometry::BBox mbox = geometry::BoundingBox(m);
  Vec2 ref{pose.x, pose.y};
  for (size_t k = 0; k < scene.statics.size(); ++k) {
    if (!mbox.Overlaps(scene.static_boxes[k], distance)) continue;
    const Ring& s = scene.statics[k];
    double gap = 0;
    for (int i = 0; i < static_cast<int>(m.size()); ++i) {  // type B
      if (!Convex(m, i)) continue;
      for (int l = 0; l < static_cast<int>(s.size()); ++l) {
        if (!Touches(m, i, s[l], s[Next(s, l)], distance, &gap)) continue;
        Contact c;
        c.type = Contact::Type::kB;
        c.static_object = static_cast<int>(k), c.static_edge = l, c.manipulated_vertex = i;
        c.point = m[i], c.normal = OutwardNormal(s[l], s[Next(s, l)]), c.gap_mm = gap;
        FillFrame(c, ref, scene.rho_mm_per_rad);
        out.push_back(c);
      }
    }
    for (int b = 0; b < static_cast<int>(s.size()); ++b) {  // type A
      if (!Convex(s, b)) continue;
      for (int j = 0; j < static_cast<int>(m.size()); ++j) {
        if (!Touches(s, b, m[j], m[Next(m, j)], distance, &gap)) continue;
        Contact c;
        c.type = Contact::Type::kA;
        c.static_object = static_cast<int>(k), c.static_vertex = b, c.manipulated_edge = j;
        c.point = s[b], c.normal = -1.0 * OutwardNormal(m[j], m[Next(m, j)]), c.gap_mm = gap;
        FillFrame(c, ref, scene.rho_mm_per_rad);
        out.push_back(c);
      }
    }
  }
  return out;
}

Contact Reevaluate(const Scene& scene, const Contact& c0, const Pose& pose) {
  Contact c = c0;
  const Ring& s = scene.statics[c.static_object];
  const Ring& mo = scene.manipulated;
  if (c.type == Contact::Type::kB) {
    Vec2 a = s[c.static_edge], b = s[Next(s, c.static_edge)];
    c.point = geometry::Apply(pose, mo[c.manipulated_vertex]);
    c.normal = OutwardNormal(a, b);
    c.gap_mm = geometry::Dot(c.normal, c.point - a);
  } else {
    Vec2 a = geometry::Apply(pose, mo[c.manipulated_edge]);
    Vec2 b = geometry::Apply(pose, mo[Next(mo, c.manipulated_edge)]);
    Vec2 nu = OutwardNormal(a, b);
    c.point = s[c.static_vertex];
    c.normal = -1.0 * nu;
    c.gap_mm = geometry::Dot(nu, c.point - a);
  }
  FillFrame(c, {pose.x, pose.y}, scene.rho_mm_per_rad);
  return c;
}

double PenetrationDepth(const Scene& scene, const Pose& pose) {
  Ring m = geometry::Place(pose, scene.manipulated);
  geometry::BBox mbox = geometry::BoundingBox(m);
  double depth = 0;
  for (size_t k = 0; k < scene.statics.size(); ++k) {
    if (!mbox.Overlaps(scene.static_boxes[k])) continue;
    depth = std::max(depth, DepthInside(scene.statics[k], scene.static_boxes[k], m));
    depth = std::max(depth, DepthInside(m, mbox, scene.statics[k]));
  }
  return depth;
}

}  // namespace fmp::sim
