#pragma once
/// \file
/// Axis-aligned bounding boxes in the world frame, for the broad phase.

#include <partrace/compilation.hpp>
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
PARTRACE_DECL Aabb half_space_aabb(const Transform& X_WS);

}  // namespace detail

/// The world-frame bounding box of `shape` at pose `X_WS` (shape frame in world). Tight for
/// sphere, box, cylinder, capsule and disk edge; for a half-space, everything unless its normal
/// is axis-aligned (then bounded by its plane on that side); for Convex, the box of its bounding
/// sphere.
PARTRACE_DECL Aabb world_aabb(const Shape& shape, const Transform& X_WS);

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/aabb.ipp>
#endif
