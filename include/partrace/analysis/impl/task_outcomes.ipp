#pragma once
/// \file
/// Definitions of partrace/analysis/task_outcomes.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/task_outcomes.hpp>

namespace partrace::analysis {

PARTRACE_DECL OutcomeCounts count_outcomes(const TraceSet& traces) {
  OutcomeCounts counts;
  for (const Trace* trace : traces) {
    switch (trace->outcome) {
      case Outcome::success:
        ++counts.success;
        break;
      case Outcome::failure:
        ++counts.failure;
        break;
      case Outcome::numerical_failure:
        ++counts.numerical_failure;
        break;
    }
  }
  return counts;
}

PARTRACE_DECL std::map<std::string, std::size_t> count_failure_kinds(const TraceSet& traces) {
  std::map<std::string, std::size_t> kinds;
  for (const Trace* trace : traces) {
    if (trace->outcome != Outcome::failure) continue;
    const std::string& detail = trace->outcome_detail;
    ++kinds[detail.substr(0, detail.find(": "))];
  }
  return kinds;
}

PARTRACE_DECL SuccessRate success_rate(const OutcomeCounts& counts) {
  const std::size_t trials = counts.success + counts.failure;
  SuccessRate result;
  if (trials > 0) result.rate = static_cast<double>(counts.success) / static_cast<double>(trials);
  result.ci95 = wilson_interval(counts.success, trials);
  return result;
}

PARTRACE_DECL TimeToFailure time_to_failure(const TraceSet& traces) {
  std::vector<SurvivalObservation> observations;
  observations.reserve(traces.size());
  for (const Trace* trace : traces) observations.push_back({trace->end_time, trace->outcome == Outcome::failure});
  TimeToFailure result;
  result.survival = kaplan_meier(std::move(observations));
  result.mean = restricted_mean(result.survival);
  result.median = median_survival(result.survival);
  return result;
}

}  // namespace partrace::analysis
