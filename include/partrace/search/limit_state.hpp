#pragma once
/// \file
/// What the rare-event estimators search: a *limit state*, the margin (distance to failure,
/// negative = failed) as a deterministic function of a point z of the standard-normal space and
/// of an evaluation index. Two kinds are provided:
///   - `FunctionLimitState`: any function of z (analytic problems, surrogates); the index is
///     ignored;
///   - `ParticleLimitState<P>`: a particle type whose model declares `margin` (HasMargin). Point
///     z becomes true parameters through the model's own distributions (StandardNormalSpace) and
///     evaluation `index` is traced as `particle.run(truth, seed, index)`, so its sensor noise and
///     lag jitter are those of particle `index` of an ensemble seeded with `seed`: each
///     evaluation is a valid particle, replayable by its stored truth, seed and index. Drawing a
///     new index with every evaluation re-draws the noise from its own distribution, so the
///     estimators target P(margin < 0) over parameters and noise together.
/// A trace that ends as a numerical failure counts as failed, with margin -infinity (see
/// `numerical_failure_margin`).

#include <partrace/particle/particle.hpp>
#include <partrace/search/standard_normal_space.hpp>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>

namespace partrace::search {

/// A limit state the estimators accept (see the file comment). `margin` is called concurrently
/// from several threads, so it must not mutate shared state.
template <class L>
concept LimitState = requires(const L& limit_state, std::span<const double> z, std::size_t index) {
  { limit_state.dimensions() } -> std::convertible_to<std::size_t>;
  { limit_state.margin(z, index) } -> std::convertible_to<double>;
};

/// The margin recorded for a particle whose simulation failed numerically.
inline constexpr double numerical_failure_margin = -std::numeric_limits<double>::infinity();

/// A function of z as a limit state.
template <class Function>
class FunctionLimitState {
 public:
  /// `function(std::span<const double> z) -> double` over `dimensions` coordinates.
  FunctionLimitState(std::size_t dimensions, Function function) : dimensions_(dimensions), function_(std::move(function)) {}
  std::size_t dimensions() const { return dimensions_; }  ///< number of coordinates of z
  /// The function's value at z (the index is not used).
  double margin(std::span<const double> z, std::size_t /*index*/) const { return function_(z); }

 private:
  std::size_t dimensions_;
  Function function_;
};

/// A limit state of `function` over `dimensions` standard-normal coordinates.
template <class Function>
FunctionLimitState<Function> function_limit_state(std::size_t dimensions, Function function) {
  return {dimensions, std::move(function)};
}

/// The margin of a finished trace of model M with true parameters `truth`: M::margin(truth,
/// trace), or numerical_failure_margin when the simulation failed numerically.
template <HasMargin M>
double trace_margin(const typename M::Params& truth, const Trace& trace) {
  if (trace.outcome == Outcome::numerical_failure) return numerical_failure_margin;
  return M::margin(truth, trace);
}

/// A particle type as a limit state (see the file comment). Holds a reference to the particle:
/// keep it alive while the limit state is used.
template <class P>
class ParticleLimitState {
  using Model = typename P::model_type;
  static_assert(HasMargin<Model>,
                "search: the particle's model must declare `static double margin(const Params& truth, const Trace&)`, the "
                "distance to failure (negative = failed), for a rare-event search");

 public:
  /// Particles of `particle` traced with the noise streams of an ensemble seeded with `seed`.
  ParticleLimitState(const P& particle, std::uint64_t seed)
      : particle_(&particle), seed_(seed), space_(particle.distributions(), particle.nominal()) {}

  std::size_t dimensions() const { return space_.dimensions(); }  ///< coordinates of z: the bound doubles
  std::uint64_t seed() const { return seed_; }                   ///< the seed of the noise streams
  const P& particle() const { return *particle_; }               ///< the particle type

  /// The true parameters at z.
  typename P::params_type params(std::span<const double> z) const { return space_.params(z); }
  /// The trace of evaluation `index` at z.
  Trace trace(std::span<const double> z, std::size_t index) const { return particle_->run(params(z), seed_, index); }
  /// The margin of evaluation `index` at z.
  double margin(std::span<const double> z, std::size_t index) const {
    const typename P::params_type truth = params(z);
    return trace_margin<Model>(truth, particle_->run(truth, seed_, index));
  }

 private:
  const P* particle_;
  std::uint64_t seed_;
  StandardNormalSpace<std::remove_cvref_t<decltype(std::declval<const P&>().distributions())>, typename P::params_type> space_;
};

}  // namespace partrace::search
