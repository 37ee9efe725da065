#pragma once
/// \file
/// `halton_design`: a deterministic quasi-random (low-discrepancy) sequence in [0, 1)^d, d up to
/// 32, for covering many parameters evenly with few particles.
///
/// Coordinate k of point i is the radical inverse of i in the k-th prime base b (2, 3, 5, ...)
/// with its digits scrambled: every digit goes through one fixed permutation of 0..b-1 per
/// dimension that keeps 0 in place. Plain Halton points in large bases start out on a few lines
/// (for i < b every coordinate is i / b, a correlation of 0.86 between some of the first 20
/// dimensions over 100 points); the scrambling breaks those lines while keeping the
/// stratification: in dimension k the first b^m points fall one in each of the b^m equal
/// intervals, and in dimensions 0 and 1 the first 2^a 3^c points one in each box of the
/// 2^a x 3^c grid. Point 0 is the origin. The permutations are drawn at compile time from a
/// fixed `RandomStream`, and each coordinate is an exact integer ratio divided once, so the
/// points are the same bits everywhere.

#include <partrace/compilation.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace partrace::sampling {

namespace detail {

/// The first `Count` primes, by trial division.
template <std::size_t Count>
consteval std::array<std::uint32_t, Count> first_primes() {
  std::array<std::uint32_t, Count> primes{};
  std::size_t found = 0;
  for (std::uint32_t candidate = 2; found < Count; ++candidate) {
    bool is_prime = true;
    for (std::size_t i = 0; i < found && primes[i] * primes[i] <= candidate; ++i) {
      if (candidate % primes[i] == 0) is_prime = false;
    }
    if (is_prime) primes[found++] = candidate;
  }
  return primes;
}

/// The digit permutations of the first `Count` prime bases, concatenated: base b's permutation
/// of 0..b-1 starts at `start[k]`, with 0 fixed and the other digits shuffled (Fisher-Yates) by
/// the stream of particle k in a fixed key.
template <std::size_t Count>
struct HaltonScrambling {
  static constexpr std::array<std::uint32_t, Count> bases = first_primes<Count>();
  static constexpr std::size_t total_digits() {
    std::size_t total = 0;
    for (const std::uint32_t base : bases) total += base;
    return total;
  }

  std::array<std::uint8_t, total_digits()> digits{};
  std::array<std::size_t, Count> start{};
};

template <std::size_t Count>
consteval HaltonScrambling<Count> make_halton_scrambling() {
  static_assert(HaltonScrambling<Count>::bases[Count - 1] <= 256, "digits are stored in one byte");
  HaltonScrambling<Count> scrambling;
  std::size_t start = 0;
  for (std::size_t k = 0; k < Count; ++k) {
    const std::uint32_t base = HaltonScrambling<Count>::bases[k];
    scrambling.start[k] = start;
    for (std::uint32_t digit = 0; digit < base; ++digit) {
      scrambling.digits[start + digit] = static_cast<std::uint8_t>(digit);
    }
    RandomStream stream(0x4861'6C74'6F6EULL, k, StreamId::user);  // a fixed key: "Halton"
    for (std::uint32_t last = base - 1; last > 1; --last) {
      const std::size_t chosen = 1 + static_cast<std::size_t>(stream.uniform_index(last));  // in 1..last
      const std::uint8_t kept = scrambling.digits[start + last];
      scrambling.digits[start + last] = scrambling.digits[start + chosen];
      scrambling.digits[start + chosen] = kept;
    }
    start += base;
  }
  return scrambling;
}

}  // namespace detail

/// The scrambled Halton sequence in `dimensions()` dimensions (see the file comment).
class HaltonDesign {
 public:
  /// Most dimensions supported.
  static constexpr std::size_t max_dimensions = 32;
  /// Points are indexed below this (2^32), which keeps every coordinate exact.
  static constexpr std::uint64_t index_limit = std::uint64_t{1} << 32;

  /// Throws unless 1 <= dimensions <= 32.
  constexpr explicit HaltonDesign(std::size_t dimensions) : dimensions_(dimensions) {
    if (dimensions < 1 || dimensions > max_dimensions) {
      detail::invalid_argument("halton_design: dimensions must be in 1..32, got " + std::to_string(dimensions));
    }
  }

  /// Number of dimensions.
  constexpr std::size_t dimensions() const { return dimensions_; }
  /// The prime base of dimension `dimension` (2 for dimension 0); throws unless dimension < 32.
  static constexpr std::uint32_t base(std::size_t dimension) {
    if (dimension >= max_dimensions) {
      detail::invalid_argument("halton_design: dimension must be < 32, got " + std::to_string(dimension));
    }
    return scrambling.bases[dimension];
  }

  /// Coordinate `dimension` of point `index`, in [0, 1); throws unless index < 2^32 and
  /// dimension < dimensions().
  constexpr double coordinate(std::uint64_t index, std::size_t dimension) const {
    if (index >= index_limit) {
      detail::invalid_argument("halton_design: index must be < 2^32, got " + std::to_string(index));
    }
    if (dimension >= dimensions_) {
      detail::invalid_argument("halton_design: dimension must be < " + std::to_string(dimensions_) + ", got " +
                               std::to_string(dimension));
    }
    const std::uint64_t b = scrambling.bases[dimension];
    const std::uint8_t* permutation = scrambling.digits.data() + scrambling.start[dimension];
    std::uint64_t reversed = 0;     // the scrambled digits of index, read backwards
    std::uint64_t denominator = 1;  // b^(number of digits), <= b * index < 2^40
    for (std::uint64_t rest = index; rest > 0; rest /= b) {
      reversed = reversed * b + permutation[rest % b];
      denominator *= b;
    }
    return static_cast<double>(reversed) / static_cast<double>(denominator);
  }

  /// Point `index`, in [0, 1)^dimensions().
  std::vector<double> point(std::uint64_t index) const;

 private:
  static constexpr detail::HaltonScrambling<max_dimensions> scrambling =
      detail::make_halton_scrambling<max_dimensions>();
  std::size_t dimensions_;
};

/// The scrambled Halton sequence in `dimensions` dimensions (see `HaltonDesign`).
constexpr HaltonDesign halton_design(std::size_t dimensions) { return HaltonDesign(dimensions); }

}  // namespace partrace::sampling

namespace partrace {
using sampling::halton_design;
using sampling::HaltonDesign;
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/halton_design.ipp>
#endif
