#include "io/task.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "geometry/exact.h"
#include "io/artefact.h"
#include "io/task_ranges.h"

namespace fmp::io {

using geometry::Pose;
using geometry::Ring;
using geometry::Vec2;

namespace {

[[noreturn]] void Reject(const std::string& path, const std::string& message) {
  throw Error(ExitCode::kDataError, path, message);
}

std::string PointText(Vec2 p) { return "(" + Num(p.x) + ", " + Num(p.y) + ")"; }

// Whether every vertex lies on the line through the first two (distinct: repeats are rejected
// before this is asked).
bool AllCollinear(const Ring& ring) {
  for (size_t k = 2; k < ring.size(); ++k)
    if (geometry::OrientationSign(ring[0], ring[1], ring[k]) != 0) return false;
  return true;
}

PolygonModel ValidatePolygon(const fmp::v1::Polygon& poly, const std::string& field, const std::string& kind,
                             const std::string& default_name, const std::string& path, bool warn) {
  PolygonModel m;
  m.short_name = poly.name().empty() ? default_name : poly.name();
  m.name = kind + " '" + m.short_name + "' (" + field + ")";
  for (const auto& v : poly.vertices()) m.ring.push_back({v.x(), v.y()});
  const int n = static_cast<int>(m.ring.size());
  if (n < 3) Reject(path, m.name + " has " + std::to_string(n) + " vertices; a polygon needs at least 3");
  for (int i = 0; i < n; ++i) {
    int j = (i + 1) % n;
    if (m.ring[i] == m.ring[j])
      Reject(path, m.name + ": vertices " + std::to_string(i) + " and " + std::to_string(j) + " are the same point " +
                       PointText(m.ring[i]) + "; remove the repeat");
  }
  int sign = geometry::AreaSign(m.ring);
  if (sign == 0 && AllCollinear(m.ring)) Reject(path, m.name + " has zero area (all its vertices are collinear)");
  // A zero signed area with non-collinear vertices (a symmetric bow-tie) is a self-intersection.
  if (auto bad = geometry::FindSelfIntersection(m.ring)) {
    auto [i, j] = *bad;
    Reject(path, m.name + " is not simple: edge " + std::to_string(i) + " " + PointText(m.ring[i]) + "-" +
                     PointText(m.ring[(i + 1) % n]) + " and edge " + std::to_string(j) + " " + PointText(m.ring[j]) +
                     "-" + PointText(m.ring[(j + 1) % n]) + " intersect");
  }
  if (sign == 0) Reject(path, m.name + " has zero area");  // not reached for a simple ring
  if (sign < 0) {
    std::reverse(m.ring.begin(), m.ring.end());
    m.reoriented = true;
    if (warn)
      Warn(ToolName(), path,
           m.name + " is clockwise (area " + Num(geometry::SignedAreaApprox(m.ring) * -1) +
               " mm^2); using it reoriented counter-clockwise");
  }
  return m;
}

void CheckNonNegative(double v, const std::string& field, const std::string& path) {
  if (v < 0) Reject(path, "field '" + field + "' is " + Num(v) + "; it must be >= 0");
}

void CheckInterval(const fmp::v1::Workspace& ws, bool has, const fmp::v1::Interval& iv, const std::string& field,
                   const std::string& path) {
  if (!has) Reject(path, "missing field '" + field + "' (the reference point's range, mm)");
  if (!(iv.min() < iv.max()))
    Reject(path, "field '" + field + "' is [" + Num(iv.min()) + ", " + Num(iv.max()) + "]; it must have min < max");
}

// A limit for messages, to 3 significant digits.
std::string Limit(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void CheckCoordinate(double v, const std::string& field, const std::string& path) {
  if (!(std::fabs(v) <= kMaxCoordinateMm))
    Reject(path, "field '" + field + "' is " + Num(v) + " mm; coordinates must lie in [" + Num(-kMaxCoordinateMm) +
                     ", " + Num(kMaxCoordinateMm) + "] mm (the range in which the C-space tolerances hold)");
}

// Every coordinate of the task within kMaxCoordinateMm; returns the largest |coordinate|.
double CheckCoordinates(const fmp::v1::Task& proto, const std::string& path) {
  double scale = 0;
  auto polygon = [&](const fmp::v1::Polygon& poly, const std::string& field) {
    for (int k = 0; k < poly.vertices_size(); ++k) {
      std::string v = field + ".vertices[" + std::to_string(k) + "]";
      CheckCoordinate(poly.vertices(k).x(), v + ".x", path);
      CheckCoordinate(poly.vertices(k).y(), v + ".y", path);
      scale = std::fmax(scale, std::fmax(std::fabs(poly.vertices(k).x()), std::fabs(poly.vertices(k).y())));
    }
  };
  for (int i = 0; i < proto.static_objects_size(); ++i)
    polygon(proto.static_objects(i), "static_objects[" + std::to_string(i) + "]");
  polygon(proto.manipulated_object(), "manipulated_object");
  const auto& ws = proto.workspace();
  for (const auto& [iv, name] : {std::pair{&ws.x(), "workspace.x"}, std::pair{&ws.y(), "workspace.y"}}) {
    CheckCoordinate(iv->min(), std::string(name) + ".min", path);
    CheckCoordinate(iv->max(), std::string(name) + ".max", path);
    scale = std::fmax(scale, std::fmax(std::fabs(iv->min()), std::fabs(iv->max())));
  }
  return scale;
}

void CheckWidth(double lo, double hi, double scale, const std::string& field, const std::string& path) {
  const double min_width = kMinWorkspaceWidthRelative * (1 + scale);
  if (hi - lo < min_width)
    Reject(path, "field '" + field + "' is [" + Num(lo) + ", " + Num(hi) + "], " + Num(hi - lo) +
                     " mm wide; at this task's scale (" + Num(scale) + " mm) a range narrower than " +
                     Limit(min_width) + " mm is below what the C-space tolerances represent");
}

std::string ConfigText(const Pose& p) {
  return "(x " + Num(p.x) + " mm, y " + Num(p.y) + " mm, phi " + Num(p.phi_rad * 180 / M_PI) + " deg)";
}

// The static object nearest to the placed manipulated object, for messages.
std::string ClosestObject(const TaskModel& t, const Pose& p) {
  Ring placed = geometry::Place(p, t.manipulated.ring);
  size_t best = 0;
  double d = INFINITY;
  for (size_t k = 0; k < t.statics.size(); ++k) {
    double dk = geometry::BoundaryDistance(placed, t.statics[k].ring);
    if (dk < d) {
      d = dk;
      best = k;
    }
  }
  return t.statics[best].name;
}

}  // namespace

// The first NaN or infinite number anywhere in the message: "field 'a.b[2].c' is nan", or "".
std::string NonFiniteField(const google::protobuf::Message& msg, const std::string& prefix) {
  const auto* refl = msg.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  refl->ListFields(msg, &fields);
  for (const auto* f : fields) {
    std::string name = prefix.empty() ? f->name() : prefix + "." + f->name();
    using FD = google::protobuf::FieldDescriptor;
    const int n = f->is_repeated() ? refl->FieldSize(msg, f) : 1;
    auto indexed = [&](int i) { return f->is_repeated() ? name + "[" + std::to_string(i) + "]" : name; };
    if (f->cpp_type() == FD::CPPTYPE_DOUBLE || f->cpp_type() == FD::CPPTYPE_FLOAT) {
      for (int i = 0; i < n; ++i) {
        double v = f->cpp_type() == FD::CPPTYPE_FLOAT
                       ? double(f->is_repeated() ? refl->GetRepeatedFloat(msg, f, i) : refl->GetFloat(msg, f))
                       : (f->is_repeated() ? refl->GetRepeatedDouble(msg, f, i) : refl->GetDouble(msg, f));
        if (!std::isfinite(v)) return "field '" + indexed(i) + "' is " + Num(v);
      }
    } else if (f->cpp_type() == FD::CPPTYPE_MESSAGE) {
      for (int i = 0; i < n; ++i) {
        std::string bad = NonFiniteField(
            f->is_repeated() ? refl->GetRepeatedMessage(msg, f, i) : refl->GetMessage(msg, f), indexed(i));
        if (!bad.empty()) return bad;
      }
    }
  }
  return "";
}

void RequireFinite(const google::protobuf::Message& msg, const std::string& stage, const std::string& file) {
  if (AllFinite(msg)) return;  // the fast test; the walk that names the field only when there is one
  std::string bad = NonFiniteField(msg, "");
  if (!bad.empty())
    throw Error(ExitCode::kInternal, file,
                stage + " produced a non-finite number: " + bad + " (" + msg.GetDescriptor()->name() +
                    "); nothing was written");
}

double PhiRad(const fmp::v1::Configuration& c) {
  if (c.orientation_case() == fmp::v1::Configuration::kPhiDeg) return c.phi_deg() * M_PI / 180;
  return c.phi_rad();
}

PlacementCheck CheckPlacement(const TaskModel& task, const Pose& world_from_object, bool contact_goal) {
  PlacementCheck out = CheckPlacementExact(task, world_from_object);
  if (!contact_goal) return out;
  if (out.state == PlacementCheck::State::kPenetrating) {
    // A contact goal at an orientation whose cosine and sine are not exact (anything but a
    // multiple of 90 degrees) cannot touch exactly once its vertices are rounded: accept an overlap
    // up to kContactGoalOverlapMm2, or a gap up to kContactGoalGapMm, as the contact it describes.
    Ring placed = geometry::Place(world_from_object, task.manipulated.ring);
    double area = 0;
    for (const auto& s : task.statics) area += geometry::IntersectionArea(placed, s.ring);
    if (area <= kContactGoalOverlapMm2) {
      out.state = PlacementCheck::State::kTouching;
      out.clearance_mm = 0;
    }
  } else if (out.state == PlacementCheck::State::kFree && out.clearance_mm <= kContactGoalGapMm) {
    out.state = PlacementCheck::State::kTouching;
    for (size_t k = 0; k < task.statics.size() && out.object < 0; ++k)
      if (geometry::BoundaryDistance(geometry::Place(world_from_object, task.manipulated.ring), task.statics[k].ring) <=
          kContactGoalGapMm)
        out.object = static_cast<int>(k);
    out.clearance_mm = 0;
  }
  return out;
}

PlacementCheck CheckPlacementExact(const TaskModel& task, const Pose& world_from_object) {
  PlacementCheck out;
  Ring placed = geometry::Place(world_from_object, task.manipulated.ring);
  out.clearance_mm = INFINITY;
  for (size_t k = 0; k < task.statics.size(); ++k) {
    geometry::Overlap o = geometry::Classify(placed, task.statics[k].ring);
    if (o == geometry::Overlap::kPenetrating) {
      out.state = PlacementCheck::State::kPenetrating;
      out.object = static_cast<int>(k);
      out.clearance_mm = 0;
      return out;
    }
    if (o == geometry::Overlap::kTouching && out.state == PlacementCheck::State::kFree) {
      out.state = PlacementCheck::State::kTouching;
      out.object = static_cast<int>(k);
    }
    if (out.state == PlacementCheck::State::kFree)
      out.clearance_mm = std::fmin(out.clearance_mm, geometry::BoundaryDistance(placed, task.statics[k].ring));
  }
  if (out.state != PlacementCheck::State::kFree) out.clearance_mm = 0;
  return out;
}

namespace {

// The steps of ValidateTask, in the order it takes them (a task with several faults is refused
// for the first). Each reads one part of the task into t, or refuses it.

void RequireParts(const fmp::v1::Task& proto, const std::string& path) {
  if (std::string bad = NonFiniteField(proto, ""); !bad.empty()) Reject(path, bad + "; numbers must be finite");
  if (proto.static_objects_size() == 0)
    Reject(path, "missing field 'static_objects' (a task needs at least one static object)");
  if (!proto.has_manipulated_object()) Reject(path, "missing field 'manipulated_object'");
  if (!proto.has_workspace()) Reject(path, "missing field 'workspace'");
  if (!proto.has_initial()) Reject(path, "missing field 'initial' (the initial configuration)");
  if (!proto.has_goal()) Reject(path, "missing field 'goal' (the goal configuration)");
}

void ReadPolygons(const fmp::v1::Task& proto, const std::string& path, bool warn, TaskModel* t) {
  t->scale_mm = CheckCoordinates(proto, path);
  for (int i = 0; i < proto.static_objects_size(); ++i)
    t->statics.push_back(ValidatePolygon(proto.static_objects(i), "static_objects[" + std::to_string(i) + "]",
                                         "static object", "static[" + std::to_string(i) + "]", path, warn));
  t->manipulated = ValidatePolygon(proto.manipulated_object(), "manipulated_object", "manipulated object",
                                   "manipulated", path, warn);
}

// The workspace frame (task.proto Workspace.frame_deg): the static objects turned into it, the
// scale taken there. Returns the frame's angle, rad (0: the world's axes).
double ApplyFrame(const fmp::v1::Workspace& ws, const std::string& path, TaskModel* t) {
  const double frame = std::remainder(ws.frame_deg(), 360.0) * M_PI / 180;
  if (frame == 0) return 0;
  double scale = 0;
  for (auto& poly : t->statics)
    for (Vec2& p : poly.ring) {
      p = geometry::Rotate(-frame, p);
      scale = std::fmax(scale, std::fmax(std::fabs(p.x), std::fabs(p.y)));
    }
  for (Vec2 p : t->manipulated.ring) scale = std::fmax(scale, std::fmax(std::fabs(p.x), std::fabs(p.y)));
  for (double b : {ws.x().min(), ws.x().max(), ws.y().min(), ws.y().max()}) scale = std::fmax(scale, std::fabs(b));
  if (scale > kMaxCoordinateMm)
    Reject(path, "field 'workspace.frame_deg' is " + Num(ws.frame_deg()) +
                     " deg: in that frame a static vertex has a coordinate of " + Num(scale) +
                     " mm; coordinates must lie in [" + Num(-kMaxCoordinateMm) + ", " + Num(kMaxCoordinateMm) + "] mm");
  t->scale_mm = scale;
  return frame;
}

void ReadWorkspaceBox(const fmp::v1::Workspace& ws, const std::string& path, TaskModel* t) {
  CheckInterval(ws, ws.has_x(), ws.x(), "workspace.x", path);
  CheckInterval(ws, ws.has_y(), ws.y(), "workspace.y", path);
  t->x_min = ws.x().min(), t->x_max = ws.x().max();
  t->y_min = ws.y().min(), t->y_max = ws.y().max();
  CheckWidth(t->x_min, t->x_max, t->scale_mm, "workspace.x", path);
  CheckWidth(t->y_min, t->y_max, t->scale_mm, "workspace.y", path);
}

void ReadPhiBounds(const fmp::v1::PhiRange& phi, const std::string& path, TaskModel* t) {
  const bool has_rad = phi.has_min_rad() || phi.has_max_rad();
  const bool has_deg = phi.has_min_deg() || phi.has_max_deg();
  if (has_rad && has_deg) Reject(path, "field 'workspace.phi' mixes *_rad and *_deg bounds; use one unit");
  if (!has_rad && !has_deg)
    Reject(path, "missing field 'workspace.phi' bounds (min_deg and max_deg, min_rad and max_rad, or full_circle)");
  const bool both = has_rad ? (phi.has_min_rad() && phi.has_max_rad()) : (phi.has_min_deg() && phi.has_max_deg());
  if (!both) Reject(path, "field 'workspace.phi' needs both a min and a max bound");
  t->phi_min = has_rad ? phi.min_rad() : phi.min_deg() * M_PI / 180;
  t->phi_max = has_rad ? phi.max_rad() : phi.max_deg() * M_PI / 180;
  const std::string unit = has_rad ? " rad" : " deg";
  const double lo = has_rad ? phi.min_rad() : phi.min_deg(), hi = has_rad ? phi.max_rad() : phi.max_deg();
  if (!(t->phi_min < t->phi_max))
    Reject(path, "field 'workspace.phi' is [" + Num(lo) + ", " + Num(hi) + "]" + unit + "; it must have min < max");
  if (t->phi_max - t->phi_min < kMinPhiRangeRad)
    Reject(path, "field 'workspace.phi' is [" + Num(lo) + ", " + Num(hi) + "]" + unit + ", " +
                     Num(t->phi_max - t->phi_min) + " rad wide; a phi range narrower than " + Num(kMinPhiRangeRad) +
                     " rad is below the precision of the critical orientations");
  if (t->phi_max - t->phi_min >= 2 * M_PI)
    Reject(path, "field 'workspace.phi' spans " + Num(hi - lo) + unit + ", a full turn or more; use full_circle: true");
  if (std::fmax(std::fabs(t->phi_min), std::fabs(t->phi_max)) > kMaxPhiBoundRad)
    Reject(path, "field 'workspace.phi' is [" + Num(lo) + ", " + Num(hi) + "]" + unit + "; its bounds must lie in [" +
                     Num(has_rad ? -kMaxPhiBoundRad : -360) + ", " + Num(has_rad ? kMaxPhiBoundRad : 360) + "]" + unit +
                     " (a full turn either way)");
}

void ReadPhiRange(const fmp::v1::Workspace& ws, const std::string& path, TaskModel* t) {
  if (!ws.has_phi()) Reject(path, "missing field 'workspace.phi' (a range, or full_circle: true)");
  const auto& phi = ws.phi();
  if (!phi.full_circle()) return ReadPhiBounds(phi, path, t);
  if (phi.has_min_rad() || phi.has_max_rad() || phi.has_min_deg() || phi.has_max_deg())
    Reject(path, "field 'workspace.phi' sets full_circle and bounds; give one or the other");
  t->full_circle = true;
  t->phi_min = -M_PI;
  t->phi_max = M_PI;
}

void ReadRho(const fmp::v1::Task& proto, const std::string& path, TaskModel* t) {
  if (!proto.has_rho_mm_per_rad()) {
    for (Vec2 v : t->manipulated.ring) t->rho_mm_per_rad = std::fmax(t->rho_mm_per_rad, geometry::Norm(v));
    return;
  }
  if (!(proto.rho_mm_per_rad() > 0))
    Reject(path, "field 'rho_mm_per_rad' is " + Num(proto.rho_mm_per_rad()) + "; it must be > 0");
  if (proto.rho_mm_per_rad() > kMaxRhoMmPerRad)
    Reject(path, "field 'rho_mm_per_rad' is " + Num(proto.rho_mm_per_rad()) + " mm/rad; it must be at most " +
                     Num(kMaxRhoMmPerRad) + " mm/rad");
  t->rho_mm_per_rad = proto.rho_mm_per_rad();
}

void ReadPlacement(const fmp::v1::Placement& pl, const std::string& path, TaskModel* t) {
  CheckNonNegative(pl.theta_s_rad(), "uncertainty.placement.theta_s_rad", path);
  CheckNonNegative(pl.theta_s_deg(), "uncertainty.placement.theta_s_deg", path);
  CheckNonNegative(pl.theta_m_rad(), "uncertainty.placement.theta_m_rad", path);
  CheckNonNegative(pl.theta_m_deg(), "uncertainty.placement.theta_m_deg", path);
  CheckNonNegative(pl.sigma_s_mm(), "uncertainty.placement.sigma_s_mm", path);
  CheckNonNegative(pl.sigma_m_mm(), "uncertainty.placement.sigma_m_mm", path);
  t->deviation = DeviationModel::kPlacement;
  t->theta_s_rad =
      pl.static_rotation_case() == fmp::v1::Placement::kThetaSDeg ? pl.theta_s_deg() * M_PI / 180 : pl.theta_s_rad();
  t->theta_m_rad = pl.manipulated_rotation_case() == fmp::v1::Placement::kThetaMDeg ? pl.theta_m_deg() * M_PI / 180
                                                                                    : pl.theta_m_rad();
  t->sigma_s_mm = pl.sigma_s_mm();
  t->sigma_m_mm = pl.sigma_m_mm();
}

void ReadFriction(const fmp::v1::Friction& f, const std::string& path, TaskModel* t) {
  if (f.has_mu() && (f.has_mu_min() || f.has_mu_max()))
    Reject(path, "field 'uncertainty.friction' sets mu and a range; give one or the other");
  if (f.has_mu_min() != f.has_mu_max()) Reject(path, "field 'uncertainty.friction' needs both mu_min and mu_max");
  t->friction.mu_min = f.has_mu() ? f.mu() : f.mu_min();
  t->friction.mu_max = f.has_mu() ? f.mu() : f.mu_max();
  CheckNonNegative(t->friction.mu_min, f.has_mu() ? "uncertainty.friction.mu" : "uncertainty.friction.mu_min", path);
  CheckNonNegative(t->friction.mu_max, "uncertainty.friction.mu_max", path);
  if (t->friction.mu_min > t->friction.mu_max)
    Reject(path, "field 'uncertainty.friction' has mu_min " + Num(t->friction.mu_min) + " > mu_max " +
                     Num(t->friction.mu_max));
}

void ReadUncertainty(const fmp::v1::Uncertainty& u, const std::string& path, TaskModel* t) {
  CheckNonNegative(u.eps_pr_mm(), "uncertainty.eps_pr_mm", path);
  CheckNonNegative(u.eps_phir_rad(), "uncertainty.eps_phir_rad", path);
  CheckNonNegative(u.eps_phir_deg(), "uncertainty.eps_phir_deg", path);
  CheckNonNegative(u.eps_s_mm(), "uncertainty.eps_s_mm", path);
  CheckNonNegative(u.eps_m_mm(), "uncertainty.eps_m_mm", path);
  CheckNonNegative(u.eps_f_n(), "uncertainty.eps_f_n", path);
  CheckNonNegative(u.eps_tau_nmm(), "uncertainty.eps_tau_nmm", path);
  t->eps_pr_mm = u.eps_pr_mm();
  t->eps_phir_rad = u.robot_orientation_case() == fmp::v1::Uncertainty::kEpsPhirDeg ? u.eps_phir_deg() * M_PI / 180
                                                                                    : u.eps_phir_rad();
  t->eps_s_mm = u.eps_s_mm();
  t->eps_m_mm = u.eps_m_mm();
  t->eps_f_n = u.eps_f_n();
  t->eps_tau_nmm = u.eps_tau_nmm();
  if (u.has_placement()) ReadPlacement(u.placement(), path, t);
  ReadFriction(u.friction(), path, t);
}

void ReadControl(const fmp::v1::Control& c, const std::string& path) {
  if (c.damping_size() != 0 && c.damping_size() != 3)
    Reject(path,
           "field 'control.damping' has " + std::to_string(c.damping_size()) + " values; it needs 3 (b_x, b_y, b_phi)");
  for (int i = 0; i < c.damping_size(); ++i)
    if (!(c.damping(i) > 0))
      Reject(path,
             "field 'control.damping[" + std::to_string(i) + "]' is " + Num(c.damping(i)) + "; damping must be > 0");
  CheckNonNegative(c.desired_force_n(), "control.desired_force_n", path);
  CheckNonNegative(c.nominal_speed_mm_s(), "control.nominal_speed_mm_s", path);
  CheckNonNegative(c.control_period_s(), "control.control_period_s", path);
  CheckNonNegative(c.environment_stiffness_n_mm(), "control.environment_stiffness_n_mm", path);
  CheckNonNegative(c.max_force_n(), "control.max_force_n", path);
  CheckNonNegative(c.goal_tolerance_mm(), "control.goal_tolerance_mm", path);
  CheckNonNegative(c.goal_tolerance_rad(), "control.goal_tolerance_rad", path);
  CheckNonNegative(c.goal_tolerance_deg(), "control.goal_tolerance_deg", path);
}

// The initial and goal configurations, turned into the workspace frame (frame rad, as the static
// objects), and the phi range with them.
void ReadConfigurations(const fmp::v1::Task& proto, double frame, TaskModel* t) {
  t->initial = {proto.initial().x(), proto.initial().y(), PhiRad(proto.initial())};
  t->goal = {proto.goal().x(), proto.goal().y(), PhiRad(proto.goal())};
  t->goal_in_contact = proto.goal_in_contact();
  if (frame == 0) return;
  // Angles given in degrees are turned in degrees (a range end at -60 in a frame of 30 is -90
  // exactly, the same double as -90 written plainly: a range end on a parallel orientation stays on it).
  const double frame_deg = std::remainder(proto.workspace().frame_deg(), 360.0);
  const auto& ph = proto.workspace().phi();
  if (!t->full_circle) {
    const bool deg = ph.has_min_deg() || ph.has_max_deg();
    t->phi_min = deg ? (ph.min_deg() - frame_deg) * M_PI / 180 : t->phi_min - frame;
    t->phi_max = deg ? (ph.max_deg() - frame_deg) * M_PI / 180 : t->phi_max - frame;
  }
  auto turned = [&](const Pose& p, const fmp::v1::Configuration& q) {
    const Vec2 v = geometry::Rotate(-frame, {p.x, p.y});
    return Pose{v.x, v.y,
                q.orientation_case() == fmp::v1::Configuration::kPhiDeg ? (q.phi_deg() - frame_deg) * M_PI / 180
                                                                        : q.phi_rad() - frame};
  };
  t->initial = turned(t->initial, proto.initial());
  t->goal = turned(t->goal, proto.goal());
}

void CheckInWorkspace(const TaskModel& t, const Pose& p, const std::string& label, const std::string& path) {
  if (p.x < t.x_min || p.x > t.x_max)
    Reject(path, label + " " + ConfigText(p) + " is outside the workspace: x " + Num(p.x) + " is not in [" +
                     Num(t.x_min) + ", " + Num(t.x_max) + "]");
  if (p.y < t.y_min || p.y > t.y_max)
    Reject(path, label + " " + ConfigText(p) + " is outside the workspace: y " + Num(p.y) + " is not in [" +
                     Num(t.y_min) + ", " + Num(t.y_max) + "]");
  if (!t.full_circle && (p.phi_rad < t.phi_min || p.phi_rad > t.phi_max))
    Reject(path, label + " " + ConfigText(p) + " is outside the workspace: phi " + Num(p.phi_rad * 180 / M_PI) +
                     " deg is not in [" + Num(t.phi_min * 180 / M_PI) + ", " + Num(t.phi_max * 180 / M_PI) + "] deg");
}

// The initial (which 0) or goal (1) configuration: in the workspace, and free (the goal touching
// without penetrating when goal_in_contact), at least the minimum clearance from the static objects.
void CheckConfiguration(TaskModel* t, int which, const std::string& path) {
  Pose& p = which == 0 ? t->initial : t->goal;
  const std::string label = which == 0 ? "initial configuration" : "goal configuration";
  if (t->full_circle) p.phi_rad = std::remainder(p.phi_rad, 2 * M_PI);
  CheckInWorkspace(*t, p, label, path);
  const bool contact_allowed = which == 1 && t->goal_in_contact;
  const PlacementCheck check = CheckPlacement(*t, p, contact_allowed);
  if (check.state == PlacementCheck::State::kPenetrating)
    Reject(path, label + " " + ConfigText(p) + " is in collision: the manipulated object penetrates " +
                     t->statics[check.object].name);
  if (check.state == PlacementCheck::State::kTouching && !contact_allowed)
    Reject(path, label + " " + ConfigText(p) + " touches " + t->statics[check.object].name + "; it must be free" +
                     (which == 1 ? " (set goal_in_contact: true for a contact goal)" : ""));
  const double min_clearance = kMinClearanceRelative * (1 + t->scale_mm);
  if (!contact_allowed && check.state == PlacementCheck::State::kFree && check.clearance_mm < min_clearance)
    Reject(path, label + " " + ConfigText(p) + " is " + Num(check.clearance_mm) + " mm from " + ClosestObject(*t, p) +
                     "; at this task's scale (" + Num(t->scale_mm) + " mm) a clearance below " + Limit(min_clearance) +
                     " mm is thinner than the C-space tolerances represent");
  if (contact_allowed && check.state == PlacementCheck::State::kFree)
    Reject(path, label + " " + ConfigText(p) + " touches nothing (clearance " + Num(check.clearance_mm) +
                     " mm) but goal_in_contact is set");
}

}  // namespace

TaskModel ValidateTask(const fmp::v1::Task& proto, const std::string& path, bool warn) {
  TaskModel t;
  t.path = path;
  t.proto = proto;
  RequireParts(proto, path);
  ReadPolygons(proto, path, warn, &t);
  const double frame = ApplyFrame(proto.workspace(), path, &t);
  ReadWorkspaceBox(proto.workspace(), path, &t);
  ReadPhiRange(proto.workspace(), path, &t);
  ReadRho(proto, path, &t);
  ReadUncertainty(proto.uncertainty(), path, &t);
  ReadControl(proto.control(), path);
  t.size_mm = TaskSizeMm(t);
  CheckTaskRanges(t, path);
  ReadConfigurations(proto, frame, &t);
  for (int which = 0; which < 2; ++which) CheckConfiguration(&t, which, path);
  if (warn) WarnOverlappingStatics(t, path);
  return t;
}

TaskModel LoadTask(const std::string& path) {
  fmp::v1::Task proto;
  ReadArtefact(path, fmp::v1::ARTEFACT_KIND_TASK, &proto);
  return ValidateTask(proto, path);
}

TaskModel ScaleUncertainty(TaskModel task, double k) {
  if (k == 1) return task;
  task.eps_pr_mm *= k, task.eps_phir_rad *= k, task.eps_s_mm *= k, task.eps_m_mm *= k;
  task.eps_f_n *= k, task.eps_tau_nmm *= k;
  task.theta_s_rad *= k, task.theta_m_rad *= k, task.sigma_s_mm *= k, task.sigma_m_mm *= k;
  const double mid = 0.5 * (task.friction.mu_min + task.friction.mu_max);
  const double half = 0.5 * (task.friction.mu_max - task.friction.mu_min) * k;
  task.friction.mu_min = std::max(0.0, mid - half);
  task.friction.mu_max = mid + half;
  fmp::v1::Uncertainty* u = task.proto.mutable_uncertainty();
  u->set_eps_pr_mm(task.eps_pr_mm);
  u->set_eps_phir_rad(task.eps_phir_rad);
  u->set_eps_s_mm(task.eps_s_mm);
  u->set_eps_m_mm(task.eps_m_mm);
  u->set_eps_f_n(task.eps_f_n);
  u->set_eps_tau_nmm(task.eps_tau_nmm);
  if (task.deviation == DeviationModel::kPlacement) {
    fmp::v1::Placement* pl = u->mutable_placement();
    pl->set_theta_s_rad(task.theta_s_rad);
    pl->set_theta_m_rad(task.theta_m_rad);
    pl->set_sigma_s_mm(task.sigma_s_mm);
    pl->set_sigma_m_mm(task.sigma_m_mm);
  }
  fmp::v1::Friction* f = u->mutable_friction();
  f->Clear();
  f->set_mu_min(task.friction.mu_min);
  f->set_mu_max(task.friction.mu_max);
  return task;
}

const char* DeviationModelName(DeviationModel model) {
  return model == DeviationModel::kPlacement ? "placement" : "per-vertex";
}

PartDeviation DeviationOf(const TaskModel& task, bool static_object) {
  PartDeviation d;
  d.model = task.deviation;
  d.eps_mm = static_object ? task.eps_s_mm : task.eps_m_mm;
  if (task.deviation == DeviationModel::kPlacement) {
    d.theta_rad = static_object ? task.theta_s_rad : task.theta_m_rad;
    d.sigma_mm = static_object ? task.sigma_s_mm : task.sigma_m_mm;
  }
  return d;
}

double PartDeviation::VertexMm(double lever_mm) const {
  if (model == DeviationModel::kPerVertex) return eps_mm;
  return eps_mm + 2 * std::sin(std::min(theta_rad, M_PI) / 2) * lever_mm + sigma_mm;
}

double PartDeviation::EdgeTurnRad(double length_mm) const {
  auto turn = [&](double eps) {
    if (eps <= 0) return 0.0;
    return 2 * eps < length_mm ? std::asin(2 * eps / length_mm) : M_PI / 2;
  };
  if (model == DeviationModel::kPerVertex) return turn(eps_mm);
  return std::min(M_PI / 2, theta_rad + turn(sigma_mm));
}

double RigidTurnWithinRad(double eps_mm, double radius_mm) {
  return radius_mm > 0 && eps_mm > 0 ? 2 * std::asin(std::min(1.0, eps_mm / (2 * radius_mm))) : 0;
}

double PartDeviation::RigidTurnRad(double radius_mm) const {
  return model == DeviationModel::kPlacement ? theta_rad : RigidTurnWithinRad(eps_mm, radius_mm);
}

double VertexDeviationMm(const TaskModel& task, bool static_object, double lever_mm) {
  return DeviationOf(task, static_object).VertexMm(lever_mm);
}

double EdgeTurnRad(const TaskModel& task, bool static_object, double length_mm) {
  return DeviationOf(task, static_object).EdgeTurnRad(length_mm);
}

namespace {

// Whether b lies on the segment a-c up to kCollinearRelative of the ring's coordinates: a vertex
// that is collinear in the task but whose rounded coordinates are not (a task scaled by 0.01,
// which is not dyadic) takes no part in contacts either.
bool OnSegment(Vec2 a, Vec2 b, Vec2 c, double scale) {
  if (geometry::OrientationSign(a, b, c) == 0) return true;
  const Vec2 d = c - a, e = b - a;
  const double len2 = d.x * d.x + d.y * d.y;
  const double t = e.x * d.x + e.y * d.y;
  if (!(len2 > 0) || t <= 0 || t >= len2) return false;
  return std::fabs(d.x * e.y - d.y * e.x) <= kCollinearRelative * scale * std::sqrt(len2);
}

}  // namespace

std::vector<int> CornerVertices(const geometry::Ring& ring) {
  double scale = 0;
  for (const Vec2& p : ring) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
  std::vector<int> idx(ring.size());
  for (size_t i = 0; i < ring.size(); ++i) idx[i] = static_cast<int>(i);
  bool changed = true;
  while (changed && idx.size() > 3) {
    changed = false;
    for (size_t k = 0; k < idx.size(); ++k) {
      size_t n = idx.size();
      Vec2 a = ring[idx[(k + n - 1) % n]], b = ring[idx[k]], c = ring[idx[(k + 1) % n]];
      if (OnSegment(a, b, c, scale)) {
        idx.erase(idx.begin() + static_cast<long>(k));
        changed = true;
        break;
      }
    }
  }
  return idx;
}

geometry::Vec2 VertexCentroid(const geometry::Ring& ring) {
  geometry::Vec2 c;
  for (geometry::Vec2 v : ring) c = c + v;
  return ring.empty() ? c : (1.0 / ring.size()) * c;
}

double VertexRadius(const geometry::Ring& ring) {
  const geometry::Vec2 c = VertexCentroid(ring);
  double r = 0;
  for (geometry::Vec2 v : ring) r = std::max(r, geometry::Norm(v - c));
  return r;
}

double RecordedScale(double recorded) { return recorded > 0 ? recorded : 1; }

GoalTolerance GoalToleranceOf(const fmp::v1::Task& task, double eps_pr_mm, double eps_phir_rad) {
  const auto& c = task.control();
  GoalTolerance t;
  t.mm = std::max(kMinGoalToleranceMm, c.goal_tolerance_mm() > 0 ? c.goal_tolerance_mm() : eps_pr_mm);
  const double rad = c.goal_tolerance_rad() > 0   ? c.goal_tolerance_rad()
                     : c.goal_tolerance_deg() > 0 ? c.goal_tolerance_deg() * M_PI / 180
                                                  : eps_phir_rad;
  t.rad = std::max(kMinGoalToleranceRad, rad);
  return t;
}

}  // namespace fmp::io
