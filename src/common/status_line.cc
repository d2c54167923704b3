#include "common/status_line.h"

#include <cstdio>

namespace fmp {

StatusLine::StatusLine(std::string tool, bool enabled) : tool_(std::move(tool)), enabled_(enabled) {
  if (enabled_) thread_ = std::thread([this] { Run(); });
}

StatusLine::~StatusLine() {
  if (!enabled_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  if (drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
}

void StatusLine::Stage(const std::string& what) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = what;
}

void StatusLine::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (wake_.wait_for(lock, kStatusDelay, [this] { return stop_; })) return;
  do {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%s: %s, %.0f s\033[K", tool_.c_str(), stage_.c_str(), s);
    std::fflush(stderr);
    drawn_ = true;
  } while (!wake_.wait_for(lock, kStatusPeriod, [this] { return stop_; }));
}

}  // namespace fmp
