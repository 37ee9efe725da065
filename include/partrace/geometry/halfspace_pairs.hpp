#pragma once
/// \file
/// Closed-form contacts of each bounded shape (A) with a half-space (B). The signed distance of a
/// point p to the half-space is its height n . (p - o) above the boundary plane (outward normal
/// n, point o); the contact normal from A toward the half-space is -n.
///
/// Internal to narrow_phase.hpp, which handles the argument order.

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
inline void add_rim_contacts(const Vector3& centre, const Vector3& axis, const Vector3& radial_when_flat, double radius,
                             const Plane& plane, double margin, ContactManifold& out) {
  const Vector3 downhill = -(plane.normal - plane.normal.dot(axis) * axis);
  const double tilt_sine = downhill.norm();
  const Vector3 lowest = tilt_sine > 1e-12 ? Vector3(downhill / tilt_sine) : radial_when_flat;
  const Vector3 lowest_point = centre + radius * lowest;
  plane.add_contact(lowest_point, plane.height(lowest_point), margin, out);
  if (tilt_sine >= flat_face_sine) return;
  const Vector3 quarter = axis.cross(lowest);
  for (const Vector3& radial : {Vector3(-lowest), quarter, Vector3(-quarter)}) {
    const Vector3 rim_point = centre + radius * radial;
    plane.add_contact(rim_point, plane.height(rim_point), margin, out);
  }
}

/// Sphere against half-space: the sphere's lowest point.
inline void collide_pair(const Sphere& sphere, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                         double margin, ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3& centre = X_WA.translation;
  plane.add_contact(centre - sphere.radius * plane.normal, plane.height(centre) - sphere.radius, margin, out);
}

/// Box against half-space: every corner below the margin (up to 8; the manifold keeps the deepest).
inline void collide_pair(const Box& box, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                         ContactManifold& out) {
  const Plane plane(X_WB);
  const double centre_height = plane.height(X_WA.translation);
  // Height change per corner sign along each box axis.
  const Vector3 rise = (X_WA.rotation.transpose() * plane.normal).cwiseProduct(box.half_extents);
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3 sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
    const double height = centre_height + sign.dot(rise);
    if (height < margin) plane.add_contact(X_WA.apply(sign.cwiseProduct(box.half_extents)), height, margin, out);
  }
}

/// Capsule against half-space: the lowest points of the two end spheres.
inline void collide_pair(const Capsule& capsule, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                         double margin, ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3 half_segment = capsule.half_length * X_WA.rotation.col(2);
  for (const Vector3& end : {Vector3(X_WA.translation + half_segment), Vector3(X_WA.translation - half_segment)}) {
    plane.add_contact(end - capsule.radius * plane.normal, plane.height(end) - capsule.radius, margin, out);
  }
}

/// Cylinder against half-space: the lowest rim point of each end face, plus more rim points of
/// a face lying nearly flat (so an upright cylinder stands on at least three points).
inline void collide_pair(const Cylinder& cylinder, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                         double margin, ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3 axis = X_WA.rotation.col(2);
  const Vector3 half_segment = cylinder.half_length * axis;
  for (const Vector3& face_centre : {Vector3(X_WA.translation - half_segment), Vector3(X_WA.translation + half_segment)}) {
    add_rim_contacts(face_centre, axis, X_WA.rotation.col(0), cylinder.radius, plane, margin, out);
  }
}

/// Disk edge against half-space: the lowest rim point, plus three more when the disk lies nearly flat.
inline void collide_pair(const DiskEdge& disk, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                         double margin, ContactManifold& out) {
  add_rim_contacts(X_WA.translation, X_WA.rotation.col(2), X_WA.rotation.col(0), disk.radius, Plane(X_WB), margin, out);
}

/// Convex shape against half-space: its support point along -n, the deepest point.
inline void collide_pair(const Convex& convex, const Transform& X_WA, const HalfSpace&, const Transform& X_WB,
                         double margin, ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3 deepest = X_WA.apply(convex.support(-(X_WA.rotation.transpose() * plane.normal)));
  plane.add_contact(deepest, plane.height(deepest), margin, out);
}

}  // namespace partrace::geometry::detail
