#include "io/task_report.h"

#include <cstdio>
#include <sstream>

#include "common/error.h"

namespace fmp::io {
namespace {

std::string F(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string PolygonLine(const PolygonModel& p) {
  geometry::BBox b = geometry::BoundingBox(p.ring);
  std::ostringstream out;
  out << p.name << ": " << p.ring.size() << " vertices, area " << F("%.6g", geometry::SignedAreaApprox(p.ring))
      << " mm^2, bbox x [" << F("%.6g", b.xmin) << ", " << F("%.6g", b.xmax) << "] y [" << F("%.6g", b.ymin) << ", "
      << F("%.6g", b.ymax) << "] mm" << (p.reoriented ? " (reoriented counter-clockwise)" : "");
  return out.str();
}

std::string PlacementLine(const char* label, const TaskModel& t, const geometry::Pose& p) {
  PlacementCheck c = CheckPlacement(t, p, /*contact_goal=*/&p == &t.goal && t.goal_in_contact);
  std::ostringstream out;
  out << label << ": x " << F("%.6g", p.x) << " mm, y " << F("%.6g", p.y) << " mm, phi "
      << F("%.6g", p.phi_rad * 180 / M_PI) << " deg: ";
  if (c.state == PlacementCheck::State::kTouching)
    out << "contact with " << t.statics[c.object].name;
  else
    out << "free, clearance " << F("%.6g", c.clearance_mm) << " mm";
  return out.str();
}

}  // namespace

std::string TaskSummary(const TaskModel& t) {
  std::ostringstream out;
  out << "task: " << (t.proto.name().empty() ? "(unnamed)" : t.proto.name()) << "\n";
  out << "static objects: " << t.statics.size() << "\n";
  for (const auto& s : t.statics) out << "  " << PolygonLine(s) << "\n";
  out << PolygonLine(t.manipulated) << " (object frame)\n";
  out << "workspace: x [" << F("%.6g", t.x_min) << ", " << F("%.6g", t.x_max) << "] mm, y [" << F("%.6g", t.y_min)
      << ", " << F("%.6g", t.y_max) << "] mm, phi ";
  if (t.full_circle)
    out << "full circle\n";
  else
    out << "[" << F("%.6g", t.phi_min * 180 / M_PI) << ", " << F("%.6g", t.phi_max * 180 / M_PI) << "] deg\n";
  if (t.proto.workspace().frame_deg() != 0)
    out << "workspace frame: turned by " << F("%.6g", t.proto.workspace().frame_deg())
        << " deg; the objects, configurations and phi above (and every artefact) are in that frame\n";
  out << "rho: " << F("%.6g", t.rho_mm_per_rad) << " mm/rad"
      << (t.proto.has_rho_mm_per_rad() ? "" : " (default: farthest vertex of the manipulated object)") << "\n";
  out << PlacementLine("initial", t, t.initial) << "\n";
  out << PlacementLine("goal", t, t.goal) << "\n";
  out << "uncertainty: eps_pr " << F("%.6g", t.eps_pr_mm) << " mm, eps_phir " << F("%.6g", t.eps_phir_rad * 180 / M_PI)
      << " deg, eps_s " << F("%.6g", t.eps_s_mm) << " mm, eps_m " << F("%.6g", t.eps_m_mm) << " mm, mu ["
      << F("%.6g", t.friction.mu_min) << ", " << F("%.6g", t.friction.mu_max) << "], eps_f " << F("%.6g", t.eps_f_n)
      << " N\n";
  if (t.deviation == DeviationModel::kPlacement)
    out << "deviations: placement (each static object rigidly within " << F("%.6g", t.eps_s_mm) << " mm and "
        << F("%.6g", t.theta_s_rad * 180 / M_PI) << " deg, M in the gripper within " << F("%.6g", t.eps_m_mm)
        << " mm and " << F("%.6g", t.theta_m_rad * 180 / M_PI) << " deg; shape tolerance " << F("%.6g", t.sigma_s_mm)
        << " mm static, " << F("%.6g", t.sigma_m_mm) << " mm manipulated)\n";
  else
    out << "deviations: per-vertex (every static vertex within " << F("%.6g", t.eps_s_mm)
        << " mm, every vertex of M within " << F("%.6g", t.eps_m_mm) << " mm, independently)\n";
  out << "ok\n";
  return out.str();
}

}  // namespace fmp::io
