#pragma once
/// \file
/// `Links`: the Links quadruped as a particle model. 18 DoF: a free base (a box) and four legs of
/// three revolute joints (abduction, hip pitch, knee) with cylinder links and sphere feet; the
/// ground, and optionally a curb. Actuators saturate in torque and speed.
///
/// Bodies: "base", then per leg "<leg>_hip", "<leg>_thigh", "<leg>_shin" (the foot is part of the
/// shin); joints "<leg>_abduction", "<leg>_hip_pitch", "<leg>_knee". Geoms: feet "LF", "RF",
/// "LH", "RH", shins "<leg>_shin", the base "base", the ground "ground" and the curb "obstacle",
/// so that contact sequences read like the paper's ("RF/obstacle"). To keep contacts few, the
/// feet touch the ground and the curb, the shins only the curb, the base both; nothing else.

#include <partrace/math/roll_pitch_yaw.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/particle/concepts.hpp>
#include <partrace/robots/quadruped/links_params.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace partrace::robots::quadruped {

/// Body index of the base; leg `leg`'s hip, thigh and shin are bodies 1 + 3 leg, 2 + 3 leg, 3 + 3 leg.
inline constexpr int base_body = 0;
/// Velocity index of the first actuated joint: the free base takes dofs 0 .. 5.
inline constexpr int first_joint_dof = 6;

namespace detail {

// Collision groups.
inline constexpr std::uint32_t ground_group = 1u << 0;
inline constexpr std::uint32_t obstacle_group = 1u << 1;
inline constexpr std::uint32_t foot_group = 1u << 2;
inline constexpr std::uint32_t shin_group = 1u << 3;
inline constexpr std::uint32_t base_group = 1u << 4;

// The placement of a joint at `origin` in its parent whose zero sits `offset` rad along `axis`.
inline Transform joint_placement(const Vector3& origin, const Vector3& axis, double offset) {
  return {rotation_about(axis.normalized(), offset), origin};
}

inline Quaternion base_attitude(const State& state) {
  return Quaternion(state.q(3), state.q(4), state.q(5), state.q(6)).normalized();
}

}  // namespace detail

/// The Links quadruped (see the file comment). A traits class for `Particle`.
struct Links {
  using Params = quadruped::Params;  ///< the parameters the uncertainty perturbs

  /// The robot, the ground and (if `params.task.curb`) the curb. Throws std::invalid_argument for bad
  /// parameters.
  static World build_world(const Params& params) {
    params.validate();
    ModelBuilder builder;
    builder.add_body("base", std::string(ModelBuilder::world), JointSpec::free("base_free"), solid_box(params.base_density, params.base_size));
    for (int leg = 0; leg < leg_count; ++leg) add_leg(builder, params, leg);
    Model model = builder.build();

    geometry::CollisionModel collision(model);
    const geometry::Material ground{params.ground_friction, 0.0};
    const geometry::Material robot{0.0, 0.0};  // the larger friction of a pair counts: the ground's
    collision.add({"ground", world_index, Transform{}, geometry::HalfSpace{}, ground, detail::ground_group,
                   detail::foot_group | detail::base_group});
    if (const Task& task = params.task; task.curb) {
      const Vector3 size(task.curb_length, task.curb_depth, task.curb_height);
      const Transform placement{rotation_z(task.curb_heading), Vector3(task.curb_centre.x(), task.curb_centre.y(), 0.5 * task.curb_height)};
      collision.add({"obstacle", world_index, placement, geometry::Box::from_size(size), ground,
                     detail::obstacle_group, detail::foot_group | detail::shin_group | detail::base_group});
    }
    collision.add({"base", base_body, Transform{}, geometry::Box::from_size(params.base_size), robot, detail::base_group,
                   detail::ground_group | detail::obstacle_group});
    for (int leg = 0; leg < leg_count; ++leg) {
      const int shin = 3 + 3 * leg;
      const double length = params.shin_length[leg];
      collision.add({leg_names[leg], shin, Transform::from_translation(Vector3(0.0, 0.0, -length)),
                     geometry::Sphere{params.foot_radius[leg]}, robot, detail::foot_group, detail::ground_group | detail::obstacle_group});
      // The shin's cylinder ends where the foot's sphere begins: reaching down to the foot's centre,
      // its end would touch an edge at the very point the foot does, and the two contacts on one
      // body would make the contact problem degenerate.
      const double shin_reach = length - params.foot_radius[leg];
      collision.add({std::string(leg_names[leg]) + "_shin", shin, Transform::from_translation(Vector3(0.0, 0.0, -0.5 * shin_reach)),
                     geometry::Cylinder{params.shin_radius[leg], 0.5 * shin_reach}, robot, detail::shin_group, detail::obstacle_group});
    }
    contact::ContactSettings settings;
    settings.max_contacts = 48;
    return World(std::move(model), std::move(collision), settings);
  }

