#include "planning/plan_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "common/error.h"
#include "cspace/model.h"
#include "graph/arcs.h"
#include "io/task.h"
#include "io/validate.h"
#include "planning/references.h"
#include "planning/tolerances.h"
#include "uncertainty/friction_cone.h"

namespace fmp::planning {

graph::CellArc CellArcOf(const fmp::v1::PlanArc& pa) {
  graph::CellArc arc;
  arc.cell_kind = pa.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE  ? graph::CellKind::kCEdge
                  : pa.space() == fmp::v1::PlanArc::SPACE_FREE ? graph::CellKind::kPrism
                                                               : graph::CellKind::kItem;
  for (const auto& e : pa.cedges()) arc.cedges.push_back(cspace::FromProto(e));
  arc.from = pa.from_at();
  arc.to = pa.to_at();
  return arc;
}

std::vector<int> ArcContacts(const fmp::v1::PlanArc& pa) {
  if (pa.space() != fmp::v1::PlanArc::SPACE_CONTACT || pa.cedges_size() == 0) return {};
  if (pa.kind() == fmp::v1::Arc::KIND_FLAT) return {pa.flat_contacts().begin(), pa.flat_contacts().end()};
  if (pa.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return {pa.cedges(0).contact_a(), pa.cedges(0).contact_b()};
  if (pa.cedges_size() >= 2)
    for (int a : {pa.cedges(0).contact_a(), pa.cedges(0).contact_b()})
      if (a == pa.cedges(1).contact_a() || a == pa.cedges(1).contact_b()) return {a};
  return {};
}

namespace {

// How far a contact's face of reference points reaches from its static feature (type B: |a0| of the
// edge [b0, b1]; type A: |a0| or |a1| of the vertex b0), with twice kOnContactMm for the rounding.
double Reach(const cspace::ContactDef& def) {
  return std::sqrt(std::max(geometry::Dot(def.a0, def.a0),
                            def.type == fmp::v1::Contact::TYPE_A ? geometry::Dot(def.a1, def.a1) : 0.0)) +
         2 * kOnContactMm;
}

// Whether contact k's face at c.phi holds c (to kOnContactMm); first, without the turn, whether its
// static feature lies within its reach of c.
bool Holds(const cspace::ContactDef& def, const graph::Config& c) {
  const cspace::Vec2 q{c.x, c.y};
  const double reach = Reach(def);
  const double d2 = def.type == fmp::v1::Contact::TYPE_A ? geometry::Dot(q - def.b0, q - def.b0)
                                                         : geometry::PointSegmentDistanceSquared(q, def.b0, def.b1);
  if (d2 > reach * reach) return false;
  cspace::Vec2 p0, p1;
  def.Segment(c.phi, &p0, &p1);
  const double dx = p1.x - p0.x, dy = p1.y - p0.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((c.x - p0.x) * dx + (c.y - p0.y) * dy) / len2 : 0;
  t = std::min(1.0, std::max(0.0, t));
  return std::hypot(c.x - p0.x - t * dx, c.y - p0.y - t * dy) <= kOnContactMm;
}

// Cells per side of a ContactLocator's grid at most (the workspace box's longer side over this many
// cells at the finest).
constexpr int kLocatorMaxCells = 512;

}  // namespace

bool OnFaceOf(const cspace::Model& model, int k, const std::vector<int>& others, const graph::Config& c, double rho) {
  const cspace::Vec2 n = uncertainty::FrameOf(model.contacts()[k], {c.x, c.y}, c.phi, rho).normal;
  return std::any_of(others.begin(), others.end(), [&](int o) {
    const cspace::Vec2 m = uncertainty::FrameOf(model.contacts()[o], {c.x, c.y}, c.phi, rho).normal;
    return n.x * m.x + n.y * m.y >= kSameFaceNormalDot;
  });
}

std::vector<int> ContactsAt(const cspace::Model& model, const graph::Config& c) {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(model.contacts().size()); ++k) {
    const cspace::ContactDef& def = model.contacts()[k];
    if (def.proto.type() != fmp::v1::Contact::TYPE_BOUND && Holds(def, c)) out.push_back(k);
  }
  return out;
}

ContactLocator::ContactLocator(const cspace::Model& model) : model_(model) {
  const geometry::Box& box = model.box();
  double reach = 0;
  for (const auto& def : model.contacts())
    if (def.proto.type() != fmp::v1::Contact::TYPE_BOUND) reach = std::max(reach, Reach(def));
  const double side = std::max(box.xmax - box.xmin, box.ymax - box.ymin);
  cell_ = std::max({reach, side / kLocatorMaxCells, kOnContactMm});
  x0_ = box.xmin, y0_ = box.ymin;
  nx_ = std::max(1, int(std::ceil((box.xmax - box.xmin) / cell_)));
  ny_ = std::max(1, int(std::ceil((box.ymax - box.ymin) / cell_)));
  cells_.assign(size_t(nx_) * ny_, {});
  auto clamp_x = [&](double x) { return std::clamp(int(std::floor((x - x0_) / cell_)), 0, nx_ - 1); };
  auto clamp_y = [&](double y) { return std::clamp(int(std::floor((y - y0_) / cell_)), 0, ny_ - 1); };
  for (int k = 0; k < static_cast<int>(model.contacts().size()); ++k) {
    const cspace::ContactDef& def = model.contacts()[k];
    if (def.proto.type() == fmp::v1::Contact::TYPE_BOUND) continue;
    const double r = Reach(def);
    const cspace::Vec2 b1 = def.type == fmp::v1::Contact::TYPE_A ? def.b0 : def.b1;
    const double xmin = std::min(def.b0.x, b1.x) - r, xmax = std::max(def.b0.x, b1.x) + r;
    const double ymin = std::min(def.b0.y, b1.y) - r, ymax = std::max(def.b0.y, b1.y) + r;
    if (xmax < box.xmin || xmin > box.xmax || ymax < box.ymin || ymin > box.ymax) continue;  // At falls back
    for (int i = clamp_x(xmin); i <= clamp_x(xmax); ++i)
      for (int j = clamp_y(ymin); j <= clamp_y(ymax); ++j) cells_[size_t(j) * nx_ + i].push_back(k);
  }
}

std::vector<int> ContactLocator::At(const graph::Config& c) const {
  const geometry::Box& box = model_.box();
  if (!(c.x >= box.xmin && c.x <= box.xmax && c.y >= box.ymin && c.y <= box.ymax)) return ContactsAt(model_, c);
  const int i = std::clamp(int(std::floor((c.x - x0_) / cell_)), 0, nx_ - 1);
  const int j = std::clamp(int(std::floor((c.y - y0_) / cell_)), 0, ny_ - 1);
  std::vector<int> out;
  for (int k : cells_[size_t(j) * nx_ + i])
    if (Holds(model_.contacts()[k], c)) out.push_back(k);
  return out;  // ascending: each cell lists its contacts in id order
}

double PredictPathConfigs(const fmp::v1::Plan& plan, double step_mm, const std::string& path) {
  io::TaskModel task = io::ValidateTask(plan.task(), path, /*warn=*/false);
  cspace::Model model(task);
  CheckPlanReferences(plan, path, model);
  double total = 0;
  for (const auto& pa : plan.arcs()) {
    double length = graph::ArcLength(model, CellArcOf(pa), plan.rho_mm_per_rad());
    if (!std::isfinite(length)) return INFINITY;
    total += 9 + 2 * std::ceil(length / step_mm);
  }
  return total;
}

std::string PlanPathText(const fmp::v1::Plan& plan, double step_mm, const std::string& path, long max_configs) {
  io::TaskModel task = io::ValidateTask(plan.task(), path, /*warn=*/false);
  cspace::Model model(task);
  CheckPlanReferences(plan, path, model);
  const double rho = plan.rho_mm_per_rad();
  std::string out;
  long printed = 0;
  for (int a = 0; a < plan.arcs_size(); ++a) {
    const auto& pa = plan.arcs(a);
    graph::CellArc arc = CellArcOf(pa);
    const char* kind = pa.space() == fmp::v1::PlanArc::SPACE_FREE ? "free" : "contact";
    auto emit = [&](const graph::Config& c) {
      if (max_configs > 0 && ++printed > max_configs) {
        char step[32];
        std::snprintf(step, sizeof step, "%g", step_mm);
        throw Error(ExitCode::kDataError, path,
                    std::string("the path at --step ") + step + " mm prints more than --max-configs " +
                        std::to_string(max_configs) + " configurations (arc " + std::to_string(a) +
                        " is longer than its estimate); raise --max-configs or the step");
      }
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s %d %.17g %.17g %.17g\n", kind, a, c.x, c.y, c.phi);
      out += buf;
    };
    // Subdivide until consecutive configurations are at most step_mm apart in q.
    std::function<void(double, const graph::Config&, double, const graph::Config&, int)> fill =
        [&](double s0, const graph::Config& c0, double s1, const graph::Config& c1, int depth) {
          if (graph::QDistance(c0, c1, rho) <= step_mm || depth > 40) {
            emit(c1);
            return;
          }
          double sm = 0.5 * (s0 + s1);
          graph::Config cm = graph::AtArc(model, arc, sm);
          fill(s0, c0, sm, cm, depth + 1);
          fill(sm, cm, s1, c1, depth + 1);
        };
    graph::Config c0 = graph::AtArc(model, arc, 0);
    emit(c0);
    // At least 8 pieces, so that an arc whose ends are close but whose middle is not is followed.
    const int pieces = 8;
    graph::Config prev = c0;
    for (int k = 1; k <= pieces; ++k) {
      graph::Config c = graph::AtArc(model, arc, double(k) / pieces);
      fill(double(k - 1) / pieces, prev, double(k) / pieces, c, 0);
      prev = c;
    }
  }
  return out;
}

}  // namespace fmp::planning
