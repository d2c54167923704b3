#include "robot_rpc/client.h"

#include <capnp/rpc-twoparty.h>
#include <kj/async-io.h>
#include <kj/timer.h>
#include <unistd.h>

#include <cmath>
#include <stdexcept>
#include <thread>

#include "common/error.h"
#include "robot_rpc/address.h"
#include "robot_rpc/buffered_stream.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"
#include "robot_rpc/server.h"

namespace fmp::robot_rpc {

namespace {

constexpr char kTimedOut[] = "fmp robot call timed out";

// kj's durations are int64 nanoseconds (292 years): a longer timeout is clamped to this, ns.
constexpr double kMaxDurationNs = 9e18;

// s to a kj duration, the conversion checked (a negative or NaN time is none; the timeouts are
// range-checked where they are given, this keeps the conversion defined whatever it gets).
kj::Duration ToDuration(double s) {
  const double ns = s * 1e9;
  return static_cast<int64_t>(std::llround(ns > 0 ? std::fmin(ns, kMaxDurationNs) : 0.0)) * kj::NANOSECONDS;
}

template <typename T>
kj::Promise<T> WithTimeout(kj::Timer& timer, double timeout_s, kj::Promise<T>&& promise) {
  return promise.exclusiveJoin(timer.afterDelay(ToDuration(timeout_s)).then([]() -> kj::Promise<T> {
    return KJ_EXCEPTION(OVERLOADED, kTimedOut);
  }));
}

bool IsTimeout(const kj::Exception& e) {
  return std::string(e.getDescription().cStr()).find(kTimedOut) != std::string::npos;
}

std::string Describe(const kj::Exception& e) { return BriefDescription(e); }

}  // namespace

namespace {

// The event loop of the calling thread, shared by every remote robot the thread holds: a robot's
// calls run on the thread that uses it (no hand-over to a thread of its own, which cost two
// context switches per call), and several robots in one thread share the thread's loop.
struct ThreadIo {
  kj::AsyncIoContext io = kj::setupAsyncIo();
  int robots = 0;
  pid_t pid = getpid();  // a child of fork() cannot use its parent's loop (they share its fds)
};
thread_local ThreadIo* thread_io = nullptr;

ThreadIo& AcquireThreadIo() {
  if (thread_io && thread_io->pid != getpid())  // kj's loop is bound to the parent's thread
    throw std::logic_error("robot_rpc: a remote robot made in a child of fork() whose thread held one before");
  if (!thread_io) thread_io = new ThreadIo;
  ++thread_io->robots;
  return *thread_io;
}

void ReleaseThreadIo() {
  if (thread_io && --thread_io->robots == 0) {
    delete thread_io;
    thread_io = nullptr;
  }
}

}  // namespace

// An answer kept until the next call is sent: releasing it sends the call's Finish, which then
// leaves in the same write as the next call (BufferedStream's coalesced writes).
struct HeldAnswer {
  virtual ~HeldAnswer() noexcept(false) {}
};
template <typename T>
struct HeldAnswerOf final : HeldAnswer {
  explicit HeldAnswerOf(T&& answer) : value(kj::mv(answer)) {}
  T value;
};

// The connection: its socket (read through a buffer), its RPC system and the session's robot.
struct RemoteTrialRobot::Loop {
  ThreadIo* io = nullptr;
  std::thread::id owner;
  kj::Own<kj::AsyncIoStream> stream;
  kj::Own<capnp::TwoPartyVatNetwork> network;
  kj::Own<capnp::RpcSystem<capnp::rpc::twoparty::VatId>> rpc;
  kj::Maybe<wire::TrialRobot::Client> robot;
  std::unique_ptr<HeldAnswer> last_answer;

