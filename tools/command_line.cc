#include "command_line.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace fmp::tools {

namespace {

bool ParseTriple(const std::string& text, double v[3]) {
  char tail;
  return std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) == 3 && std::isfinite(v[0]) &&
         std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

double UncertaintyScaleOption(const Args& args) {
  const std::string scale = args.Get("uncertainty-scale");
  if (scale.empty()) return 1;
  char* end = nullptr;
  double k = std::strtod(scale.c_str(), &end);
  if (end == scale.c_str() || *end != 0 || !(k >= 0) || !std::isfinite(k))
    UsageError("option --uncertainty-scale expects a finite factor >= 0, got '" + scale + "'");
  return k;
}

CommandOptions ParseCommandOptions(const Args& args) {
  const std::string config = args.Get("config"), velocity = args.Get("velocity");
  double c[3], v[3];
  if (!ParseTriple(config, c))
    UsageError("option --config expects X,Y,PHI_DEG (three finite numbers), got '" + config + "'");
  if (!ParseTriple(velocity, v))
    UsageError("option --velocity expects VX,VY,WZ_DEG_S (three finite numbers), got '" + velocity + "'");
  if (v[0] == 0 && v[1] == 0 && v[2] == 0) UsageError("option --velocity must not be zero, got '" + velocity + "'");
  CommandOptions out;
  const double phi = c[2] * M_PI / 180;
  out.c = {c[0], c[1], phi};
  out.velocity_rad_s = {v[0], v[1], v[2] * M_PI / 180};
  out.what = "--config " + Num(c[0]) + "," + Num(c[1]) + "," + planning::DegreesText(phi);
  return out;
}

planning::CommandEvaluation EvaluateCommandOptions(const Args& args, const fmp::v1::CSpace& cspace,
                                                   const std::string& path, bool into_goal) {
  const CommandOptions command = ParseCommandOptions(args);
  std::optional<fmp::v1::Localization> located;
  if (args.Has("localized")) {
    double v[5];
    char tail;
    const std::string text = args.Get("localized");
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &tail) != 5 ||
        !std::isfinite(v[0] + v[1] + v[2] + v[3] + v[4]) || !(v[4] >= 0))
      UsageError("option --localized expects SX,SY,MX,MY,RESIDUAL_MM (five finite numbers, the residual >= 0), got '" +
                 text + "'");
    located.emplace();
    located->mutable_static_point()->set_x(v[0]), located->mutable_static_point()->set_y(v[1]);
    located->mutable_manipulated_point()->set_x(v[2]), located->mutable_manipulated_point()->set_y(v[3]);
    located->set_residual_mm(v[4]);
  }
  return planning::CommandEvaluation(cspace, path, command.c, command.velocity_rad_s, command.what,
                                     UncertaintyScaleOption(args), into_goal, args.Has("orientation-held"),
                                     located ? &*located : nullptr);
}

}  // namespace fmp::tools
