#pragma once
/// \file
/// Time to failure with right-censoring: the Kaplan-Meier survival curve, its restricted mean and
/// its median.

#include <partrace/compilation.hpp>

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
  double at(double time) const;
};

/// The Kaplan-Meier estimator: at each distinct failure time t with d failures among n traces
/// still observed (time >= t; a trace censored at t is still at risk at t), S drops by the factor
/// (1 - d / n). Throws std::invalid_argument on a negative or non-finite time.
PARTRACE_DECL SurvivalCurve kaplan_meier(std::vector<SurvivalObservation> observations);

/// s: the restricted mean time to failure, the area under S(t) from 0 to the curve's horizon. With
/// censoring the plain mean is not identifiable; this is the mean of min(time to failure,
/// horizon), so it equals the horizon when nothing failed.
PARTRACE_DECL double restricted_mean(const SurvivalCurve& curve);

/// s: the median time to failure, the first time at which S(t) <= 1/2; empty when the curve never
/// gets that low (fewer than half are seen to fail).
PARTRACE_DECL std::optional<double> median_survival(const SurvivalCurve& curve);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/survival.ipp>
#endif
