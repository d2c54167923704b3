// force-loop-report: the closed-loop poles and step responses of the force loop (thesis 4.5.2,
// Fig. 4.6, eq. 4.10-4.13; docs/FORCE-LOOP.md), and the SVG of the default's step response.
//
//   force-loop-report [SVG_PATH]
//
// With SVG_PATH, writes the default's step response there (bench/sim/regen-force-loop-svg.sh
// regenerates docs/force-loop-step.svg).
//
// Prints Markdown: the poles of the seed's preset under our reading, the P-gain sweep that chose
// the default, and the default's robustness to a wrong stiffness estimate.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "render/svg.h"
#include "sim/force_loop.h"

namespace {

using namespace fmp;

void PrintPoles(const char* name, const sim::ForceLoopParams& p) {
  std::printf("%s: spectral radius %.4f; poles", name, sim::SpectralRadius(p));
  for (auto z : sim::ClosedLoopPoles(p)) std::printf(" %.4f%+.4fi", z.real(), z.imag());
  std::printf("\n\n");
}

std::string Svg(const sim::StepResponse& s, const sim::StepResponse& mismatch, double f_d) {
  const double W = 640, H = 360, x0 = 60, y0 = 20, x1 = 620, y1 = 320;
  render::SvgDocument doc(W, H);
  doc.SetTitle("force loop step response");
  double t_max = s.t_s.back(), f_max = 1.25 * f_d;
  auto page = [&](double t, double f) {
    return geometry::Vec2{x0 + (x1 - x0) * t / t_max, y1 - (y1 - y0) * f / f_max};
  };
  render::Style axis;
  axis.stroke = "#000";
  axis.stroke_width = 1;
  doc.Line(page(0, 0), page(t_max, 0), axis);
  doc.Line(page(0, 0), page(0, f_max), axis);
  render::Style band;
  band.fill = "#cfe8cf";
  band.opacity = 0.6;
  geometry::Vec2 b0 = page(0, 1.02 * f_d), b1 = page(t_max, 0.98 * f_d);
  doc.Rectangle({b0.x, b0.y, b1.x, b1.y}, band);
  render::TextStyle text;
  text.size_px = 12;
  for (int i = 0; i <= 5; ++i) {
    double f = f_max * i / 5;
    doc.Text(page(0, f) + geometry::Vec2{-45, 4}, render::Fmt(f) + " N", text);
  }
  for (double t = 0; t <= t_max + 1e-9; t += 0.5) {
    doc.Text(page(t, 0) + geometry::Vec2{-8, 18}, render::Fmt(t) + " s", text);
  }
  auto curve = [&](const sim::StepResponse& r, const char* colour, const char* dash) {
    std::vector<geometry::Vec2> pts;
    for (size_t k = 0; k < r.t_s.size(); ++k) pts.push_back(page(r.t_s[k], r.force_n[k]));
    render::Style st;
    st.stroke = colour;
    st.stroke_width = 2;
    st.dash = dash;
    doc.Polyline(pts, st);
  };
  curve(mismatch, "#c07000", "5 3");
  curve(s, "#0050c0", "");
  text.size_px = 13;
  doc.Text({x0 + 250, y0 + 200}, "k_p = 18, k_m = k_hat = 100 N/mm (solid)", text);
  doc.Text({x0 + 250, y0 + 218}, "k_m = 1.7 k_hat (dashed); band: +-2% of f_d", text);
  return doc.str();
}

}  // namespace

