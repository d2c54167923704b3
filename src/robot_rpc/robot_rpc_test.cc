// The robot over RPC: the remote robot against the in-process one driven through the
// same sequence (bit-identical Measured and Truth), and the faults: a killed server, a stopped
// one (detected within two control periods), garbage on the socket, a client that disconnects in
// the middle of a call, two clients at once, the wrong task; the shared lane on a Unix socket.
#include <capnp/message.h>
#include <capnp/serialize.h>
#include <gtest/gtest.h>
#include <linux/futex.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include "common/error.h"
#include "io/task.h"
#include "robot_rpc/address.h"
#include "robot_rpc/client.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"
#include "robot_rpc/message_socket.h"
#include "robot_rpc/server.h"
#include "sim/simulated_robot.h"

namespace fmp::robot_rpc {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The peg-in-hole sample: a peg pressed from above and beside the hole's mouth onto the block and
// towards the hole's bottom, so the sequence has free motion and contact.
const io::TaskModel& Task() {
  static const io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/peg-in-hole/task.txtpb");
  return task;
}

// A Unix socket path in a fresh directory of its own (short: sun_path holds 107 bytes).
class SocketDir {
 public:
  SocketDir() {
    char pattern[] = "/tmp/fmp-rpc-test.XXXXXX";
    char* made = mkdtemp(pattern);
    if (!made) throw std::runtime_error("mkdtemp failed");
    path_ = made;
  }
  ~SocketDir() { fs::remove_all(path_); }
  std::string Address(const std::string& name = "robot.sock") const { return "unix:" + path_ + "/" + name; }

 private:
  std::string path_;
};

sim::TrialSpec Spec(std::uint64_t seed) {
  sim::TrialSpec spec;
  spec.world_seed = seed;
  spec.real_start = {25, 40, 0.02};
  return spec;
}

// The deterministic policy: proportional towards 3 mm below the world's goal (inside the block:
// the peg lands on the block's top or in the hole and presses), at most 10 mm/s.
std::array<double, 3> Policy(const sim::TrialWorld& world, const sim::Measured& m) {
  double dx = world.goal.x - m.config[0], dy = world.goal.y - 3.0 - m.config[1];
  double scale = std::min(1.0, 10.0 / std::max(1e-9, std::hypot(2 * dx, 2 * dy)));
  return {2 * dx * scale, 2 * dy * scale, 2 * (world.goal.phi_rad - m.config[2])};
}

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

struct Trace {
  sim::TrialWorld world;
  std::vector<sim::Measured> measured;
  std::vector<sim::Truth> truth;
};

// The force controller's damping for period k (B's diagonal in q, N*s/mm): each entry varied on
// its own, 0 (the task's) on every third period, so that a robot that drops it, swaps its entries
// or reads it for another period runs another trial.
std::array<double, 3> DampingOf(int k) {
  if (k % 3 == 2) return {0, 0, 0};
  return {0.5 + 0.25 * (k % 4), 2.0 - 0.5 * (k % 3), k % 2 ? 0.75 : 0.0};
}

// Runs one trial of `periods` periods; `step` uses the one-call round trip (TrialRobot::Step:
// command, read, truth) on every other period (Command, Read, truth otherwise), which must not
// change anything; `damped` sends DampingOf(k) with every command (the task's damping otherwise).
Trace RunTrial(sim::TrialRobot& robot, const sim::TrialSpec& spec, int periods, bool step = false,
               bool damped = false) {
  Trace t;
  t.world = robot.Reset(spec);
  sim::Measured m = robot.Read();
  t.measured.push_back(m);
  for (int k = 0; k < periods; ++k) {
    const sim::PeriodCommand command{Policy(t.world, m), damped ? DampingOf(k) : std::array<double, 3>{}};
    if (step && k % 2 == 1) {
      const sim::StepResult r = robot.Step(command);
      m = r.measured;
      t.truth.push_back(r.truth);
    } else {
      robot.Command(command);
      m = robot.Read();
      t.truth.push_back(robot.truth());
    }
    t.measured.push_back(m);
  }
  return t;
}

void ExpectSame(const Trace& a, const Trace& b) {
  EXPECT_EQ(a.world.status, b.world.status);
  EXPECT_EQ(a.world.status_detail, b.world.status_detail);
  EXPECT_EQ(Bits(a.world.goal.x), Bits(b.world.goal.x));
  EXPECT_EQ(Bits(a.world.goal.y), Bits(b.world.goal.y));
  EXPECT_EQ(Bits(a.world.goal.phi_rad), Bits(b.world.goal.phi_rad));
  EXPECT_EQ(a.world.goal_in_contact, b.world.goal_in_contact);
  EXPECT_EQ(Bits(a.world.period_s), Bits(b.world.period_s));
  ASSERT_EQ(a.measured.size(), b.measured.size());
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t k = 0; k < a.measured.size(); ++k) {
    const sim::Measured &p = a.measured[k], &q = b.measured[k];
    ASSERT_EQ(Bits(p.t_s), Bits(q.t_s)) << "period " << k;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(Bits(p.config[i]), Bits(q.config[i])) << "period " << k << " config " << i;
      ASSERT_EQ(Bits(p.force[i]), Bits(q.force[i])) << "period " << k << " force " << i;
    }
  }
  for (std::size_t k = 0; k < a.truth.size(); ++k) {
    const sim::Truth &p = a.truth[k], &q = b.truth[k];
    ASSERT_EQ(Bits(p.real.x), Bits(q.real.x)) << "period " << k;
    ASSERT_EQ(Bits(p.real.y), Bits(q.real.y)) << "period " << k;
    ASSERT_EQ(Bits(p.real.phi_rad), Bits(q.real.phi_rad)) << "period " << k;
    ASSERT_EQ(Bits(p.contact_force_n), Bits(q.contact_force_n)) << "period " << k;
    ASSERT_EQ(Bits(p.contact_torque_nmm), Bits(q.contact_torque_nmm)) << "period " << k;
    ASSERT_EQ(Bits(p.max_depth_mm), Bits(q.max_depth_mm)) << "period " << k;
    ASSERT_EQ(p.contacts, q.contacts) << "period " << k;
  }
}

