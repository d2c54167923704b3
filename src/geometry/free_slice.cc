// CGAL translation unit: exact union/difference of labelled polygons and the constrained
// triangulation of the result.
//
// Its CGAL runs single-threaded: free slices are computed on one thread (cspace-build, render),
// and CGAL_HAS_NO_THREADS drops the lazy exact kernel's std::call_once around every lazy exact
// evaluation (each a futex wake in glibc: about a tenth of cspace-build's time). Its CGAL lives in a
// namespace of its own, so that these instantiations, laid out without the thread-safety members,
// are not taken for the thread-safe ones of the CGAL unit that threads share (exact.cc: the
// sampled worlds' checks). Nothing of CGAL crosses free_slice.h.
#define CGAL_HAS_NO_THREADS
#define CGAL fmp_cgal_single_threaded
#include "geometry/free_slice.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <list>
#include <map>
#include <stdexcept>

namespace fmp::geometry {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

struct InputEdge {
  Point a, b;
  BBox box;
  int label;
};

Point ToPoint(Vec2 p) { return Point(p.x, p.y); }
Vec2 ToVec(const Point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

bool OnSegment(const InputEdge& e, const Point& p) {
  return CGAL::collinear(e.a, e.b, p) && CGAL::collinear_are_ordered_along_line(e.a, p, e.b);
}

// The input edges by x: buckets of equal width over their x range, each edge in every bucket its
// box spans, so that labelling a boundary edge looks at its neighbours only (not every input).
class EdgeIndex {
 public:
  explicit EdgeIndex(const std::vector<InputEdge>& in) : inputs(&in) {
    for (const InputEdge& e : in) {
      lo_ = std::fmin(lo_, e.box.xmin);
      hi_ = std::fmax(hi_, e.box.xmax);
    }
    const int n = static_cast<int>(std::max<size_t>(1, in.size() / 4));
    buckets_.resize(n);
    width_ = hi_ > lo_ ? (hi_ - lo_) / n : 1;
    for (int i = 0; i < static_cast<int>(in.size()); ++i)
      for (int b = Bucket(in[i].box.xmin); b <= Bucket(in[i].box.xmax); ++b) buckets_[b].push_back(i);
    stamp_.assign(in.size(), -1);
  }
  // Every input whose box may meet [x0, x1], in input order (LabelEdge takes the first covering
  // edge, so the order must not depend on the index).
  std::vector<int> Candidates(double x0, double x1) const {
    std::vector<int> out;
    ++query_;
    for (int b = Bucket(x0); b <= Bucket(x1); ++b)
      for (int i : buckets_[b])
        if (stamp_[i] != query_) {
          stamp_[i] = query_;
          out.push_back(i);
        }
    std::sort(out.begin(), out.end());
    return out;
  }
  const std::vector<InputEdge>* inputs;

 private:
  int Bucket(double x) const {
    double k = std::floor((x - lo_) / width_);
    return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(buckets_.size() - 1)));
  }
  double lo_ = INFINITY, hi_ = -INFINITY, width_ = 1;
  std::vector<std::vector<int>> buckets_;
  mutable std::vector<int> stamp_;
  mutable int query_ = 0;
};

