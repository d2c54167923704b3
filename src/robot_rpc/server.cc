#include "robot_rpc/server.h"

#include <capnp/rpc-twoparty.h>
#include <kj/async-io.h>
#include <kj/async-unix.h>
#include <kj/timer.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <iostream>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "io/artefact.h"
#include "robot_rpc/address.h"
#include "robot_rpc/buffered_stream.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"
#include "sim/simulated_robot.h"
#include "sim/world.h"

namespace fmp::robot_rpc {

std::string TaskDigest(const io::TaskModel& task) { return io::ContentDigest(task.proto); }
double TaskPeriod(const io::TaskModel& task) { return sim::NominalWorld(task).period_s; }

namespace {

// Runs body, turning any exception into a kj FAILED exception for the client (kj would do it
// too, but prefixed with the C++ type): the server never dies of a bad request.
template <typename Body>
kj::Promise<void> Answer(const char* method, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    return KJ_EXCEPTION(FAILED, kj::str(method, ": ", e.what()));
  }
  return kj::READY_NOW;
}

void RequireFinite(const char* what, const std::array<double, 3>& v) {
  for (double c : v)
    if (!std::isfinite(c))
      throw std::invalid_argument(std::string(what) + " (" + Num(v[0]) + ", " + Num(v[1]) + ", " + Num(v[2]) +
                                  ") is not finite");
}

// One client's robot: a world of its own (sim::InProcessTrialRobot), for robot-sim.
class TrialRobotImpl final : public wire::TrialRobot::Server {
 public:
  TrialRobotImpl(const io::TaskModel& task, std::uint64_t seed_offset) : robot_(task), seed_offset_(seed_offset) {}

  kj::Promise<void> reset(ResetContext context) override {
    return Answer("reset", [&] {
      sim::TrialSpec spec = FromWire(context.getParams().getSpec());
      const geometry::Pose& p = spec.real_start;
      RequireFinite("the start configuration", {p.x, p.y, p.phi_rad});
      spec.world_seed += seed_offset_;
      ToWire(robot_.Reset(spec), context.getResults().initWorld());
    });
  }
  kj::Promise<void> read(ReadContext context) override {
    return Answer("read", [&] { ToWire(robot_.Read(), context.getResults().initMeasured()); });
  }
  kj::Promise<void> command(CommandContext context) override {
    return Answer("command", [&] {
      auto params = context.getParams();
      Command(FromWire(params.getVelocity()), FromWire(params.getDamping()));
    });
  }
  kj::Promise<void> step(StepContext context) override {
    return Answer("step", [&] {
      auto params = context.getParams();
      Command(FromWire(params.getVelocity()), FromWire(params.getDamping()));
      auto results = context.getResults();
      ToWire(robot_.Read(), results.initMeasured());
      ToWire(robot_.truth(), results.initTruth());
    });
  }
  kj::Promise<void> truth(TruthContext context) override {
    return Answer("truth", [&] { ToWire(robot_.truth(), context.getResults().initTruth()); });
  }

 private:
  void Command(const std::array<double, 3>& v, const std::array<double, 3>& damping) {
    RequireFinite("the velocity", v);
    sim::PeriodCommand command{v, damping};
    sim::EffectiveDamping(command, {1, 1, 1});  // refuses a negative or NaN damping here (inf: held)
    robot_.Command(command);
  }

  sim::InProcessTrialRobot robot_;
  std::uint64_t seed_offset_;
};

// The bootstrap capability of one connection.
class RobotServerImpl final : public wire::RobotServer::Server {
 public:
  RobotServerImpl(const io::TaskModel& task, const std::string& digest, double period_s, const ServerOptions& options,
                  int connection)
      : task_(task), digest_(digest), period_s_(period_s), options_(options), connection_(connection) {}

