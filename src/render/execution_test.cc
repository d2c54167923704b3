#include "render/execution.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace fmp::render {
namespace {

// Every outcome of proto/trace.proto has a class of its own (a new outcome must get one: it would
// otherwise be drawn as "unspecified").
TEST(OutcomeClass, EveryOutcomeHasItsOwnClass) {
  const auto* e = fmp::v1::TrialOutcome_descriptor();
  std::set<std::string> seen;
  for (int i = 0; i < e->value_count(); ++i) {
    const auto outcome = static_cast<fmp::v1::TrialOutcome>(e->value(i)->number());
    const std::string c = OutcomeClass(outcome);
    if (outcome == fmp::v1::TRIAL_OUTCOME_UNSPECIFIED) {
      EXPECT_EQ(c, "unspecified");
      continue;
    }
    EXPECT_NE(c, "unspecified") << e->value(i)->name();
    EXPECT_TRUE(seen.insert(c).second) << e->value(i)->name() << " shares the class " << c;
  }
  EXPECT_EQ(OutcomeClass(fmp::v1::TRIAL_OUTCOME_OFF_GOAL), "off-goal");
  EXPECT_EQ(OutcomeClass(fmp::v1::TRIAL_OUTCOME_LEFT_WORKSPACE), "left-workspace");
}

}  // namespace
}  // namespace fmp::render