int ContactPeriods(const Trace& t) {
  return static_cast<int>(
      std::count_if(t.truth.begin(), t.truth.end(), [](const sim::Truth& x) { return x.contacts > 0; }));
}

// Generous call timeouts where the timeout is not what is tested (a loaded machine).
ConnectOptions Patient() {
  ConnectOptions o;
  o.call_timeout_s = 5;
  return o;
}

std::unique_ptr<RemoteTrialRobot> Remote(const std::string& address, const ConnectOptions& o = Patient()) {
  return std::make_unique<RemoteTrialRobot>(address, TaskDigest(Task()), TaskPeriod(Task()), o);
}

TEST(RobotRpcTest, RemoteRobotGivesTheInProcessSequenceBitForBit) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  auto remote = Remote(server.address());
  sim::InProcessTrialRobot local(Task());
  for (std::uint64_t seed : {1u, 7u}) {
    Trace expected = RunTrial(local, Spec(seed), 300);
    Trace got = RunTrial(*remote, Spec(seed), 300, /*step=*/true);
    ASSERT_EQ(expected.world.status, sim::WorldStatus::kFeasible) << "seed " << seed;
    // The sequence exercises contact, and the worlds of the two seeds differ.
    EXPECT_GT(ContactPeriods(expected), 50) << "seed " << seed;
    ExpectSame(expected, got);
  }
  // The nominal world too.
  sim::TrialSpec nominal = Spec(0);
  nominal.nominal = true;
  ExpectSame(RunTrial(local, nominal, 50), RunTrial(*remote, nominal, 50));
}

// The damping of the force controller, sent with each command (command and step alike), gives the
// in-process robot's trial bit for bit; and it is not ignored: the damped trial is another one.
TEST(RobotRpcTest, TheDampingSentOverRpcGivesTheInProcessTrialBitForBit) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  auto remote = Remote(server.address());
  sim::InProcessTrialRobot local(Task());
  const Trace expected = RunTrial(local, Spec(1), 200, /*step=*/false, /*damped=*/true);
  EXPECT_GT(ContactPeriods(expected), 50);
  ExpectSame(expected, RunTrial(*remote, Spec(1), 200, /*step=*/true, /*damped=*/true));
  ExpectSame(expected, RunTrial(local, Spec(1), 200, /*step=*/true, /*damped=*/true));
  const Trace undamped = RunTrial(local, Spec(1), 200);
  int differ = 0;
  for (size_t k = 0; k < expected.measured.size(); ++k)
    differ += Bits(expected.measured[k].force[0]) != Bits(undamped.measured[k].force[0]) ||
              Bits(expected.measured[k].config[1]) != Bits(undamped.measured[k].config[1]);
  EXPECT_GT(differ, 50) << "the damping changed nothing";
}

TEST(RobotRpcTest, TheSequenceDependsOnTheWorldSeed) {
  // The check above would pass for a server ignoring the spec only if every world were the same.
  sim::InProcessTrialRobot local(Task());
  Trace a = RunTrial(local, Spec(1), 20), b = RunTrial(local, Spec(7), 20);
  EXPECT_NE(Bits(a.world.goal.x), Bits(b.world.goal.x));
  EXPECT_NE(Bits(a.measured.back().config[0]), Bits(b.measured.back().config[0]));
}

TEST(RobotRpcTest, OverTcpLoopback) {
  ServerThread server(Task(), "tcp:127.0.0.1:0");
  Address bound = ParseAddress(server.address());
  EXPECT_GT(bound.port, 0);
  auto remote = Remote(server.address());
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(3), 60), RunTrial(*remote, Spec(3), 60, true));
}

TEST(RobotRpcTest, SeedOffsetServesOtherWorlds) {
  SocketDir dir;
  ServerOptions options;
  options.seed_offset = 10;
  ServerThread server(Task(), dir.Address(), options);
  auto remote = Remote(server.address());
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(11), 20), RunTrial(*remote, Spec(1), 20));
}

