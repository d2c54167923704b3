#include "io/task.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "plan.pb.h"

namespace fmp::io {
namespace {

TEST(RequireFinite, AcceptsFiniteNumbers) {
  fmp::v1::Plan plan;
  plan.add_arcs()->set_cost(1.5);
  plan.set_cost(1.5);
  EXPECT_EQ(NonFiniteField(plan), "");
  EXPECT_NO_THROW(RequireFinite(plan, "plan-synth", "t.txtpb"));
}

TEST(RequireFinite, NamesTheStageAndTheNestedField) {
  fmp::v1::Plan plan;
  plan.add_arcs()->set_cost(1.5);
  plan.add_arcs()->mutable_to()->set_y(NAN);
  EXPECT_EQ(NonFiniteField(plan), "field 'arcs[1].to.y' is nan");
  try {
    RequireFinite(plan, "plan-synth", "t.txtpb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kInternal);
    EXPECT_EQ(e.file(), "t.txtpb");
    EXPECT_NE(std::string(e.what()).find("plan-synth produced a non-finite number: field 'arcs[1].to.y' is nan"),
              std::string::npos)
        << e.what();
  }
}

TEST(RequireFinite, FindsMinusInfinity) {
  fmp::v1::Plan plan;
  plan.set_cost(-INFINITY);
  EXPECT_EQ(NonFiniteField(plan), "field 'cost' is -inf");
}

}  // namespace
}  // namespace fmp::io
