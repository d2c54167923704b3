// cspace-build's algorithm: the exact cell decomposition of the configuration space of a task
// into slabs of C-prisms and C-items with their adjacency (DESIGN.md section 2).
#pragma once

#include <vector>

#include "cspace.pb.h"
#include "io/task.h"

namespace fmp::cspace {

struct BuildOptions {
  bool verbose = false;
};

// Builds the decomposition. The result has no header (the tool adds it).
fmp::v1::CSpace BuildCSpace(const io::TaskModel& task, const BuildOptions& options = {});

}  // namespace fmp::cspace
