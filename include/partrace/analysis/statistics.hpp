#pragma once
/// \file
/// Robust location and spread (median, median absolute deviation, robust z-scores) and the Wilson
/// score interval for a binomial proportion.

#include <partrace/compilation.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace partrace::analysis {

/// The median of `values` (the mean of the two middle values for an even count). Throws
/// std::invalid_argument when `values` is empty.
PARTRACE_DECL double median(std::vector<double> values);

/// Robust z-scores (Iglewicz and Hoaglin's modified z-score), one per value:
/// `0.6745 (x - median) / MAD`, where MAD is the median absolute deviation from the median; the
/// factor makes the score comparable to a standard normal z for normal data. When more than half
/// the values are equal (MAD = 0) the mean absolute deviation, scaled by 1.2533 to the same
/// reference, takes its place; when every value is equal all scores are 0.
PARTRACE_DECL std::vector<double> robust_z_scores(const std::vector<double>& values);

/// A two-sided confidence interval for a proportion, both ends in [0, 1].
struct ProportionInterval {
  double low = 0.0;   ///< lower end
  double high = 1.0;  ///< upper end
};

/// The standard normal quantile for a two-sided 95 % interval.
inline constexpr double z_95 = 1.959963984540054;

/// The Wilson score interval for `successes` out of `trials` at normal quantile `z` (default:
/// 95 %). Unlike the plain normal interval it stays inside [0, 1] and keeps close to its nominal
/// coverage for small counts and rates near 0 or 1. With no trials it is [0, 1].
PARTRACE_DECL ProportionInterval wilson_interval(std::size_t successes, std::size_t trials, double z = z_95);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/statistics.ipp>
#endif