TEST(RobotRpcTest, TwoClientsAtOnceEachGetTheirOwnWorld) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  sim::InProcessTrialRobot local(Task());
  Trace expected[2] = {RunTrial(local, Spec(2), 150), RunTrial(local, Spec(5), 150)};
  Trace got[2];
  std::thread clients[2];
  for (int i = 0; i < 2; ++i)
    clients[i] = std::thread([&, i] {
      auto remote = Remote(server.address());
      got[i] = RunTrial(*remote, Spec(i == 0 ? 2 : 5), 150, i == 1);
    });
  for (auto& c : clients) c.join();
  ExpectSame(expected[0], got[0]);
  ExpectSame(expected[1], got[1]);
}

TEST(RobotRpcTest, TheFactoryConnectsARobotOfItsOwnPerCall) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  EXPECT_THROW(RemoteRobotFactory("unix", Task()), Error);  // the address is checked at once
  RobotFactory factory = RemoteRobotFactory(server.address(), Task(), Patient());
  std::unique_ptr<sim::TrialRobot> a = factory(), b = factory();
  sim::InProcessTrialRobot local(Task());
  // Interleaved: a's trial is not disturbed by b's reset and commands in between.
  Trace ta;
  ta.world = a->Reset(Spec(2));
  ta.measured.push_back(a->Read());
  for (int k = 0; k < 30; ++k) {
    a->Command({Policy(ta.world, ta.measured.back()), {}});
    if (k == 10) ExpectSame(RunTrial(local, Spec(5), 30), RunTrial(*b, Spec(5), 30));
    ta.measured.push_back(a->Read());
    ta.truth.push_back(a->truth());
  }
  ExpectSame(RunTrial(local, Spec(2), 30), ta);
}

TEST(RobotRpcTest, ARobotServingAnotherTaskIsRefused) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  std::string other(64, 'a');
  try {
    RemoteTrialRobot robot(server.address(), other, TaskPeriod(Task()));
    FAIL() << "connected to a robot serving another task";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kLineageMismatch);
    EXPECT_EQ(e.file(), server.address());
    EXPECT_NE(std::string(e.what()).find(TaskDigest(Task())), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(other), std::string::npos) << e.what();
  }
  try {
    RemoteTrialRobot robot(server.address(), TaskDigest(Task()), 0.05);
    FAIL() << "connected to a robot of another control period";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    EXPECT_NE(std::string(e.what()).find("control period is 0.032 s"), std::string::npos) << e.what();
  }
  // The refusals left the server serving.
  auto remote = Remote(server.address());
  EXPECT_EQ(remote->Reset(Spec(1)).status, sim::WorldStatus::kFeasible);
}

TEST(RobotRpcTest, RefusedCallsLeaveTheRobotUsable) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  auto remote = Remote(server.address());
  try {
    remote->Read();
    FAIL() << "read before reset answered";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    EXPECT_NE(std::string(e.what()).find("before Reset"), std::string::npos) << e.what();
  }
  remote->Reset(Spec(1));
  try {
    remote->Command({{NAN, 0, 0}, {}});
    FAIL() << "a non-finite velocity was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  try {
    remote->Step({{1, 0, 0}, {1, -2, 1}});
    FAIL() << "a negative damping was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    EXPECT_NE(std::string(e.what()).find("negative or not a number"), std::string::npos) << e.what();
  }
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(1), 20), RunTrial(*remote, Spec(1), 20));
}

TEST(RobotRpcTest, BadAddressesAndNoServer) {
  for (const char* bad :
       {"", "unix:", "tcp:127.0.0.1", "tcp::5", "tcp:127.0.0.1:70000", "tcp:127.0.0.1:x", "http://x", "/tmp/sock"}) {
    try {
      ParseAddress(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage) << bad;
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ParseAddress("unix:/" + std::string(kMaxUnixPathBytes, 'a')), Error);
  EXPECT_EQ(FormatAddress(ParseAddress("tcp:127.0.0.1:5555")), "tcp:127.0.0.1:5555");
  SocketDir dir;
  try {
    Remote(dir.Address("nobody.sock"));
    FAIL() << "connected to nobody";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kIoError);
    EXPECT_NE(std::string(e.what()).find("cannot connect"), std::string::npos) << e.what();
  }
}

int OpenRaw(const std::string& address);

// Writes bytes to a Unix socket from a plain POSIX client, then closes it.
void SendRaw(const std::string& address, const std::string& bytes, bool wait_for_close) {
  Address a = ParseAddress(address);
  int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::strncpy(sa.sun_path, a.path.c_str(), sizeof(sa.sun_path) - 1);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0) << std::strerror(errno);
  ASSERT_EQ(send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size()));
  if (wait_for_close) {
    // The server answers garbage by closing the connection (after an abort message; a reset
    // when it closes with our bytes still unread), not by waiting for more.
    char buf[4096];
    timeval tv{2, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ssize_t n;
    while ((n = recv(fd, buf, sizeof buf, 0)) > 0) {
    }
    int err = errno;
    EXPECT_TRUE(n == 0 || (n < 0 && err == ECONNRESET))
        << "the server neither closed nor reset the connection: " << std::strerror(err);
  }
  close(fd);
}

