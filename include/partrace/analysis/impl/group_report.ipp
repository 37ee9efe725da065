#pragma once
/// \file
/// Definitions of partrace/analysis/group_report.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/group_report.hpp>

namespace partrace::analysis {

PARTRACE_DECL GroupReport analyse_group(const TraceGroup& group, const AnalysisOptions& options) {
  std::set<std::size_t> seen;
  for (const Trace* trace : group.traces) {
    if (!seen.insert(trace->index).second) {
      throw std::invalid_argument("analyse: group " + std::to_string(group.group) + " has two traces with particle index " +
                                  std::to_string(trace->index));
    }
  }
  GroupReport report;
  report.group = group.group;
  report.name = group.name;
  report.particles = group.traces.size();
  report.outcomes = count_outcomes(group.traces);
  report.failure_kinds = count_failure_kinds(group.traces);
  report.success = success_rate(report.outcomes);
  report.time_to_failure = time_to_failure(group.traces);
  report.clusters = cluster_sequences(group.traces, options);
  report.novel_events = find_novel_events(group.traces, options);
  report.outliers = find_outcome_outliers(group.traces, report.clusters, options);
  report.sensitivity = parameter_sensitivity(group.traces);
  return report;
}

PARTRACE_DECL std::vector<GroupReport> analyse(const std::vector<Trace>& traces, const AnalysisOptions& options) {
  options.validate();
  std::vector<GroupReport> reports;
  for (const TraceGroup& group : split_by_group(traces)) reports.push_back(analyse_group(group, options));
  return reports;
}

}  // namespace partrace::analysis
