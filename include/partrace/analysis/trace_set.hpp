#pragma once
/// \file
/// `TraceSet`: the traces one analysis looks at (usually one group), held by pointer, and the
/// split of an ensemble's traces into its groups.

#include <partrace/compilation.hpp>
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
PARTRACE_DECL TraceSet all_traces(const std::vector<Trace>& traces);

/// The traces of one group.
struct TraceGroup {
  int group = 0;     ///< Trace::group
  std::string name;  ///< Trace::group_name of its first trace
  TraceSet traces;   ///< in ascending particle index
};

/// Splits `traces` by Trace::group, in ascending group id; within a group, traces are in
/// ascending particle index.
PARTRACE_DECL std::vector<TraceGroup> split_by_group(const std::vector<Trace>& traces);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/trace_set.ipp>
#endif
