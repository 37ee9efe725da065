#pragma once
/// \file
/// Definitions of partrace/search/cross_entropy.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/cross_entropy.hpp>

namespace partrace::search {

PARTRACE_DECL void CrossEntropyOptions::validate() const {
  if (!(elite_fraction > 0.0 && elite_fraction < 1.0)) {
    throw std::invalid_argument("cross_entropy: elite_fraction must be in (0, 1), got " + std::to_string(elite_fraction));
  }
  if (static_cast<double>(samples_per_level) * elite_fraction < 1.0) {
    throw std::invalid_argument("cross_entropy: samples_per_level * elite_fraction must be >= 1, got samples_per_level = " +
                                std::to_string(samples_per_level));
  }
  if (final_samples < 2) throw std::invalid_argument("cross_entropy: final_samples must be >= 2, got " + std::to_string(final_samples));
  if (max_levels < 1) throw std::invalid_argument("cross_entropy: max_levels must be >= 1, got 0");
  if (threads < 1) throw std::invalid_argument("cross_entropy: threads must be >= 1, got " + std::to_string(threads));
}

}  // namespace partrace::search

namespace partrace::search {
namespace detail {

PARTRACE_DECL double log_likelihood_ratio(const std::vector<double>& z, const std::vector<double>& mean) {
  double value = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) value += mean[i] * (0.5 * mean[i] - z[i]);
  return value;
}

PARTRACE_DECL WeightedEstimate weighted_failure_estimate(const std::vector<Sample>& batch, const std::vector<double>& mean) {
  double sum = 0.0;
  double sum_squares = 0.0;
  for (const Sample& sample : batch) {
    if (!(sample.margin < 0.0)) continue;
    const double weight = std::exp(log_likelihood_ratio(sample.z, mean));
    sum += weight;
    sum_squares += weight * weight;
  }
  const double count = static_cast<double>(batch.size());
  const double estimate = sum / count;
  return {estimate, std::max(sum_squares / count - estimate * estimate, 0.0) / (count - 1.0)};
}

}  // namespace detail
}  // namespace partrace::search
