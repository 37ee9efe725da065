#pragma once
/// \file
/// Definitions of partrace/sampling/normal.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/normal.hpp>

namespace partrace::sampling {
namespace detail {

PARTRACE_DECL double truncated_standard_normal(RandomStream& stream, double k) {
  if (k >= 1.0) {
    for (;;) {
      const double z = stream.normal();
      if (z >= -k && z <= k) return z;
    }
  }
  for (;;) {
    const double z = k * (2.0 * stream.uniform01() - 1.0);
    if (stream.uniform01() < exponential(-0.5 * z * z)) return z;
  }
}

PARTRACE_DECL double truncation_bound(double center, double sigma, double k, double side) {
  if (k == std::numeric_limits<double>::infinity()) return side * k;
  return at_sigmas(center, sigma, side * k);
}

}  // namespace detail
}  // namespace partrace::sampling

namespace partrace::sampling {

PARTRACE_DECL double NormalRelative::sample(RandomStream& stream, double nominal) const {
  detail::require_finite_nominal("normal_relative", nominal);
  return detail::at_sigmas(nominal, sigma(nominal), detail::truncated_standard_normal(stream, k_));
}

PARTRACE_DECL double OffsetNormal::sample(RandomStream& stream, double nominal) const {
  detail::require_finite_nominal("offset_normal", nominal);
  return detail::at_sigmas(nominal, sigma_, stream.normal());
}

}  // namespace partrace::sampling
