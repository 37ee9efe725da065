#pragma once
/// \file
/// Box against box: the separating-axis test over the 15 candidate axes (3 face normals of each
/// box, 9 edge-edge cross products) picks the axis of least penetration (or largest gap). On a
/// face axis, the incident face of the other box is clipped against the side planes of the
/// reference face (Sutherland-Hodgman), giving up to 8 points, so that stacked boxes rest on a
/// full contact patch; on an edge axis, the two edges give one point.
///
/// Internal to narrow_phase.hpp.

#include <partrace/compilation.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/convex_pair.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/geometry/pair_tests.hpp>
#include <partrace/math/transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace partrace::geometry::detail {

/// The axis the separating-axis test picked.
struct BoxSeparation {
  enum class Feature { face_of_a, face_of_b, edges };
  Feature feature = Feature::face_of_a;
  int axis_of_a = 0;        ///< face normal (face_of_a) or edge direction (edges) of A
  int axis_of_b = 0;        ///< face normal (face_of_b) or edge direction (edges) of B
  double separation = 0.0;  ///< m: gap along the axis (< 0: overlap), a lower bound on the distance
  Vector3 normal = Vector3::UnitZ();  ///< world unit axis, from A toward B
};

/// The separating-axis test. Faces are preferred to edges, and A's faces to B's, unless the
/// other feature separates by more than 0.1 % of the smallest half extent, so that the choice
/// does not flicker between nearly equal axes from one step to the next.
PARTRACE_DECL BoxSeparation box_box_separation(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB);

/// A convex polygon of at most 8 vertices (world, m), the most a quadrilateral clipped by four
/// planes can have.
struct ClipPolygon {
  std::array<Vector3, 8> vertex;
  int size = 0;

  void push(const Vector3& p) {
    if (size < static_cast<int>(vertex.size())) vertex[size++] = p;
  }
};

/// The part of `polygon` where `direction . p <= limit` (one Sutherland-Hodgman step).
PARTRACE_DECL ClipPolygon clip(const ClipPolygon& polygon, const Vector3& direction, double limit);

/// Contacts of the face of `reference` (at `X_WR`) with outward normal `normal` (world) against
/// the face of `incident` (at `X_WI`) that faces it most. `normal_sign` is +1 when the reference
/// box is A and -1 when it is B, turning the reference normal into the A-to-B contact normal.
PARTRACE_DECL void add_face_contacts(const Box& reference, const Transform& X_WR, int reference_axis, const Vector3& normal,
                                     const Box& incident, const Transform& X_WI, double normal_sign, double margin,
                                     ContactManifold& out);

/// The contact of edge `axis_of_a` of A with edge `axis_of_b` of B across `separation`.
PARTRACE_DECL void add_edge_contact(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB,
                                    const BoxSeparation& separation, ContactManifold& out);

/// Box against box. Should clipping leave no point within the margin although the boxes are
/// closer than it along every axis (boxes meeting corner to corner), the general convex pair
/// supplies the contact.
PARTRACE_DECL void collide_pair(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB, double margin,
                                ContactManifold& out);

/// Signed distance of two boxes: GJK's exact distance when apart, else the deepest contact point.
PARTRACE_DECL DistanceResult box_box_signed_distance(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB);

}  // namespace partrace::geometry::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/box_box.ipp>
#endif
