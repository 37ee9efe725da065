#pragma once
/// \file
/// Subset simulation (Au & Beck 2001): P(margin < 0) as a product of conditional probabilities
/// of nested levels {margin <= b_1} > {margin <= b_2} > ... > {margin < 0}, each about
/// `level_probability` (p0) of the one before, so a failure of probability 1e-5 costs about
/// 5 levels of N samples rather than 1e7 Monte Carlo samples.
///
/// Level 0 draws N points of the standard-normal space independently. Each later level starts
/// Markov chains from the p0 N points of lowest margin and grows each to 1 / p0 points with the
/// modified Metropolis algorithm: every coordinate is proposed by a Gaussian random walk of
/// `proposal_spread` standard deviations and kept with probability min(1, phi(z') / phi(z)); the
/// candidate is accepted when its margin is within the level, else the chain repeats its point.
/// The chains leave N(0, I) conditioned on the level invariant, so every sample is a valid
/// particle of the model's own distributions. The coefficient of variation follows Au & Beck's
/// eq. 29: each level i contributes delta_i^2 = (1 - p) / (N p) (1 + gamma), gamma from the
/// correlation of the level indicator along the chains. `cv` takes the levels as uncorrelated,
/// sqrt(sum delta_i^2), as OpenTURNS and UQLab report it; but each level's chains start from the
/// one before's samples, and where the margin depends on few coordinates the levels correlate, so
/// that cv understates the scatter (a 2-d linear limit state at 1e-4: 0.44 measured over 100
/// seeds, 0.31 reported; benchmarks/search_efficiency). The 95 % interval therefore uses Au &
/// Beck's bound for fully correlated levels, sum delta_i, in the log-normal interval of
/// failure_probability.hpp: conservative in many dimensions, about right in one or two.
///
/// When the last level (the budget's `max_levels`) holds no failing sample the estimate is 0 and
/// its cv infinite, and `ci95` is [0, p0^L u] with L the levels before it and u = 1 - 0.025^(1/N)
/// the upper end of the two-sided 95 % Clopper-Pearson interval of 0 failures in N samples
/// (detail::clopper_pearson_upper): P(fail) = P(level L) P(fail | level L), the first factor is
/// p0^L by the choice of thresholds, and the second is bounded as for N independent trials. With
/// `max_levels = 1` that is plain Monte Carlo's exact bound. For L >= 1 it takes p0^L as known and
/// the level's N chain samples as independent; they are correlated, so its 95 % is then nominal
/// (the bound is what reliability tools report for the samples spent), and it lies far above a
/// truth the budget cannot reach (P(Z > 8) = 6e-16 with N = 100 and 3 levels: 3.6e-4).
///
/// Deterministic: evaluation k of a run gets index `first_index + k` (level 0 first, then each
/// level's chain steps in chain order), and its random draws come from the stream (seed, index,
/// search_stream), so the result depends only on the limit state and the options, never on
/// `threads`. Each step's candidates are evaluated as one parallel batch.

#include <partrace/compilation.hpp>
#include <partrace/sampling/random_stream.hpp>
#include <partrace/search/detail/parallel_map.hpp>
#include <partrace/search/failure_probability.hpp>
#include <partrace/search/limit_state.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::search {

/// The random stream of the searches' own draws (points, proposals, acceptances), apart from
/// the particles' noise streams and any stream a model takes from `user_stream`.
inline constexpr StreamId search_stream = user_stream(0x5ea2c4);

