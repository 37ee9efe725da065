#pragma once
/// \file
/// Joint kinds, their description for the model builder, and their kinematics.
///
/// Every body hangs from its parent by one joint. The joint frame J is fixed in the parent at
/// `placement` (X_PJ); the joint's motion gives the body frame B relative to J (X_JB(q)). The body
/// frame is where the body's inertia and shapes are expressed.

#include <partrace/compilation.hpp>
#include <partrace/math/quaternion.hpp>

#include <limits>
#include <string>
#include <string_view>

namespace partrace {

/// The kinds of joint a body can hang from.
enum class JointType {
  fixed,      ///< welded to the parent: nq = nv = 0
  revolute,   ///< rotation about `axis` (rad): nq = nv = 1
  prismatic,  ///< translation along `axis` (m): nq = nv = 1
  free,       ///< floating base: q = [position of the origin (m); quaternion w x y z], nq = 7;
              ///< v = [angular velocity in the body frame (rad/s); velocity of the origin (m/s)],
              ///< nv = 6. Position and linear velocity are in the joint frame (the world for a
              ///< root body), as in MuJoCo.
  ball,       ///< spherical joint: q = the body's orientation in the joint frame, a quaternion w x y z
              ///< (nq = 4); v = its angular velocity in the body frame (rad/s, nv = 3), as in MuJoCo.
};

/// The name of a joint type, for messages.
constexpr std::string_view to_string(JointType type) {
  switch (type) {
    case JointType::fixed: return "fixed";
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    case JointType::free: return "free";
    case JointType::ball: return "ball";
  }
  return "unknown";
}

/// Number of configuration coordinates of a joint type.
constexpr int configuration_size(JointType type) {
  return type == JointType::free ? 7 : type == JointType::ball ? 4 : (type == JointType::fixed ? 0 : 1);
}

/// Number of velocity coordinates (degrees of freedom) of a joint type.
constexpr int velocity_size(JointType type) {
  return type == JointType::free ? 6 : type == JointType::ball ? 3 : (type == JointType::fixed ? 0 : 1);
}

/// What the model builder is told about a joint. Use the named constructors.
struct JointSpec {
  std::string name;                           ///< unique joint name
  JointType type = JointType::fixed;          ///< kind of joint
  Vector3 axis = Vector3::UnitZ();            ///< rotation / translation axis in J (normalised by the builder)
  Transform placement;                        ///< X_PJ: the joint frame in the parent body frame
  double lower = -std::numeric_limits<double>::infinity();  ///< lower position limit (rad or m)
  double upper = std::numeric_limits<double>::infinity();   ///< upper position limit (rad or m)
  double damping = 0.0;                       ///< viscous damping (N m s/rad or N s/m)
  double armature = 0.0;                      ///< rotor inertia added to the mass matrix (kg m^2 or kg)
  double stiffness = 0.0;                     ///< joint spring stiffness (N m/rad or N/m); revolute and prismatic only
  double spring_reference = 0.0;              ///< joint position at which the spring is relaxed (rad or m)

  /// A welded joint.
  static JointSpec fixed(std::string name, const Transform& placement = {}) {
    return {std::move(name), JointType::fixed, Vector3::UnitZ(), placement};
  }
  /// A hinge about `axis` (in the joint frame).
  static JointSpec revolute(std::string name, const Vector3& axis, const Transform& placement = {}) {
    return {std::move(name), JointType::revolute, axis, placement};
  }
  /// A slider along `axis` (in the joint frame).
  static JointSpec prismatic(std::string name, const Vector3& axis, const Transform& placement = {}) {
    return {std::move(name), JointType::prismatic, axis, placement};
  }
  /// A six-DoF floating joint.
  static JointSpec free(std::string name, const Transform& placement = {}) {
    return {std::move(name), JointType::free, Vector3::UnitZ(), placement};
  }
  /// A three-DoF spherical joint turning about the joint frame's origin.
  static JointSpec ball(std::string name, const Transform& placement = {}) {
    return {std::move(name), JointType::ball, Vector3::UnitZ(), placement};
  }

  /// Returns a copy with position limits (rad or m).
  JointSpec with_limits(double lower_limit, double upper_limit) const;
  /// Returns a copy with a joint spring of `joint_stiffness` (N m/rad or N/m) relaxed at `reference` (rad or m).
  JointSpec with_spring(double joint_stiffness, double reference = 0.0) const;
  /// Returns a copy with viscous damping and armature.
  JointSpec with_damping(double joint_damping, double joint_armature = 0.0) const;
};

namespace detail {

/// X_JB: the body frame in the joint frame for joint coordinates `q` (nq entries).
PARTRACE_DECL Transform joint_motion(JointType type, const Vector3& axis, const double* q);

/// Column `k` of the joint's motion subspace S, in the body frame. `joint_rotation` is R_JB, used
/// by free joints, whose linear velocity is given in the joint frame. Inline, as project_force:
/// both run once per dof in every pass over the tree.
inline Vector6 motion_subspace_column(JointType type, const Vector3& axis, const Matrix3& joint_rotation, int k) {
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

/// S qdot: the joint's twist (body frame) for its dofs' velocities `qdot` (nv entries).
inline Vector6 joint_velocity(JointType type, const Vector3& axis, const Matrix3& joint_rotation, const double* qdot) {
  Vector6 s = Vector6::Zero();
  switch (type) {
    case JointType::revolute:
      s.head<3>() = axis * qdot[0];
      break;
    case JointType::prismatic:
      s.tail<3>() = axis * qdot[0];
      break;
    case JointType::free:
      s.head<3>() = Vector3(qdot[0], qdot[1], qdot[2]);
      s.tail<3>() = joint_rotation.transpose() * Vector3(qdot[3], qdot[4], qdot[5]);
      break;
    case JointType::ball:
      s.head<3>() = Vector3(qdot[0], qdot[1], qdot[2]);
      break;
    case JointType::fixed:
      break;
  }
  return s;
}

/// S^T f for column k: the generalised force that spatial force `f` (body frame) exerts on dof k.
inline double project_force(JointType type, const Vector3& axis, const Matrix3& joint_rotation, int k, const Vector6& f) {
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

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/multibody/impl/joint.ipp>
#endif
