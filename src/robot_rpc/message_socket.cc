#include "robot_rpc/message_socket.h"

#include <fcntl.h>
#include <linux/futex.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include "common/error.h"
#include "robot_rpc/convert.h"
#include "robot_rpc/limits.h"

namespace fmp::robot_rpc {

namespace {

using Clock = std::chrono::steady_clock;

// The receive buffer's first size, words (8 KiB: a control period's messages are well under 1 KiB).
constexpr size_t kFirstBufferWords = 1024;
// The segments of a message sent with its segment table on the stack (more take the heap).
constexpr size_t kStackSegments = 8;
// The segment table of the largest message read: its count word and up to this many segment sizes.
constexpr size_t kMaxSegments = 512;

std::string Errno(const char* call) { return std::string(call) + ": " + std::strerror(errno); }

bool IsDisconnect(int err) { return err == EPIPE || err == ECONNRESET || err == ENOTCONN || err == ESHUTDOWN; }

timeval ToTimeval(double s) {
  // A timeout of 0 or less is none (wait for ever); a positive one at least 1 µs.
  if (!(s > 0)) return timeval{0, 0};
  const double us = std::fmax(1.0, std::ceil(s * 1e6));
  return timeval{static_cast<time_t>(us / 1e6), static_cast<suseconds_t>(std::fmod(us, 1e6))};
}

}  // namespace

MessageSocket::MessageSocket(int fd) : fd_(fd), buffer_(kj::heapArray<capnp::word>(kFirstBufferWords)) {}

size_t LaneBytes() { return kLaneHeaderBytes + 2 * kLaneAreaBytes; }

int CreateLaneMemory() {
  const int fd = memfd_create("fmp-robot-lane", MFD_CLOEXEC);
  if (fd < 0) return -1;
  if (ftruncate(fd, static_cast<off_t>(LaneBytes())) != 0) {
    const int err = errno;
    close(fd);
    errno = err;
    return -1;
  }
  return fd;
}

struct MessageSocket::Lane {
  void* base = nullptr;
  LaneWords* words = nullptr;
  int out = 0, in = 1;    // the directions this side writes and reads
  uint32_t consumed = 0;  // messages read in direction `in`
  char* Area(int d) const { return static_cast<char*>(base) + kLaneHeaderBytes + d * kLaneAreaBytes; }
};

namespace {

// futex(2) on a word of the shared memory (not FUTEX_PRIVATE: two processes wait on it).
void FutexWait(std::atomic<uint32_t>* word, uint32_t value, double timeout_s) {
  const double s = std::fmax(timeout_s, 1e-6);
  timespec ts{static_cast<time_t>(s), static_cast<long>(std::fmod(s, 1.0) * 1e9)};
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(word), FUTEX_WAIT, value, &ts, nullptr, 0);
}
void FutexWake(std::atomic<uint32_t>* word) {
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(word), FUTEX_WAKE, 1, nullptr, nullptr, 0);
}

}  // namespace

MessageSocket::~MessageSocket() {
  reader_.reset();
  if (lane_) {
    munmap(lane_->base, LaneBytes());
    delete lane_;
  }
  if (received_fd_ >= 0) close(received_fd_);
  if (fd_ >= 0) close(fd_);
}

int MessageSocket::TakeReceivedFd() {
  const int fd = received_fd_;
  received_fd_ = -1;
  return fd;
}

void MessageSocket::AttachLane(int memfd, bool client, int cpu) {
  struct stat st;
  if (fstat(memfd, &st) != 0 || static_cast<size_t>(st.st_size) < LaneBytes())
    throw LinkError("the lane's memory is not " + std::to_string(LaneBytes()) + " bytes", false);
  void* base = mmap(nullptr, LaneBytes(), PROT_READ | PROT_WRITE, MAP_SHARED, memfd, 0);
  if (base == MAP_FAILED) throw LinkError(Errno("mmap"), false);
  lane_ = new Lane;
  lane_->base = base;
  lane_->words = static_cast<LaneWords*>(base);
  lane_->out = client ? 0 : 1;
  lane_->in = client ? 1 : 0;
  // A new lane's memory is zero: no message in either direction yet. (Not read from the memory: the
  // client may write its first request before the server has attached.)
  lane_->consumed = 0;
  lane_->words->cpu_plus_one[client ? 0 : 1].store(cpu >= 0 ? cpu + 1 : 0);
}

