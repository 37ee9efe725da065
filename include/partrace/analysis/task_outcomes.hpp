#pragma once
/// \file
/// Task-level divergence: how many traces of a group succeeded or failed (and of which kind), the
/// success rate with its Wilson interval, and the time to failure (Kaplan-Meier, successes censored at their end).

#include <partrace/compilation.hpp>
#include <partrace/analysis/statistics.hpp>
#include <partrace/analysis/survival.hpp>
#include <partrace/analysis/trace_set.hpp>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace partrace::analysis {

/// How the traces of a group ended.
struct OutcomeCounts {
  std::size_t success = 0;            ///< Outcome::success
  std::size_t failure = 0;            ///< Outcome::failure
  std::size_t numerical_failure = 0;  ///< Outcome::numerical_failure

  /// Every trace counted.
  std::size_t total() const { return success + failure + numerical_failure; }
};

/// Counts the outcomes of `traces`.
PARTRACE_DECL OutcomeCounts count_outcomes(const TraceSet& traces);

/// How many task failures of `traces` there are of each kind: a failure's kind is its
/// outcome_detail up to the first ": " (the class a model's failure_class puts there, e.g.
/// "finger_tap"), or the whole detail when it has none ("base roll beyond pi/2").
PARTRACE_DECL std::map<std::string, std::size_t> count_failure_kinds(const TraceSet& traces);

/// The task success rate. Numerical failures are left out of the denominator: they say the
/// simulator could not go on, not that the robot failed its task, so counting them either way
/// would bias the rate. Their number is reported beside it (OutcomeCounts) so it is never hidden.
struct SuccessRate {
  std::optional<double> rate;  ///< successes / (successes + failures); empty when both are 0
  ProportionInterval ci95;     ///< Wilson score 95 % interval ([0, 1] when empty)
};

/// The success rate of `counts`, numerical failures excluded.
PARTRACE_DECL SuccessRate success_rate(const OutcomeCounts& counts);

/// Time to failure of a group. A failure is observed at its end time; a success, and a numerical
/// failure (the run stopped, but the robot had not failed), is censored at its end time.
struct TimeToFailure {
  SurvivalCurve survival;        ///< Kaplan-Meier estimate
  double mean = 0.0;             ///< s: restricted mean up to `survival.horizon` (see restricted_mean)
  std::optional<double> median;  ///< s: empty when fewer than half are seen to fail
};

/// The time to failure of `traces`.
PARTRACE_DECL TimeToFailure time_to_failure(const TraceSet& traces);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/task_outcomes.ipp>
#endif
