#pragma once
/// \file
/// The state a stepper advances: configuration and velocity, and the checks that say whether a
/// state describes a configuration of a model at all.

#include <partrace/compilation.hpp>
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
                     const Vector3& angular_velocity = Vector3::Zero(), const Vector3& linear_velocity = Vector3::Zero());
};

/// True when `x` is a state of `model`: sizes, finite entries, and every free joint's quaternion
/// of norm 1 within quaternion_norm_tolerance. Never allocates (the stepper checks every step).
PARTRACE_DECL bool is_valid_state(const Model& model, const State& x);

/// True when every free joint's quaternion in `q` (of size model.nq) has norm 1 within
/// quaternion_norm_tolerance: is_valid_state's last check, for a caller that has checked the rest.
PARTRACE_DECL bool has_unit_quaternions(const Model& model, const Eigen::VectorXd& q);

/// Why `x` is not a state of `model` (see is_valid_state), or an empty string if it is one.
PARTRACE_DECL std::string state_problem(const Model& model, const State& x);

/// Throws std::invalid_argument, prefixed with `who`, if `x` is not a state of `model` (see
/// state_problem).
PARTRACE_DECL void validate_state(const Model& model, const State& x, std::string_view who);

/// What a system driving a TimeStepper provides: generalised forces (N or N m per dof) at a
/// state and time. It may also have `on_contact_event(const contact::ContactEvent&)`, which then
/// receives every event.
template <typename System>
concept Actuation = requires(System& system, const State& x, double t, Eigen::Ref<Eigen::VectorXd> tau) {
  { system(x, t, tau) };
};

/// A system with no actuation: every generalised force is zero. The simplest `Actuation`.
struct Unactuated {
  /// Writes zero generalised forces.
  void operator()(const State&, double, Eigen::Ref<Eigen::VectorXd> tau) const { tau.setZero(); }
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sim/impl/state.ipp>
#endif
