#pragma once
/// \file
/// Closed-form contacts of the round pairs: sphere with sphere, capsule, box, cylinder and disk
/// edge, and capsule with capsule. A sphere or capsule is a point or segment swept by a ball, so
/// each test finds the closest point of the other shape to the core and measures the gap.
///
/// Internal to narrow_phase.hpp, which handles the argument order.

#include <partrace/compilation.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/math/transform.hpp>

#include <algorithm>
#include <cmath>

namespace partrace::geometry::detail {

/// Adds the contact with A's surface point `point_on_a`, unit `normal` (A toward B) and signed
/// `distance` (m) when the distance is below `margin` (m).
PARTRACE_DECL void add_witness_contact(const Vector3& point_on_a, const Vector3& normal, double distance, double margin,
                                       ContactManifold& out);

/// Contact of ball (centre_a, radius_a) with ball (centre_b, radius_b) (world, m; a radius may be
/// 0 for a point). `normal_if_concentric` is used when the centres coincide.
PARTRACE_DECL void add_ball_contact(const Vector3& centre_a, double radius_a, const Vector3& centre_b, double radius_b,
                                    const Vector3& normal_if_concentric, double margin, ContactManifold& out);

/// The point of segment [start, end] closest to `point` (m).
PARTRACE_DECL Vector3 closest_on_segment(const Vector3& start, const Vector3& end, const Vector3& point);

/// Parameters s, t in [0, 1] of the closest points p0 + s (p1 - p0) and q0 + t (q1 - q0) of two segments.
struct SegmentParameters {
  double s = 0.0;
  double t = 0.0;
};

/// Closest points of segments [p0, p1] and [q0, q1]: the unconstrained minimiser of the distance
/// between the two lines, clamped to the first segment, then the second, then the first again.
PARTRACE_DECL SegmentParameters closest_between_segments(const Vector3& p0, const Vector3& p1, const Vector3& q0,
                                                         const Vector3& q1);

/// Sphere against sphere.
PARTRACE_DECL void collide_pair(const Sphere& a, const Transform& X_WA, const Sphere& b, const Transform& X_WB, double margin,
                                ContactManifold& out);

/// Sphere against capsule: the ball around the closest point of the capsule's segment.
PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const Capsule& capsule, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Capsule against capsule: the closest points of the two segments; segments that are nearly
/// parallel also get a contact at each end of their overlap, so a capsule can lie on another.
PARTRACE_DECL void collide_pair(const Capsule& a, const Transform& X_WA, const Capsule& b, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Sphere against box, including a centre inside the box (then the nearest face is the way out).
PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const Box& box, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Sphere against cylinder, including a centre inside the cylinder.
PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const Cylinder& cylinder, const Transform& X_WB,
                                double margin, ContactManifold& out);

/// Sphere against disk edge: the closest point of the flat disk (its face or its rim).
PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const DiskEdge& disk, const Transform& X_WB,
                                double margin, ContactManifold& out);

}  // namespace partrace::geometry::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/pair_tests.ipp>
#endif
