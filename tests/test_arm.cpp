// The 11-DoF arm picking a ball: the model's sizes, the plan's duration without kinematics equal to
// the planned trajectory's, the grasps the two plans make, the pick judged at the end of the
// hold, both plans picking the ball on the nominal robot, a ball estimate 5 cm off making each
// plan fail in the way its geometry predicts (and classified so), the classification of the
// other failure classes, a grasp that holds without creep, and traces that are the same bits on
// 1 and 2 threads.

#include <partrace/particle.hpp>
#include <partrace/robots/arm/arm.hpp>

#include "fixtures/trace_equality.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace test_arm {

using namespace partrace;
using namespace partrace::robots::arm;

namespace {

constexpr auto no_uncertainty = distributions();
using NominalPick = Particle<Arm, decltype(no_uncertainty), PickController>;

// Traces the nominal robot of `params` (no sampling) until it is judged.
Trace trace_nominal(const Params& params) {
  ParticleOptions options;
  options.duration = trace_duration(params);
  return NominalPick(no_uncertainty, params, options).run(1, 0);
}

// The nominal hand's grasp frame at time `time` (s) of the plan of `params`.
Transform planned_hand(const Params& params, double time) {
  const Model model = robot_model(params);
  const JointTrajectory trajectory(model, params);
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(model.nq);
  angles.head<arm_joint_count>() = trajectory.at(time).arm_angles;
  const Transform X_WH = partrace::robots::arm::detail::pose_in_ancestor(model, angles, model.body_index(hand_name), world_index);
  return X_WH * Transform::from_translation(Vector3(grasp_depth(params), 0.0, 0.0));
}

// A failed arm trace with telemetry samples (time s, ball centre m) and contact events, for the
// classification's cases that need no simulation.
Trace synthetic_failure(const std::vector<std::pair<double, Vector3>>& ball, std::vector<TraceEvent> events, bool held) {
  Trace trace;
  trace.outcome = Outcome::failure;
  trace.telemetry.channel_names = {"ball_x", "ball_y", "ball_z", "gripper_opening"};
  for (const auto& [time, centre] : ball) {
    trace.telemetry.times.push_back(time);
    trace.telemetry.values.insert(trace.telemetry.values.end(), {centre.x(), centre.y(), centre.z(), 0.05});
  }
  trace.events = std::move(events);
  const Vector3 last = ball.back().second;
  trace.metrics = {{"ball_x", last.x()}, {"ball_y", last.y()}, {"ball_z", last.z()}, {"held", held ? 1.0 : 0.0}, {"miss", 0.03}};
  return trace;
}

TraceEvent touch(double time, std::string geom) {
  TraceEvent event;
  event.time = time;
  event.kind = contact::ContactEventKind::begin;
  event.shape_a = std::move(geom);
  event.shape_b = std::string(ball_name);
  return event;
}

}  // namespace

TEST_CASE("the arm has 11 robot dofs plus the ball's free joint") {
  const World world = build_world(nominal());
  CHECK(world.model().nq == robot_dof + 7);
  CHECK(world.model().nv == robot_dof + 6);
  CHECK(robot_model(nominal()).nv == robot_dof);
  CHECK(partrace::detail::channel_names<Arm>(nominal(), world) == std::vector<std::string>{"ball_x", "ball_y", "ball_z", "gripper_opening"});
  Params bad = nominal();
  bad.ball_radius = -1.0;
  CHECK_THROWS_AS(build_world(bad), std::invalid_argument);
  bad = nominal();
  bad.task.hold_duration = 0.0;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
}

