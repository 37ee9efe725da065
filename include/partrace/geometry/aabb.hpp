#pragma once
/// \file
/// Axis-aligned bounding boxes in the world frame, for the broad phase.

#include <partrace/geometry/shapes.hpp>
#include <partrace/math/transform.hpp>

#include <cmath>
#include <limits>

namespace partrace::geometry {

/// An axis-aligned box `min <= p <= max` (world frame, m). Bounds may be infinite.
struct Aabb {
  Vector3 min = Vector3::Zero();  ///< lower corner, m
  Vector3 max = Vector3::Zero();  ///< upper corner, m

  /// True when the two boxes share at least one point (touching counts).
  bool overlaps(const Aabb& other) const {
    return (min.array() <= other.max.array()).all() && (other.min.array() <= max.array()).all();
  }

  /// This box grown by `margin` (m) on every side.
  Aabb inflated(double margin) const {
    return {(min.array() - margin).matrix(), (max.array() + margin).matrix()};
  }
};

namespace detail {

/// The box of half widths `extent` (m) about `centre`.
inline Aabb box_about(const Vector3& centre, const Vector3& extent) { return {centre - extent, centre + extent}; }

/// Per world axis, sqrt(1 - axis_i^2): the half width, per unit radius, of a circle whose unit
/// normal is `axis`.
inline Vector3 circle_extent_per_radius(const Vector3& axis) {
  return (1.0 - axis.array().square()).max(0.0).sqrt().matrix();
}

/// The bound of a half-space: the whole space unless its normal is a world axis, when the
/// region beyond the boundary plane is cut off.
inline Aabb half_space_aabb(const Transform& X_WS) {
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

/// The world-frame bounding box of `shape` at pose `X_WS` (shape frame in world). Tight for
/// sphere, box, cylinder, capsule and disk edge; for a half-space, everything unless its normal
/// is axis-aligned (then bounded by its plane on that side); for Convex, the box of its bounding
/// sphere.
inline Aabb world_aabb(const Shape& shape, const Transform& X_WS) {
  struct Bound {
    const Transform& X_WS;
    Aabb operator()(const Sphere& s) const { return detail::box_about(X_WS.translation, Vector3::Constant(s.radius)); }
    Aabb operator()(const Box& b) const {
      return detail::box_about(X_WS.translation, X_WS.rotation.cwiseAbs() * b.half_extents);
    }
    Aabb operator()(const Cylinder& c) const {
      const Vector3 axis = X_WS.rotation.col(2);
      return detail::box_about(X_WS.translation,
                               c.half_length * axis.cwiseAbs() + c.radius * detail::circle_extent_per_radius(axis));
    }
    Aabb operator()(const Capsule& c) const {
      const Vector3 axis = X_WS.rotation.col(2);
      return detail::box_about(X_WS.translation, ((c.half_length * axis.cwiseAbs()).array() + c.radius).matrix());
    }
    Aabb operator()(const HalfSpace&) const { return detail::half_space_aabb(X_WS); }
    Aabb operator()(const DiskEdge& d) const {
      return detail::box_about(X_WS.translation, d.radius * detail::circle_extent_per_radius(X_WS.rotation.col(2)));
    }
    Aabb operator()(const Convex& c) const {
      return detail::box_about(X_WS.translation, Vector3::Constant(c.bounding_radius));
    }
  };
  return std::visit(Bound{X_WS}, shape);
}

}  // namespace partrace::geometry
