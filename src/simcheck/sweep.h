// The property check of the evaluation by simulation: many seeded
// configurations that matter (near static features, within the uncertainty radius of a contact;
// on a plan's free arcs), commands along the contact's tangent, into it, along the arc's tangent
// and in random directions; each evaluated (Configuration-Evaluation, thesis 4.3.1) and checked
// in sampled worlds (simcheck.h). Shared by the ctest property test and bench/simcheck-sweep.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "simcheck/simcheck.h"

namespace fmp::simcheck {

struct FreeArc {
  planning::Configuration from, to;  // a plan's free arc, straight in (x, y, phi)
};

struct SweepOptions {
  int configurations = 100;
  int worlds = 20;            // worlds to judge per configuration (SimCheckOptions::max_draws caps the draws)
  std::uint64_t seed = 1;     // configuration i: DeriveSeed(seed, i); its worlds: DeriveSeed(seed, 1e6 + i)
  std::vector<FreeArc> arcs;  // when given, this fraction of the configurations lies on them
  double arc_fraction = 0.3;
  SimCheckOptions check;
};

struct SweepResult {
  int configurations = 0;
  long worlds = 0;                               // drawn
  long judged = 0;                               // realizable (SimulationCheck::judged)
  long goal_infeasible = 0;                      // ... of them with their goal not free or not a contact
  int short_of_target = 0;                       // configurations that judged fewer worlds than asked
  int by_label[3] = {0, 0, 0};                   // COMPLIANT, GUARDED, AMBIGUOUS
  int contradicted_by_label[3] = {0, 0, 0};      // configurations with a contradicting world
  long contact_worlds_judged_by[3] = {0, 0, 0};  // contact worlds by the label of the verdict judging them
  long kinds[5] = {0, 0, 0, 0, 0};               // worlds by WorldCheck::Kind
  long identified = 0, judged_force = 0;
  std::vector<std::string> contradictions;     // one line each: configuration, command, world, what
  std::vector<std::string> error_not_reduced;  // the same, for WorldCheck::error_disagreement
  long compliant_contact_worlds = 0;           // worlds whose contact a compliant situation of a promise covers
};

SweepResult Sweep(const io::TaskModel& task, const planning::Evaluator& ev, const SweepOptions& options);
std::string SweepText(const std::string& name, const SweepResult& r);

}  // namespace fmp::simcheck