  template <typename T>
  void Keep(T&& answer) {
    last_answer = std::make_unique<HeldAnswerOf<T>>(kj::mv(answer));
  }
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

}  // namespace

RemoteTrialRobot::RemoteTrialRobot(const std::string& address, const std::string& task_digest, double period_s,
                                   const ConnectOptions& options)
    : address_(address),
      period_s_(period_s),
      call_timeout_s_(options.call_timeout_s > 0 ? options.call_timeout_s : kCallTimeoutPeriods * period_s),
      reset_timeout_s_(options.reset_timeout_s > 0 ? options.reset_timeout_s : kResetTimeoutS),
      loop_(std::make_unique<Loop>()) {
  Address parsed = ParseAddress(address);
  const double connect_s = options.connect_timeout_s > 0 ? options.connect_timeout_s : kConnectTimeoutS;
  Loop* L = loop_.get();
  L->owner = std::this_thread::get_id();
  L->io = &AcquireThreadIo();
  try {
    kj::AsyncIoContext& io = L->io->io;
    kj::Timer& timer = io.provider->getTimer();
    try {
      auto connecting =
          io.provider->getNetwork().parseAddress(KjAddress(parsed)).then([](kj::Own<kj::NetworkAddress> a) {
            return a->connect().attach(kj::mv(a));
          });
      L->stream = kj::heap<BufferedStream>(WithTimeout(timer, connect_s, kj::mv(connecting)).wait(io.waitScope),
                                           /*coalesce_writes=*/true);
    } catch (const kj::Exception& e) {
      throw Error(ExitCode::kIoError, address,
                  "cannot connect to the robot: " +
                      (IsTimeout(e) ? "no connection within " + Num(connect_s) + " s" : Describe(e)));
    }
    L->network = kj::heap<capnp::TwoPartyVatNetwork>(*L->stream, capnp::rpc::twoparty::Side::CLIENT, ReaderLimits());
    L->rpc = kj::heap(capnp::makeRpcClient(*L->network));
    capnp::MallocMessageBuilder vat_message;
    auto vat = vat_message.initRoot<capnp::rpc::twoparty::VatId>();
    vat.setSide(capnp::rpc::twoparty::Side::SERVER);
    auto server = L->rpc->bootstrap(vat).castAs<wire::RobotServer>();
    auto request = server.handshakeRequest();
    request.setVersion(wire::PROTOCOL_VERSION);
    request.setTaskDigest(task_digest);
    request.setPeriodS(period_s);
    try {
      auto response = WithTimeout(timer, connect_s,
                                  kj::Promise<capnp::Response<wire::RobotServer::HandshakeResults>>(request.send()))
                          .wait(io.waitScope);
      server_digest_ = response.getServer().getTaskDigest().cStr();
      CheckServer(address, response.getServer(), task_digest, period_s);
      L->robot = response.getRobot();
    } catch (const kj::Exception& e) {
      throw Error(
          ExitCode::kIoError, address,
          "no handshake with the robot: " + (IsTimeout(e) ? "no answer within " + Num(connect_s) + " s" : Describe(e)));
    }
  } catch (...) {
    Close();
    throw;
  }
}

void RemoteTrialRobot::Close() {
  Loop* L = loop_.get();
  if (!L || !L->io) return;
  // kj objects die with their loop current: on the thread that made the robot.
  L->last_answer.reset();
  L->robot = nullptr;
  L->rpc = nullptr;
  L->network = nullptr;
  L->stream = nullptr;
  L->io = nullptr;
  ReleaseThreadIo();
}

RemoteTrialRobot::~RemoteTrialRobot() { Close(); }

void RemoteTrialRobot::Fail(const char* method, double timeout_s, const std::string& description, bool timed_out,
                            bool disconnected) {
  if (timed_out) {
    broken_ = "the robot stopped answering: no reply to " + std::string(method) + " within " + Num(timeout_s) + " s (" +
              Num(timeout_s / period_s_) + " control periods of " + Num(period_s_) + " s)";
  } else if (disconnected) {
    broken_ = "lost the connection to the robot during " + std::string(method) + ": " + description;
  } else {
    throw Error(ExitCode::kDataError, address_, "the robot refused " + std::string(method) + ": " + description);
  }
  broken_code_ = ExitCode::kIoError;
  throw Error(broken_code_, address_, broken_);
}

template <typename Call>
auto RemoteTrialRobot::Run(const char* method, double timeout_s, Call&& call) {
  if (!broken_.empty()) throw Error(broken_code_, address_, broken_);
  Loop* L = loop_.get();
  if (std::this_thread::get_id() != L->owner)
    throw std::logic_error("robot_rpc: a remote robot is used on a thread other than the one that made it");
  kj::AsyncIoContext& io = L->io->io;
  try {
    KJ_IF_MAYBE (robot, L->robot) {
      auto answer = call(*robot, *L);  // sent (queued in the stream)
      L->last_answer.reset();          // the previous call's Finish, in the same write
      return WithTimeout(io.provider->getTimer(), timeout_s, kj::mv(answer)).wait(io.waitScope);
    }
    throw std::logic_error("robot_rpc: no robot");
  } catch (const kj::Exception& e) {
    Fail(method, timeout_s, Describe(e), IsTimeout(e), e.getType() == kj::Exception::Type::DISCONNECTED);
  }
}

sim::Measured RemoteTrialRobot::Read() {
  return Run("read", call_timeout_s_, [](wire::TrialRobot::Client& robot, Loop& L) {
    return robot.readRequest().send().then([&L](capnp::Response<wire::TrialRobot::ReadResults>&& r) {
      sim::Measured out = FromWire(r.getMeasured());
      L.Keep(kj::mv(r));
      return out;
    });
  });
}

void RemoteTrialRobot::Command(const sim::PeriodCommand& command) {
  Run("command", call_timeout_s_, [&command](wire::TrialRobot::Client& robot, Loop& L) {
    auto request = robot.commandRequest();
    ToWire(command.velocity, request.initVelocity());
    ToWire(command.damping, request.initDamping());
    return request.send().then([&L](capnp::Response<wire::TrialRobot::CommandResults>&& r) { L.Keep(kj::mv(r)); });
  });
}

sim::StepResult RemoteTrialRobot::Step(const sim::PeriodCommand& command) {
  return Run("step", call_timeout_s_, [&command](wire::TrialRobot::Client& robot, Loop& L) {
    auto request = robot.stepRequest();
    ToWire(command.velocity, request.initVelocity());
    ToWire(command.damping, request.initDamping());
    return request.send().then([&L](capnp::Response<wire::TrialRobot::StepResults>&& r) {
      sim::StepResult out;
      out.measured = FromWire(r.getMeasured());
      out.truth = FromWire(r.getTruth());
      L.Keep(kj::mv(r));
      return out;
    });
  });
}

sim::TrialWorld RemoteTrialRobot::Reset(const sim::TrialSpec& spec) {
  return Run("reset", reset_timeout_s_, [&spec](wire::TrialRobot::Client& robot, Loop& L) {
    auto request = robot.resetRequest();
    ToWire(spec, request.initSpec());
    return request.send().then([&L](capnp::Response<wire::TrialRobot::ResetResults>&& r) {
      sim::TrialWorld out = FromWire(r.getWorld());
      L.Keep(kj::mv(r));
      return out;
    });
  });
}

sim::Truth RemoteTrialRobot::truth() {
  return Run("truth", call_timeout_s_, [](wire::TrialRobot::Client& robot, Loop& L) {
    return robot.truthRequest().send().then([&L](capnp::Response<wire::TrialRobot::TruthResults>&& r) {
      sim::Truth out = FromWire(r.getTruth());
      L.Keep(kj::mv(r));
      return out;
    });
  });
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
