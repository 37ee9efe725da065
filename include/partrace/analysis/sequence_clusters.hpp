#pragma once
/// \file
/// Novel event sequences: the traces of a group clustered by their contact sequence — identical
/// sequences first, then clusters whose sequences are within an edit-distance threshold merged —
/// with a medoid representative per cluster and the small clusters marked novel.

#include <partrace/analysis/analysis_options.hpp>
#include <partrace/analysis/contact_sequence.hpp>
#include <partrace/analysis/trace_set.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace partrace::analysis {

/// Traces that went through (nearly) the same contacts in the same order.
struct SequenceCluster {
  ContactSequence sequence;            ///< the representative's contact sequence
  std::string signature;               ///< `sequence` as the paper writes it, e.g. `{LF/ground, RF/ground}`
  std::vector<std::size_t> particles;  ///< Trace::index of every member, ascending
  std::size_t representative = 0;      ///< Trace::index of the medoid: least total edit distance to the others
  bool novel = false;                  ///< fewer members than AnalysisOptions::novel_cluster_fraction of the group

  /// Number of members.
  std::size_t size() const { return particles.size(); }
};

namespace detail {

/// One distinct contact sequence, its pairs as small integer ids (cheaper to compare than names),
/// and the positions (in the TraceSet) of the traces that had it.
struct DistinctSequence {
  ContactSequence sequence;
  std::vector<int> tokens;
  std::vector<std::size_t> positions;
};

/// The most edits two sequences of lengths `a` and `b` may differ by and share a cluster:
/// `fraction` of the longer length, rounded down (with a hair of slack, so that 0.29 of 100
/// tokens allows 29 edits in spite of rounding).
inline std::size_t merge_bound(std::size_t a, std::size_t b, double fraction) {
  return static_cast<std::size_t>(fraction * static_cast<double>(std::max(a, b)) + 1e-9);
}

/// The medoid candidates considered per cluster: its most common distinct sequences. Exact for
/// clusters of up to this many distinct sequences; for larger ones (many near-unique sequences)
/// it bounds the cost at this many rows of distances.
inline constexpr std::size_t medoid_candidates = 32;

/// Index into `members` of the medoid: among the medoid_candidates most common, the distinct
/// sequence with the least count-weighted total edit distance to all members (ties: the more
/// common). `members` come most common first, the founder (to which each is within merge_bound
/// under `fraction`) first of all; by the triangle inequality two members then differ by at most
/// the sum of their bounds, so the banded distance under that sum is exact.
inline std::size_t medoid(const std::vector<const DistinctSequence*>& members, double fraction) {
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

/// Clusters the traces of one group by contact sequence (see contact_sequence for chatter
/// folding). Identical sequences form the first clusters; then, from the most common sequence
/// down, each joins the first cluster whose founding sequence is within
/// `options.sequence_merge_fraction` (edit distance relative to the longer), or founds its own.
/// Clusters come sorted by size, largest first (ties: by signature).
inline std::vector<SequenceCluster> cluster_sequences(const TraceSet& traces, const AnalysisOptions& options) {
  std::map<ContactSequence, std::vector<std::size_t>> by_sequence;
  for (std::size_t position = 0; position < traces.size(); ++position) {
    by_sequence[contact_sequence(*traces[position], options.chatter_window, options.sequence_begin, options.sequence_end)].push_back(position);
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
  std::stable_sort(distinct.begin(), distinct.end(),
                   [](const auto& a, const auto& b) { return a.positions.size() > b.positions.size(); });

  std::vector<std::vector<const detail::DistinctSequence*>> groups;
  for (const detail::DistinctSequence& candidate : distinct) {
    auto home = std::find_if(groups.begin(), groups.end(), [&](const auto& group) {
      const std::vector<int>& founder = group.front()->tokens;
      const std::size_t bound =
          detail::merge_bound(founder.size(), candidate.tokens.size(), options.sequence_merge_fraction);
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
