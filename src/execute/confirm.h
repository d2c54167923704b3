// The confirmation of a plan's promise by sampled execution (plan-synth --confirm): a FREE or
// GUARANTEED flag is a promise about every world the task's declaration allows (DESIGN.md section
// 6), made from the evaluation's model. Before plan-synth gives it, the plan's commands run in
// sampled worlds of that declaration, as execute runs them; a failure in any world means the model's
// verdict did not hold there, and the plan is written NON-GUARANTEED with the failure named.
#pragma once

#include <cstdint>
#include <string>

#include "plan.pb.h"

namespace fmp::execute {

struct ConfirmOptions {
  int worlds = 0;           // trials 0 .. worlds-1
  std::uint64_t seed = 0;   // execute --seed: trial k's world is TrialSeed(seed, k)
  int threads = 1;
};

// The plan's commands (motion::GenerateCommands) in options.worlds worlds at the plan's uncertainty
// scale, with Estimate-parameters, as `execute --trials N --seed S` runs them. Plans that are not
// FREE or GUARANTEED are not run (worlds 0). At most as many worlds as kDefaultMaxPeriods allows
// (execute's default budget) are run.
fmp::v1::Confirmation ConfirmPlan(const fmp::v1::Plan& plan, const std::string& path, const ConfirmOptions& options);

// Applies a confirmation to the plan: records it, and a FREE or GUARANTEED plan with a failed world
// becomes NON-GUARANTEED, its explanation naming the failure and how to replay it.
void ApplyConfirmation(const fmp::v1::Confirmation& confirmation, fmp::v1::Plan* plan);

}  // namespace fmp::execute
