#pragma once
/// \file
/// The uniform family of scalar distributions, `uniform`, `uniform_relative` and `offset_uniform`,
/// and the degenerate `constant`.
///
/// Like the normal family (normal.hpp) each is a literal type checked when made, with
/// `sample(stream, nominal)` and `sample(stream)` (nominal 0). Each also has
/// `quantile(unit, nominal)`, the value at probability `unit` in [0, 1], through which the
/// quasi-random and Latin-hypercube designs drive it (see design_fields.hpp). Every sample
/// draws exactly one word from the stream, except `constant`, which draws none.

#include <partrace/compilation.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <cmath>
#include <string>

namespace partrace::sampling {

/// U[low, high]: uniform between two absolute bounds, ignoring the nominal value.
class Uniform {
 public:
  /// Throws unless low and high are finite and low < high.
  constexpr Uniform(double low, double high) : low_(low), high_(high) {
    detail::require_finite("uniform", "low", low);
    detail::require_finite("uniform", "high", high);
    if (!(low < high)) {
      detail::invalid_argument("uniform: low must be < high, got low = " + detail::format_number(low) +
                               ", high = " + detail::format_number(high));
    }
  }
  /// The lower bound.
  constexpr double low() const { return low_; }
  /// The upper bound.
  constexpr double high() const { return high_; }
  /// The value at probability `unit`, low + (high - low) unit; throws unless unit is in [0, 1].
  double quantile(double unit, double /*nominal*/ = 0.0) const;
  /// A draw in [low, high].
  double sample(RandomStream& stream) const { return stream.uniform(low_, high_); }
  /// A draw; the nominal is ignored.
  double sample(RandomStream& stream, double /*nominal*/) const { return sample(stream); }

 private:
  double low_;
  double high_;
};

/// U[mu - fraction |mu|, mu + fraction |mu|], where mu is the nominal value of the field.
class UniformRelative {
 public:
  /// Throws unless fraction >= 0 and finite.
  constexpr explicit UniformRelative(double fraction) : fraction_(fraction) {
    detail::require_non_negative("uniform_relative", "fraction", fraction);
  }
  /// The half-width as a fraction of |nominal| (dimensionless).
  constexpr double fraction() const { return fraction_; }
  /// The value at probability `unit` around `nominal`; throws unless unit is in [0, 1] and the
  /// nominal is finite.
  double quantile(double unit, double nominal) const;
  /// A draw around `nominal`; throws if the nominal is not finite.
  double sample(RandomStream& stream, double nominal) const { return quantile(stream.uniform01(), nominal); }
  /// A draw around a nominal of 0: always 0 (it still consumes its word).
  double sample(RandomStream& stream) const { return sample(stream, 0.0); }

 private:
  double fraction_;
};

/// U[nominal - half_width, nominal + half_width]: an absolute error added to the nominal value
/// (an initial pose known to +- 1 cm).
class OffsetUniform {
 public:
  /// Throws unless half_width >= 0 and finite.
  constexpr explicit OffsetUniform(double half_width) : half_width_(half_width) {
    detail::require_non_negative("offset_uniform", "half_width", half_width);
  }
  /// The half-width of the interval.
  constexpr double half_width() const { return half_width_; }
  /// The value at probability `unit` around `nominal`; throws unless unit is in [0, 1] and the
  /// nominal is finite.
  double quantile(double unit, double nominal) const;
  /// A draw around `nominal`; throws if the nominal is not finite.
  double sample(RandomStream& stream, double nominal) const { return quantile(stream.uniform01(), nominal); }
  /// A draw of the offset alone, U[-half_width, half_width]: zero-mean noise.
  double sample(RandomStream& stream) const { return sample(stream, 0.0); }

 private:
  double half_width_;
};

/// Always `value`, whatever the nominal: pins a field to a chosen value. Draws nothing.
class Constant {
 public:
  /// Throws unless value is finite.
  constexpr explicit Constant(double value) : value_(value) { detail::require_finite("constant", "value", value); }
  /// The value.
  constexpr double value() const { return value_; }
  /// The value, at any probability in [0, 1] (throws outside it).
  constexpr double quantile(double unit, double /*nominal*/ = 0.0) const {
    detail::require_probability("constant", unit);
    return value_;
  }
  /// The value.
  double sample(RandomStream& /*stream*/) const { return value_; }
  /// The value; the nominal is ignored.
  double sample(RandomStream& /*stream*/, double /*nominal*/) const { return value_; }

 private:
  double value_;
};

/// U[low, high], absolute (see `Uniform`).
constexpr Uniform uniform(double low, double high) { return {low, high}; }

/// U[nominal (1 - fraction), nominal (1 + fraction)] for a positive nominal (see `UniformRelative`).
constexpr UniformRelative uniform_relative(double fraction) { return UniformRelative(fraction); }

/// U[nominal - half_width, nominal + half_width] (see `OffsetUniform`).
constexpr OffsetUniform offset_uniform(double half_width) { return OffsetUniform(half_width); }

/// Always `value` (see `Constant`).
constexpr Constant constant(double value) { return Constant(value); }

}  // namespace partrace::sampling

namespace partrace {
using sampling::constant;
using sampling::offset_uniform;
using sampling::uniform;
using sampling::uniform_relative;
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/uniform.ipp>
#endif
