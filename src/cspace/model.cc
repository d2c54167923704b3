#include "cspace/model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

#include "cspace/tolerances.h"
#include "geometry/exact.h"

namespace fmp::cspace {

using geometry::Ring;

namespace {

SimplePolygon Simplify(const Ring& ring) {
  SimplePolygon out;
  const std::vector<int> idx = io::CornerVertices(ring);
  for (int i : idx) {
    out.ring.push_back(ring[i]);
    out.original.push_back(i);
  }
  const size_t n = out.ring.size();
  for (size_t k = 0; k < n; ++k)
    out.convex_vertex.push_back(
        geometry::OrientationSign(out.ring[(k + n - 1) % n], out.ring[k], out.ring[(k + 1) % n]) > 0);
  out.pieces = geometry::ConvexPartition(out.ring);
  return out;
}

// Outward normal of the edge a -> b of a counter-clockwise polygon.
Vec2 OutwardNormal(Vec2 a, Vec2 b) {
  Vec2 d = b - a;
  double len = geometry::Norm(d);
  return {d.y / len, -d.x / len};
}

// Polar angle of v in [0, 2 pi).
double Angle(Vec2 v) {
  double a = std::atan2(v.y, v.x);
  return a < 0 ? a + 2 * M_PI : a;
}

int Lowest(const std::vector<Vec2>& pts) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(pts.size()); ++i)
    if (pts[i].y < pts[best].y || (pts[i].y == pts[best].y && pts[i].x < pts[best].x)) best = i;
  return best;
}

// Type A in one frame: static vertex b0 on the manipulated edge [a0, a1]:
// (R(phi) nu) . (b0 - p) = nu . a0.
void SetTypeA(ContactGeometry* g, Vec2 b0, Vec2 a0, Vec2 a1) {
  g->type = fmp::v1::Contact::TYPE_A;
  g->b0 = b0;
  g->a0 = a0;
  g->a1 = a1;
  Vec2 nu = OutwardNormal(a0, a1);
  double d = geometry::Dot(nu, a0);
  g->face.nx = {nu.x, -nu.y, 0};
  g->face.ny = {nu.y, nu.x, 0};
  g->face.h = {nu.x * b0.x + nu.y * b0.y, -nu.y * b0.x + nu.x * b0.y, -d};
}

// Type B in one frame: manipulated vertex a0 on the static edge [b0, b1]: eta . (p + R(phi) a0) = eta . b0.
void SetTypeB(ContactGeometry* g, Vec2 a0, Vec2 b0, Vec2 b1) {
  g->type = fmp::v1::Contact::TYPE_B;
  g->a0 = a0;
  g->b0 = b0;
  g->b1 = b1;
  Vec2 eta = OutwardNormal(b0, b1);
  g->face.nx = {0, 0, eta.x};
  g->face.ny = {0, 0, eta.y};
  g->face.h = {-(eta.x * a0.x + eta.y * a0.y), -(eta.y * a0.x - eta.x * a0.y), geometry::Dot(eta, b0)};
}

// A workspace bound in one frame: x = xmin, x = xmax, y = ymin, y = ymax for side 0..3.
void SetBound(ContactGeometry* g, int side, const geometry::Box& box) {
  g->type = fmp::v1::Contact::TYPE_BOUND;
  bool vertical = side < 2;
  double v = side == 0 ? box.xmin : side == 1 ? box.xmax : side == 2 ? box.ymin : box.ymax;
  g->face.nx = {0, 0, vertical ? 1.0 : 0.0};
  g->face.ny = {0, 0, vertical ? 0.0 : 1.0};
  g->face.h = {0, 0, v};
  g->b0 = vertical ? Vec2{v, box.ymin} : Vec2{box.xmin, v};
  g->b1 = vertical ? Vec2{v, box.ymax} : Vec2{box.xmax, v};
}

}  // namespace

namespace {

// Edge angles of a convex ring from its lowest vertex, made non-decreasing (they only wrap past
// 2 pi by rounding).
std::vector<double> EdgeAngles(const std::vector<Vec2>& v, int start) {
  const int n = static_cast<int>(v.size());
  std::vector<double> a(n);
  for (int k = 0; k < n; ++k) {
    a[k] = Angle(v[(start + k + 1) % n] - v[(start + k) % n]);
    if (k > 0 && a[k] < a[k - 1]) a[k] += 2 * M_PI;
  }
  return a;
}

Model::PlacedPiece Place(std::vector<Vec2> v) {
  Model::PlacedPiece p;
  p.v = std::move(v);
  for (Vec2 q : p.v) p.box.Add(q);
  p.lowest = Lowest(p.v);
  p.angles = EdgeAngles(p.v, p.lowest);
  return p;
}

}  // namespace

