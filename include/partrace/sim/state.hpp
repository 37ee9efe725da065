#pragma once
/// \file
/// The state a stepper advances: configuration and velocity, and the checks that say whether a
/// state describes a configuration of a model at all.

#include <partrace/multibody/configuration.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace {

/// How far from 1 the norm of a free joint's quaternion may be (rounding in a written-out
/// quaternion, not a different rotation); the dynamics use it normalised.
inline constexpr double quaternion_norm_tolerance = 1e-3;

/// The mechanical state of a Model: q (nq) and v (nv), see joint.hpp for their layout.
struct State {
  Eigen::VectorXd q;  ///< configuration
  Eigen::VectorXd v;  ///< velocity

  /// The neutral configuration at rest.
  static State neutral(const Model& model) { return {neutral_configuration(model), Eigen::VectorXd::Zero(model.nv)}; }

  /// Sets the free joint of body `body`: the position of its origin (m, joint frame),
  /// `orientation` (normalised here) and v = [angular velocity, body frame, rad/s; velocity of the
  /// origin, m/s]. Throws std::invalid_argument naming the argument if the body has no free joint,
  /// a value is not finite or the quaternion's norm is not 1 within quaternion_norm_tolerance.
  void set_free_body(const Model& model, int body, const Vector3& position, const Quaternion& orientation,
                     const Vector3& angular_velocity = Vector3::Zero(), const Vector3& linear_velocity = Vector3::Zero()) {
    detail::check_body(model, body, "State::set_free_body");
    const Body& b = model.bodies[body];
    const std::string who = "State::set_free_body(body '" + b.name + "')";
    if (b.joint_type != JointType::free) throw std::invalid_argument(who + ": the body hangs from a " + std::string(to_string(b.joint_type)) + " joint, not a free one");
    if (!position.allFinite()) throw std::invalid_argument(who + ": position is not finite");
    if (!angular_velocity.allFinite()) throw std::invalid_argument(who + ": angular_velocity is not finite");
    if (!linear_velocity.allFinite()) throw std::invalid_argument(who + ": linear_velocity is not finite");
    const double norm = orientation.coeffs().norm();
    if (!(std::abs(norm - 1.0) <= quaternion_norm_tolerance)) {
      std::ostringstream message;
      message << who << ": orientation has norm " << norm << "; need a unit quaternion (norm 1 within " << quaternion_norm_tolerance << ")";
      throw std::invalid_argument(message.str());
    }
    const Quaternion unit = orientation.normalized();
    q.segment<3>(b.q_index) = position;
    q(b.q_index + 3) = unit.w();
    q.segment<3>(b.q_index + 4) = unit.vec();
    v.segment<3>(b.v_index) = angular_velocity;
    v.segment<3>(b.v_index + 3) = linear_velocity;
  }
};

/// True when `x` is a state of `model`: sizes, finite entries, and every free joint's quaternion
/// of norm 1 within quaternion_norm_tolerance. Never allocates (the stepper checks every step).
inline bool is_valid_state(const Model& model, const State& x) {
  if (x.q.size() != model.nq || x.v.size() != model.nv || !x.q.allFinite() || !x.v.allFinite()) return false;
  for (const Body& body : model.bodies) {
    if (body.joint_type == JointType::free && !(std::abs(x.q.segment<4>(body.q_index + 3).norm() - 1.0) <= quaternion_norm_tolerance)) {
      return false;
    }
  }
  return true;
}

/// Why `x` is not a state of `model` (see is_valid_state), or an empty string if it is one.
inline std::string state_problem(const Model& model, const State& x) {
  std::ostringstream message;
  if (x.q.size() != model.nq || x.v.size() != model.nv) {
    message << "q has size " << x.q.size() << " and v " << x.v.size() << ", the model expects " << model.nq << " and " << model.nv;
    return message.str();
  }
  for (Eigen::Index i = 0; i < x.q.size(); ++i) {
    if (!std::isfinite(x.q(i))) {
      message << "q(" << i << ") = " << x.q(i) << " is not finite";
      return message.str();
    }
  }
  for (Eigen::Index i = 0; i < x.v.size(); ++i) {
    if (!std::isfinite(x.v(i))) {
      message << "v(" << i << ") = " << x.v(i) << " is not finite";
      return message.str();
    }
  }
  for (const Body& body : model.bodies) {
    if (body.joint_type != JointType::free) continue;
    const double norm = x.q.segment<4>(body.q_index + 3).norm();
    if (!(std::abs(norm - 1.0) <= quaternion_norm_tolerance)) {
      message << "the quaternion of free joint '" << body.joint_name << "' (q(" << body.q_index + 3 << ".." << body.q_index + 6
              << ")) has norm " << norm << "; need a unit quaternion (norm 1 within " << quaternion_norm_tolerance << ")";
      return message.str();
    }
  }
  return {};
}

/// Throws std::invalid_argument, prefixed with `who`, if `x` is not a state of `model` (see
/// state_problem).
inline void validate_state(const Model& model, const State& x, std::string_view who) {
  if (is_valid_state(model, x)) return;
  if (std::string problem = state_problem(model, x); !problem.empty()) throw std::invalid_argument(std::string(who) + ": " + problem);
}

/// A system with no actuation: every generalised force is zero. The simplest `Actuation`.
struct Unactuated {
  /// Writes zero generalised forces.
  void operator()(const State&, double, Eigen::Ref<Eigen::VectorXd> tau) const { tau.setZero(); }
};

}  // namespace partrace
