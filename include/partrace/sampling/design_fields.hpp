#pragma once
/// \file
/// `design_fields(field1, field2, ...)`: turns the points of a design (grid, Halton, Latin
/// hypercube) into `Params`, one coordinate per double of the bound fields.
///
/// Each field is bound as for `distributions(...)`, with a distribution that has a quantile:
/// `uniform(low, high)`, `uniform_relative`, `offset_uniform` or `constant`. Coordinate u in
/// [0, 1] becomes the distribution's value at probability u, so a field bound to
/// `uniform(-0.01, 0.01)` spans that range as its coordinate spans [0, 1]: a Halton or Latin
/// hypercube design then samples the same distribution as Monte Carlo would, only more evenly.
/// Coordinates are taken in binding order, each field's doubles in index order.
///
/// ```cpp
/// constexpr auto map = partrace::design_fields(
///     partrace::field<&Walker::Params::xcm>("xcm", partrace::uniform(-0.01, 0.01)),
///     partrace::field<&Walker::Params::m2>("m2", partrace::uniform_relative(0.2)));
/// const auto halton = partrace::halton_design(map.dimensions());
/// const Walker::Params params_of_point_7 = map.params(nominal, halton.point(7));
/// ```

#include <partrace/sampling/named_value.hpp>
#include <partrace/sampling/detail/field_parts.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/distribution_set.hpp>
#include <partrace/sampling/field.hpp>

#include <concepts>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace partrace::sampling {

/// Field bindings that map a design's unit coordinates to `Params` (see the file comment).
/// Validated like a `DistributionSet`: one Params struct, no member bound twice, unique names.
template <class... Fields>
class DesignFields {
  static_assert(
      (detail::binds<detail::QuantileLeaf, typename Fields::distribution_type, typename Fields::value_type>() && ...),
                "design_fields(...): a field's distribution must provide quantile(double unit, double nominal) for "
                "each double of the member: bind uniform, uniform_relative, offset_uniform or constant");

 public:
  /// The design map of `fields`; throws if two of them share a name.
  constexpr explicit DesignFields(const Fields&... fields) : set_(fields...) {}

  /// Number of coordinates a point must have: the doubles in the bound fields.
  static constexpr std::size_t dimensions() { return DistributionSet<Fields...>::value_count(); }

  /// `nominal` with every bound field set from `unit_point` (coordinates in [0, 1]); throws if the
  /// point does not have `dimensions()` coordinates or one is outside [0, 1].
  template <class Params>
    requires(std::same_as<Params, typename Fields::params_type> && ...)
  Params params(const Params& nominal, std::span<const double> unit_point) const {
    if (unit_point.size() != dimensions()) {
      detail::invalid_argument("design_fields: the point has " + std::to_string(unit_point.size()) +
                               " coordinates, the fields need " + std::to_string(dimensions()));
    }
    Params params = nominal;
    std::size_t next_coordinate = 0;
    auto assign = [&]<std::size_t... Index>(std::index_sequence<Index...>) {
      (assign_field(set_.template binding<Index>(), nominal, params, unit_point, next_coordinate), ...);
    };
    assign(std::index_sequence_for<Fields...>{});
    return params;
  }

  /// The bound fields' values in `params`, flattened and named, in binding order.
  template <class Params>
    requires(std::same_as<Params, typename Fields::params_type> && ...)
  std::vector<NamedValue> values(const Params& params) const {
    return set_.values(params);
  }

 private:
  template <class Field, class Params>
  static void assign_field(const Field& field, const Params& nominal, Params& params,
                           std::span<const double> unit_point, std::size_t& next_coordinate) {
    auto at_quantile = [&](const auto& distribution, const double& nominal_part, double& part) {
      part = distribution.quantile(unit_point[next_coordinate++], nominal_part);
    };
    try {
      detail::for_each_part<detail::QuantileLeaf>(field.distribution(), nominal.*Field::member, params.*Field::member,
                                                  at_quantile);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("field '" + std::string(field.name()) + "': " + error.what());
    }
  }

  DistributionSet<Fields...> set_;
};

/// The design map of the given field bindings (see `DesignFields`).
template <class... Fields>
constexpr DesignFields<Fields...> design_fields(const Fields&... fields) {
  return DesignFields<Fields...>(fields...);
}

}  // namespace partrace::sampling

namespace partrace {
using sampling::design_fields;
using sampling::DesignFields;
}  // namespace partrace
