#include "uncertainty/contact_domain.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "uncertainty/tolerances.h"

namespace fmp::uncertainty {

using cspace::Vec2;
using geometry::Cross;
using geometry::Dot;
using geometry::Norm;

namespace {

int IndexOf(const geometry::Ring& ring, Vec2 p) {
  for (size_t k = 0; k < ring.size(); ++k)
    if (ring[k] == p) return static_cast<int>(k);
  return -1;
}

std::string LabelOf(const fmp::v1::Contact& c) {
  const std::string so = std::to_string(c.static_object());
  if (c.type() == fmp::v1::Contact::TYPE_A)
    return "A s" + so + "v" + std::to_string(c.static_vertex()) + "/m" + std::to_string(c.manipulated_edge());
  return "B m" + std::to_string(c.manipulated_vertex()) + "/s" + so + "e" + std::to_string(c.static_edge());
}

// min over the segment a-b of |p - s| - r(s), r growing linearly from ra at a to rb at b: the gap
// between p and a segment whose radius varies along it. Convex along the segment; with x the
// distance from a along it, the unconstrained minimum is at x - along = k h / sqrt(1 - k^2), k the
// radius' slope (|k| < 1: a radius never grows faster than the segment), clamped to the segment.
double TaperedGap(Vec2 p, Vec2 a, Vec2 b, double ra, double rb) {
  const double length = Norm(b - a);
  auto gap = [&](double x) {
    const double t = length > 0 ? x / length : 0;
    return Norm(p - (a + t * (b - a))) - (ra + t * (rb - ra));
  };
  if (!(length > 0)) return gap(0);
  const double k = (rb - ra) / length;
  if (!(std::fabs(k) < 1)) return std::min(gap(0), gap(length));
  const Vec2 u = (1 / length) * (b - a), q = p - a;
  const double along = u.x * q.x + u.y * q.y, h = std::fabs(u.x * q.y - u.y * q.x);
  return gap(std::clamp(along + k * h / std::sqrt(1 - k * k), 0.0, length));
}

Vec2 Unit(Vec2 v) {
  double n = Norm(v);
  return {v.x / n, v.y / n};
}

}  // namespace

ContactIndex::ContactIndex(const cspace::Model& model, const Bounds& bounds) : model_(model), bounds_(bounds) {
  const geometry::Ring& m = model.manipulated().ring;
  const int nm = static_cast<int>(m.size());
  // The centres of the parts' rigid deviations: the vertex centroids of the task's own rings (the
  // worlds' sim::SampleWorld turns each part about them).
  const io::TaskModel& task = model.task();
  for (const auto& o : task.statics)
    static_centre_.push_back(bounds_.static_pivot.value_or(io::VertexCentroid(o.ring)));
  manipulated_centre_ = bounds_.manipulated_pivot.value_or(io::VertexCentroid(task.manipulated.ring));
  auto static_move = [&](int object, Vec2 p) { return bounds_.statics.VertexMm(Norm(p - static_centre_[object])); };
  auto manipulated_move = [&](Vec2 a) { return bounds_.manipulated.VertexMm(Norm(a - manipulated_centre_)); };
  for (const Vec2& a : m) object_radius_ = std::max(object_radius_, Norm(a));
  const auto& defs = model.contacts();
  for (int id = 0; id < static_cast<int>(defs.size()); ++id) {
    const cspace::ContactDef& d = defs[id];
    const auto type = d.proto.type();
    if (type != fmp::v1::Contact::TYPE_A && type != fmp::v1::Contact::TYPE_B) continue;  // bounds: no force
    BasicContact c;
    std::pair<double, double> ends;  // R at the segment's ends, but for eps_pr
    c.id = id;
    c.type_a = type == fmp::v1::Contact::TYPE_A;
    c.static_object = d.proto.static_object();
    const geometry::Ring& s = model.statics()[c.static_object].ring;
    const int ns = static_cast<int>(s.size());
    if (c.type_a) {
      c.static_feature = IndexOf(s, d.b0);
      c.manipulated_feature = IndexOf(m, d.a0);
      if (!model.statics()[c.static_object].convex_vertex[c.static_feature]) continue;  // a reflex vertex never touches
      c.lever_mm = std::max(Norm(d.a0), Norm(d.a1));
      c.manipulated_edge_len = Norm(d.a1 - d.a0);
      c.static_move_mm = static_move(c.static_object, d.b0);
      c.manipulated_move_mm = std::max(manipulated_move(d.a0), manipulated_move(d.a1));
      ends = {c.static_move_mm + manipulated_move(d.a0) + Norm(d.a0) * bounds_.eps_phir_rad,
              c.static_move_mm + manipulated_move(d.a1) + Norm(d.a1) * bounds_.eps_phir_rad};
      Vec2 prev = s[(c.static_feature + ns - 1) % ns], next = s[(c.static_feature + 1) % ns];
      c.vertex_edge_dir[0] = Unit(prev - d.b0);
      c.vertex_edge_dir[1] = Unit(next - d.b0);
      c.vertex_edge_len[0] = Norm(prev - d.b0);
      c.vertex_edge_len[1] = Norm(next - d.b0);
    } else {
      c.static_feature = IndexOf(s, d.b0);
      c.manipulated_feature = IndexOf(m, d.a0);
      if (!model.manipulated().convex_vertex[c.manipulated_feature]) continue;
      c.lever_mm = Norm(d.a0);
      c.static_edge_len = Norm(d.b1 - d.b0);
      c.static_move_mm = std::max(static_move(c.static_object, d.b0), static_move(c.static_object, d.b1));
      c.manipulated_move_mm = manipulated_move(d.a0);
      ends = {static_move(c.static_object, d.b0) + c.manipulated_move_mm + c.lever_mm * bounds_.eps_phir_rad,
              static_move(c.static_object, d.b1) + c.manipulated_move_mm + c.lever_mm * bounds_.eps_phir_rad};
      Vec2 prev = m[(c.manipulated_feature + nm - 1) % nm], next = m[(c.manipulated_feature + 1) % nm];
      c.vertex_edge_dir[0] = Unit(prev - d.a0);
      c.vertex_edge_dir[1] = Unit(next - d.a0);
      c.vertex_edge_len[0] = Norm(prev - d.a0);
      c.vertex_edge_len[1] = Norm(next - d.a0);
    }
    c.label = LabelOf(d.proto);
    contacts_.push_back(c);
    radius_.push_back(c.static_move_mm + c.manipulated_move_mm + bounds_.eps_pr_mm + c.lever_mm * bounds_.eps_phir_rad);
    radius_ends_.push_back({ends.first + bounds_.eps_pr_mm, ends.second + bounds_.eps_pr_mm});
    max_radius_ = std::max(max_radius_, radius_.back());
  }
  BuildGrid();
}

void ContactIndex::BuildGrid() {
  // The static features, each with its contacts and its reach: no contact of the feature can be
  // compatible with a reference point further than reach from it (the largest radius plus the
  // largest distance of a manipulated feature from the reference point).
  std::map<std::tuple<int, int, bool>, int> feature_of;
  for (size_t k = 0; k < contacts_.size(); ++k) {
    const BasicContact& c = contacts_[k];
    auto key = std::make_tuple(c.static_object, c.static_feature, c.type_a);
    auto it = feature_of.find(key);
    if (it == feature_of.end()) {
      const cspace::ContactDef& d = Def(static_cast<int>(k));
      it = feature_of.emplace(key, static_cast<int>(features_.size())).first;
      features_.push_back({d.b0, c.type_a ? d.b0 : d.b1, {}, 0});
    }
    Feature& f = features_[it->second];
    f.contacts.push_back(static_cast<int>(k));
    f.reach = std::max(f.reach, radius_[k] + object_radius_ + kCompatibleSlackMm);
  }
  if (features_.empty()) return;
  geometry::BBox all;
  std::vector<geometry::BBox> boxes;
  for (const Feature& f : features_) {
    geometry::BBox b{std::fmin(f.a.x, f.b.x) - f.reach, std::fmin(f.a.y, f.b.y) - f.reach,
                     std::fmax(f.a.x, f.b.x) + f.reach, std::fmax(f.a.y, f.b.y) + f.reach};
    boxes.push_back(b);
    all.Add({b.xmin, b.ymin});
    all.Add({b.xmax, b.ymax});
  }
  cell_mm_ =
      std::max({0.5 * object_radius_, kMinIndexCellMm, (all.xmax - all.xmin) / 512, (all.ymax - all.ymin) / 512});
  x0_ = all.xmin;
  y0_ = all.ymin;
  nx_ = std::max(1, static_cast<int>(std::ceil((all.xmax - all.xmin) / cell_mm_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((all.ymax - all.ymin) / cell_mm_)));
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  auto cx = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - x0_) / cell_mm_)), 0, nx_ - 1); };
  auto cy = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - y0_) / cell_mm_)), 0, ny_ - 1); };
  for (size_t f = 0; f < features_.size(); ++f)
    for (int ix = cx(boxes[f].xmin); ix <= cx(boxes[f].xmax); ++ix)
      for (int iy = cy(boxes[f].ymin); iy <= cy(boxes[f].ymax); ++iy)
        cells_[static_cast<size_t>(iy) * nx_ + ix].push_back(static_cast<int>(f));
}