TEST_CASE("the gripper opening read through the particle's kinematics is the fingertips' gap walked joint by joint") {
  const Params params = nominal();
  const World world = build_world(params);
  const Model& model = world.model();
  State state = Arm::initial_state(params, world);
  for (int j = 0; j < robot_dof; ++j) state.q(j) += 0.1 * std::sin(1.0 + j);  // a pose with every joint turned
  KinematicsWorkspace kinematics(world);
  // The oracle: each tip's centre walked from its distal link up to the world, one joint at a time.
  auto tip_centre = [&](std::string_view tip) {
    const geometry::Geom& geom = world.collision().geoms()[world.collision().geom_index(tip)];
    return partrace::robots::arm::detail::pose_in_ancestor(model, state.q, geom.body, world_index).apply(geom.X_BG.translation);
  };
  const double gap = (tip_centre(left_tip_name) - tip_centre(right_tip_name)).norm() - 2.0 * params.tip_radius;
  CHECK(gap > 0.01);
  CHECK(std::abs(gripper_opening(kinematics.of(state)) - gap) < 1e-15);
  const Transform X_WH = partrace::robots::arm::detail::pose_in_ancestor(model, state.q, model.body_index(hand_name), world_index);
  CHECK((kinematics.of(state).pose(hand_name).translation - X_WH.translation).norm() < 1e-15);
  CHECK_THROWS_WITH_AS(kinematics.of(state).pose("no_such_link"), doctest::Contains("no body named 'no_such_link'"), std::out_of_range);
}

TEST_CASE("a plan lasts as long as its trajectory, on the robot alone and in its World") {
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    CAPTURE(to_string(plan));
    const Params params = nominal(plan);
    const double trajectory_end = JointTrajectory(robot_model(params), params).end_time();
    CHECK(plan_duration(robot_model(params), params) == doctest::Approx(trajectory_end).epsilon(1e-12));
    CHECK(plan_duration(build_world(params).model(), params) == doctest::Approx(trajectory_end).epsilon(1e-12));
    const PlanPhases phases = plan_phases(robot_model(params), params);
    CHECK(0.0 < phases.closing);
    CHECK(phases.closing + params.task.gains.close_duration + params.task.gains.settle_duration == doctest::Approx(phases.lifting).epsilon(1e-12));
  }
}

TEST_CASE("every sampled arm's own plan ends within judgement_margin of the nominal plan") {
  // Each particle judges its pick at its own plan's end plus the hold; trace_duration must cover it.
  using P = Particle<Arm, decltype(pick_uncertainty), PickController>;
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    const P particle(pick_uncertainty, nominal(plan), ParticleOptions{});
    const double nominal_end = plan_duration(robot_model(nominal(plan)), nominal(plan));
    double largest = 0.0;
    for (std::size_t index = 0; index < 200; ++index) {
      const Params truth = particle.true_parameters(5, index);
      largest = std::max(largest, std::abs(plan_duration(robot_model(truth), truth) - nominal_end));
    }
    CAPTURE(to_string(plan));
    CHECK(largest < judgement_margin);
  }
}

TEST_CASE("path A comes down onto the ball with the fingers pointing down, path B slides in sideways at the ball's height") {
  const double ball_height = resting_ball_height(nominal());
  const Vector3 ball(nominal().task.ball_estimate[0], nominal().task.ball_estimate[1], ball_height);
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    CAPTURE(to_string(plan));
    const Params params = nominal(plan);
    const PlanPhases phases = plan_phases(robot_model(params), params);
    const Transform grasp = planned_hand(params, phases.closing);
    CHECK((grasp.translation - ball).norm() < 1e-6);
    CHECK((grasp.rotation.col(0) + Vector3::UnitZ()).norm() < 1e-6);  // the fingers point down
    const Vector3 pinch = plan == Plan::path_a ? Vector3::UnitY() : Vector3::UnitX();
    CHECK((grasp.rotation.col(2) - pinch).norm() < 1e-6);
    const Transform lifted = planned_hand(params, phases.end);
    CHECK((lifted.translation - ball - params.task.lift_height * Vector3::UnitZ()).norm() < 1e-6);
  }
  // Path B's last move before closing: the grasp point at the ball's height, half-way along -y.
  const Params side = nominal(Plan::path_b);
  const double slide_time = std::max(side.task.gains.shortest_move, side.task.side_offset / side.task.gains.cruise_speed);
  const Transform halfway = planned_hand(side, plan_phases(robot_model(side), side).closing - 0.5 * slide_time);
  CHECK(halfway.translation.z() == doctest::Approx(ball_height).epsilon(1e-4));
  CHECK(halfway.translation.x() == doctest::Approx(ball.x()).epsilon(1e-4));
  CHECK(halfway.translation.y() == doctest::Approx(ball.y() + 0.5 * side.task.side_offset).epsilon(1e-3));
}

