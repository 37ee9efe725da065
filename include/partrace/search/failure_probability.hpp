#pragma once
/// \file
/// `FailureProbability`: what a rare-event estimator reports — the estimate of P(margin < 0), its
/// coefficient of variation, a 95 % interval, the simulations spent, the failing samples found
/// (each replayable from its point and evaluation index) and the estimate's convergence.

#include <partrace/compilation.hpp>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace partrace::search {

/// One evaluated sample: its standard-normal point, evaluation index and margin. For a
/// ParticleLimitState, `limit_state.params(z)` are its true parameters and
/// `particle.run(params, seed, index)` replays it.
struct Sample {
  std::vector<double> z;  ///< the point in the standard-normal space
  std::size_t index = 0;  ///< the evaluation index (the particle index of its noise streams)
  double margin = 0.0;    ///< the limit state's value there
};

/// The estimate after a number of simulations, for the convergence plot.
struct ConvergencePoint {
  std::size_t simulations = 0;  ///< evaluations spent so far
  double estimate = 0.0;        ///< the estimate of P(margin < 0) then
};

/// A 95 % interval of a probability.
struct ProbabilityInterval {
  double low = 0.0;   ///< lower end
  double high = 0.0;  ///< upper end
};

/// The report of a rare-event estimator.
struct FailureProbability {
  std::string method;                         ///< "subset" or "cross-entropy"
  double estimate = 0.0;                      ///< P(margin < 0)
  double cv = std::numeric_limits<double>::infinity();  ///< coefficient of variation of the estimate
  ProbabilityInterval ci95;                   ///< 95 % interval; with no failure found, [0, an upper bound] (each estimator says how)
  std::size_t simulations = 0;                ///< evaluations of the limit state spent
  std::vector<double> thresholds;             ///< the intermediate levels of the margin, in order
  std::vector<Sample> failing;                ///< failing samples found (margin < 0), by index, at most the kept number
  std::size_t numerical_failures = 0;         ///< evaluations whose simulation failed numerically (counted as failed)
  std::vector<ConvergencePoint> convergence;  ///< the estimate after each level
};

namespace detail {

/// z of a standard normal quantile at 97.5 %.
inline constexpr double z_975 = 1.959963984540054;

/// The 95 % interval of a positive estimate with coefficient of variation cv under a log-normal
/// approximation, estimate exp(-+1.96 sqrt(ln(1 + cv^2))): the product of level probabilities is
/// skewed, and the interval stays within (0, infinity).
PARTRACE_DECL ProbabilityInterval log_normal_interval(double estimate, double cv);

/// The upper end of the two-sided 95 % Clopper-Pearson interval of a binomial proportion seen
/// `failures` times in `trials` independent trials: the p at which P(Binomial(trials, p) <=
/// failures) = 0.025. With no failure it is 1 - 0.025^(1 / trials), about 3.7 / trials, so that
/// [0, it] is the 95 % interval the estimators report elsewhere; the one-sided 95 % bound, 1 -
/// 0.05^(1 / trials) (the "rule of three", about 3 / trials), is the smaller figure some tools
/// quote. Throws std::invalid_argument for failures > trials or no trial.
PARTRACE_DECL double clopper_pearson_upper(std::size_t failures, std::size_t trials);

/// Keeps the failing samples among `samples`, at most `capacity` in all, in evaluation order.
PARTRACE_DECL void keep_failing(const std::vector<Sample>& samples, std::size_t capacity, std::vector<Sample>& failing);

}  // namespace detail

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/failure_probability.ipp>
#endif
