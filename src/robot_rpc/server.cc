#include "robot_rpc/server.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "io/artefact.h"
#include "robot_rpc/address.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"
#include "robot_rpc/message_socket.h"
#include "sim/simulated_robot.h"
#include "sim/world.h"

namespace fmp::robot_rpc {

std::string TaskDigest(const io::TaskModel& task) { return io::ContentDigest(task.proto); }
double TaskPeriod(const io::TaskModel& task) { return sim::NominalWorld(task).period_s; }

namespace {

// One line on stderr, whole, whichever connection thread says it.
void Say(const std::string& line) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  std::cerr << line + "\n" << std::flush;
}

void RequireFinite(const char* what, const std::array<double, 3>& v) {
  for (double c : v)
    if (!std::isfinite(c))
      throw std::invalid_argument(std::string(what) + " (" + Num(v[0]) + ", " + Num(v[1]) + ", " + Num(v[2]) +
                                  ") is not finite");
}

// What every connection of a server shares.
struct Served {
  const io::TaskModel& task;
  std::string digest;
  double period_s;
  ServerOptions options;
  bool lane = false;  // a Unix socket: the shared lane is offered
};

// The connections being served, for the listener to end them when it stops.
struct Connections {
  std::mutex mutex;
  std::condition_variable ended;
  std::map<int, int> fds;  // connection id -> its socket, while it is served
};

// One connection, served on a thread of its own: the handshake, then a robot of its own (a world
// of its own, sim::InProcessTrialRobot) answering request after request, until the client closes
// the connection, sends what is not a request, or the server stops.
class Connection {
 public:
  Connection(const Served& served, int id, int fd) : served_(served), id_(id), socket_(fd) {}
  void Serve();

 private:
  // Answers the request in reply; false when the connection is to be closed after the answer.
  bool Answer(wire::Request::Reader request, wire::Reply::Builder reply);
  bool Handshake(wire::Handshake::Reader hello, wire::Reply::Builder reply);
  bool Lane(wire::Lane::Reader lane, wire::Reply::Builder reply);
  void Call(wire::Request::Reader request, wire::Reply::Builder reply);
  void Command(const sim::PeriodCommand& command) {
    RequireFinite("the velocity", command.velocity);
    sim::EffectiveDamping(command, {1, 1, 1});  // refuses a negative or NaN damping here (inf: held)
    robot_->Command(command);
  }
  void Log(const std::string& what) const {
    if (served_.options.verbose) Say("robot-sim: connection " + std::to_string(id_) + " " + what);
  }

