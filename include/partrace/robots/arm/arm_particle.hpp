#pragma once
/// \file
/// `Arm`: the arm picking a ball as the traits class a Particle simulates (see
/// particle/concepts.hpp). The pick is judged on the particle's true Params when the arm has held
/// the lifted ball for `hold_duration` after its plan: the ball must then be held within
/// `success_tolerance` of the planned position, so a trace's outcome is the pick's verdict, and a
/// ball that got away has had the hold to come to rest (or fall to the ground) where the final
/// positions show it. Units and frames as in arm_params.hpp.

#include <partrace/particle/telemetry_channels.hpp>
#include <partrace/robots/arm/arm_failures.hpp>
#include <partrace/robots/arm/arm_model.hpp>
#include <partrace/robots/arm/arm_plan.hpp>
#include <partrace/sampling/named_value.hpp>

#include <cstdio>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace partrace::robots::arm {

/// How close (m) the ball's lowest point may come to the ground before the ball counts as on it.
inline constexpr double ground_margin = 5e-3;

/// How long after the nominal judgement time (s) a particle must still be traced for its own
/// judgement to fall within the trace: a particle's plan, planned on its perturbed arm, starts from
/// a slightly different pose, so its first move lasts a little longer or shorter than the nominal
/// one (at most 0.09 s in 2000 draws of pick_uncertainty; tests/test_arm.cpp checks 0.3 s holds).
inline constexpr double judgement_margin = 0.3;

/// When the pick of `params` on `model` (the robot alone or its World's model) is judged (s): the
/// end of its plan plus `hold_duration`.
inline double judgement_time(const Model& model, const Params& params) { return plan_duration(model, params) + params.task.hold_duration; }

/// How long to trace a particle of `nominal` (s) so that it is judged: the nominal judgement time
/// plus judgement_margin.
inline double trace_duration(const Params& nominal) { return judgement_time(robot_model(nominal), nominal) + judgement_margin; }

/// Distance (m) from the ball's centre in `x` to where the plan of `params` puts it.
inline double miss_distance(const Params& params, const State& x) { return (ball_centre(x) - planned_ball_position(params)).norm(); }

/// Why the pick of `params` has not succeeded in state `x`, or std::nullopt when the ball is held
/// within success_tolerance of planned_ball_position(params).
inline std::optional<std::string> pick_failure(const Params& params, const Kinematics& x) {
  if (!ball_held(x)) {
    const double resting_limit = detail::table_top(x.world()) + detail::sphere_radius(x.world(), ball_name) + held_clearance;
    return ball_centre(x.state()).z() <= resting_limit ? "ball left on the table" : "ball dropped";
  }
  const double miss = miss_distance(params, x.state());
  if (miss <= success_tolerance) return std::nullopt;
  char reason[64];
  std::snprintf(reason, sizeof reason, "ball missed: %.1f cm from the planned position", 100.0 * miss);
  return reason;
}

/// The arm picking a ball, as a particle model.
struct Arm {
  using Params = arm::Params;  ///< the parameters the uncertainty perturbs

  /// The World of `params` (see arm::build_world).
  static World build_world(const Params& params) { return arm::build_world(params); }

  /// At rest: the arm at `start_arm_angles` (encoder angles), the gripper open, the ball resting
  /// on the table at its true position.
  static State initial_state(const Params& params, const World& world) {
    State state = State::neutral(world.model());
    for (int j = 0; j < arm_joint_count; ++j) state.q(j) = params.task.start_arm_angles[j];
    for (int finger = 0; finger < 2; ++finger) {
      state.q(arm_joint_count + 2 * finger) = params.task.open_angle;
      state.q(arm_joint_count + 2 * finger + 1) = -params.task.open_angle;
    }
    state.q.segment<3>(ball_q_index) = Vector3(params.ball_position[0], params.ball_position[1], resting_ball_height(params));
    return state;
  }

  /// The telemetry: the ball's centre (world, m) and the gripper's opening (m).
  static void record(const World&, const Kinematics& x, double, TelemetryChannels& channels) {
    const Vector3 ball = ball_centre(x.state());
    channels.add("ball_x", ball.x());
    channels.add("ball_y", ball.y());
    channels.add("ball_z", ball.z());
    channels.add("gripper_opening", gripper_opening(x));
  }

  /// "ball on the ground" at any time (its lowest point within ground_margin of z = 0); from
  /// the judgement time of `params` (judgement_time, s) on, pick_failure's reason. A particle
  /// whose duration ends before its judgement time is never judged: trace it for trace_duration.
  static std::optional<std::string> failure(const Params& params, const World& world, const Kinematics& x, double time) {
    if (ball_centre(x.state()).z() < detail::sphere_radius(world, ball_name) + ground_margin) return "ball on the ground";
    if (time < judgement_time(world.model(), params)) return std::nullopt;
    return pick_failure(params, x);
  }

  /// At the end: the ball's centre (`ball_x`, `ball_y`, `ball_z`, m, world), `held` (1 when
  /// ball_held, else 0) and `miss` (m, miss_distance from the planned position).
  static std::vector<NamedValue> metrics(const Params& params, const World&, const Kinematics& x, double) {
    const Vector3 ball = ball_centre(x.state());
    return {{"ball_x", ball.x()},
            {"ball_y", ball.y()},
            {"ball_z", ball.z()},
            {"held", ball_held(x) ? 1.0 : 0.0},
            {"miss", miss_distance(params, x.state())}};
  }

  /// The grasp clearance of a trace (m): with the ball held at the end, how much closer to the
  /// planned position it is than success_tolerance; a ball not held counts that tolerance and its
  /// miss distance against it. Negative exactly when the pick failed.
  static double margin(const Params&, const Trace& trace) {
    const double miss = trace.metric("miss").value_or(std::numeric_limits<double>::infinity());
    return trace.metric("held").value_or(0.0) == 1.0 ? success_tolerance - miss : -success_tolerance - miss;
  }

  /// The class of a failed pick (classify_pick against the plan of `nominal`), e.g. "finger_tap".
  static std::optional<std::string> failure_class(const Params& nominal, const Trace& trace) {
    const std::optional<PickFailureReport> report = classify_pick(nominal, trace);
    if (!report) return std::nullopt;
    return std::string(to_string(report->failure));
  }
};

}  // namespace partrace::robots::arm