void ContactGeometry::Segment(double phi, Vec2* p0, Vec2* p1) const {
  switch (type) {
    case fmp::v1::Contact::TYPE_B:
      *p0 = b0 - geometry::Rotate(phi, a0);
      *p1 = b1 - geometry::Rotate(phi, a0);
      return;
    case fmp::v1::Contact::TYPE_A:
      *p0 = b0 - geometry::Rotate(phi, a0);
      *p1 = b0 - geometry::Rotate(phi, a1);
      return;
    default:
      *p0 = b0;
      *p1 = b1;
      return;
  }
}

Model::Model(const io::TaskModel& task) : task_(&task) {
  for (const auto& s : task.statics) statics_.push_back(Simplify(s.ring));
  manipulated_ = Simplify(task.manipulated.ring);
  box_ = {task.x_min, task.x_max, task.y_min, task.y_max};
  frame_.centre = {0.5 * (box_.xmin + box_.xmax), 0.5 * (box_.ymin + box_.ymax)};
  // A power of two, so that scaling to the frame is exact.
  frame_.size = std::exp2(std::ceil(std::log2(0.5 * std::max(box_.xmax - box_.xmin, box_.ymax - box_.ymin))));
  const Vec2 lmin = frame_.ToLocal({box_.xmin, box_.ymin}), lmax = frame_.ToLocal({box_.xmax, box_.ymax});
  local_box_ = {lmin.x, lmax.x, lmin.y, lmax.y};
  for (const SimplePolygon& sp : statics_) {
    local_statics_.emplace_back();
    for (Vec2 v : sp.ring) local_statics_.back().push_back(frame_.ToLocal(v));
  }
  for (Vec2 v : manipulated_.ring) local_manipulated_.push_back(frame_.ToLocalPart(v));
  for (size_t o = 0; o < statics_.size(); ++o) {  // the static pieces do not turn: placed once
    placed_world_.emplace_back();
    placed_local_.emplace_back();
    for (const geometry::ConvexPiece& P : statics_[o].pieces) {
      std::vector<Vec2> w, l;
      for (int v : P.vertices) {
        w.push_back(statics_[o].ring[v]);
        l.push_back(local_statics_[o][v]);
      }
      placed_world_.back().push_back(Place(std::move(w)));
      placed_local_.back().push_back(Place(std::move(l)));
    }
  }
  const Ring &m = manipulated_.ring, &lm = local_manipulated_;
  const int nm = static_cast<int>(m.size());

  for (int o = 0; o < static_cast<int>(statics_.size()); ++o) {
    const Ring &s = statics_[o].ring, &ls = local_statics_[o];
    const int ns = static_cast<int>(s.size());
    // Type A: static vertex k on manipulated edge j.
    for (int k = 0; k < ns; ++k) {
      for (int j = 0; j < nm; ++j) {
        ContactDef c;
        c.proto.set_type(fmp::v1::Contact::TYPE_A);
        c.proto.set_static_object(o);
        c.proto.set_static_vertex(statics_[o].original[k]);
        c.proto.set_manipulated_edge(manipulated_.original[j]);
        SetTypeA(&c, s[k], m[j], m[(j + 1) % nm]);
        SetTypeA(&c.local, ls[k], lm[j], lm[(j + 1) % nm]);
        a_index_[{o, k, j}] = static_cast<int>(contacts_.size());
        contacts_.push_back(c);
      }
    }
    // Type B: manipulated vertex i on static edge l.
    for (int l = 0; l < ns; ++l) {
      for (int i = 0; i < nm; ++i) {
        ContactDef c;
        c.proto.set_type(fmp::v1::Contact::TYPE_B);
        c.proto.set_static_object(o);
        c.proto.set_static_edge(statics_[o].original[l]);
        c.proto.set_manipulated_vertex(manipulated_.original[i]);
        SetTypeB(&c, m[i], s[l], s[(l + 1) % ns]);
        SetTypeB(&c.local, lm[i], ls[l], ls[(l + 1) % ns]);
        b_index_[{o, l, i}] = static_cast<int>(contacts_.size());
        contacts_.push_back(c);
      }
    }
  }
  // The workspace bounds: x = xmin, x = xmax, y = ymin, y = ymax.
  const fmp::v1::Contact::Bound bounds[4] = {fmp::v1::Contact::BOUND_X_MIN, fmp::v1::Contact::BOUND_X_MAX,
                                             fmp::v1::Contact::BOUND_Y_MIN, fmp::v1::Contact::BOUND_Y_MAX};
  for (int side = 0; side < 4; ++side) {
    ContactDef c;
    c.proto.set_type(fmp::v1::Contact::TYPE_BOUND);
    c.proto.set_bound(bounds[side]);
    SetBound(&c, side, box_);
    SetBound(&c.local, side, local_box_);
    bound_[side] = static_cast<int>(contacts_.size());
    contacts_.push_back(c);
  }
}

