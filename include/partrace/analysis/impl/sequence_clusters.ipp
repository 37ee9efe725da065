#pragma once
/// \file
/// Definitions of partrace/analysis/sequence_clusters.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/sequence_clusters.hpp>

namespace partrace::analysis {
namespace detail {

PARTRACE_DECL std::size_t merge_bound(std::size_t a, std::size_t b, double fraction) {
  return static_cast<std::size_t>(fraction * static_cast<double>(std::max(a, b)) + 1e-9);
}

PARTRACE_DECL std::size_t medoid(const std::vector<const DistinctSequence*>& members, double fraction) {
  const std::size_t founder_length = members.front()->tokens.size();
  std::vector<std::size_t> bound_to_founder;
  for (const DistinctSequence* member : members) {
    bound_to_founder.push_back(merge_bound(member->tokens.size(), founder_length, fraction));
  }
  std::size_t best = 0;
  std::size_t best_cost = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < std::min(members.size(), medoid_candidates); ++i) {
    std::size_t cost = 0;
    for (std::size_t j = 0; j < members.size(); ++j) {
      if (i == j) continue;
      const std::size_t bound = bound_to_founder[i] + bound_to_founder[j];
      cost += members[j]->positions.size() * bounded_edit_distance(members[i]->tokens, members[j]->tokens, bound);
    }
    if (cost < best_cost) {
      best = i;
      best_cost = cost;
    }
  }
  return best;
}

}  // namespace detail
}  // namespace partrace::analysis

namespace partrace::analysis {

PARTRACE_DECL std::vector<SequenceCluster> cluster_sequences(const TraceSet& traces, const AnalysisOptions& options) {
  std::map<ContactSequence, std::vector<std::size_t>> by_sequence;
  for (std::size_t position = 0; position < traces.size(); ++position) {
    by_sequence[contact_sequence(*traces[position], options.chatter_window, options.sequence_begin, options.sequence_end)].push_back(
        position);
  }
  std::map<std::string, int> token_ids;
  std::vector<detail::DistinctSequence> distinct;
  distinct.reserve(by_sequence.size());
  for (auto& [sequence, positions] : by_sequence) {
    std::vector<int> tokens;
    tokens.reserve(sequence.size());
    for (const std::string& pair : sequence) {
      tokens.push_back(token_ids.try_emplace(pair, static_cast<int>(token_ids.size())).first->second);
    }
    distinct.push_back({sequence, std::move(tokens), std::move(positions)});
  }
  std::stable_sort(distinct.begin(), distinct.end(), [](const auto& a, const auto& b) { return a.positions.size() > b.positions.size(); });

  std::vector<std::vector<const detail::DistinctSequence*>> groups;
  for (const detail::DistinctSequence& candidate : distinct) {
    auto home = std::find_if(groups.begin(), groups.end(), [&](const auto& group) {
      const std::vector<int>& founder = group.front()->tokens;
      const std::size_t bound = detail::merge_bound(founder.size(), candidate.tokens.size(), options.sequence_merge_fraction);
      return detail::bounded_edit_distance(founder, candidate.tokens, bound) <= bound;
    });
    if (home == groups.end()) {
      groups.push_back({&candidate});
    } else {
      home->push_back(&candidate);
    }
  }

  const double novel_below = options.novel_cluster_fraction * static_cast<double>(traces.size());
  std::vector<SequenceCluster> clusters;
  clusters.reserve(groups.size());
  for (const auto& group : groups) {
    const detail::DistinctSequence& centre = *group[detail::medoid(group, options.sequence_merge_fraction)];
    SequenceCluster cluster;
    cluster.sequence = centre.sequence;
    cluster.signature = signature_text(centre.sequence);
    cluster.representative = std::numeric_limits<std::size_t>::max();
    for (std::size_t position : centre.positions) {
      cluster.representative = std::min(cluster.representative, traces[position]->index);
    }
    for (const detail::DistinctSequence* member : group) {
      for (std::size_t position : member->positions) cluster.particles.push_back(traces[position]->index);
    }
    std::sort(cluster.particles.begin(), cluster.particles.end());
    cluster.novel = static_cast<double>(cluster.size()) < novel_below;
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const SequenceCluster& a, const SequenceCluster& b) {
    if (a.size() != b.size()) return a.size() > b.size();
    return a.signature < b.signature;
  });
  return clusters;
}

}  // namespace partrace::analysis