TEST_CASE("the pick is judged at the end of the hold, a ball on the ground fails at any time") {
  const Params params = nominal(Plan::path_a);
  const World world = build_world(params);
  State state = Arm::initial_state(params, world);
  KinematicsWorkspace kinematics(world);
  const double judged = judgement_time(world.model(), params);
  CHECK(judged == doctest::Approx(plan_duration(world.model(), params) + params.task.hold_duration).epsilon(1e-12));
  CHECK_FALSE(Arm::failure(params, world, kinematics.of(state), 0.0).has_value());
  CHECK_FALSE(Arm::failure(params, world, kinematics.of(state), 0.99 * judged).has_value());
  CHECK(Arm::failure(params, world, kinematics.of(state), judged) == "ball left on the table");
  state.q(ball_q_index + 2) = params.ball_radius;  // resting on the ground
  CHECK(Arm::failure(params, world, kinematics.of(state), 0.0) == "ball on the ground");
}

TEST_CASE("both plans pick and lift the ball on the nominal robot") {
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    CAPTURE(to_string(plan));
    const Params params = nominal(plan);
    const Trace trace = trace_nominal(params);
    CAPTURE(trace.outcome_detail);
    CHECK(trace.outcome == Outcome::success);
    CHECK(*trace.metric("held") == 1.0);
    // The nominal arm puts the grasp point where it plans to, and the pads hold the ball there.
    CHECK(*trace.metric("miss") < 5e-3);  // measured: 8.7e-4 (path A), 8.8e-4 (path B)
    CHECK_FALSE(classify_pick(params, trace).has_value());
  }
}

TEST_CASE("a ball estimate 5 cm off makes each plan fail, classified by how its fingers meet the ball") {
  // Off along a plan's pinch axis, the open fingers (1.8 cm of clearance either side) come down
  // on the ball (path A) or sweep into its side (path B) before closing: a finger taps the ball,
  // which rolls away. Off across the fingers, they close beside it on nothing: missed.
  struct Case {
    Plan plan;
    int axis;  // 0: x, 1: y
    PickFailure failure;
  };
  REQUIRE(open_clearance(nominal()) + 0.02 < 0.05);
  for (const Case& test : {Case{Plan::path_a, 1, PickFailure::finger_tap}, Case{Plan::path_a, 0, PickFailure::missed},
                           Case{Plan::path_b, 0, PickFailure::finger_tap}, Case{Plan::path_b, 1, PickFailure::missed}}) {
    Params params = nominal(test.plan);
    params.task.ball_estimate[test.axis] += 0.05;
    const Trace trace = trace_nominal(params);
    CAPTURE(to_string(test.plan));
    CAPTURE(test.axis);
    CAPTURE(trace.outcome_detail);
    REQUIRE(trace.outcome == Outcome::failure);
    CHECK(*trace.metric("held") == 0.0);
    const std::optional<PickFailureReport> report = classify_pick(params, trace);
    REQUIRE(report.has_value());
    CHECK(report->failure == test.failure);
    // The particle wrote the class at the head of the outcome's detail.
    CHECK(trace.outcome_detail.starts_with(std::string(to_string(test.failure)) + ": "));
    const PlanPhases phases = plan_phases(robot_model(params), params);
    const double moved = std::hypot(*trace.metric("ball_x") - params.ball_position[0], *trace.metric("ball_y") - params.ball_position[1]);
    if (test.failure == PickFailure::finger_tap) {
      CHECK(report->first_touch_time < phases.closing);
      CHECK(report->first_touch != palm_name);
      CHECK(moved > 0.1);  // it rolled away: to the table's edge, or over it
    } else {
      CHECK(report->first_touch.empty());
      CHECK(trace.outcome_detail == "missed: ball left on the table");
      CHECK(moved < 1e-12);  // untouched, the ball still lies where it was (measured: 0)
      // Judged at the end of the hold.
      CHECK(trace.end_time == doctest::Approx(judgement_time(robot_model(params), params)).epsilon(1e-3));
    }
  }
}

