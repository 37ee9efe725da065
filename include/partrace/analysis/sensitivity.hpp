#pragma once
/// \file
/// Parameter sensitivity: how well each sampled parameter separates the failures of a group from
/// its successes (Mann-Whitney AUC and rank-biserial correlation), ranked.

#include <partrace/compilation.hpp>
#include <partrace/analysis/trace_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace partrace::analysis {

/// Which way a parameter pushes toward failure.
enum class Direction {
  larger_fails,   ///< failures have larger values
  smaller_fails,  ///< failures have smaller values
  no_difference,  ///< AUC exactly 1/2
};

/// The phrase written in reports for `direction`.
constexpr std::string_view to_string(Direction direction) {
  switch (direction) {
    case Direction::larger_fails:
      return "failures have larger values";
    case Direction::smaller_fails:
      return "failures have smaller values";
    case Direction::no_difference:
      return "no difference";
  }
  return "unknown";
}

/// The area under the ROC curve of `positives` against `negatives` (the Mann-Whitney U statistic
/// divided by the number of pairs): the probability that a random positive exceeds a random
/// negative, ties counting one half. Computed from mid-ranks of the pooled sample, so ties cost
/// nothing extra. Throws std::invalid_argument when either sample is empty.
PARTRACE_DECL double area_under_curve(const std::vector<double>& positives, const std::vector<double>& negatives);

/// How one sampled parameter relates to failure within a group.
struct ParameterSensitivity {
  std::string parameter;                           ///< Trace::parameters name
  double auc = 0.5;                                ///< P(value of a failure > value of a success), ties one half
  double rank_biserial = 0.0;                      ///< 2 auc - 1, in [-1, 1]: +1 every failure above every success
  Direction direction = Direction::no_difference;  ///< sign of rank_biserial
  std::size_t failures = 0;                        ///< failures that carry the parameter
  std::size_t successes = 0;                       ///< successes that carry the parameter
};

/// The sensitivity of every sampled parameter of `traces`, ranked by |rank-biserial| descending
/// (ties: by name). Only successes and failures take part (numerical failures say nothing about
/// the task); parameters that are constant over those traces, or missing from every failure or
/// every success, or non-finite somewhere, are skipped. Empty unless both outcomes occur.
PARTRACE_DECL std::vector<ParameterSensitivity> parameter_sensitivity(const TraceSet& traces);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/sensitivity.ipp>
#endif
