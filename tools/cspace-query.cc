// cspace-query: look at a decomposition from outside.
//   cspace-query sample CSPACE --per-cell K --seed S
//   cspace-query locate CSPACE < lines "x y phi"
#include <iostream>
#include <sstream>

#include "common/cli.h"
#include "cspace/query.h"
#include "io/artefact.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "cspace-query";
  spec.summary = "Sample or locate configurations in a C-space decomposition.";
  spec.usage = "sample|locate CSPACE [options]";
  spec.description =
      "  sample CSPACE   print K configurations strictly inside each C-prism as\n"
      "                  `free <prism> <x> <y> <phi>` and K on each C-item as\n"
      "                  `contact <item> <x> <y> <phi>`\n"
      "  locate CSPACE   read lines `<x> <y> <phi>` on stdin and answer each with\n"
      "                  `free <prism>`, `contact <item>`, `obstacle` or `outside`\n"
      "Numbers are printed with %.17g; phi is in radians.";
  spec.min_positional = 2;
  spec.max_positional = 2;
  spec.has_output = true;
  spec.options = {
      {"per-cell", 0, "K", "configurations per cell for sample", "10"},
      {"seed", 0, "S", "random seed for sample", "1"},
  };
  spec.inputs_of = [](const std::vector<std::string>& pos) {
    return std::vector<std::string>(pos.begin() + 1, pos.end());
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& cmd = args.positional()[0];
    const std::string& path = args.positional()[1];
    if (cmd != "sample" && cmd != "locate") fmp::UsageError("unknown command '" + cmd + "' (sample or locate)");
    long per_cell = args.GetInt("per-cell");
    long seed = args.GetInt("seed");
    if (per_cell < 0) fmp::UsageError("option --per-cell expects K >= 0, got " + std::to_string(per_cell));
    fmp::v1::CSpace cspace;
    fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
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
