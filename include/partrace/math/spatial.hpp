#pragma once
/// \file
/// Spatial vector algebra: the cross products of motion and force vectors.

#include <partrace/math/frames.hpp>

namespace partrace {

/// The angular part of a spatial vector (rad/s for motion, N m for force).
inline auto angular(const Vector6& s) { return s.head<3>(); }
/// The linear part of a spatial vector (m/s for motion, N for force).
inline auto linear(const Vector6& s) { return s.tail<3>(); }

/// Builds a spatial vector from its angular and linear parts.
inline Vector6 spatial(const Vector3& angular_part, const Vector3& linear_part) {
  Vector6 s;
  s << angular_part, linear_part;
  return s;
}

/// Motion cross product `v x m` (Featherstone's `crm(v) m`): the rate of change of a motion
/// vector `m` fixed in a frame that moves with twist `v`.
inline Vector6 cross_motion(const Vector6& v, const Vector6& m) {
  const auto w = v.head<3>();
  Vector6 out;
  out.head<3>() = w.cross(m.head<3>());
  out.tail<3>() = w.cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}

/// Force cross product `v x* f` (Featherstone's `crf(v) f`): the rate of change of a force
/// vector `f` fixed in a frame that moves with twist `v`.
inline Vector6 cross_force(const Vector6& v, const Vector6& f) {
  const auto w = v.head<3>();
  Vector6 out;
  out.head<3>() = w.cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = w.cross(f.tail<3>());
  return out;
}

}  // namespace partrace
