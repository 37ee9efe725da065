#pragma once
/// \file
/// Internal: the Philox4x32-10 block function of Salmon, Moraes, Dror and Shaw, "Parallel random
/// numbers: as easy as 1, 2, 3" (SC 2011). It maps a 128-bit counter and a 64-bit key to 128
/// random-looking bits, a bijection of the counter for each key, using only 32 x 32 -> 64-bit
/// multiplications and xors, so its output is the same on every platform.

#include <array>
#include <cstdint>

namespace partrace::sampling::detail {

/// Four 32-bit words: a Philox counter or output block.
using PhiloxBlock = std::array<std::uint32_t, 4>;
/// Two 32-bit words: a Philox key.
using PhiloxKey = std::array<std::uint32_t, 2>;

/// The ten-round Philox4x32 bijection of `counter` under `key`.
constexpr PhiloxBlock philox4x32_10(PhiloxBlock counter, PhiloxKey key) {
  constexpr std::uint64_t multiplier_0 = 0xD2511F53u;
  constexpr std::uint64_t multiplier_1 = 0xCD9E8D57u;
  constexpr std::uint32_t key_increment_0 = 0x9E3779B9u;  // golden ratio
  constexpr std::uint32_t key_increment_1 = 0xBB67AE85u;  // sqrt(3) - 1
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t product_0 = multiplier_0 * counter[0];
    const std::uint64_t product_1 = multiplier_1 * counter[2];
    counter = {static_cast<std::uint32_t>(product_1 >> 32) ^ counter[1] ^ key[0],
               static_cast<std::uint32_t>(product_1),
               static_cast<std::uint32_t>(product_0 >> 32) ^ counter[3] ^ key[1],
               static_cast<std::uint32_t>(product_0)};
    key[0] += key_increment_0;
    key[1] += key_increment_1;
  }
  return counter;
}

/// A bijective 64-bit finalizer (the SplitMix64 output mix): nearby inputs give unrelated outputs.
constexpr std::uint64_t mix64(std::uint64_t value) {
  value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9u;
  value = (value ^ (value >> 27)) * 0x94D049BB133111EBu;
  return value ^ (value >> 31);
}

}  // namespace partrace::sampling::detail
