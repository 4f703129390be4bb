/// @file progress_log.hpp
/// Progress lines on stderr ("[12.3 s] ..."), and on a terminal a live bar (phase, items done,
/// elapsed time) kept below them. Thread-safe: every call locks.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace cli {

class ProgressLog {
 public:
  ProgressLog();
  /// Seconds since construction.
  double elapsed() const;
  /// One line, prefixed with the elapsed time.
  void line(const std::string& text);
  /// Sets the bar; @p total 0 removes it.
  void bar(const std::string& phase, std::size_t done, std::size_t total);

 private:
  void drawBar();  // with mutex_ held

  const std::chrono::steady_clock::time_point t0_;
  const bool live_;
  std::mutex mutex_;
  std::string phase_;
  std::size_t done_ = 0, total_ = 0;
};

}  // namespace cli
