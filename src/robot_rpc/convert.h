// sim's robot types to and from their Cap'n Proto messages (proto/robot.capnp), field by field:
// every number is a Float64 (or an integer of the same width), so a value crosses bit-exactly.
// Internal to robot_rpc: the only headers that include Cap'n Proto's generated code.
#pragma once

#include <array>

#include "robot.capnp.h"
#include "sim/trial_robot.h"

namespace fmp::robot_rpc {

namespace wire = ::fmp::rpc::v1;

void ToWire(const geometry::Pose& p, wire::Pose::Builder out);
geometry::Pose FromWire(wire::Pose::Reader in);
void ToWire(const std::array<double, 3>& v, wire::Vec3::Builder out);
std::array<double, 3> FromWire(wire::Vec3::Reader in);
void ToWire(const sim::Measured& m, wire::Measured::Builder out);
sim::Measured FromWire(wire::Measured::Reader in);
void ToWire(const sim::TrialSpec& s, wire::TrialSpec::Builder out);
sim::TrialSpec FromWire(wire::TrialSpec::Reader in);
void ToWire(const sim::TrialWorld& w, wire::TrialWorld::Builder out);
sim::TrialWorld FromWire(wire::TrialWorld::Reader in);
void ToWire(const sim::Truth& t, wire::Truth::Builder out);
sim::Truth FromWire(wire::Truth::Reader in);
void ToWire(const sim::PeriodCommand& c, wire::PeriodCommand::Builder out);
sim::PeriodCommand FromWire(wire::PeriodCommand::Reader in);

}  // namespace fmp::robot_rpc

#include <capnp/message.h>
#include <kj/exception.h>

#include <string>

#include "robot_rpc/limits.h"

namespace fmp::robot_rpc {

// A kj exception's description for a message: "::bind(sockfd, &addr.generic, addrlen): Address
// already in use; toString() = 127.0.0.1:5" becomes "bind: Address already in use"; a failed DNS
// lookup keeps its reason.
std::string BriefDescription(const kj::Exception& e);

// What either side accepts of a message (limits.h).
inline capnp::ReaderOptions ReaderLimits() {
  capnp::ReaderOptions options;
  options.traversalLimitInWords = kMaxMessageWords;
  options.nestingLimit = 16;
  return options;
}

}  // namespace fmp::robot_rpc
