// The force loop of the thesis' case study (4.5.2, Fig. 4.6, eq. 4.10-4.13) at the control period:
// a PID on the force error e = f_d - f_m whose output is divided by the environment stiffness
// estimate k_hat, commanding the robot modelled as G_R(z) (commanded to actual position, mm),
// pressing on an environment of stiffness k_m (f = k_m x). docs/FORCE-LOOP.md says what the seed's
// values give (an unstable loop, read literally) and why the default below was chosen.
//
// The PID in positional form at period T:
//   u_k = (kp e_k + ki T sum_{j<=k} e_j + kd (e_k - e_{k-1}) / T) / k_hat,
// so C(z) = kp + ki T z / (z - 1) + kd (z - 1) / (T z).
#pragma once

#include <complex>
#include <vector>

namespace fmp::sim {

struct ForceLoopParams {
  double kp = 0, ki = 0, kd = 0;         // PID gains (the seed's units: N/mm per N of error)
  std::vector<double> robot_num;         // G_R numerator, highest power first
  std::vector<double> robot_den;         // G_R denominator, highest power first
  double period_s = 0.032;               // T
  double stiffness_n_mm = 100;           // k_m, the environment
  double stiffness_estimate_n_mm = 100;  // k_hat, the controller's estimate
};

// The seed's values (eq. 4.10-4.13), kept as a preset.
ForceLoopParams ThesisForceLoop();
// The checked default: the seed's robot model with a proportional gain that settles without
// overshoot (docs/FORCE-LOOP.md).
ForceLoopParams DefaultForceLoop();

// Polynomials, highest power first.
using Poly = std::vector<double>;
Poly PolyMul(const Poly& a, const Poly& b);
Poly PolyAdd(const Poly& a, const Poly& b);
std::vector<std::complex<double>> PolyRoots(const Poly& p);

// The closed-loop characteristic polynomial den_C den_G k_hat + num_C num_G k_m and its roots.
Poly ClosedLoopPolynomial(const ForceLoopParams& p);
std::vector<std::complex<double>> ClosedLoopPoles(const ForceLoopParams& p);
double SpectralRadius(const ForceLoopParams& p);

// The loop, one control period at a time: Step(f_measured) returns the commanded position
// increment the robot model receives (mm).
class ForceLoop {
 public:
  explicit ForceLoop(ForceLoopParams p);
  double Command(double f_desired, double f_measured);
  const ForceLoopParams& params() const { return p_; }

 private:
  ForceLoopParams p_;
  double sum_ = 0, last_e_ = 0;
  bool first_ = true;
};

// The robot model G_R(z) as a difference equation from commanded u to position x (mm).
class RobotModel {
 public:
  RobotModel(Poly num, Poly den);
  double Step(double u);

 private:
  Poly num_, den_;
  std::vector<double> u_hist_, x_hist_;  // most recent first
};

struct StepResponse {
  std::vector<double> t_s, force_n;  // f_k at t = k T for k = 0..n-1
  double final_n = 0;                // the last value
  double overshoot = 0;              // (max f - f_d) / f_d, >= 0
  double settling_s = INFINITY;      // last time |f - f_d| > 2% f_d, plus T; inf if not settled
  bool diverged = false;             // |f| exceeded 1e6 f_d
};
// The closed loop's response to a step of the desired force f_d from 0 (contact at x = 0).
StepResponse SimulateStep(const ForceLoopParams& p, double f_desired_n, int periods);

}  // namespace fmp::sim
