#pragma once
/// \file
/// The standard-normal space of a model's uncertainty: every double of the bound fields becomes
/// one coordinate z_i ~ N(0, 1), independent of the others, and each distribution maps its
/// coordinate to a value through its inverse cumulative distribution, value = F^-1(Phi(z)).
/// Sampling z from N(0, I) then samples the model's own distributions exactly, so a search that
/// works on z (subset simulation, importance sampling) has exact densities and every point it
/// visits is a valid particle.
///
/// The maps: `normal`, `offset_normal` and `log_normal` are affine in z (log_normal through the
/// exponential); the truncated ones (`truncated_normal`, `normal_relative`) are
/// Phi^-1(Phi(-k) + Phi(z) (Phi(k) - Phi(-k))), computed from the nearer tail so that no
/// probability is lost to rounding; the uniform ones take their quantile at Phi(z); `constant`
/// ignores its coordinate. `conical_axis_error` spends the three coordinates of its Vector3: the
/// first two are its off-axis components divided by sigma, the third is unused.

#include <partrace/compilation.hpp>
#include <partrace/sampling/axis_error.hpp>
#include <partrace/sampling/detail/deterministic_math.hpp>
#include <partrace/sampling/detail/field_parts.hpp>
#include <partrace/sampling/distribution_set.hpp>
#include <partrace/sampling/normal.hpp>
#include <partrace/sampling/uniform.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace partrace::search {

/// Phi(z), the standard normal cumulative distribution.
inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

/// Phi^-1(p) for p in (0, 1) (-infinity at 0, +infinity at 1): Acklam's rational approximation
/// refined by one Halley step, accurate to a few units in the last place (relative to
/// min(p, 1 - p) below 1/2, so lower tails keep their digits). Throws
/// std::invalid_argument for p outside [0, 1].
PARTRACE_DECL double normal_quantile(double p);

/// The standard normal density phi(z).
inline double normal_density(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

namespace detail {

/// A standard normal conditioned on |z| <= k, as a function of an unconditioned standard normal
/// z (monotone, odd): Phi^-1(Phi(-k) + Phi(z) (Phi(k) - Phi(-k))), from the lower tail for z <= 0
/// and by symmetry above.
PARTRACE_DECL double truncated_from_standard(double z, double k);

}  // namespace detail

/// normal: mean + sigma z.
inline double from_standard_normal(const sampling::Normal& d, double z, double) { return std::fma(d.sigma(), z, d.mean()); }
/// truncated_normal: mean + sigma z_k.
inline double from_standard_normal(const sampling::TruncatedNormal& d, double z, double) {
  return std::fma(d.sigma(), detail::truncated_from_standard(z, d.k()), d.mean());
}
/// normal_relative: nominal + fraction |nominal| z_k.
inline double from_standard_normal(const sampling::NormalRelative& d, double z, double nominal) {
  return std::fma(d.sigma(nominal), detail::truncated_from_standard(z, d.k()), nominal);
}
/// offset_normal: nominal + sigma z.
inline double from_standard_normal(const sampling::OffsetNormal& d, double z, double nominal) { return std::fma(d.sigma(), z, nominal); }
/// log_normal: exp(mu_log + sigma_log z).
inline double from_standard_normal(const sampling::LogNormal& d, double z, double) {
  return sampling::detail::exponential(std::fma(d.sigma_log(), z, d.mu_log()));
}
/// Every distribution with a quantile (uniform, uniform_relative, offset_uniform, constant):
/// its value at probability Phi(z).
template <sampling::QuantileDistribution D>
double from_standard_normal(const D& d, double z, double nominal) {
  return d.quantile(normal_cdf(z), nominal);
}

namespace detail {

/// Leaf rule: a double whose distribution maps from a standard normal, or a Vector3 axis with a
/// conical error.
struct StandardNormalLeaf {
  template <class D, class T>
  static constexpr bool accepts =
      (std::same_as<T, double> && requires(const D& d, double z) { from_standard_normal(d, z, z); }) ||
      (std::same_as<D, sampling::ConicalAxisError> && std::same_as<T, Vector3>);
};

}  // namespace detail

/// The standard-normal space of a distribution set over `Params` (see the file comment).
template <class Set, class Params>
class StandardNormalSpace {
 public:
  /// The space of `distributions` around `nominal`.
  StandardNormalSpace(Set distributions, Params nominal) : distributions_(std::move(distributions)), nominal_(std::move(nominal)) {}

  /// Number of coordinates: the doubles of the bound fields.
  static constexpr std::size_t dimensions() { return Set::value_count(); }

  /// The parameters at standard-normal point `z` (dimensions() coordinates); throws
  /// std::invalid_argument for a point of another size or with a non-finite coordinate.
  Params params(std::span<const double> z) const {
    if (z.size() != dimensions()) {
      throw std::invalid_argument("StandardNormalSpace: the point has " + std::to_string(z.size()) + " coordinates, the distributions need " +
                                  std::to_string(dimensions()));
    }
    for (std::size_t i = 0; i < z.size(); ++i) {
      if (!std::isfinite(z[i])) throw std::invalid_argument("StandardNormalSpace: coordinate " + std::to_string(i) + " is " + std::to_string(z[i]));
    }
    Params params = nominal_;
    std::size_t next = 0;
    auto visit = [&](const auto& distribution, const auto& nominal_part, auto& part) {
      using Part = std::remove_cvref_t<decltype(part)>;
      if constexpr (std::same_as<Part, Vector3>) {
        part = distribution.tilted(nominal_part, distribution.sigma() * z[next], distribution.sigma() * z[next + 1]);
        next += 3;
      } else {
        part = from_standard_normal(distribution, z[next++], nominal_part);
      }
    };
    [&]<std::size_t... Index>(std::index_sequence<Index...>) {
      (assign_field(distributions_.template binding<Index>(), params, visit), ...);
    }(std::make_index_sequence<Set::size()>{});
    return params;
  }

  const Set& distributions() const { return distributions_; }  ///< the uncertainty
  const Params& nominal() const { return nominal_; }           ///< the nominal parameters

 private:
  template <class Field, class Visit>
  void assign_field(const Field& field, Params& params, Visit& visit) const {
    static_assert(sampling::detail::binds<detail::StandardNormalLeaf, typename Field::distribution_type, typename Field::value_type>(),
                  "search: every bound distribution needs a map from a standard normal (from_standard_normal); the library's "
                  "normal, uniform, log-normal, constant and conical-axis distributions have one");
    sampling::detail::for_each_part<detail::StandardNormalLeaf>(field.distribution(), nominal_.*Field::member, params.*Field::member, visit);
  }

  Set distributions_;
  Params nominal_;
};

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/standard_normal_space.ipp>
#endif
