#pragma once
/// \file
/// Definitions of partrace/sampling/random_stream.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/random_stream.hpp>

namespace partrace::sampling {

PARTRACE_DECL double RandomStream::normal() {
  for (;;) {
    const double x = 2.0 * uniform01() - 1.0;
    const double y = 2.0 * uniform01() - 1.0;
    const double radius_squared = std::fma(x, x, y * y);
    if (radius_squared > 0.0 && radius_squared < 1.0) {
      return x * std::sqrt(-2.0 * detail::natural_log(radius_squared) / radius_squared);
    }
  }
}

}  // namespace partrace::sampling