TEST(RobotRpcTest, GarbageAndDisconnectsDoNotHurtOtherClients) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  sim::InProcessTrialRobot local(Task());
  auto before = Remote(server.address());  // connected before the garbage, used after it
  before->Reset(Spec(4));
  std::string noise;
  std::uint64_t x = 88172645463325252ull;  // xorshift64, seed explicit
  for (int i = 0; i < 4096; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    noise.push_back(static_cast<char>(x & 0xff));
  }
  SendRaw(server.address(), noise, true);
  // A frame claiming 2^28 words: refused without allocating it.
  SendRaw(server.address(), std::string("\0\0\0\0\0\0\0\x10", 8), true);
  // Half a frame, then gone.
  SendRaw(server.address(), std::string("\0\0\0\0\x10\0\0\0\1\2\3", 11), false);
  // A client that disconnects in the middle of a call: its reset times out at once and the robot
  // is destroyed while the server works on (or answers) the call.
  {
    ConnectOptions hasty = Patient();
    hasty.reset_timeout_s = 1e-6;
    auto gone = Remote(server.address(), hasty);
    EXPECT_THROW(gone->Reset(Spec(1)), Error);
  }
  Trace after = RunTrial(*Remote(server.address()), Spec(4), 40);
  ExpectSame(RunTrial(local, Spec(4), 40), after);
  ExpectSame(RunTrial(local, Spec(4), 40), RunTrial(*before, Spec(4), 40));
}

// The framing against Cap'n Proto's own stream reader and writer, both ways, for messages of one
// segment and of several (a status text far larger than the first segment on the stack).
TEST(RobotRpcTest, TheFramingIsCapnProtosStreamFraming) {
  for (size_t text_bytes : {size_t{10}, size_t{40000}}) {
    int pair[2];
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, pair), 0);
    MessageSocket ours(pair[0]);
    const std::string text(text_bytes, 'x');
    OutMessage out;
    out.builder().initRoot<wire::Reply>().setRefused(text);
    const size_t segments = out.builder().getSegmentsForOutput().size();
    EXPECT_EQ(segments > 1, text_bytes > 8 * kScratchWords) << segments << " segments";
    std::thread sender([&] { ours.Send(out.builder()); });
    {
      capnp::StreamFdMessageReader theirs(pair[1], ReaderLimits());
      EXPECT_EQ(std::string(theirs.getRoot<wire::Reply>().getRefused().cStr()), text);
    }
    sender.join();
    capnp::MallocMessageBuilder back(16);  // small segments: several for the long text
    back.initRoot<wire::Reply>().setRefused(text + "y");
    std::thread writer([&] { capnp::writeMessageToFd(pair[1], back); });
    ASSERT_EQ(ours.Receive(5), MessageSocket::Got::kMessage);
    EXPECT_EQ(std::string(ours.message().getRoot<wire::Reply>().getRefused().cStr()), text + "y");
    writer.join();
    close(pair[1]);
    EXPECT_EQ(ours.Receive(5), MessageSocket::Got::kClosed);
  }
}

// A connection that sent half a message and waits (a stalled client) holds up no other client:
// every connection is served on its own.
TEST(RobotRpcTest, AStalledConnectionDoesNotHoldUpTheOthers) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  int stalled = OpenRaw(server.address());
  ASSERT_GE(stalled, 0);
  // The first word of a frame of one segment of 16 words, and 3 of its words.
  const std::string half = std::string("\0\0\0\0\x10\0\0\0", 8) + std::string(24, '\0');
  ASSERT_EQ(send(stalled, half.data(), half.size(), MSG_NOSIGNAL), static_cast<ssize_t>(half.size()));
  auto remote = Remote(server.address());
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(6), 30), RunTrial(*remote, Spec(6), 30, true));
  close(stalled);
}

// Writes the request on a raw connection and reads the one reply (the test's own framing, Cap'n
// Proto's standard one); "closed" when the server closed the connection instead.
std::string RawCall(int fd, const std::function<void(wire::Request::Builder)>& fill) {
  capnp::MallocMessageBuilder request;
  fill(request.initRoot<wire::Request>());
  auto words = capnp::messageToFlatArray(request);
  const ssize_t bytes = static_cast<ssize_t>(words.size() * sizeof(capnp::word));
  if (send(fd, words.begin(), bytes, MSG_NOSIGNAL) != bytes) return "closed";
  char byte;
  if (recv(fd, &byte, 1, MSG_PEEK) <= 0) return "closed";
  capnp::StreamFdMessageReader reply(fd);
  auto r = reply.getRoot<wire::Reply>();
  if (r.isRefused()) return std::string("refused: ") + r.getRefused().cStr();
  if (r.isServer()) return "server " + std::to_string(r.getServer().getVersion());
  return "member " + std::to_string(static_cast<unsigned>(r.which()));
}

