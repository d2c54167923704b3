// Plain geometric types of fmp: points, rings (simple polygons as vertex lists), poses, and the
// inexact functions that only measure (areas for reports, distances for clearance). Every decision
// (orientation, simplicity, overlap) goes through the exact predicates of geometry/exact.h.
//
// Frames: a Pose is world_from_object, p_world = R(phi) * p_object + (x, y).
#pragma once

#include <cmath>
#include <vector>

namespace fmp::geometry {

struct Vec2 {
  double x = 0;
  double y = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 a) { return std::hypot(a.x, a.y); }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
inline bool operator!=(Vec2 a, Vec2 b) { return !(a == b); }

inline Vec2 Rotate(double phi_rad, Vec2 v) {
  double c = std::cos(phi_rad), s = std::sin(phi_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

// A simple polygon's vertices in order; the closing edge is implicit.
using Ring = std::vector<Vec2>;

// world_from_object.
struct Pose {
  double x = 0;        // mm
  double y = 0;        // mm
  double phi_rad = 0;  // rad
};

inline Vec2 Apply(const Pose& world_from_object, Vec2 p_object) {
  return Rotate(world_from_object.phi_rad, p_object) + Vec2{world_from_object.x, world_from_object.y};
}
Ring Place(const Pose& world_from_object, const Ring& ring_object);

// Shoelace area in double (positive for counter-clockwise); for reports only.
double SignedAreaApprox(const Ring& ring);

struct BBox {
  double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
  void Add(Vec2 p) {
    xmin = std::fmin(xmin, p.x);
    ymin = std::fmin(ymin, p.y);
    xmax = std::fmax(xmax, p.x);
    ymax = std::fmax(ymax, p.y);
  }
  bool Overlaps(const BBox& o, double margin = 0) const {
    return xmin <= o.xmax + margin && o.xmin <= xmax + margin && ymin <= o.ymax + margin && o.ymin <= ymax + margin;
  }
};
BBox BoundingBox(const Ring& ring);

// Distance between two segments, and between the boundaries of two rings (the clearance of two
// disjoint polygons). Double precision: a measurement, never a decision.
double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b);
// Its square, without the square root (a distance compared with a bound: the square compared with
// the bound's square; std::hypot, which Norm uses, costs several times a multiply-add).
double PointSegmentDistanceSquared(Vec2 p, Vec2 a, Vec2 b);
double SegmentDistance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
double SegmentDistanceSquared(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
double BoundaryDistance(const Ring& a, const Ring& b);

}  // namespace fmp::geometry