/// How subset simulation runs.
struct SubsetSimulationOptions {
  std::size_t samples_per_level = 1000;  ///< N, samples per level
  double level_probability = 0.1;        ///< p0: conditional probability of each intermediate level
  double proposal_spread = 1.0;          ///< standard deviation of each coordinate's random-walk proposal (standard-normal units)
  std::size_t max_levels = 20;           ///< levels at most (the estimate then stops at p0^max_levels resolution)
  std::uint64_t seed = 1;                ///< seed of the search's draws (and of a particle limit state's noise, which has its own)
  std::size_t first_index = 0;           ///< evaluation index of the first sample
  int threads = 1;                       ///< worker threads evaluating each batch
  std::size_t failing_kept = 100;        ///< failing samples kept in the report, at most

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

namespace detail {

/// Evaluates the margins of `batch` in parallel; returns how many failed numerically.
template <LimitState L>
std::size_t evaluate_margins(const L& limit_state, std::vector<Sample>& batch, int threads) {
  parallel_for(batch.size(), threads, [&](std::size_t k) { batch[k].margin = static_cast<double>(limit_state.margin(batch[k].z, batch[k].index)); });
  return static_cast<std::size_t>(std::count_if(batch.begin(), batch.end(), [](const Sample& s) { return s.margin == numerical_failure_margin; }));
}

/// Au & Beck's squared coefficient of variation of a level's probability estimate, from the
/// indicators of its samples laid out as `chains` chains of `chain_length`, chain by chain.
PARTRACE_DECL double level_variance_factor(const std::vector<char>& indicator, std::size_t chains, std::size_t chain_length);

/// The candidate of a modified Metropolis step from `current`, drawn from `stream`.
PARTRACE_DECL std::vector<double> modified_metropolis_candidate(const std::vector<double>& current, double spread, RandomStream& stream);

}  // namespace detail

/// Estimates P(margin < 0) of `limit_state` by subset simulation (see the file comment); throws
/// std::invalid_argument for bad options or a limit state without coordinates.
template <LimitState L>
FailureProbability subset_simulation(const L& limit_state, const SubsetSimulationOptions& options) {
  options.validate();
  const std::size_t dimensions = limit_state.dimensions();
  if (dimensions == 0) throw std::invalid_argument("subset_simulation: the limit state has no coordinates");
  const std::size_t n = options.samples_per_level;
  const auto chains = static_cast<std::size_t>(std::llround(static_cast<double>(n) * options.level_probability));
  const std::size_t chain_length = n / chains;
  FailureProbability result;
  result.method = "subset";
  std::size_t next_index = options.first_index;
  auto evaluate = [&](std::vector<Sample>& batch) {
    result.numerical_failures += detail::evaluate_margins(limit_state, batch, options.threads);
    result.simulations += batch.size();
    detail::keep_failing(batch, options.failing_kept, result.failing);
  };

  std::vector<Sample> level(n);
  for (Sample& sample : level) {
    sample.index = next_index++;
    RandomStream stream(options.seed, sample.index, search_stream);
    sample.z.resize(dimensions);
    for (double& coordinate : sample.z) coordinate = stream.normal();
  }
  evaluate(level);
  std::size_t level_chain_length = 1;  // level 0's samples are independent
  double product = 1.0;                // p0^level
  double cv_squared = 0.0;
  double cv_bound = 0.0;  // sum of the levels' cvs
  auto add_level = [&](double level_cv_squared) {
    cv_squared += level_cv_squared;
    cv_bound += std::sqrt(level_cv_squared);
  };
  for (std::size_t level_number = 0;; ++level_number) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return level[a].margin < level[b].margin || (level[a].margin == level[b].margin && level[a].index < level[b].index);
    });
    const std::size_t failures = static_cast<std::size_t>(std::count_if(level.begin(), level.end(), [](const Sample& s) { return s.margin < 0.0; }));
    const std::size_t level_chains = n / level_chain_length;
    if (failures >= chains || level_number + 1 == options.max_levels) {
      std::vector<char> failed(n);
      for (std::size_t k = 0; k < n; ++k) failed[k] = level[k].margin < 0.0;
      result.estimate = product * static_cast<double>(failures) / static_cast<double>(n);
      add_level(detail::level_variance_factor(failed, level_chains, level_chain_length));
      result.convergence.push_back({result.simulations, result.estimate});
      break;
    }
    const double threshold = 0.5 * (level[order[chains - 1]].margin + level[order[chains]].margin);
    std::vector<char> inside(n);
    for (std::size_t k = 0; k < n; ++k) inside[k] = level[k].margin <= threshold;
    add_level(detail::level_variance_factor(inside, level_chains, level_chain_length));
    result.thresholds.push_back(threshold);
    result.convergence.push_back({result.simulations, product * static_cast<double>(failures) / static_cast<double>(n)});
    product *= options.level_probability;

    // Grow a chain from each of the p0 N lowest samples, one parallel batch per step.
    std::vector<Sample> next_level(n);
    for (std::size_t c = 0; c < chains; ++c) next_level[c * chain_length] = level[order[c]];
    for (std::size_t step = 1; step < chain_length; ++step) {
      std::vector<Sample> candidates;
      std::vector<std::size_t> candidate_chain;
      for (std::size_t c = 0; c < chains; ++c) {
        const Sample& current = next_level[c * chain_length + step - 1];
        const std::size_t index = next_index++;
        RandomStream stream(options.seed, index, search_stream);
        std::vector<double> z = detail::modified_metropolis_candidate(current.z, options.proposal_spread, stream);
        next_level[c * chain_length + step] = current;
        if (z == current.z) continue;  // no coordinate moved: the chain repeats its point unevaluated
        candidates.push_back({std::move(z), index, 0.0});
        candidate_chain.push_back(c);
      }
      evaluate(candidates);
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        if (candidates[k].margin <= threshold) next_level[candidate_chain[k] * chain_length + step] = std::move(candidates[k]);
      }
    }
    level = std::move(next_level);
    level_chain_length = chain_length;
  }
  result.cv = std::sqrt(cv_squared);
  result.ci95 = result.estimate > 0.0 ? detail::log_normal_interval(result.estimate, cv_bound)
                                      : ProbabilityInterval{0.0, product * detail::clopper_pearson_upper(0, n)};
  std::sort(result.failing.begin(), result.failing.end(), [](const Sample& a, const Sample& b) { return a.index < b.index; });
  return result;
}

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/subset_simulation.ipp>
#endif