void ContactIndex::SegmentAt(int contact, double cs, double sn, Vec2* p0, Vec2* p1) const {
  const cspace::ContactDef& d = Def(contact);
  auto rot = [&](Vec2 v) { return Vec2{cs * v.x - sn * v.y, sn * v.x + cs * v.y}; };
  if (contacts_[contact].type_a) {
    *p0 = d.b0 - rot(d.a0);
    *p1 = d.b0 - rot(d.a1);
  } else {
    Vec2 r = rot(d.a0);
    *p0 = d.b0 - r;
    *p1 = d.b1 - r;
  }
}

bool ContactIndex::Compatible(int contact, const Configuration& c, double cs, double sn) const {
  Vec2 p0, p1;
  SegmentAt(contact, cs, sn, &p0, &p1);
  const Vec2 p{c.x, c.y};
  const double d = geometry::PointSegmentDistance(p, p0, p1);
  const auto [r0, r1] = radius_ends_[contact];
  if (d > std::max(r0, r1) + kCompatibleSlackMm) return false;
  if (d > std::min(r0, r1) + kCompatibleSlackMm && TaperedGap(p, p0, p1, r0, r1) > kCompatibleSlackMm) return false;
  return Applicable(contact, cs, sn);
}

double ContactIndex::Distance(int contact, const Configuration& c) const {
  Vec2 p0, p1;
  Def(contact).Segment(c.phi, &p0, &p1);
  return geometry::PointSegmentDistance({c.x, c.y}, p0, p1);
}

