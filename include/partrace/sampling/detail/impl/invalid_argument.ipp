#pragma once
/// \file
/// Definitions of partrace/sampling/detail/invalid_argument.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/detail/invalid_argument.hpp>

namespace partrace::sampling::detail {

PARTRACE_DECL std::string format_number(double value) {
  char buffer[32];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return result.ec == std::errc{} ? std::string(buffer, result.ptr) : std::string("?");
}

}  // namespace partrace::sampling::detail
