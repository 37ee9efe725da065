#pragma once
/// \file
/// Definitions of partrace/geometry/aabb.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/aabb.hpp>

namespace partrace::geometry {
namespace detail {

PARTRACE_DECL Aabb half_space_aabb(const Transform& X_WS) {
  constexpr double infinity = std::numeric_limits<double>::infinity();
  Aabb bound{Vector3::Constant(-infinity), Vector3::Constant(infinity)};
  const Vector3 normal = X_WS.rotation.col(2);
  for (int i = 0; i < 3; ++i) {
    // A proper rotation's column is unit length, so |normal_i| near 1 means axis-aligned.
    if (normal(i) > 1.0 - 1e-12) bound.max(i) = X_WS.translation(i);
    if (normal(i) < -1.0 + 1e-12) bound.min(i) = X_WS.translation(i);
  }
  return bound;
}

}  // namespace detail
}  // namespace partrace::geometry

namespace partrace::geometry {

PARTRACE_DECL Aabb world_aabb(const Shape& shape, const Transform& X_WS) {
  struct Bound {
    const Transform& X_WS;
    Aabb operator()(const Sphere& s) const { return detail::box_about(X_WS.translation, Vector3::Constant(s.radius)); }
    Aabb operator()(const Box& b) const { return detail::box_about(X_WS.translation, X_WS.rotation.cwiseAbs() * b.half_extents); }
    Aabb operator()(const Cylinder& c) const {
      const Vector3 axis = X_WS.rotation.col(2);
      return detail::box_about(X_WS.translation, c.half_length * axis.cwiseAbs() + c.radius * detail::circle_extent_per_radius(axis));
    }
    Aabb operator()(const Capsule& c) const {
      const Vector3 axis = X_WS.rotation.col(2);
      return detail::box_about(X_WS.translation, ((c.half_length * axis.cwiseAbs()).array() + c.radius).matrix());
    }
    Aabb operator()(const HalfSpace&) const { return detail::half_space_aabb(X_WS); }
    Aabb operator()(const DiskEdge& d) const {
      return detail::box_about(X_WS.translation, d.radius * detail::circle_extent_per_radius(X_WS.rotation.col(2)));
    }
    Aabb operator()(const Convex& c) const { return detail::box_about(X_WS.translation, Vector3::Constant(c.bounding_radius)); }
  };
  return std::visit(Bound{X_WS}, shape);
}

}  // namespace partrace::geometry
