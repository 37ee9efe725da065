#pragma once
/// \file
/// Definitions of partrace/particle/trace.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/trace.hpp>

namespace partrace {

PARTRACE_DECL std::optional<std::size_t> Telemetry::channel(std::string_view name) const {
  for (std::size_t i = 0; i < channel_names.size(); ++i) {
    if (channel_names[i] == name) return i;
  }
  return std::nullopt;
}

PARTRACE_DECL std::optional<double> Trace::find(const std::vector<NamedValue>& values, std::string_view name) {
  for (const NamedValue& v : values) {
    if (v.name == name) return v.value;
  }
  return std::nullopt;
}

}  // namespace partrace
