#pragma once
/// \file
/// Placing a free-floating body in a State and reading it back, so that an author never indexes q
/// and v by hand: a free joint's q is [position; quaternion w x y z] and its v is [angular
/// velocity in the body frame; linear velocity of the origin in the parent frame], as in MuJoCo.

#include <partrace/compilation.hpp>
#include <partrace/math/roll_pitch_yaw.hpp>
#include <partrace/math/transform.hpp>
#include <partrace/multibody/model.hpp>
#include <partrace/sim/state.hpp>

#include <stdexcept>
#include <string>

namespace partrace {

namespace detail {

/// The free joint of `body` in `model`; throws std::invalid_argument naming the body when it is
/// out of range, not on a free joint, or not a child of the world.
inline const Body& free_root_body(const Model& model, int body, const char* caller) {
  if (body < 0 || body >= model.body_count()) {
    throw std::invalid_argument(std::string(caller) + ": body index " + std::to_string(body) + " is not in the model");
  }
  const Body& b = model.bodies[body];
  if (b.joint_type != JointType::free || b.parent != world_index) {
    throw std::invalid_argument(std::string(caller) + ": body \"" + b.name + "\" is not a free body attached to the world");
  }
  return b;
}

}  // namespace detail

/// The pose X_WB of the free body `body` in the world.
PARTRACE_DECL Transform free_body_pose(const Model& model, const State& state, int body);

/// Sets the pose of the free body `body` (a child of the world on a free joint) to `X_WB`: its
/// frame's rotation and origin (m) in the world. Throws std::invalid_argument for another body.
PARTRACE_DECL void set_free_body_pose(const Model& model, State& state, int body, const Transform& X_WB);

/// Sets the velocity of the free body `body`: `angular_velocity` (rad/s) and the velocity of its
/// origin `linear_velocity` (m/s), both in world coordinates. Set its pose first: the angular
/// velocity is stored in the body frame.
PARTRACE_DECL void set_free_body_velocity(const Model& model, State& state, int body, const Vector3& angular_velocity,
                                   const Vector3& linear_velocity);

/// The velocity of the origin of the free body `body` in the world (m/s).
PARTRACE_DECL Vector3 free_body_linear_velocity(const Model& model, const State& state, int body);

/// The angular velocity of the free body `body` in world coordinates (rad/s).
PARTRACE_DECL Vector3 free_body_angular_velocity(const Model& model, const State& state, int body);

/// Roll, pitch and yaw (rad) of the free body `body` (see roll_pitch_yaw).
inline Vector3 free_body_roll_pitch_yaw(const Model& model, const State& state, int body) {
  return roll_pitch_yaw(free_body_pose(model, state, body).rotation);
}

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sim/impl/free_body.ipp>
#endif