Configuration ContactIndex::NearestContactConfiguration(int contact, const Configuration& c) const {
  Vec2 p0, p1;
  Def(contact).Segment(c.phi, &p0, &p1);
  Vec2 d = p1 - p0;
  double len2 = Dot(d, d);
  double t = len2 > 0 ? std::clamp(Dot(Vec2{c.x, c.y} - p0, d) / len2, 0.0, 1.0) : 0;
  Vec2 p = p0 + t * d;
  return {p.x, p.y, c.phi};
}

bool ContactIndex::Applicable(int contact, double cs, double sn) const {
  const BasicContact& c = contacts_[contact];
  const cspace::ContactDef& d = Def(contact);
  // The normal the vertex's edges must not cross: the touched edge's outward normal (B: static,
  // world; A: manipulated, turned by phi), in the frame of the vertex's edges.
  Vec2 normal;
  double turn_touched;
  if (c.type_a) {
    Vec2 e = d.a1 - d.a0;
    Vec2 n = Unit({e.y, -e.x});
    normal = {cs * n.x - sn * n.y, sn * n.x + cs * n.y};
    turn_touched = bounds_.manipulated.EdgeTurnRad(c.manipulated_edge_len);
  } else {
    Vec2 e = d.b1 - d.b0;
    Vec2 n = Unit({e.y, -e.x});
    normal = {cs * n.x + sn * n.y, -sn * n.x + cs * n.y};  // turned by -phi: the object frame of a0's edges
    turn_touched = bounds_.statics.EdgeTurnRad(c.static_edge_len);
  }
  for (int k = 0; k < 2; ++k) {
    double turn = bounds_.eps_phir_rad + turn_touched +
                  (c.type_a ? bounds_.statics : bounds_.manipulated).EdgeTurnRad(c.vertex_edge_len[k]);
    if (turn >= M_PI / 2) continue;
    if (Dot(normal, c.vertex_edge_dir[k]) < -std::sin(turn) - kSignTolerance) return false;
  }
  return true;
}

