#include "robot_rpc/convert.h"

#include <regex>

namespace fmp::robot_rpc {

namespace {

wire::WorldStatus ToWire(sim::WorldStatus s) {
  switch (s) {
    case sim::WorldStatus::kFeasible:
      return wire::WorldStatus::FEASIBLE;
    case sim::WorldStatus::kShapeInvalid:
      return wire::WorldStatus::SHAPE_INVALID;
    case sim::WorldStatus::kGoalNotFree:
      return wire::WorldStatus::GOAL_NOT_FREE;
    case sim::WorldStatus::kGoalNotContact:
      return wire::WorldStatus::GOAL_NOT_CONTACT;
  }
  return wire::WorldStatus::FEASIBLE;
}

sim::WorldStatus FromWire(wire::WorldStatus s) {
  switch (s) {
    case wire::WorldStatus::FEASIBLE:
      return sim::WorldStatus::kFeasible;
    case wire::WorldStatus::SHAPE_INVALID:
      return sim::WorldStatus::kShapeInvalid;
    case wire::WorldStatus::GOAL_NOT_FREE:
      return sim::WorldStatus::kGoalNotFree;
    case wire::WorldStatus::GOAL_NOT_CONTACT:
      return sim::WorldStatus::kGoalNotContact;
  }
  // An enumerant of a newer protocol: the world cannot be run by this client.
  return sim::WorldStatus::kShapeInvalid;
}

}  // namespace

void ToWire(const geometry::Pose& p, wire::Pose::Builder out) {
  out.setX(p.x);
  out.setY(p.y);
  out.setPhiRad(p.phi_rad);
}

geometry::Pose FromWire(wire::Pose::Reader in) { return {in.getX(), in.getY(), in.getPhiRad()}; }

void ToWire(const std::array<double, 3>& v, wire::Vec3::Builder out) {
  out.setA(v[0]);
  out.setB(v[1]);
  out.setC(v[2]);
}

std::array<double, 3> FromWire(wire::Vec3::Reader in) { return {in.getA(), in.getB(), in.getC()}; }

void ToWire(const sim::Measured& m, wire::Measured::Builder out) {
  out.setTS(m.t_s);
  ToWire(m.config, out.initConfig());
  ToWire(m.force, out.initForce());
}

sim::Measured FromWire(wire::Measured::Reader in) {
  sim::Measured m;
  m.t_s = in.getTS();
  m.config = FromWire(in.getConfig());
  m.force = FromWire(in.getForce());
  return m;
}

void ToWire(const sim::TrialSpec& s, wire::TrialSpec::Builder out) {
  out.setWorldSeed(s.world_seed);
  out.setNominal(s.nominal);
  out.setShapeErrors(s.shape_errors);
  ToWire(s.real_start, out.initRealStart());
}

sim::TrialSpec FromWire(wire::TrialSpec::Reader in) {
  sim::TrialSpec s;
  s.world_seed = in.getWorldSeed();
  s.nominal = in.getNominal();
  s.shape_errors = in.getShapeErrors();
  s.real_start = FromWire(in.getRealStart());
  return s;
}

void ToWire(const sim::TrialWorld& w, wire::TrialWorld::Builder out) {
  out.setStatus(ToWire(w.status));
  out.setStatusDetail(w.status_detail);
  ToWire(w.goal, out.initGoal());
  out.setGoalInContact(w.goal_in_contact);
  out.setPeriodS(w.period_s);
  out.setGoalCarried(w.goal_carried);
}

sim::TrialWorld FromWire(wire::TrialWorld::Reader in) {
  sim::TrialWorld w;
  w.status = FromWire(in.getStatus());
  w.status_detail = in.getStatusDetail();
  w.goal = FromWire(in.getGoal());
  w.goal_in_contact = in.getGoalInContact();
  w.period_s = in.getPeriodS();
  w.goal_carried = in.getGoalCarried();
  return w;
}

void ToWire(const sim::Truth& t, wire::Truth::Builder out) {
  ToWire(t.real, out.initReal());
  out.setContactForceN(t.contact_force_n);
  out.setContactTorqueNmm(t.contact_torque_nmm);
  out.setMaxDepthMm(t.max_depth_mm);
  out.setContacts(t.contacts);
  out.setGoalContactsHeld(t.goal_contacts_held);
  out.setReactionFxN(t.reaction[0]);
  out.setReactionFyN(t.reaction[1]);
  out.setReactionTauNmm(t.reaction[2]);
}

sim::Truth FromWire(wire::Truth::Reader in) {
  sim::Truth t;
  t.real = FromWire(in.getReal());
  t.contact_force_n = in.getContactForceN();
  t.contact_torque_nmm = in.getContactTorqueNmm();
  t.max_depth_mm = in.getMaxDepthMm();
  t.contacts = in.getContacts();
  t.goal_contacts_held = in.getGoalContactsHeld();
  t.reaction = {in.getReactionFxN(), in.getReactionFyN(), in.getReactionTauNmm()};
  return t;
}

void ToWire(const sim::PeriodCommand& c, wire::PeriodCommand::Builder out) {
  ToWire(c.velocity, out.initVelocity());
  ToWire(c.damping, out.initDamping());
}

sim::PeriodCommand FromWire(wire::PeriodCommand::Reader in) {
  return {FromWire(in.getVelocity()), FromWire(in.getDamping())};
}

std::string BriefDescription(const kj::Exception& e) {
  std::string text = e.getDescription().cStr();
  std::string reason;
  static const std::string kGai = "gai_strerror(status) = ";
  std::size_t gai = text.find(kGai);
  if (gai != std::string::npos) reason = text.substr(gai + kGai.size());
  std::size_t cut = text.find("; ");
  if (cut != std::string::npos) text = text.substr(0, cut);
  static const std::regex kSyscall(R"((?:::)?(\w+)\([^)]*\): )");
  text = std::regex_replace(text, kSyscall, "$1: ");
  if (!reason.empty()) text += " (" + reason + ")";
  return text;
}

}  // namespace fmp::robot_rpc