void MessageSocket::SendOnLane(capnp::MessageBuilder& message) {
  auto segments = message.getSegmentsForOutput();
  const size_t count = segments.size();
  const size_t table_words = count / 2 + 1;
  size_t words = table_words;
  for (auto& segment : segments) words += segment.size();
  if (count > kMaxSegments || words > kMaxMessageWords)
    throw LinkError(
        "a message of " + std::to_string(words) + " words, over the lane's " + std::to_string(kMaxMessageWords), false);
  uint32_t* table = reinterpret_cast<uint32_t*>(lane_->Area(lane_->out));
  table[0] = static_cast<uint32_t>(count - 1);
  for (size_t i = 0; i < count; ++i) table[i + 1] = static_cast<uint32_t>(segments[i].size());
  if (count % 2 == 0) table[count + 1] = 0;
  char* at = lane_->Area(lane_->out) + table_words * sizeof(capnp::word);
  for (auto& segment : segments) {
    std::memcpy(at, segment.begin(), segment.size() * sizeof(capnp::word));
    at += segment.size() * sizeof(capnp::word);
  }
  LaneWords& w = *lane_->words;
  w.bytes[lane_->out].store(static_cast<uint32_t>(words * sizeof(capnp::word)), std::memory_order_relaxed);
  w.seq[lane_->out].fetch_add(1);  // seq_cst: before the look at asleep (no wake-up lost)
  if (w.asleep[lane_->out].load()) FutexWake(&w.seq[lane_->out]);
}

MessageSocket::Got MessageSocket::ReceiveOnLane(double timeout_s) {
  LaneWords& w = *lane_->words;
  const int d = lane_->in;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  auto left_s = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  // Both ends on one CPU: the peer can only run if this side gives the CPU up, and yielding it costs
  // less than a futex's wake and sleep (docs/BENCHMARKS.md "The floor of a round trip").
  const int32_t mine = w.cpu_plus_one[d == 0 ? 1 : 0].load(), theirs = w.cpu_plus_one[d].load();
  if (mine > 0 && mine == theirs && w.seq[d].load() == lane_->consumed) {
    const auto until = Clock::now() + std::chrono::duration<double>(kLaneYieldS);
    while (w.seq[d].load() == lane_->consumed && Clock::now() < until) sched_yield();
  }
  uint32_t seq;
  while ((seq = w.seq[d].load()) == lane_->consumed) {
    double wait_s = kLaneLookS;
    if (timeout_s > 0) {
      const double left = left_s();
      if (left <= 0) return Got::kTimedOut;
      wait_s = std::fmin(wait_s, left);
    }
    w.asleep[d].store(1);  // seq_cst: before the second look at seq (no wake-up lost)
    if (w.seq[d].load() == lane_->consumed) FutexWait(&w.seq[d], lane_->consumed, wait_s);
    w.asleep[d].store(0);
    if (w.seq[d].load() != lane_->consumed) continue;
    // Still nothing: the socket carries nothing after the lane, so anything on it is the end.
    pollfd p{fd_, POLLIN | POLLRDHUP, 0};
    if (poll(&p, 1, 0) > 0 && p.revents) return Got::kClosed;
  }
  if (seq != lane_->consumed + 1)
    throw LinkError("the lane's sequence jumped by " + std::to_string(seq - lane_->consumed), false);
  lane_->consumed = seq;
  const size_t bytes = w.bytes[d].load(std::memory_order_relaxed);
  if (bytes > kLaneAreaBytes || bytes % sizeof(capnp::word) != 0 || bytes == 0)
    throw LinkError("a message of " + std::to_string(bytes) + " bytes in the lane", false);
  if (bytes > buffer_.size() * sizeof(capnp::word)) buffer_ = kj::heapArray<capnp::word>(bytes / sizeof(capnp::word));
  std::memcpy(buffer_.begin(), lane_->Area(d), bytes);  // copied out: the peer cannot change it now
  have_bytes_ = bytes;
  const size_t words = WholeMessageWords();
  if (words * sizeof(capnp::word) != bytes)
    throw LinkError("a frame of " + std::to_string(bytes) + " bytes whose segment table says otherwise", false);
  // A message whole only after the deadline is late too.
  if (timeout_s > 0 && left_s() < 0) return Got::kTimedOut;
  message_bytes_ = bytes;
  try {
    reader_.emplace(kj::arrayPtr(buffer_.begin(), words), ReaderLimits());
  } catch (const kj::Exception& e) {
    throw LinkError("a malformed frame: " + BriefDescription(e), false);
  }
  return Got::kMessage;
}

