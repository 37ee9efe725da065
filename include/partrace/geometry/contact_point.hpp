#pragma once
/// \file
/// What the narrow phase reports about a pair of shapes A and B: contact points gathered in a
/// fixed-capacity manifold, and the signed distance with its witness points.
///
/// Conventions, shared by every function of the geometry layer:
/// - everything is in the world frame, lengths in metres;
/// - `normal` is a unit vector pointing FROM shape A TOWARD shape B: moving B along it
///   separates the pair;
/// - `distance` is signed: > 0 separated (the gap), 0 touching, < 0 penetrating (minus the depth);
/// - witness points satisfy `point_on_b = point_on_a + distance * normal`, and a contact's
///   `position` is their midpoint.

#include <partrace/compilation.hpp>
#include <partrace/math/frames.hpp>

#include <array>

namespace partrace::geometry {

/// One contact (or speculative, not yet touching) point between shapes A and B.
struct ContactPoint {
  Vector3 position = Vector3::Zero();  ///< world, m: midway between the two surfaces
  Vector3 normal = Vector3::UnitZ();   ///< world, unit: from A toward B
  double distance = 0.0;               ///< m: > 0 separated, < 0 penetrating

  /// The point of A's surface this contact stands for (world, m).
  Vector3 point_on_a() const { return position - (0.5 * distance) * normal; }
  /// The point of B's surface this contact stands for (world, m).
  Vector3 point_on_b() const { return position + (0.5 * distance) * normal; }
};

/// The contact points of one pair of shapes, held without heap memory. When more points are
/// offered than fit, the deepest (smallest distance) are kept.
struct ContactManifold {
  static constexpr int capacity = 8;        ///< most points a manifold holds
  std::array<ContactPoint, capacity> points;  ///< the first `count` entries are valid
  int count = 0;                            ///< number of valid points

  /// Adds `point`; when full, it replaces the shallowest point if it is deeper than that one.
  void add(const ContactPoint& point);

  /// Removes every point.
  void clear() { count = 0; }

  /// True when there is no point.
  bool empty() const { return count == 0; }

  /// The point with the smallest distance; the manifold must not be empty.
  const ContactPoint& deepest() const;

  /// The valid points, for range-for loops.
  const ContactPoint* begin() const { return points.data(); }
  /// End of the valid points.
  const ContactPoint* end() const { return points.data() + count; }
};

/// The signed distance between shapes A and B with its witness points (world, m).
struct DistanceResult {
  double distance = 0.0;                 ///< m: > 0 gap, < 0 penetration depth (negated)
  Vector3 point_on_a = Vector3::Zero();  ///< closest (separated) or deepest (penetrating) point of A
  Vector3 point_on_b = Vector3::Zero();  ///< the matching point of B: point_on_a + distance * normal
  Vector3 normal = Vector3::UnitZ();     ///< unit, from A toward B

  /// The distance a contact point stands for.
  static DistanceResult of(const ContactPoint& point) {
    return {point.distance, point.point_on_a(), point.point_on_b(), point.normal};
  }
};

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/contact_point.ipp>
#endif