  const Served& served_;
  int id_;
  MessageSocket socket_;
  std::unique_ptr<sim::InProcessTrialRobot> robot_;  // once the handshake matched
  int lane_fd_ = -1;   // the lane's memory, taken once its answer has gone out on the socket
  int lane_cpu_ = -1;  // the CPU this connection's thread is pinned to for the lane (-1: none)
};

void Connection::Serve() {
  Log("opened");
  try {
    for (;;) {
      if (socket_.Receive(0) == MessageSocket::Got::kClosed) {
        Log("closed");
        return;
      }
      OutMessage out;
      auto reply = out.builder().initRoot<wire::Reply>();
      bool keep;
      try {
        keep = Answer(socket_.message().getRoot<wire::Request>(), reply);
      } catch (const kj::Exception& e) {
        reply.setRefused("a malformed request: " + BriefDescription(e));
        keep = false;
      }
      socket_.Send(out.builder());
      if (lane_fd_ >= 0) {  // the lane from the next request on
        const int fd = lane_fd_;
        lane_fd_ = -1;
        try {
          socket_.AttachLane(fd, /*client=*/false, lane_cpu_);
        } catch (...) {
          close(fd);
          throw;
        }
        close(fd);
        Log("moved to the shared lane");
      }
      if (!keep) {  // a refused handshake (logged by Handshake) or a request that is not one
        if (reply.which() == wire::Reply::REFUSED) Log("dropped: " + std::string(reply.getRefused().cStr()));
        return;
      }
    }
  } catch (const LinkError& e) {
    Log("dropped: " + std::string(e.what()));
  }
}

bool Connection::Answer(wire::Request::Reader request, wire::Reply::Builder reply) {
  const auto which = request.which();
  if (which == wire::Request::HANDSHAKE) {
    if (!robot_) return Handshake(request.getHandshake(), reply);
    reply.setRefused("a second handshake on one connection");
    return false;
  }
  if (which == wire::Request::LANE) {
    if (!robot_) {
      reply.setRefused("no handshake: the first request of a connection is the handshake");
      return false;
    }
    return Lane(request.getLane(), reply);
  }
  if (which > wire::Request::LANE) {
    reply.setRefused("not a request of protocol version " + std::to_string(wire::PROTOCOL_VERSION) +
                     " (request member " + std::to_string(static_cast<unsigned>(which)) + ")");
    return false;
  }
  if (!robot_) {
    reply.setRefused("no handshake: the first request of a connection is the handshake");
    return false;
  }
  try {
    Call(request, reply);
  } catch (const std::exception& e) {
    reply.setRefused(e.what());  // the robot stays usable
  }
  return true;
}

bool Connection::Handshake(wire::Handshake::Reader hello, wire::Reply::Builder reply) {
  auto server = reply.initServer();
  server.setVersion(wire::PROTOCOL_VERSION);
  server.setTaskDigest(served_.digest);
  server.setPeriodS(served_.period_s);
  server.setSharedLane(served_.lane);
  if (hello.getVersion() == wire::PROTOCOL_VERSION && std::string(hello.getTaskDigest().cStr()) == served_.digest &&
      hello.getPeriodS() == served_.period_s) {
    robot_ = std::make_unique<sim::InProcessTrialRobot>(served_.task);
    return true;
  }
  Log("handshake refused (version " + std::to_string(hello.getVersion()) + ", task " + hello.getTaskDigest().cStr() +
      ", period " + Num(hello.getPeriodS()) + " s)");
  return false;
}

// The lane's memory came with the request: taken (answered on the socket, then attached by
// Serve), its thread pinned to the client's CPU where it may run there. A second lane, one over
// tcp or one without its memory is refused and the connection closed.
bool Connection::Lane(wire::Lane::Reader lane, wire::Reply::Builder reply) {
  const int fd = socket_.TakeReceivedFd();
  const char* why = !served_.lane        ? "no shared lane on this connection (not a Unix socket)"
                    : socket_.has_lane() ? "a second lane on one connection"
                    : fd < 0             ? "a lane request without its memory"
                                         : nullptr;
  if (why) {
    if (fd >= 0) close(fd);
    reply.setRefused(why);
    return false;
  }
  const int cpu = lane.getCpu();
  cpu_set_t allowed;
  if (cpu >= 0 && cpu < CPU_SETSIZE && sched_getaffinity(0, sizeof allowed, &allowed) == 0 &&
      CPU_ISSET(cpu, &allowed)) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    if (sched_setaffinity(0, sizeof one, &one) == 0) lane_cpu_ = cpu;  // this connection's thread only
  }
  lane_fd_ = fd;
  reply.setLane();
  return true;
}

void Connection::Call(wire::Request::Reader request, wire::Reply::Builder reply) {
  switch (request.which()) {
    case wire::Request::RESET: {
      sim::TrialSpec spec = FromWire(request.getReset());
      const geometry::Pose& p = spec.real_start;
      RequireFinite("the start configuration", {p.x, p.y, p.phi_rad});
      spec.world_seed += served_.options.seed_offset;
      ToWire(robot_->Reset(spec), reply.initWorld());
      break;
    }
    case wire::Request::READ:
      ToWire(robot_->Read(), reply.initMeasured());
      break;
    case wire::Request::COMMAND:
      Command(FromWire(request.getCommand()));
      reply.setDone();
      break;
    case wire::Request::STEP: {
      Command(FromWire(request.getStep()));
      auto step = reply.initStep();
      ToWire(robot_->Read(), step.initMeasured());
      ToWire(robot_->truth(), step.initTruth());
      break;
    }
    case wire::Request::TRUTH:
      ToWire(robot_->truth(), reply.initTruth());
      break;
    case wire::Request::HANDSHAKE:
    case wire::Request::LANE:
      break;  // answered by Answer
  }
}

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

// Listens, and serves every connection on a thread of its own until Run's stop.
class Listener {
 public:
  Listener(const io::TaskModel& task, const std::string& address, const ServerOptions& options)
      : served_{task, TaskDigest(task), TaskPeriod(task), options}, address_(ParseAddress(address)) {
    served_.lane = address_.kind == Address::Kind::kUnix;
    if (address_.kind == Address::Kind::kUnix) PrepareUnixPath(address, address_.path);
    fd_ = ListenSocket(address_, address);
    bound_ = FormatAddress(address_);
  }
  ~Listener() {
    close(fd_);
    if (address_.kind == Address::Kind::kUnix) unlink(address_.path.c_str());
  }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  const std::string& bound() const { return bound_; }

