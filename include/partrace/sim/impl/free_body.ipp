#pragma once
/// \file
/// Definitions of partrace/sim/free_body.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sim/free_body.hpp>

namespace partrace {

PARTRACE_DECL Transform free_body_pose(const Model& model, const State& state, int body) {
  const Body& b = detail::free_root_body(model, body, "free_body_pose");
  const Quaternion orientation(state.q(b.q_index + 3), state.q(b.q_index + 4), state.q(b.q_index + 5), state.q(b.q_index + 6));
  return b.joint_placement * Transform{orientation.normalized().toRotationMatrix(), state.q.segment<3>(b.q_index)};
}

PARTRACE_DECL void set_free_body_pose(const Model& model, State& state, int body, const Transform& X_WB) {
  const Body& b = detail::free_root_body(model, body, "set_free_body_pose");
  const Transform X_JB = b.joint_placement.inverse() * X_WB;
  const Quaternion orientation = Quaternion(X_JB.rotation).normalized();
  state.q.segment<3>(b.q_index) = X_JB.translation;
  state.q(b.q_index + 3) = orientation.w();
  state.q.segment<3>(b.q_index + 4) = orientation.vec();
}

PARTRACE_DECL void set_free_body_velocity(const Model& model, State& state, int body, const Vector3& angular_velocity,
                                          const Vector3& linear_velocity) {
  const Body& b = detail::free_root_body(model, body, "set_free_body_velocity");
  const Transform X_WB = free_body_pose(model, state, body);
  state.v.segment<3>(b.v_index) = X_WB.rotation.transpose() * angular_velocity;
  state.v.segment<3>(b.v_index + 3) = b.joint_placement.rotation.transpose() * linear_velocity;
}

PARTRACE_DECL Vector3 free_body_linear_velocity(const Model& model, const State& state, int body) {
  const Body& b = detail::free_root_body(model, body, "free_body_linear_velocity");
  return b.joint_placement.rotation * state.v.segment<3>(b.v_index + 3);
}

PARTRACE_DECL Vector3 free_body_angular_velocity(const Model& model, const State& state, int body) {
  const Body& b = detail::free_root_body(model, body, "free_body_angular_velocity");
  return free_body_pose(model, state, body).rotation * state.v.segment<3>(b.v_index);
}

}  // namespace partrace
