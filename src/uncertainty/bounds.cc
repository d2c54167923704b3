#include "uncertainty/bounds.h"

namespace fmp::uncertainty {

Bounds Bounds::FromTask(const io::TaskModel& task) {
  Bounds b;
  b.eps_pr_mm = task.eps_pr_mm;
  b.eps_phir_rad = task.eps_phir_rad;
  b.statics = io::DeviationOf(task, /*static_object=*/true);
  b.manipulated = io::DeviationOf(task, /*static_object=*/false);
  b.mu_min = task.friction.mu_min;
  b.mu_max = task.friction.mu_max;
  b.mu_nominal = 0.5 * (b.mu_min + b.mu_max);
  b.eps_f_n = task.eps_f_n;
  b.eps_tau_nmm = task.eps_tau_nmm;
  b.rho_mm_per_rad = task.rho_mm_per_rad;
  const auto& control = task.proto.control();
  if (control.desired_force_n() > 0) b.desired_force_n = control.desired_force_n();
  if (control.nominal_speed_mm_s() > 0) b.nominal_speed_mm_s = control.nominal_speed_mm_s();
  if (control.damping_size() == 3)
    for (int k = 0; k < 3; ++k)
      if (control.damping(k) > 0) b.accommodation[k] = 1 / control.damping(k);
  return b;
}

}  // namespace fmp::uncertainty
