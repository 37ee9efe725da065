#pragma once
/// \file
/// Definitions of partrace/geometry/box_box.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/box_box.hpp>

namespace partrace::geometry::detail {

PARTRACE_DECL BoxSeparation box_box_separation(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB) {
  const Vector3& ha = a.half_extents;
  const Vector3& hb = b.half_extents;
  const Matrix3 r = X_WA.rotation.transpose() * X_WB.rotation;  // B's axes in A's frame
  const Matrix3 r_abs = r.cwiseAbs();
  const Vector3 t = X_WA.rotation.transpose() * (X_WB.translation - X_WA.translation);  // B's centre in A
  const Vector3 t_in_b = r.transpose() * t;
  auto sign = [](double x) { return x >= 0.0 ? 1.0 : -1.0; };

  BoxSeparation face_a;
  face_a.separation = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double s = std::abs(t(i)) - ha(i) - r_abs.row(i).dot(hb);
    if (s > face_a.separation) face_a = {BoxSeparation::Feature::face_of_a, i, 0, s, sign(t(i)) * X_WA.rotation.col(i)};
  }
  BoxSeparation face_b;
  face_b.separation = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < 3; ++j) {
    const double s = std::abs(t_in_b(j)) - hb(j) - r_abs.col(j).dot(ha);
    if (s > face_b.separation) {
      face_b = {BoxSeparation::Feature::face_of_b, 0, j, s, sign(t_in_b(j)) * X_WB.rotation.col(j)};
    }
  }
  BoxSeparation edges;
  edges.separation = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Vector3 axis = Vector3::Unit(i).cross(r.col(j));  // in A's frame
      const double length = axis.norm();
      if (length < 1e-6) continue;  // parallel edges: their axis is one of the face axes
      axis /= length;
      const double s = std::abs(axis.dot(t)) - axis.cwiseAbs().dot(ha) - (r.transpose() * axis).cwiseAbs().dot(hb);
      if (s > edges.separation) {
        edges = {BoxSeparation::Feature::edges, i, j, s, sign(axis.dot(t)) * (X_WA.rotation * axis)};
      }
    }
  }
  const double tolerance = 1e-3 * std::min(ha.minCoeff(), hb.minCoeff());
  BoxSeparation best = face_b.separation > face_a.separation + tolerance ? face_b : face_a;
  if (edges.separation > best.separation + tolerance) best = edges;
  return best;
}

PARTRACE_DECL ClipPolygon clip(const ClipPolygon& polygon, const Vector3& direction, double limit) {
  ClipPolygon kept;
  for (int i = 0; i < polygon.size; ++i) {
    const Vector3& current = polygon.vertex[i];
    const Vector3& next = polygon.vertex[(i + 1) % polygon.size];
    const double current_excess = direction.dot(current) - limit;
    const double next_excess = direction.dot(next) - limit;
    if (current_excess <= 0.0) kept.push(current);
    if ((current_excess <= 0.0) != (next_excess <= 0.0)) {
      kept.push(current + (current_excess / (current_excess - next_excess)) * (next - current));
    }
  }
  return kept;
}

