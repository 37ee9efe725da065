#pragma once
/// \file
/// Definitions of partrace/search/subset_simulation.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/subset_simulation.hpp>

namespace partrace::search {

PARTRACE_DECL void SubsetSimulationOptions::validate() const {
  if (!(level_probability > 0.0 && level_probability < 1.0)) {
    throw std::invalid_argument("subset_simulation: level_probability must be in (0, 1), got " + std::to_string(level_probability));
  }
  const double seeds = static_cast<double>(samples_per_level) * level_probability;
  const auto chains = static_cast<std::size_t>(std::llround(seeds));
  if (chains < 1 || std::abs(seeds - static_cast<double>(chains)) > 1e-9 || samples_per_level % chains != 0 ||
      chains == samples_per_level) {
    throw std::invalid_argument(
        "subset_simulation: samples_per_level * level_probability must be a whole number of chains that divides "
        "samples_per_level, got samples_per_level = " +
        std::to_string(samples_per_level) + ", level_probability = " + std::to_string(level_probability));
  }
  if (!(std::isfinite(proposal_spread) && proposal_spread > 0.0)) {
    throw std::invalid_argument("subset_simulation: proposal_spread must be positive, got " + std::to_string(proposal_spread));
  }
  if (max_levels < 1) throw std::invalid_argument("subset_simulation: max_levels must be >= 1, got 0");
  if (threads < 1) throw std::invalid_argument("subset_simulation: threads must be >= 1, got " + std::to_string(threads));
}

}  // namespace partrace::search

namespace partrace::search {
namespace detail {

PARTRACE_DECL double level_variance_factor(const std::vector<char>& indicator, std::size_t chains, std::size_t chain_length) {
  const double n = static_cast<double>(indicator.size());
  const double p = static_cast<double>(std::count(indicator.begin(), indicator.end(), char{1})) / n;
  if (p <= 0.0) return std::numeric_limits<double>::infinity();
  if (p >= 1.0) return 0.0;
  double gamma = 0.0;
  for (std::size_t lag = 1; lag < chain_length; ++lag) {
    double joint = 0.0;
    for (std::size_t c = 0; c < chains; ++c) {
      for (std::size_t k = 0; k + lag < chain_length; ++k) joint += indicator[c * chain_length + k] * indicator[c * chain_length + k + lag];
    }
    const double pairs = n - static_cast<double>(lag * chains);
    const double correlation = (joint / pairs - p * p) / (p * (1.0 - p));
    gamma += 2.0 * (1.0 - static_cast<double>(lag * chains) / n) * correlation;
  }
  return (1.0 - p) / (n * p) * (1.0 + gamma);
}

PARTRACE_DECL std::vector<double> modified_metropolis_candidate(const std::vector<double>& current, double spread, RandomStream& stream) {
  std::vector<double> candidate = current;
  for (std::size_t i = 0; i < current.size(); ++i) {
    const double proposal = std::fma(spread, stream.normal(), current[i]);
    const double density_ratio = std::exp(-0.5 * (proposal * proposal - current[i] * current[i]));
    if (stream.uniform01() < density_ratio) candidate[i] = proposal;
  }
  return candidate;
}

}  // namespace detail
}  // namespace partrace::search