// Labels the boundary edge (u, v): the label of an input edge that contains it, or several
// labels for sub-segments when no single input edge does (collinear input edges end inside it).
void LabelEdge(const Point& u, const Point& v, const EdgeIndex& index, std::vector<Point>* out_points,
               std::vector<int>* out_labels) {
  const std::vector<InputEdge>& inputs = *index.inputs;
  BBox eb;
  eb.Add(ToVec(u));
  eb.Add(ToVec(v));
  double margin = 1e-9 * (1 + std::fabs(eb.xmin) + std::fabs(eb.ymin) + std::fabs(eb.xmax) + std::fabs(eb.ymax));
  std::vector<const InputEdge*> collinear;
  for (int i : index.Candidates(eb.xmin - margin, eb.xmax + margin)) {
    const InputEdge& e = inputs[i];
    if (!e.box.Overlaps(eb, margin)) continue;
    if (!CGAL::collinear(e.a, e.b, u) || !CGAL::collinear(e.a, e.b, v)) continue;
    collinear.push_back(&e);
  }
  auto covering = [&](const Point& p, const Point& q) -> int {
    int best = kInternalLabel - 1;  // "none"
    for (const InputEdge* e : collinear) {
      if (OnSegment(*e, p) && OnSegment(*e, q)) {
        if (e->label != kInternalLabel) return e->label;
        best = kInternalLabel;
      }
    }
    return best;
  };
  int whole = covering(u, v);
  if (whole >= kInternalLabel) {
    out_points->push_back(u);
    out_labels->push_back(whole);
    return;
  }
  // Split at the endpoints of collinear input edges that lie strictly inside (u, v).
  std::vector<Point> cuts;
  for (const InputEdge* e : collinear)
    for (const Point& p : {e->a, e->b})
      if (p != u && p != v && CGAL::collinear_are_ordered_along_line(u, p, v)) cuts.push_back(p);
  std::sort(cuts.begin(), cuts.end(),
            [&](const Point& p, const Point& q) { return CGAL::collinear_are_strictly_ordered_along_line(u, p, q); });
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  Point from = u;
  cuts.push_back(v);
  for (const Point& to : cuts) {
    int label = covering(from, to);
    if (label < kInternalLabel) {
      Vec2 a = ToVec(from), b = ToVec(to);
      throw std::logic_error("free slice: boundary edge (" + std::to_string(a.x) + ", " + std::to_string(a.y) + ")-(" +
                             std::to_string(b.x) + ", " + std::to_string(b.y) + ") lies on no input edge");
    }
    out_points->push_back(from);
    out_labels->push_back(label);
    from = to;
  }
}

Loop MakeLoop(const Polygon& poly, const EdgeIndex& inputs) {
  std::vector<Point> pts;
  std::vector<int> labels;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) LabelEdge(poly[i], poly[(i + 1) % n], inputs, &pts, &labels);
  // Merge consecutive edges with the same label (they lie on one line).
  const size_t m = pts.size();
  size_t start = 0;
  while (start < m && labels[start] == labels[(start + m - 1) % m]) ++start;
  Loop loop;
  if (start == m) throw std::logic_error("free slice: a boundary loop has a single label");
  for (size_t k = 0; k < m; ++k) {
    size_t i = (start + k) % m;
    if (k > 0 && labels[i] == loop.labels.back()) continue;
    loop.vertices.push_back(ToVec(pts[i]));
    loop.labels.push_back(labels[i]);
  }
  for (int l : loop.labels)
    if (l == kInternalLabel)
      throw std::logic_error("free slice: an internal edge of a convex decomposition is on the boundary");
  return loop;
}

}  // namespace

