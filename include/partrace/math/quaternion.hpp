#pragma once
/// \file
/// Quaternion and rotation helpers: exponential maps, axis-angle, and the twist exponential.

#include <partrace/math/transform.hpp>

#include <cmath>

namespace partrace {

/// The rotation by angle |r| (rad) about axis r / |r|: the exponential map of a rotation vector.
inline Quaternion quaternion_exp(const Vector3& rotation_vector) {
  const double angle = rotation_vector.norm();
  const double half = 0.5 * angle;
  // sin(half) / angle with its series near zero, so small rotations keep full precision.
  const double s = angle < 1e-8 ? 0.5 - angle * angle / 48.0 : std::sin(half) / angle;
  return Quaternion(std::cos(half), s * rotation_vector.x(), s * rotation_vector.y(), s * rotation_vector.z());
}

/// The rotation vector (axis times angle in rad, angle in [0, pi]) of a unit quaternion.
inline Vector3 quaternion_log(const Quaternion& q) {
  const Quaternion q_pos = q.w() < 0.0 ? Quaternion(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  const double vector_norm = q_pos.vec().norm();
  const double angle = 2.0 * std::atan2(vector_norm, q_pos.w());
  if (vector_norm < 1e-12) return 2.0 * q_pos.vec();
  return (angle / vector_norm) * q_pos.vec();
}

/// The rotation matrix of angle (rad) about a unit axis.
inline Matrix3 rotation_about(const Vector3& unit_axis, double angle) {
  return Eigen::AngleAxisd(angle, unit_axis).toRotationMatrix();
}

/// Elementary rotations about x, y and z by an angle in rad.
inline Matrix3 rotation_x(double angle) { return rotation_about(Vector3::UnitX(), angle); }
inline Matrix3 rotation_y(double angle) { return rotation_about(Vector3::UnitY(), angle); }
inline Matrix3 rotation_z(double angle) { return rotation_about(Vector3::UnitZ(), angle); }

/// Advances an orientation by a constant body-frame angular velocity (rad/s) for dt (s):
/// `q * exp(omega_body dt)`, renormalised so that the quaternion stays unit.
inline Quaternion integrate_body_rotation(const Quaternion& q, const Vector3& omega_body, double dt) {
  Quaternion next = q * quaternion_exp(omega_body * dt);
  next.normalize();
  return next;
}

/// The pose reached by moving for unit time with the constant body twist `twist` = [omega; v]
/// (rad, m): the exponential map of se(3). `X_WB * twist_exp(v_B * dt)` integrates a body pose.
inline Transform twist_exp(const Vector6& twist) {
  const Vector3 w = twist.head<3>();
  const Vector3 v = twist.tail<3>();
  const double angle = w.norm();
  const Matrix3 w_hat = skew(w);
  double a;  // (1 - cos angle) / angle^2
  double b;  // (angle - sin angle) / angle^3
  if (angle < 1e-5) {
    const double a2 = angle * angle;
    a = 0.5 - a2 / 24.0;
    b = 1.0 / 6.0 - a2 / 120.0;
  } else {
    a = (1.0 - std::cos(angle)) / (angle * angle);
    b = (angle - std::sin(angle)) / (angle * angle * angle);
  }
  Transform out;
  out.rotation = quaternion_exp(w).toRotationMatrix();
  out.translation = v + a * (w_hat * v) + b * (w_hat * (w_hat * v));
  return out;
}

}  // namespace partrace
