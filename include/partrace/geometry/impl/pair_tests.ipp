#pragma once
/// \file
/// Definitions of partrace/geometry/pair_tests.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/pair_tests.hpp>

namespace partrace::geometry::detail {

PARTRACE_DECL void add_witness_contact(const Vector3& point_on_a, const Vector3& normal, double distance, double margin,
                                       ContactManifold& out) {
  if (distance < margin) out.add({point_on_a + (0.5 * distance) * normal, normal, distance});
}

PARTRACE_DECL void add_ball_contact(const Vector3& centre_a, double radius_a, const Vector3& centre_b, double radius_b,
                                    const Vector3& normal_if_concentric, double margin, ContactManifold& out) {
  const Vector3 centre_line = centre_b - centre_a;
  const double centre_distance = centre_line.norm();
  const Vector3 normal = centre_distance > 0.0 ? Vector3(centre_line / centre_distance) : normal_if_concentric;
  add_witness_contact(centre_a + radius_a * normal, normal, centre_distance - radius_a - radius_b, margin, out);
}

PARTRACE_DECL Vector3 closest_on_segment(const Vector3& start, const Vector3& end, const Vector3& point) {
  const Vector3 along = end - start;
  const double length_squared = along.squaredNorm();
  if (!(length_squared > 0.0)) return start;
  return start + std::clamp((point - start).dot(along) / length_squared, 0.0, 1.0) * along;
}

PARTRACE_DECL SegmentParameters closest_between_segments(const Vector3& p0, const Vector3& p1, const Vector3& q0, const Vector3& q1) {
  const Vector3 d1 = p1 - p0;
  const Vector3 d2 = q1 - q0;
  const Vector3 offset = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(offset);
  SegmentParameters result;
  if (!(a > 0.0) && !(e > 0.0)) return result;
  if (!(a > 0.0)) {
    result.t = std::clamp(f / e, 0.0, 1.0);
    return result;
  }
  const double c = d1.dot(offset);
  if (!(e > 0.0)) {
    result.s = std::clamp(-c / a, 0.0, 1.0);
    return result;
  }
  const double b = d1.dot(d2);
  const double denominator = a * e - b * b;  // >= 0, zero for parallel segments
  result.s = denominator > 0.0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
  result.t = (b * result.s + f) / e;
  if (result.t < 0.0) {
    result.t = 0.0;
    result.s = std::clamp(-c / a, 0.0, 1.0);
  } else if (result.t > 1.0) {
    result.t = 1.0;
    result.s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return result;
}

PARTRACE_DECL void collide_pair(const Sphere& a, const Transform& X_WA, const Sphere& b, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  add_ball_contact(X_WA.translation, a.radius, X_WB.translation, b.radius, Vector3::UnitZ(), margin, out);
}

PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const Capsule& capsule, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Vector3 half_segment = capsule.half_length * X_WB.rotation.col(2);
  const Vector3 core_point = closest_on_segment(X_WB.translation - half_segment, X_WB.translation + half_segment, X_WA.translation);
  add_ball_contact(X_WA.translation, sphere.radius, core_point, capsule.radius, X_WB.rotation.col(0), margin, out);
}

PARTRACE_DECL void collide_pair(const Capsule& a, const Transform& X_WA, const Capsule& b, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Vector3 axis_a = X_WA.rotation.col(2);
  const Vector3 axis_b = X_WB.rotation.col(2);
  const Vector3 p0 = X_WA.translation - a.half_length * axis_a;
  const Vector3 p1 = X_WA.translation + a.half_length * axis_a;
  const Vector3 q0 = X_WB.translation - b.half_length * axis_b;
  const Vector3 q1 = X_WB.translation + b.half_length * axis_b;
  // Crossing segments separate fastest along their common perpendicular, turned toward B.
  Vector3 crossing_normal = axis_a.cross(axis_b);
  if (crossing_normal.squaredNorm() > 1e-24) {
    crossing_normal.normalize();
    if (crossing_normal.dot(X_WB.translation - X_WA.translation) < 0.0) crossing_normal = -crossing_normal;
  } else {
    crossing_normal = X_WA.rotation.col(0);
  }
  const SegmentParameters closest = closest_between_segments(p0, p1, q0, q1);
  auto add_at = [&](double s) {
    const Vector3 on_a = p0 + s * (p1 - p0);
    add_ball_contact(on_a, a.radius, closest_on_segment(q0, q1, on_a), b.radius, crossing_normal, margin, out);
  };
  add_at(closest.s);
  constexpr double parallel_sine = 1e-3;
  if (a.half_length == 0.0 || axis_a.cross(axis_b).norm() >= parallel_sine) return;
  // Overlap of B's segment projected onto A's, in A's segment parameter.
  const Vector3 d1 = p1 - p0;
  const double s_q0 = (q0 - p0).dot(d1) / d1.squaredNorm();
  const double s_q1 = (q1 - p0).dot(d1) / d1.squaredNorm();
  const double overlap_start = std::max(0.0, std::min(s_q0, s_q1));
  const double overlap_end = std::min(1.0, std::max(s_q0, s_q1));
  constexpr double distinct = 1e-6;  // parameters closer than this describe the same point
  if (overlap_end - overlap_start <= distinct) return;
  for (const double s : {overlap_start, overlap_end}) {
    if (std::abs(s - closest.s) > distinct) add_at(s);
  }
}

PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const Box& box, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Vector3& centre = X_WA.translation;
  const Vector3 local = X_WB.apply_inverse(centre);
  const Vector3& h = box.half_extents;
  const Vector3 clamped = local.cwiseMax(-h).cwiseMin(h);
  if (clamped != local) {
    add_ball_contact(centre, sphere.radius, X_WB.apply(clamped), 0.0, Vector3::UnitZ(), margin, out);
    return;
  }
  const Vector3 face_depth = h - local.cwiseAbs();
  int axis = 0;
  face_depth.minCoeff(&axis);
  const Vector3 outward = (local(axis) >= 0.0 ? 1.0 : -1.0) * X_WB.rotation.col(axis);
  add_witness_contact(centre - sphere.radius * outward, -outward, -face_depth(axis) - sphere.radius, margin, out);
}

PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const Cylinder& cylinder, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Vector3& centre = X_WA.translation;
  const Vector3 local = X_WB.apply_inverse(centre);
  const double radial_distance = std::hypot(local.x(), local.y());
  const double h = cylinder.half_length;
  if (radial_distance > cylinder.radius || std::abs(local.z()) > h) {
    Vector3 closest(local.x(), local.y(), std::clamp(local.z(), -h, h));
    if (radial_distance > cylinder.radius) closest.head<2>() *= cylinder.radius / radial_distance;
    add_ball_contact(centre, sphere.radius, X_WB.apply(closest), 0.0, Vector3::UnitZ(), margin, out);
    return;
  }
  const double side_depth = cylinder.radius - radial_distance;
  const double cap_depth = h - std::abs(local.z());
  Vector3 outward_local;
  if (cap_depth <= side_depth) {
    outward_local = (local.z() >= 0.0 ? 1.0 : -1.0) * Vector3::UnitZ();
  } else {
    outward_local = radial_distance > 0.0 ? Vector3(local.x() / radial_distance, local.y() / radial_distance, 0.0) : Vector3::UnitX();
  }
  const Vector3 outward = X_WB.rotation * outward_local;
  add_witness_contact(centre - sphere.radius * outward, -outward, -std::min(cap_depth, side_depth) - sphere.radius, margin, out);
}

PARTRACE_DECL void collide_pair(const Sphere& sphere, const Transform& X_WA, const DiskEdge& disk, const Transform& X_WB, double margin,
                                ContactManifold& out) {
  const Vector3 local = X_WB.apply_inverse(X_WA.translation);
  const double radial_distance = std::hypot(local.x(), local.y());
  Vector3 closest(local.x(), local.y(), 0.0);
  if (radial_distance > disk.radius) closest.head<2>() *= disk.radius / radial_distance;
  // A centre on the disk itself is pushed out along the disk's +z axis (the disk moves along -z).
  add_ball_contact(X_WA.translation, sphere.radius, X_WB.apply(closest), 0.0, -X_WB.rotation.col(2), margin, out);
}

}  // namespace partrace::geometry::detail
