#pragma once
/// \file
/// Definitions of partrace/sampling/axis_error.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/axis_error.hpp>

namespace partrace::sampling {
namespace detail {

PARTRACE_DECL Vector3 unit_vector(const Vector3& v) {
  const double length = std::sqrt(dot(v, v));
  return Vector3(v.x() / length, v.y() / length, v.z() / length);
}

PARTRACE_DECL Vector3 cross(const Vector3& a, const Vector3& b) {
  return Vector3(difference_of_products(a.y(), b.z(), a.z(), b.y()), difference_of_products(a.z(), b.x(), a.x(), b.z()),
                 difference_of_products(a.x(), b.y(), a.y(), b.x()));
}

PARTRACE_DECL Vector3 add_scaled(const Vector3& base, double s, const Vector3& u, double t, const Vector3& w) {
  return Vector3(std::fma(t, w.x(), std::fma(s, u.x(), base.x())), std::fma(t, w.y(), std::fma(s, u.y(), base.y())),
                 std::fma(t, w.z(), std::fma(s, u.z(), base.z())));
}

}  // namespace detail
}  // namespace partrace::sampling

namespace partrace::sampling {

PARTRACE_DECL Vector3 ConicalAxisError::sample(RandomStream& stream, const Vector3& nominal) const {
  const double along_first = sigma_ * stream.normal();
  const double along_second = sigma_ * stream.normal();
  return tilted(nominal, along_first, along_second);
}

PARTRACE_DECL Vector3 ConicalAxisError::tilted(const Vector3& nominal, double along_first, double along_second) const {
  const double length_squared = detail::dot(nominal, nominal);
  if (!(length_squared > 0.0 && detail::is_finite(length_squared))) {
    detail::invalid_argument("conical_axis_error", "the nominal axis must be non-zero and finite; its squared norm", length_squared);
  }
  const Vector3 axis = detail::unit_vector(nominal);
  // Cross with the coordinate axis least aligned with `axis`: well conditioned, deterministic.
  const Vector3 alignment = axis.cwiseAbs();
  const Vector3 least_aligned = alignment.x() <= alignment.y() && alignment.x() <= alignment.z() ? Vector3::UnitX()
                                : alignment.y() <= alignment.z()                                 ? Vector3::UnitY()
                                                                                                 : Vector3::UnitZ();
  const Vector3 first = detail::unit_vector(detail::cross(axis, least_aligned));
  const Vector3 second = detail::cross(axis, first);
  return detail::unit_vector(detail::add_scaled(axis, along_first, first, along_second, second));
}

}  // namespace partrace::sampling
