#pragma once
/// \file
/// `ProgressReporter`: the progress line the shipped binaries keep on standard error while
/// particles run — done/total, particles per second, estimated time left.

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <ostream>
#include <string>

namespace partrace::io {

/// Reports completed particles as one self-overwriting line (`\r`), at most every `interval`
/// seconds, and a final line with a line break. Silent when quiet. Thread-safe: worker threads
/// call `completed` as their particles finish.
class ProgressReporter {
 public:
  using Clock = std::chrono::steady_clock;

  /// Reports on `total` particles to `out` (default: standard error) every `interval` s at most;
  /// nothing at all when `quiet`.
  explicit ProgressReporter(std::size_t total, bool quiet = false, std::ostream& out = std::cerr, double interval = 0.5)
      : total_(total), quiet_(quiet), out_(out), interval_(interval), start_(Clock::now()), last_print_(start_) {}

  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Counts `count` more finished particles; prints when `interval` has passed since the last line.
  void completed(std::size_t count = 1) {
    const std::lock_guard lock(mutex_);
    done_ += count;
    if (quiet_) return;
    const Clock::time_point now = Clock::now();
    if (std::chrono::duration<double>(now - last_print_).count() < interval_) return;
    last_print_ = now;
    out_ << '\r' << padded(line(now)) << std::flush;
  }

  /// Prints the final line (done/total, rate, elapsed time) and a line break.
  void finish() {
    const std::lock_guard lock(mutex_);
    if (quiet_ || finished_) return;
    finished_ = true;
    const Clock::time_point now = Clock::now();
    char elapsed[64];
    std::snprintf(elapsed, sizeof elapsed, " in %.1f s", std::chrono::duration<double>(now - start_).count());
    out_ << (printed_length_ > 0 ? "\r" : "") << padded(line(now, false) + elapsed) << '\n' << std::flush;
  }

  /// Particles finished so far.
  std::size_t done() const {
    const std::lock_guard lock(mutex_);
    return done_;
  }

 private:
  /// "  done/total particles  rate/s  ETA s", the ETA left out when `with_eta` is false.
  std::string line(Clock::time_point now, bool with_eta = true) const {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
    char text[160];
    const int length = std::snprintf(text, sizeof text, "%zu/%zu particles  %.1f /s", done_, total_, rate);
    if (with_eta && rate > 0.0 && done_ < total_) {
      const double remaining = static_cast<double>(total_ - done_) / rate;
      std::snprintf(text + length, sizeof text - static_cast<std::size_t>(length), "  ETA %.0f s", remaining);
    }
    return text;
  }

  /// `text` padded with spaces to cover the line printed before it; remembers its length.
  std::string padded(std::string text) {
    const std::size_t length = text.size();
    if (text.size() < printed_length_) text.resize(printed_length_, ' ');
    printed_length_ = length;
    return text;
  }

  std::size_t total_;
  bool quiet_;
  std::ostream& out_;
  double interval_;
  Clock::time_point start_;
  Clock::time_point last_print_;
  std::size_t done_ = 0;
  std::size_t printed_length_ = 0;  // of the last line printed; 0 before the first
  bool finished_ = false;
  mutable std::mutex mutex_;
};

}  // namespace partrace::io
