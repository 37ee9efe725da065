#pragma once
/// \file
/// Cross-entropy importance sampling (Rubinstein & Kroese; multi-level form as in Kurtz & Song
/// 2013): the sampling density is N(mu, I) in the standard-normal space, its mean moved level by
/// level toward the failure domain. Each level draws N points from the current density, takes
/// the `elite_fraction` quantile of their margins (or 0, once that many fail) as the level, and
/// moves mu to the likelihood-weighted mean of the points within it, which minimises the
/// cross-entropy to the optimal density restricted to the level. When the level reaches 0 the
/// mean is moved once more, to the failing points, and `final_samples` fresh points from that
/// density give the estimate
///   P = 1/N sum 1[margin < 0] w(z),  w(z) = phi(z) / phi(z - mu) = exp(|mu|^2 / 2 - mu . z),
/// with exact likelihood ratios, its coefficient of variation from the sample variance of the
/// weighted indicators and a normal 95 % interval (clipped at 0). With no failing sample among
/// the final ones the estimate is 0, and `ci95` is [0, the upper end of the two-sided 95 %
/// Clopper-Pearson interval of the first level's failures in its N samples]: that level is drawn
/// from the model's own density (mu = 0), so the bound holds exactly, while the shifted samples
/// bound nothing without a bound on the likelihood ratio over a failure domain none of them saw
/// (with no failure anywhere: 1 - 0.025^(1/N), plain Monte Carlo's bound). The family keeps unit
/// variances: adapting a covariance from p0 N elite points is unreliable in 15 dimensions, while a
/// mean shift to the design point already captures a nearly linear limit state.
///
/// Deterministic as subset simulation is: evaluation k gets index first_index + k and its point is
/// drawn from the stream (seed, index, search_stream).

#include <partrace/compilation.hpp>
#include <partrace/search/subset_simulation.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::search {

/// How cross-entropy importance sampling runs.
struct CrossEntropyOptions {
  std::size_t samples_per_level = 1000;  ///< N, samples of each adaptation level
  double elite_fraction = 0.1;           ///< rho: the quantile of the margins taken as the next level
  std::size_t final_samples = 2000;      ///< samples of the final importance-sampling estimate
  std::size_t max_levels = 20;           ///< adaptation levels at most
  std::uint64_t seed = 1;                ///< seed of the search's draws
  std::size_t first_index = 0;           ///< evaluation index of the first sample
  int threads = 1;                       ///< worker threads evaluating each batch
  std::size_t failing_kept = 100;        ///< failing samples kept in the report, at most

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

namespace detail {

/// log(phi(z) / phi(z - mean)) = |mean|^2 / 2 - mean . z.
PARTRACE_DECL double log_likelihood_ratio(const std::vector<double>& z, const std::vector<double>& mean);

/// The importance-sampling estimate of P(margin < 0) from `batch` drawn from N(mean, I), and
/// the variance of that estimate.
struct WeightedEstimate {
  double estimate = 0.0;
  double variance = 0.0;
};
PARTRACE_DECL WeightedEstimate weighted_failure_estimate(const std::vector<Sample>& batch, const std::vector<double>& mean);

}  // namespace detail

/// Estimates P(margin < 0) of `limit_state` by cross-entropy importance sampling (see the file
/// comment); throws std::invalid_argument for bad options or a limit state without coordinates.
template <LimitState L>
FailureProbability cross_entropy(const L& limit_state, const CrossEntropyOptions& options) {
  options.validate();
  const std::size_t dimensions = limit_state.dimensions();
  if (dimensions == 0) throw std::invalid_argument("cross_entropy: the limit state has no coordinates");
  FailureProbability result;
  result.method = "cross-entropy";
  std::size_t next_index = options.first_index;
  std::vector<double> mean(dimensions, 0.0);
  auto draw_and_evaluate = [&](std::size_t count) {
    std::vector<Sample> batch(count);
    for (Sample& sample : batch) {
      sample.index = next_index++;
      RandomStream stream(options.seed, sample.index, search_stream);
      sample.z.resize(dimensions);
      for (std::size_t i = 0; i < dimensions; ++i) sample.z[i] = mean[i] + stream.normal();
    }
    result.numerical_failures += detail::evaluate_margins(limit_state, batch, options.threads);
    result.simulations += batch.size();
    detail::keep_failing(batch, options.failing_kept, result.failing);
    return batch;
  };
  // The weighted mean of the points with margin <= level: the cross-entropy update of the mean.
  auto move_mean = [&](const std::vector<Sample>& batch, double level) {
    std::vector<double> log_weights;
    for (const Sample& sample : batch) {
      if (sample.margin <= level) log_weights.push_back(detail::log_likelihood_ratio(sample.z, mean));
    }
    const double largest = *std::max_element(log_weights.begin(), log_weights.end());
    std::vector<double> moved(dimensions, 0.0);
    double total = 0.0;
    std::size_t k = 0;
    for (const Sample& sample : batch) {
      if (!(sample.margin <= level)) continue;
      const double weight = std::exp(log_weights[k++] - largest);
      total += weight;
      for (std::size_t i = 0; i < dimensions; ++i) moved[i] += weight * sample.z[i];
    }
    for (double& coordinate : moved) coordinate /= total;
    mean = std::move(moved);
  };
  const std::size_t elite = static_cast<std::size_t>(std::ceil(static_cast<double>(options.samples_per_level) * options.elite_fraction));
  std::size_t nominal_failures = 0;  // failing samples of the first level, drawn from N(0, I)
  for (std::size_t level_number = 0; level_number < options.max_levels; ++level_number) {
    std::vector<Sample> batch = draw_and_evaluate(options.samples_per_level);
    if (level_number == 0) {
      nominal_failures = static_cast<std::size_t>(std::count_if(batch.begin(), batch.end(), [](const Sample& s) { return s.margin < 0.0; }));
    }
    std::vector<double> margins;
    for (const Sample& sample : batch) margins.push_back(sample.margin);
    std::nth_element(margins.begin(), margins.begin() + static_cast<std::ptrdiff_t>(elite - 1), margins.end());
    const double level = std::max(margins[elite - 1], 0.0);
    result.thresholds.push_back(level);
    result.convergence.push_back({result.simulations, detail::weighted_failure_estimate(batch, mean).estimate});
    move_mean(batch, level);
    if (level == 0.0) break;
  }
  const detail::WeightedEstimate final_estimate = detail::weighted_failure_estimate(draw_and_evaluate(options.final_samples), mean);
  result.estimate = final_estimate.estimate;
  if (result.estimate > 0.0) {
    const double standard_error = std::sqrt(final_estimate.variance);
    result.cv = standard_error / result.estimate;
    result.ci95 = {std::max(result.estimate - detail::z_975 * standard_error, 0.0), std::min(result.estimate + detail::z_975 * standard_error, 1.0)};
  } else {
    result.ci95 = {0.0, detail::clopper_pearson_upper(nominal_failures, options.samples_per_level)};
  }
  result.convergence.push_back({result.simulations, result.estimate});
  std::sort(result.failing.begin(), result.failing.end(), [](const Sample& a, const Sample& b) { return a.index < b.index; });
  return result;
}

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/cross_entropy.ipp>
#endif
