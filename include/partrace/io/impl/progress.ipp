#pragma once
/// \file
/// Definitions of partrace/io/progress.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/progress.hpp>

namespace partrace::io {

PARTRACE_DECL void ProgressReporter::completed(std::size_t count) {
  const std::lock_guard lock(mutex_);
  done_ += count;
  if (quiet_) return;
  const Clock::time_point now = Clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_) return;
  last_print_ = now;
  out_ << '\r' << padded(line(now)) << std::flush;
}

PARTRACE_DECL void ProgressReporter::finish() {
  const std::lock_guard lock(mutex_);
  if (quiet_ || finished_) return;
  finished_ = true;
  const Clock::time_point now = Clock::now();
  char elapsed[64];
  std::snprintf(elapsed, sizeof elapsed, " in %.1f s", std::chrono::duration<double>(now - start_).count());
  out_ << (printed_length_ > 0 ? "\r" : "") << padded(line(now, false) + elapsed) << '\n' << std::flush;
}

PARTRACE_DECL std::size_t ProgressReporter::done() const {
  const std::lock_guard lock(mutex_);
  return done_;
}

PARTRACE_DECL std::string ProgressReporter::line(Clock::time_point now, bool with_eta) const {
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

PARTRACE_DECL std::string ProgressReporter::padded(std::string text) {
  const std::size_t length = text.size();
  if (text.size() < printed_length_) text.resize(printed_length_, ' ');
  printed_length_ = length;
  return text;
}

}  // namespace partrace::io
