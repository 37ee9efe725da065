#pragma once
/// \file
/// Roll, pitch and yaw: the Z-Y-X (yaw about world z, then pitch about the new y, then roll about
/// the newest x) angles of a rotation, R = Rz(yaw) Ry(pitch) Rx(roll), as robots' attitudes are
/// usually reported.

#include <partrace/math/frames.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace partrace {

/// Roll, pitch and yaw (rad) of `rotation` = Rz(yaw) Ry(pitch) Rx(roll); roll and yaw in
/// (-pi, pi], pitch in [-pi/2, pi/2] (at pitch = +-pi/2 roll and yaw share one angle: yaw is kept).
inline Vector3 roll_pitch_yaw(const Matrix3& rotation) {
  return {std::atan2(rotation(2, 1), rotation(2, 2)), std::asin(std::clamp(-rotation(2, 0), -1.0, 1.0)),
          std::atan2(rotation(1, 0), rotation(0, 0))};
}

/// The rotation Rz(yaw) Ry(pitch) Rx(roll) of the angles (rad) `roll_pitch_yaw`.
inline Matrix3 rotation_from_roll_pitch_yaw(const Vector3& roll_pitch_yaw) {
  return (Eigen::AngleAxisd(roll_pitch_yaw.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(roll_pitch_yaw.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(roll_pitch_yaw.x(), Vector3::UnitX()))
      .toRotationMatrix();
}

}  // namespace partrace
