#pragma once
/// \file
/// Numbers as text that read back to the same bits: the shortest decimal that round-trips
/// (std::to_chars), and strict parsers that reject trailing garbage.
/// Internal to io/; include the io headers instead.

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace partrace::io::detail {

/// The shortest text that parses back to exactly `value` ("nan", "inf" and "-inf" included).
inline std::string exact_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// Appends exact_text(value) to `out` without a temporary string.
inline void append_exact(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

/// Parses all of `text` as a double (decimal or "nan"/"inf"), or nothing.
inline std::optional<double> parse_double(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || result.ec != std::errc{} || result.ptr != end) return std::nullopt;
  return value;
}

/// Parses all of `text` as an integer of type `Integer` (no sign for unsigned types, no spaces),
/// or nothing when it is not one or does not fit.
template <typename Integer>
std::optional<Integer> parse_integer(std::string_view text) {
  Integer value{};
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || result.ec != std::errc{} || result.ptr != end) return std::nullopt;
  return value;
}

}  // namespace partrace::io::detail