  // Accepts and serves until stop_fd is readable; then ends every connection (shutdown(2)) and
  // waits for their threads.
  void Run(int stop_fd);

 private:
  void Start(int fd);

  Served served_;
  Address address_;
  std::string bound_;
  int fd_ = -1;
  int connections_ = 0;
  Connections live_;
};

void Listener::Run(int stop_fd) {
  bool accept_failing = false;
  for (;;) {
    // While accepts fail (no descriptor left), they are retried every kAcceptRetryMs.
    pollfd p[2] = {{stop_fd, POLLIN, 0}, {fd_, POLLIN, 0}};
    if (poll(p, accept_failing ? 1 : 2, accept_failing ? kAcceptRetryMs : -1) < 0 && errno != EINTR)
      throw Error(ExitCode::kIoError, bound_, std::string("poll: ") + std::strerror(errno));
    if (p[0].revents) break;
    int fd = accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd >= 0) {
      accept_failing = false;
      Start(fd);
    } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
      accept_failing = false;  // nobody waiting
    } else if (errno != EINTR && errno != ECONNABORTED) {
      if (!accept_failing)  // said once until an accept succeeds again
        Say(std::string("robot-sim: warning: accept failed: accept: ") + std::strerror(errno));
      accept_failing = true;
    }
  }
  std::unique_lock<std::mutex> lock(live_.mutex);
  for (const auto& [id, fd] : live_.fds) shutdown(fd, SHUT_RDWR);  // their reads end
  live_.ended.wait(lock, [this] { return live_.fds.empty(); });
}

void Listener::Start(int fd) {
  if (address_.kind == Address::Kind::kTcp) {
    int one = 1;  // no Nagle delay on the request/reply pattern
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  const int id = ++connections_;
  std::lock_guard<std::mutex> lock(live_.mutex);
  try {
    std::thread([this, id, fd] {
      auto connection = std::make_unique<Connection>(served_, id, fd);
      connection->Serve();
      std::lock_guard<std::mutex> lock(live_.mutex);
      connection.reset();  // its socket closed under the lock: Run never shuts down a reused number
      live_.fds.erase(id);
      live_.ended.notify_all();
    }).detach();
    live_.fds[id] = fd;
  } catch (const std::system_error& e) {
    Say(std::string("robot-sim: warning: connection dropped: no thread for it: ") + e.what());
    close(fd);
  }
}

}  // namespace

void ServeUntilSignal(const io::TaskModel& task, const std::string& address, const ServerOptions& options,
                      const std::function<void(const std::string&)>& ready) {
  // SIGTERM and SIGINT blocked in this thread (and so in every connection thread it starts) and
  // read from a signalfd, the listener's stop.
  sigset_t stop_signals, before;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, &before);
  int stop_fd = signalfd(-1, &stop_signals, SFD_CLOEXEC);
  try {
    if (stop_fd < 0) throw Error(ExitCode::kIoError, address, std::string("signalfd: ") + std::strerror(errno));
    Listener listener(task, address, options);
    ready(listener.bound());
    listener.Run(stop_fd);
    signalfd_siginfo info;
    if (read(stop_fd, &info, sizeof info) < 0) info.ssi_signo = 0;  // the signal taken
  } catch (...) {
    if (stop_fd >= 0) close(stop_fd);
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
    throw;
  }
  close(stop_fd);
  pthread_sigmask(SIG_SETMASK, &before, nullptr);
}

struct ServerThread::State {
  State(const io::TaskModel& task, const std::string& address, const ServerOptions& options)
      : listener(task, address, options) {}
  Listener listener;
  int stop[2] = {-1, -1};  // a pipe: a byte written stops the listener
  std::thread thread;
};

ServerThread::ServerThread(const io::TaskModel& task, const std::string& address, const ServerOptions& options)
    : state_(std::make_unique<State>(task, address, options)) {
  State* s = state_.get();
  if (pipe2(s->stop, O_CLOEXEC) != 0)
    throw Error(ExitCode::kIoError, address, std::string("pipe: ") + std::strerror(errno));
  s->thread = std::thread([s] { s->listener.Run(s->stop[0]); });
}

ServerThread::~ServerThread() {
  State* s = state_.get();
  if (s->thread.joinable()) {
    if (write(s->stop[1], "x", 1) != 1) std::cerr << "robot_rpc: cannot stop the server thread\n";
    s->thread.join();
  }
  close(s->stop[0]);
  close(s->stop[1]);
}

const std::string& ServerThread::address() const { return state_->listener.bound(); }

}  // namespace fmp::robot_rpc
