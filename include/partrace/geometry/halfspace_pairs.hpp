#pragma once
/// \file
/// Closed-form contacts of each bounded shape (A) with a half-space (B). The signed distance of a
/// point p to the half-space is its height n . (p - o) above the boundary plane (outward normal
/// n, point o); the contact normal from A toward the half-space is -n.
///
/// Internal to narrow_phase.hpp, which handles the argument order.

#include <partrace/compilation.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/math/transform.hpp>

#include <cmath>

namespace partrace::geometry::detail {

/// The boundary plane of a placed half-space (world).
struct Plane {
  Vector3 normal;  ///< outward unit normal
  Vector3 point;   ///< a point of the boundary plane, m

  explicit Plane(const Transform& X_WH) : normal(X_WH.rotation.col(2)), point(X_WH.translation) {}

  /// Signed height (m) of `p` above the plane: > 0 outside the solid.
  double height(const Vector3& p) const { return normal.dot(p - point); }

  /// Adds the contact of A's surface point `point_on_a`, `height` (m) above the plane, when it is
  /// below `margin` (m).
  void add_contact(const Vector3& point_on_a, double height, double margin, ContactManifold& out) const {
    if (height < margin) out.add({point_on_a - (0.5 * height) * normal, -normal, height});
  }
};

/// An end face or disk is treated as lying flat on the plane when the sine of the angle between
/// its plane and the boundary plane is below this (about 5.7 degrees); it then contributes four
/// rim points instead of one, so that it can stand on the plane.
inline constexpr double flat_face_sine = 0.1;

/// Adds the rim points of a circle (centre, unit `axis`, `radius`; world, m) against the plane:
/// the lowest rim point, and, when the circle lies nearly flat, three more at quarter turns from
/// it. `radial_when_flat` is a unit vector perpendicular to `axis` that fixes the points of an
/// exactly flat circle.
PARTRACE_DECL void add_rim_contacts(const Vector3& centre, const Vector3& axis, const Vector3& radial_when_flat, double radius,
                                    const Plane& plane, double margin, ContactManifold& out);

/// Sphere against half-space: the sphere's lowest point.
PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Box against half-space: every corner below the margin (up to 8; the manifold keeps the deepest).
PARTRACE_DECL void collide_pair(const Box& box, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                                ContactManifold& out);

/// Capsule against half-space: the lowest points of the two end spheres.
PARTRACE_DECL void collide_pair(const Capsule& capsule, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Cylinder against half-space: the lowest rim point of each end face, plus more rim points of
/// a face lying nearly flat (so an upright cylinder stands on at least three points).
PARTRACE_DECL void collide_pair(const Cylinder& cylinder, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Disk edge against half-space: the lowest rim point, plus three more when the disk lies nearly flat.
PARTRACE_DECL void collide_pair(const DiskEdge& disk, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Convex shape against half-space: its support point along -n, the deepest point.
PARTRACE_DECL void collide_pair(const Convex& convex, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                                double margin, ContactManifold& out);

}  // namespace partrace::geometry::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/halfspace_pairs.ipp>
#endif