  kj::Promise<void> handshake(HandshakeContext context) override {
    auto params = context.getParams();
    auto results = context.getResults();
    auto server = results.initServer();
    server.setVersion(wire::PROTOCOL_VERSION);
    server.setTaskDigest(digest_);
    server.setPeriodS(period_s_);
    bool match = params.getVersion() == wire::PROTOCOL_VERSION &&
                 std::string(params.getTaskDigest().cStr()) == digest_ && params.getPeriodS() == period_s_;
    if (match) {
      results.setRobot(kj::heap<TrialRobotImpl>(task_, options_.seed_offset));
    } else if (options_.verbose) {
      std::cerr << "robot-sim: connection " << connection_ << ": handshake refused (version " << params.getVersion()
                << ", task " << params.getTaskDigest().cStr() << ", period " << Num(params.getPeriodS()) << " s)\n";
    }
    return kj::READY_NOW;
  }

 private:
  const io::TaskModel& task_;
  const std::string& digest_;
  double period_s_;
  ServerOptions options_;
  int connection_;
};

// One accepted connection and its RPC system.
struct Connection {
  Connection(kj::Own<kj::AsyncIoStream> s, capnp::Capability::Client bootstrap)
      : stream(kj::heap<BufferedStream>(kj::mv(s))),
        network(*stream, capnp::rpc::twoparty::Side::SERVER, ReaderLimits()),
        rpc(capnp::makeRpcServer(network, kj::mv(bootstrap))) {}
  kj::Own<kj::AsyncIoStream> stream;
  capnp::TwoPartyVatNetwork network;
  capnp::RpcSystem<capnp::rpc::twoparty::VatId> rpc;
};

// Replaces a stale socket file (nobody accepting on it); refuses a live one or another file.
void PrepareUnixPath(const std::string& address, const std::string& path) {
  struct stat st;
  if (lstat(path.c_str(), &st) != 0) return;
  if (!S_ISSOCK(st.st_mode)) throw Error(ExitCode::kIoError, address, "exists and is not a socket");
  int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) throw Error(ExitCode::kIoError, address, std::string("socket: ") + std::strerror(errno));
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::strncpy(sa.sun_path, path.c_str(), sizeof(sa.sun_path) - 1);
  int rc = connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
  int err = errno;
  close(fd);
  if (rc == 0) throw Error(ExitCode::kIoError, address, "a server is already listening on it");
  if (err != ECONNREFUSED)
    throw Error(ExitCode::kIoError, address, std::string("cannot probe the socket: ") + std::strerror(err));
  unlink(path.c_str());
}

// Listens and serves every connection until destroyed.
class Listener final : private kj::TaskSet::ErrorHandler {
 public:
  Listener(kj::AsyncIoContext& io, const io::TaskModel& task, const std::string& address, const ServerOptions& options)
      : task_(task),
        digest_(TaskDigest(task)),
        period_s_(TaskPeriod(task)),
        options_(options),
        address_(ParseAddress(address)),
        timer_(io.provider->getTimer()),
        tasks_(*this) {
    if (address_.kind == Address::Kind::kUnix) PrepareUnixPath(address, address_.path);
    try {
      auto kj_address = io.provider->getNetwork().parseAddress(KjAddress(address_)).wait(io.waitScope);
      receiver_ = kj_address->listen();
    } catch (const kj::Exception& e) {
      throw Error(ExitCode::kIoError, address, "cannot listen: " + BriefDescription(e));
    }
    if (address_.kind == Address::Kind::kTcp) address_.port = static_cast<int>(receiver_->getPort());
    bound_ = FormatAddress(address_);
    tasks_.add(AcceptLoop());
  }
  // The connections and the pending accept go first (tasks_ is the last member), then the
  // listening socket.
  ~Listener() {
    if (address_.kind == Address::Kind::kUnix) unlink(address_.path.c_str());
  }
  const std::string& bound() const { return bound_; }