int main(int argc, char** argv) {
  sim::ForceLoopParams thesis = sim::ThesisForceLoop();
  std::printf("## Poles\n\n");
  PrintPoles("seed preset (kp 1266, ki 920.6, kd 20.6), k_m = k_hat", thesis);
  sim::StepResponse ts = sim::SimulateStep(thesis, 5.0, 400);
  std::printf("seed preset step: %s after %zu periods\n\n", ts.diverged ? "diverged" : "bounded", ts.force_n.size());
  sim::ForceLoopParams scaled = thesis;
  scaled.kp *= 1e-3, scaled.ki *= 1e-3, scaled.kd *= 1e-3;
  PrintPoles("seed preset with gains / 1000 (k_m in N/m)", scaled);
  sim::StepResponse ss = sim::SimulateStep(scaled, 5.0, 2000);
  std::printf("gains / 1000 step: overshoot %.3f, settling %.3f s\n\n", ss.overshoot, ss.settling_s);

  sim::ForceLoopParams per_sample = thesis;  // C(z) = kp + ki z / (z - 1) + kd (z - 1) / z
  per_sample.ki = thesis.ki / thesis.period_s, per_sample.kd = thesis.kd * thesis.period_s;
  PrintPoles("seed preset, gains per sample (no T in the I and D terms)", per_sample);
  sim::ForceLoopParams per_sample_scaled = per_sample;
  per_sample_scaled.kp *= 1e-3, per_sample_scaled.ki *= 1e-3, per_sample_scaled.kd *= 1e-3;
  PrintPoles("seed preset, gains per sample, / 1000", per_sample_scaled);
  sim::StepResponse ps = sim::SimulateStep(per_sample, 5.0, 400);
  sim::StepResponse pss = sim::SimulateStep(per_sample_scaled, 5.0, 2000);
  std::printf("per sample step: %s; per sample / 1000 step: overshoot %.3f, settling %.3f s\n\n",
              ps.diverged ? "diverged" : "bounded", pss.overshoot, pss.settling_s);

  std::printf("## Proportional gain sweep (ki = kd = 0, k_m = k_hat = 100 N/mm, f_d = 5 N)\n\n");
  std::printf("| kp | spectral radius | overshoot | settling (2%%) s |\n| --- | --- | --- | --- |\n");
  for (double kp : {5.0, 10.0, 14.0, 18.0, 22.0, 26.0, 30.0, 33.0, 36.0, 40.0, 60.0}) {
    sim::ForceLoopParams p = sim::DefaultForceLoop();
    p.kp = kp;
    sim::StepResponse s = sim::SimulateStep(p, 5.0, 400);
    std::printf("| %g | %.4f | %.2e | %.3f |\n", kp, sim::SpectralRadius(p), s.overshoot, s.settling_s);
  }
  std::printf("\n## Default (kp 18) against a wrong stiffness estimate\n\n");
  std::printf("| k_m / k_hat | spectral radius | overshoot | settling (2%%) s |\n| --- | --- | --- | --- |\n");
  for (double ratio : {0.5, 0.75, 1.0, 1.25, 1.5, 1.7, 2.0, 3.0}) {
    sim::ForceLoopParams p = sim::DefaultForceLoop();
    p.stiffness_n_mm = ratio * p.stiffness_estimate_n_mm;
    sim::StepResponse s = sim::SimulateStep(p, 5.0, 400);
    std::printf("| %g | %.4f | %.2e | %.3f |\n", ratio, sim::SpectralRadius(p), s.overshoot, s.settling_s);
  }
  sim::ForceLoopParams d = sim::DefaultForceLoop();
  sim::StepResponse s = sim::SimulateStep(d, 5.0, 63);  // 2 s
  sim::ForceLoopParams m = d;
  m.stiffness_n_mm = 1.7 * m.stiffness_estimate_n_mm;
  sim::StepResponse sm = sim::SimulateStep(m, 5.0, 63);
  std::printf("\ndefault: overshoot %.2e, settling %.3f s, final %.6f N\n", s.overshoot, s.settling_s, s.final_n);
  if (argc > 1) {
    std::ofstream out(argv[1]);
    out << Svg(s, sm, 5.0);
    if (!out) {
      std::fprintf(stderr, "force-loop-report: error: %s: cannot write\n", argv[1]);
      return 1;
    }
  }
  return 0;
}
