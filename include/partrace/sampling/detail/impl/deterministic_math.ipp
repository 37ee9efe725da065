#pragma once
/// \file
/// Definitions of partrace/sampling/detail/deterministic_math.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/detail/deterministic_math.hpp>

namespace partrace::sampling::detail {

PARTRACE_DECL double natural_log(double x) {
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)), then ln m = 2 atanh(f) with f = (m - 1) / (m + 1),
  // |f| <= 0.172, summed as 2 f (1 + f^2/3 + f^4/5 + ...) to below one ulp.
  int exponent = 0;
  double mantissa = std::frexp(x, &exponent);
  if (mantissa < std::numbers::sqrt2 / 2.0) {
    mantissa *= 2.0;
    --exponent;
  }
  const double f = (mantissa - 1.0) / (mantissa + 1.0);
  const double f_squared = f * f;
  double series = 0.0;
  for (int term = 11; term >= 0; --term) series = std::fma(series, f_squared, 1.0 / (2.0 * term + 1.0));
  const double k = static_cast<double>(exponent);
  return std::fma(k, ln2_high, std::fma(k, ln2_low, (2.0 * f) * series));
}

PARTRACE_DECL double exponential(double x) {
  if (x > 709.8) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  // x = k ln 2 + r with |r| <= ln(2) / 2, r computed to a few ulps (x - k ln2_high is exact).
  const double k = std::floor(x / std::numbers::ln2 + 0.5);
  const double r = std::fma(-k, ln2_low, x - k * ln2_high);
  // Horner form of the Taylor series 1 + r (1 + r/2 (1 + r/3 (...))), 17 terms: error < 1e-19.
  double series = 1.0;
  for (int term = 17; term >= 1; --term) series = std::fma(series, r / term, 1.0);
  return std::ldexp(series, static_cast<int>(k));
}

}  // namespace partrace::sampling::detail
