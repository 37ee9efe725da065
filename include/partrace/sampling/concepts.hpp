#pragma once
/// \file
/// What the sampling layer asks of its parts, as C++20 concepts:
/// - `Distribution<D, T>`: D draws a value of type T given the field's nominal value;
/// - `QuantileDistribution<D>`: D maps a probability in [0, 1] to a value (the inverse of its
///   cumulative distribution), so a design's unit coordinates can drive it (`DesignFields`);
/// - `ParameterDistributions<Set, Params>`: Set turns nominal `Params` into a particle's true
///   `Params` and names the values it sampled (`DistributionSet` is the library's model).
///
/// `check_parameter_distributions<Set, Params>()` states each requirement that a set misses in a
/// `static_assert` sentence; a layer that takes a set calls it for readable errors.

#include <partrace/sampling/named_value.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <concepts>
#include <cstddef>
#include <vector>

namespace partrace::sampling {

/// D can sample a value of type T given the nominal value of the field it perturbs:
/// `T value = distribution.sample(stream, nominal)`. Sampling is `const`: one distribution
/// serves every particle and thread.
template <class D, class T>
concept Distribution = std::copy_constructible<D> &&
                       requires(const D& distribution, RandomStream& stream, const T& nominal) {
                         { distribution.sample(stream, nominal) } -> std::convertible_to<T>;
                       };

/// D maps a probability `unit` in [0, 1] to a scalar value given the field's nominal value:
/// `double value = distribution.quantile(unit, nominal)`, non-decreasing in `unit`.
template <class D>
concept QuantileDistribution = std::copy_constructible<D> &&
                               requires(const D& distribution, double unit, const double& nominal) {
                                 { distribution.quantile(unit, nominal) } -> std::convertible_to<double>;
                               };

/// The requirements on a distribution set, one concept each (ParameterDistributions is their
/// conjunction; check_parameter_distributions asserts them one by one).
namespace requirement {
template <class Set, class Params>
concept SamplesParams = requires(const Set& set, RandomStream& stream, const Params& params) {
  { set.sample(stream, params) } -> std::same_as<Params>;
};
template <class Set, class Params>
concept NamesValues = requires(const Set& set, const Params& params) {
  { set.values(params) } -> std::same_as<std::vector<NamedValue>>;
};
template <class Set>
concept CountsFields = requires(const Set& set) {
  { set.size() } -> std::convertible_to<std::size_t>;
};
}  // namespace requirement

/// Set samples a particle's true `Params` from the nominal ones and lists the bound values.
template <class Set, class Params>
concept ParameterDistributions = std::copy_constructible<Params> && requirement::SamplesParams<Set, Params> &&
                                 requirement::NamesValues<Set, Params> && requirement::CountsFields<Set>;

/// Asserts each requirement of `ParameterDistributions<Set, Params>` with a sentence naming what
/// is missing. Use as `static_assert((check_parameter_distributions<Set, Params>(), true))`: the
/// messages come from inside.
template <class Set, class Params>
consteval void check_parameter_distributions() {
  static_assert(std::copy_constructible<Params>, "the model's Params must be copy constructible: a particle's true "
                                                 "parameters start as a copy of the nominal ones");
  static_assert(requirement::SamplesParams<Set, Params>,
                "a distribution set must provide `Params sample(RandomStream&, const Params& nominal) const`; make it "
                "with distributions(field<&Params::member>(\"name\", distribution), ...)");
  static_assert(requirement::NamesValues<Set, Params>,
                "a distribution set must provide `std::vector<NamedValue> values(const Params&) const` naming its fields");
  static_assert(requirement::CountsFields<Set>,
                "a distribution set must provide `std::size_t size() const`, the number of bound fields");
}

}  // namespace partrace::sampling

namespace partrace {
using sampling::Distribution;
using sampling::ParameterDistributions;
using sampling::QuantileDistribution;
}  // namespace partrace
