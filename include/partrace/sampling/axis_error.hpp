#pragma once
/// \file
/// `conical_axis_error`: the random misalignment of a unit axis (a joint axis), as the paper's
/// "joint axis (conical error)".

#include <partrace/compilation.hpp>
#include <partrace/math/frames.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <cmath>

namespace partrace::sampling {

namespace detail {

// The vector arithmetic of the tilt is written out with explicit `std::fma` in a fixed order,
// rather than left to Eigen, so that its rounding is the same whatever instructions the build
// uses (see detail/deterministic_math.hpp).

/// `a . b`.
inline double dot(const Vector3& a, const Vector3& b) {
  return std::fma(a.x(), b.x(), std::fma(a.y(), b.y(), a.z() * b.z()));
}

/// `v / |v|`; expects a non-zero finite vector.
PARTRACE_DECL Vector3 unit_vector(const Vector3& v);

/// `a * d - b * c`.
inline double difference_of_products(double a, double d, double b, double c) { return std::fma(a, d, -(b * c)); }

/// `a x b`.
PARTRACE_DECL Vector3 cross(const Vector3& a, const Vector3& b);

/// `base + s u + t w`.
PARTRACE_DECL Vector3 add_scaled(const Vector3& base, double s, const Vector3& u, double t, const Vector3& w);

}  // namespace detail

/// A random tilt of a nominal unit axis a: with (u, w) a unit basis of the plane orthogonal to
/// a, the draw is `unit(a + e_u u + e_w w)` with e_u, e_w independent N(0, sigma^2), sigma in
/// radians. The tilt angle is atan(|e|), so for small sigma its RMS is sigma sqrt(2) (smaller by a
/// relative 4 sigma^2 / 3); the tilt direction is uniform around a. The nominal need not be
/// unit length (it is normalised first); the draw always is.
///
/// There is no `sample(stream)` without a nominal: a zero axis has no direction to tilt.
class ConicalAxisError {
 public:
  /// Throws unless sigma >= 0 and finite.
  constexpr explicit ConicalAxisError(double sigma) : sigma_(sigma) {
    detail::require_non_negative("conical_axis_error", "sigma", sigma);
  }
  /// The standard deviation of each off-axis component, rad.
  constexpr double sigma() const { return sigma_; }
  /// A tilted unit axis around `nominal` (two normal draws, e_u then e_w); throws if the nominal
  /// is zero or not finite.
  Vector3 sample(RandomStream& stream, const Vector3& nominal) const;

  /// `unit(a + e_u u + e_w w)` for the given off-axis components e_u, e_w (rad), a being
  /// `nominal` normalised and (u, w) the basis of the file comment: `sample` with its two draws
  /// given. Throws if the nominal is zero or not finite.
  Vector3 tilted(const Vector3& nominal, double along_first, double along_second) const;

 private:
  double sigma_;
};

/// A conical error of sigma radians per off-axis component (see `ConicalAxisError`).
constexpr ConicalAxisError conical_axis_error(double sigma) { return ConicalAxisError(sigma); }

}  // namespace partrace::sampling

namespace partrace {
using sampling::conical_axis_error;
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/axis_error.ipp>
#endif