 private:
  kj::Promise<void> AcceptLoop() {
    // evalNow: kj's accept throws at once when accept(2) fails without waiting (EMFILE).
    return kj::evalNow([this] { return receiver_->accept(); })
        .then(
            [this](kj::Own<kj::AsyncIoStream>&& stream) {
              accept_failing_ = false;
              int id = ++connections_;
              if (options_.verbose) std::cerr << "robot-sim: connection " << id << " opened\n";
              auto conn = kj::heap<Connection>(kj::mv(stream),
                                               kj::heap<RobotServerImpl>(task_, digest_, period_s_, options_, id));
              tasks_.add(conn->network.onDisconnect().attach(kj::mv(conn)).then([this, id]() {
                if (options_.verbose) std::cerr << "robot-sim: connection " << id << " closed\n";
              }));
              return AcceptLoop();
            },
            [this](kj::Exception&& e) {
              // Out of file descriptors, say: go on accepting once some are free again.
              if (!accept_failing_) std::cerr << "robot-sim: warning: accept failed: " << BriefDescription(e) << "\n";
              accept_failing_ = true;  // said once until an accept succeeds again
              return timer_.afterDelay(kAcceptRetryMs * kj::MILLISECONDS).then([this] { return AcceptLoop(); });
            });
  }
  void taskFailed(kj::Exception&& exception) override {
    // A connection that failed (a malformed message, a reset peer) is dropped; the others go on.
    if (options_.verbose) std::cerr << "robot-sim: connection dropped: " << BriefDescription(exception) << "\n";
  }

  const io::TaskModel& task_;
  std::string digest_;
  double period_s_;
  ServerOptions options_;
  Address address_;
  std::string bound_;
  int connections_ = 0;
  bool accept_failing_ = false;
  kj::Timer& timer_;
  kj::Own<kj::ConnectionReceiver> receiver_;
  kj::TaskSet tasks_;
};

}  // namespace

void ServeUntilSignal(const io::TaskModel& task, const std::string& address, const ServerOptions& options,
                      const std::function<void(const std::string&)>& ready) {
  kj::UnixEventPort::captureSignal(SIGTERM);
  kj::UnixEventPort::captureSignal(SIGINT);
  auto io = kj::setupAsyncIo();
  Listener listener(io, task, address, options);
  ready(listener.bound());
  io.unixEventPort.onSignal(SIGTERM).exclusiveJoin(io.unixEventPort.onSignal(SIGINT)).wait(io.waitScope);
}

struct ServerThread::State {
  std::thread thread;
  std::mutex mutex;
  std::condition_variable cv;
  bool started = false;
  std::exception_ptr error;
  std::string bound;
  const kj::Executor* executor = nullptr;
  kj::Own<kj::PromiseFulfiller<void>> stop;  // used on the server's thread only
};

ServerThread::ServerThread(const io::TaskModel& task, const std::string& address, const ServerOptions& options)
    : state_(std::make_unique<State>()) {
  State* s = state_.get();
  s->thread = std::thread([s, &task, address, options] {
    try {
      auto io = kj::setupAsyncIo();
      Listener listener(io, task, address, options);  // destroyed before io
      auto paf = kj::newPromiseAndFulfiller<void>();
      {
        std::lock_guard<std::mutex> lock(s->mutex);
        s->bound = listener.bound();
        s->executor = &kj::getCurrentThreadExecutor();
        s->stop = kj::mv(paf.fulfiller);
        s->started = true;
      }
      s->cv.notify_all();
      paf.promise.wait(io.waitScope);
      s->stop = nullptr;  // kj objects die on their loop's thread
    } catch (...) {
      std::lock_guard<std::mutex> lock(s->mutex);
      s->error = std::current_exception();
      s->started = true;
      s->cv.notify_all();
    }
  });
  std::unique_lock<std::mutex> lock(s->mutex);
  s->cv.wait(lock, [s] { return s->started; });
  if (s->error) {
    lock.unlock();
    s->thread.join();
    std::rethrow_exception(s->error);
  }
}

ServerThread::~ServerThread() {
  State* s = state_.get();
  try {
    s->executor->executeSync([s] { s->stop->fulfill(); });
  } catch (const kj::Exception&) {
    // The loop has ended already.
  }
  s->thread.join();
}

const std::string& ServerThread::address() const { return state_->bound; }

}  // namespace fmp::robot_rpc
