// The robot link's transport (docs/ROBOT-RPC.md, "Protocol"): Cap'n Proto messages in the standard
// stream framing (a segment table, then the segments) over a blocking stream socket, one request
// and its reply at a time, written and read by plain system calls: per message one sendmsg(2) and
// (the reply arriving whole) one recv(2) into a buffer, with no event loop and no RPC layer.
// Both sides use it, robot-sim's connection threads and the client alike; the sockets are made by
// ConnectSocket and ListenSocket. Internal to robot_rpc.
//
// The shared lane (docs/ROBOT-RPC.md "The shared lane"): on a Unix socket the two sides may move
// their messages into memory both map (AttachLane), once the lane request has passed on the socket.
// A message is then copied into the lane's area of its direction, the direction's sequence word
// counted up, and the reader woken by a futex only when it sleeps; the reader copies the message
// out before it reads it, so nothing the peer writes later can change a message being read.
// Lockstep makes one area per direction enough: a side writes its next message only after the
// peer's answer to its last, which the peer sends after copying it out. The socket carries
// nothing more: a waiting side looks at it every kLaneLookS, and its end (or anything arriving on
// it) is the peer's end. Where both sides' threads are pinned to one CPU, a waiting side first
// yields that CPU to its peer (sched_yield, up to kLaneYieldS) before it sleeps: the peer runs at
// once and the period needs no futex at all.
#pragma once

#include <capnp/message.h>
#include <capnp/serialize.h>
#include <kj/array.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "robot_rpc/address.h"
#include "robot_rpc/limits.h"

namespace fmp::robot_rpc {

// The socket failed: the peer is gone (closed inside a message, reset the connection), or what
// it sent is not a message this side reads (a frame over kMaxMessageWords, a bad segment table).
struct LinkError : std::runtime_error {
  LinkError(const std::string& what, bool disconnected) : std::runtime_error(what), disconnected(disconnected) {}
  bool disconnected;  // the peer is gone (otherwise: a malformed message)
};

// The first segment of a message built on the stack, in words: every message of the protocol
// but a TrialWorld with a long status text fits (a longer one takes the heap).
constexpr size_t kScratchWords = 128;

// A message to send, its first segment on the stack (no allocation per control period).
class OutMessage {
 public:
  OutMessage() : scratch_{}, builder_(kj::arrayPtr(scratch_, kScratchWords)) {}
  capnp::MessageBuilder& builder() { return builder_; }

 private:
  capnp::word scratch_[kScratchWords];
  capnp::MallocMessageBuilder builder_;
};

class MessageSocket {
 public:
  explicit MessageSocket(int fd);  // takes the socket over
  ~MessageSocket();
  MessageSocket(const MessageSocket&) = delete;
  MessageSocket& operator=(const MessageSocket&) = delete;

  int fd() const { return fd_; }
  // Sends the message, all of it (LinkError when the peer is gone; never SIGPIPE); on the socket,
  // pass_fd (>= 0) goes along with it (SCM_RIGHTS).
  void Send(capnp::MessageBuilder& message, int pass_fd = -1);

  enum class Got { kMessage, kClosed, kTimedOut };
  // Waits for the next message: kMessage (message() holds it until the next Receive), kClosed
  // (the peer closed the connection between two messages) or kTimedOut (nothing whole within
  // timeout_s; 0: wait for ever). LinkError for anything else.
  Got Receive(double timeout_s);
  capnp::MessageReader& message() { return *reader_; }
  // The descriptor that came with the last message received on the socket, now the caller's
  // (-1: none).
  int TakeReceivedFd();

  // From now on the messages travel through the lane in the memory of memfd (at least
  // LaneBytes() long; the caller keeps the descriptor), this side the client or the server, its
  // thread pinned to `cpu` (-1: not pinned). LinkError when it cannot be mapped.
  void AttachLane(int memfd, bool client, int cpu = -1);
  bool has_lane() const { return lane_ != nullptr; }

 private:
  struct Lane;
  void SendOnLane(capnp::MessageBuilder& message);
  Got ReceiveOnLane(double timeout_s);

  // The words of a whole message at the front of the buffer, or 0 while incomplete (LinkError
  // for one over the limit, which is never read).
  size_t WholeMessageWords();
  // recv(2) with SO_RCVTIMEO = timeout_s (set only when it changes): bytes read, 0 at the end of
  // the stream, -1 when it timed out.
  ssize_t ReadSome(double timeout_s);

  int fd_;
  kj::Array<capnp::word> buffer_;
  size_t have_bytes_ = 0;         // received, from the front of buffer_
  size_t message_bytes_ = 0;      // of them, the message handed out last
  double receive_timeout_s_ = 0;  // SO_RCVTIMEO as set (0: none)
  std::optional<capnp::FlatArrayMessageReader> reader_;
  int received_fd_ = -1;
  Lane* lane_ = nullptr;  // mapped by AttachLane, unmapped with the socket
};

// The lane's memory: a page holding the words of its two directions (0: to the server, 1: to the
// client), then an area of kMaxMessageWords words per direction, a message framed as on the
// socket. seq[d] counts the messages written in direction d; asleep[d] is set while d's reader
// sleeps on seq[d] (a futex) or is about to; bytes[d] is the length of the message in area d.
struct LaneWords {
  std::atomic<uint32_t> seq[2];
  std::atomic<uint32_t> asleep[2];
  std::atomic<uint32_t> bytes[2];
  // The CPU each side's thread is pinned to, plus one (0: not pinned, or not attached yet): side 0
  // the client, 1 the server. On one CPU a waiting side yields to its peer (kLaneYieldS).
  std::atomic<int32_t> cpu_plus_one[2];
};
static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t) && std::atomic<uint32_t>::is_always_lock_free,
              "a futex word is a plain 32-bit word");
constexpr size_t kLaneHeaderBytes = 4096;
constexpr size_t kLaneAreaBytes = kMaxMessageWords * sizeof(capnp::word);
// The size of a lane's memory, bytes.
size_t LaneBytes();
// Puts fd into the header's control data as the one descriptor passed along (SCM_RIGHTS);
// control holds CMSG_SPACE(sizeof(int)) bytes, zeroed.
void PassFd(msghdr& header, char* control, size_t control_bytes, int fd);
// A new lane's memory (a memfd of LaneBytes(), zero: no message yet), or -1 with errno.
int CreateLaneMemory();

// A connected stream socket to the address (TCP_NODELAY for tcp): fmp::Error (kIoError, file the
// address text) "cannot connect to the robot: ..." when it cannot connect within timeout_s.
int ConnectSocket(const Address& address, const std::string& text, double timeout_s);
// A listening socket at the address (a Unix socket path prepared by the caller); fmp::Error
// (kIoError) "cannot listen: ..." otherwise. A tcp port 0 is resolved into address.port.
int ListenSocket(Address& address, const std::string& text);

}  // namespace fmp::robot_rpc
