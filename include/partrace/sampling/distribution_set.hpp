#pragma once
/// \file
/// `distributions(field1, field2, ...)`: the uncertainty of a model, as a `DistributionSet` of
/// field bindings over one `Params` struct.
///
/// ```cpp
/// constexpr auto uncertainty = partrace::distributions(
///     partrace::field<&Walker::Params::leg_length>("leg_length", partrace::normal_relative(0.05)),
///     partrace::field<&Walker::Params::foot_radius>("foot_radius", partrace::uniform(0.11, 0.13)));
/// partrace::RandomStream stream(seed, particle_index, partrace::StreamId::parameters);
/// const Walker::Params truth = uncertainty.sample(stream, nominal);
/// ```
///
/// Binding the same member twice does not compile (a `static_assert` says so); two fields given
/// the same name throw `std::invalid_argument` when the set is made (a compile error for a
/// `constexpr` set).

#include <partrace/sampling/named_value.hpp>
#include <partrace/sampling/concepts.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/field.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

namespace partrace::sampling {

namespace detail {

template <class T>
inline constexpr bool is_field_binding = false;
template <auto Member, class D>
inline constexpr bool is_field_binding<FieldBinding<Member, D>> = true;

/// Whether two member pointers are the same member.
template <auto A, auto B>
consteval bool same_member() {
  if constexpr (std::is_same_v<decltype(A), decltype(B)>) {
    return A == B;
  } else {
    return false;
  }
}

/// How many of `Fields` bind `Member`.
template <auto Member, class... Fields>
consteval int times_bound() {
  return (0 + ... + (same_member<Member, Fields::member>() ? 1 : 0));
}

/// Whether some member is bound by more than one of `Fields`.
template <class... Fields>
consteval bool binds_a_member_twice() {
  return ((times_bound<Fields::member, Fields...>() > 1) || ...);
}

/// Whether all `Fields` are members of one struct.
template <class... Fields>
consteval bool share_one_params() {
  if constexpr (sizeof...(Fields) == 0) {
    return true;
  } else {
    using First = typename std::tuple_element_t<0, std::tuple<Fields...>>::params_type;
    return (std::is_same_v<First, typename Fields::params_type> && ...);
  }
}

}  // namespace detail

/// The distributions of a model's uncertain parameters: field bindings over one Params struct.
/// A literal type, so a set can be `constexpr`; it models `ParameterDistributions<Set, Params>`.
template <class... Fields>
class DistributionSet {
  static_assert((detail::is_field_binding<Fields> && ...),
                "distributions(...) takes field bindings: field<&Params::member>(\"name\", distribution)");
  static_assert(detail::share_one_params<Fields...>(),
                "distributions(...): every field must be a member of the same Params struct");
  static_assert(!detail::binds_a_member_twice<Fields...>(),
                "distributions(...): a member of Params is bound twice; bind each member once (for different "
                "distributions per element of an array, bind it with a std::array of distributions)");

 public:
  /// The set of `fields`; throws if two of them share a name.
  constexpr explicit DistributionSet(const Fields&... fields) : fields_(fields...) {
    const std::array<std::string_view, sizeof...(Fields)> names{fields.name()...};
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (std::size_t j = i + 1; j < names.size(); ++j) {
        if (names[i] == names[j]) {
          detail::invalid_argument("distributions: field '" + std::string(names[i]) +
                                   "' is bound twice; each bound field needs its own name");
        }
      }
    }
  }

  /// Number of bound fields.
  static constexpr std::size_t size() { return sizeof...(Fields); }
  /// Number of doubles in the bound fields, the length of `values()`.
  static constexpr std::size_t value_count() { return (std::size_t{0} + ... + Fields::value_count()); }

  /// The true parameters of a particle: `nominal` with every bound field replaced by a draw
  /// (given its nominal value); unbound fields keep their nominal values. Fields draw in the
  /// order they were given to `distributions(...)`, each field's parts in index order, so a
  /// stream keyed (seed, index, StreamId::parameters) always gives the same Params.
  template <class Params>
    requires(std::same_as<Params, typename Fields::params_type> && ...)
  Params sample(RandomStream& stream, const Params& nominal) const {
    Params params = nominal;
    std::apply([&](const Fields&... fields) { (fields.sample_into(stream, nominal, params), ...); }, fields_);
    return params;
  }

  /// The bound fields' values in `params`, flattened and named ("leg_length", "links[2]",
  /// "axis[0]"), in binding order: what a trace records of a particle's parameters.
  template <class Params>
    requires(std::same_as<Params, typename Fields::params_type> && ...)
  std::vector<NamedValue> values(const Params& params) const {
    std::vector<NamedValue> named;
    named.reserve(value_count());
    std::apply([&](const Fields&... fields) { (fields.append_values(params, named), ...); }, fields_);
    return named;
  }

  /// The `Index`-th field binding, in the order given to `distributions(...)`.
  template <std::size_t Index>
  constexpr const auto& binding() const {
    return std::get<Index>(fields_);
  }

 private:
  std::tuple<Fields...> fields_;
};

/// A `DistributionSet` of the given field bindings (see the file comment).
template <class... Fields>
constexpr DistributionSet<Fields...> distributions(const Fields&... fields) {
  return DistributionSet<Fields...>(fields...);
}

}  // namespace partrace::sampling

namespace partrace {
using sampling::distributions;
using sampling::DistributionSet;
}  // namespace partrace
