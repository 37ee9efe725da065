#pragma once
/// \file
/// Novel outcomes to similar events: within a cluster of traces that went through the same
/// contacts, the traces whose task metrics (or final state) are outliers by a robust z-score.

#include <partrace/compilation.hpp>
#include <partrace/analysis/analysis_options.hpp>
#include <partrace/analysis/sequence_clusters.hpp>
#include <partrace/analysis/statistics.hpp>
#include <partrace/analysis/trace_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace partrace::analysis {

/// A trace whose outcome differs from those of its sequence cluster.
struct OutcomeOutlier {
  std::size_t particle = 0;  ///< Trace::index
  std::size_t cluster = 0;   ///< position of its cluster in the group's cluster list
  std::string metric;        ///< metric name, or `final_state[i]`
  double value = 0.0;        ///< the metric's value, in its own unit
  double score = 0.0;        ///< robust z-score within the cluster (see robust_z_scores)
};

namespace detail {

/// One number searched for outliers: a metric by name, or a component of the final state.
struct OutcomeQuantity {
  std::string name;                                  ///< metric name, or `final_state[i]`
  std::optional<std::size_t> final_state_component;  ///< set for a final-state component

  /// Its value in `trace`, if the trace has it.
  std::optional<double> value_in(const Trace& trace) const;
};

/// The quantities searched in `members`: the chosen metrics (or every metric the members carry,
/// in order of first appearance), then the final-state components when asked for.
PARTRACE_DECL std::vector<OutcomeQuantity> outcome_quantities(const std::vector<const Trace*>& members,
                                                              const AnalysisOptions& options);

}  // namespace detail

/// The outcome outliers of one group, given its sequence clusters (from cluster_sequences on the
/// same `traces`, whose particle indices must be unique). Per cluster with at least
/// `options.min_outlier_cluster_size` members and per outcome, the members with a finite value
/// are scored; a score beyond `options.outlier_threshold` in magnitude is an outlier. Ordered by
/// cluster, then quantity (see detail::outcome_quantities), then particle.
PARTRACE_DECL std::vector<OutcomeOutlier> find_outcome_outliers(const TraceSet& traces,
                                                                const std::vector<SequenceCluster>& clusters,
                                                                const AnalysisOptions& options);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/outcome_outliers.ipp>
#endif
