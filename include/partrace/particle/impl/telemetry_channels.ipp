#pragma once
/// \file
/// Definitions of partrace/particle/telemetry_channels.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/telemetry_channels.hpp>

namespace partrace {

PARTRACE_DECL TelemetryChannels TelemetryChannels::declaring(std::vector<std::string>& names) {
  TelemetryChannels channels;
  channels.declared_names_ = &names;
  return channels;
}

PARTRACE_DECL TelemetryChannels TelemetryChannels::writing(std::span<const std::string> names, std::span<double> values) {
  if (names.size() != values.size()) {
    throw std::logic_error("TelemetryChannels: " + std::to_string(values.size()) + " values for " + std::to_string(names.size()) +
                           " channels");
  }
  TelemetryChannels channels;
  channels.names_ = names;
  channels.values_ = values;
  return channels;
}

PARTRACE_DECL void TelemetryChannels::add(std::string_view name, double value) {
  if (declared_names_ != nullptr) {
    for (const std::string& known : *declared_names_) {
      if (known == name) throw std::logic_error("TelemetryChannels: channel '" + std::string(name) + "' is added twice");
    }
    declared_names_->emplace_back(name);
    return;
  }
  if (written_ >= names_.size()) {
    throw std::logic_error("TelemetryChannels: channel '" + std::string(name) + "' added after the " + std::to_string(names_.size()) +
                           " channels the model declared");
  }
  if (names_[written_] != name) {
    throw std::logic_error("TelemetryChannels: channel '" + std::string(name) + "' added where '" + names_[written_] +
                           "' was declared (channel " + std::to_string(written_) + "): add them in the same order every time");
  }
  values_[written_++] = value;
}

PARTRACE_DECL void TelemetryChannels::check_complete() const {
  if (declared_names_ == nullptr && written_ != names_.size()) {
    throw std::logic_error("TelemetryChannels: record added " + std::to_string(written_) + " of the " + std::to_string(names_.size()) +
                           " channels it declared; the first missing one is '" + names_[written_] + "'");
  }
}

}  // namespace partrace
