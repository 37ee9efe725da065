#pragma once
/// \file
/// Definitions of partrace/search/failure_probability.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/failure_probability.hpp>

namespace partrace::search {
namespace detail {

PARTRACE_DECL ProbabilityInterval log_normal_interval(double estimate, double cv) {
  if (!(estimate > 0.0) || !std::isfinite(cv)) return {0.0, std::numeric_limits<double>::quiet_NaN()};
  const double spread = z_975 * std::sqrt(std::log1p(cv * cv));
  return {estimate * std::exp(-spread), std::min(1.0, estimate * std::exp(spread))};
}

PARTRACE_DECL void keep_failing(const std::vector<Sample>& samples, std::size_t capacity, std::vector<Sample>& failing) {
  for (const Sample& sample : samples) {
    if (failing.size() >= capacity) return;
    if (!(sample.margin < 0.0)) continue;
    const bool known = std::any_of(failing.begin(), failing.end(), [&](const Sample& kept) { return kept.index == sample.index; });
    if (!known) failing.push_back(sample);
  }
}

}  // namespace detail
}  // namespace partrace::search