  /// The start: joints at `initial_joint_angles`, the base turned by `initial_base_rotation` and
  /// shifted by `initial_base_offset`, at the height where the lowest foot touches the ground
  /// (lifted by the offset's z when it is positive), moving with the initial velocities.
  static State initial_state(const Params& params, const World& world) {
    const Model& model = world.model();
    State state = State::neutral(model);
    const Quaternion attitude = quaternion_exp(params.initial_base_rotation);
    state.q(3) = attitude.w();
    state.q.segment<3>(4) = attitude.vec();
    for (int j = 0; j < joint_count; ++j) {
      state.q(7 + j) = params.initial_joint_angles[j];
      state.v(first_joint_dof + j) = params.initial_joint_velocities[j];
    }
    Data data(model);
    update_poses(model, data, state.q);
    double lowest = std::numeric_limits<double>::infinity();
    for (int leg = 0; leg < leg_count; ++leg) {
      const Vector3 foot = point_position(model, data, 3 + 3 * leg, Vector3(0.0, 0.0, -params.shin_length[leg]));
      lowest = std::min(lowest, foot.z() - params.foot_radius[leg]);
    }
    state.q.head<3>() = Vector3(params.initial_base_offset.x(), params.initial_base_offset.y(),
                                std::max(params.initial_base_offset.z(), 0.0) - lowest);
    state.v.head<3>() = params.initial_base_angular_velocity;
    state.v.segment<3>(3) = params.initial_base_velocity;
    return state;
  }

  /// Telemetry: base roll, pitch, yaw (rad) and base position x, y, z (m).
  /// The telemetry: the base's roll, pitch and yaw (rad) and its position x, y, z (world, m).
  static void record(const World&, const State& state, double, TelemetryChannels& channels) {
    const Vector3 angles = roll_pitch_yaw(detail::base_attitude(state).toRotationMatrix());
    channels.add("roll", angles(0));
    channels.add("pitch", angles(1));
    channels.add("yaw", angles(2));
    channels.add("x", state.q(0));
    channels.add("y", state.q(1));
    channels.add("z", state.q(2));
  }

  /// A fall: the base rolled (or pitched) beyond pi/2, so that its top faces the ground.
  static std::optional<std::string> failure(const World&, const State& state, double) {
    const Matrix3 rotation = detail::base_attitude(state).toRotationMatrix();
    if (rotation(2, 2) >= 0.0) return std::nullopt;
    return std::abs(rotation(2, 1)) >= std::abs(rotation(2, 0)) ? "base roll beyond pi/2" : "base pitch beyond pi/2";
  }

