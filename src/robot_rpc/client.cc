#include "robot_rpc/client.h"

#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "common/error.h"
#include "robot_rpc/address.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"
#include "robot_rpc/message_socket.h"
#include "robot_rpc/server.h"

namespace fmp::robot_rpc {

// The connection: its socket, and the CPU affinity its thread had before the lane pinned it.
struct RemoteTrialRobot::Link {
  explicit Link(int fd) : socket(fd) {}
  ~Link() {
    if (pinned && std::this_thread::get_id() == pinned_thread) sched_setaffinity(0, sizeof before, &before);
  }
  MessageSocket socket;
  bool pinned = false;
  std::thread::id pinned_thread;
  cpu_set_t before{};
};

namespace {

// Checks the server's answer to the handshake against what the client executes.
void CheckServer(const std::string& address, wire::ServerInfo::Reader server, const std::string& task_digest,
                 double period_s) {
  if (server.getVersion() != wire::PROTOCOL_VERSION)
    throw Error(ExitCode::kWrongKind, address,
                "the robot speaks protocol version " + std::to_string(server.getVersion()) + ", this build speaks " +
                    std::to_string(wire::PROTOCOL_VERSION) + " (proto/robot.capnp)");
  std::string digest = server.getTaskDigest().cStr();
  if (digest != task_digest)
    throw Error(
        ExitCode::kLineageMismatch, address,
        "the robot serves another task: its task digest is " + digest + ", the task executed here has " + task_digest);
  if (server.getPeriodS() != period_s)
    throw Error(
        ExitCode::kDataError, address,
        "the robot's control period is " + Num(server.getPeriodS()) + " s, the task's is " + Num(period_s) + " s");
}

// Sends the handshake and reads the answer's ServerInfo; the failures as "no handshake with the
// robot: ..." (kIoError), an answer that is not a ServerInfo as another protocol (kWrongKind).
// Returns whether the server offers the shared lane.
bool Handshake(MessageSocket& socket, const std::string& address, const std::string& task_digest, double period_s,
               double timeout_s, std::string& server_digest) {
  auto fail = [&](const std::string& why) {
    return Error(ExitCode::kIoError, address, "no handshake with the robot: " + why);
  };
  OutMessage out;
  auto request = out.builder().initRoot<wire::Request>().initHandshake();
  request.setVersion(wire::PROTOCOL_VERSION);
  request.setTaskDigest(task_digest);
  request.setPeriodS(period_s);
  MessageSocket::Got got;
  try {
    socket.Send(out.builder());
    got = socket.Receive(timeout_s);
  } catch (const LinkError& e) {
    throw fail(e.what());
  }
  if (got == MessageSocket::Got::kTimedOut) throw fail("no answer within " + Num(timeout_s) + " s");
  if (got == MessageSocket::Got::kClosed) throw fail("the robot closed the connection");
  try {
    auto reply = socket.message().getRoot<wire::Reply>();
    if (reply.which() != wire::Reply::SERVER)
      throw Error(ExitCode::kWrongKind, address,
                  "the robot's answer to the handshake is not protocol version " +
                      std::to_string(wire::PROTOCOL_VERSION) + "'s (proto/robot.capnp): reply member " +
                      std::to_string(static_cast<unsigned>(reply.which())));
    server_digest = reply.getServer().getTaskDigest().cStr();
    CheckServer(address, reply.getServer(), task_digest, period_s);
    return reply.getServer().getSharedLane();
  } catch (const kj::Exception& e) {
    throw Error(ExitCode::kWrongKind, address,
                "the robot's answer to the handshake is not a message of protocol version " +
                    std::to_string(wire::PROTOCOL_VERSION) + ": " + BriefDescription(e));
  }
}

// The next CPU of the calling thread's allowed ones, round robin over the process's robots (two
// worker threads of execute: two CPUs), or -1.
int NextCpu(const cpu_set_t& allowed) {
  static std::atomic<unsigned> next{0};
  const int count = CPU_COUNT(&allowed);
  if (count <= 0) return -1;
  const unsigned k = next.fetch_add(1) % static_cast<unsigned>(count);
  for (int cpu = 0, seen = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &allowed) && seen++ == static_cast<int>(k)) return cpu;
  return -1;
}

}  // namespace

