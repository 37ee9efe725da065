#pragma once
/// \file
/// Frame notation and the basic fixed-size types used throughout partrace.
///
/// Notation. `X_AB` is the pose of frame B measured in frame A: a point with coordinates `p_B` in
/// B has coordinates `p_A = X_AB * p_B` in A. Poses compose left to right: `X_AC = X_AB * X_BC`.
/// `W` is the world frame, `B` a body frame, `J` a joint frame, `P` a parent body frame.
///
/// Spatial vectors follow Featherstone's ordering. A spatial motion vector (a twist) is
/// `[angular; linear]` = `[omega; v]`, where `v` is the velocity of the material point that is
/// momentarily at the frame origin (units rad/s and m/s). A spatial force vector (a wrench) is
/// `[moment; force]` = `[n; f]`, with the moment taken about the frame origin (N m and N). Unless a
/// name says otherwise, a body's spatial vectors are expressed in that body's own frame.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace partrace {

using Vector3 = Eigen::Vector3d;                ///< A 3-vector (metres, or as documented).
using Matrix3 = Eigen::Matrix3d;                ///< A 3 x 3 matrix (rotation or inertia).
using Vector6 = Eigen::Matrix<double, 6, 1>;    ///< A spatial motion or force vector.
using Matrix6 = Eigen::Matrix<double, 6, 6>;    ///< A spatial operator (inertia, transform).
using Quaternion = Eigen::Quaterniond;          ///< A unit quaternion for orientations.

/// Standard gravity, in m/s^2.
inline constexpr double standard_gravity = 9.80665;

/// The skew-symmetric matrix `[v]x` with `[v]x * u == v.cross(u)`.
inline Matrix3 skew(const Vector3& v) {
  Matrix3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace partrace
