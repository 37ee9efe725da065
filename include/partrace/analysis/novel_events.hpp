#pragma once
/// \file
/// Novel events: an event (a kind and shape pair, e.g. `begin RF_foot/curb`) that few traces of
/// the group have at about the same time — the paper's "novel event", a likely grazing
/// bifurcation.

#include <partrace/compilation.hpp>
#include <partrace/analysis/analysis_options.hpp>
#include <partrace/analysis/trace_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace partrace::analysis {

/// An event that fewer than AnalysisOptions::novel_event_fraction of the group's traces have
/// within AnalysisOptions::event_window of its time.
struct NovelEvent {
  std::size_t particle = 0;  ///< Trace::index
  double time = 0.0;         ///< s
  std::string pair;          ///< "A/B" shape names
  contact::ContactEventKind kind = contact::ContactEventKind::begin;
  Vector3 location = Vector3::Zero();  ///< world, m
  double rarity = 0.0;  ///< fraction of the group's traces (this one included) with the same kind and pair nearby
};

namespace detail {

/// One event of one kind and pair, located by its trace's position in the TraceSet.
struct TimedEvent {
  double time;
  std::size_t trace_position;
  const TraceEvent* event;
};

/// For events of one kind and pair sorted by time, the number of distinct traces with such an
/// event within `window` (s) of each one, by a sliding window over the sorted times.
PARTRACE_DECL std::vector<std::size_t> traces_nearby(const std::vector<TimedEvent>& sorted, std::size_t trace_count,
                                                     double window);

}  // namespace detail

/// The novel events of one group, rarest first (ties: by particle, then time). Events at a
/// non-finite time (a trace that went numerically wrong) are left out: they have no neighbours.
PARTRACE_DECL std::vector<NovelEvent> find_novel_events(const TraceSet& traces, const AnalysisOptions& options);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/novel_events.ipp>
#endif