FreeSlice ComputeFreeSlice(const std::vector<LabelledPolygon>& obstacles, const Box& box,
                           const std::array<int, 4>& box_labels, const double* rational_t) {
  std::vector<InputEdge> inputs;
  std::vector<Polygon> polys;
  polys.reserve(obstacles.size());
  K::FT cos_t = 1, sin_t = 0;
  if (rational_t) {
    const K::FT t(*rational_t), w = 1 + t * t;
    cos_t = (1 - t * t) / w;
    sin_t = 2 * t / w;
  }
  for (const LabelledPolygon& lp : obstacles) {
    Polygon poly;
    if (rational_t) {
      if (lp.fixed.size() != lp.ring.size() || lp.turned.size() != lp.ring.size())
        throw std::logic_error("free slice: an exact rotation needs every obstacle vertex's inputs");
      for (size_t k = 0; k < lp.ring.size(); ++k) {
        const K::FT qx(lp.turned[k].x), qy(lp.turned[k].y);
        poly.push_back(
            Point(K::FT(lp.fixed[k].x) - (cos_t * qx - sin_t * qy), K::FT(lp.fixed[k].y) - (sin_t * qx + cos_t * qy)));
      }
    } else {
      for (Vec2 p : lp.ring) poly.push_back(ToPoint(p));
    }
    if (poly.size() < 3 || poly.orientation() != CGAL::COUNTERCLOCKWISE)
      throw std::logic_error("free slice: an obstacle piece is not a counter-clockwise polygon");
    const size_t n = lp.ring.size();
    for (size_t k = 0; k < n; ++k) {
      InputEdge e{poly[k], poly[(k + 1) % n], {}, lp.labels[k]};
      e.box.Add(lp.ring[k]);
      e.box.Add(lp.ring[(k + 1) % n]);
      inputs.push_back(e);
    }
    polys.push_back(std::move(poly));
  }
  Vec2 corners[4] = {{box.xmin, box.ymin}, {box.xmax, box.ymin}, {box.xmax, box.ymax}, {box.xmin, box.ymax}};
  // Box sides in counter-clockwise order: y = ymin, x = xmax, y = ymax, x = xmin.
  const int side_label[4] = {box_labels[2], box_labels[1], box_labels[3], box_labels[0]};
  Polygon box_poly;
  for (int k = 0; k < 4; ++k) {
    box_poly.push_back(ToPoint(corners[k]));
    InputEdge e{ToPoint(corners[k]), ToPoint(corners[(k + 1) % 4]), {}, side_label[k]};
    e.box.Add(corners[k]);
    e.box.Add(corners[(k + 1) % 4]);
    inputs.push_back(e);
  }

  PolygonSet obstacle_set;
  if (!polys.empty()) obstacle_set.join(polys.begin(), polys.end());
  PolygonSet free_set(box_poly);
  free_set.difference(obstacle_set);

  std::list<PolygonWithHoles> parts;
  free_set.polygons_with_holes(std::back_inserter(parts));
  const EdgeIndex index(inputs);
  FreeSlice slice;
  std::map<std::pair<double, double>, int> seen;
  for (const PolygonWithHoles& pwh : parts) {
    FreeComponent comp;
    comp.outer = MakeLoop(pwh.outer_boundary(), index);
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) comp.holes.push_back(MakeLoop(*h, index));
    auto note = [&](const Loop& loop) {
      for (Vec2 p : loop.vertices)
        if (seen[{p.x, p.y}]++ > 0) slice.pinched = true;
    };
    note(comp.outer);
    for (const Loop& h : comp.holes) note(h);
    slice.components.push_back(std::move(comp));
  }
  return slice;
}

namespace {

struct FaceInfo {
  int depth = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb0 = CGAL::Constrained_triangulation_face_base_2<K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K, Fb0>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

// Marks faces by nesting depth from the infinite face (the CGAL polygon-triangulation recipe):
// faces of odd depth are inside the domain.
void MarkDomains(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().depth = -1;
  std::list<Cdt::Face_handle> border{cdt.infinite_face()};
  int depth = 0;
  while (!border.empty()) {
    std::list<Cdt::Face_handle> next_border;
    while (!border.empty()) {
      std::list<Cdt::Face_handle> queue{border.front()};
      border.pop_front();
      while (!queue.empty()) {
        Cdt::Face_handle f = queue.front();
        queue.pop_front();
        if (f->info().depth != -1) continue;
        f->info().depth = depth;
        for (int i = 0; i < 3; ++i) {
          Cdt::Face_handle n = f->neighbor(i);
          if (n->info().depth != -1) continue;
          if (cdt.is_constrained({f, i}))
            next_border.push_back(n);
          else
            queue.push_back(n);
        }
      }
    }
    border.swap(next_border);
    ++depth;
  }
}

}  // namespace

std::vector<std::array<int, 3>> TriangulateFreeSlice(const FreeSlice& slice) {
  if (slice.pinched) throw std::logic_error("triangulate: the free slice is pinched");
  Cdt cdt;
  int next_index = 0;
  auto insert_loop = [&](const Loop& loop) {
    std::vector<Cdt::Vertex_handle> vh;
    for (Vec2 p : loop.vertices) {
      Cdt::Vertex_handle h = cdt.insert(ToPoint(p));
      h->info() = next_index++;
      vh.push_back(h);
    }
    for (size_t k = 0; k < vh.size(); ++k) cdt.insert_constraint(vh[k], vh[(k + 1) % vh.size()]);
  };
  for (const FreeComponent& c : slice.components) {
    insert_loop(c.outer);
    for (const Loop& h : c.holes) insert_loop(h);
  }
  if (static_cast<int>(cdt.number_of_vertices()) != next_index)
    throw std::logic_error("triangulate: slice vertices coincide");
  if (cdt.dimension() < 2) return {};  // no free space (or none with area)
  MarkDomains(cdt);
  std::vector<std::array<int, 3>> triangles;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().depth % 2 != 1) continue;
    triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return triangles;
}

}  // namespace fmp::geometry
