#pragma once
/// \file
/// The general convex pair: any two bounded shapes, through their support functions. Separated
/// shapes get their exact distance and closest points from GJK on their cores (a sphere's
/// centre, a capsule's segment, any other shape itself) minus the swept radii; overlapping cores
/// get a first depth direction from libccd's MPR on the full shapes, refined with GJK into the
/// direction of least penetration.

#include <partrace/compilation.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/detail/ccd_adapter.hpp>
#include <partrace/geometry/gjk_distance.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/math/transform.hpp>

#include <algorithm>
#include <limits>
#include <type_traits>

namespace partrace::geometry {

namespace detail {

/// A point inside shape `shape` placed at `X_WS` (world, m), from which MPR starts.
template <typename S>
Vector3 interior_point(const S& shape, const Transform& X_WS) {
  if constexpr (std::is_same_v<S, Convex>) {
    // The mean of six support points is a convex combination of points of the shape.
    Vector3 sum = Vector3::Zero();
    for (int k = 0; k < 3; ++k) sum += shape.support(Vector3::Unit(k)) + shape.support(-Vector3::Unit(k));
    return X_WS.apply(sum / 6.0);
  } else {
    return X_WS.translation;
  }
}

/// Budget of `refine_penetration`.
inline constexpr int max_penetration_refinements = 16;
/// `refine_penetration` stops once the normal turns by less than this (rad).
inline constexpr double penetration_normal_tolerance = 1e-8;

/// The penetration of overlapping convex sets A and B (world support functions) along the
/// direction of least penetration nearest to the normal of `estimate` (e.g. MPR's), which is
/// returned unchanged if no step succeeds. `clearance` (m, > 0) is the gap each step leaves.
///
/// MPR measures the overlap along the ray between the interior points, whose surface normal can
/// be far from the direction that separates the shapes soonest. Each refinement step moves B
/// along the current normal just far enough to separate the sets (the overlap of their extents
/// along it, plus the clearance), asks GJK for the contact normal of the separated pair, and
/// takes that as the next normal. The normal stops changing exactly when moving B back along it
/// brings the sets into contact at a point whose surface normal is that direction: a local
/// minimum-translation direction. The depth is the translation minus the remaining gap. A
/// clearance small against the shapes makes each step contract the normal's error by about
/// (depth + clearance) / (radius of curvature), yet large enough that GJK's witness points,
/// and so the normal, stay accurate.
template <typename SupportA, typename SupportB>
DistanceResult refine_penetration(const SupportA& support_a, const SupportB& support_b, const DistanceResult& estimate,
                                  double clearance) {
  DistanceResult result = estimate;
  Vector3 normal = estimate.normal;
  for (int step = 0; step < max_penetration_refinements; ++step) {
    const double overlap = normal.dot(support_a(normal) - support_b(-normal));
    const double translation = overlap + clearance;
    auto moved_b = [&](const Vector3& d) { return Vector3(support_b(d) + translation * normal); };
    const GjkResult separated = gjk_distance(support_a, moved_b, -normal);
    const Vector3 gap = separated.point_on_b - separated.point_on_a;
    if (separated.overlapping || !(gap.squaredNorm() > 0.0)) break;
    result.distance = separated.distance - translation;
    result.point_on_a = separated.point_on_a;
    result.point_on_b = separated.point_on_b - translation * normal;
    result.normal = gap.normalized();
    const bool converged = (result.normal - normal).norm() < penetration_normal_tolerance;
    normal = result.normal;
    if (converged) break;
  }
  return result;
}

/// Adds `result` to `out` as a contact point when its distance is below `margin` (m).
PARTRACE_DECL void add_if_within(const DistanceResult& result, double margin, ContactManifold& out);

/// A bounded shape placed in the world and seen only through its support functions. Every pair
/// of shape types goes through this one type, so that GJK, MPR and the penetration refinement
/// are compiled once instead of once per pair of shape types; the support functions are reached
/// through a pointer, for the same values an inlined call would give.
struct PlacedConvex {
  const void* shape = nullptr;                                     ///< the shape (its type is known to the pointers below)
  Vector3 (*core_support_in_shape)(const void*, const Vector3&) = nullptr;  ///< core support point, shape frame (m)
  Vector3 (*full_support_in_shape)(const void*, const Vector3&) = nullptr;  ///< full support point, shape frame (m)
  Transform X_WS;                                                  ///< the shape's pose in the world
  double sweep_radius = 0.0;                                       ///< m, the radius swept over the core
  double bounding_radius = 0.0;                                    ///< m, about the shape-frame origin
  Vector3 interior = Vector3::Zero();                              ///< a world point inside the shape, where MPR starts (m)

  template <typename S>
  static PlacedConvex of(const S& shape, const Transform& X_WS) {
    PlacedConvex placed;
    placed.shape = &shape;
    placed.core_support_in_shape = [](const void* s, const Vector3& d) { return detail::core_support(*static_cast<const S*>(s), d); };
    placed.full_support_in_shape = [](const void* s, const Vector3& d) { return detail::full_support(*static_cast<const S*>(s), d); };
    placed.X_WS = X_WS;
    placed.sweep_radius = detail::sweep_radius(shape);
    placed.bounding_radius = bounding_radius_of(shape);
    placed.interior = interior_point(shape, X_WS);
    return placed;
  }
  /// The core's support point along world direction `d` (world, m).
  Vector3 core_support(const Vector3& d) const { return X_WS.apply(core_support_in_shape(shape, X_WS.rotation.transpose() * d)); }
  /// The full shape's support point along world direction `d` (world, m).
  Vector3 full_support(const Vector3& d) const { return X_WS.apply(full_support_in_shape(shape, X_WS.rotation.transpose() * d)); }
};

/// `convex_signed_distance` of two placed shapes.
PARTRACE_DECL DistanceResult placed_signed_distance(const PlacedConvex& a, const PlacedConvex& b, double stop_beyond);

}  // namespace detail

/// Signed distance of two bounded convex shapes `a` at `X_WA` and `b` at `X_WB` (see
/// contact_point.hpp for the conventions). Exact up to GJK's tolerance while the cores are
/// apart. When they overlap, MPR's depth direction, refined to the nearest local
/// minimum-translation direction (`detail::refine_penetration`). When the distance exceeds
/// `stop_beyond` (m) the search may stop early and report a lower bound.
template <typename A, typename B>
DistanceResult convex_signed_distance(const A& a, const Transform& X_WA, const B& b, const Transform& X_WB,
                                      double stop_beyond = std::numeric_limits<double>::infinity()) {
  static_assert(!std::is_same_v<A, HalfSpace> && !std::is_same_v<B, HalfSpace>,
                "A half-space is unbounded: use the closed-form half-space pair tests instead.");
  return detail::placed_signed_distance(detail::PlacedConvex::of(a, X_WA), detail::PlacedConvex::of(b, X_WB), stop_beyond);
}

/// Adds the contact of the general convex pair to `out` when its signed distance is below
/// `margin` (m): one point, at the middle of the witness points.
template <typename A, typename B>
void collide_convex(const A& a, const Transform& X_WA, const B& b, const Transform& X_WB, double margin,
                    ContactManifold& out) {
  detail::add_if_within(convex_signed_distance(a, X_WA, b, X_WB, margin), margin, out);
}

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/convex_pair.ipp>
#endif
