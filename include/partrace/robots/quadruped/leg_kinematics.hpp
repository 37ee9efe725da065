#pragma once
/// \file
/// The kinematics of one Links leg as the controller knows it (nominal axes, no zero offsets):
/// forward kinematics, an analytic inverse and the Jacobian, all in the base frame.
///
/// Leg frames (reference/robots.md). The base frame B has x forward, y left, z up. A leg hangs
/// from its abduction joint at `hip` (B). The abduction joint turns about the base x axis; the
/// hip link, `hip_length` long, runs sideways (outward) to the hip-pitch joint; the thigh and
/// shin hang straight down at zero angles and turn about the y axis of the hip link's frame.
/// Each joint's *axis sign* says whether its axis is +x / +y (sign +1) or -x / -y (sign -1), so
/// a joint angle q turns the link by sign * q about the positive base axis.

#include <partrace/math/quaternion.hpp>
#include <partrace/math/transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace partrace::robots::quadruped {

/// The four legs, in the order of the model's joints and of every per-leg array.
enum class Leg { left_front = 0, right_front = 1, left_hind = 2, right_hind = 3 };

/// Number of legs.
inline constexpr int leg_count = 4;
/// Actuated joints per leg: abduction, hip pitch, knee.
inline constexpr int joints_per_leg = 3;
/// Actuated joints of the robot.
inline constexpr int joint_count = leg_count * joints_per_leg;

/// The short names of the legs ("LF", "RF", "LH", "RH"), also the names of their foot geoms.
inline constexpr std::array<const char*, leg_count> leg_names{"LF", "RF", "LH", "RH"};

/// +1 for legs on the left (+y) side of the base, -1 on the right.
constexpr double lateral_side(int leg) { return leg % 2 == 0 ? 1.0 : -1.0; }
/// +1 for front legs (+x), -1 for hind legs.
constexpr double longitudinal_side(int leg) { return leg < 2 ? 1.0 : -1.0; }

/// The nominal geometry of one leg. Lengths in metres.
struct LegGeometry {
  Vector3 hip = Vector3::Zero();  ///< abduction joint in the base frame (m)
  double side = 1.0;              ///< +1 left leg (hip link runs to +y), -1 right leg
  std::array<double, joints_per_leg> axis_sign{1.0, 1.0, 1.0};  ///< sign of each joint axis (x, y, y)
  double knee_bend = 1.0;         ///< sign of the geometric knee angle about +y of the leg's chosen posture
  double hip_length = 0.025;      ///< abduction joint to hip-pitch joint (m)
  double thigh_length = 0.077;    ///< hip pitch to knee (m)
  double shin_length = 0.100;     ///< knee to foot centre (m)
};

namespace detail {

// The foot centre relative to the hip-pitch joint in the abducted frame, for geometric pitch
// angles theta1 (thigh) and theta2 (knee) about +y.
inline Vector3 planar_foot(const LegGeometry& leg, double theta1, double theta2) {
  return {-(leg.thigh_length * std::sin(theta1) + leg.shin_length * std::sin(theta1 + theta2)), 0.0,
          -(leg.thigh_length * std::cos(theta1) + leg.shin_length * std::cos(theta1 + theta2))};
}

}  // namespace detail

/// Foot centre in the base frame (m) for the joint angles `q` (rad: abduction, hip pitch, knee).
inline Vector3 foot_position(const LegGeometry& leg, const Vector3& q) {
  const double abduction = leg.axis_sign[0] * q(0);
  const Vector3 in_hip = Vector3(0.0, leg.side * leg.hip_length, 0.0) +
                         detail::planar_foot(leg, leg.axis_sign[1] * q(1), leg.axis_sign[2] * q(2));
  return leg.hip + rotation_x(abduction) * in_hip;
}

/// The 3 x 3 Jacobian d(foot position in B) / d(joint angles) (m/rad) at `q`.
inline Matrix3 foot_jacobian(const LegGeometry& leg, const Vector3& q) {
  const double abduction = leg.axis_sign[0] * q(0);
  const double theta1 = leg.axis_sign[1] * q(1);
  const double theta12 = theta1 + leg.axis_sign[2] * q(2);
  const Vector3 in_hip = Vector3(0.0, leg.side * leg.hip_length, 0.0) + detail::planar_foot(leg, theta1, theta12 - theta1);
  const Matrix3 rotation = rotation_x(abduction);
  Matrix3 jacobian;
  jacobian.col(0) = leg.axis_sign[0] * (rotation * Vector3(0.0, -in_hip.z(), in_hip.y()));
  jacobian.col(1) = leg.axis_sign[1] * (rotation * Vector3(-(leg.thigh_length * std::cos(theta1) + leg.shin_length * std::cos(theta12)), 0.0,
                                                           leg.thigh_length * std::sin(theta1) + leg.shin_length * std::sin(theta12)));
  jacobian.col(2) = leg.axis_sign[2] * (rotation * Vector3(-leg.shin_length * std::cos(theta12), 0.0, leg.shin_length * std::sin(theta12)));
  return jacobian;
}

/// Joint angles (rad) that put the foot centre at `foot` (base frame, m), with the knee bent the
/// way `leg.knee_bend` says. A target out of reach is pulled onto the edge of the workspace.
inline Vector3 leg_inverse_kinematics(const LegGeometry& leg, const Vector3& foot) {
  const Vector3 p = foot - leg.hip;
  // Abduction: in the y-z plane the foot lies at distance sqrt(l0^2 + w^2) from the joint,
  // hip link sideways and the planar leg reaching w below it.
  const double lateral_squared = std::max(p.y() * p.y() + p.z() * p.z() - leg.hip_length * leg.hip_length, 1e-8);
  const double below = -std::sqrt(lateral_squared);
  const double abduction = std::atan2(p.z(), p.y()) - std::atan2(below, leg.side * leg.hip_length);
  const double abduction_wrapped = std::remainder(abduction, 2.0 * M_PI);
  // Planar two-link leg in the abducted frame: foot at (p.x, below).
  const double reach_squared = p.x() * p.x() + below * below;
  const double cos_knee = std::clamp((reach_squared - leg.thigh_length * leg.thigh_length - leg.shin_length * leg.shin_length) /
                                         (2.0 * leg.thigh_length * leg.shin_length),
                                     -1.0, 1.0);
  const double knee = leg.knee_bend * std::acos(std::min(cos_knee, 1.0 - 1e-9));
  const double thigh = std::atan2(-p.x(), -below) -
                       std::atan2(leg.shin_length * std::sin(knee), leg.thigh_length + leg.shin_length * std::cos(knee));
  return {leg.axis_sign[0] * abduction_wrapped, leg.axis_sign[1] * thigh, leg.axis_sign[2] * knee};
}

}  // namespace partrace::robots::quadruped