void PassFd(msghdr& header, char* control, size_t control_bytes, int fd) {
  header.msg_control = control;
  header.msg_controllen = control_bytes;
  cmsghdr* c = CMSG_FIRSTHDR(&header);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SCM_RIGHTS;
  c->cmsg_len = CMSG_LEN(sizeof(int));
  std::memcpy(CMSG_DATA(c), &fd, sizeof(int));
}

void MessageSocket::Send(capnp::MessageBuilder& message, int pass_fd) {
  if (lane_) return SendOnLane(message);
  auto segments = message.getSegmentsForOutput();
  const size_t count = segments.size();
  // The segment table (the count less one, then each size, padded to a word), then the segments;
  // on the stack for the usual message of one segment (or a few).
  uint32_t table_on_stack[kStackSegments + 2];
  iovec pieces_on_stack[kStackSegments + 1];
  std::vector<uint32_t> table_on_heap;
  std::vector<iovec> pieces_on_heap;
  uint32_t* table = table_on_stack;
  iovec* piece = pieces_on_stack;
  if (count > kStackSegments) {
    table_on_heap.resize(count + 2);
    pieces_on_heap.resize(count + 1);
    table = table_on_heap.data();
    piece = pieces_on_heap.data();
  }
  const size_t table_words = count / 2 + 1;
  table[0] = static_cast<uint32_t>(count - 1);
  for (size_t i = 0; i < count; ++i) table[i + 1] = static_cast<uint32_t>(segments[i].size());
  if (count % 2 == 0) table[count + 1] = 0;
  piece[0] = {table, table_words * sizeof(capnp::word)};
  for (size_t i = 0; i < count; ++i)
    piece[i + 1] = {const_cast<capnp::word*>(segments[i].begin()), segments[i].size() * sizeof(capnp::word)};
  const size_t pieces = count + 1;
  size_t first = 0;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
  while (first < pieces) {
    msghdr header{};
    header.msg_iov = piece + first;
    header.msg_iovlen = pieces - first;
    if (pass_fd >= 0) PassFd(header, control, sizeof control, pass_fd);  // with the first bytes
    ssize_t n = sendmsg(fd_, &header, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw LinkError(Errno("send"), true);
    }
    pass_fd = -1;
    // Past what was sent: whole pieces, then into the next.
    size_t sent = static_cast<size_t>(n);
    while (first < pieces && sent >= piece[first].iov_len) sent -= piece[first++].iov_len;
    if (first < pieces) {
      piece[first].iov_base = static_cast<char*>(piece[first].iov_base) + sent;
      piece[first].iov_len -= sent;
    }
  }
}

