// task-check TASK: validates a task and prints a summary of it.
#include <iostream>

#include "common/cli.h"
#include "io/task.h"
#include "io/task_report.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "task-check";
  spec.summary = "Validate an assembly task and print a summary of it.";
  spec.usage = "[options] TASK";
  spec.description =
      "TASK is a text-format fmp.v1.Task (see samples/), or a binary or JSON one; '-' is stdin.\n"
      "Exit 0 and a summary on stdout when it is valid; exit 2 and one error on stderr when not.";
  spec.min_positional = 1;
  spec.max_positional = 1;
  return fmp::RunTool(spec, argc, argv, [](const fmp::Args& args) {
    fmp::io::TaskModel task = fmp::io::LoadTask(args.positional()[0]);
    std::string summary = fmp::io::TaskSummary(task);
    if (!args.quiet()) std::cout << summary;
    return 0;
  });
}
