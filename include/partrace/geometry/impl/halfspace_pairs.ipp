#pragma once
/// \file
/// Definitions of partrace/geometry/halfspace_pairs.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/halfspace_pairs.hpp>

namespace partrace::geometry::detail {

PARTRACE_DECL void add_rim_contacts(const Vector3& centre, const Vector3& axis, const Vector3& radial_when_flat, double radius,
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

PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3& centre = X_WA.translation;
  plane.add_contact(centre - sphere.radius * plane.normal, plane.height(centre) - sphere.radius, margin, out);
}

PARTRACE_DECL void collide_pair(const Box& box, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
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

PARTRACE_DECL void collide_pair(const Capsule& capsule, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3 half_segment = capsule.half_length * X_WA.rotation.col(2);
  for (const Vector3& end : {Vector3(X_WA.translation + half_segment), Vector3(X_WA.translation - half_segment)}) {
    plane.add_contact(end - capsule.radius * plane.normal, plane.height(end) - capsule.radius, margin, out);
  }
}

PARTRACE_DECL void collide_pair(const Cylinder& cylinder, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3 axis = X_WA.rotation.col(2);
  const Vector3 half_segment = cylinder.half_length * axis;
  for (const Vector3& face_centre : {Vector3(X_WA.translation - half_segment), Vector3(X_WA.translation + half_segment)}) {
    add_rim_contacts(face_centre, axis, X_WA.rotation.col(0), cylinder.radius, plane, margin, out);
  }
}

PARTRACE_DECL void collide_pair(const DiskEdge& disk, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  add_rim_contacts(X_WA.translation, X_WA.rotation.col(2), X_WA.rotation.col(0), disk.radius, Plane(X_WB), margin, out);
}

PARTRACE_DECL void collide_pair(const Convex& convex, const Transform& X_WA, const HalfSpace&, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Plane plane(X_WB);
  const Vector3 deepest = X_WA.apply(convex.support(-(X_WA.rotation.transpose() * plane.normal)));
  plane.add_contact(deepest, plane.height(deepest), margin, out);
}

}  // namespace partrace::geometry::detail