size_t MessageSocket::WholeMessageWords() {
  const size_t words = have_bytes_ / sizeof(capnp::word);
  if (words == 0) return 0;
  const uint64_t segment_count = uint64_t{reinterpret_cast<const uint32_t*>(buffer_.begin())[0]} + 1;
  if (segment_count > kMaxSegments)
    throw LinkError(
        "a frame of " + std::to_string(segment_count) + " segments, over the limit of " + std::to_string(kMaxSegments),
        false);
  const size_t expected = capnp::expectedSizeInWordsFromPrefix(kj::arrayPtr(buffer_.begin(), words));
  if (expected > kMaxMessageWords + kMaxSegments)
    throw LinkError("a frame claiming " + std::to_string(expected) + " words, over the limit of " +
                        std::to_string(kMaxMessageWords),
                    false);
  if (expected > buffer_.size()) {  // a message larger than the buffer: grow it
    auto larger = kj::heapArray<capnp::word>(expected);
    std::memcpy(larger.begin(), buffer_.begin(), have_bytes_);
    buffer_ = kj::mv(larger);
  }
  return expected <= words ? expected : 0;
}

ssize_t MessageSocket::ReadSome(double timeout_s) {
  if (timeout_s != receive_timeout_s_) {
    const timeval tv = ToTimeval(timeout_s);
    if (setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) throw LinkError(Errno("setsockopt"), true);
    receive_timeout_s_ = timeout_s;
  }
  for (;;) {
    iovec piece{reinterpret_cast<char*>(buffer_.begin()) + have_bytes_,
                buffer_.size() * sizeof(capnp::word) - have_bytes_};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))];
    msghdr header{};
    header.msg_iov = &piece;
    header.msg_iovlen = 1;
    header.msg_control = control;
    header.msg_controllen = sizeof control;
    ssize_t n = recvmsg(fd_, &header, MSG_CMSG_CLOEXEC);
    if (n >= 0) {
      // A descriptor passed along (the lane's memory): kept for TakeReceivedFd, one at a time.
      for (cmsghdr* c = CMSG_FIRSTHDR(&header); c; c = CMSG_NXTHDR(&header, c))
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_RIGHTS && c->cmsg_len >= CMSG_LEN(sizeof(int))) {
          int fd;
          std::memcpy(&fd, CMSG_DATA(c), sizeof fd);
          if (received_fd_ >= 0) close(received_fd_);
          received_fd_ = fd;
        }
      return n;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return -1;
    throw LinkError(Errno("recv"), IsDisconnect(errno) || errno == ECONNABORTED);
  }
}

