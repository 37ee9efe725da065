#pragma once
/// \file
/// Definitions of partrace/analysis/statistics.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/statistics.hpp>

namespace partrace::analysis {

PARTRACE_DECL double median(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("median: no values");
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle), values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle));
  return 0.5 * (lower + upper);
}

PARTRACE_DECL std::vector<double> robust_z_scores(const std::vector<double>& values) {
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

PARTRACE_DECL ProportionInterval wilson_interval(std::size_t successes, std::size_t trials, double z) {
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
