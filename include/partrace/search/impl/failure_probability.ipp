#pragma once
/// \file
/// Definitions of partrace/search/failure_probability.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/failure_probability.hpp>

#include <stdexcept>

namespace partrace::search {
namespace detail {

PARTRACE_DECL ProbabilityInterval log_normal_interval(double estimate, double cv) {
  if (!(estimate > 0.0) || !std::isfinite(cv)) return {0.0, std::numeric_limits<double>::quiet_NaN()};
  const double spread = z_975 * std::sqrt(std::log1p(cv * cv));
  return {estimate * std::exp(-spread), std::min(1.0, estimate * std::exp(spread))};
}

PARTRACE_DECL double clopper_pearson_upper(std::size_t failures, std::size_t trials) {
  if (trials == 0 || failures > trials) {
    throw std::invalid_argument("clopper_pearson_upper: expected failures <= trials and trials >= 1, got " + std::to_string(failures) + " of " +
                                std::to_string(trials));
  }
  constexpr double tail = 0.025;
  if (failures == trials) return 1.0;
  if (failures == 0) return 1.0 - std::pow(tail, 1.0 / static_cast<double>(trials));
  const double n = static_cast<double>(trials);
  // P(Binomial(n, p) <= failures), from the log of each term; it falls as p grows.
  const auto at_most_failures = [&](double p) {
    double sum = 0.0;
    for (std::size_t j = 0; j <= failures; ++j) {
      const double k = static_cast<double>(j);
      sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) + (n - k) * std::log1p(-p));
    }
    return sum;
  };
  double low = 0.0;
  double high = 1.0;
  for (int halving = 0; halving < 200 && high - low > 1e-15; ++halving) {
    const double middle = 0.5 * (low + high);
    (at_most_failures(middle) > tail ? low : high) = middle;
  }
  return 0.5 * (low + high);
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
