#pragma once
/// \file
/// Numbers as text that read back to the same bits: the shortest decimal that round-trips
/// (std::to_chars), and strict parsers that reject trailing garbage.
/// Internal to io/; include the io headers instead.

#include <partrace/compilation.hpp>

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace partrace::io::detail {

/// The shortest text that parses back to exactly `value` ("nan", "inf" and "-inf" included).
PARTRACE_DECL std::string exact_text(double value);

/// Appends exact_text(value) to `out` without a temporary string.
PARTRACE_DECL void append_exact(std::string& out, double value);

/// Parses all of `text` as a double (decimal or "nan"/"inf"), or nothing.
PARTRACE_DECL std::optional<double> parse_double(std::string_view text);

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

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/detail/impl/exact_numbers.ipp>
#endif
