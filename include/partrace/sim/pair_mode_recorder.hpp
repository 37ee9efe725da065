#pragma once
/// \file
/// `PairModeRecorder`: the events stage of a TimeStepper's mini-step. After the solve, each
/// touched candidate pair's contact points are summarised into one contact mode (touching,
/// sliding, its point and normal, its normal impulse in N s) and handed to the
/// ContactEventTracker, which turns changes of mode into contact events.

#include <partrace/contact/contact_event.hpp>
#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/contact_settings.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace partrace {

/// Summarises contact points into pair modes and tracks their changes; sized when made, so that
/// recording never allocates.
class PairModeRecorder {
 public:
  /// For a world of `pair_count` candidate pairs whose contact problems hold up to `row_capacity` rows.
  PairModeRecorder(int pair_count, int row_capacity)
      : tracker_(pair_count),
        pair_modes_(static_cast<std::size_t>(pair_count)),
        pair_strongest_(static_cast<std::size_t>(pair_count), -std::numeric_limits<double>::infinity()),
        row_velocity_(Eigen::VectorXd::Zero(row_capacity)) {}

  /// Reports the mode of each pair in `touched_pairs` (the pairs with contact points in `problem`)
  /// after a mini-step of `h` seconds whose impulses `problem` holds. A point touches when it
  /// carries more than ContactSettings::impulse_threshold, or is within the touch distance now
  /// and at the step's end; it slides when loaded and its tangential speed exceeds slip_speed.
  /// The pair's point is the impulse-weighted mean of its loaded points (else its strongest
  /// point's), its normal that of the strongest point (the most loaded, or, unloaded, the deepest).
  void record(const contact::ContactProblem& problem, std::span<const int> touched_pairs, const contact::ContactSettings& settings,
              double h) {
    tracker_.begin_step();
    auto row_velocity = row_velocity_.head(problem.row_count());
    if (problem.row_count() > 0) problem.row_velocity_after(row_velocity);
    const auto impulse = problem.impulse();
    const auto& contacts = problem.contacts();
    for (const int pair : touched_pairs) {
      pair_modes_[pair] = contact::PairMode{};
      pair_strongest_[pair] = -std::numeric_limits<double>::infinity();
    }
    for (int c = 0; c < problem.contact_count(); ++c) {
      const int row = problem.normal_row(c);
      const contact::ContactConstraint& point = contacts[c];
      contact::PairMode& mode = pair_modes_[point.pair];
      const double normal_impulse = std::max(impulse(row), 0.0);
      const bool loaded = normal_impulse > settings.impulse_threshold;
      if (loaded || std::max(point.distance, point.distance + h * row_velocity(row)) <= settings.touch_distance) mode.touching = true;
      const int tangent = problem.tangent_row(c);
      const double slip_squared = row_velocity(tangent) * row_velocity(tangent) + row_velocity(tangent + 1) * row_velocity(tangent + 1);
      if (loaded && slip_squared > settings.slip_speed * settings.slip_speed) mode.sliding = true;
      const double strength = loaded ? normal_impulse : -1.0 - point.distance;
      if (strength > pair_strongest_[point.pair]) {
        pair_strongest_[point.pair] = strength;
        mode.normal = point.normal;
        if (mode.impulse == 0.0) mode.point = point.position;
      }
      if (loaded) {
        mode.point = (mode.point * mode.impulse + point.position * normal_impulse) / (mode.impulse + normal_impulse);
        mode.impulse += normal_impulse;
      }
    }
    for (const int pair : touched_pairs) tracker_.report(pair, pair_modes_[pair]);
  }

  /// Ends the mini-step that started at `time` (s): ContactEventTracker::finish_step, which fills
  /// each event with `describe(pair, event)` and hands it to `emit(event)`; returns the events.
  template <typename Describe, typename Emit>
  int finish_step(double time, Describe&& describe, Emit&& emit) {
    return tracker_.finish_step(time, std::forward<Describe>(describe), std::forward<Emit>(emit));
  }

  /// The mode of candidate pair `pair` after the last recorded mini-step.
  const contact::PairMode& mode(int pair) const { return tracker_.mode(pair); }

 private:
  contact::ContactEventTracker tracker_;
  std::vector<contact::PairMode> pair_modes_;  // (candidate pairs) the mode summary being built
  std::vector<double> pair_strongest_;         // (candidate pairs) strength of the point setting the normal
  Eigen::VectorXd row_velocity_;               // (rows) constraint-row velocities after the impulses
};

}  // namespace partrace
