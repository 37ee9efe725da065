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

#include <partrace/compilation.hpp>
#include <cmath>
#include <limits>
#include <numbers>

namespace partrace::sampling::detail {

/// ln 2 as high + low parts: the high part has 24 significant bits, so k * ln2_high is exact for
/// any exponent k of a double, and ln2_high + ln2_low equals ln 2 to about 1e-25.
inline constexpr double ln2_high = 0x1.62e43p-1;
inline constexpr double ln2_low = -0x1.05c610ca86c39p-29;

/// ln(x) for finite x > 0.
PARTRACE_DECL double natural_log(double x);

/// e^x for finite x (0 below the smallest subnormal, infinity above the largest double).
PARTRACE_DECL double exponential(double x);

}  // namespace partrace::sampling::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/detail/impl/deterministic_math.ipp>
#endif
