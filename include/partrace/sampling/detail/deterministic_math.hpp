#pragma once
/// \file
/// Internal: the natural logarithm and exponential computed from `+ - * /`, `std::fma`,
/// `std::frexp` and `std::ldexp` only. Those operations are exactly specified by IEEE 754 (each
/// rounds once), whereas `std::log` and `std::exp` differ in their last bits between C libraries;
/// using these keeps a particle's draws bit-identical on every platform. Accuracy is a few units
/// in the last place.
///
/// Throughout the sampling layer every product that meets a sum is an explicit `std::fma`.
/// Compilers may fuse `a * b + c` into one FMA instruction when the target has one (GCC and Clang
/// do with `-march=native`) and keep it in two roundings otherwise, which would change the bits
/// between builds; a written-out `std::fma` rounds once everywhere. (Products that are exact, such
/// as scaling by a power of two, are left as they are: fused or not, they give the same result.)
/// Only `-ffast-math`-style options, which let the compiler reorder arithmetic, break this.

#include <cmath>
#include <limits>
#include <numbers>

namespace partrace::sampling::detail {

/// ln 2 as high + low parts: the high part has 24 significant bits, so k * ln2_high is exact for
/// any exponent k of a double, and ln2_high + ln2_low equals ln 2 to about 1e-25.
inline constexpr double ln2_high = 0x1.62e43p-1;
inline constexpr double ln2_low = -0x1.05c610ca86c39p-29;

/// ln(x) for finite x > 0.
inline double natural_log(double x) {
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

/// e^x for finite x (0 below the smallest subnormal, infinity above the largest double).
inline double exponential(double x) {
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