int Model::ContactA(int object, int static_vertex, int manipulated_edge) const {
  auto it = a_index_.find({object, static_vertex, manipulated_edge});
  return it == a_index_.end() ? kNoContact : it->second;
}

int Model::ContactB(int object, int static_edge, int manipulated_vertex) const {
  auto it = b_index_.find({object, static_edge, manipulated_vertex});
  return it == b_index_.end() ? kNoContact : it->second;
}

std::vector<geometry::LabelledPolygon> Model::ObstaclePieces(double phi) const {
  std::vector<geometry::LabelledPolygon> out;
  ForEachPiece(
      phi, /*local=*/false, [](const geometry::BBox&) { return true; },
      [&](geometry::LabelledPolygon&& sum) {
        out.push_back(std::move(sum));
        return true;
      });
  return out;
}

bool Model::DeepInsideObstacle(double phi, Vec2 p, double depth) const {
  bool inside = false;
  ForEachPiece(
      phi, /*local=*/false,
      [&](const geometry::BBox& b) {
        return p.x > b.xmin + depth && p.x < b.xmax - depth && p.y > b.ymin + depth && p.y < b.ymax - depth;
      },
      [&](geometry::LabelledPolygon&& piece) {
        const size_t n = piece.ring.size();
        double d = INFINITY;
        for (size_t k = 0; k < n && d > depth; ++k) {
          Vec2 a = piece.ring[k], e = piece.ring[(k + 1) % n] - a;
          double len = geometry::Norm(e);
          if (len > 0) d = std::fmin(d, geometry::Cross(e, p - a) / len);
        }
        inside = d > depth;
        return !inside;  // stop at the first piece that holds p
      });
  return inside;
}