TEST_CASE("the failure classes that need no simulation: off target, dropped, squeezed out, palm push") {
  const Params params = nominal(Plan::path_a);
  const PlanPhases phases = plan_phases(robot_model(params), params);
  const double rest = resting_ball_height(params);
  const Vector3 start(0.25, 0.0, rest);
  const auto during_close = [&](double fraction) { return phases.closing + fraction * (phases.lifting - phases.closing); };

  const Trace held_off = synthetic_failure({{0.0, start}, {phases.end, start + Vector3(0.03, 0.0, 0.1)}}, {}, true);
  CHECK(classify_pick(params, held_off)->failure == PickFailure::off_target);

  const Trace dropped = synthetic_failure({{0.0, start}, {phases.lifting + 0.3, start + Vector3(0.0, 0.0, 0.05)}, {phases.end, start}},
                                          {touch(during_close(0.2), "left_pad"), touch(during_close(0.3), "right_pad")}, false);
  CHECK(classify_pick(params, dropped)->failure == PickFailure::dropped);

  const Trace squeezed = synthetic_failure({{0.0, start}, {phases.end, start + Vector3(0.1, 0.0, 0.0)}},
                                           {touch(during_close(0.2), "left_pad"), touch(during_close(0.3), "right_pad")}, false);
  CHECK(classify_pick(params, squeezed)->failure == PickFailure::squeezed_out);

  const Trace pushed = synthetic_failure({{0.0, start}, {0.5 * phases.closing, start + Vector3(0.02, 0.0, 0.0)}, {phases.end, start + Vector3(0.2, 0.0, 0.0)}},
                                         {touch(0.4 * phases.closing, std::string(palm_name))}, false);
  const std::optional<PickFailureReport> push = classify_pick(params, pushed);
  CHECK(push->failure == PickFailure::palm_push);
  CHECK(push->first_touch == palm_name);

  // An early touch that leaves the ball where it lay is no knock: the closing fingers decide.
  const Trace brushed = synthetic_failure({{0.0, start}, {phases.end, start}},
                                          {touch(0.9 * phases.closing, "left_tip"), touch(during_close(0.2), "left_pad")}, false);
  CHECK(classify_pick(params, brushed)->failure == PickFailure::missed);
}

TEST_CASE("a grasped ball stays in the gripper for 2 s of holding") {
  // The hand stands still while it holds, so the ball's world telemetry is its motion in the grip.
  // Pinched between flat pads the ball neither swings nor creeps: over the two seconds it stays
  // within 0.5 mm of where it was when the hold began.
  Params params = nominal(Plan::path_a);
  params.task.hold_duration = 2.0;
  const double hold_start = plan_duration(robot_model(params), params) + 0.05;  // the lift's last motion has settled
  const Trace trace = trace_nominal(params);
  CAPTURE(trace.outcome_detail);
  REQUIRE(trace.outcome == Outcome::success);
  const Telemetry& telemetry = trace.telemetry;
  std::optional<Vector3> start;
  double largest_excursion = 0.0;
  int samples = 0;
  for (std::size_t i = 0; i < telemetry.sample_count(); ++i) {
    if (telemetry.times[i] < hold_start || telemetry.times[i] > hold_start + params.task.hold_duration) continue;
    const Vector3 ball(telemetry.at(i, 0), telemetry.at(i, 1), telemetry.at(i, 2));
    if (!start) start = ball;
    largest_excursion = std::max(largest_excursion, (ball - *start).norm());
    ++samples;
  }
  CHECK(samples > 150);
  CHECK(largest_excursion < 5e-4);  // measured: 2.5e-4
}

TEST_CASE("a two-particle run of the arm is the same bits on 1 and 2 threads") {
  using P = Particle<Arm, decltype(pick_uncertainty), PickController>;
  ParticleOptions options;
  options.duration = trace_duration(nominal(Plan::path_b));  // the whole pick: the fingers touch the ball
  options.sensor_noise.joint_position = 1e-4;
  options.control_lag = {0.002, 0.001};
  const Ensemble<P> ensemble(P(pick_uncertainty, nominal(Plan::path_b), options), 2, 11);
  const std::vector<Trace> serial = ensemble.run({.threads = 1});
  const std::vector<Trace> parallel = ensemble.run({.threads = 2});
  REQUIRE(serial.size() == 2);
  REQUIRE(parallel.size() == 2);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    CHECK(serial[i].events.size() >= 10);  // measured: 28 and 36
    CHECK(test::first_trace_difference(serial[i], parallel[i]) == "");
  }
}

}  // namespace test_arm
