#include "cspace/query.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "common/error.h"
#include "cspace/tolerances.h"

namespace fmp::cspace {

CSpaceIndex::CSpaceIndex(const fmp::v1::CSpace& cspace, const std::string& path) : cspace_(cspace) {
  task_ = io::ValidateTask(cspace.task(), path, /*warn=*/false);
  model_ = std::make_unique<Model>(task_);
  if (static_cast<int>(model_->contacts().size()) != cspace.contacts_size())
    throw Error(ExitCode::kDataError, path,
                "has " + std::to_string(cspace.contacts_size()) + " contacts, but its task gives " +
                    std::to_string(model_->contacts().size()) + "; was it made by another version of cspace-build?");
  sections_ = std::make_unique<Sections>(*model_, cspace_);
  CheckReferences(path);
}

// What the artefact's contacts, C-edges and cells refer to, against the model rebuilt from its
// task: each contact is the model's, each C-edge fits its contacts (CEdgeMismatch), each prism is a
// finite counter-clockwise triangle and each item a finite segment at its slab's middle (a C-edge
// resealed with another contact evaluates elsewhere, or to NaN). kDataError naming the first.
void CSpaceIndex::CheckReferences(const std::string& path) const {
  auto violation = [&](const std::string& where, const std::string& what) {
    throw Error(ExitCode::kDataError, path, where + ": " + what);
  };
  for (int i = 0; i < cspace_.contacts_size(); ++i)
    if (cspace_.contacts(i).SerializeAsString() != model_->contacts()[i].proto.SerializeAsString())
      violation("contact " + std::to_string(i), "is not contact " + std::to_string(i) + " of its task's model");
  for (int i = 0; i < cspace_.cedges_size(); ++i)
    if (std::string bad = CEdgeMismatch(*model_, cspace_.cedges(i)); !bad.empty())
      violation("C-edge " + std::to_string(i), bad);
  auto finite = [](Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); };
  for (int p = 0; p < cspace_.prisms_size(); ++p) {
    const auto& slab = cspace_.slabs(cspace_.prisms(p).slab());
    const Triangle2 t = sections_->PrismAt(p, 0.5 * (slab.phi_begin() + slab.phi_end()));
    const double area2 = geometry::Cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
    if (!finite(t.p[0]) || !finite(t.p[1]) || !finite(t.p[2]) || !(area2 > 0))
      violation("prism " + std::to_string(p),
                "its C-edges do not form a counter-clockwise triangle at the middle of its slab (twice its area: " +
                    Num(area2) + " mm^2)");
  }
  for (int i = 0; i < cspace_.items_size(); ++i) {
    const auto& slab = cspace_.slabs(cspace_.items(i).slab());
    const Segment2 s = sections_->ItemAt(i, 0.5 * (slab.phi_begin() + slab.phi_end()));
    if (!finite(s.a) || !finite(s.b))
      violation("item " + std::to_string(i), "its C-edges do not meet at the middle of its slab");
  }
}

namespace {
void AppendLine(std::string* out, const char* kind, int id, Vec2 p, double phi) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %d %.17g %.17g %.17g\n", kind, id, p.x, p.y, phi);
  *out += buf;
}
}  // namespace

namespace {
// Distance from p to the triangle t (0 inside); t counter-clockwise and not degenerate.
double TriangleDistance(const Triangle2& t, Vec2 p) {
  bool inside = true;
  double d = INFINITY;
  for (int k = 0; k < 3; ++k) {
    Vec2 a = t.p[k], b = t.p[(k + 1) % 3];
    if (geometry::Cross(b - a, p - a) < 0) inside = false;
    d = std::fmin(d, geometry::PointSegmentDistance(p, a, b));
  }
  return inside ? 0 : d;
}
}  // namespace