void Model::ForEachPiece(double phi, bool local, const std::function<bool(const geometry::BBox&)>& wanted,
                         const std::function<bool(geometry::LabelledPolygon&&)>& emit, bool inputs) const {
  const Ring& m = local ? local_manipulated_ : manipulated_.ring;
  // -R(phi) Q for every manipulated piece Q, once per call.
  std::vector<PlacedPiece> turned;
  turned.reserve(manipulated_.pieces.size());
  for (const geometry::ConvexPiece& Q : manipulated_.pieces) {
    std::vector<Vec2> wv;
    for (int v : Q.vertices) wv.push_back(Vec2{0, 0} - geometry::Rotate(phi, m[v]));
    turned.push_back(Place(std::move(wv)));
  }
  for (int o = 0; o < static_cast<int>(statics_.size()); ++o) {
    const SimplePolygon& sp = statics_[o];
    for (size_t k = 0; k < sp.pieces.size(); ++k) {
      const geometry::ConvexPiece& P = sp.pieces[k];
      const PlacedPiece& placed = (local ? placed_local_ : placed_world_)[o][k];
      const std::vector<Vec2>& pv = placed.v;
      const geometry::BBox& pbox = placed.box;
      for (size_t q = 0; q < manipulated_.pieces.size(); ++q) {
        const geometry::ConvexPiece& Q = manipulated_.pieces[q];
        const std::vector<Vec2>& wv = turned[q].v;
        const geometry::BBox& wbox = turned[q].box;
        geometry::BBox sum_box;
        sum_box.Add({pbox.xmin + wbox.xmin, pbox.ymin + wbox.ymin});
        sum_box.Add({pbox.xmax + wbox.xmax, pbox.ymax + wbox.ymax});
        if (!wanted(sum_box)) continue;
        const int np = static_cast<int>(pv.size()), nq = static_cast<int>(wv.size());
        const int i0 = placed.lowest, j0 = turned[q].lowest;
        geometry::LabelledPolygon sum;
        const std::vector<double>& ap = placed.angles;
        const std::vector<double>& aq = turned[q].angles;
        auto label_p = [&](int pi, int qj) {  // P's edge pi with Q's vertex qj: type B
          int edge = P.edges[pi];
          return edge < 0 ? kNoContact : ContactB(o, edge, Q.vertices[qj]);
        };
        auto label_q = [&](int pi, int qj) {  // P's vertex pi with Q's edge qj: type A
          int edge = Q.edges[qj];
          return edge < 0 ? kNoContact : ContactA(o, P.vertices[pi], edge);
        };
        auto vertex = [&](int pi, int qj) {
          sum.ring.push_back(pv[pi] + wv[qj]);
          if (!inputs) return;
          sum.fixed.push_back(pv[pi]);
          sum.turned.push_back(m[Q.vertices[qj]]);
        };
        int i = 0, j = 0;
        while (i < np || j < nq) {
          int pi = (i0 + i) % np, qj = (j0 + j) % nq;
          vertex(pi, qj);
          double a = i < np ? ap[i] : INFINITY, b = j < nq ? aq[j] : INFINITY;
          if (a < b) {
            sum.labels.push_back(label_p(pi, qj));
            ++i;
          } else if (b < a) {
            sum.labels.push_back(label_q(pi, qj));
            ++j;
          } else {  // parallel edges (only at a critical orientation): both, P's first
            sum.labels.push_back(label_p(pi, qj));
            vertex((pi + 1) % np, qj);
            sum.labels.push_back(label_q((pi + 1) % np, qj));
            ++i;
            ++j;
          }
        }
        if (!emit(std::move(sum))) return;
      }
    }
  }
}

geometry::FreeSlice Model::FreeSliceAt(double phi) const {
  return geometry::ComputeFreeSlice(ObstaclePieces(phi), box_, bound_);
}

geometry::FreeSlice Model::LocalFreeSliceAt(double phi, bool exact_rotation) const {
  std::vector<geometry::LabelledPolygon> pieces;
  ForEachPiece(
      phi, /*local=*/true, [](const geometry::BBox&) { return true; },
      [&](geometry::LabelledPolygon&& sum) {
        pieces.push_back(std::move(sum));
        return true;
      },
      exact_rotation);
  const double t = std::tan(0.5 * phi);
  return geometry::ComputeFreeSlice(pieces, local_box_, bound_, exact_rotation ? &t : nullptr);
}

std::vector<std::string> Model::Structure(const geometry::FreeSlice& slice, const std::vector<int>* without) {
  std::vector<std::string> lines;
  auto canon = [&](const geometry::Loop& full, const char* tag) {
    std::vector<int> labels;
    for (int l : full.labels)
      if (!without || !std::binary_search(without->begin(), without->end(), l)) labels.push_back(l);
    if (without) {  // a label on both sides of one left out is one edge
      std::vector<int> merged;
      for (int l : labels)
        if (merged.empty() || merged.back() != l) merged.push_back(l);
      while (merged.size() > 1 && merged.front() == merged.back()) merged.pop_back();
      labels = std::move(merged);
      if (labels.empty()) return;
    }
    const size_t n = labels.size();
    std::vector<int> best;
    const int least = n ? *std::min_element(labels.begin(), labels.end()) : 0;
    for (size_t r = 0; r < n; ++r) {
      if (labels[r] != least) continue;  // the smallest rotation starts at the least label
      std::vector<int> rot(n);
      for (size_t k = 0; k < n; ++k) rot[k] = labels[(r + k) % n];
      if (best.empty() || rot < best) best = rot;
    }
    std::string s = tag;
    for (size_t k = 0; k < n; ++k) s += (k ? "," : "") + std::to_string(best[k]);
    lines.push_back(s);
  };
  for (const auto& c : slice.components) {
    canon(c.outer, "outer:");
    for (const auto& h : c.holes) canon(h, "hole:");
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

}  // namespace fmp::cspace
