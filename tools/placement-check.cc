// placement-check TASK: classifies configurations read on stdin against the task's geometry, exactly
// (the independent oracle of the C-space tests; see io/placement_eval.h).
#include <iostream>

#include "common/cli.h"
#include "io/artefact.h"
#include "io/placement_eval.h"
#include "io/task.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "placement-check";
  spec.summary =
      "Classify configurations of the manipulated object exactly: free, touching, "
      "penetrating or outside.";
  spec.usage = "[options] TASK < CONFIGURATIONS";
  spec.description =
      "Reads lines '[word...] X Y PHI' on stdin (mm, mm, rad; the configuration is the last three\n"
      "numbers of the line, earlier words are echoed back; blank lines and '#' lines are skipped)\n"
      "and prints for each '[word...] CLASS OVERLAP_AREA_MM2 DISTANCE_MM', numbers as %.17g.\n"
      "CLASS: free (no common point with any static object, inside the workspace), touching\n"
      "(common boundary points only), penetrating (interiors overlap), outside (the reference\n"
      "point outside the x/y box, or phi outside the phi range; a full circle wraps). The\n"
      "overlap area is the exact intersection area summed over the static objects; the distance\n"
      "is the smallest boundary distance to a static object, 0 when touching or penetrating.\n"
      "Decided on the placed polygons by exact intersection, independently of cspace-build.\n"
      "--print-workspace prints the task's workspace instead, as read by LoadTask (for scripts):\n"
      "'x XMIN XMAX y YMIN YMAX phi PHIMIN PHIMAX full_circle 0|1 rho RHO' (mm, rad, mm/rad).";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.has_output = true;
  spec.options = {
      {"print-workspace", 0, "", "print the workspace bounds and exit; stdin is not read", ""},
  };
  return fmp::RunTool(spec, argc, argv, [](const fmp::Args& args) {
    const std::string& task_path = args.positional()[0];
    if (task_path == "-") fmp::UsageError("TASK cannot be '-': the configurations are read on stdin");
    fmp::io::TaskModel task = fmp::io::LoadTask(task_path);
    if (args.Has("print-workspace")) {
      fmp::io::WriteFileAtomically(args.output(), fmp::io::WorkspaceLine(task));
      return 0;
    }
    fmp::io::PlacementCounts counts;
    std::string text = fmp::io::EvaluatePlacementLines(task, std::cin, "<stdin>", &counts);
    fmp::io::WriteFileAtomically(args.output(), text);
    if (args.verbose()) {
      std::cerr << "placement-check: " << counts.total << " configurations:";
      for (int c = 0; c < 4; ++c)
        std::cerr << " " << counts.per_class[c] << " "
                  << fmp::io::PlacementClassName(static_cast<fmp::io::PlacementClass>(c));
      std::cerr << "\n";
    }
    return 0;
  });
}
