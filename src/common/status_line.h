// A status line on stderr for the long runs of a tool that has no fraction to show (graph-build,
// plan-synth on large decompositions): the stage and the seconds spent so far, redrawn twice a
// second by a thread of its own, first drawn after kStatusDelay (a quick run shows nothing), and
// erased at the end. Enabled by the tool only when stderr is a terminal and not --quiet, so that
// logs and pipelines never see it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace fmp {

// Runs shorter than this draw no status line.
constexpr std::chrono::milliseconds kStatusDelay{1000};
// The line is redrawn this often.
constexpr std::chrono::milliseconds kStatusPeriod{500};

class StatusLine {
 public:
  StatusLine(std::string tool, bool enabled);
  ~StatusLine();  // erases the line (if drawn) and stops the thread
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;
  // What the tool does now, e.g. "Path-Synthesis"; thread-safe.
  void Stage(const std::string& what);

 private:
  void Run();
  std::string tool_;
  bool enabled_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, drawn_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::thread thread_;
};

}  // namespace fmp