  /// The roll margin of a trace (dimensionless): the lowest height of the base's up axis, the
  /// world z of its unit z axis, cos(roll) cos(pitch), over the telemetry samples and the final
  /// state. Negative exactly when the base rolled or pitched beyond pi/2 (a fall).
  static double margin(const Params&, const Trace& trace) {
    const Quaternion attitude = Quaternion(trace.final_state[3], trace.final_state[4], trace.final_state[5], trace.final_state[6]).normalized();
    double lowest = attitude.toRotationMatrix()(2, 2);
    const std::size_t roll = *trace.telemetry.channel("roll");
    const std::size_t pitch = *trace.telemetry.channel("pitch");
    for (std::size_t i = 0; i < trace.telemetry.sample_count(); ++i) {
      lowest = std::min(lowest, std::cos(trace.telemetry.at(i, roll)) * std::cos(trace.telemetry.at(i, pitch)));
    }
    return lowest;
  }

  /// Final base position (m) and yaw (rad).
  static std::vector<NamedValue> metrics(const World&, const State& state, double) {
    const Vector3 angles = roll_pitch_yaw(detail::base_attitude(state).toRotationMatrix());
    return {{"base_x", state.q(0)}, {"base_y", state.q(1)}, {"base_z", state.q(2)}, {"base_yaw", angles(2)}};
  }

  /// The actuators: joint torques are the commanded ones clamped to the torque limit, and a torque
  /// that drives a joint in the direction it already turns is limited further by the linear
  /// torque-speed curve of a DC servo (the full limit at rest, none at `actuator_speed_limit`). The base gets
  /// no force.
  static void apply_command(const World&, const State& state, const Eigen::VectorXd& command, Eigen::Ref<Eigen::VectorXd> tau) {
    tau.head<first_joint_dof>().setZero();
    for (int dof = first_joint_dof; dof < first_joint_dof + joint_count; ++dof) {
      const double speed = state.v(dof);
      double limit = actuator_torque_limit;
      if (command(dof) * speed > 0.0) limit *= std::max(0.0, 1.0 - std::abs(speed) / actuator_speed_limit);
      tau(dof) = std::clamp(command(dof), -limit, limit);
    }
  }

 private:
  static void add_leg(ModelBuilder& builder, const Params& params, int leg) {
    const std::string name = leg_names[leg];
    const LegGeometry nominal = params.leg_geometry(leg);
    const double side = nominal.side;
    const double hip_length = params.hip_length[leg];
    const double thigh_length = params.thigh_length[leg];
    const double shin_length = params.shin_length[leg];
    auto joint = [&](const char* joint_name, int index, const Vector3& origin) {
      const Vector3& axis = params.joint_axis[3 * leg + index];
      return JointSpec::revolute(name + joint_name, axis, detail::joint_placement(origin, axis, params.joint_zero_offset[3 * leg + index]))
          .with_damping(params.joint_damping, params.joint_armature);
    };
    const SpatialInertia hip = solid_cylinder(params.hip_density[leg], params.hip_radius[leg], hip_length)
                                   .expressed_in(Transform{rotation_x(0.5 * std::numbers::pi), Vector3(0.0, 0.5 * side * hip_length, 0.0)});
    const SpatialInertia thigh = solid_cylinder(params.thigh_density[leg], params.thigh_radius[leg], thigh_length)
                                     .expressed_in(Transform::from_translation(Vector3(0.0, 0.0, -0.5 * thigh_length)));
    const SpatialInertia shin =
        solid_cylinder(params.shin_density[leg], params.shin_radius[leg], shin_length)
            .expressed_in(Transform::from_translation(Vector3(0.0, 0.0, -0.5 * shin_length))) +
        solid_sphere(params.foot_density[leg], params.foot_radius[leg]).expressed_in(Transform::from_translation(Vector3(0.0, 0.0, -shin_length)));
    builder.add_body(name + "_hip", "base", joint("_abduction", 0, nominal.hip), hip);
    builder.add_body(name + "_thigh", name + "_hip", joint("_hip_pitch", 1, Vector3(0.0, side * hip_length, 0.0)), thigh);
    builder.add_body(name + "_shin", name + "_thigh", joint("_knee", 2, Vector3(0.0, 0.0, -thigh_length)), shin);
  }
};

}  // namespace partrace::robots::quadruped
