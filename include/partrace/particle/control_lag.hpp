#pragma once
/// \file
/// Control lag: a command reaches the plant after a delay plus a jitter re-drawn every control
/// iteration.

#include <partrace/compilation.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace partrace {

/// The delay between a controller's decision and its effect on the plant.
struct ControlLag {
  double delay = 0.0;   ///< s, the particle's mean lag
  double jitter = 0.0;  ///< s, half-width of the uniform jitter added to the delay at every iteration

  /// Throws std::invalid_argument naming the field if a value is negative or not finite.
  void validate() const;
};

/// Commands in flight between the controller and the plant: a fixed-capacity queue ordered by
/// the time each takes effect. Sized when made; pushing and releasing never allocate.
class CommandPipeline {
 public:
  /// Holds up to `capacity` commands of `size` entries; the plant starts with a zero command.
  CommandPipeline(int size, int capacity)
      : times_(capacity, std::numeric_limits<double>::infinity()), commands_(size, capacity), active_(Eigen::VectorXd::Zero(size)) {}

  /// Schedules `command` (issued at `now`) to take effect at now + delay + jitter, the jitter
  /// drawn uniformly in [-jitter, jitter] from `jitter_stream` and the total kept >= 0. Commands
  /// never overtake each other. Returns the time it takes effect; throws std::length_error when
  /// more commands are in flight than the capacity (a lag many control periods long).
  template <typename Command>
  double push(const Eigen::MatrixBase<Command>& command, double now, const ControlLag& lag, sampling::RandomStream& jitter_stream) {
    if (count_ == static_cast<int>(times_.size())) {
      throw std::length_error("CommandPipeline: more than " + std::to_string(times_.size()) +
                              " commands in flight; the control lag spans too many control periods");
    }
    const double jitter = lag.jitter > 0.0 ? jitter_stream.uniform(-lag.jitter, lag.jitter) : 0.0;
    double when = now + std::max(0.0, lag.delay + jitter);
    if (count_ > 0) when = std::max(when, times_[index(count_ - 1)]);
    const int slot = index(count_);
    times_[slot] = when;
    commands_.col(slot) = command;
    ++count_;
    return when;
  }

  /// Makes every command due by `now` (s) the active one.
  void release(double now);

  /// When the next command in flight takes effect (infinity if none).
  double next_release() const { return count_ > 0 ? times_[head_] : std::numeric_limits<double>::infinity(); }
  /// The command the plant sees now.
  const Eigen::VectorXd& active() const { return active_; }

 private:
  int index(int offset) const { return (head_ + offset) % static_cast<int>(times_.size()); }

  std::vector<double> times_;
  Eigen::MatrixXd commands_;
  Eigen::VectorXd active_;
  int head_ = 0;
  int count_ = 0;
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/control_lag.ipp>
#endif
