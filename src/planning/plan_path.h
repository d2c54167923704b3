// Configurations along the arcs of a plan, at most a given distance apart in q (cspace-query
// path): `free <arc> <x> <y> <phi>` or `contact <arc> <x> <y> <phi>`, %.17g, phi in rad.
#pragma once

#include <string>

#include "plan.pb.h"

namespace fmp::planning {

std::string PlanPathText(const fmp::v1::Plan& plan, double step_mm, const std::string& path);

}  // namespace fmp::planning