MessageSocket::Got MessageSocket::Receive(double timeout_s) {
  // The message handed out last goes; whatever followed it moves to the front.
  reader_.reset();
  if (lane_) {
    have_bytes_ = message_bytes_ = 0;
    return ReceiveOnLane(timeout_s);
  }
  if (message_bytes_ > 0) {
    std::memmove(buffer_.begin(), reinterpret_cast<char*>(buffer_.begin()) + message_bytes_,
                 have_bytes_ - message_bytes_);
    have_bytes_ -= message_bytes_;
    message_bytes_ = 0;
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  // What is left of the timeout by the clock (the kernel's SO_RCVTIMEO counts in scheduler ticks).
  auto left_s = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  double wait_s = timeout_s;  // the whole timeout for the first read (SO_RCVTIMEO then stays set)
  size_t words;
  while ((words = WholeMessageWords()) == 0) {
    const ssize_t n = ReadSome(wait_s);
    if (n == 0) {
      if (have_bytes_ == 0) return Got::kClosed;
      throw LinkError("the connection closed inside a message", true);
    }
    if (n > 0) have_bytes_ += static_cast<size_t>(n);
    if (timeout_s > 0 && (wait_s = left_s()) <= 0) break;
  }
  // A message whole only after the deadline is late too.
  if (timeout_s > 0 && (words == 0 || left_s() < 0)) return Got::kTimedOut;
  message_bytes_ = words * sizeof(capnp::word);
  try {
    reader_.emplace(kj::arrayPtr(buffer_.begin(), words), ReaderLimits());
  } catch (const kj::Exception& e) {
    throw LinkError("a malformed frame: " + BriefDescription(e), false);
  }
  return Got::kMessage;
}

namespace {

void SetTimeout(int fd, int option, double s) {
  const timeval tv = ToTimeval(s);
  setsockopt(fd, SOL_SOCKET, option, &tv, sizeof tv);
}

sockaddr_un UnixAddress(const std::string& path) {
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::strncpy(sa.sun_path, path.c_str(), sizeof(sa.sun_path) - 1);
  return sa;
}

// getaddrinfo for the address (a tcp one): the list, or an error naming the reason.
addrinfo* Resolve(const Address& a, bool passive, std::string& error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV | (passive ? AI_PASSIVE : 0);
  addrinfo* list = nullptr;
  const std::string port = std::to_string(a.port);
  int rc = getaddrinfo(a.host.c_str(), port.c_str(), &hints, &list);
  if (rc != 0) {
    error = "cannot resolve " + a.host + " (" + gai_strerror(rc) + ")";
    return nullptr;
  }
  return list;
}

// Connects fd within timeout_s (SO_SNDTIMEO bounds a blocking connect); "" or the reason.
std::string ConnectWithin(int fd, const sockaddr* sa, socklen_t length, double timeout_s) {
  SetTimeout(fd, SO_SNDTIMEO, timeout_s);
  int rc;
  while ((rc = connect(fd, sa, length)) != 0 && errno == EINTR) {
  }
  if (rc != 0) {
    if (errno == EINPROGRESS || errno == EAGAIN) return "no connection within " + Num(timeout_s) + " s";
    return Errno("connect");
  }
  SetTimeout(fd, SO_SNDTIMEO, 0);
  return "";
}

}  // namespace

int ConnectSocket(const Address& address, const std::string& text, double timeout_s) {
  std::string error;
  if (address.kind == Address::Kind::kUnix) {
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw Error(ExitCode::kIoError, text, "cannot connect to the robot: " + Errno("socket"));
    const sockaddr_un sa = UnixAddress(address.path);
    error = ConnectWithin(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa, timeout_s);
    if (error.empty()) return fd;
    close(fd);
  } else if (addrinfo* list = Resolve(address, false, error)) {
    for (addrinfo* ai = list; ai; ai = ai->ai_next) {
      int fd = socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
      if (fd < 0) {
        error = Errno("socket");
        continue;
      }
      error = ConnectWithin(fd, ai->ai_addr, ai->ai_addrlen, timeout_s);
      if (error.empty()) {
        freeaddrinfo(list);
        int one = 1;  // no Nagle delay on the request/reply pattern
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        return fd;
      }
      close(fd);
    }
    freeaddrinfo(list);
  }
  throw Error(ExitCode::kIoError, text, "cannot connect to the robot: " + error);
}

int ListenSocket(Address& address, const std::string& text) {
  auto fail = [&](const std::string& why) { return Error(ExitCode::kIoError, text, "cannot listen: " + why); };
  int fd = -1;
  if (address.kind == Address::Kind::kUnix) {
    fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) throw fail(Errno("socket"));
    const sockaddr_un sa = UnixAddress(address.path);
    if (bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
      std::string why = Errno("bind");
      close(fd);
      throw fail(why);
    }
  } else {
    std::string error;
    addrinfo* list = Resolve(address, true, error);
    if (!list) throw fail(error);
    for (addrinfo* ai = list; ai && fd < 0; ai = ai->ai_next) {
      fd = socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol);
      if (fd < 0) {
        error = Errno("socket");
        continue;
      }
      int one = 1;
      setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      if (bind(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
        error = Errno("bind");
        close(fd);
        fd = -1;
      }
    }
    freeaddrinfo(list);
    if (fd < 0) throw fail(error);
    sockaddr_storage bound{};
    socklen_t length = sizeof bound;
    getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
    address.port = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                                     : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  }
  if (listen(fd, SOMAXCONN) != 0) {
    std::string why = Errno("listen");
    close(fd);
    throw fail(why);
  }
  return fd;
}

}  // namespace fmp::robot_rpc
