// A byte stream with a read buffer, under each side's Cap'n Proto RPC connection
// (docs/ROBOT-RPC.md, "Threads and costs"): Cap'n Proto reads a message in pieces (its first word,
// its segment table, its segments) and every piece of an unbuffered socket is a read(2); this one
// reads what the socket holds, up to kReadBufferBytes, in one call and hands the pieces out of
// memory. With coalesce_writes, the messages written while the event loop runs go out in one
// write(2) when it is about to wait for I/O (kj::evalLast): the client's Finish of a call (which
// Cap'n Proto sends when the answer is released) then travels with its next call, and the server
// wakes once per control period instead of twice. Internal to robot_rpc.
#pragma once

#include <kj/async-io.h>
#include <kj/vector.h>

#include <cstddef>

namespace fmp::robot_rpc {

// The read buffer, bytes: a control period's messages are well under 1 KiB.
constexpr size_t kReadBufferBytes = 8192;

class BufferedStream final : public kj::AsyncIoStream, private kj::TaskSet::ErrorHandler {
 public:
  explicit BufferedStream(kj::Own<kj::AsyncIoStream> inner, bool coalesce_writes = false)
      : inner_(kj::mv(inner)), coalesce_(coalesce_writes), flushes_(*this) {}

  kj::Promise<size_t> tryRead(void* buffer, size_t min_bytes, size_t max_bytes) override;
  kj::Promise<void> write(const void* buffer, size_t size) override;
  kj::Promise<void> write(kj::ArrayPtr<const kj::ArrayPtr<const kj::byte>> pieces) override;
  kj::Promise<void> whenWriteDisconnected() override { return inner_->whenWriteDisconnected(); }
  void shutdownWrite() override { inner_->shutdownWrite(); }
  void abortRead() override { inner_->abortRead(); }
  void getsockopt(int level, int option, void* value, kj::uint* length) override {
    inner_->getsockopt(level, option, value, length);
  }
  void setsockopt(int level, int option, const void* value, kj::uint length) override {
    inner_->setsockopt(level, option, value, length);
  }
  void getsockname(struct sockaddr* addr, kj::uint* length) override { inner_->getsockname(addr, length); }
  void getpeername(struct sockaddr* addr, kj::uint* length) override { inner_->getpeername(addr, length); }

 private:
  // Copies up to max bytes of the buffer into out, returns how many.
  size_t Take(kj::byte* out, size_t max);
  // Queues bytes for the next flush (coalesce_writes), scheduling one.
  void Queue(const kj::byte* data, size_t size);
  kj::Promise<void> Flush();
  void taskFailed(kj::Exception&& e) override;

  kj::Own<kj::AsyncIoStream> inner_;
  kj::byte buffer_[kReadBufferBytes];
  size_t begin_ = 0, end_ = 0;  // the buffered bytes not handed out yet
  bool coalesce_;
  kj::Vector<kj::byte> pending_;   // written, not flushed yet
  kj::Vector<kj::byte> flushing_;  // being written by the flush in flight
  bool flush_scheduled_ = false;
  bool writing_ = false;                  // a write of flushing_ in flight
  kj::Maybe<kj::Exception> write_error_;  // the first failed flush: every later write fails with it
  kj::TaskSet flushes_;
};

}  // namespace fmp::robot_rpc
