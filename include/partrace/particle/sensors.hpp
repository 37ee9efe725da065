#pragma once
/// \file
/// Sensors: what a controller reads of the true state, with noise re-drawn on every read.

#include <partrace/compilation.hpp>
#include <partrace/sampling/random_stream.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <span>
#include <string_view>
#include <vector>

namespace partrace {

/// Standard deviations of the zero-mean Gaussian noise added to each sensor on every read.
struct SensorNoise {
  double joint_position = 0.0;       ///< encoders, rad (or m for sliders)
  double joint_velocity = 0.0;       ///< encoder rates, rad/s (or m/s)
  double orientation = 0.0;          ///< IMU attitude, rad (a small random rotation per read)
  double angular_velocity = 0.0;     ///< gyro, rad/s
  double linear_acceleration = 0.0;  ///< accelerometer, m/s^2
  double base_position = 0.0;        ///< base position estimate, m
  double contact_force = 0.0;        ///< contact force sensing, N

  /// Throws std::invalid_argument naming the first negative or non-finite sigma.
  void validate() const;
};

/// One read of every sensor. Joint channels cover the dofs of revolute and prismatic joints in
/// model order; the IMU and base position belong to the first free body (the base), if any.
struct SensorReadings {
  double time = 0.0;                               ///< s, when read
  Eigen::VectorXd joint_position;                  ///< rad or m, one per actuated-type dof
  Eigen::VectorXd joint_velocity;                  ///< rad/s or m/s
  /// Per joint channel i, the generalised-velocity index (dof) it reads, which is also where the
  /// command (one entry per dof) acts on that joint: `command(joint_dof[i])` drives channel i.
  std::span<const int> joint_dof;
  Quaternion orientation = Quaternion::Identity(); ///< base attitude in the world
  Vector3 angular_velocity = Vector3::Zero();      ///< base angular velocity, base frame, rad/s
  Vector3 linear_acceleration = Vector3::Zero();   ///< specific force (a - g) in the base frame, m/s^2
  Vector3 base_position = Vector3::Zero();         ///< base origin in the world, m
  std::vector<double> contact_force;               ///< per geom of the model's bodies: normal force, N
};

/// Reads noisy sensors from the true state. Sized for one World when made.
class SensorSuite {
 public:
  explicit SensorSuite(const World& world, SensorNoise noise);

  /// The dofs the joint channels read, in order.
  const std::vector<int>& joint_dofs() const { return joint_dofs_; }

  /// Reads every sensor at time `time` from the true state `x`; `contact_impulses` gives each geom's
  /// normal impulse (N s) over the last step of `step` seconds. Draws noise from `noise_stream`,
  /// nothing for a sensor whose sigma is zero. Never allocates.
  template <typename ContactImpulse>
  const SensorReadings& read(const World& world, const State& x, double time, double step, ContactImpulse&& contact_impulse,
                             sampling::RandomStream& noise_stream) {
    const Model& model = world.model();
    // A zero sigma draws nothing, so a noise-free sensor leaves the stream to the others.
    auto noise = [&](double sigma) { return sigma > 0.0 ? sigma * noise_stream.normal() : 0.0; };
    auto noise3 = [&](double sigma) {
      if (!(sigma > 0.0)) return Vector3::Zero().eval();
      const double x_draw = noise_stream.normal();  // drawn in sequence: argument order is unspecified
      const double y_draw = noise_stream.normal();
      const double z_draw = noise_stream.normal();
      return Vector3(sigma * x_draw, sigma * y_draw, sigma * z_draw);
    };
    readings_.time = time;
    readings_.joint_dof = joint_dofs_;
    for (std::size_t i = 0; i < joint_dofs_.size(); ++i) {
      const int dof = joint_dofs_[i];
      readings_.joint_position(static_cast<Eigen::Index>(i)) = x.q(model.bodies[model.dof_body[dof]].q_index) + noise(noise_.joint_position);
      readings_.joint_velocity(static_cast<Eigen::Index>(i)) = x.v(dof) + noise(noise_.joint_velocity);
    }
    if (base_ >= 0) {
      const Body& base = model.bodies[base_];
      const Quaternion attitude = Quaternion(x.q(base.q_index + 3), x.q(base.q_index + 4), x.q(base.q_index + 5), x.q(base.q_index + 6)).normalized();
      // Normalised once more without noise too, so a noise-free reading keeps its former bits.
      readings_.orientation = noise_.orientation > 0.0 ? (attitude * quaternion_exp(noise3(noise_.orientation))).normalized() : attitude.normalized();
      const Vector3 omega = x.v.segment<3>(base.v_index);
      readings_.angular_velocity = omega + noise3(noise_.angular_velocity);
      const Vector3 velocity = x.v.segment<3>(base.v_index + 3);
      const Vector3 acceleration = has_previous_ && step > 0.0 ? Vector3((velocity - previous_velocity_) / (time - previous_time_)) : Vector3::Zero();
      previous_velocity_ = velocity;
      previous_time_ = time;
      has_previous_ = true;
      readings_.linear_acceleration = attitude.inverse() * (acceleration - model.gravity) + noise3(noise_.linear_acceleration);
      readings_.base_position = x.q.segment<3>(base.q_index) + noise3(noise_.base_position);
    }
    for (std::size_t g = 0; g < readings_.contact_force.size(); ++g) {
      const double force = step > 0.0 ? contact_impulse(static_cast<int>(g)) / step : 0.0;
      readings_.contact_force[g] = force + noise(noise_.contact_force);
    }
    return readings_;
  }

 private:
  SensorNoise noise_;
  std::vector<int> joint_dofs_;
  int base_ = -1;
  SensorReadings readings_;
  Vector3 previous_velocity_;
  double previous_time_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/sensors.ipp>
#endif
