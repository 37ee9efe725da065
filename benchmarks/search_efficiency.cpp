// How many fewer limit-state evaluations subset simulation and cross-entropy importance sampling
// need than plain Monte Carlo for the same coefficient of variation, on linear limit states
// beta - sum(z) / sqrt(d) with exact P = Phi(-beta). For each probability and estimator it runs
// the estimator with `repetitions` seeds, measures the empirical cv of the estimates and the mean
// simulations spent, and compares with the (1 - p) / (p cv^2) samples plain Monte Carlo needs for
// that cv. Prints one JSON line per (estimator, dimensions, probability).
//
//   search_efficiency [--repetitions N (default 100)]
#include <partrace/io/option_parser.hpp>
#include <partrace/search/cross_entropy.hpp>
#include <partrace/search/subset_simulation.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

using namespace partrace::search;

namespace {

template <class Estimate>
void measure(const char* method, std::size_t dimensions, double probability, int repetitions, Estimate estimate) {
  const double beta = -normal_quantile(probability);
  const auto limit_state = function_limit_state(dimensions, [beta, dimensions](std::span<const double> z) {
    double sum = 0.0;
    for (double value : z) sum += value;
    return beta - sum / std::sqrt(static_cast<double>(dimensions));
  });
  std::vector<double> estimates;
  double simulations = 0.0;
  double reported_cv = 0.0;
  int covering = 0;
  for (int seed = 1; seed <= repetitions; ++seed) {
    const FailureProbability result = estimate(limit_state, static_cast<std::uint64_t>(seed));
    estimates.push_back(result.estimate);
    simulations += static_cast<double>(result.simulations) / repetitions;
    reported_cv += result.cv / repetitions;
    covering += result.ci95.low <= probability && probability <= result.ci95.high;
  }
  double mean = 0.0;
  for (double value : estimates) mean += value / repetitions;
  double variance = 0.0;
  for (double value : estimates) variance += (value - mean) * (value - mean) / (repetitions - 1);
  const double cv = std::sqrt(variance) / mean;
  const double monte_carlo = (1.0 - probability) / (probability * cv * cv);
  std::printf(
      "{\"benchmark\": \"search_efficiency\", \"method\": \"%s\", \"dimensions\": %zu, \"probability\": %.3g, \"repetitions\": %d, "
      "\"mean_estimate\": %.4g, \"empirical_cv\": %.4f, \"reported_cv\": %.4f, \"ci95_coverage\": %.3f, \"mean_simulations\": %.1f, "
      "\"monte_carlo_samples_for_same_cv\": %.4g, \"sample_factor\": %.1f}\n",
      method, dimensions, probability, repetitions, mean, cv, reported_cv, static_cast<double>(covering) / repetitions, simulations, monte_carlo,
      monte_carlo / simulations);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 100;
  partrace::io::OptionParser parser("search_efficiency",
                                    "Simulations subset simulation and cross-entropy need against plain Monte Carlo, as JSON lines.");
  parser.add_option("--repetitions", "N", "seeds per estimator and probability", &repetitions, {.min = 2, .max = 100000});
  if (const std::optional<int> exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
  for (std::size_t dimensions : {std::size_t{2}, std::size_t{15}}) {
    for (double probability : {1e-4, 1e-5, 1e-6}) {
      measure("subset", dimensions, probability, repetitions, [](const auto& limit_state, std::uint64_t seed) {
        SubsetSimulationOptions options;
        options.seed = seed;
        return subset_simulation(limit_state, options);
      });
      measure("cross-entropy", dimensions, probability, repetitions, [](const auto& limit_state, std::uint64_t seed) {
        CrossEntropyOptions options;
        options.seed = seed;
        return cross_entropy(limit_state, options);
      });
    }
  }
}