// The shared lane (docs/ROBOT-RPC.md "The shared lane"): the client makes the lane's memory, pins
// its thread to one CPU and passes both with Request.lane; once the server has taken it, both
// sides' messages go through it. Without a memfd the connection stays on the socket, unpinned;
// an answer other than `lane` leaves it on the socket too (robot-sim refuses only requests it
// cannot take and then closes the connection, which the next call reports).
void RemoteTrialRobot::OpenLane(double timeout_s, bool pin) {
  Link& link = *link_;
  const int memfd = CreateLaneMemory();
  if (memfd < 0) return;
  int cpu = -1;
  if (pin && sched_getaffinity(0, sizeof link.before, &link.before) == 0 && (cpu = NextCpu(link.before)) >= 0) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    if (sched_setaffinity(0, sizeof one, &one) == 0) {
      link.pinned = true;
      link.pinned_thread = std::this_thread::get_id();
    } else {
      cpu = -1;
    }
  }
  bool taken = false;
  try {
    OutMessage out;
    out.builder().initRoot<wire::Request>().initLane().setCpu(cpu);
    link.socket.Send(out.builder(), memfd);
    const MessageSocket::Got got = link.socket.Receive(timeout_s);
    if (got == MessageSocket::Got::kTimedOut) throw LinkError("no answer within " + Num(timeout_s) + " s", false);
    if (got == MessageSocket::Got::kClosed) throw LinkError("the robot closed the connection", true);
    taken = link.socket.message().getRoot<wire::Reply>().which() == wire::Reply::LANE;
    if (taken) link.socket.AttachLane(memfd, /*client=*/true, link.pinned ? cpu : -1);
  } catch (const LinkError& e) {
    close(memfd);
    throw Error(ExitCode::kIoError, address_, "no shared lane with the robot: " + std::string(e.what()));
  } catch (const kj::Exception& e) {
    close(memfd);
    throw Error(ExitCode::kIoError, address_, "no shared lane with the robot: " + BriefDescription(e));
  }
  close(memfd);  // the mapping stays
}

RemoteTrialRobot::RemoteTrialRobot(const std::string& address, const std::string& task_digest, double period_s,
                                   const ConnectOptions& options)
    : address_(address),
      period_s_(period_s),
      call_timeout_s_(options.call_timeout_s > 0 ? options.call_timeout_s : kCallTimeoutPeriods * period_s),
      reset_timeout_s_(options.reset_timeout_s > 0 ? options.reset_timeout_s : kResetTimeoutS) {
  Address parsed = ParseAddress(address);
  const double connect_s = options.connect_timeout_s > 0 ? options.connect_timeout_s : kConnectTimeoutS;
  link_ = std::make_unique<Link>(ConnectSocket(parsed, address, connect_s));
  const bool offered = Handshake(link_->socket, address, task_digest, period_s, connect_s, server_digest_);
  if (offered && options.shared_lane && parsed.kind == Address::Kind::kUnix) OpenLane(connect_s, options.pin_cpu);
}

bool RemoteTrialRobot::shared_lane() const { return link_->socket.has_lane(); }

RemoteTrialRobot::~RemoteTrialRobot() = default;

void RemoteTrialRobot::Fail(const char* method, double timeout_s, const std::string& description, bool timed_out,
                            bool disconnected) {
  if (timed_out) {
    broken_ = "the robot stopped answering: no reply to " + std::string(method) + " within " + Num(timeout_s) + " s (" +
              Num(timeout_s / period_s_) + " control periods of " + Num(period_s_) + " s)";
  } else if (disconnected) {
    broken_ = "lost the connection to the robot during " + std::string(method) + ": " + description;
  } else {
    broken_ = "a malformed reply to " + std::string(method) + ": " + description;
  }
  broken_code_ = ExitCode::kIoError;
  throw Error(broken_code_, address_, broken_);
}

