#pragma once
/// \file
/// Novel outcomes to similar events: within a cluster of traces that went through the same
/// contacts, the traces whose task metrics (or final state) are outliers by a robust z-score.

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
  std::optional<double> value_in(const Trace& trace) const {
    if (!final_state_component) return trace.metric(name);
    if (*final_state_component < trace.final_state.size()) return trace.final_state[*final_state_component];
    return std::nullopt;
  }
};

/// The quantities searched in `members`: the chosen metrics (or every metric the members carry,
/// in order of first appearance), then the final-state components when asked for.
inline std::vector<OutcomeQuantity> outcome_quantities(const std::vector<const Trace*>& members,
                                                       const AnalysisOptions& options) {
  std::vector<OutcomeQuantity> quantities;
  if (options.outlier_metrics.empty()) {
    std::map<std::string, bool> seen;
    for (const Trace* trace : members) {
      for (const NamedValue& metric : trace->metrics) {
        if (!seen[metric.name]) quantities.push_back({metric.name, std::nullopt});
        seen[metric.name] = true;
      }
    }
  } else {
    for (const std::string& name : options.outlier_metrics) quantities.push_back({name, std::nullopt});
  }
  if (options.outliers_on_final_state) {
    std::size_t components = 0;
    for (const Trace* trace : members) components = std::max(components, trace->final_state.size());
    for (std::size_t i = 0; i < components; ++i) quantities.push_back({"final_state[" + std::to_string(i) + "]", i});
  }
  return quantities;
}

}  // namespace detail

/// The outcome outliers of one group, given its sequence clusters (from cluster_sequences on the
/// same `traces`, whose particle indices must be unique). Per cluster with at least
/// `options.min_outlier_cluster_size` members and per outcome, the members with a finite value
/// are scored; a score beyond `options.outlier_threshold` in magnitude is an outlier. Ordered by
/// cluster, then quantity (see detail::outcome_quantities), then particle.
inline std::vector<OutcomeOutlier> find_outcome_outliers(const TraceSet& traces,
                                                         const std::vector<SequenceCluster>& clusters,
                                                         const AnalysisOptions& options) {
  std::map<std::size_t, const Trace*> by_particle;
  for (const Trace* trace : traces) by_particle.emplace(trace->index, trace);
  std::vector<OutcomeOutlier> outliers;
  for (std::size_t cluster = 0; cluster < clusters.size(); ++cluster) {
    if (clusters[cluster].size() < options.min_outlier_cluster_size) continue;
    std::vector<const Trace*> members;
    for (std::size_t particle : clusters[cluster].particles) members.push_back(by_particle.at(particle));
    for (const detail::OutcomeQuantity& quantity : detail::outcome_quantities(members, options)) {
      std::vector<const Trace*> scored;
      std::vector<double> values;
      for (const Trace* member : members) {
        const std::optional<double> value = quantity.value_in(*member);
        if (value && std::isfinite(*value)) {
          scored.push_back(member);
          values.push_back(*value);
        }
      }
      if (values.size() < options.min_outlier_cluster_size) continue;
      const std::vector<double> scores = robust_z_scores(values);
      for (std::size_t i = 0; i < scored.size(); ++i) {
        if (std::abs(scores[i]) > options.outlier_threshold) {
          outliers.push_back({scored[i]->index, cluster, quantity.name, values[i], scores[i]});
        }
      }
    }
  }
  return outliers;
}

}  // namespace partrace::analysis
