#pragma once
/// \file
/// `ProgressReporter`: the progress line the shipped binaries keep on standard error while
/// particles run — done/total, particles per second, estimated time left.

#include <partrace/compilation.hpp>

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
  void completed(std::size_t count = 1);

  /// Prints the final line (done/total, rate, elapsed time) and a line break.
  void finish();

  /// Particles finished so far.
  std::size_t done() const;

 private:
  /// "  done/total particles  rate/s  ETA s", the ETA left out when `with_eta` is false.
  std::string line(Clock::time_point now, bool with_eta = true) const;

  /// `text` padded with spaces to cover the line printed before it; remembers its length.
  std::string padded(std::string text);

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

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/progress.ipp>
#endif