// A request before the handshake, or one of an unknown kind, is refused with the reason and the
// connection closed; the server goes on serving.
TEST(RobotRpcTest, RequestsOutOfTheProtocolAreRefusedClearly) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  int fd = OpenRaw(server.address());
  EXPECT_EQ(RawCall(fd, [](wire::Request::Builder r) { r.setRead(); }),
            "refused: no handshake: the first request of a connection is the handshake");
  EXPECT_EQ(RawCall(fd, [](wire::Request::Builder r) { r.setRead(); }), "closed");
  close(fd);
  fd = OpenRaw(server.address());
  auto handshake = [](wire::Request::Builder r) {
    auto h = r.initHandshake();
    h.setVersion(wire::PROTOCOL_VERSION);
    h.setTaskDigest(TaskDigest(Task()));
    h.setPeriodS(TaskPeriod(Task()));
  };
  EXPECT_EQ(RawCall(fd, handshake), "server " + std::to_string(wire::PROTOCOL_VERSION));
  EXPECT_EQ(RawCall(fd, [](wire::Request::Builder r) { r.setRead(); }),
            "refused: InProcessTrialRobot::Read before Reset");
  EXPECT_EQ(RawCall(fd, handshake), "refused: a second handshake on one connection");
  EXPECT_EQ(RawCall(fd, [](wire::Request::Builder r) { r.setTruth(); }), "closed");
  close(fd);
  // A request member of a later protocol (the union's discriminant past TRUTH).
  fd = OpenRaw(server.address());
  EXPECT_EQ(RawCall(fd, handshake), "server " + std::to_string(wire::PROTOCOL_VERSION));
  capnp::MallocMessageBuilder later;
  auto root = later.initRoot<wire::Request>();
  root.setRead();
  auto words = capnp::messageToFlatArray(later);
  // The frame: the segment table (1 word), the root pointer (1 word), then the struct's data word
  // whose first 16 bits are the discriminant.
  reinterpret_cast<uint16_t*>(&words[2])[0] = 99;
  ASSERT_EQ(send(fd, words.begin(), words.size() * sizeof(capnp::word), MSG_NOSIGNAL),
            static_cast<ssize_t>(words.size() * sizeof(capnp::word)));
  capnp::StreamFdMessageReader reply(fd);
  EXPECT_EQ(std::string(reply.getRoot<wire::Reply>().getRefused().cStr()),
            "not a request of protocol version " + std::to_string(wire::PROTOCOL_VERSION) + " (request member 99)");
  close(fd);
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(2), 20), RunTrial(*Remote(server.address()), Spec(2), 20));
}

// A server that answers the handshake with something else is not one of this protocol
// (kWrongKind); one that answers a call with another reply member breaks the robot (kIoError).
TEST(RobotRpcTest, ARobotAnsweringOutOfTheProtocolIsRefused) {
  SocketDir dir;
  Address a = ParseAddress(dir.Address());
  int listener = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::strncpy(sa.sun_path, a.path.c_str(), sizeof(sa.sun_path) - 1);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  ASSERT_EQ(listen(listener, 4), 0);
  // The fake robot: the first connection gets a `world` for its handshake; the second a proper
  // handshake answer, then `truth` for its read.
  std::thread fake([listener] {
    for (int connection = 0; connection < 2; ++connection) {
      int fd = accept(listener, nullptr, nullptr);
      for (int call = 0; call < 2; ++call) {
        capnp::StreamFdMessageReader request(fd);
        capnp::MallocMessageBuilder reply;
        auto r = reply.initRoot<wire::Reply>();
        if (connection == 1 && call == 0) {
          auto server = r.initServer();
          server.setVersion(wire::PROTOCOL_VERSION);
          server.setTaskDigest(TaskDigest(Task()));
          server.setPeriodS(TaskPeriod(Task()));
        } else if (connection == 1) {
          r.initTruth();
        } else {
          r.initWorld();
        }
        capnp::writeMessageToFd(fd, reply);
        if (connection == 0) break;
      }
      close(fd);
    }
  });
  try {
    Remote(dir.Address());
    FAIL() << "a robot answering the handshake with a world was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kWrongKind);
    EXPECT_NE(std::string(e.what()).find("answer to the handshake is not protocol version"), std::string::npos)
        << e.what();
  }
  auto remote = Remote(dir.Address());
  try {
    remote->Read();
    FAIL() << "a truth was taken for a measurement";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kIoError);
    EXPECT_NE(std::string(e.what()).find("a malformed reply to read: reply member 6"), std::string::npos) << e.what();
  }
  EXPECT_THROW(remote->truth(), Error);  // broken from then on
  fake.join();
  close(listener);
}

// robot-sim's loop in a child process (so that it can be killed and stopped); the address as
// bound comes back through a pipe.
class ChildServer {
 public:
  // spare_fds > 0: the child may open only this many file descriptors beyond those open when it
  // starts (RLIMIT_NOFILE; whatever a sanitizer keeps open is counted in).
  explicit ChildServer(const std::string& address, int spare_fds = 0) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
      close(fds[0]);
      if (spare_fds > 0) {
        // New descriptors take the lowest free numbers, and the limit bounds the numbers: with n
        // open, numbers below n + spare leave at least spare free (more if some open ones are
        // high, as a test harness's may be).
        int open = 0;
        for (const auto& entry : fs::directory_iterator("/proc/self/fd")) open += !entry.path().empty();
        rlim_t max_fds = static_cast<rlim_t>(open + spare_fds);
        rlimit limit{max_fds, max_fds};
        if (setrlimit(RLIMIT_NOFILE, &limit) != 0) _exit(10);
      }
      int code = 0;
      try {
        ServeUntilSignal(Task(), address, {}, [&](const std::string& bound) {
          std::string line = bound + "\n";
          if (write(fds[1], line.data(), line.size()) < 0) _exit(9);
          close(fds[1]);
        });
      } catch (...) {
        code = 8;
      }
      _exit(code);
    }
    close(fds[1]);
    char c;
    while (read(fds[0], &c, 1) == 1 && c != '\n') address_.push_back(c);
    close(fds[0]);
    if (address_.empty()) throw std::runtime_error("the child server did not start");
  }
  ~ChildServer() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      kill(pid_, SIGCONT);
      Wait();
    }
  }
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    return status;
  }
  pid_t pid() const { return pid_; }
  const std::string& address() const { return address_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string address_;
};