template <typename Fill, typename Take>
auto RemoteTrialRobot::Call(const char* method, double timeout_s, unsigned expected_reply, Fill&& fill, Take&& take) {
  if (!broken_.empty()) throw Error(broken_code_, address_, broken_);
  MessageSocket& socket = link_->socket;
  MessageSocket::Got got = MessageSocket::Got::kClosed;
  try {
    OutMessage out;
    fill(out.builder().initRoot<wire::Request>());
    socket.Send(out.builder());
    got = socket.Receive(timeout_s);
  } catch (const LinkError& e) {
    Fail(method, timeout_s, e.what(), false, e.disconnected);
  }
  if (got == MessageSocket::Got::kTimedOut) Fail(method, timeout_s, "", true, false);
  if (got == MessageSocket::Got::kClosed) Fail(method, timeout_s, "the robot closed the connection", false, true);
  std::string refused;
  try {
    auto reply = socket.message().getRoot<wire::Reply>();
    if (reply.which() == expected_reply) return take(reply);
    if (reply.which() != wire::Reply::REFUSED)
      Fail(method, timeout_s, "reply member " + std::to_string(static_cast<unsigned>(reply.which())), false, false);
    refused = reply.getRefused().cStr();
  } catch (const kj::Exception& e) {
    Fail(method, timeout_s, BriefDescription(e), false, false);
  }
  throw Error(ExitCode::kDataError, address_, "the robot refused " + std::string(method) + ": " + refused);
}

sim::Measured RemoteTrialRobot::Read() {
  return Call(
      "read", call_timeout_s_, wire::Reply::MEASURED, [](wire::Request::Builder r) { r.setRead(); },
      [](wire::Reply::Reader r) { return FromWire(r.getMeasured()); });
}

void RemoteTrialRobot::Command(const sim::PeriodCommand& command) {
  Call(
      "command", call_timeout_s_, wire::Reply::DONE,
      [&command](wire::Request::Builder r) { ToWire(command, r.initCommand()); }, [](wire::Reply::Reader) {});
}

sim::StepResult RemoteTrialRobot::Step(const sim::PeriodCommand& command) {
  return Call(
      "step", call_timeout_s_, wire::Reply::STEP,
      [&command](wire::Request::Builder r) { ToWire(command, r.initStep()); },
      [](wire::Reply::Reader r) {
        sim::StepResult out;
        out.measured = FromWire(r.getStep().getMeasured());
        out.truth = FromWire(r.getStep().getTruth());
        return out;
      });
}

sim::TrialWorld RemoteTrialRobot::Reset(const sim::TrialSpec& spec) {
  return Call(
      "reset", reset_timeout_s_, wire::Reply::WORLD, [&spec](wire::Request::Builder r) { ToWire(spec, r.initReset()); },
      [](wire::Reply::Reader r) { return FromWire(r.getWorld()); });
}

sim::Truth RemoteTrialRobot::truth() {
  return Call(
      "truth", call_timeout_s_, wire::Reply::TRUTH, [](wire::Request::Builder r) { r.setTruth(); },
      [](wire::Reply::Reader r) { return FromWire(r.getTruth()); });
}

std::unique_ptr<sim::TrialRobot> Connect(const std::string& address, const std::string& task_digest, double period_s,
                                         const ConnectOptions& options) {
  return std::make_unique<RemoteTrialRobot>(address, task_digest, period_s, options);
}

RobotFactory RemoteRobotFactory(const std::string& address, const io::TaskModel& task, const ConnectOptions& options) {
  ParseAddress(address);
  std::string digest = TaskDigest(task);
  double period_s = TaskPeriod(task);
  return [=] { return Connect(address, digest, period_s, options); };
}

}  // namespace fmp::robot_rpc
