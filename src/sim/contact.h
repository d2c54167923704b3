// Exact polygon contact for the simulator (DESIGN.md section 2's basic contacts, found on the placed
// polygons of a world, independently of src/cspace and src/uncertainty): which vertex touches
// which edge at a configuration, the contact frame of each, and the penetration depth.
//
// Type A: a convex vertex of a static object on an edge of M; type B: a convex vertex of M on an
// edge of a static object. Edge k runs from vertex k to vertex k + 1 of its ring. Edge-edge contact
// is the pair of vertex-edge contacts at the ends of the common segment; vertex-vertex contact is
// the applicable vertex-edge contacts at that vertex.
#pragma once

#include <vector>

#include "geometry/types.h"
#include "sim/tolerances.h"
#include "sim/world.h"

namespace fmp::sim {

// The geometry the physics moves in: the world's polygons and its damper metric.
struct Scene {
  std::vector<geometry::Ring> statics;  // world frame
  std::vector<geometry::BBox> static_boxes;
  geometry::Ring manipulated;  // gripper frame
  double m_radius_mm = 0;      // largest |vertex| of M: bounds a point's speed
  double rho_mm_per_rad = 1;
  static Scene Of(const World& world);
};

struct Contact {
  enum class Type { kA, kB } type = Type::kB;
  int static_object = -1;
  int static_vertex = -1;       // type A
  int static_edge = -1;         // type B (its first vertex)
  int manipulated_vertex = -1;  // type B
  int manipulated_edge = -1;    // type A (its first vertex)
  geometry::Vec2 point;         // world, mm: the touching vertex
  geometry::Vec2 normal;        // unit, the direction of the reaction on M
  double gap_mm = 0;            // signed distance of the vertex to the edge line (> 0 apart)
  Vec3 N{}, T{};                // generalized normal and tangent in q (DESIGN.md section 3)
};

// Every applicable vertex-edge pair within `distance` (mm) of touching at world_from_gripper.
std::vector<Contact> FindContacts(const Scene& scene, const geometry::Pose& world_from_gripper, double distance);

// The gap of one contact's features at another configuration (for post-stabilisation), and its
// generalized normal there.
Contact Reevaluate(const Scene& scene, const Contact& c, const geometry::Pose& world_from_gripper);

// The deepest a vertex of one object lies inside the other (mm; 0 when none does), over every
// static object: a measurement in double precision on the placed polygons.
double PenetrationDepth(const Scene& scene, const geometry::Pose& world_from_gripper);

}  // namespace fmp::sim
