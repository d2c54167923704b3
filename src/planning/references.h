// What a plan's and a commands artefact's arcs refer to, checked against the contact model of the
// task they embed (the structural validators, io/validate.h, cannot: they have no model): every
// contact index within the model's contacts, every C-edge fitting its contacts
// (cspace::CEdgeMismatch), every arc's recorded configurations at its ends those its C-edges and
// cell points give (graph::AtArc), and within the task's workspace and phi range. A resealed hand
// edit that names another contact, moves a C-edge's vertex, or sets a configuration elsewhere is
// refused here (kDataError naming the first violation) instead of reaching a stage's arithmetic.
#pragma once

#include <string>

#include "commands.pb.h"
#include "cspace/model.h"
#include "plan.pb.h"

namespace fmp::planning {

// Configurations an artefact records lie within the task's workspace and phi range to this slack,
// relative to 1 + the task's scale S (mm) and in rad: the rounding of a point computed on a
// workspace bound.
constexpr double kWorkspaceSlackRelative = 1e-6;
constexpr double kPhiRangeSlackRad = 1e-6;
// An arc's recorded end configuration matches the one its cell gives (graph::AtArc, which made it)
// to this distance, relative to 1 + S (mm; rad for phi): the same computation gives the same
// doubles, the slack is for another build's rounding.
constexpr double kEndMatchRelative = 1e-9;

void CheckPlanReferences(const fmp::v1::Plan& plan, const std::string& path, const cspace::Model& model);
void CheckCommandsReferences(const fmp::v1::Commands& commands, const std::string& path, const cspace::Model& model);

}  // namespace fmp::planning
