#pragma once
/// \file
/// `analyse`: the whole divergence analysis of an ensemble, one `GroupReport` per group — novel
/// events, novel sequences, novel outcomes, task-level statistics and parameter sensitivity.

#include <partrace/compilation.hpp>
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
PARTRACE_DECL GroupReport analyse_group(const TraceGroup& group, const AnalysisOptions& options);

/// Analyses every group of `traces` (split by Trace::group, ascending id). Throws
/// std::invalid_argument when `options` are out of range (naming the field) or a group has two
/// traces with one particle index.
PARTRACE_DECL std::vector<GroupReport> analyse(const std::vector<Trace>& traces, const AnalysisOptions& options = {});

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/group_report.ipp>
#endif
