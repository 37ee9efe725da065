#pragma once
/// \file
/// Why a pick failed, read from its trace: the contact events between the robot and the ball, the
/// ball's telemetry and the final metrics, against the phases of the nominal plan (the controller
/// runs the nominal plan's clock, so the phases are every particle's). Units as in arm_params.hpp.
///
/// The classes, tested in this order on a trace that failed its task:
///   - `off_target`: the ball is held at the end, but farther than success_tolerance from its
///     planned position (held off-centre across the fingers, or the arm off its plan);
///   - `dropped`: the ball rose off the table in the grip after the lift began and is not held
///     at the end;
///   - `finger_tap` / `palm_push`: before the gripper began to close, a finger (or the palm) was
///     the first part of the robot to touch the ball, and by the time the gripper began to close
///     the ball had been knocked `knock_distance` or more from where it lay;
///   - `missed`: the gripper closed without both fingers touching the ball;
///   - `squeezed_out`: both fingers touched the ball while closing, but it slipped out from
///     between them and never rose off the table.
/// A numerical failure is `numerical`. Where the ball came to rest (on the table, on the ground,
/// in the gripper) is reported beside the class.

#include <partrace/particle/trace.hpp>
#include <partrace/robots/arm/arm_plan.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace::robots::arm {

/// How far (m) the ball must have moved from where it lay when the gripper begins to close for an
/// early touch to count as a knock.
inline constexpr double knock_distance = 5e-3;

/// Why a pick failed (see the file comment).
enum class PickFailure { off_target, dropped, finger_tap, palm_push, missed, squeezed_out, numerical };

/// The class's name as the reports write it, e.g. "finger_tap".
constexpr std::string_view to_string(PickFailure failure) {
  switch (failure) {
    case PickFailure::off_target: return "off_target";
    case PickFailure::dropped: return "dropped";
    case PickFailure::finger_tap: return "finger_tap";
    case PickFailure::palm_push: return "palm_push";
    case PickFailure::missed: return "missed";
    case PickFailure::squeezed_out: return "squeezed_out";
    case PickFailure::numerical: return "numerical";
  }
  return "unknown";
}

/// What the classification read from one trace.
struct PickFailureReport {
  PickFailure failure = PickFailure::missed;  ///< the class
  std::string first_touch;                    ///< the robot geom that touched the ball first ("" if none did)
  double first_touch_time = 0.0;              ///< s, when it did (0 if none did)
  bool ball_on_ground = false;                ///< the ball ended below the table's top: fallen off it
};

namespace detail {

/// The robot geom of a contact event with the ball, or "" when the event is not one.
inline std::string_view robot_geom_touching_ball(const TraceEvent& event) {
  if (event.shape_a == ball_name && event.shape_b != table_name && event.shape_b != ground_name) return event.shape_b;
  if (event.shape_b == ball_name && event.shape_a != table_name && event.shape_a != ground_name) return event.shape_a;
  return {};
}

/// The index of telemetry channel `name` of `trace`; throws std::invalid_argument if it is missing.
inline std::size_t required_channel(const Trace& trace, std::string_view name) {
  const std::optional<std::size_t> channel = trace.telemetry.channel(name);
  if (!channel) throw std::invalid_argument("classify_pick: trace " + std::to_string(trace.index) + " has no channel " + std::string(name));
  return *channel;
}

}  // namespace detail

/// Classifies the failed pick of `trace`, an arm particle's whose controller was made from
/// `nominal`; std::nullopt when the trace succeeded. Throws std::invalid_argument when the trace
/// lacks the arm's telemetry or metrics.
inline std::optional<PickFailureReport> classify_pick(const Params& nominal, const Trace& trace) {
  if (trace.outcome == Outcome::success) return std::nullopt;
  const PlanPhases phases = plan_phases(robot_model(nominal), nominal);
  PickFailureReport report;
  for (const TraceEvent& event : trace.events) {
    const std::string_view geom = detail::robot_geom_touching_ball(event);
    if (!geom.empty() && event.kind == contact::ContactEventKind::begin) {
      report.first_touch = std::string(geom);
      report.first_touch_time = event.time;
      break;
    }
  }
  if (trace.outcome == Outcome::numerical_failure) {
    report.failure = PickFailure::numerical;
    return report;
  }
  const std::optional<double> held = trace.metric("held");
  const std::optional<double> final_height = trace.metric("ball_z");
  const Telemetry& telemetry = trace.telemetry;
  if (!held || !final_height || telemetry.sample_count() == 0) {
    throw std::invalid_argument("classify_pick: trace " + std::to_string(trace.index) + " lacks the arm's metrics or telemetry");
  }
  const std::size_t x = detail::required_channel(trace, "ball_x");
  const std::size_t y = detail::required_channel(trace, "ball_y");
  const std::size_t z = detail::required_channel(trace, "ball_z");
  const double resting_height = telemetry.at(0, z);  // the ball starts at rest on the table
  report.ball_on_ground = *final_height < nominal.table_top_height;

  if (*held == 1.0) {
    report.failure = PickFailure::off_target;
    return report;
  }
  bool lifted = false;
  double knocked = 0.0;  // m: how far the ball had moved by the time the gripper began to close
  for (std::size_t i = 0; i < telemetry.sample_count(); ++i) {
    const double time = telemetry.times[i];
    if (time <= phases.closing) {
      knocked = std::hypot(telemetry.at(i, x) - telemetry.at(0, x), telemetry.at(i, y) - telemetry.at(0, y));
    }
    if (time >= phases.lifting && telemetry.at(i, z) > resting_height + held_clearance) lifted = true;
  }
  if (lifted) {
    report.failure = PickFailure::dropped;
    return report;
  }
  if (!report.first_touch.empty() && report.first_touch_time < phases.closing && knocked >= knock_distance) {
    report.failure = report.first_touch == palm_name ? PickFailure::palm_push : PickFailure::finger_tap;
    return report;
  }
  bool left_touched = false;
  bool right_touched = false;
  for (const TraceEvent& event : trace.events) {
    const std::string_view geom = detail::robot_geom_touching_ball(event);
    if (geom.empty() || event.time < phases.closing || event.time > phases.lifting) continue;
    left_touched = left_touched || geom.starts_with("left_");
    right_touched = right_touched || geom.starts_with("right_");
  }
  report.failure = left_touched && right_touched ? PickFailure::squeezed_out : PickFailure::missed;
  return report;
}

}  // namespace partrace::robots::arm
