#pragma once
/// \file
/// Definitions of partrace/multibody/joint.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/multibody/joint.hpp>

namespace partrace {

PARTRACE_DECL JointSpec JointSpec::with_limits(double lower_limit, double upper_limit) const {
  JointSpec copy = *this;
  copy.lower = lower_limit;
  copy.upper = upper_limit;
  return copy;
}

PARTRACE_DECL JointSpec JointSpec::with_spring(double joint_stiffness, double reference) const {
  JointSpec copy = *this;
  copy.stiffness = joint_stiffness;
  copy.spring_reference = reference;
  return copy;
}

PARTRACE_DECL JointSpec JointSpec::with_damping(double joint_damping, double joint_armature) const {
  JointSpec copy = *this;
  copy.damping = joint_damping;
  copy.armature = joint_armature;
  return copy;
}

}  // namespace partrace

namespace partrace {
namespace detail {

PARTRACE_DECL Transform joint_motion(JointType type, const Vector3& axis, const double* q) {
  switch (type) {
    case JointType::fixed:
      return {};
    case JointType::revolute:
      return Transform::from_rotation(rotation_about(axis, q[0]));
    case JointType::prismatic:
      return Transform::from_translation(axis * q[0]);
    case JointType::free: {
      const Quaternion orientation(q[3], q[4], q[5], q[6]);
      return {orientation.normalized().toRotationMatrix(), Vector3(q[0], q[1], q[2])};
    }
    case JointType::ball:
      return Transform::from_rotation(Quaternion(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix());
  }
  return {};
}

PARTRACE_DECL Vector6 motion_subspace_column(JointType type, const Vector3& axis, const Matrix3& joint_rotation, int k) {
  Vector6 s = Vector6::Zero();
  switch (type) {
    case JointType::revolute:
      s.head<3>() = axis;
      break;
    case JointType::prismatic:
      s.tail<3>() = axis;
      break;
    case JointType::free:
      if (k < 3) {
        s(k) = 1.0;
      } else {
        s.tail<3>() = joint_rotation.row(k - 3).transpose();
      }
      break;
    case JointType::ball:
      s(k) = 1.0;
      break;
    case JointType::fixed:
      break;
  }
  return s;
}

PARTRACE_DECL double project_force(JointType type, const Vector3& axis, const Matrix3& joint_rotation, int k, const Vector6& f) {
  switch (type) {
    case JointType::revolute:
      return axis.dot(f.head<3>());
    case JointType::prismatic:
      return axis.dot(f.tail<3>());
    case JointType::free:
      return k < 3 ? f(k) : joint_rotation.row(k - 3).dot(f.tail<3>());
    case JointType::ball:
      return f(k);
    case JointType::fixed:
      return 0.0;
  }
  return 0.0;
}

}  // namespace detail
}  // namespace partrace
