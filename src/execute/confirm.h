// The confirmation of a plan's promise by sampled execution (plan-synth --confirm): a FREE or
// GUARANTEED flag is a promise about every world the task's declaration allows (DESIGN.md section
// 6), made from the evaluation's model. Before plan-synth gives it, the plan's commands run in
// sampled worlds of that declaration, as execute runs them; a failure in any world means the model's
// verdict did not hold there, and the plan is written NON-GUARANTEED with the failure named.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "cspace/query.h"
#include "graph.pb.h"
#include "io/task.h"
#include "plan.pb.h"
#include "planning/evaluation.h"
#include "planning/synthesis.h"

namespace fmp::execute {

// The defaults are plan-synth's (--confirm, --confirm-seed, --confirm-max-periods, --confirm-rounds).
struct ConfirmOptions {
  int worlds = 100;        // trials 0 .. worlds-1 (0: no confirmation)
  std::uint64_t seed = 2;  // execute --seed: trial k's world is TrialSeed(seed, k)
  int threads = 2;
  // The control periods all worlds together may take at most (their budgets, BoundTrial): fewer
  // worlds are run where N would take more, none where one would (plan-synth --confirm-max-periods).
  double max_periods = 1e7;
  int rounds = 4;  // ConfirmedPathSynthesis: syntheses at most
};

// The plan's commands (motion::GenerateCommands) in options.worlds worlds at the plan's uncertainty
// scale, with Estimate-parameters, as `execute --trials N --seed S` runs them. Plans that are not
// FREE or GUARANTEED are not run (worlds 0). At most as many worlds as options.max_periods allows
// are run (possibly none: the confirmation then says so and the flag stays the model's).
// any_flag: a NON-GUARANTEED plan is run as well (its success measured, nothing promised).
fmp::v1::Confirmation ConfirmPlan(const fmp::v1::Plan& plan, const std::string& path, const ConfirmOptions& options,
                                  bool any_flag = false);

// Applies a confirmation to the plan: records it, and a FREE or GUARANTEED plan with a failed world
// becomes NON-GUARANTEED, its explanation naming the failure and how to replay it.
void ApplyConfirmation(const fmp::v1::Confirmation& confirmation, fmp::v1::Plan* plan);

// Path-Synthesis (thesis 4.3.2) with the confirmation: a FREE or GUARANTEED plan runs in
// options.worlds sampled worlds; where a world fails, the plan arc most failures started on is
// rejected (SynthesisOptions::rejected) and the synthesis runs again, at most options.rounds times.
// The answer is the first plan that held in every world, or else the one that held in most (the
// earliest among equals; the path without patches too, Find-Patches off, where it did better),
// with its confirmation (ApplyConfirmation: NON-GUARANTEED), the rounds made and the arcs they
// rejected. `stage`, when given, is told each stage (plan-synth's status line). task_path names the
// task in the commands' messages.
fmp::v1::Plan ConfirmedPathSynthesis(const io::TaskModel& task, const cspace::CSpaceIndex& index,
                                     const fmp::v1::Graph& graph, const planning::Evaluator& ev,
                                     planning::SynthesisOptions synthesis, const ConfirmOptions& options,
                                     const std::string& task_path, planning::SynthesisStats* stats = nullptr,
                                     const std::function<void(const std::string&)>& stage = {});

}  // namespace fmp::execute
