#pragma once
/// \file
/// Novel event sequences: the traces of a group clustered by their contact sequence — identical
/// sequences first, then clusters whose sequences are within an edit-distance threshold merged —
/// with a medoid representative per cluster and the small clusters marked novel.

#include <partrace/compilation.hpp>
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
PARTRACE_DECL std::size_t merge_bound(std::size_t a, std::size_t b, double fraction);

/// The medoid candidates considered per cluster: its most common distinct sequences. Exact for
/// clusters of up to this many distinct sequences; for larger ones (many near-unique sequences)
/// it bounds the cost at this many rows of distances.
inline constexpr std::size_t medoid_candidates = 32;

/// Index into `members` of the medoid: among the medoid_candidates most common, the distinct
/// sequence with the least count-weighted total edit distance to all members (ties: the more
/// common). `members` come most common first, the founder (to which each is within merge_bound
/// under `fraction`) first of all; by the triangle inequality two members then differ by at most
/// the sum of their bounds, so the banded distance under that sum is exact.
PARTRACE_DECL std::size_t medoid(const std::vector<const DistinctSequence*>& members, double fraction);

}  // namespace detail

/// Clusters the traces of one group by contact sequence (see contact_sequence for chatter
/// folding). Identical sequences form the first clusters; then, from the most common sequence
/// down, each joins the first cluster whose founding sequence is within
/// `options.sequence_merge_fraction` (edit distance relative to the longer), or founds its own.
/// Clusters come sorted by size, largest first (ties: by signature).
PARTRACE_DECL std::vector<SequenceCluster> cluster_sequences(const TraceSet& traces, const AnalysisOptions& options);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/sequence_clusters.ipp>
#endif
