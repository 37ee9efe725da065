#pragma once
/// \file
/// Definitions of partrace/multibody/kinematics.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/multibody/kinematics.hpp>

namespace partrace {

PARTRACE_DECL Vector3 point_position(const Model& model, const Data& data, int body, const Vector3& point_in_body) {
  detail::check_body(model, body, "point_position");
  return data.X_world[body].apply(point_in_body);
}

PARTRACE_DECL Vector3 point_velocity(const Model& model, const Data& data, int body, const Vector3& point_in_body) {
  detail::check_body(model, body, "point_velocity");
  const Vector6& twist = data.velocity[body];
  const Vector3 velocity_in_body = twist.tail<3>() + twist.head<3>().cross(point_in_body);
  return data.X_world[body].rotation * velocity_in_body;
}

PARTRACE_DECL Vector3 angular_velocity_world(const Model& model, const Data& data, int body) {
  detail::check_body(model, body, "angular_velocity_world");
  return data.X_world[body].rotation * data.velocity[body].head<3>();
}

}  // namespace partrace