PARTRACE_DECL void add_face_contacts(const Box& reference, const Transform& X_WR, int reference_axis, const Vector3& normal,
                                     const Box& incident, const Transform& X_WI, double normal_sign, double margin, ContactManifold& out) {
  const Vector3 alignment = X_WI.rotation.transpose() * normal;
  int incident_axis = 0;
  alignment.cwiseAbs().maxCoeff(&incident_axis);
  const double facing = alignment(incident_axis) > 0.0 ? -1.0 : 1.0;  // the face whose normal opposes `normal`
  const Vector3 face_centre = X_WI.translation + facing * incident.half_extents(incident_axis) * X_WI.rotation.col(incident_axis);
  const int u = (incident_axis + 1) % 3;
  const int v = (incident_axis + 2) % 3;
  const Vector3 edge_u = incident.half_extents(u) * X_WI.rotation.col(u);
  const Vector3 edge_v = incident.half_extents(v) * X_WI.rotation.col(v);
  ClipPolygon polygon;
  polygon.push(face_centre + edge_u + edge_v);
  polygon.push(face_centre - edge_u + edge_v);
  polygon.push(face_centre - edge_u - edge_v);
  polygon.push(face_centre + edge_u - edge_v);

  const Vector3 reference_centre = X_WR.translation + reference.half_extents(reference_axis) * normal;
  for (const int side_axis : {(reference_axis + 1) % 3, (reference_axis + 2) % 3}) {
    const Vector3 side = X_WR.rotation.col(side_axis);
    const double offset = side.dot(reference_centre);
    const double half_width = reference.half_extents(side_axis);
    polygon = clip(polygon, side, offset + half_width);
    polygon = clip(polygon, -side, -offset + half_width);
  }
  for (int i = 0; i < polygon.size; ++i) {
    const double distance = normal.dot(polygon.vertex[i] - reference_centre);
    if (distance < margin) out.add({polygon.vertex[i] - (0.5 * distance) * normal, normal_sign * normal, distance});
  }
}

PARTRACE_DECL void add_edge_contact(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB,
                                    const BoxSeparation& separation, ContactManifold& out) {
  const Vector3& normal = separation.normal;
  auto edge_midpoint = [&](const Box& box, const Transform& X_WS, int edge_axis, double toward) {
    Vector3 midpoint = X_WS.translation;
    for (int k = 0; k < 3; ++k) {
      if (k == edge_axis) continue;
      const Vector3 axis = X_WS.rotation.col(k);
      midpoint += (toward * axis.dot(normal) >= 0.0 ? 1.0 : -1.0) * box.half_extents(k) * axis;
    }
    return midpoint;
  };
  const Vector3 mid_a = edge_midpoint(a, X_WA, separation.axis_of_a, 1.0);   // A's edge farthest toward B
  const Vector3 mid_b = edge_midpoint(b, X_WB, separation.axis_of_b, -1.0);  // B's edge farthest toward A
  const Vector3 half_a = a.half_extents(separation.axis_of_a) * X_WA.rotation.col(separation.axis_of_a);
  const Vector3 half_b = b.half_extents(separation.axis_of_b) * X_WB.rotation.col(separation.axis_of_b);
  const SegmentParameters closest = closest_between_segments(mid_a - half_a, mid_a + half_a, mid_b - half_b, mid_b + half_b);
  const Vector3 on_a = mid_a + (2.0 * closest.s - 1.0) * half_a;
  const Vector3 on_b = mid_b + (2.0 * closest.t - 1.0) * half_b;
  out.add({0.5 * (on_a + on_b), normal, separation.separation});
}

PARTRACE_DECL void collide_pair(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const BoxSeparation separation = box_box_separation(a, X_WA, b, X_WB);
  if (separation.separation >= margin) return;
  const int count_before = out.count;
  switch (separation.feature) {
    case BoxSeparation::Feature::face_of_a:
      add_face_contacts(a, X_WA, separation.axis_of_a, separation.normal, b, X_WB, 1.0, margin, out);
      break;
    case BoxSeparation::Feature::face_of_b:
      add_face_contacts(b, X_WB, separation.axis_of_b, -separation.normal, a, X_WA, -1.0, margin, out);
      break;
    case BoxSeparation::Feature::edges:
      add_edge_contact(a, X_WA, b, X_WB, separation, out);
      break;
  }
  if (out.count == count_before) collide_convex(a, X_WA, b, X_WB, margin, out);
}

PARTRACE_DECL DistanceResult box_box_signed_distance(const Box& a, const Transform& X_WA, const Box& b, const Transform& X_WB) {
  if (box_box_separation(a, X_WA, b, X_WB).separation > 0.0) return convex_signed_distance(a, X_WA, b, X_WB);
  ContactManifold contacts;
  collide_pair(a, X_WA, b, X_WB, std::numeric_limits<double>::infinity(), contacts);
  return DistanceResult::of(contacts.deepest());
}

}  // namespace partrace::geometry::detail
