#pragma once
/// \file
/// Forward kinematics: body poses and twists from (q, v).

#include <partrace/compilation.hpp>
#include <partrace/math/spatial.hpp>
#include <partrace/multibody/data.hpp>

#include <cmath>

namespace partrace {

namespace detail {

// The index (0, 1 or 2) of the coordinate axis that the unit vector `axis` lies along (+ or -),
// or -1 when it lies along none.
inline int coordinate_axis_index(const Vector3& axis) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis(k)) == 1.0 && axis((k + 1) % 3) == 0.0 && axis((k + 2) % 3) == 0.0) return k;
  }
  return -1;
}

// X_PB = joint_placement * X_JB of `body` at its joint coordinates `q`, written to `X_PB`; a free
// joint's R_JB also goes to `joint_rotation` (which is left alone otherwise). A fixed joint's pose
// is its placement. A revolute joint about a coordinate axis k (the most common joint) composes
// only the rotation's non-zero entries: with (i, j, k) cyclic, R_JB's columns i and j are
// c e_i + s e_j and -s e_i + c e_j (s = sin(angle) times the axis' sign) and its (k, k) entry is
// (1 - c) + c, as Eigen's angle-axis formula has them, and each product column sums the same two
// terms as the general 3 x 3 product, so the pose has the general path's bits (but for the sign
// of a zero).
inline void pose_in_parent(const Body& body, const double* q, Transform& X_PB, Matrix3& joint_rotation) {
  if (body.joint_type == JointType::fixed) {
    X_PB = body.joint_placement;  // times the identity
    return;
  }
  const int k = body.joint_type == JointType::revolute ? coordinate_axis_index(body.joint_axis) : -1;
  if (k < 0) {
    const Transform X_JB = joint_motion(body.joint_type, body.joint_axis, q);
    X_PB = body.joint_placement * X_JB;
    if (body.joint_type == JointType::free) joint_rotation = X_JB.rotation;
    return;
  }
  const int i = (k + 1) % 3;
  const int j = (k + 2) % 3;
  const double s = std::sin(q[0]) * body.joint_axis(k);
  const double c = std::cos(q[0]);
  const Matrix3& P = body.joint_placement.rotation;
  X_PB.rotation.col(i) = P.col(i) * c + P.col(j) * s;
  X_PB.rotation.col(j) = P.col(i) * -s + P.col(j) * c;
  X_PB.rotation.col(k) = P.col(k) * ((1.0 - c) + c);
  X_PB.translation = body.joint_placement.translation;
}

// X_parent, X_world and joint_rotation of every body from the configuration in `data.q`, root first.
inline void compose_poses(const Model& model, Data& data) {
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& body = model.bodies[i];
    pose_in_parent(body, data.q.data() + body.q_index, data.X_parent[i], data.joint_rotation[i]);
    data.X_world[i] = body.parent == world_index ? data.X_parent[i] : data.X_world[body.parent] * data.X_parent[i];
  }
}

// Body twists (body frame) for joint velocity `v` at the poses already in `data` (X_parent,
// joint_rotation): writes `velocity` (one per body).
template <typename VelocityVector>
void body_twists(const Model& model, const Data& data, const Eigen::MatrixBase<VelocityVector>& v, std::vector<Vector6>& velocity) {
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& body = model.bodies[i];
    const Vector6 joint_velocity = detail::joint_velocity(body.joint_type, body.joint_axis, data.joint_rotation[i], v.derived().data() + body.v_index);
    velocity[i] = body.parent == world_index ? joint_velocity : Vector6(data.X_parent[i].inverse_act_motion(velocity[body.parent]) + joint_velocity);
  }
}

// Body twists and velocity-product accelerations for joint velocity `v` at the poses already in
// `data` (X_parent, joint_rotation): writes `velocity` and `velocity_product` (one per body).
template <typename VelocityVector>
void body_velocities(const Model& model, const Data& data, const Eigen::MatrixBase<VelocityVector>& v, std::vector<Vector6>& velocity,
                     std::vector<Vector6>& velocity_product) {
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& body = model.bodies[i];
    const Vector6 joint_velocity = detail::joint_velocity(body.joint_type, body.joint_axis, data.joint_rotation[i], v.derived().data() + body.v_index);
    const Vector6 parent_velocity = body.parent == world_index ? Vector6::Zero() : data.X_parent[i].inverse_act_motion(velocity[body.parent]);
    velocity[i] = parent_velocity + joint_velocity;
    velocity_product[i] = cross_motion(velocity[i], joint_velocity);
    if (body.joint_type == JointType::free) {
      // S depends on q for a free joint: the rate of S qdot at constant qdot, [0; -omega x v_B].
      velocity_product[i].tail<3>() -= joint_velocity.head<3>().cross(joint_velocity.tail<3>());
    }
  }
}

}  // namespace detail

/// Fills `X_parent`, `X_world`, `joint_rotation`, `velocity` and `velocity_product` of `data` and copies q and v into
/// it. Every other algorithm reads these fields, so call this first in a step.
template <typename ConfigVector, typename VelocityVector>
void forward_kinematics(const Model& model, Data& data, const Eigen::MatrixBase<ConfigVector>& q,
                        const Eigen::MatrixBase<VelocityVector>& v) {
  detail::check_size(q, model.nq, "q", "forward_kinematics");
  detail::check_size(v, model.nv, "v", "forward_kinematics");
  data.q = q;
  data.v = v;
  detail::compose_poses(model, data);
  detail::body_velocities(model, data, data.v, data.velocity, data.velocity_product);
}

/// Fills only the poses (`X_parent`, `X_world`, `joint_rotation`) and copies q; velocities are left as they were.
template <typename ConfigVector>
void update_poses(const Model& model, Data& data, const Eigen::MatrixBase<ConfigVector>& q) {
  detail::check_size(q, model.nq, "q", "update_poses");
  data.q = q;
  detail::compose_poses(model, data);
}

/// World position (m) of a point fixed in body `body` at `point_in_body` (body frame); needs poses.
PARTRACE_DECL Vector3 point_position(const Model& model, const Data& data, int body, const Vector3& point_in_body);

/// World-frame velocity (m/s) of a point fixed in body `body`; needs forward_kinematics.
PARTRACE_DECL Vector3 point_velocity(const Model& model, const Data& data, int body, const Vector3& point_in_body);

/// World-frame angular velocity (rad/s) of body `body`; needs forward_kinematics.
PARTRACE_DECL Vector3 angular_velocity_world(const Model& model, const Data& data, int body);

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/multibody/impl/kinematics.ipp>
#endif
