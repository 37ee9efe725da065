#pragma once
/// \file
/// `analyse`: the whole divergence analysis of an ensemble, one `GroupReport` per group — novel
/// events, novel sequences, novel outcomes, task-level statistics and parameter sensitivity.

#include <partrace/analysis/analysis_options.hpp>
#include <partrace/analysis/novel_events.hpp>
#include <partrace/analysis/outcome_outliers.hpp>
#include <partrace/analysis/sensitivity.hpp>
#include <partrace/analysis/sequence_clusters.hpp>
#include <partrace/analysis/task_outcomes.hpp>
#include <partrace/analysis/trace_set.hpp>

#include <cstddef>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::analysis {

/// Everything the analysis found in one group of traces.
struct GroupReport {
  int group = 0;                                  ///< Trace::group
  std::string name;                               ///< Trace::group_name
  std::size_t particles = 0;                      ///< number of traces in the group
  OutcomeCounts outcomes;                         ///< how they ended
  std::map<std::string, std::size_t> failure_kinds;  ///< task failures per kind (count_failure_kinds)
  SuccessRate success;                            ///< rate and Wilson 95 % interval, numerical failures excluded
  TimeToFailure time_to_failure;                  ///< Kaplan-Meier, successes censored
  std::vector<SequenceCluster> clusters;          ///< contact-sequence clusters, largest first
  std::vector<NovelEvent> novel_events;           ///< rarest first
  std::vector<OutcomeOutlier> outliers;           ///< outcome outliers within clusters
  std::vector<ParameterSensitivity> sensitivity;  ///< ranked by |rank-biserial|
};

/// Analyses one group. Throws std::invalid_argument when two of its traces share a particle index.
inline GroupReport analyse_group(const TraceGroup& group, const AnalysisOptions& options) {
  std::set<std::size_t> seen;
  for (const Trace* trace : group.traces) {
    if (!seen.insert(trace->index).second) {
      throw std::invalid_argument("analyse: group " + std::to_string(group.group) +
                                  " has two traces with particle index " + std::to_string(trace->index));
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

/// Analyses every group of `traces` (split by Trace::group, ascending id). Throws
/// std::invalid_argument when `options` are out of range (naming the field) or a group has two
/// traces with one particle index.
inline std::vector<GroupReport> analyse(const std::vector<Trace>& traces, const AnalysisOptions& options = {}) {
  options.validate();
  std::vector<GroupReport> reports;
  for (const TraceGroup& group : split_by_group(traces)) reports.push_back(analyse_group(group, options));
  return reports;
}

}  // namespace partrace::analysis
