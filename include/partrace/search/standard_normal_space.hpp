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
inline double normal_quantile(double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("normal_quantile: p must be in [0, 1], got " + std::to_string(p));
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01,
                          -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double central = 0.02425;
  double x;
  if (p < central || p > 1.0 - central) {
    const double tail = p < central ? p : 1.0 - p;
    const double q = std::sqrt(-2.0 * std::log(tail));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > central) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step on Phi(x) - p.
  const double u = (normal_cdf(x) - p) * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

/// The standard normal density phi(z).
inline double normal_density(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

namespace detail {

/// A standard normal conditioned on |z| <= k, as a function of an unconditioned standard normal
/// z (monotone, odd): Phi^-1(Phi(-k) + Phi(z) (Phi(k) - Phi(-k))), from the lower tail for z <= 0
/// and by symmetry above.
inline double truncated_from_standard(double z, double k) {
  if (k == std::numeric_limits<double>::infinity()) return z;
  const double lower_tail = normal_cdf(-k);
  const double mass = 1.0 - 2.0 * lower_tail;
  const double below = normal_cdf(-std::abs(z));
  const double value = std::min(normal_quantile(lower_tail + below * mass), 0.0);
  return z <= 0.0 ? std::max(value, -k) : std::min(-value, k);
}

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
