#pragma once
/// \file
/// Robust location and spread (median, median absolute deviation, robust z-scores) and the Wilson
/// score interval for a binomial proportion.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace partrace::analysis {

/// The median of `values` (the mean of the two middle values for an even count). Throws
/// std::invalid_argument when `values` is empty.
inline double median(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("median: no values");
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle), values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle));
  return 0.5 * (lower + upper);
}

/// Robust z-scores (Iglewicz and Hoaglin's modified z-score), one per value:
/// `0.6745 (x - median) / MAD`, where MAD is the median absolute deviation from the median; the
/// factor makes the score comparable to a standard normal z for normal data. When more than half
/// the values are equal (MAD = 0) the mean absolute deviation, scaled by 1.2533 to the same
/// reference, takes its place; when every value is equal all scores are 0.
inline std::vector<double> robust_z_scores(const std::vector<double>& values) {
  std::vector<double> scores(values.size(), 0.0);
  if (values.empty()) return scores;
  const double centre = median(values);
  std::vector<double> deviations(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) deviations[i] = std::abs(values[i] - centre);
  double scale = median(deviations) / 0.6745;
  if (scale == 0.0) {
    double mean_deviation = 0.0;
    for (double deviation : deviations) mean_deviation += deviation;
    mean_deviation /= static_cast<double>(deviations.size());
    scale = 1.253314 * mean_deviation;
  }
  if (scale == 0.0) return scores;
  for (std::size_t i = 0; i < values.size(); ++i) scores[i] = (values[i] - centre) / scale;
  return scores;
}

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
inline ProportionInterval wilson_interval(std::size_t successes, std::size_t trials, double z = z_95) {
  if (successes > trials) throw std::invalid_argument("wilson_interval: more successes than trials");
  if (trials == 0) return {};
  const double n = static_cast<double>(trials);
  const double rate = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (rate + z2 / (2.0 * n)) / denominator;
  const double half_width = z / denominator * std::sqrt(rate * (1.0 - rate) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half_width), std::min(1.0, centre + half_width)};
}

}  // namespace partrace::analysis
