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

// (The slacks of these checks: planning/tolerances.h.)
void CheckPlanReferences(const fmp::v1::Plan& plan, const std::string& path, const cspace::Model& model);
void CheckCommandsReferences(const fmp::v1::Commands& commands, const std::string& path, const cspace::Model& model);

}  // namespace fmp::planning
