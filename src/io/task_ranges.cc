#include "io/task_ranges.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "common/error.h"
#include "geometry/exact.h"

namespace fmp::io {

namespace {

// Two areas of the same region, one exact and rounded, one by the shoelace formula in double,
// agree to this relative difference (dimensionless; the shoelace sum's rounding, with room).
constexpr double kAreaRoundingRelative = 1e-12;

// A limit or a scaled value for messages, to 6 significant digits (a value just beyond its limit
// must read so).
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string AtMostSize(double size_mm) {
  return "it must be at most " + Short(size_mm) +
         " mm (the task's size: an uncertainty beyond the whole task bounds nothing)";
}

// A rotation field as written (rad, or deg: written_deg, the field's value times k) against a
// limit in rad.
std::optional<RangeViolation> Rotation(const std::string& field_rad, double value_rad, bool in_deg, double written_deg,
                                       double limit_rad, const std::string& reason) {
  if (value_rad <= limit_rad) return std::nullopt;
  const std::string base = field_rad.substr(0, field_rad.size() - 4);  // without "_rad"
  if (in_deg)
    return RangeViolation{base + "_deg", written_deg, " deg",
                          "it must be at most " + Short(limit_rad * 180 / M_PI) + " deg (" + reason + ")"};
  return RangeViolation{field_rad, value_rad, " rad",
                        "it must be at most " + Short(limit_rad) + " rad (" + reason + ")"};
}

std::optional<RangeViolation> Length(const std::string& field, double value_mm, double size_mm) {
  if (value_mm <= size_mm) return std::nullopt;
  return RangeViolation{field, value_mm, " mm", AtMostSize(size_mm)};
}

const char kQuarterTurn[] = "a quarter turn: beyond it the orientation is not known at all";

std::optional<RangeViolation> PlacementBeyondRange(const TaskModel& t, double k) {
  if (t.deviation != DeviationModel::kPlacement) return std::nullopt;
  const auto& pl = t.proto.uncertainty().placement();
  if (auto v = Rotation("uncertainty.placement.theta_s_rad", t.theta_s_rad * k,
                        pl.static_rotation_case() == fmp::v1::Placement::kThetaSDeg, pl.theta_s_deg() * k,
                        kMaxRotationUncertaintyRad, kQuarterTurn))
    return v;
  if (auto v = Rotation("uncertainty.placement.theta_m_rad", t.theta_m_rad * k,
                        pl.manipulated_rotation_case() == fmp::v1::Placement::kThetaMDeg, pl.theta_m_deg() * k,
                        kMaxRotationUncertaintyRad, kQuarterTurn))
    return v;
  if (auto v = Length("uncertainty.placement.sigma_s_mm", t.sigma_s_mm * k, t.size_mm)) return v;
  return Length("uncertainty.placement.sigma_m_mm", t.sigma_m_mm * k, t.size_mm);
}

std::optional<RangeViolation> FrictionBeyondRange(const TaskModel& t, double k) {
  // ScaleUncertainty widens the range about its middle.
  const double mu_max =
      k == 1 ? t.friction.mu_max
             : 0.5 * (t.friction.mu_min + t.friction.mu_max) + 0.5 * (t.friction.mu_max - t.friction.mu_min) * k;
  if (mu_max <= kMaxFriction) return std::nullopt;
  const bool single = t.proto.uncertainty().friction().has_mu();
  return RangeViolation{
      single ? "uncertainty.friction.mu" : "uncertainty.friction.mu_max", mu_max, "",
      "it must be at most " + Short(kMaxFriction) + " (beyond it the contact of rigid parts is not Coulomb friction)"};
}

std::optional<RangeViolation> ForceBeyondRange(const TaskModel& t, double k) {
  if (t.eps_f_n * k > kMaxForceN)
    return RangeViolation{"uncertainty.eps_f_n", t.eps_f_n * k, " N",
                          "it must be at most " + Short(kMaxForceN) + " N (beyond any fine-motion task)"};
  const double max_torque = kMaxForceN * t.size_mm;
  if (t.eps_tau_nmm * k > max_torque)
    return RangeViolation{"uncertainty.eps_tau_nmm", t.eps_tau_nmm * k, " N*mm",
                          "it must be at most " + Short(max_torque) + " N*mm (" + Short(kMaxForceN) +
                              " N at the task's size, " + Short(t.size_mm) + " mm)"};
  return std::nullopt;
}

// A control value: 0 (the default) or within [lo, hi].
void CheckOptional(double v, double lo, double hi, const std::string& field, const std::string& unit,
                   const std::string& reason, const std::string& path) {
  if (v == 0 || (v >= lo && v <= hi)) return;
  throw Error(ExitCode::kDataError, path,
              "field '" + field + "' is " + Num(v) + unit + "; it must be 0 (the default) or in [" + Short(lo) + ", " +
                  Short(hi) + "]" + unit + " (" + reason + ")");
}

void CheckAtMost(double v, double hi, const std::string& field, const std::string& unit, const std::string& reason,
                 const std::string& path) {
  if (v <= hi) return;
  throw Error(
      ExitCode::kDataError, path,
      "field '" + field + "' is " + Num(v) + unit + "; it must be at most " + Short(hi) + unit + " (" + reason + ")");
}

// A motion across the task's size takes at most kMaxPeriodsAcrossTask control periods. The message
// names the fields the task sets (a default is said to be one).
void CheckPeriodsAcross(const TaskModel& t, const std::string& path) {
  const auto& c = t.proto.control();
  const double v = c.nominal_speed_mm_s() > 0 ? c.nominal_speed_mm_s() : kDefaultSpeedMmS;
  const double period = c.control_period_s() > 0 ? c.control_period_s() : kDefaultControlPeriodS;
  const double periods = t.size_mm / (v * period);
  if (periods <= kMaxPeriodsAcrossTask) return;
  const std::string speed_field = "'control.nominal_speed_mm_s' (" + Num(v) + " mm/s)";
  const std::string period_field = "'control.control_period_s' (" + Num(period) + " s)";
  const bool speed = c.nominal_speed_mm_s() > 0, period_set = c.control_period_s() > 0;
  const std::string fields = speed && period_set ? "fields " + speed_field + " and " + period_field
                             : speed
                                 ? "field " + speed_field + " at the default control period of " + Num(period) + " s"
                                 : "field " + period_field + " at the default speed of " + Num(v) + " mm/s";
  throw Error(ExitCode::kDataError, path,
              fields + ": a motion across the task's size (" + Short(t.size_mm) + " mm) takes " + Short(periods) +
                  " control periods, more than " + Short(kMaxPeriodsAcrossTask) + "; raise the speed or the period");
}

void CheckControlRanges(const TaskModel& t, const std::string& path) {
  const auto& c = t.proto.control();
  for (int i = 0; i < c.damping_size(); ++i)
    if (!(c.damping(i) >= kMinDampingNsPerMm && c.damping(i) <= kMaxDampingNsPerMm))
      throw Error(ExitCode::kDataError, path,
                  "field 'control.damping[" + std::to_string(i) + "]' is " + Num(c.damping(i)) +
                      " N*s/mm; it must be in [" + Short(kMinDampingNsPerMm) + ", " + Short(kMaxDampingNsPerMm) +
                      "] N*s/mm (the accommodation of a 5 N force between 5e-3 and 5e3 mm/s)");
  const std::string force = "from a millinewton to 10 kN";
  CheckOptional(c.desired_force_n(), kMinForceN, kMaxForceN, "control.desired_force_n", " N", force, path);
  CheckOptional(c.max_force_n(), kMinForceN, kMaxForceN, "control.max_force_n", " N", force, path);
  CheckOptional(c.control_period_s(), kMinControlPeriodS, kMaxControlPeriodS, "control.control_period_s", " s",
                "a 100 kHz loop to one period in 10 s", path);
  CheckAtMost(c.nominal_speed_mm_s(), kMaxSpeedMmS, "control.nominal_speed_mm_s", " mm/s",
              "10 m/s, faster than any fine motion", path);
  CheckPeriodsAcross(t, path);
  CheckAtMost(c.environment_stiffness_n_mm(), kMaxStiffnessNPerMm, "control.environment_stiffness_n_mm", " N/mm",
              "steel on steel", path);
  CheckAtMost(c.goal_tolerance_mm(), t.size_mm, "control.goal_tolerance_mm", " mm", "the task's size", path);
  CheckAtMost(c.goal_tolerance_rad(), kMaxGoalToleranceRad, "control.goal_tolerance_rad", " rad",
              "a half turn: every orientation is within it", path);
  CheckAtMost(c.goal_tolerance_deg(), kMaxGoalToleranceRad * 180 / M_PI, "control.goal_tolerance_deg", " deg",
              "a half turn: every orientation is within it", path);
}

// The value as written (exactly) or, for a scaled one, to 3 digits.
std::string Describe(const RangeViolation& v, bool scaled) {
  return (scaled ? Short(v.value) : Num(v.value)) + v.unit + "; " + v.limit;
}

}  // namespace

double TaskSizeMm(const TaskModel& t) {
  geometry::BBox box;
  box.Add({t.x_min, t.y_min});
  box.Add({t.x_max, t.y_max});
  for (const auto& s : t.statics)
    for (const auto& p : s.ring) box.Add(p);
  double reach = 0;
  for (const auto& p : t.manipulated.ring) reach = std::fmax(reach, std::hypot(p.x, p.y));
  return std::hypot(box.xmax - box.xmin, box.ymax - box.ymin) + 2 * reach;
}

std::optional<RangeViolation> UncertaintyBeyondRange(const TaskModel& t, double k) {
  const auto& u = t.proto.uncertainty();
  if (auto v = Length("uncertainty.eps_pr_mm", t.eps_pr_mm * k, t.size_mm)) return v;
  if (auto v = Rotation("uncertainty.eps_phir_rad", t.eps_phir_rad * k,
                        u.robot_orientation_case() == fmp::v1::Uncertainty::kEpsPhirDeg, u.eps_phir_deg() * k,
                        kMaxRotationUncertaintyRad, kQuarterTurn))
    return v;
  if (auto v = Length("uncertainty.eps_s_mm", t.eps_s_mm * k, t.size_mm)) return v;
  if (auto v = Length("uncertainty.eps_m_mm", t.eps_m_mm * k, t.size_mm)) return v;
  if (auto v = PlacementBeyondRange(t, k)) return v;
  if (auto v = FrictionBeyondRange(t, k)) return v;
  return ForceBeyondRange(t, k);
}

void CheckTaskRanges(const TaskModel& t, const std::string& path) {
  if (auto v = UncertaintyBeyondRange(t, 1))
    throw Error(ExitCode::kDataError, path, "field '" + v->field + "' is " + Describe(*v, false));
  CheckControlRanges(t, path);
}

void CheckUncertaintyScale(const TaskModel& t, double k, const std::string& option) {
  if (auto v = UncertaintyBeyondRange(t, k))
    throw Error(
        ExitCode::kUsage, "",
        "option " + option + " " + Num(k) + " makes field '" + v->field + "' of the task " + Describe(*v, true));
}

void CheckRecordedUncertaintyScale(const TaskModel& t, double k, const std::string& path, const std::string& field) {
  if (auto v = UncertaintyBeyondRange(t, k))
    throw Error(ExitCode::kDataError, path,
                "field '" + field + "' is " + Num(k) + ", which makes field '" + v->field + "' of its task " +
                    Describe(*v, true));
}

void WarnOverlappingStatics(const TaskModel& t, const std::string& path) {
  std::vector<geometry::BBox> boxes;
  for (const auto& s : t.statics) boxes.push_back(geometry::BoundingBox(s.ring));
  for (size_t i = 0; i < t.statics.size(); ++i)
    for (size_t j = i + 1; j < t.statics.size(); ++j) {
      if (!boxes[i].Overlaps(boxes[j])) continue;
      const auto& a = t.statics[i];
      const auto& b = t.statics[j];
      if (geometry::Classify(a.ring, b.ring) != geometry::Overlap::kPenetrating) continue;
      const double common = geometry::IntersectionArea(a.ring, b.ring);
      const double area_a = geometry::SignedAreaApprox(a.ring), area_b = geometry::SignedAreaApprox(b.ring);
      // Nested: the common area is the whole of one (to the rounding of the areas).
      const double rounding = kAreaRoundingRelative * std::fmax(area_a, area_b);
      if (std::fabs(common - area_b) <= rounding)
        Warn(ToolName(), path, b.name + " lies inside " + a.name + "; it adds nothing to the obstacle");
      else if (std::fabs(common - area_a) <= rounding)
        Warn(ToolName(), path, a.name + " lies inside " + b.name + "; it adds nothing to the obstacle");
      else
        Warn(ToolName(), path,
             a.name + " and " + b.name + " overlap (common area " + Short(common) +
                 " mm^2); the obstacle is their union");
    }
}

}  // namespace fmp::io
