#pragma once
/// \file
/// Definitions of partrace/analysis/analysis_options.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/analysis_options.hpp>

namespace partrace::analysis {

PARTRACE_DECL void AnalysisOptions::validate() const {
  auto fail = [](const char* field, const char* requirement, double value) {
    std::ostringstream message;
    message << "AnalysisOptions::" << field << " must be " << requirement << ", got " << value;
    throw std::invalid_argument(message.str());
  };
  if (!(std::isfinite(event_window) && event_window > 0.0)) fail("event_window", "positive (seconds)", event_window);
  if (!(novel_event_fraction > 0.0 && novel_event_fraction <= 1.0)) {
    fail("novel_event_fraction", "in (0, 1]", novel_event_fraction);
  }
  if (!(std::isfinite(chatter_window) && chatter_window >= 0.0)) {
    fail("chatter_window", "at least 0 (seconds)", chatter_window);
  }
  if (!(std::isfinite(sequence_begin) && sequence_begin >= 0.0)) fail("sequence_begin", "finite and at least 0 (seconds)", sequence_begin);
  if (!(sequence_end >= sequence_begin)) fail("sequence_end", "at least sequence_begin (seconds)", sequence_end);
  if (!(sequence_merge_fraction >= 0.0 && sequence_merge_fraction < 1.0)) {
    fail("sequence_merge_fraction", "in [0, 1)", sequence_merge_fraction);
  }
  if (!(novel_cluster_fraction > 0.0 && novel_cluster_fraction <= 1.0)) {
    fail("novel_cluster_fraction", "in (0, 1]", novel_cluster_fraction);
  }
  if (!(std::isfinite(outlier_threshold) && outlier_threshold > 0.0)) {
    fail("outlier_threshold", "positive", outlier_threshold);
  }
  if (min_outlier_cluster_size < 3) {
    fail("min_outlier_cluster_size", "at least 3", static_cast<double>(min_outlier_cluster_size));
  }
  for (const std::string& name : outlier_metrics) {
    if (name.empty()) throw std::invalid_argument("AnalysisOptions::outlier_metrics must not hold an empty name");
  }
}

}  // namespace partrace::analysis
