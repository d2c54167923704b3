// The human-readable summary task-check prints for a valid task.
#pragma once

#include <string>

#include "io/task.h"

namespace fmp::io {

std::string TaskSummary(const TaskModel& task);

}  // namespace fmp::io
