// The robot link's transport (docs/ROBOT-RPC.md, "Protocol"): Cap'n Proto messages in the standard
// stream framing (a segment table, then the segments) over a blocking stream socket, one request
// and its reply at a time, written and read by plain system calls: per message one sendmsg(2) and
// (the reply arriving whole) one recv(2) into a buffer, with no event loop and no RPC layer.
// Both sides use it, robot-sim's connection threads and the client alike; the sockets are made by
// ConnectSocket and ListenSocket. Internal to robot_rpc.
#pragma once

#include <capnp/message.h>
#include <capnp/serialize.h>
#include <kj/array.h>
#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "robot_rpc/address.h"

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
  // Sends the message, all of it (LinkError when the peer is gone; never SIGPIPE).
  void Send(capnp::MessageBuilder& message);

  enum class Got { kMessage, kClosed, kTimedOut };
  // Waits for the next message: kMessage (message() holds it until the next Receive), kClosed
  // (the peer closed the connection between two messages) or kTimedOut (nothing whole within
  // timeout_s; 0: wait for ever). LinkError for anything else.
  Got Receive(double timeout_s);
  capnp::MessageReader& message() { return *reader_; }

 private:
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
};

// A connected stream socket to the address (TCP_NODELAY for tcp): fmp::Error (kIoError, file the
// address text) "cannot connect to the robot: ..." when it cannot connect within timeout_s.
int ConnectSocket(const Address& address, const std::string& text, double timeout_s);
// A listening socket at the address (a Unix socket path prepared by the caller); fmp::Error
// (kIoError) "cannot listen: ..." otherwise. A tcp port 0 is resolved into address.port.
int ListenSocket(Address& address, const std::string& text);

}  // namespace fmp::robot_rpc