TEST(RobotRpcFaultTest, AServerKilledMidTrialFailsTheCallClearly) {
  SocketDir dir;
  ChildServer child(dir.Address());
  auto remote = Remote(child.address());
  sim::TrialWorld world = remote->Reset(Spec(1));
  sim::Measured m = remote->Read();
  for (int k = 0; k < 20; ++k) m = remote->Step({Policy(world, m), {}}).measured;
  kill(child.pid(), SIGKILL);
  child.Wait();
  auto start = Clock::now();
  try {
    remote->Step({Policy(world, m), {}});
    FAIL() << "a call to a killed server answered";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kIoError);
    EXPECT_EQ(e.file(), child.address());
    EXPECT_NE(std::string(e.what()).find("lost the connection to the robot during step"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
  // Every later call repeats the error.
  try {
    remote->truth();
    FAIL() << "a broken robot answered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lost the connection"), std::string::npos) << e.what();
  }
}

TEST(RobotRpcFaultTest, AServerThatStopsAnsweringIsDetectedWithinTwoPeriods) {
  SocketDir dir;
  ChildServer child(dir.Address());
  ConnectOptions defaults;  // the call timeout of the protocol: two control periods
  auto remote = Remote(child.address(), defaults);
  double period = TaskPeriod(Task());
  EXPECT_EQ(remote->call_timeout_s(), kCallTimeoutPeriods * period);
  EXPECT_EQ(kCallTimeoutPeriods, 2);
  // Only the reset (timeout kResetTimeoutS) before the stop: a loaded machine must not make an
  // earlier call time out.
  sim::TrialWorld world = remote->Reset(Spec(1));
  sim::Measured m;
  m.config = {25, 40, 0.02};
  kill(child.pid(), SIGSTOP);
  // Stopped once every thread of it is: its connection threads stop only after the thread that
  // takes the signal, so a request sent at once could still be answered.
  int stopped = 0;
  ASSERT_EQ(waitpid(child.pid(), &stopped, WUNTRACED), child.pid());
  ASSERT_TRUE(WIFSTOPPED(stopped));
  auto start = Clock::now();
  try {
    remote->Step({Policy(world, m), {}});
    FAIL() << "a stopped server answered";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kIoError);
    EXPECT_NE(std::string(e.what()).find("stopped answering: no reply to step within 0.064 s"), std::string::npos)
        << e.what();
  }
  double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  // Detected at the timeout itself: not before (it waited), and within two periods plus the
  // scheduling slack of a loaded test machine.
  constexpr double kSchedulingSlackS = 0.1;
  EXPECT_GE(elapsed, 2 * period - 1e-3);
  EXPECT_LE(elapsed, 2 * period + kSchedulingSlackS);
  kill(child.pid(), SIGCONT);
}

TEST(RobotRpcFaultTest, AClientKilledInTheMiddleOfItsCallsDoesNotHurtTheServer) {
  SocketDir dir;
  ChildServer server(dir.Address());
  // A client process in a tight loop of calls (every moment is inside a call or between two),
  // killed after 50 ms: the server sees the connection go in the middle of a call or of a message.
  // (Forked before this process makes a robot.)
  pid_t client = fork();
  if (client == 0) {
    try {
      auto robot = Remote(server.address());
      sim::TrialWorld world = robot->Reset(Spec(1));
      sim::Measured m = robot->Read();
      for (;;) {
        m = robot->Step({Policy(world, m), {}}).measured;
        if (m.t_s > 5) {
          robot->Reset(Spec(1));
          m = robot->Read();
        }
      }
    } catch (...) {
    }
    _exit(7);
  }
  auto before = Remote(server.address());  // connected before the kill, used after
  before->Reset(Spec(4));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(client, SIGKILL);
  int status = 0;
  waitpid(client, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the client process ended before it was killed";
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(4), 40), RunTrial(*Remote(server.address()), Spec(4), 40));
  ExpectSame(RunTrial(local, Spec(4), 40), RunTrial(*before, Spec(4), 40));
}

