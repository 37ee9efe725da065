#pragma once
/// \file
/// Definitions of partrace/analysis/outcome_outliers.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/outcome_outliers.hpp>

namespace partrace::analysis {
namespace detail {

PARTRACE_DECL std::optional<double> OutcomeQuantity::value_in(const Trace& trace) const {
  if (!final_state_component) return trace.metric(name);
  if (*final_state_component < trace.final_state.size()) return trace.final_state[*final_state_component];
  return std::nullopt;
}

PARTRACE_DECL std::vector<OutcomeQuantity> outcome_quantities(const std::vector<const Trace*>& members, const AnalysisOptions& options) {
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
}  // namespace partrace::analysis

namespace partrace::analysis {

PARTRACE_DECL std::vector<OutcomeOutlier> find_outcome_outliers(const TraceSet& traces, const std::vector<SequenceCluster>& clusters,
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
