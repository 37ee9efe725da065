#pragma once
/// \file
/// The normal family of scalar distributions: `normal`, `truncated_normal`, `normal_relative`,
/// `offset_normal` and `log_normal`.
///
/// Each is a small literal type checked when it is made: an invalid parameter throws
/// `std::invalid_argument` naming the distribution, the parameter and its value
/// ("normal: sigma must be >= 0 and finite, got -0.1"), and an invalid literal in a `constexpr`
/// context does not compile. Each offers `sample(stream, nominal)` for a field with a nominal
/// value, and `sample(stream)` for noise (the nominal taken as 0). Parameters are in the unit of
/// the field a distribution is bound to, except where stated. How many words a sample draws
/// from the stream depends on the draws themselves (rejection) and on k, never on the mean, sigma
/// or nominal value (sigma = 0 draws too): changing a nominal value does not shift the draws of
/// the fields after it.

#include <partrace/compilation.hpp>
#include <partrace/sampling/detail/deterministic_math.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <cmath>
#include <limits>

namespace partrace::sampling {

namespace detail {

/// A standard normal conditioned on |z| <= k (k > 0; infinity for no cut). Exact bounds by
/// rejection: for k >= 1 from normals (accepts at least 68 % of them), for k < 1 from uniforms on
/// [-k, k] accepted with probability exp(-z^2 / 2) (at least 60 %).
PARTRACE_DECL double truncated_standard_normal(RandomStream& stream, double k);

/// `center + sigma * z` rounded once: a draw at z standard deviations from the center.
inline double at_sigmas(double center, double sigma, double z) { return std::fma(sigma, z, center); }

/// `center + side * k * sigma`, the bound of a cut at k sigmas (side = +1 or -1); infinite when k
/// is. Computed as draws are (`at_sigmas`), and rounding is monotonic, so every draw with
/// |z| <= k lies within the bounds exactly.
PARTRACE_DECL double truncation_bound(double center, double sigma, double k, double side);

}  // namespace detail

/// N(mean, sigma^2): an absolute normal, ignoring the nominal value.
class Normal {
 public:
  /// Throws unless mean is finite and sigma >= 0 and finite.
  constexpr Normal(double mean, double sigma) : mean_(mean), sigma_(sigma) {
    detail::require_finite("normal", "mean", mean);
    detail::require_non_negative("normal", "sigma", sigma);
  }
  /// The mean.
  constexpr double mean() const { return mean_; }
  /// The standard deviation.
  constexpr double sigma() const { return sigma_; }
  /// A draw, `mean + sigma * z` with z standard normal.
  double sample(RandomStream& stream) const { return detail::at_sigmas(mean_, sigma_, stream.normal()); }
  /// A draw; the nominal is ignored.
  double sample(RandomStream& stream, double /*nominal*/) const { return sample(stream); }

 private:
  double mean_;
  double sigma_;
};

/// N(mean, sigma^2) conditioned on [mean - k sigma, mean + k sigma], ignoring the nominal value.
/// Every draw lies within `lower()` and `upper()` exactly.
class TruncatedNormal {
 public:
  /// Throws unless mean is finite, sigma >= 0 and finite, and k > 0 (k may be infinite: no cut).
  constexpr TruncatedNormal(double mean, double sigma, double k) : mean_(mean), sigma_(sigma), k_(k) {
    detail::require_finite("truncated_normal", "mean", mean);
    detail::require_non_negative("truncated_normal", "sigma", sigma);
    detail::require_positive("truncated_normal", "k", k);
  }
  /// The mean (also the center of the cut).
  constexpr double mean() const { return mean_; }
  /// The standard deviation before the cut.
  constexpr double sigma() const { return sigma_; }
  /// The half-width of the cut, in sigmas.
  constexpr double k() const { return k_; }
  /// The smallest possible draw, mean - k sigma.
  double lower() const { return detail::truncation_bound(mean_, sigma_, k_, -1.0); }
  /// The largest possible draw, mean + k sigma.
  double upper() const { return detail::truncation_bound(mean_, sigma_, k_, 1.0); }
  /// A draw.
  double sample(RandomStream& stream) const {
    return detail::at_sigmas(mean_, sigma_, detail::truncated_standard_normal(stream, k_));
  }
  /// A draw; the nominal is ignored.
  double sample(RandomStream& stream, double /*nominal*/) const { return sample(stream); }

