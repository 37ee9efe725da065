#pragma once
/// \file
/// Definitions of partrace/search/particle_boundaries.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/particle_boundaries.hpp>

namespace partrace::search {

PARTRACE_DECL TraceLabeller touch_label(std::string shape) {
  return [shape = std::move(shape)](const Trace& trace) {
    for (const TraceEvent& event : trace.events) {
      if (event.kind == contact::ContactEventKind::begin && (event.shape_a == shape || event.shape_b == shape)) return "touches " + shape;
    }
    return "never touches " + shape;
  };
}

PARTRACE_DECL std::vector<std::string> differing_contacts(const Trace& inside, const Trace& outside) {
  auto begun = [](const Trace& trace) {
    std::set<std::string> pairs;
    for (const TraceEvent& event : trace.events) {
      if (event.kind == contact::ContactEventKind::begin) pairs.insert(event.pair());
    }
    return pairs;
  };
  const std::set<std::string> before = begun(inside);
  const std::set<std::string> after = begun(outside);
  std::vector<std::string> differences;
  for (const std::string& pair : after) {
    if (!before.contains(pair)) differences.push_back(pair + " appears");
  }
  for (const std::string& pair : before) {
    if (!after.contains(pair)) differences.push_back(pair + " disappears");
  }
  return differences;
}

}  // namespace partrace::search
