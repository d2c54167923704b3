// The client adapter (docs/ROBOT-RPC.md): a sim::TrialRobot whose robot is a server across a
// socket (robot-sim, or a driver for a real robot implementing proto/robot.capnp). execute drives
// it through the same interface as the in-process robot:
//
//   auto factory = robot_rpc::RemoteRobotFactory(args.Get("robot"), task);
//
// (or, by hand: [=] { return robot_rpc::Connect(address, digest, period); }).
//
// Every failure is an fmp::Error whose file is the address:
//   kUsage           the address does not parse (address.h);
//   kIoError         cannot connect; the server closed the connection (killed); or it stopped
//                    answering: a call unanswered for kCallTimeoutPeriods control periods;
//   kLineageMismatch the server serves another task (its digest differs from task_digest);
//   kWrongKind       the server speaks another protocol version (proto/robot.capnp);
//   kDataError       the server serves another control period, or refused a call (a call before
//                    the first Reset, a non-finite velocity): the message is the server's.
// After a call timed out or the connection was lost the robot is unusable: every later call
// repeats that error. A refused call leaves it usable.
//
// Each call is one request and its reply on the robot's own connection (message_socket.h), made
// by the calling thread itself: blocking system calls, no event loop, no thread of its own. A
// robot is used by one thread at a time (the executor's factory gives each worker thread its
// own); any number of them may exist.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "common/error.h"
#include "io/task.h"
#include "sim/trial_robot.h"

namespace fmp::robot_rpc {

struct ConnectOptions {
  // A call unanswered for this long means the server stopped answering, s; 0: kCallTimeoutPeriods
  // control periods (limits.h).
  double call_timeout_s = 0;
  // Connecting and the handshake, s; 0: kConnectTimeoutS.
  double connect_timeout_s = 0;
  // Reset (a real robot moves to the start), s; 0: kResetTimeoutS.
  double reset_timeout_s = 0;
  // On a Unix socket to a server that offers it (robot-sim), move the messages into the shared
  // lane (docs/ROBOT-RPC.md "The shared lane"); false: the socket only.
  bool shared_lane = true;
  // With the lane, pin the connecting thread to one CPU (round robin over its allowed ones) and
  // have the server's thread of the connection run on the same one; the thread's affinity is
  // restored when the robot is destroyed on it.
  bool pin_cpu = true;
};

class RemoteTrialRobot : public sim::TrialRobot {
 public:
  // Connects and shakes hands (naming the task by its lineage digest and the control period).
  RemoteTrialRobot(const std::string& address, const std::string& task_digest, double period_s,
                   const ConnectOptions& options = {});
  ~RemoteTrialRobot() override;
  RemoteTrialRobot(const RemoteTrialRobot&) = delete;
  RemoteTrialRobot& operator=(const RemoteTrialRobot&) = delete;

  double period_s() const override { return period_s_; }
  sim::Measured Read() override;
  void Command(const sim::PeriodCommand& command) override;
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override;
  sim::Truth truth() override;
  // Command, then Read, then truth, in one round trip (the control loop's).
  sim::StepResult Step(const sim::PeriodCommand& command) override;

  const std::string& address() const { return address_; }
  // Whether the messages go through the shared lane (else the socket).
  bool shared_lane() const;
  double call_timeout_s() const { return call_timeout_s_; }
  // The server's answer to the handshake: its version, task digest and period.
  const std::string& server_task_digest() const { return server_digest_; }

 private:
  struct Link;
  // Sends the request fill(request) builds, waits up to timeout_s for its reply, checks it is
  // the member expected_reply (a wire::Reply::Which) or `refused`, and returns take(reply).
  template <typename Fill, typename Take>
  auto Call(const char* method, double timeout_s, unsigned expected_reply, Fill&& fill, Take&& take);
  void OpenLane(double timeout_s, bool pin);
  [[noreturn]] void Fail(const char* method, double timeout_s, const std::string& description, bool timed_out,
                         bool disconnected);

  std::string address_;
  double period_s_;
  double call_timeout_s_;
  double reset_timeout_s_;
  std::string server_digest_;
  std::string broken_;  // the first failure, repeated by every later call
  ExitCode broken_code_ = ExitCode::kOk;
  std::unique_ptr<Link> link_;
};

// A RemoteTrialRobot as the executor's factory wants it.
std::unique_ptr<sim::TrialRobot> Connect(const std::string& address, const std::string& task_digest, double period_s,
                                         const ConnectOptions& options = {});

// The executor's robot factory for a server at address serving task: parses the address at once
// (a usage error for a bad one), and each call connects a robot of its own (a world of its own on
// the server), naming the task by robot_rpc::TaskDigest and its period by robot_rpc::TaskPeriod.
using RobotFactory = std::function<std::unique_ptr<sim::TrialRobot>()>;
RobotFactory RemoteRobotFactory(const std::string& address, const io::TaskModel& task,
                                const ConnectOptions& options = {});

}  // namespace fmp::robot_rpc
