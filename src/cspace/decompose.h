// cspace-build's algorithm: the exact cell decomposition of the configuration space of a task
// into slabs of C-prisms and C-items with their adjacency (DESIGN.md section 2).
#pragma once

#include <vector>

#include "cspace.pb.h"
#include "io/task.h"

namespace fmp::cspace {

// Work budgets (cspace-build options, docs/TASKS.md "Work budgets"): a task beyond one is refused with
// exit 2 and a message naming the option, instead of running for minutes into bad_alloc.
// Defaults: a few tens of seconds and at most a few hundred MB on the benchmark machine
// (docs/BENCHMARKS.md, "Scaling and budgets"). <= 0: no limit.
constexpr long kDefaultMaxTriples = 20000000;
constexpr long kDefaultMaxSlabWork = 5000000;
constexpr long kDefaultMaxPrisms = 2000000;

struct BuildOptions {
  bool verbose = false;
  bool progress = false;  // a progress line on stderr (the tool sets it when stderr is a terminal)
  long max_triples = kDefaultMaxTriples;
  long max_slab_work = kDefaultMaxSlabWork;
  long max_prisms = kDefaultMaxPrisms;
  // Probe the structure near every slab end with an exact slice, and within kRoundingBand of a
  // parallel orientation with kBandProbes slices under an exact rotation (an assertion: a change
  // found counts in bisection_orientations), not only where the equations do not decide
  // (ProbeEnd, ProbePoint, VerifyBand in decompose.cc). Off by default: 2 to 6 exact slices more
  // per slab; on in ctest's soundness and invariance checks and in the benchmark's check run.
  bool verify_slabs = false;
};

// Builds the decomposition. The result has no header (the tool adds it).
fmp::v1::CSpace BuildCSpace(const io::TaskModel& task, const BuildOptions& options = {});

}  // namespace fmp::cspace
