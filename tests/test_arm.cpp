// The 11-DoF arm picking a ball: the model's sizes, the plan's duration without kinematics equal to
// the planned trajectory's, the pick judged from the plan's end on, both plans picking the ball on
// the nominal robot, a wrong ball estimate making a plan fail at its end, a grasp that holds
// without creep, and traces that are the same bits on 1 and 2 threads.

#include <partrace/particle.hpp>
#include <partrace/robots/arm/arm.hpp>

#include <doctest/doctest.h>

#include <cstring>

using namespace partrace;
using namespace partrace::robots::arm;

namespace {

constexpr auto no_uncertainty = distributions();
using NominalPick = Particle<Arm, decltype(no_uncertainty), PickController>;

// Traces the nominal robot of `params` (no sampling) for the plan plus `hold` seconds.
Trace trace_nominal(const Params& params, double hold = 1.0) {
  ParticleOptions options;
  options.duration = plan_duration(robot_model(params), params) + hold;
  return NominalPick(no_uncertainty, params, options).run(1, 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

}  // namespace

TEST_CASE("the arm has 11 robot dofs plus the ball's free joint") {
  const World world = build_world(nominal());
  CHECK(world.model().nq == robot_dof + 7);
  CHECK(world.model().nv == robot_dof + 6);
  CHECK(robot_model(nominal()).nv == robot_dof);
  CHECK(Arm::channel_names().size() == 4);
  Params bad = nominal();
  bad.ball_radius = -1.0;
  CHECK_THROWS_AS(build_world(bad), std::invalid_argument);
}

TEST_CASE("a plan lasts as long as its trajectory, on the robot alone and in its World") {
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    CAPTURE(to_string(plan));
    const Params params = nominal(plan);
    const double trajectory_end = JointTrajectory(robot_model(params), params).end_time();
    CHECK(plan_duration(robot_model(params), params) == doctest::Approx(trajectory_end).epsilon(1e-12));
    CHECK(plan_duration(build_world(params).model(), params) == doctest::Approx(trajectory_end).epsilon(1e-12));
  }
}

TEST_CASE("the pick is judged from the plan's end on; a ball on the ground fails at any time") {
  const Params params = nominal(Plan::path_a);
  const World world = build_world(params);
  State state = Arm::initial_state(params, world);
  const double plan_end = plan_duration(world.model(), params);
  CHECK_FALSE(Arm::failure(params, world, state, 0.0).has_value());
  CHECK_FALSE(Arm::failure(params, world, state, 0.99 * plan_end).has_value());
  CHECK(Arm::failure(params, world, state, plan_end) == "ball left on the table");
  state.q(ball_q_index + 2) = params.ball_radius;  // resting on the ground
  CHECK(Arm::failure(params, world, state, 0.0) == "ball on the ground");
}

TEST_CASE("both plans pick and lift the ball on the nominal robot") {
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    CAPTURE(to_string(plan));
    const Params params = nominal(plan);
    const Trace trace = trace_nominal(params);
    CAPTURE(trace.outcome_detail);
    CHECK(trace.outcome == Outcome::success);
    CHECK(*trace.metric("held") == 1.0);
    CHECK(*trace.metric("miss") < success_tolerance);
    CHECK(*trace.metric("ball_z") > resting_ball_height(params) + 0.8 * params.lift_height);
  }
}

TEST_CASE("a ball estimate 5 cm off along the pinch axis makes the pick fail when the plan ends") {
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    CAPTURE(to_string(plan));
    Params params = nominal(plan);
    params.ball_estimate[1] += 0.05;
    const Trace trace = trace_nominal(params);
    CAPTURE(trace.outcome_detail);
    CHECK(trace.outcome == Outcome::failure);
    CHECK(trace.outcome_detail == "ball left on the table");
    CHECK(*trace.metric("held") == 0.0);
    // Judged when the plan ends, not at the end of the hold.
    const double plan_end = plan_duration(robot_model(params), params);
    CHECK(trace.end_time >= plan_end);
    CHECK(trace.end_time < plan_end + 0.01);
  }
}

TEST_CASE("a grasped ball stays in the gripper for 2 s of holding") {
  // The hand stands still while it holds, so the ball's world telemetry is its motion in the grip.
  // Two point contacts let the ball rock about the pinch line by a few millimetres; what must not
  // happen is creep: the mean position over the second second of the hold equals the first's.
  const Params params = nominal(Plan::path_a);
  const double hold_start = plan_duration(robot_model(params), params) + 0.5;
  const Trace trace = trace_nominal(params, 2.5);
  CAPTURE(trace.outcome_detail);
  REQUIRE(trace.outcome == Outcome::success);
  const Telemetry& telemetry = trace.telemetry;
  Vector3 start = Vector3::Zero();
  std::array<Vector3, 2> mean{Vector3::Zero(), Vector3::Zero()};
  std::array<int, 2> samples{0, 0};
  double largest_excursion = 0.0;
  for (std::size_t i = 0; i < telemetry.sample_count(); ++i) {
    const double since = telemetry.times[i] - hold_start;
    if (since < -1e-9) continue;
    const Vector3 ball(telemetry.at(i, 0), telemetry.at(i, 1), telemetry.at(i, 2));
    if (samples[0] == 0) start = ball;
    largest_excursion = std::max(largest_excursion, (ball - start).norm());
    const int second = since < 1.0 ? 0 : 1;
    mean[second] += ball;
    ++samples[second];
  }
  REQUIRE(samples[0] > 50);
  REQUIRE(samples[1] > 50);
  CHECK(largest_excursion < 0.008);
  CHECK((mean[0] / samples[0] - mean[1] / samples[1]).norm() < 1e-3);
}

TEST_CASE("a short two-particle run is the same bits on 1 and 2 threads") {
  using P = Particle<Arm, decltype(pick_uncertainty), PickController>;
  ParticleOptions options;
  options.duration = 1.0;
  options.sensor_noise.joint_position = 1e-4;
  options.control_lag = {0.002, 0.001};
  const Ensemble<P> ensemble(P(pick_uncertainty, nominal(Plan::path_b), options), 2, 11);
  const std::vector<Trace> serial = ensemble.run({.threads = 1});
  const std::vector<Trace> parallel = ensemble.run({.threads = 2});
  REQUIRE(serial.size() == 2);
  REQUIRE(parallel.size() == 2);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    REQUIRE(serial[i].final_state.size() == parallel[i].final_state.size());
    for (std::size_t k = 0; k < serial[i].final_state.size(); ++k) CHECK(same_bits(serial[i].final_state[k], parallel[i].final_state[k]));
    REQUIRE(serial[i].telemetry.values.size() == parallel[i].telemetry.values.size());
    for (std::size_t k = 0; k < serial[i].telemetry.values.size(); ++k) CHECK(same_bits(serial[i].telemetry.values[k], parallel[i].telemetry.values[k]));
  }
}
