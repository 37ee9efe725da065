#pragma once
/// \file
/// Time to failure with right-censoring: the Kaplan-Meier survival curve, its restricted mean and
/// its median.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

namespace partrace::analysis {

/// One observation of a time to failure: either the failure was seen at `time`, or the trace
/// ended at `time` without failing (right-censored: it would have failed later, if at all).
struct SurvivalObservation {
  double time = 0.0;    ///< s
  bool failed = false;  ///< true: failed at `time`; false: censored at `time`
};

/// A Kaplan-Meier estimate: a right-continuous step function that starts at 1 at time 0 and
/// drops at each distinct failure time.
struct SurvivalCurve {
  std::vector<double> times;     ///< s: 0, then each distinct failure time, ascending
  std::vector<double> survival;  ///< probability of not having failed by `times[i]`, same length
  double horizon = 0.0;          ///< s: the last observed time (failure or censoring); the curve is known up to here

  /// S(t): the estimated probability of not having failed by `time` (s), for 0 <= time <= horizon.
  double at(double time) const {
    const auto after = std::upper_bound(times.begin(), times.end(), time);
    if (after == times.begin()) return 1.0;
    return survival[static_cast<std::size_t>(after - times.begin()) - 1];
  }
};

/// The Kaplan-Meier estimator: at each distinct failure time t with d failures among n traces
/// still observed (time >= t; a trace censored at t is still at risk at t), S drops by the factor
/// (1 - d / n). Throws std::invalid_argument on a negative or non-finite time.
inline SurvivalCurve kaplan_meier(std::vector<SurvivalObservation> observations) {
  for (const SurvivalObservation& observation : observations) {
    if (!(std::isfinite(observation.time) && observation.time >= 0.0)) {
      throw std::invalid_argument("kaplan_meier: times must be finite and at least 0");
    }
  }
  std::sort(observations.begin(), observations.end(),
            [](const SurvivalObservation& a, const SurvivalObservation& b) { return a.time < b.time; });
  SurvivalCurve curve;
  curve.times.push_back(0.0);
  curve.survival.push_back(1.0);
  double survival = 1.0;
  std::size_t at_risk = observations.size();
  for (std::size_t first = 0; first < observations.size();) {
    std::size_t last = first;
    std::size_t failures = 0;
    while (last < observations.size() && observations[last].time == observations[first].time) {
      if (observations[last].failed) ++failures;
      ++last;
    }
    if (failures > 0) {
      survival *= 1.0 - static_cast<double>(failures) / static_cast<double>(at_risk);
      if (observations[first].time == 0.0) {
        curve.survival.front() = survival;
      } else {
        curve.times.push_back(observations[first].time);
        curve.survival.push_back(survival);
      }
    }
    at_risk -= last - first;
    first = last;
  }
  curve.horizon = observations.empty() ? 0.0 : observations.back().time;
  return curve;
}

/// s: the restricted mean time to failure, the area under S(t) from 0 to the curve's horizon. With
/// censoring the plain mean is not identifiable; this is the mean of min(time to failure,
/// horizon), so it equals the horizon when nothing failed.
inline double restricted_mean(const SurvivalCurve& curve) {
  double area = 0.0;
  for (std::size_t i = 0; i < curve.times.size(); ++i) {
    const double until = i + 1 < curve.times.size() ? curve.times[i + 1] : curve.horizon;
    area += curve.survival[i] * std::max(0.0, until - curve.times[i]);
  }
  return area;
}

/// s: the median time to failure, the first time at which S(t) <= 1/2; empty when the curve never
/// gets that low (fewer than half are seen to fail).
inline std::optional<double> median_survival(const SurvivalCurve& curve) {
  for (std::size_t i = 0; i < curve.times.size(); ++i) {
    if (curve.survival[i] <= 0.5) return curve.times[i];
  }
  return std::nullopt;
}

}  // namespace partrace::analysis
