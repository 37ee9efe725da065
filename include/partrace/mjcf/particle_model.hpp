#pragma once
/// \file
/// `MjcfModel`: any supported MJCF file as a particle model (particle/concepts.hpp), so that
/// `Particle<MjcfModel, RuntimeFields, Controller>` runs a particle-trace study of it.
///
/// Its Params are the file's named physical quantities (`mjcf::Params`) and the trace's task
/// (`TraceTask`: the keyframe it starts from, a push, a fall height). The controller's command
/// holds the actuators' controls (its first nu entries); the particle applies them through the
/// *true* actuators (gear, kp, kv of the particle's Params), so a perturbed gear reaches the
/// simulation and never the controller, which is made from the nominal Params.

#include <partrace/mjcf/actuation.hpp>
#include <partrace/mjcf/params.hpp>
#include <partrace/mjcf/world_builder.hpp>
#include <partrace/sim/state.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace partrace::mjcf {

/// What a trace of an imported model does: where it starts and when it has failed.
struct TraceTask {
  int keyframe = -1;                     ///< keyframe to start from (-1: the file's pose at rest)
  Vector3 push = Vector3::Zero();        ///< velocity (m/s, world) added to the root free joint at the start
  double fall_height = -std::numeric_limits<double>::infinity();  ///< the trace fails when the root is lower (m)
  bool hold = false;                     ///< whether a pose-holding controller acts (else every ctrl is 0)
  double hold_stiffness = 0.0;           ///< its stiffness gain (N m/rad or N/m)
  double hold_damping = 0.0;             ///< its damping gain (N m s/rad or N s/m)
  double control_period = 0.005;         ///< its period (s)
};

/// An MJCF model as a ParticleModel.
struct MjcfModel {
  /// The file's named quantities and the task.
  struct Params : mjcf::Params {
    using mjcf::Params::Params;
    TraceTask task;  ///< start and failure (not perturbed)
  };

  /// The World the Params describe.
  static World build_world(const Params& params) { return mjcf::build_world(params.description()).world; }

  /// The keyframe's (or the rest pose's) state, plus the push. Throws std::invalid_argument if the
  /// model has more actuators than dofs (the command holds the controls) or the push has no root.
  static State initial_state(const Params& params, const World& world) {
    const ModelDescription& description = params.description();
    if (description.nu() > description.nv()) {
      throw std::invalid_argument("MjcfModel: " + std::to_string(description.nu()) + " actuators but only " +
                                  std::to_string(description.nv()) + " dofs");
    }
    State state;
    if (params.task.keyframe >= 0) {
      const KeyframeDescription& key = description.keyframes.at(params.task.keyframe);
      state = {key.qpos, partrace_velocity(description, key.qvel)};
    } else {
      state = {description.default_qpos(), Eigen::VectorXd::Zero(description.nv())};
    }
    if (!params.task.push.isZero()) {
      const int root = root_body(world.model());
      if (root < 0) throw std::invalid_argument("MjcfModel: a push needs a free joint, and the model has none");
      state.v.segment<3>(world.model().bodies[root].v_index + 3) += params.task.push;
    }
    return state;
  }

  /// Telemetry: the root's position (m) and speed (m/s); zeros without a free joint.
  static std::vector<std::string> channel_names() { return {"root_x", "root_y", "root_z", "root_speed"}; }

  /// Writes the channels of `channel_names`.
  static void record(const World& world, const State& state, double, std::span<double> channels) {
    const int root = root_body(world.model());
    if (root < 0) {
      for (double& channel : channels) channel = 0.0;
      return;
    }
    const Body& body = world.model().bodies[root];
    for (int k = 0; k < 3; ++k) channels[k] = state.q(body.q_index + k);
    channels[3] = state.v.segment<3>(body.v_index + 3).norm();
  }

  /// A fall: the root below the task's fall height.
  static std::optional<std::string> failure(const Params& params, const World& world, const State& state, double) {
    const int root = root_body(world.model());
    if (root < 0 || !(state.q(world.model().bodies[root].q_index + 2) < params.task.fall_height)) return std::nullopt;
    return "fell: root below " + std::to_string(params.task.fall_height) + " m";
  }

  /// The controls in `command` (first nu entries) through the particle's true actuators.
  static void apply_command(const Params& truth, const World&, const State& state, const Eigen::VectorXd& command,
                            Eigen::Ref<Eigen::VectorXd> tau) {
    actuator_forces(truth.description(), state.q, state.v, command.head(truth.description().nu()), tau);
  }

  /// The first body hanging from a free joint (MuJoCo's root), or -1.
  static int root_body(const Model& model) {
    for (int b = 0; b < model.body_count(); ++b) {
      if (model.bodies[b].joint_type == JointType::free) return b;
    }
    return -1;
  }
};

}  // namespace partrace::mjcf
