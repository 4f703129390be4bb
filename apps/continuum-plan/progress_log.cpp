#include "progress_log.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "continuum/io/file_io.hpp"

namespace cli {

ProgressLog::ProgressLog()
    : t0_(std::chrono::steady_clock::now()), live_(::isatty(STDERR_FILENO) == 1) {}

double ProgressLog::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void ProgressLog::line(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_) std::cerr << "\r\033[K";
  std::cerr << "[" << continuum::formatFixed(elapsed(), 1) << " s] " << text << '\n';
  drawBar();
  std::cerr << std::flush;
}

void ProgressLog::bar(const std::string& phase, std::size_t done, std::size_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool had_bar = total_ > 0;
  phase_ = phase;
  done_ = done;
  total_ = total;
  if (total == 0 && had_bar && live_) std::cerr << "\r\033[K" << std::flush;
  drawBar();
}

void ProgressLog::drawBar() {
  if (!live_ || total_ == 0) return;
  const int width = 30;
  const int filled = static_cast<int>(width * done_ / total_);
  std::cerr << "\r\033[K" << phase_ << " [" << std::string(filled, '#')
            << std::string(width - filled, '.') << "] " << done_ << "/" << total_ << "  "
            << continuum::formatFixed(elapsed(), 0) << " s" << std::flush;
}

}  // namespace cli