std::vector<int> ContactIndex::CompatibleContacts(const Configuration& c) const {
  std::vector<int> out;
  if (cells_.empty()) return out;
  const int ix = static_cast<int>(std::floor((c.x - x0_) / cell_mm_)),
            iy = static_cast<int>(std::floor((c.y - y0_) / cell_mm_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return out;
  const std::vector<int>& cell = cells_[static_cast<size_t>(iy) * nx_ + ix];
  if (cell.empty()) return out;
  const double cs = std::cos(c.phi), sn = std::sin(c.phi);
  for (int f : cell) {
    const Feature& feature = features_[f];
    if (geometry::PointSegmentDistance({c.x, c.y}, feature.a, feature.b) > feature.reach) continue;
    for (int k : feature.contacts)
      if (Compatible(k, c, cs, sn)) out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double ContactIndex::SharedMove(const std::vector<int>& ids) const {
  // M's part: the whole move of a vertex every contact touches with (type B, one manipulated
  // vertex), else M's rigid translation (placement; 0 per vertex).
  const BasicContact& first = contacts_[ids[0]];
  bool one_m_vertex = !first.type_a, one_s_vertex = first.type_a, one_object = true;
  for (int k : ids) {
    const BasicContact& c = contacts_[k];
    one_m_vertex = one_m_vertex && !c.type_a && c.manipulated_feature == first.manipulated_feature;
    one_s_vertex =
        one_s_vertex && c.type_a && c.static_object == first.static_object && c.static_feature == first.static_feature;
    one_object = one_object && c.static_object == first.static_object;
  }
  double shared_m = one_m_vertex ? first.manipulated_move_mm : bounds_.manipulated.SharedMm();
  // The static part: the whole move of one static vertex, else the static object's rigid
  // translation when every contact touches the same object.
  double shared_s = one_s_vertex ? first.static_move_mm : one_object ? bounds_.statics.SharedMm() : 0;
  for (int k : ids) {
    shared_m = std::min(shared_m, contacts_[k].manipulated_move_mm);
    shared_s = std::min(shared_s, contacts_[k].static_move_mm);
  }
  return bounds_.eps_pr_mm + shared_m + shared_s;
}

bool ContactIndex::PairAboutPivot(const Configuration& c, int i, int j) const {
  // Both contacts touch one static object, whose shape the placement keeps: what matters is M's
  // pose relative to it. Its rotation relative to the observed one lies within
  // eps_phir + theta_m + theta_s; its reference point within eps_pr + eps_m (+ M's turn about its
  // centroid) + eps_s (+ the object's turn about its own, at M's reference point) of the observed
  // one; the shapes within sigma_s + sigma_m. The rotation is sampled, each sample widened by how
  // far a contact's segment of reference points moves between samples (its lever times half the
  // step).
  const io::PartDeviation &st = bounds_.statics, &mp = bounds_.manipulated;
  const int object = contacts_[i].static_object;
  const double turn_s = 2 * std::sin(std::min(st.theta_rad, M_PI) / 2),
               turn_m = 2 * std::sin(std::min(mp.theta_rad, M_PI) / 2);
  const double near = bounds_.eps_pr_mm + mp.eps_mm + turn_m * Norm(manipulated_centre_) + st.eps_mm;
  const double shared = near + turn_s * (Norm(Vec2{c.x, c.y} - static_centre_[object]) + near);
  const double span = bounds_.eps_phir_rad + mp.theta_rad + st.theta_rad;
  // At most kMaxPairRotationSamples: a coarser step stays an outer bound (each sample's widening
  // grows with it); a quarter-turn theta_s sampled at the fine step ran plan-synth past 30 s.
  const int samples =
      std::clamp(static_cast<int>(std::ceil(2 * span / kPairRotationStepRad)), 1, kMaxPairRotationSamples);
  const double half_step = span / samples;
  const int ids[2] = {i, j};
  std::vector<Capsule> sets(3);
  sets[0] = {{c.x, c.y}, {c.x, c.y}, shared};
  for (int k = 0; k <= samples; ++k) {
    const double phi = c.phi - span + 2 * span * k / samples;
    for (int n = 0; n < 2; ++n) {
      Def(ids[n]).Segment(phi, &sets[n + 1].a, &sets[n + 1].b);
      sets[n + 1].r = st.sigma_mm + mp.sigma_mm + contacts_[ids[n]].lever_mm * half_step;
    }
    if (CapsulesMeet(sets, kCompatibleSlackMm)) return true;
  }
  return false;
}

bool ContactIndex::PairIdentification(const Configuration& c, int i, int j) const {
  if (bounds_.statics.model == io::DeviationModel::kPlacement &&
      contacts_[i].static_object == contacts_[j].static_object && !PairAboutPivot(c, i, j))
    return false;
  const double shared = SharedMove({i, j});
  std::vector<Capsule> sets(3);
  sets[0] = {{c.x, c.y}, {c.x, c.y}, shared};
  int ids[2] = {i, j};
  for (int k = 0; k < 2; ++k) {
    Def(ids[k]).Segment(c.phi, &sets[k + 1].a, &sets[k + 1].b);
    sets[k + 1].r = std::max(0.0, radius_[ids[k]] - shared);
  }
  return CapsulesMeet(sets, kCompatibleSlackMm);
}

std::vector<Situation> ContactIndex::CompatibleTriples(const Configuration& c,
                                                       const std::vector<Situation>& pairs) const {
  std::set<std::pair<int, int>> have;
  std::vector<int> members;
  for (const Situation& s : pairs)
    if (s.contacts.size() == 2) {
      have.insert({s.contacts[0], s.contacts[1]});
      members.push_back(s.contacts[0]);
      members.push_back(s.contacts[1]);
    }
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());
  std::vector<Situation> out;
  for (size_t a = 0; a < members.size(); ++a)
    for (size_t b = a + 1; b < members.size(); ++b) {
      if (!have.count({members[a], members[b]})) continue;
      for (size_t d = b + 1; d < members.size(); ++d) {
        if (!have.count({members[a], members[d]}) || !have.count({members[b], members[d]})) continue;
        std::vector<Capsule> sets(4);
        int ids[3] = {members[a], members[b], members[d]};
        // The shared deviations of all three (vertex deviations otherwise independent: an outer
        // bound of shared ones).
        const double shared = SharedMove({ids[0], ids[1], ids[2]});
        sets[0] = {{c.x, c.y}, {c.x, c.y}, shared};
        for (int k = 0; k < 3; ++k) {
          Def(ids[k]).Segment(c.phi, &sets[k + 1].a, &sets[k + 1].b);
          sets[k + 1].r = std::max(0.0, radius_[ids[k]] - shared);
        }
        if (CapsulesMeet(sets, kCompatibleSlackMm)) out.push_back({{ids[0], ids[1], ids[2]}});
      }
    }
  return out;
}

bool ContactIndex::ContactIdentification(const Configuration& c, const Situation& s) const {
  const double cs = std::cos(c.phi), sn = std::sin(c.phi);
  for (int k : s.contacts)
    if (!Compatible(k, c, cs, sn)) return false;
  if (s.contacts.size() == 2) return PairIdentification(c, s.contacts[0], s.contacts[1]);
  return s.contacts.size() == 1;
}

std::vector<Situation> ContactIndex::CompatibleConfiguration(const Configuration& c,
                                                             const std::vector<int>& nominal) const {
  std::vector<int> singles = CompatibleContacts(c);
  std::vector<int> nominal_sorted = nominal;
  std::sort(nominal_sorted.begin(), nominal_sorted.end());
  // The nominal situation and every situation within it (one vertex of a flush edge: the arc's own
  // contact with less support) are the arc's own motion, not contacts it may meet.
  auto own = [&](const std::vector<int>& s) {
    return !nominal_sorted.empty() && std::includes(nominal_sorted.begin(), nominal_sorted.end(), s.begin(), s.end());
  };
  std::vector<Situation> out;
  for (int k : singles)
    if (!own({k})) out.push_back({{k}});
  for (size_t a = 0; a < singles.size(); ++a)
    for (size_t b = a + 1; b < singles.size(); ++b) {
      std::vector<int> pair = {singles[a], singles[b]};
      if (!own(pair) && PairIdentification(c, singles[a], singles[b])) out.push_back({pair});
    }
  return out;
}

// ---- The disk-capsule intersection test.

namespace {

// Whether p lies within the capsule widened by slack_mm (squared distances: the test runs for
// every candidate point of every pair of boundaries).
bool WithinSet(const Capsule& s, Vec2 p, double slack_mm) {
  const double r = s.r + slack_mm;
  return geometry::PointSegmentDistanceSquared(p, s.a, s.b) <= r * r;
}

struct Line {
  Vec2 p, d;  // point, unit direction
};
struct Circle {
  Vec2 c;
  double r;
};

// The boundary curves of a capsule: two lines and two circles (a disk: one circle).
struct Curves {
  Line lines[2];
  Circle circles[2];
  int nl = 0, nc = 0;
};

Curves Boundary(const Capsule& s) {
  Curves out;
  out.circles[out.nc++] = {s.a, s.r};
  Vec2 d = s.b - s.a;
  double len = Norm(d);
  if (len <= 0) return out;
  out.circles[out.nc++] = {s.b, s.r};
  Vec2 u = {d.x / len, d.y / len}, n = {-u.y, u.x};
  out.lines[out.nl++] = {s.a + s.r * n, u};
  out.lines[out.nl++] = {s.a - s.r * n, u};
  return out;
}

// Each Intersect calls `try_point` on the intersection points (at most two) and returns true as
// soon as it does.
template <class F>
bool Intersect(const Line& l, const Line& m, F&& try_point) {
  double den = Cross(l.d, m.d);
  if (std::fabs(den) < kParallelLines) return false;
  double t = Cross(m.p - l.p, m.d) / den;
  return try_point(l.p + t * l.d);
}

template <class F>
bool Intersect(const Line& l, const Circle& c, F&& try_point) {
  double t0 = Dot(c.c - l.p, l.d);
  Vec2 foot = l.p + t0 * l.d;
  double d = Norm(c.c - foot);
  double h2 = c.r * c.r - d * d;
  if (h2 < -kTangentSlack * (1 + c.r * c.r)) return false;
  double h = std::sqrt(std::max(0.0, h2));
  return try_point(foot + h * l.d) || try_point(foot - h * l.d);
}

template <class F>
bool Intersect(const Circle& a, const Circle& b, F&& try_point) {
  Vec2 d = b.c - a.c;
  double dist = Norm(d);
  if (dist <= 0) return false;
  double x = (dist * dist + a.r * a.r - b.r * b.r) / (2 * dist);
  double h2 = a.r * a.r - x * x;
  if (h2 < -kTangentSlack * (1 + a.r * a.r)) return false;
  double h = std::sqrt(std::max(0.0, h2));
  Vec2 u = {d.x / dist, d.y / dist}, n = {-u.y, u.x};
  return try_point(a.c + x * u + h * n) || try_point(a.c + x * u - h * n);
}

}  // namespace

bool CapsulesMeet(const std::vector<Capsule>& sets, double slack_mm) {
  auto inside_all = [&](Vec2 p) {
    for (const Capsule& s : sets)
      if (!WithinSet(s, p, slack_mm)) return false;
    return true;
  };
  // Every two sets meet where all do: two capsules whose segments lie further apart than their radii
  // (each widened by the slack) have no common point, and most candidate situations end here.
  for (size_t i = 0; i < sets.size(); ++i)
    for (size_t j = i + 1; j < sets.size(); ++j) {
      const double r = sets[i].r + sets[j].r + 2 * slack_mm;
      if (geometry::SegmentDistanceSquared(sets[i].a, sets[i].b, sets[j].a, sets[j].b) > r * r) return false;
    }
  // A generic direction: the point of the intersection lowest along it has one or two active sets;
  // with one, it is that set's own extreme point; with two, a meeting point of their boundaries.
  const Vec2 u = {std::sin(0.3717), -std::cos(0.3717)};
  // The sets' boundaries, on the stack for the situations of up to four sets (a triple and the
  // shared disk).
  Curves small[4];
  std::vector<Curves> large(sets.size() > 4 ? sets.size() : 0);
  Curves* curves = sets.size() > 4 ? large.data() : small;
  for (size_t i = 0; i < sets.size(); ++i) {
    const Capsule& s = sets[i];
    Vec2 hi = Dot(u, s.a) >= Dot(u, s.b) ? s.a : s.b, lo = Dot(u, s.a) >= Dot(u, s.b) ? s.b : s.a;
    if (inside_all(hi + s.r * u) || inside_all(lo - s.r * u)) return true;
    curves[i] = Boundary(s);
    // The ends of the straight sides (where two capsules along one line stop overlapping).
    for (int k = 0; k < curves[i].nl; ++k) {
      const Line& l = curves[i].lines[k];
      if (inside_all(l.p) || inside_all(l.p + Norm(s.b - s.a) * l.d)) return true;
    }
  }
  for (size_t i = 0; i < sets.size(); ++i)
    for (size_t j = i + 1; j < sets.size(); ++j) {
      const Curves &a = curves[i], &b = curves[j];
      for (int k = 0; k < a.nl; ++k) {
        for (int m = 0; m < b.nl; ++m)
          if (Intersect(a.lines[k], b.lines[m], inside_all)) return true;
        for (int m = 0; m < b.nc; ++m)
          if (Intersect(a.lines[k], b.circles[m], inside_all)) return true;
      }
      for (int k = 0; k < a.nc; ++k) {
        for (int m = 0; m < b.nl; ++m)
          if (Intersect(b.lines[m], a.circles[k], inside_all)) return true;
        for (int m = 0; m < b.nc; ++m)
          if (Intersect(a.circles[k], b.circles[m], inside_all)) return true;
      }
    }
  return false;
}

}  // namespace fmp::uncertainty
