#include "sim/force_loop.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace fmp::sim {

ForceLoopParams ThesisForceLoop() {
  ForceLoopParams p;
  p.kp = 1266.0, p.ki = 920.6, p.kd = 20.6;  // eq. 4.11-4.13
  // eq. 4.10: (z - 0.1) / (100 (z - 1)(z^2 - 0.1174 z + 0.4712))
  p.robot_num = {1, -0.1};
  p.robot_den = PolyMul({100, -100}, {1, -0.1174, 0.4712});
  return p;
}

ForceLoopParams DefaultForceLoop() {
  ForceLoopParams p = ThesisForceLoop();
  p.kp = 18.0, p.ki = 0, p.kd = 0;  // docs/FORCE-LOOP.md: settles in < 1 s, no overshoot
  return p;
}

Poly PolyMul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Poly PolyAdd(const Poly& a, const Poly& b) {
  Poly c(std::max(a.size(), b.size()), 0.0);
  for (size_t i = 0; i < a.size(); ++i) c[c.size() - a.size() + i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) c[c.size() - b.size() + i] += b[i];
  return c;
}

namespace {

// C(z) = num_c / den_c in lowest terms: kp + ki T z / (z - 1) + kd (z - 1) / (T z), without the
// factor (z - 1) when ki = 0 or z when kd = 0 (a cancelled pole is no pole of the loop).
void Controller(const ForceLoopParams& p, Poly* num_c, Poly* den_c) {
  double T = p.period_s;
  Poly integ = p.ki != 0 ? Poly{1, -1} : Poly{1};  // z - 1
  Poly deriv = p.kd != 0 ? Poly{T, 0} : Poly{1};   // T z
  *den_c = PolyMul(integ, deriv);
  Poly n = PolyMul({p.kp}, *den_c);
  if (p.ki != 0) n = PolyAdd(n, PolyMul({p.ki * T, 0}, deriv));
  if (p.kd != 0) n = PolyAdd(n, PolyMul({p.kd, -p.kd}, integ));
  *num_c = n;
}

}  // namespace

std::vector<std::complex<double>> PolyRoots(const Poly& p0) {
  Poly p = p0;
  while (!p.empty() && p.front() == 0) p.erase(p.begin());
  int n = static_cast<int>(p.size()) - 1;
  std::vector<std::complex<double>> roots;
  if (n < 1) return roots;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);  // companion matrix
  for (int j = 0; j < n; ++j) C(0, j) = -p[j + 1] / p[0];
  for (int i = 1; i < n; ++i) C(i, i - 1) = 1;
  Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  for (int i = 0; i < n; ++i) roots.push_back(es.eigenvalues()(i));
  return roots;
}

Poly ClosedLoopPolynomial(const ForceLoopParams& p) {
  Poly num_c, den_c;
  Controller(p, &num_c, &den_c);
  Poly a = PolyMul(PolyMul(den_c, p.robot_den), {p.stiffness_estimate_n_mm});
  Poly b = PolyMul(PolyMul(num_c, p.robot_num), {p.stiffness_n_mm});
  return PolyAdd(a, b);
}

std::vector<std::complex<double>> ClosedLoopPoles(const ForceLoopParams& p) {
  return PolyRoots(ClosedLoopPolynomial(p));
}

double SpectralRadius(const ForceLoopParams& p) {
  double r = 0;
  for (auto z : ClosedLoopPoles(p)) r = std::max(r, std::abs(z));
  return r;
}

ForceLoop::ForceLoop(ForceLoopParams p) : p_(std::move(p)) {}

double ForceLoop::Command(double f_desired, double f_measured) {
  double e = f_desired - f_measured, T = p_.period_s;
  sum_ += e;
  double de = first_ ? e : e - last_e_;  // e_{-1} = 0, as in C(z)
  first_ = false;
  last_e_ = e;
  return (p_.kp * e + p_.ki * T * sum_ + p_.kd * de / T) / p_.stiffness_estimate_n_mm;
}

RobotModel::RobotModel(Poly num, Poly den)
    : num_(std::move(num)), den_(std::move(den)), u_hist_(den_.size(), 0.0), x_hist_(den_.size(), 0.0) {}

// Step(u_k) returns x_{k+1}: den_0 x_{k+1} = sum_i num_i u_{k+1-d-i} - sum_{i>=1} den_i x_{k+1-i},
// d = deg den - deg num >= 1 (G_R strictly proper).
double RobotModel::Step(double u) {
  u_hist_.insert(u_hist_.begin(), u);
  u_hist_.pop_back();
  size_t d = den_.size() - num_.size();
  double acc = 0;
  for (size_t i = 0; i < num_.size(); ++i) acc += num_[i] * u_hist_[d - 1 + i];
  for (size_t i = 1; i < den_.size(); ++i) acc -= den_[i] * x_hist_[i - 1];
  double x = acc / den_[0];
  x_hist_.insert(x_hist_.begin(), x);
  x_hist_.pop_back();
  return x;
}

// Period k: the sensor reads f_k = k_m x_k, the PID commands u_k, the robot moves to x_{k+1}.
StepResponse SimulateStep(const ForceLoopParams& p, double f_d, int periods) {
  StepResponse s;
  ForceLoop loop(p);
  RobotModel robot(p.robot_num, p.robot_den);
  double x = 0, peak = 0;
  for (int k = 0; k < periods; ++k) {
    double f = p.stiffness_n_mm * x;
    s.t_s.push_back(k * p.period_s);
    s.force_n.push_back(f);
    peak = std::max(peak, f);
    if (!std::isfinite(f) || std::fabs(f) > 1e6 * f_d) {
      s.diverged = true;
      break;
    }
    x = robot.Step(loop.Command(f_d, f));
  }
  s.final_n = s.force_n.back();
  s.overshoot = std::max(0.0, (peak - f_d) / f_d);
  if (!s.diverged) {
    int last_out = -1;
    for (size_t k = 0; k < s.force_n.size(); ++k)
      if (std::fabs(s.force_n[k] - f_d) > 0.02 * f_d) last_out = static_cast<int>(k);
    if (last_out + 1 < static_cast<int>(s.force_n.size())) s.settling_s = (last_out + 1) * p.period_s;
  }
  return s;
}

}  // namespace fmp::sim
