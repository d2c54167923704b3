#include "cspace/model.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/exact.h"

namespace fmp::cspace {

using geometry::Ring;

namespace {

SimplePolygon Simplify(const Ring& ring) {
  SimplePolygon out;
  std::vector<int> idx(ring.size());
  for (size_t i = 0; i < ring.size(); ++i) idx[i] = static_cast<int>(i);
  bool changed = true;
  while (changed && idx.size() > 3) {
    changed = false;
    for (size_t k = 0; k < idx.size(); ++k) {
      size_t n = idx.size();
      Vec2 a = ring[idx[(k + n - 1) % n]], b = ring[idx[k]], c = ring[idx[(k + 1) % n]];
      if (geometry::OrientationSign(a, b, c) == 0) {
        idx.erase(idx.begin() + static_cast<long>(k));
        changed = true;
        break;
      }
    }
  }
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

Vec2 Rot(double phi, Vec2 v) { return geometry::Rotate(phi, v); }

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

}  // namespace

void ContactDef::Segment(double phi, Vec2* p0, Vec2* p1) const {
  switch (proto.type()) {
    case fmp::v1::Contact::TYPE_B:
      *p0 = b0 - Rot(phi, a0);
      *p1 = b1 - Rot(phi, a0);
      return;
    case fmp::v1::Contact::TYPE_A:
      *p0 = b0 - Rot(phi, a0);
      *p1 = b0 - Rot(phi, a1);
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
  const Ring& m = manipulated_.ring;
  const int nm = static_cast<int>(m.size());

  for (int o = 0; o < static_cast<int>(statics_.size()); ++o) {
    const Ring& s = statics_[o].ring;
    const int ns = static_cast<int>(s.size());
    // Type A: static vertex k on manipulated edge j.
    for (int k = 0; k < ns; ++k) {
      for (int j = 0; j < nm; ++j) {
        ContactDef c;
        c.proto.set_type(fmp::v1::Contact::TYPE_A);
        c.proto.set_static_object(o);
        c.proto.set_static_vertex(statics_[o].original[k]);
        c.proto.set_manipulated_edge(manipulated_.original[j]);
        c.b0 = s[k];
        c.a0 = m[j];
        c.a1 = m[(j + 1) % nm];
        Vec2 nu = OutwardNormal(c.a0, c.a1);
        double d = geometry::Dot(nu, c.a0);
        c.face.nx = {nu.x, -nu.y, 0};
        c.face.ny = {nu.y, nu.x, 0};
        c.face.h = {nu.x * c.b0.x + nu.y * c.b0.y, -nu.y * c.b0.x + nu.x * c.b0.y, -d};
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
        c.a0 = m[i];
        c.b0 = s[l];
        c.b1 = s[(l + 1) % ns];
        Vec2 eta = OutwardNormal(c.b0, c.b1);
        c.face.nx = {0, 0, eta.x};
        c.face.ny = {0, 0, eta.y};
        c.face.h = {-(eta.x * c.a0.x + eta.y * c.a0.y), -(eta.y * c.a0.x - eta.x * c.a0.y),
                    geometry::Dot(eta, c.b0)};
        b_index_[{o, l, i}] = static_cast<int>(contacts_.size());
        contacts_.push_back(c);
      }
    }
  }
  // The workspace bounds: x = xmin, x = xmax, y = ymin, y = ymax.
  const fmp::v1::Contact::Bound bounds[4] = {
      fmp::v1::Contact::BOUND_X_MIN, fmp::v1::Contact::BOUND_X_MAX, fmp::v1::Contact::BOUND_Y_MIN,
      fmp::v1::Contact::BOUND_Y_MAX};
  for (int side = 0; side < 4; ++side) {
    ContactDef c;
    c.proto.set_type(fmp::v1::Contact::TYPE_BOUND);
    c.proto.set_bound(bounds[side]);
    bool vertical = side < 2;
    double v = side == 0 ? box_.xmin : side == 1 ? box_.xmax : side == 2 ? box_.ymin : box_.ymax;
    c.face.nx = {0, 0, vertical ? 1.0 : 0.0};
    c.face.ny = {0, 0, vertical ? 0.0 : 1.0};
    c.face.h = {0, 0, v};
    c.b0 = vertical ? Vec2{v, box_.ymin} : Vec2{box_.xmin, v};
    c.b1 = vertical ? Vec2{v, box_.ymax} : Vec2{box_.xmax, v};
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
      phi, [](const geometry::BBox&) { return true; },
      [&](geometry::LabelledPolygon&& sum) {
        out.push_back(std::move(sum));
        return true;
      });
  return out;
}

bool Model::DeepInsideObstacle(double phi, Vec2 p, double depth) const {
  bool inside = false;
  ForEachPiece(
      phi,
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

void Model::ForEachPiece(double phi, const std::function<bool(const geometry::BBox&)>& wanted,
                         const std::function<bool(geometry::LabelledPolygon&&)>& emit) const {
  const Ring& m = manipulated_.ring;
  for (int o = 0; o < static_cast<int>(statics_.size()); ++o) {
    const SimplePolygon& sp = statics_[o];
    for (const geometry::ConvexPiece& P : sp.pieces) {
      std::vector<Vec2> pv;
      geometry::BBox pbox;
      for (int v : P.vertices) {
        pv.push_back(sp.ring[v]);
        pbox.Add(sp.ring[v]);
      }
      for (const geometry::ConvexPiece& Q : manipulated_.pieces) {
        std::vector<Vec2> wv;  // -R(phi) Q
        geometry::BBox wbox;
        for (int v : Q.vertices) {
          wv.push_back(Vec2{0, 0} - Rot(phi, m[v]));
          wbox.Add(wv.back());
        }
        geometry::BBox sum_box;
        sum_box.Add({pbox.xmin + wbox.xmin, pbox.ymin + wbox.ymin});
        sum_box.Add({pbox.xmax + wbox.xmax, pbox.ymax + wbox.ymax});
        if (!wanted(sum_box)) continue;
        const int np = static_cast<int>(pv.size()), nq = static_cast<int>(wv.size());
        const int i0 = Lowest(pv), j0 = Lowest(wv);
        geometry::LabelledPolygon sum;
        // Edge angles from the lowest vertices, made non-decreasing (they only wrap past 2 pi
        // by rounding).
        auto angles = [](const std::vector<Vec2>& v, int start) {
          const int n = static_cast<int>(v.size());
          std::vector<double> a(n);
          for (int k = 0; k < n; ++k) {
            a[k] = Angle(v[(start + k + 1) % n] - v[(start + k) % n]);
            if (k > 0 && a[k] < a[k - 1]) a[k] += 2 * M_PI;
          }
          return a;
        };
        const std::vector<double> ap = angles(pv, i0), aq = angles(wv, j0);
        auto label_p = [&](int pi, int qj) {  // P's edge pi with Q's vertex qj: type B
          int edge = P.edges[pi];
          return edge < 0 ? kNoContact : ContactB(o, edge, Q.vertices[qj]);
        };
        auto label_q = [&](int pi, int qj) {  // P's vertex pi with Q's edge qj: type A
          int edge = Q.edges[qj];
          return edge < 0 ? kNoContact : ContactA(o, P.vertices[pi], edge);
        };
        int i = 0, j = 0;
        while (i < np || j < nq) {
          int pi = (i0 + i) % np, qj = (j0 + j) % nq;
          sum.ring.push_back(pv[pi] + wv[qj]);
          double a = i < np ? ap[i] : INFINITY, b = j < nq ? aq[j] : INFINITY;
          if (a < b) {
            sum.labels.push_back(label_p(pi, qj));
            ++i;
          } else if (b < a) {
            sum.labels.push_back(label_q(pi, qj));
            ++j;
          } else {  // parallel edges (only at a critical orientation): both, P's first
            sum.labels.push_back(label_p(pi, qj));
            sum.ring.push_back(pv[(pi + 1) % np] + wv[qj]);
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

std::vector<std::string> Model::Structure(const geometry::FreeSlice& slice) {
  std::vector<std::string> lines;
  auto canon = [&](const geometry::Loop& loop, const char* tag) {
    const size_t n = loop.labels.size();
    std::vector<int> best;
    for (size_t r = 0; r < n; ++r) {
      std::vector<int> rot(n);
      for (size_t k = 0; k < n; ++k) rot[k] = loop.labels[(r + k) % n];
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