 private:
  double mean_;
  double sigma_;
  double k_;
};

/// N(mu, (fraction |mu|)^2) cut at mu +- k fraction |mu|, where mu is the nominal value of the
/// field: the paper's "sigma is 5 % of the expected value" is `normal_relative(0.05)`.
class NormalRelative {
 public:
  /// Throws unless fraction >= 0 and finite and k > 0 (k may be infinite: no cut).
  constexpr NormalRelative(double fraction, double k) : fraction_(fraction), k_(k) {
    detail::require_non_negative("normal_relative", "fraction", fraction);
    detail::require_positive("normal_relative", "k", k);
  }
  /// The standard deviation as a fraction of |nominal| (dimensionless).
  constexpr double fraction() const { return fraction_; }
  /// The half-width of the cut, in sigmas.
  constexpr double k() const { return k_; }
  /// The standard deviation for a given nominal, fraction |nominal|.
  constexpr double sigma(double nominal) const { return fraction_ * (nominal < 0.0 ? -nominal : nominal); }
  /// The smallest possible draw for a given nominal.
  double lower(double nominal) const { return detail::truncation_bound(nominal, sigma(nominal), k_, -1.0); }
  /// The largest possible draw for a given nominal.
  double upper(double nominal) const { return detail::truncation_bound(nominal, sigma(nominal), k_, 1.0); }
  /// A draw around `nominal`; throws if the nominal is not finite.
  double sample(RandomStream& stream, double nominal) const;
  /// A draw around a nominal of 0: always 0 (it still consumes its words).
  double sample(RandomStream& stream) const { return sample(stream, 0.0); }

 private:
  double fraction_;
  double k_;
};

/// nominal + N(0, sigma^2): an absolute error added to the nominal value (a link length known to
/// +- 2.5 mm, a joint zero offset).
class OffsetNormal {
 public:
  /// Throws unless sigma >= 0 and finite.
  constexpr explicit OffsetNormal(double sigma) : sigma_(sigma) {
    detail::require_non_negative("offset_normal", "sigma", sigma);
  }
  /// The standard deviation of the offset.
  constexpr double sigma() const { return sigma_; }
  /// A draw around `nominal`; throws if the nominal is not finite.
  double sample(RandomStream& stream, double nominal) const;
  /// A draw of the offset alone, N(0, sigma^2): zero-mean noise.
  double sample(RandomStream& stream) const { return sample(stream, 0.0); }

 private:
  double sigma_;
};

/// exp(N(mu_log, sigma_log^2)), ignoring the nominal value: a positive quantity whose logarithm
/// is normal. Its median is exp(mu_log) and its geometric standard deviation (the factor one sigma
/// multiplies by) is exp(sigma_log); mu_log is the logarithm of a value in the field's unit,
/// sigma_log is dimensionless. The exponential is `detail::exponential`, the same on every platform.
class LogNormal {
 public:
  /// Throws unless mu_log is finite and sigma_log >= 0 and finite.
  constexpr LogNormal(double mu_log, double sigma_log) : mu_log_(mu_log), sigma_log_(sigma_log) {
    detail::require_finite("log_normal", "mu_log", mu_log);
    detail::require_non_negative("log_normal", "sigma_log", sigma_log);
  }
  /// The mean of the logarithm.
  constexpr double mu_log() const { return mu_log_; }
  /// The standard deviation of the logarithm.
  constexpr double sigma_log() const { return sigma_log_; }
  /// A draw (positive, or 0 / infinity where the exponential under- or overflows).
  double sample(RandomStream& stream) const {
    return detail::exponential(detail::at_sigmas(mu_log_, sigma_log_, stream.normal()));
  }
  /// A draw; the nominal is ignored.
  double sample(RandomStream& stream, double /*nominal*/) const { return sample(stream); }

 private:
  double mu_log_;
  double sigma_log_;
};

/// N(mean, sigma^2), absolute (see `Normal`).
constexpr Normal normal(double mean, double sigma) { return {mean, sigma}; }

/// N(mean, sigma^2) cut at mean +- k sigma (see `TruncatedNormal`).
constexpr TruncatedNormal truncated_normal(double mean, double sigma, double k = 3.0) { return {mean, sigma, k}; }

/// N(nominal, (fraction |nominal|)^2) cut at +- k sigma (see `NormalRelative`).
constexpr NormalRelative normal_relative(double fraction, double k = 3.0) { return {fraction, k}; }

/// nominal + N(0, sigma^2) (see `OffsetNormal`).
constexpr OffsetNormal offset_normal(double sigma) { return OffsetNormal(sigma); }

/// exp(N(mu_log, sigma_log^2)) (see `LogNormal`).
constexpr LogNormal log_normal(double mu_log, double sigma_log) { return {mu_log, sigma_log}; }

}  // namespace partrace::sampling

namespace partrace {
using sampling::log_normal;
using sampling::normal;
using sampling::normal_relative;
using sampling::offset_normal;
using sampling::truncated_normal;
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/normal.ipp>
#endif
