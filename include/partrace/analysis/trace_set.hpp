#pragma once
/// \file
/// `TraceSet`: the traces one analysis looks at (usually one group), held by pointer, and the
/// split of an ensemble's traces into its groups.

#include <partrace/particle/trace.hpp>

#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace partrace::analysis {

/// Traces by pointer into the caller's storage, which must outlive the set.
using TraceSet = std::vector<const Trace*>;

/// Every trace of `traces`, in order.
inline TraceSet all_traces(const std::vector<Trace>& traces) {
  TraceSet set;
  set.reserve(traces.size());
  for (const Trace& trace : traces) set.push_back(&trace);
  return set;
}

/// The traces of one group.
struct TraceGroup {
  int group = 0;     ///< Trace::group
  std::string name;  ///< Trace::group_name of its first trace
  TraceSet traces;   ///< in ascending particle index
};

/// Splits `traces` by Trace::group, in ascending group id; within a group, traces are in
/// ascending particle index.
inline std::vector<TraceGroup> split_by_group(const std::vector<Trace>& traces) {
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
    std::stable_sort(group.traces.begin(), group.traces.end(),
                     [](const Trace* a, const Trace* b) { return a->index < b->index; });
    result.push_back(std::move(group));
  }
  return result;
}

}  // namespace partrace::analysis
