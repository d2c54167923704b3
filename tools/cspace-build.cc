// cspace-build TASK -o CSPACE: the exact cell decomposition of the task's configuration space.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "common/cli.h"
#include "cspace/decompose.h"
#include "io/artefact.h"
#include "io/task.h"

#ifdef FMP_MIMALLOC
#include <mimalloc.h>

// mimalloc's heap on 2 MiB pages (transparent huge pages, where the kernel offers them): each first
// touch of a 4 KiB page is a page fault of 10 to 15 us of CPU on the machines we measured, and
// they were a third of a small task's build (docs/BENCHMARKS.md, "Page faults"). Set before the
// first allocation (priority 101 runs ahead of every default-priority static initializer), as a
// default: MIMALLOC_LARGE_OS_PAGES in the environment still decides.
__attribute__((constructor(101))) static void UseLargeOsPages() { mi_option_set_default(mi_option_large_os_pages, 1); }
#endif

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "cspace-build";
  spec.summary = "Compute the exact cell decomposition of a task's configuration space (x, y, phi).";
  spec.usage = "[options] TASK -o CSPACE";
  spec.description =
      "Writes a binary fmp.v1.CSpace artefact: critical orientations, slabs, C-edges, C-prisms,\n"
      "C-items and their adjacency (see proto/cspace.proto; `fmp-pb dump` shows it as text).\n"
      "Prints a one-line summary on stderr unless --quiet.";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.has_output = true;
  spec.options = {
      {"max-triples", 0, "N", "refuse a task with more than N contact triples to test (<= 0: no limit)",
       std::to_string(fmp::cspace::kDefaultMaxTriples)},
      {"max-slab-work", 0, "N", "refuse a task whose parallel orientations x contacts exceed N (<= 0: no limit)",
       std::to_string(fmp::cspace::kDefaultMaxSlabWork)},
      {"max-prisms", 0, "N", "refuse a decomposition of more than N C-prisms (<= 0: no limit)",
       std::to_string(fmp::cspace::kDefaultMaxPrisms)},
      {"verify-slabs", 0, "",
       "probe the structure near every slab end with an exact slice, and within 1e-7 rad "
       "of a parallel orientation under an exact rotation (an assertion: what the "
       "equations missed counts in stats.bisection_orientations)",
       ""},
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& path = args.positional()[0];
    fmp::io::TaskModel task = fmp::io::LoadTask(path);
    fmp::cspace::BuildOptions options;
    options.verbose = args.verbose();
    options.progress = !args.quiet() && isatty(STDERR_FILENO);
    options.max_triples = args.GetInt("max-triples");
    options.max_slab_work = args.GetInt("max-slab-work");
    options.max_prisms = args.GetInt("max-prisms");
    options.verify_slabs = args.Has("verify-slabs");
    auto t0 = std::chrono::steady_clock::now();
    fmp::v1::CSpace cspace = fmp::cspace::BuildCSpace(task, options);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    *cspace.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_CSPACE, spec.name, args.Effective());
    fmp::io::AddInput(cspace.mutable_header(), "task", fmp::v1::ARTEFACT_KIND_TASK, path, task.proto);
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(cspace, fmp::io::Format::kBinary),
                                 /*binary=*/true);
    if (!args.quiet()) {
      char line[256];
      std::snprintf(line, sizeof line, "%s: %d slabs, %d prisms, %d items, %d C-edges, %.3f s\n", spec.name.c_str(),
                    cspace.slabs_size(), cspace.prisms_size(), cspace.items_size(), cspace.cedges_size(), seconds);
      std::cerr << line;
    }
    return 0;
  });
}
