#pragma once
/// \file
/// Definitions of partrace/analysis/sensitivity.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/sensitivity.hpp>

namespace partrace::analysis {

PARTRACE_DECL double area_under_curve(const std::vector<double>& positives, const std::vector<double>& negatives) {
  if (positives.empty() || negatives.empty()) throw std::invalid_argument("area_under_curve: both samples must be non-empty");
  struct Labelled {
    double value;
    bool positive;
  };
  std::vector<Labelled> pooled;
  pooled.reserve(positives.size() + negatives.size());
  for (double value : positives) pooled.push_back({value, true});
  for (double value : negatives) pooled.push_back({value, false});
  std::sort(pooled.begin(), pooled.end(), [](const Labelled& a, const Labelled& b) { return a.value < b.value; });
  double positive_rank_sum = 0.0;
  for (std::size_t first = 0; first < pooled.size();) {
    std::size_t last = first;
    while (last < pooled.size() && pooled[last].value == pooled[first].value) ++last;
    const double mid_rank = 0.5 * static_cast<double>(first + 1 + last);  // ranks first+1 .. last
    for (std::size_t i = first; i < last; ++i) {
      if (pooled[i].positive) positive_rank_sum += mid_rank;
    }
    first = last;
  }
  const double p = static_cast<double>(positives.size());
  const double n = static_cast<double>(negatives.size());
  return (positive_rank_sum - p * (p + 1.0) / 2.0) / (p * n);
}

PARTRACE_DECL std::vector<ParameterSensitivity> parameter_sensitivity(const TraceSet& traces) {
  struct Samples {
    std::vector<double> failures;
    std::vector<double> successes;
    bool finite = true;
  };
  std::map<std::string, Samples> by_parameter;
  for (const Trace* trace : traces) {
    if (trace->outcome == Outcome::numerical_failure) continue;
    for (const NamedValue& parameter : trace->parameters) {
      Samples& samples = by_parameter[parameter.name];
      samples.finite = samples.finite && std::isfinite(parameter.value);
      (trace->outcome == Outcome::failure ? samples.failures : samples.successes).push_back(parameter.value);
    }
  }
  std::vector<ParameterSensitivity> ranking;
  for (const auto& [name, samples] : by_parameter) {
    if (!samples.finite || samples.failures.empty() || samples.successes.empty()) continue;
    const auto [low, high] = std::minmax_element(samples.failures.begin(), samples.failures.end());
    const auto [low_s, high_s] = std::minmax_element(samples.successes.begin(), samples.successes.end());
    if (*low == *high && *low_s == *high_s && *low == *low_s) continue;
    ParameterSensitivity entry;
    entry.parameter = name;
    entry.auc = area_under_curve(samples.failures, samples.successes);
    entry.rank_biserial = 2.0 * entry.auc - 1.0;
    entry.direction = entry.rank_biserial > 0.0   ? Direction::larger_fails
                      : entry.rank_biserial < 0.0 ? Direction::smaller_fails
                                                  : Direction::no_difference;
    entry.failures = samples.failures.size();
    entry.successes = samples.successes.size();
    ranking.push_back(std::move(entry));
  }
  std::stable_sort(ranking.begin(), ranking.end(), [](const ParameterSensitivity& a, const ParameterSensitivity& b) {
    return std::abs(a.rank_biserial) > std::abs(b.rank_biserial);
  });
  return ranking;
}

}  // namespace partrace::analysis
