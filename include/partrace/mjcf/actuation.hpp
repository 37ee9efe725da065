#pragma once
/// \file
/// The generalised forces of an MJCF model's actuators (motor, position, velocity on joints), as
/// MuJoCo computes them: ctrl clamped to ctrlrange when ctrllimited, actuator force
/// gain * ctrl + bias (motor: ctrl; position: kp (ctrl - gear q); velocity: kv (ctrl - gear qdot)),
/// clamped to forcerange when forcelimited, applied to the joint times the gear.

#include <partrace/mjcf/model_description.hpp>

#include <algorithm>
#include <stdexcept>

namespace partrace::mjcf {

/// Writes the actuators' generalised forces (N m or N per dof, partrace's v layout) at
/// configuration `q` and velocity `v` (partrace's layout) for controls `ctrl` (nu) into `tau`
/// (nv), which it overwrites. Allocates nothing.
template <typename Q, typename V, typename C>
void actuator_forces(const ModelDescription& description, const Eigen::MatrixBase<Q>& q, const Eigen::MatrixBase<V>& v,
                     const Eigen::MatrixBase<C>& ctrl, Eigen::Ref<Eigen::VectorXd> tau) {
  if (ctrl.size() != description.nu() || tau.size() != v.size()) {
    throw std::invalid_argument("mjcf::actuator_forces: ctrl has size " + std::to_string(ctrl.size()) + " (the model has " +
                                std::to_string(description.nu()) + " actuators) and tau " + std::to_string(tau.size()) +
                                " (v has " + std::to_string(v.size()) + ")");
  }
  tau.setZero();
  for (int i = 0; i < description.nu(); ++i) {
    const ActuatorDescription& actuator = description.actuators[i];
    const JointDescription& joint = description.joints[actuator.joint];
    double control = ctrl(i);
    if (actuator.ctrl_limited) control = std::clamp(control, actuator.ctrl_lower, actuator.ctrl_upper);
    double force = control;
    if (actuator.kind == ActuatorKind::position) force = actuator.kp * (control - actuator.gear * q(joint.qpos_index));
    if (actuator.kind == ActuatorKind::velocity) force = actuator.kv * (control - actuator.gear * v(joint.dof_index));
    if (actuator.force_limited) force = std::clamp(force, actuator.force_lower, actuator.force_upper);
    tau(joint.dof_index) += actuator.gear * force;
  }
}

}  // namespace partrace::mjcf
