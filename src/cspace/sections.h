// Sections of the cells of a decomposition at one orientation: a C-prism's triangle and a
// C-item's segment at phi, evaluated from their C-edges (thesis eq. 4.3 and 4.5 at fixed phi).
#pragma once

#include <vector>

#include "cspace.pb.h"
#include "cspace/cedge.h"
#include "cspace/model.h"

namespace fmp::cspace {

struct Triangle2 {
  Vec2 p[3];
};
struct Segment2 {
  Vec2 a, b;
};

class Sections {
 public:
  // Both must outlive the Sections.
  Sections(const Model& model, const fmp::v1::CSpace& cspace);

  Vec2 CEdgeAt(int cedge, double phi) const { return Evaluate(model_, cedges_[cedge], phi); }
  Triangle2 PrismAt(int prism, double phi) const;
  Segment2 ItemAt(int item, double phi) const;
  const CEdgeDef& cedge(int id) const { return cedges_[id]; }

 private:
  const Model& model_;
  const fmp::v1::CSpace& cspace_;
  std::vector<CEdgeDef> cedges_;
};

// The intersection of two counter-clockwise triangles as a convex polygon (Sutherland-Hodgman
// clipping in double; empty when either triangle is degenerate or they do not overlap).
std::vector<Vec2> Intersection(const Triangle2& a, const Triangle2& b);
// Its area, and its centroid: false (no centroid) when the overlap is empty, degenerate or not
// more than kMinOverlapArea, so that such an overlap never becomes a graph node.
double OverlapArea(const Triangle2& a, const Triangle2& b);
bool OverlapCentroid(const Triangle2& a, const Triangle2& b, Vec2* centroid);
// Length of the common part of two segments on one line (0 if they are not on one line).
double OverlapLength(const Segment2& a, const Segment2& b);

}  // namespace fmp::cspace
