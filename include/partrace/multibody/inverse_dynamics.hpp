#pragma once
/// \file
/// Recursive Newton-Euler inverse dynamics, bias forces and joint passive forces.

#include <partrace/math/spatial.hpp>
#include <partrace/multibody/data.hpp>

namespace partrace {

namespace detail {

// RNEA over the poses in `data` with joint accelerations `qdd` (or zero when null) and the body
// twists `velocity` with their velocity products (data.velocity and data.velocity_product for the
// state's own velocity); when they are null the velocity terms are dropped (gravity only).
// Writes data.acceleration, data.body_force and data.tau.
template <typename AccelerationPointer>
void newton_euler(const Model& model, Data& data, AccelerationPointer qdd, const std::vector<Vector6>* velocity,
                  const std::vector<Vector6>* velocity_product) {
  const bool with_velocity = velocity != nullptr;
  const Vector6 world_acceleration = spatial(Vector3::Zero(), -model.gravity);
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& body = model.bodies[i];
    const Vector6& parent_acceleration = body.parent == world_index ? world_acceleration : data.acceleration[body.parent];
    Vector6 a = data.X_parent[i].inverse_act_motion(parent_acceleration);
    if (with_velocity) a += (*velocity_product)[i];
    if (qdd != nullptr) {
      for (int k = 0; k < body.nv; ++k) {
        a += detail::motion_subspace_column(body.joint_type, body.joint_axis, data.joint_rotation[i], k) * qdd[body.v_index + k];
      }
    }
    data.acceleration[i] = a;
    data.body_force[i] = body.inertia * a;
    if (with_velocity) data.body_force[i] += cross_force((*velocity)[i], body.inertia * (*velocity)[i]);
  }
  for (int i = model.body_count() - 1; i >= 0; --i) {
    const Body& body = model.bodies[i];
    for (int k = 0; k < body.nv; ++k) {
      const int dof = body.v_index + k;
      data.tau(dof) = detail::project_force(body.joint_type, body.joint_axis, data.joint_rotation[i], k, data.body_force[i]);
      if (qdd != nullptr) data.tau(dof) += model.armature(dof) * qdd[dof];
    }
    if (body.parent != world_index) data.body_force[body.parent] += data.X_parent[i].act_force(data.body_force[i]);
  }
}

}  // namespace detail

/// Inverse dynamics: the generalised force tau = M(q) qdd + C(q, v) v + g(q) (armature included,
/// damping not) that produces joint accelerations `qdd`. Fills and returns `data.tau`; needs
/// forward_kinematics.
template <typename AccelerationVector>
const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& data, const Eigen::MatrixBase<AccelerationVector>& qdd) {
  detail::check_size(qdd, model.nv, "qdd", "inverse_dynamics");
  const Eigen::Ref<const Eigen::VectorXd> acceleration(qdd);
  detail::newton_euler(model, data, acceleration.data(), &data.velocity, &data.velocity_product);
  return data.tau;
}

/// Bias forces C(q, v) v + g(q) (N m or N per dof): inverse dynamics at zero acceleration. Fills
/// and returns `data.bias_forces`; needs forward_kinematics.
inline const Eigen::VectorXd& bias_forces(const Model& model, Data& data) {
  detail::newton_euler(model, data, static_cast<const double*>(nullptr), &data.velocity, &data.velocity_product);
  data.bias_forces = data.tau;
  return data.bias_forces;
}

/// Gravity forces g(q) alone (N m or N per dof), for gravity compensation: what inverse dynamics
/// gives at zero velocity and acceleration, found from the subtrees' masses and first moments
/// instead of a Newton-Euler pass. The weight of the subtree a joint carries, m g at its centre of
/// mass c, is the world-frame wrench (moment about the world origin first) [m c x g; m g]; the
/// wrenches sum up the tree, and each dof's entry is minus its projection on the joint: for a
/// revolute (prismatic) joint, on its axis turned into the world, of the moment about the joint's
/// origin (of the force); for a free or ball joint, in its body frame. Fills and returns
/// `data.tau`; `data.body_force` is left holding each subtree's weight (world frame). Needs poses
/// (update_poses or forward_kinematics).
inline const Eigen::VectorXd& gravity_forces(const Model& model, Data& data) {
  for (int i = 0; i < model.body_count(); ++i) {
    const SpatialInertia& inertia = model.bodies[i].inertia;
    const Transform& X_WB = data.X_world[i];
    const Vector3 first_moment = X_WB.rotation * inertia.first_moment() + inertia.mass() * X_WB.translation;
    data.body_force[i] = spatial(first_moment.cross(model.gravity), inertia.mass() * model.gravity);
  }
  for (int i = model.body_count() - 1; i >= 0; --i) {
    const Body& body = model.bodies[i];
    const Transform& X_WB = data.X_world[i];
    const Vector6& weight = data.body_force[i];
    switch (body.joint_type) {
      case JointType::fixed: break;
      case JointType::revolute: {
        const Vector3 moment_about_joint = weight.head<3>() - X_WB.translation.cross(weight.tail<3>());
        data.tau(body.v_index) = -(X_WB.rotation * body.joint_axis).dot(moment_about_joint);
        break;
      }
      case JointType::prismatic: data.tau(body.v_index) = -(X_WB.rotation * body.joint_axis).dot(weight.tail<3>()); break;
      case JointType::free:
      case JointType::ball: {
        const Vector6 weight_in_body = X_WB.inverse_act_force(weight);
        for (int k = 0; k < body.nv; ++k) {
          data.tau(body.v_index + k) = -detail::project_force(body.joint_type, body.joint_axis, data.joint_rotation[i], k, weight_in_body);
        }
        break;
      }
    }
    if (body.parent != world_index) data.body_force[body.parent] += weight;
  }
  return data.tau;
}

/// Joint damping and spring forces -d qdot - k (q - q_ref) (N m or N per dof). Fills and returns
/// `data.passive_forces`; needs forward_kinematics.
inline const Eigen::VectorXd& passive_forces(const Model& model, Data& data) {
  data.passive_forces = -model.damping.cwiseProduct(data.v);
  for (int dof = 0; dof < model.nv; ++dof) {
    if (model.stiffness(dof) != 0.0) {
      data.passive_forces(dof) -= model.stiffness(dof) * (data.q(model.dof_q_index[dof]) - model.spring_reference(dof));
    }
  }
  return data.passive_forces;
}

}  // namespace partrace
