#pragma once
/// \file
/// `RandomStream`: a reproducible, counter-based source of random numbers for one particle.
///
/// A stream is keyed by (seed, particle index, stream id). Its n-th 64-bit word is a pure function
/// of those three and n, computed with the Philox4x32-10 block function: no state is shared
/// between streams, so a particle's draws never depend on how many threads or ranks run the
/// ensemble, nor on which particles were drawn before it. Uniforms, normals and bounded integers
/// are derived from the words with integer and IEEE-exact arithmetic only (see
/// `detail/deterministic_math.hpp`), so the same key gives the same bits on every platform and
/// with any compiler flags short of `-ffast-math`.

#include <partrace/compilation.hpp>
#include <partrace/sampling/detail/deterministic_math.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/detail/philox.hpp>

#include <cmath>
#include <cstdint>

namespace partrace::sampling {

/// The independent streams a particle draws from, one per purpose, so that e.g. adding a sensor
/// does not change the particle's sampled parameters. Ids from `user` up are free for models and
/// experiments (see `user_stream`).
enum class StreamId : std::uint64_t {
  parameters = 0,      ///< the true model parameters (`DistributionSet::sample`)
  sensor_noise = 1,    ///< noise added to every sensor reading
  control_jitter = 2,  ///< per-iteration jitter of the control lag
  initial_state = 3,   ///< perturbation of the initial state
  user = 16,           ///< first id free for models and experiments
};

/// The `offset`-th stream id free for models and experiments: `StreamId::user` + offset.
constexpr StreamId user_stream(std::uint64_t offset) {
  return static_cast<StreamId>(static_cast<std::uint64_t>(StreamId::user) + offset);
}

/// A counter-based random stream keyed by (seed, particle index, stream id).
///
/// Cheap to make (no allocation, a few dozen integer operations) and to copy; a copy continues
/// the same sequence independently. Not thread-safe: each thread uses its own stream.
class RandomStream {
 public:
  /// The stream `stream` of particle `particle_index` in the ensemble seeded with `seed`.
  constexpr RandomStream(std::uint64_t seed, std::uint64_t particle_index, StreamId stream)
      : key_(make_key(seed, stream)), particle_index_(particle_index) {}

  /// The next 64 uniformly distributed random bits.
  constexpr std::uint64_t bits() {
    const std::uint64_t word_index = words_drawn_++;
    if (word_index % 2 == 0) {
      const std::uint64_t block_index = word_index / 2;
      block_ = detail::philox4x32_10({low_word(block_index), high_word(block_index), low_word(particle_index_),
                                      high_word(particle_index_)},
                                     key_);
      return join(block_[0], block_[1]);
    }
    return join(block_[2], block_[3]);
  }

  /// A uniform double in [0, 1): 53 random bits scaled by 2^-53 (consumes one word).
  double uniform01() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

  /// A uniform double in [low, high] (high itself only through rounding); expects low <= high.
  double uniform(double low, double high) { return std::fma(high - low, uniform01(), low); }

  /// A standard normal N(0, 1) by Marsaglia's polar method: pairs of uniforms on [-1, 1)^2 are
  /// drawn until one falls strictly inside the unit disc (on average 2.55 words per normal), and
  /// the first coordinate of the pair is transformed; the second is not kept, so the stream's
  /// state stays a single counter.
  double normal();

  /// A uniform integer in [0, count), without modulo bias (rejects the few words below
  /// 2^64 mod count). Throws `std::invalid_argument` when count is 0.
  constexpr std::uint64_t uniform_index(std::uint64_t count) {
    if (count == 0) detail::invalid_argument("RandomStream::uniform_index: count must be >= 1, got 0");
    const std::uint64_t rejected_below = (0 - count) % count;  // 2^64 mod count
    for (;;) {
      const std::uint64_t word = bits();
      if (word >= rejected_below) return word % count;
    }
  }

  /// The particle index this stream belongs to.
  constexpr std::uint64_t particle_index() const { return particle_index_; }
  /// How many 64-bit words have been drawn so far (the counter).
  constexpr std::uint64_t words_drawn() const { return words_drawn_; }

 private:
  static constexpr std::uint32_t low_word(std::uint64_t value) { return static_cast<std::uint32_t>(value); }
  static constexpr std::uint32_t high_word(std::uint64_t value) { return static_cast<std::uint32_t>(value >> 32); }
  static constexpr std::uint64_t join(std::uint32_t low, std::uint32_t high) {
    return static_cast<std::uint64_t>(high) << 32 | low;
  }
  // The key mixes seed and stream id bijectively in each argument: for one seed, different
  // streams have different keys, and for one stream, different seeds do. The particle index
  // and the word counter form the Philox counter, so they can never collide.
  static constexpr detail::PhiloxKey make_key(std::uint64_t seed, StreamId stream) {
    const std::uint64_t stream_hash = detail::mix64(static_cast<std::uint64_t>(stream) + 0x9E3779B97F4A7C15u);
    const std::uint64_t key = detail::mix64(seed ^ stream_hash);
    return {low_word(key), high_word(key)};
  }

  detail::PhiloxKey key_;                 // from (seed, stream id), fixed
  std::uint64_t particle_index_;          // upper half of every Philox counter, fixed
  std::uint64_t words_drawn_ = 0;         // 64-bit words drawn; word n is half n % 2 of block n / 2
  detail::PhiloxBlock block_{};           // the block holding word words_drawn_ - 1
};

}  // namespace partrace::sampling

namespace partrace {
using sampling::RandomStream;
using sampling::StreamId;
using sampling::user_stream;
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/random_stream.ipp>
#endif
