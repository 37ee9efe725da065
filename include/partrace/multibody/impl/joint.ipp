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

}  // namespace detail
}  // namespace partrace
