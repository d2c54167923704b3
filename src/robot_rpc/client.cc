#include "robot_rpc/client.h"

#include <capnp/rpc-twoparty.h>
#include <kj/async-io.h>
#include <kj/timer.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "robot_rpc/address.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"
#include "robot_rpc/server.h"

namespace fmp::robot_rpc {

namespace {

constexpr char kTimedOut[] = "fmp robot call timed out";

kj::Duration ToDuration(double s) {
  return static_cast<int64_t>(std::llround(s * 1e9)) * kj::NANOSECONDS;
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

struct RemoteTrialRobot::Loop {
  std::thread thread;
  std::mutex mutex;
  std::condition_variable cv;
  bool started = false;
  std::exception_ptr error;  // of connecting or the handshake
  // Set once started; used on the loop's thread only, except the executor.
  const kj::Executor* executor = nullptr;
  kj::Timer* timer = nullptr;
  wire::TrialRobot::Client* robot = nullptr;
  kj::Own<kj::PromiseFulfiller<void>> stop;

  void Publish(std::exception_ptr e) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      error = e;
      started = true;
    }
    cv.notify_all();
  }
};

namespace {

// Checks the server's answer to the handshake against what the client executes.
void CheckServer(const std::string& address, wire::ServerInfo::Reader server,
                 const std::string& task_digest, double period_s) {
  if (server.getVersion() != wire::PROTOCOL_VERSION)
    throw Error(ExitCode::kWrongKind, address,
                "the robot speaks protocol version " + std::to_string(server.getVersion()) +
                    ", this build speaks " + std::to_string(wire::PROTOCOL_VERSION) +
                    " (proto/robot.capnp)");
  std::string digest = server.getTaskDigest().cStr();
  if (digest != task_digest)
    throw Error(ExitCode::kLineageMismatch, address,
                "the robot serves another task: its task digest is " + digest +
                    ", the task executed here has " + task_digest);
  if (server.getPeriodS() != period_s)
    throw Error(ExitCode::kDataError, address,
                "the robot's control period is " + Num(server.getPeriodS()) +
                    " s, the task's is " + Num(period_s) + " s");
}

}  // namespace

RemoteTrialRobot::RemoteTrialRobot(const std::string& address, const std::string& task_digest,
                                   double period_s, const ConnectOptions& options)
    : address_(address),
      period_s_(period_s),
      call_timeout_s_(options.call_timeout_s > 0 ? options.call_timeout_s
                                                 : kCallTimeoutPeriods * period_s),
      reset_timeout_s_(options.reset_timeout_s > 0 ? options.reset_timeout_s : kResetTimeoutS),
      loop_(std::make_unique<Loop>()) {
  Address parsed = ParseAddress(address);
  double connect_s = options.connect_timeout_s > 0 ? options.connect_timeout_s : kConnectTimeoutS;
  Loop* L = loop_.get();
  std::string* server_digest = &server_digest_;
  L->thread = std::thread([=] {
    try {
      auto io = kj::setupAsyncIo();
      kj::Timer& timer = io.provider->getTimer();
      kj::Own<kj::AsyncIoStream> stream;
      try {
        auto connecting = io.provider->getNetwork().parseAddress(KjAddress(parsed)).then(
            [](kj::Own<kj::NetworkAddress> a) { return a->connect().attach(kj::mv(a)); });
        stream = WithTimeout(timer, connect_s, kj::mv(connecting)).wait(io.waitScope);
      } catch (const kj::Exception& e) {
        throw Error(ExitCode::kIoError, address,
                    "cannot connect to the robot: " +
                        (IsTimeout(e) ? "no connection within " + Num(connect_s) + " s" : Describe(e)));
      }
      capnp::TwoPartyVatNetwork network(*stream, capnp::rpc::twoparty::Side::CLIENT, ReaderLimits());
      auto rpc = capnp::makeRpcClient(network);
      capnp::MallocMessageBuilder vat_message;
      auto vat = vat_message.initRoot<capnp::rpc::twoparty::VatId>();
      vat.setSide(capnp::rpc::twoparty::Side::SERVER);
      auto server = rpc.bootstrap(vat).castAs<wire::RobotServer>();
      auto request = server.handshakeRequest();
      request.setVersion(wire::PROTOCOL_VERSION);
      request.setTaskDigest(task_digest);
      request.setPeriodS(period_s);
      wire::TrialRobot::Client robot = nullptr;
      try {
        auto response = WithTimeout(timer, connect_s, kj::Promise<capnp::Response<
            wire::RobotServer::HandshakeResults>>(request.send())).wait(io.waitScope);
        *server_digest = response.getServer().getTaskDigest().cStr();
        CheckServer(address, response.getServer(), task_digest, period_s);
        robot = response.getRobot();
      } catch (const kj::Exception& e) {
        throw Error(ExitCode::kIoError, address,
                    "no handshake with the robot: " +
                        (IsTimeout(e) ? "no answer within " + Num(connect_s) + " s" : Describe(e)));
      }
      auto stop = kj::newPromiseAndFulfiller<void>();
      L->executor = &kj::getCurrentThreadExecutor();
      L->timer = &timer;
      L->robot = &robot;
      L->stop = kj::mv(stop.fulfiller);
      L->Publish(nullptr);
      stop.promise.wait(io.waitScope);
      L->robot = nullptr;
      L->stop = nullptr;  // kj objects die on their loop's thread
    } catch (...) {
      L->Publish(std::current_exception());
    }
  });
  std::unique_lock<std::mutex> lock(L->mutex);
  L->cv.wait(lock, [L] { return L->started; });
  if (L->error) {
    lock.unlock();
    L->thread.join();
    std::rethrow_exception(L->error);
  }
}

RemoteTrialRobot::~RemoteTrialRobot() {
  Loop* L = loop_.get();
  try {
    L->executor->executeSync([L] { L->stop->fulfill(); });
  } catch (const kj::Exception&) {
    // The loop has ended already.
  }
  L->thread.join();
}

void RemoteTrialRobot::Fail(const char* method, double timeout_s, const std::string& description,
                            bool timed_out, bool disconnected) {
  if (timed_out) {
    broken_ = "the robot stopped answering: no reply to " + std::string(method) + " within " +
              Num(timeout_s) + " s (" + Num(timeout_s / period_s_) + " control periods of " +
              Num(period_s_) + " s)";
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
  try {
    return L->executor->executeSync([&]() { return WithTimeout(*L->timer, timeout_s, call(*L->robot)); });
  } catch (const kj::Exception& e) {
    Fail(method, timeout_s, Describe(e), IsTimeout(e), e.getType() == kj::Exception::Type::DISCONNECTED);
  }
}

sim::Measured RemoteTrialRobot::Read() {
  return Run("read", call_timeout_s_, [](wire::TrialRobot::Client& robot) {
    return robot.readRequest().send().then(
        [](capnp::Response<wire::TrialRobot::ReadResults>&& r) { return FromWire(r.getMeasured()); });
  });
}

void RemoteTrialRobot::Command(const sim::PeriodCommand& command) {
  Run("command", call_timeout_s_, [&command](wire::TrialRobot::Client& robot) {
    auto request = robot.commandRequest();
    ToWire(command.velocity, request.initVelocity());
    ToWire(command.damping, request.initDamping());
    return request.send().then([](capnp::Response<wire::TrialRobot::CommandResults>&&) {});
  });
}

sim::StepResult RemoteTrialRobot::Step(const sim::PeriodCommand& command) {
  return Run("step", call_timeout_s_, [&command](wire::TrialRobot::Client& robot) {
    auto request = robot.stepRequest();
    ToWire(command.velocity, request.initVelocity());
    ToWire(command.damping, request.initDamping());
    return request.send().then([](capnp::Response<wire::TrialRobot::StepResults>&& r) {
      sim::StepResult out;
      out.measured = FromWire(r.getMeasured());
      out.truth = FromWire(r.getTruth());
      return out;
    });
  });
}

sim::TrialWorld RemoteTrialRobot::Reset(const sim::TrialSpec& spec) {
  return Run("reset", reset_timeout_s_, [&spec](wire::TrialRobot::Client& robot) {
    auto request = robot.resetRequest();
    ToWire(spec, request.initSpec());
    return request.send().then(
        [](capnp::Response<wire::TrialRobot::ResetResults>&& r) { return FromWire(r.getWorld()); });
  });
}

sim::Truth RemoteTrialRobot::truth() {
  return Run("truth", call_timeout_s_, [](wire::TrialRobot::Client& robot) {
    return robot.truthRequest().send().then(
        [](capnp::Response<wire::TrialRobot::TruthResults>&& r) { return FromWire(r.getTruth()); });
  });
}

std::unique_ptr<sim::TrialRobot> Connect(const std::string& address, const std::string& task_digest,
                                         double period_s, const ConnectOptions& options) {
  return std::make_unique<RemoteTrialRobot>(address, task_digest, period_s, options);
}

RobotFactory RemoteRobotFactory(const std::string& address, const io::TaskModel& task,
                                const ConnectOptions& options) {
  ParseAddress(address);
  std::string digest = TaskDigest(task);
  double period_s = TaskPeriod(task);
  return [=] { return Connect(address, digest, period_s, options); };
}

}  // namespace fmp::robot_rpc
