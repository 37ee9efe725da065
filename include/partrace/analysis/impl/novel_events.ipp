#pragma once
/// \file
/// Definitions of partrace/analysis/novel_events.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/novel_events.hpp>

namespace partrace::analysis {
namespace detail {

PARTRACE_DECL std::vector<std::size_t> traces_nearby(const std::vector<TimedEvent>& sorted, std::size_t trace_count, double window) {
  std::vector<std::size_t> in_window(trace_count, 0);
  std::size_t distinct = 0;
  std::size_t first = 0;
  std::size_t past_last = 0;
  std::vector<std::size_t> counts(sorted.size());
  for (std::size_t centre = 0; centre < sorted.size(); ++centre) {
    while (past_last < sorted.size() && sorted[past_last].time <= sorted[centre].time + window) {
      if (in_window[sorted[past_last].trace_position]++ == 0) ++distinct;
      ++past_last;
    }
    while (sorted[first].time < sorted[centre].time - window) {
      if (--in_window[sorted[first].trace_position] == 0) --distinct;
      ++first;
    }
    counts[centre] = distinct;
  }
  return counts;
}

}  // namespace detail
}  // namespace partrace::analysis

namespace partrace::analysis {

PARTRACE_DECL std::vector<NovelEvent> find_novel_events(const TraceSet& traces, const AnalysisOptions& options) {
  std::map<std::pair<contact::ContactEventKind, std::string>, std::vector<detail::TimedEvent>> by_kind_and_pair;
  for (std::size_t position = 0; position < traces.size(); ++position) {
    for (const TraceEvent& event : traces[position]->events) {
      if (!std::isfinite(event.time)) continue;
      by_kind_and_pair[{event.kind, event.pair()}].push_back({event.time, position, &event});
    }
  }
  const double trace_count = static_cast<double>(traces.size());
  std::vector<NovelEvent> novel;
  for (auto& [key, events] : by_kind_and_pair) {
    std::stable_sort(events.begin(), events.end(),
                     [](const detail::TimedEvent& a, const detail::TimedEvent& b) { return a.time < b.time; });
    const std::vector<std::size_t> nearby = detail::traces_nearby(events, traces.size(), options.event_window);
    for (std::size_t i = 0; i < events.size(); ++i) {
      const double rarity = static_cast<double>(nearby[i]) / trace_count;
      if (rarity >= options.novel_event_fraction) continue;
      const TraceEvent& event = *events[i].event;
      novel.push_back({traces[events[i].trace_position]->index, event.time, key.second, event.kind, event.point, rarity});
    }
  }
  std::sort(novel.begin(), novel.end(), [](const NovelEvent& a, const NovelEvent& b) {
    if (a.rarity != b.rarity) return a.rarity < b.rarity;
    if (a.particle != b.particle) return a.particle < b.particle;
    if (a.time != b.time) return a.time < b.time;
    if (a.pair != b.pair) return a.pair < b.pair;
    return a.kind < b.kind;
  });
  return novel;
}

}  // namespace partrace::analysis
