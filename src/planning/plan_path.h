// Configurations along the arcs of a plan, at most a given distance apart in q (cspace-query
// path): `free <arc> <x> <y> <phi>` or `contact <arc> <x> <y> <phi>`, %.17g, phi in rad.
#pragma once

#include <string>

#include "graph/arcs.h"
#include "plan.pb.h"

namespace fmp::planning {

// The arc of a plan in its cell's coordinates, evaluable with graph::AtArc.
graph::CellArc CellArcOf(const fmp::v1::PlanArc& arc);

std::string PlanPathText(const fmp::v1::Plan& plan, double step_mm, const std::string& path);

}  // namespace fmp::planning
