#include "io/task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "common/error.h"
#include "io/artefact.h"
#include "io/task_ranges.h"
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

std::string Source(const std::string& rel) { return std::string(FMP_SOURCE_DIR) + "/" + rel; }

// The message of the kDataError (or usage error) fn throws, "" when it throws none.
template <typename F>
std::string Refusal(F fn, ExitCode expected = ExitCode::kDataError) {
  try {
    fn();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), expected) << e.what();
    return e.what();
  }
  return "";
}

// peg-in-hole by hand: the block spans x [-60, 60], y [-40, 0], the workspace x [-50, 50], y [-20,
// 60]: the box [-60, 60] x [-40, 60], diagonal sqrt(120^2 + 100^2); the peg's farthest vertex is
// sqrt(10^2 + 20^2) from its reference point.
TEST(TaskRanges, TheSizeOfPegInHole) {
  const TaskModel t = LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  EXPECT_DOUBLE_EQ(t.size_mm, std::sqrt(120.0 * 120 + 100 * 100) + 2 * std::sqrt(500.0));
  EXPECT_DOUBLE_EQ(TaskSizeMm(t), t.size_mm);
}

// The largest scale of peg-in-hole's declaration is the size over eps_s (5 mm, the largest length
// relative to its limit): just below it no bound leaves its range, just above eps_s does.
TEST(TaskRanges, TheScaledUncertaintyStaysInTheRanges) {
  const TaskModel t = LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  const double k = t.size_mm / 5;
  EXPECT_FALSE(UncertaintyBeyondRange(t, k * (1 - 1e-9)).has_value());
  const auto v = UncertaintyBeyondRange(t, k * (1 + 1e-9));
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->field, "uncertainty.eps_s_mm");
  EXPECT_EQ(v->unit, " mm");
  EXPECT_EQ(Refusal([&] { CheckUncertaintyScale(t, 1e8, "--uncertainty-scale"); }, ExitCode::kUsage),
            "option --uncertainty-scale 1e+08 makes field 'uncertainty.eps_pr_mm' of the task 1e+07 mm; it must be at "
            "most 200.926 mm (the task's size: an uncertainty beyond the whole task bounds nothing)");
  // eps_phir is 0.1 deg: 901 times that is beyond a quarter turn, in the unit it is written in.
  TaskModel small = t;
  small.eps_pr_mm = small.eps_s_mm = small.eps_m_mm = 0;
  const auto phir = UncertaintyBeyondRange(small, 901);
  ASSERT_TRUE(phir.has_value());
  EXPECT_EQ(phir->field, "uncertainty.eps_phir_deg");
  EXPECT_DOUBLE_EQ(phir->value, 90.1);
}

TEST(TaskRanges, EachControlValueNamesItsFieldAndLimit) {
  fmp::v1::Task proto;
  ReadArtefact(Source("samples/peg-in-hole/task.txtpb"), fmp::v1::ARTEFACT_KIND_TASK, &proto);
  EXPECT_EQ(Refusal([&] { ValidateTask(proto, "t.txtpb"); }), "");
  auto refusal = [&](const std::function<void(fmp::v1::Control*)>& edit) {
    fmp::v1::Task p = proto;
    edit(p.mutable_control());
    return Refusal([&] { ValidateTask(p, "t.txtpb"); });
  };
  EXPECT_EQ(refusal([](fmp::v1::Control* c) { c->set_control_period_s(2e-5); }),
            "fields 'control.nominal_speed_mm_s' (5 mm/s) and 'control.control_period_s' (2e-05 s): a motion across "
            "the task's size (200.926 mm) takes 2.00926e+06 control periods, more than 1e+06; raise the speed or the "
            "period");
  EXPECT_EQ(refusal([](fmp::v1::Control* c) { c->clear_nominal_speed_mm_s(), c->set_control_period_s(2e-5); }),
            "field 'control.control_period_s' (2e-05 s) at the default speed of 5 mm/s: a motion across the task's "
            "size (200.926 mm) takes 2.00926e+06 control periods, more than 1e+06; raise the speed or the period");
  EXPECT_EQ(refusal([](fmp::v1::Control* c) { c->set_control_period_s(5e-5); }), "");
  EXPECT_EQ(refusal([](fmp::v1::Control* c) { c->set_damping(2, 1e4); }),
            "field 'control.damping[2]' is 10000 N*s/mm; it must be in [0.001, 1000] N*s/mm (the accommodation of a 5 "
            "N force between 5e-3 and 5e3 mm/s)");
  EXPECT_EQ(refusal([](fmp::v1::Control* c) { c->set_desired_force_n(1e-4); }),
            "field 'control.desired_force_n' is 0.0001 N; it must be 0 (the default) or in [0.001, 10000] N (from a "
            "millinewton to 10 kN)");
  EXPECT_EQ(refusal([](fmp::v1::Control* c) { c->set_desired_force_n(0); }), "");
}

}  // namespace
}  // namespace fmp::io