// A configuration belongs to every cell it touches: on a side shared by two prisms, on a slab
// boundary (the sections of both slabs), on a C-item. A prism whose section is degenerate at phi
// (a slab boundary where its triangle flattens) is skipped: the point then lies on a side of the
// prisms around it, and there its cell coordinates are finite.
CSpaceIndex::Location CSpaceIndex::Locate(double x, double y, double phi) const {
  Location loc;
  if (cspace_.full_circle()) {
    phi = std::remainder(phi, 2 * M_PI);
    if (phi >= M_PI) phi -= 2 * M_PI;
  }
  const geometry::Box& box = model_->box();
  if (!(phi >= cspace_.phi_min() && phi <= cspace_.phi_max()) || x < box.xmin || x > box.xmax || y < box.ymin ||
      y > box.ymax)
    return loc;
  Vec2 p{x, y};
  const double tol = kLocateContact * (1 + geometry::Norm(p));
  auto add_prism = [&](int prism) {
    if (std::find(loc.prisms.begin(), loc.prisms.end(), prism) == loc.prisms.end()) loc.prisms.push_back(prism);
  };
  std::vector<int> free_prisms;
  for (const auto& slab : cspace_.slabs()) {
    if (phi < slab.phi_begin() || phi > slab.phi_end()) continue;
    for (int item : slab.items()) {
      Segment2 s = sections_->ItemAt(item, phi);
      if (geometry::PointSegmentDistance(p, s.a, s.b) > tol) continue;
      if (loc.kind != Location::Kind::kContact) loc.id = item;
      loc.kind = Location::Kind::kContact;
      loc.items.push_back(item);
    }
    for (int prism : slab.prisms()) {
      Triangle2 t = sections_->PrismAt(prism, phi);
      if (!(geometry::Cross(t.p[1] - t.p[0], t.p[2] - t.p[0]) > 0)) continue;
      if (TriangleDistance(t, p) <= tol) free_prisms.push_back(prism);
    }
  }
  if (loc.kind == Location::Kind::kContact) {
    for (int item : loc.items) add_prism(cspace_.items(item).prism());
    for (int prism : free_prisms) add_prism(prism);
  } else if (!free_prisms.empty()) {
    loc.kind = Location::Kind::kFree;
    loc.id = free_prisms[0];
    for (int prism : free_prisms) add_prism(prism);
  } else {
    loc.kind = Location::Kind::kObstacle;
  }
  return loc;
}

std::string CSpaceIndex::Sample(int per_cell, uint64_t seed) const {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto open01 = [&]() {
    double u;
    do u = uni(rng);
    while (u <= 0.0);
    return u;
  };
  std::string out;
  for (int pid = 0; pid < cspace_.prisms_size(); ++pid) {
    const auto& slab = cspace_.slabs(cspace_.prisms(pid).slab());
    int rejected = 0;
    for (int k = 0; k < per_cell; ++k) {
      double phi = slab.phi_begin() + (slab.phi_end() - slab.phi_begin()) * open01();
      double r1 = open01(), r2 = open01();
      if (r1 + r2 >= 1) {
        r1 = 1 - r1;
        r2 = 1 - r2;
      }
      if (r1 <= 0 || r2 <= 0 || r1 + r2 >= 1) {
        --k;
        continue;
      }
      Triangle2 t = sections_->PrismAt(pid, phi);
      Vec2 p = t.p[0] + r1 * (t.p[1] - t.p[0]) + r2 * (t.p[2] - t.p[0]);
      // Keep kSampleMargin from the sides that are contacts or bounds; give up on a cell after
      // enough tries (a sliver thinner than the margin).
      bool near_side = false;
      const auto& prism = cspace_.prisms(pid);
      for (int side = 0; side < 3; ++side)
        if ((prism.side_items(side) >= 0 || prism.side_bounds(side) >= 0) &&
            geometry::PointSegmentDistance(p, t.p[side], t.p[(side + 1) % 3]) < kSampleMargin * (1 + geometry::Norm(p)))
          near_side = true;
      if (near_side) {
        if (++rejected > 100 * per_cell) break;
        --k;
        continue;
      }
      AppendLine(&out, "free", pid, p, phi);
    }
  }
  for (int iid = 0; iid < cspace_.items_size(); ++iid) {
    const auto& slab = cspace_.slabs(cspace_.items(iid).slab());
    for (int k = 0; k < per_cell; ++k) {
      double phi = slab.phi_begin() + (slab.phi_end() - slab.phi_begin()) * open01();
      double a = open01();
      if (a >= 1) {
        --k;
        continue;
      }
      Segment2 s = sections_->ItemAt(iid, phi);
      AppendLine(&out, "contact", iid, s.a + a * (s.b - s.a), phi);
    }
  }
  return out;
}

std::string LocationText(const CSpaceIndex::Location& loc) {
  switch (loc.kind) {
    case CSpaceIndex::Location::Kind::kFree:
      return "free " + std::to_string(loc.id);
    case CSpaceIndex::Location::Kind::kContact:
      return "contact " + std::to_string(loc.id);
    case CSpaceIndex::Location::Kind::kObstacle:
      return "obstacle";
    default:
      return "outside";
  }
}

}  // namespace fmp::cspace
