#include "robot_rpc/buffered_stream.h"

#include <algorithm>
#include <cstring>

namespace fmp::robot_rpc {

size_t BufferedStream::Take(kj::byte* out, size_t max) {
  const size_t n = std::min(max, end_ - begin_);
  std::memcpy(out, buffer_ + begin_, n);
  begin_ += n;
  return n;
}

kj::Promise<size_t> BufferedStream::tryRead(void* buffer, size_t min_bytes, size_t max_bytes) {
  kj::byte* out = static_cast<kj::byte*>(buffer);
  const size_t have = Take(out, max_bytes);
  if (have >= min_bytes) return have;
  // A read larger than the buffer goes straight into the caller's memory.
  if (max_bytes - have >= kReadBufferBytes)
    return inner_->tryRead(out + have, min_bytes - have, max_bytes - have).then([have](size_t n) { return have + n; });
  begin_ = end_ = 0;
  return inner_->tryRead(buffer_, min_bytes - have, kReadBufferBytes)
      .then([this, out, have, min_bytes, max_bytes](size_t n) {
        end_ = n;
        const size_t more = Take(out + have, max_bytes - have);
        // Fewer than min_bytes only at the end of the stream, as the inner stream said.
        (void)min_bytes;
        return have + more;
      });
}

kj::Promise<void> BufferedStream::write(const void* buffer, size_t size) {
  if (!coalesce_) return inner_->write(buffer, size);
  KJ_IF_MAYBE (e, write_error_) {
    return kj::cp(*e);
  }
  Queue(static_cast<const kj::byte*>(buffer), size);
  return kj::READY_NOW;
}

kj::Promise<void> BufferedStream::write(kj::ArrayPtr<const kj::ArrayPtr<const kj::byte>> pieces) {
  if (!coalesce_) return inner_->write(pieces);
  KJ_IF_MAYBE (e, write_error_) {
    return kj::cp(*e);
  }
  for (const auto& piece : pieces) Queue(piece.begin(), piece.size());
  return kj::READY_NOW;
}

void BufferedStream::Queue(const kj::byte* data, size_t size) {
  pending_.addAll(data, data + size);
  if (flush_scheduled_) return;
  flush_scheduled_ = true;
  flushes_.add(kj::evalLast([this] { return Flush(); }));
}

kj::Promise<void> BufferedStream::Flush() {
  flush_scheduled_ = false;
  // One write at a time: a flush asked for while one is in flight runs when that one is done.
  if (writing_ || pending_.empty()) return kj::READY_NOW;
  writing_ = true;
  flushing_ = kj::mv(pending_);
  pending_ = kj::Vector<kj::byte>();
  return inner_->write(flushing_.begin(), flushing_.size()).then([this]() -> kj::Promise<void> {
    writing_ = false;
    return Flush();
  });
}

void BufferedStream::taskFailed(kj::Exception&& e) {
  // The peer is gone: the reads see it too; the writes from here on fail with it.
  if (write_error_ == nullptr) write_error_ = kj::mv(e);
}

}  // namespace fmp::robot_rpc
