#pragma once
/// \file
/// Definitions of partrace/analysis/trace_set.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/trace_set.hpp>

namespace partrace::analysis {

PARTRACE_DECL TraceSet all_traces(const std::vector<Trace>& traces) {
  TraceSet set;
  set.reserve(traces.size());
  for (const Trace& trace : traces) set.push_back(&trace);
  return set;
}

PARTRACE_DECL std::vector<TraceGroup> split_by_group(const std::vector<Trace>& traces) {
  std::map<int, TraceGroup> groups;
  for (const Trace& trace : traces) {
    auto [entry, inserted] = groups.try_emplace(trace.group);
    if (inserted) {
      entry->second.group = trace.group;
      entry->second.name = trace.group_name;
    }
    entry->second.traces.push_back(&trace);
  }
  std::vector<TraceGroup> result;
  result.reserve(groups.size());
  for (auto& [id, group] : groups) {
    std::stable_sort(group.traces.begin(), group.traces.end(), [](const Trace* a, const Trace* b) { return a->index < b->index; });
    result.push_back(std::move(group));
  }
  return result;
}

}  // namespace partrace::analysis
