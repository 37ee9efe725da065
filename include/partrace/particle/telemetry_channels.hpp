#pragma once
/// \file
/// Telemetry channels named where they are written. A model's `record` may take a
/// `TelemetryChannels&` and call `channels.add("hip_height", value)` once per channel, so that
/// each channel's name and value stand on one line and no separate list of names must be kept in
/// the same order:
///
///     static void record(const World&, const State& x, double, TelemetryChannels& channels) {
///       channels.add("angle", x.q(1));          // rad
///       channels.add("cart_position", x.q(0));  // m
///     }
///
/// The particle calls it once on the nominal model's initial state to learn the names, then at
/// every sample to write the values; a sample that adds other names, in another order or another
/// number, is a programming error (std::logic_error naming the channel).

#include <partrace/compilation.hpp>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace partrace {

class TelemetryChannels {
 public:
  /// Channels that collect the names `add` is called with into `names` (the first call of record).
  static TelemetryChannels declaring(std::vector<std::string>& names);

  /// Channels that write the values of the channels `names` into `values` (one per name), in order.
  static TelemetryChannels writing(std::span<const std::string> names, std::span<double> values);

  /// Records channel `name`'s value at this sample (in the channel's unit, which its name or the
  /// model's documentation states). Throws std::logic_error when `name` is not the channel
  /// declared at this position. Never allocates while writing.
  void add(std::string_view name, double value);

  /// Throws std::logic_error when a writing sample added fewer channels than were declared.
  void check_complete() const;

 private:
  TelemetryChannels() = default;

  std::vector<std::string>* declared_names_ = nullptr;  // declaring: where the names go
  std::span<const std::string> names_;                  // writing: the declared names
  std::span<double> values_;                            // writing: one value per name
  std::size_t written_ = 0;                             // writing: channels added so far
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/telemetry_channels.ipp>
#endif
