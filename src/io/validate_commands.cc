// The structural validator of a commands artefact (proto/commands.proto): every motion with a
// type, the C-edges its cell has, 0..2 kept contacts, positive speed, force and TCC bounds, and its
// plan arc in order. See io/validate.h.
#include <string>

#include "common/error.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckCount;
using internal::Violation;

namespace {

int ExpectedCEdges(const fmp::v1::Motion& m) {
  if (m.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE) return 1;
  return m.space() == fmp::v1::PlanArc::SPACE_FREE ? 3 : 2;
}

void ValidateMotion(const fmp::v1::Motion& m, int i, const std::string& path) {
  const std::string where = "motion " + std::to_string(i);
  if (m.type() == fmp::v1::Motion::TYPE_UNSPECIFIED) Violation(path, where, "type is unspecified");
  if (m.space() == fmp::v1::PlanArc::SPACE_UNSPECIFIED) Violation(path, where, "space is unspecified");
  if (m.kind() == fmp::v1::Arc::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
  if (m.plan_arc() != i) Violation(path, where, "plan_arc is " + std::to_string(m.plan_arc()) + ", expected " + std::to_string(i));
  CheckCount(path, where, "cedges", m.cedges_size(), ExpectedCEdges(m));
  if (m.kept_contacts_size() > 2) Violation(path, where, "kept_contacts has " + std::to_string(m.kept_contacts_size()) + " entries, at most 2");
  if (!(m.speed_mm_s() > 0)) Violation(path, where, "speed_mm_s is " + Num(m.speed_mm_s()) + ", not > 0");
  if (!(m.desired_force_n() > 0)) Violation(path, where, "desired_force_n is " + Num(m.desired_force_n()) + ", not > 0");
  if (!(m.tcc().radius_mm() > 0)) Violation(path, where, "tcc.radius_mm is " + Num(m.tcc().radius_mm()) + ", not > 0");
  if (!(m.tcc().half_height_rad() > 0))
    Violation(path, where, "tcc.half_height_rad is " + Num(m.tcc().half_height_rad()) + ", not > 0");
  if (!(m.tcf().min_force_n() > 0)) Violation(path, where, "tcf.min_force_n is " + Num(m.tcf().min_force_n()) + ", not > 0");
  auto check = [&](const google::protobuf::RepeatedPtrField<fmp::v1::WatchedContact>& w, const std::string& field) {
    for (const auto& c : w)
      if (c.contact() < 0) Violation(path, where, field + " names contact " + std::to_string(c.contact()));
  };
  check(m.kept_contacts(), "kept_contacts");
  check(m.watched_contacts(), "watched_contacts");
  check(m.start_contacts(), "start_contacts");
  check(m.tcc().goal_contacts(), "tcc.goal_contacts");
  check(m.tcf().expected_contacts(), "tcf.expected_contacts");
}

}  // namespace

void ValidateCommands(const fmp::v1::Commands& commands, const std::string& path) {
  if (commands.flag() == fmp::v1::PLAN_FLAG_UNSPECIFIED) Violation(path, "", "flag is unspecified");
  if (!(commands.rho_mm_per_rad() > 0))
    Violation(path, "", "rho_mm_per_rad is " + Num(commands.rho_mm_per_rad()) + ", not > 0");
  CheckCount(path, "", "damping", commands.damping_size(), 3);
  for (double b : commands.damping())
    if (!(b > 0)) Violation(path, "", "damping holds " + Num(b) + ", not > 0");
  if (!(commands.control_period_s() > 0))
    Violation(path, "", "control_period_s is " + Num(commands.control_period_s()) + ", not > 0");
  if (!(commands.mu() >= 0)) Violation(path, "", "mu is " + Num(commands.mu()) + ", not >= 0");
  for (int i = 0; i < commands.motions_size(); ++i) ValidateMotion(commands.motions(i), i, path);
}

}  // namespace fmp::io
