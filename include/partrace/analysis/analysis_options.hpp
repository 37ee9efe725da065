#pragma once
/// \file
/// `AnalysisOptions`: the windows and thresholds of the divergence analysis, with documented
/// defaults and a `validate` that names the offending field.

#include <partrace/compilation.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::analysis {

/// What counts as novel, and how the analysis groups traces. Every field has a default that suits
/// the paper's experiments (steps and grasps on the scale of a second).
struct AnalysisOptions {
  /// s: half-width of the time window around an event in which other traces must have the same
  /// event (same kind and shape pair) for it to count as common.
  double event_window = 0.25;
  /// An event is novel when fewer than this fraction of the group's traces have it within
  /// `event_window` (the trace itself included). In (0, 1].
  double novel_event_fraction = 0.1;
  /// s: a contact that ends and begins again within this time is one contact (chatter), so the
  /// second `begin` does not enter the contact sequence. At least 0.
  double chatter_window = 0.05;
  /// s: only contacts that begin within [sequence_begin, sequence_end] enter the contact
  /// sequences that are clustered, e.g. the step that crosses an obstacle; the defaults take the
  /// whole trace. 0 <= sequence_begin <= sequence_end.
  double sequence_begin = 0.0;
  double sequence_end = std::numeric_limits<double>::infinity();
  /// Two contact sequences join one cluster when their edit distance (Levenshtein on pair tokens)
  /// is at most this fraction of the longer one's length. In [0, 1). A relative threshold keeps the
  /// paper's curb strike ({RH, LH, RF/obstacle, RF, LF}: one token in five) apart from a clean step
  /// while still merging long walks that differ by one step at the end.
  double sequence_merge_fraction = 0.1;
  /// A sequence cluster smaller than this fraction of its group is novel. In (0, 1].
  double novel_cluster_fraction = 0.1;
  /// A trace is an outlier of its cluster when the robust z-score (0.6745 (x - median) / MAD) of
  /// a metric exceeds this in magnitude. Positive.
  double outlier_threshold = 3.5;
  /// Clusters with fewer members than this are not searched for outliers (a median of two says
  /// little). At least 3.
  std::size_t min_outlier_cluster_size = 5;
  /// Metric names searched for outliers; empty means every metric the traces carry.
  std::vector<std::string> outlier_metrics;
  /// Also search each component of the final state, named `final_state[i]`.
  bool outliers_on_final_state = false;

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/analysis_options.ipp>
#endif