// Opens a raw connection to a Unix socket (-1 when connect fails).
int OpenRaw(const std::string& address) {
  Address a = ParseAddress(address);
  int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::strncpy(sa.sun_path, a.path.c_str(), sizeof(sa.sun_path) - 1);
  if (connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

TEST(RobotRpcFaultTest, AServerOutOfFileDescriptorsAcceptsAgainLater) {
  SocketDir dir;
  ChildServer server(dir.Address(), 12);  // the listening socket and signalfd, and a few connections
  // More connections than the server has descriptors for: its accepts fail (EMFILE) while they
  // are open (the kernel still completes them into the backlog).
  std::vector<int> raw;
  for (int i = 0; i < 40; ++i) {
    int fd = OpenRaw(server.address());
    if (fd >= 0) raw.push_back(fd);
  }
  EXPECT_GE(raw.size(), 20u);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (int fd : raw) close(fd);
  sim::InProcessTrialRobot local(Task());
  ExpectSame(RunTrial(local, Spec(3), 20), RunTrial(*Remote(server.address()), Spec(3), 20));
}

TEST(RobotRpcFaultTest, SigtermStopsTheServerCleanly) {
  SocketDir dir;
  ChildServer child(dir.Address());
  std::string path = ParseAddress(child.address()).path;
  EXPECT_TRUE(fs::exists(path));
  {
    auto remote = Remote(child.address());
    remote->Reset(Spec(1));
    kill(child.pid(), SIGTERM);
    int status = child.Wait();
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_THROW(remote->Read(), Error);
  }
  EXPECT_FALSE(fs::exists(path));
  // A stale socket left by a killed server is replaced; a live one is refused.
  ChildServer killed(dir.Address());
  kill(killed.pid(), SIGKILL);
  killed.Wait();
  EXPECT_TRUE(fs::exists(path));
  ChildServer again(dir.Address());
  EXPECT_EQ(Remote(again.address())->Reset(Spec(1)).status, sim::WorldStatus::kFeasible);
  try {
    ServerThread twice(Task(), again.address());
    FAIL() << "listened on a live server's socket";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kIoError);
    EXPECT_NE(std::string(e.what()).find("already listening"), std::string::npos) << e.what();
  }
}

// The shared lane (docs/ROBOT-RPC.md "The shared lane"): a robot on a Unix socket moves its
// messages into memory both processes map, and the trial is the in-process one bit for bit; with
// the lane turned off, or over tcp, the socket carries them as before. The connecting thread is
// pinned to one CPU while the robot lives, and its affinity is back afterwards.
TEST(RobotRpcTest, AUnixConnectionMovesToTheSharedLaneWithTheSameTrial) {
  SocketDir dir;
  ChildServer child(dir.Address());
  sim::InProcessTrialRobot local(Task());
  const Trace expected = RunTrial(local, Spec(4), 200, /*step=*/false, /*damped=*/true);
  EXPECT_GT(ContactPeriods(expected), 50);
  cpu_set_t before, during, after;
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  {
    auto remote = Remote(child.address());
    EXPECT_TRUE(remote->shared_lane());
    ASSERT_EQ(sched_getaffinity(0, sizeof during, &during), 0);
    EXPECT_EQ(CPU_COUNT(&during), 1);
    ExpectSame(expected, RunTrial(*remote, Spec(4), 200, /*step=*/true, /*damped=*/true));
    ExpectSame(expected, RunTrial(*remote, Spec(4), 200, /*step=*/false, /*damped=*/true));
  }
  ASSERT_EQ(sched_getaffinity(0, sizeof after, &after), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
  ConnectOptions socket_only = Patient();
  socket_only.shared_lane = false;
  auto plain = Remote(child.address(), socket_only);
  EXPECT_FALSE(plain->shared_lane());
  ExpectSame(expected, RunTrial(*plain, Spec(4), 200, /*step=*/true, /*damped=*/true));
  ConnectOptions unpinned = Patient();
  unpinned.pin_cpu = false;
  auto free_thread = Remote(child.address(), unpinned);
  EXPECT_TRUE(free_thread->shared_lane());
  ASSERT_EQ(sched_getaffinity(0, sizeof during, &during), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &during));
  ExpectSame(expected, RunTrial(*free_thread, Spec(4), 200, /*step=*/true, /*damped=*/true));
  ServerThread tcp(Task(), "tcp:127.0.0.1:0");
  EXPECT_FALSE(Remote(tcp.address())->shared_lane());
}

// Sends a request on a raw connection with a descriptor passed along (SCM_RIGHTS; -1: none) and
// reads its reply as RawCall does.
std::string RawCallWithFd(int fd, const std::function<void(wire::Request::Builder)>& fill, int pass_fd) {
  capnp::MallocMessageBuilder request;
  fill(request.initRoot<wire::Request>());
  auto words = capnp::messageToFlatArray(request);
  iovec piece{words.begin(), words.size() * sizeof(capnp::word)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
  msghdr header{};
  header.msg_iov = &piece;
  header.msg_iovlen = 1;
  if (pass_fd >= 0) PassFd(header, control, sizeof control, pass_fd);
  if (sendmsg(fd, &header, MSG_NOSIGNAL) != static_cast<ssize_t>(piece.iov_len)) return "closed";
  char byte;
  if (recv(fd, &byte, 1, MSG_PEEK) <= 0) return "closed";
  capnp::StreamFdMessageReader reply(fd);
  auto r = reply.getRoot<wire::Reply>();
  if (r.isRefused()) return std::string("refused: ") + r.getRefused().cStr();
  if (r.isServer()) return std::string("server, lane ") + (r.getServer().getSharedLane() ? "offered" : "not offered");
  if (r.isLane()) return "lane";
  return "member " + std::to_string(static_cast<unsigned>(r.which()));
}

// Waits up to 2 s for the server to close the raw connection.
bool ClosedByServer(int fd) {
  pollfd p{fd, POLLIN | POLLRDHUP, 0};
  if (poll(&p, 1, 2000) <= 0) return false;
  char byte;
  return recv(fd, &byte, 1, MSG_DONTWAIT) <= 0;
}

// A lane request the server cannot take is refused with the reason and the connection closed: one
// before the handshake, one without its memory, one over tcp, memory too small; a message in the
// lane that is not one (a length past the area, a frame whose table disagrees, garbage) drops that
// connection. The server goes on serving every other client, bit for bit.
TEST(RobotRpcTest, LaneRequestsAndMessagesOutOfTheProtocolDropOnlyTheirConnection) {
  SocketDir dir;
  ServerThread server(Task(), dir.Address());
  auto handshake = [](wire::Request::Builder r) {
    auto h = r.initHandshake();
    h.setVersion(wire::PROTOCOL_VERSION);
    h.setTaskDigest(TaskDigest(Task()));
    h.setPeriodS(TaskPeriod(Task()));
  };
  auto lane = [](wire::Request::Builder r) { r.initLane().setCpu(-1); };
  int fd = OpenRaw(server.address());
  EXPECT_EQ(RawCallWithFd(fd, lane, -1), "refused: no handshake: the first request of a connection is the handshake");
  EXPECT_TRUE(ClosedByServer(fd));
  close(fd);
  fd = OpenRaw(server.address());
  EXPECT_EQ(RawCallWithFd(fd, handshake, -1), "server, lane offered");
  EXPECT_EQ(RawCallWithFd(fd, lane, -1), "refused: a lane request without its memory");
  EXPECT_TRUE(ClosedByServer(fd));
  close(fd);
  {
    ServerThread tcp(Task(), "tcp:127.0.0.1:0");
    Address a = ParseAddress(tcp.address());
    int t = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(static_cast<uint16_t>(a.port));
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(connect(t, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
    EXPECT_EQ(RawCallWithFd(t, handshake, -1), "server, lane not offered");
    EXPECT_EQ(RawCallWithFd(t, lane, -1), "refused: no shared lane on this connection (not a Unix socket)");
    EXPECT_TRUE(ClosedByServer(t));
    close(t);
  }
  // Memory smaller than a lane: taken, then the server cannot map it and drops the connection.
  fd = OpenRaw(server.address());
  EXPECT_EQ(RawCallWithFd(fd, handshake, -1), "server, lane offered");
  int small = memfd_create("small", MFD_CLOEXEC);
  ASSERT_EQ(ftruncate(small, 4096), 0);
  EXPECT_EQ(RawCallWithFd(fd, lane, small), "lane");
  EXPECT_TRUE(ClosedByServer(fd));
  close(small);
  close(fd);
  // Messages in the lane that are not messages.
  struct Bad {
    uint32_t bytes;
    std::string what;
  };
  const std::string table_says_more = std::string("\0\0\0\0\x10\0\0\0", 8);  // one segment of 16 words
  for (const Bad& bad : {Bad{static_cast<uint32_t>(kLaneAreaBytes + 8), ""}, Bad{8, table_says_more},
                         Bad{24, std::string("\xff\xff\xff\xff", 4) + std::string(20, '\x5a')}, Bad{0, ""}}) {
    fd = OpenRaw(server.address());
    EXPECT_EQ(RawCallWithFd(fd, handshake, -1), "server, lane offered");
    int memfd = CreateLaneMemory();
    ASSERT_GE(memfd, 0);
    void* base = mmap(nullptr, LaneBytes(), PROT_READ | PROT_WRITE, MAP_SHARED, memfd, 0);
    ASSERT_NE(base, MAP_FAILED);
    EXPECT_EQ(RawCallWithFd(fd, lane, memfd), "lane");
    auto* words = static_cast<LaneWords*>(base);
    std::memcpy(static_cast<char*>(base) + kLaneHeaderBytes, bad.what.data(), bad.what.size());
    words->bytes[0].store(bad.bytes);
    words->seq[0].fetch_add(1);
    syscall(SYS_futex, reinterpret_cast<uint32_t*>(&words->seq[0]), FUTEX_WAKE, 1, nullptr, nullptr, 0);
    EXPECT_TRUE(ClosedByServer(fd)) << "a message of " << bad.bytes << " bytes";
    EXPECT_EQ(words->seq[1].load(), 0u) << "the server answered a message that is none";
    munmap(base, LaneBytes());
    close(memfd);
    close(fd);
  }
  sim::InProcessTrialRobot local(Task());
  auto remote = Remote(server.address());
  EXPECT_TRUE(remote->shared_lane());
  ExpectSame(RunTrial(local, Spec(2), 40), RunTrial(*remote, Spec(2), 40, true));
}

}  // namespace
}  // namespace fmp::robot_rpc
