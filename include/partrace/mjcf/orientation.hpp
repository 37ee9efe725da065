#pragma once
/// \file
/// MJCF's ways of writing an orientation (quat, axisangle, euler with eulerseq, xyaxes, zaxis),
/// each turned into a unit quaternion exactly as MuJoCo's compiler does. Angles in radians.

#include <partrace/math/frames.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace::mjcf {

/// The rotation taking +z onto `direction` by the shortest arc (MuJoCo's mjuu_z2quat); a
/// direction along -z gives a half turn about x. Throws std::invalid_argument for a zero vector.
inline Quaternion quaternion_from_z_axis(const Vector3& direction) {
  const double length = direction.norm();
  if (!(length > 1e-14)) throw std::invalid_argument("zaxis is zero");
  const Vector3 unit = direction / length;
  Vector3 axis = Vector3::UnitZ().cross(unit);
  const double sine = axis.norm();
  axis = sine < 1e-10 ? Vector3::UnitX() : Vector3(axis / sine);
  const double angle = std::atan2(sine, unit.z());
  return Quaternion(Eigen::AngleAxisd(angle, axis));
}

/// Rotation by `angle` about `axis` (any length but zero).
inline Quaternion quaternion_from_axis_angle(const Vector3& axis, double angle) {
  const double length = axis.norm();
  if (!(length > 1e-14)) throw std::invalid_argument("axisangle has a zero axis");
  return Quaternion(Eigen::AngleAxisd(angle, axis / length));
}

/// The frame whose x axis is along `x` and whose y axis is `y` made orthogonal to it.
inline Quaternion quaternion_from_xy_axes(const Vector3& x, const Vector3& y) {
  if (!(x.norm() > 1e-14)) throw std::invalid_argument("xyaxes has a zero x axis");
  const Vector3 unit_x = x.normalized();
  const Vector3 orthogonal_y = y - unit_x * unit_x.dot(y);
  if (!(orthogonal_y.norm() > 1e-14)) throw std::invalid_argument("xyaxes has a y axis parallel to its x axis");
  const Vector3 unit_y = orthogonal_y.normalized();
  Matrix3 rotation;
  rotation << unit_x, unit_y, unit_x.cross(unit_y);
  return Quaternion(rotation).normalized();
}

/// Three rotations about the axes named by `sequence` (e.g. "xyz"): lower case rotates about the
/// moving axes (intrinsic), upper case about the fixed ones (extrinsic), as MJCF's eulerseq.
inline Quaternion quaternion_from_euler(const Vector3& angles, std::string_view sequence) {
  if (sequence.size() != 3) throw std::invalid_argument("eulerseq must have three letters, got '" + std::string(sequence) + "'");
  Quaternion result = Quaternion::Identity();
  for (int i = 0; i < 3; ++i) {
    const char letter = sequence[i];
    const int axis = letter == 'x' || letter == 'X' ? 0 : letter == 'y' || letter == 'Y' ? 1 : letter == 'z' || letter == 'Z' ? 2 : -1;
    if (axis < 0) throw std::invalid_argument("eulerseq may contain only x, y, z, X, Y, Z, got '" + std::string(sequence) + "'");
    const Quaternion step(Eigen::AngleAxisd(angles(i), Vector3::Unit(axis)));
    result = letter >= 'a' ? result * step : step * result;
  }
  return result.normalized();
}

}  // namespace partrace::mjcf
