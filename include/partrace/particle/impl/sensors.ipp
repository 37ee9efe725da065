#pragma once
/// \file
/// Definitions of partrace/particle/sensors.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/sensors.hpp>

namespace partrace {

PARTRACE_DECL void SensorNoise::validate() const {
  const std::pair<std::string_view, double> fields[] = {
      {"joint_position", joint_position},     {"joint_velocity", joint_velocity},           {"orientation", orientation},
      {"angular_velocity", angular_velocity}, {"linear_acceleration", linear_acceleration}, {"base_position", base_position},
      {"contact_force", contact_force}};
  for (const auto& [name, sigma] : fields) {
    if (!(std::isfinite(sigma) && sigma >= 0.0)) {
      std::ostringstream message;
      message << "SensorNoise: " << name << " must be a finite sigma >= 0, got " << sigma;
      throw std::invalid_argument(message.str());
    }
  }
}

PARTRACE_DECL SensorSuite::SensorSuite(const World& world, SensorNoise noise) : noise_(noise), previous_velocity_(Vector3::Zero()) {
  noise_.validate();
  const Model& model = world.model();
  for (int b = 0; b < model.body_count(); ++b) {
    const Body& body = model.bodies[b];
    if (body.joint_type == JointType::revolute || body.joint_type == JointType::prismatic) joint_dofs_.push_back(body.v_index);
    if (body.joint_type == JointType::free && base_ < 0) base_ = b;
  }
  readings_.joint_position.resize(static_cast<Eigen::Index>(joint_dofs_.size()));
  readings_.joint_velocity.resize(static_cast<Eigen::Index>(joint_dofs_.size()));
  readings_.contact_force.assign(world.collision().geom_count(), 0.0);
}

}  // namespace partrace
