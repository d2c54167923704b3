// The free slice at one orientation: the workspace box minus a union of labelled convex
// polygons (the convex Minkowski sums of the C-obstacle), computed with CGAL's exact Boolean set
// operations, every boundary edge labelled with the input edge it lies on; and its constrained
// triangulation that uses the slice's vertices only. DESIGN.md section 2 ("The slice",
// "C-prisms"). CGAL stays inside free_slice.cc.
#pragma once

#include <array>
#include <vector>

#include "geometry/types.h"

namespace fmp::geometry {

// Label of an input edge that is not a contact (a diagonal of a convex decomposition). It never
// lies on the boundary of the union; if it does, ComputeFreeSlice throws.
constexpr int kInternalLabel = -1;

struct LabelledPolygon {
  Ring ring;                // convex, counter-clockwise
  std::vector<int> labels;  // labels[k]: label of edge ring[k] -> ring[k+1]
  // Optional, for an exact rotation (ComputeFreeSlice's rational_t): ring[k] is
  // fixed[k] - R(phi) turned[k] rounded to double.
  std::vector<Vec2> fixed, turned;
};

struct Box {
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
};

// A boundary loop of the free slice. Edge k runs from vertices[k] to vertices[k+1] (cyclic) and
// lies on an input edge with label labels[k]; consecutive edges have different labels.
struct Loop {
  std::vector<Vec2> vertices;
  std::vector<int> labels;
};

struct FreeComponent {
  Loop outer;               // counter-clockwise
  std::vector<Loop> holes;  // clockwise
};

struct FreeSlice {
  std::vector<FreeComponent> components;
  // The boundary touches itself (two loop vertices at one point); such a slice is degenerate
  // (it happens only at critical orientations) and is not triangulated.
  bool pinched = false;
};

// Free slice = box minus the union of the obstacles. box_labels: labels of the box sides
// x = xmin, x = xmax, y = ymin, y = ymax. With rational_t, the obstacles' vertices are
// built exactly as fixed[k] - R turned[k], R the rotation with cos = (1 - t^2) / (1 + t^2),
// sin = 2t / (1 + t^2) for t = *rational_t (a true rotation, by 2 atan(t)), instead of the
// rounded ring: the slice of the input at that orientation, exact. (Costlier: an assertion.)
FreeSlice ComputeFreeSlice(const std::vector<LabelledPolygon>& obstacles, const Box& box,
                           const std::array<int, 4>& box_labels, const double* rational_t = nullptr);

// Constrained Delaunay triangulation of the free slice using only its vertices. Vertices are
// numbered in loop order: component by component, the outer loop then the holes. Each triangle
// is counter-clockwise. Requires !slice.pinched.
std::vector<std::array<int, 3>> TriangulateFreeSlice(const FreeSlice& slice);

}  // namespace fmp::geometry
