// cspace-query: look at a decomposition from outside.
//   cspace-query sample CSPACE --per-cell K --seed S
//   cspace-query locate CSPACE < lines "x y phi"
//   cspace-query path PLAN --step MM
#include <cstdio>
#include <iostream>
#include <sstream>

#include "common/cli.h"
#include "cspace/query.h"
#include "io/artefact.h"
#include "planning/plan_path.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "cspace-query";
  spec.summary = "Sample or locate configurations in a C-space decomposition.";
  spec.usage = "sample|locate CSPACE [options] | path PLAN --step MM";
  spec.description =
      "  sample CSPACE   print K configurations strictly inside each C-prism as\n"
      "                  `free <prism> <x> <y> <phi>` and K on each C-item as\n"
      "                  `contact <item> <x> <y> <phi>`\n"
      "  locate CSPACE   read lines `<x> <y> <phi>` on stdin and answer each with\n"
      "                  `free <prism>`, `contact <item>`, `obstacle` or `outside`\n"
      "  path PLAN       print configurations along every arc of a plan, at most MM apart in\n"
      "                  q = (x, y, rho phi): `free <arc> <x> <y> <phi>` or `contact <arc> ...`\n"
      "Numbers are printed with %.17g; phi is in radians.";
  spec.min_positional = 2;
  spec.max_positional = 2;
  spec.has_output = true;
  spec.options = {
      {"per-cell", 0, "K", "configurations per cell for sample", "10"},
      {"seed", 0, "S", "random seed for sample", "1"},
      {"step", 0, "MM", "largest distance in q between configurations of path", "0.1"},
      {"max-configs", 0, "N", "refuse a path or sample predicted to print more than N configurations (<= 0: no limit)",
       std::to_string(fmp::planning::kDefaultMaxPathConfigs)},
  };
  spec.inputs_of = [](const std::vector<std::string>& pos) {
    return std::vector<std::string>(pos.begin() + 1, pos.end());
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& cmd = args.positional()[0];
    const std::string& path = args.positional()[1];
    if (cmd != "sample" && cmd != "locate" && cmd != "path")
      fmp::UsageError("unknown command '" + cmd + "' (sample, locate or path)");
    if (cmd == "path") {
      double step = args.GetDouble("step");
      if (!(step > 0)) fmp::UsageError("option --step expects a distance > 0 mm, got " + args.Get("step"));
      fmp::v1::Plan plan;
      fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_PLAN, &plan);
      const long max_configs = args.GetInt("max-configs");
      const double predicted = fmp::planning::PredictPathConfigs(plan, step, path);
      if (max_configs > 0 && !(predicted <= max_configs)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3g", predicted);
        throw fmp::Error(fmp::ExitCode::kDataError, path,
                         "the path at --step " + args.Get("step") + " mm would print about " + buf +
                             " configurations, more than --max-configs " + std::to_string(max_configs) +
                             "; raise --max-configs or the step");
      }
      fmp::io::WriteFileAtomically(args.output(), fmp::planning::PlanPathText(plan, step, path, max_configs));
      return 0;
    }
    if (cmd == "locate" && path == "-")
      fmp::UsageError("CSPACE cannot be '-' for locate: the configurations are read on stdin");
    long per_cell = args.GetInt("per-cell");
    long seed = args.GetInt("seed");
    if (per_cell < 0) fmp::UsageError("option --per-cell expects K >= 0, got " + std::to_string(per_cell));
    fmp::v1::CSpace cspace;
    fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
    const long max_configs = args.GetInt("max-configs");
    const double cells = double(cspace.prisms_size()) + cspace.items_size();
    if (cmd == "sample" && max_configs > 0 && double(per_cell) * cells > double(max_configs))
      throw fmp::Error(fmp::ExitCode::kDataError, path,
                       "sample at --per-cell " + std::to_string(per_cell) + " would print " +
                           fmp::Num(double(per_cell) * cells) + " configurations (" + fmp::Num(cells) +
                           " cells), more than --max-configs " + std::to_string(max_configs) +
                           "; raise --max-configs or lower --per-cell");
    fmp::cspace::CSpaceIndex index(cspace, path);
    std::string out;
    if (cmd == "sample") {
      out = index.Sample(static_cast<int>(per_cell), static_cast<uint64_t>(seed));
    } else {
      std::string line;
      int n = 0;
      while (std::getline(std::cin, line)) {
        ++n;
        std::istringstream in(line);
        double x, y, phi;
        std::string rest;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (!(in >> x >> y >> phi) || (in >> rest))
          throw fmp::Error(fmp::ExitCode::kDataError, "<stdin>",
                           "line " + std::to_string(n) + ": expected three numbers x y phi, got '" + line + "'");
        out += fmp::cspace::LocationText(index.Locate(x, y, phi)) + "\n";
      }
    }
    fmp::io::WriteFileAtomically(args.output(), out);
    return 0;
  });
}
