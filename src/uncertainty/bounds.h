// The uncertainty bounds and control constants the evaluation uses (DESIGN.md section 3), taken
// from a task: robot position eps_pr and orientation eps_phir (observed versus real), how the
// static and manipulated vertices deviate (the declaration: per vertex, or placement), the friction range [mu_min,
// mu_max], force and torque sensing errors eps_f, eps_tau, and the generalized damper (thesis eq. 4.1) A = B^-1 in q =
// (x, y, rho phi).
#pragma once

#include <optional>

#include "io/task.h"
#include "uncertainty/friction_cone.h"

namespace fmp::uncertainty {

struct Bounds {
  double eps_pr_mm = 0;
  double eps_phir_rad = 0;
  // How the static objects' and M's vertices may deviate (the task's declaration, io/task.h).
  io::PartDeviation statics, manipulated;
  double mu_min = 0, mu_max = 0;
  double mu_nominal = 0;  // the middle of the range: the friction of the nominal damper solution
  double eps_f_n = 0;
  double eps_tau_nmm = 0;
  double rho_mm_per_rad = 1;
  // The force loop keeps the contact force at f_d (control.desired_force_n, default 5 N): a
  // sensed generalized force has |F| >= f_d, the scale at which eps_f and eps_tau widen the force
  // domains (docs/EVALUATION.md).
  double desired_force_n = 5;
  Vec3 accommodation = {1, 1, 1};  // A = B^-1, diagonal, mm/(N s) in q
  // Speed along a nominal arc (control.nominal_speed_mm_s, default 5 mm/s): with f_d it sets the
  // accommodation component A f_d of the command on a contact-space arc (thesis eq. 4.7).
  double nominal_speed_mm_s = 5;
  // Force domains reduced under the command (load_bound.h) in Distinguishable-Configuration; off:
  // the whole G'_S of each situation, as the thesis states it. Off by default since running plans
  // exposed the reduction (docs/EVALUATION.md, "Force domains under the command: exposed by
  // execution"): l-peg at x0.1 got a GUARANTEED plan that succeeds in 450 of 1,000 sampled worlds
  // (jammed on a two-contact arc labelled GUARDED), against 999 of 1,000 for the plan made with the
  // whole domains. Kept for the tests of load_bound and for finding the defect.
  bool force_domains_under_command = false;

  // The bounds of a task as read (a task at another uncertainty scale: io::ScaleUncertainty first,
  // the one implementation of the scale).
  static Bounds FromTask(const io::TaskModel& task);
  // After an event located M against the static objects (both parts rigid: the placement model):
  // the translations (eps_pr, eps_s, eps_m) are known up to residual_mm, and what remains is the
  // rotations about the located points (static_point in the world, manipulated_point in M's frame;
  // the sensing orientation error goes with M's rotation) and the shape tolerances.
  Bounds Localized(geometry::Vec2 static_point, geometry::Vec2 manipulated_point, double residual_mm) const {
    Bounds b = *this;
    b.eps_pr_mm = residual_mm;
    b.statics.eps_mm = 0;
    b.manipulated.eps_mm = 0;
    b.manipulated.theta_rad += b.eps_phir_rad;
    b.eps_phir_rad = 0;
    b.static_pivot = static_point;
    b.manipulated_pivot = manipulated_point;
    return b;
  }
  bool localized() const { return static_pivot.has_value(); }
  // Localized: the centres of the parts' rotations (else their vertex centroids).
  std::optional<geometry::Vec2> static_pivot, manipulated_pivot;
  // The same bounds with the orientation held stiffly (task Control.hold_orientation): the
  // accommodation in phi is 0, the rotation is position-controlled and only x and y comply.
  Bounds OrientationHeld() const {
    Bounds b = *this;
    b.accommodation[2] = 0;
    return b;
  }
  bool orientation_held() const { return accommodation[2] == 0; }
};

}  // namespace fmp::uncertainty
