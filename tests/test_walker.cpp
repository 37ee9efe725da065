// The passive dynamic walker (robots/walker): parameters and their validation, the World's legs
// against the parameters, the gait-state conversions, gait tracking, the fixed point of the stride
// map against reference/robots.md, and walking from it.

// First, before Eigen: the suite's build force-includes it, and a standalone build of this file
// needs it for the allocation check.
#include "eigen_checks.hpp"

#include "allocation_counter.hpp"

#include <partrace/multibody/kinematics.hpp>
#include <partrace/particle.hpp>
#include <partrace/robots/walker/walker.hpp>
#include <partrace/sampling.hpp>

#include "fixtures/trace_equality.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace test_walker {

using namespace partrace;
using namespace partrace::robots::walker;

namespace {

// The gait of reference/robots.md (nondimensional).
constexpr double reference_period = 1.0235;
constexpr double reference_step_length = 0.2555;
constexpr double reference_hip_height = 1.1149;

// The nominal walker's fixed point, searched once for every test that needs it.
const FixedPoint& nominal_fixed_point() {
  static const FixedPoint fixed_point = find_fixed_point(nominal());
  return fixed_point;
}

// The message of the std::invalid_argument that validating `params` throws ("" if none).
std::string validation_error(const Params& params) {
  try {
    params.validate();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

double relative_error(double measured, double expected) { return std::abs(measured - expected) / std::abs(expected); }

}  // namespace

TEST_CASE("walker: the nominal params are valid and bad params throw naming the field") {
  CHECK(validation_error(nominal()).empty());
  CHECK_NOTHROW(build_world(nominal()));

  Params negative_radius = nominal();
  negative_radius.r = -0.1;
  CHECK(validation_error(negative_radius).find("walker::Params: r = -0.1") != std::string::npos);
  CHECK_THROWS_AS(build_world(negative_radius), std::invalid_argument);

  Params massless = nominal();
  massless.m2 = 0.0;
  CHECK(validation_error(massless).find("m2 = 0") != std::string::npos);

  Params undefined_length = nominal();
  undefined_length.l = std::nan("");
  CHECK(validation_error(undefined_length).find("l = nan") != std::string::npos);

  Params huge_foot = nominal();
  huge_foot.r = 1.5;
  CHECK(validation_error(huge_foot).find("r = 1.5") != std::string::npos);

  Params cliff = nominal();
  cliff.alpha = 2.0;
  CHECK(validation_error(cliff).find("alpha = 2") != std::string::npos);

  Params unphysical_inertia = nominal();
  unphysical_inertia.Iyz = 0.1;  // the yz block is no longer positive definite
  CHECK(validation_error(unphysical_inertia).find("Iyz") != std::string::npos);

  Params bouncy = nominal();
  bouncy.restitution = 1.5;
  CHECK(validation_error(bouncy).find("restitution = 1.5") != std::string::npos);

  Params bad_contact = nominal();
  bad_contact.contact.friction_edges = 2;
  CHECK(validation_error(bad_contact).find("contact: ContactSettings: friction_edges") != std::string::npos);
}

TEST_CASE("walker: the published inertia breaks the triangle inequality only until it is padded") {
  const Params params = nominal();
  Matrix3 published = left_leg_inertia(params);
  published.diagonal().array() -= inertia_diagonal_padding;
  CHECK_THROWS_AS(validate_rotational_inertia(published, "published"), std::invalid_argument);
  CHECK_NOTHROW(validate_rotational_inertia(left_leg_inertia(params), "padded"));
}

TEST_CASE("walker: each leg's mass, centre of mass and inertia match the params") {
  Params params = nominal();  // asymmetric on purpose, so that a swapped or unmirrored field shows
  params.m1 = 1.1;
  params.m2 = 0.9;
  params.xcm = 0.02;
  params.l = 1.05;
  const World world = build_world(params);
  const Model& model = world.model();
  const SpatialInertia& left = model.bodies[model.body_index(left_leg_name)].inertia;
  const SpatialInertia& right = model.bodies[model.body_index(right_leg_name)].inertia;

  CHECK(left.mass() == doctest::Approx(params.m1));
  CHECK(right.mass() == doctest::Approx(params.m2));
  // The left body frame is the left leg frame; the right body frame sits on the hinge, l above its disk centre.
  CHECK((left.com() - Vector3(params.xcm, params.ycm, params.zcm)).norm() < 1e-12);
  CHECK((right.com() - Vector3(params.xcm, -params.ycm, params.zcm - params.l)).norm() < 1e-12);

  Matrix3 left_tensor;
  left_tensor << params.Ixx, params.Ixy, params.Ixz, params.Ixy, params.Iyy, params.Iyz, params.Ixz, params.Iyz, params.Izz;
  Matrix3 right_tensor = left_tensor;
  right_tensor(0, 1) = right_tensor(1, 0) = -params.Ixy;
  right_tensor(1, 2) = right_tensor(2, 1) = -params.Iyz;
  const Matrix3 padding = inertia_diagonal_padding * Matrix3::Identity();
  CHECK((left.inertia_about_com() - left_tensor - padding).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((right.inertia_about_com() - right_tensor - padding).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(model.total_mass() == doctest::Approx(params.m1 + params.m2));
  CHECK((model.gravity - Vector3(std::sin(params.alpha), 0.0, -std::cos(params.alpha))).norm() < 1e-15);
}

TEST_CASE("walker: gait states survive the round trip through the engine State for either stance leg") {
  const Params params = nominal();
  for (const Leg stance : {Leg::left, Leg::right}) {
    CAPTURE(to_string(stance));
    const State state = make_state(params, reference_fixed_point, stance, Vector3(0.3, -0.2, 0.0));
    const GaitState back = gait_state(params, state, stance);
    CHECK((back.vector() - reference_fixed_point.vector()).cwiseAbs().maxCoeff() < 1e-12);
    // The stance foot touches the ramp where asked, and after a heel strike so does the other.
    const Posture now = posture(params, state);
    CHECK((now.foot(stance) - Vector3(0.3, -0.2, 0.0)).norm() < 1e-12);
    CHECK(std::abs(now.foot(other(stance)).z()) < 1e-4);
    CHECK(now.hip_height == doctest::Approx(reference_hip_height).epsilon(1e-3));
    // Mirroring flips yaw and roll in the world.
    const double mirror_sign = stance == Leg::left ? 1.0 : -1.0;
    CHECK(now.yaw == doctest::Approx(mirror_sign * reference_fixed_point.yaw));
    CHECK(now.roll == doctest::Approx(mirror_sign * reference_fixed_point.roll));
    // The per-step fall check and clearance read the same numbers, bit for bit.
    const Balance upright = balance(params, state);
    CHECK(upright.roll == now.roll);
    CHECK(upright.hip_height == now.hip_height);
    for (const Leg leg : {Leg::left, Leg::right}) CHECK(foot_height(params, state, leg) == now.foot(leg).z());
  }
}

TEST_CASE("walker: the stance foot rolls without slip and its contact is where the engine finds it") {
  const Params params = nominal();
  const World world = build_world(params);
  const State state = make_state(params, reference_fixed_point, Leg::right);
  Data data(world.model());
  forward_kinematics(world.model(), data, state.q, state.v);
  const int right = world.model().body_index(right_leg_name);
  const Vector3 contact = posture(params, state).right_foot;
  const Vector3 contact_velocity = point_velocity(world.model(), data, right, data.X_world[right].apply_inverse(contact));
  CHECK(contact_velocity.norm() < 1e-12);

  TimeStepper<> stepper(world);
  State stepped = state;
  Unactuated passive;
  REQUIRE(stepper.step(passive, stepped, 0.0, time_step) == StepStatus::ok);
  bool found = false;
  for (const contact::ContactConstraint& point : stepper.contact_problem().contacts()) {
    if (point.body_a == right || point.body_b == right) {
      found = true;
      CHECK((point.position - contact).norm() < 1e-14);  // measured: 1.4e-16
    }
  }
  CHECK(found);
}

TEST_CASE("walker: the gait tracker tells heel strikes from scuffs") {
  const Params params = nominal();
  const World world = build_world(params);
  const auto& collision = world.collision();
  GaitTracker tracker(world, params, Leg::left);
  State state = make_state(params, reference_fixed_point, Leg::left);
  Eigen::VectorXd tau = Eigen::VectorXd::Ones(world.model().nv);
  auto right_foot_event = [&](contact::ContactEventKind kind, double time) {
    contact::ContactEvent event;
    event.time = time;
    event.kind = kind;
    event.geom_a = collision.geom_index(right_foot_name);
    event.geom_b = collision.geom_index(ramp_name);
    return event;
  };

  state.q(hip_angle_index) = 0.01;  // mid-swing: the right foot scuffs
  tracker(state, 0.4, tau);
  CHECK(tau.isZero());
  tracker.on_contact_event(right_foot_event(contact::ContactEventKind::begin, 0.4));
  tracker.on_contact_event(right_foot_event(contact::ContactEventKind::end, 0.41));
  CHECK(tracker.scuff_count() == 1);
  CHECK(tracker.heel_strike_count() == 0);
  CHECK(tracker.stance() == Leg::left);

  state.q(hip_angle_index) = -0.26;  // the right foot leads: a heel strike
  tracker(state, 1.02, tau);
  tracker.on_contact_event(right_foot_event(contact::ContactEventKind::begin, 1.02));
  CHECK(tracker.heel_strike_count() == 1);
  CHECK(tracker.stance() == Leg::right);
  CHECK(tracker.last_heel_strike().leg == Leg::right);
  CHECK(tracker.last_heel_strike().time == 1.02);
  CHECK(tracker.state_before_last_heel_strike().q(hip_angle_index) == -0.26);
}

TEST_CASE("walker: the stride map's fixed point is stable and has the reference gait") {
  const FixedPoint& fixed_point = nominal_fixed_point();
  CAPTURE(fixed_point.failure);
  REQUIRE(fixed_point.converged);
  CHECK(fixed_point.residual < 1e-8);
  CHECK(fixed_point.stable);
  const Eigen::Matrix<double, 8, 1> moduli = fixed_point.eigenvalue_moduli();
  CAPTURE(moduli.transpose());
  CHECK(moduli.maxCoeff() < 1.0);
  CHECK(moduli.minCoeff() < 1e-3);  // both feet touch after a heel strike: one direction is lost
  // Near the reference's fixed point and its slowest modes (moduli 0.885, 0.843).
  CHECK((fixed_point.state.vector() - reference_fixed_point.vector()).cwiseAbs().maxCoeff() < 0.01);
  CHECK(moduli(0) == doctest::Approx(0.885).epsilon(0.05));
  CHECK(moduli(2) == doctest::Approx(0.843).epsilon(0.05));

  const Stride& stride = fixed_point.stride;
  REQUIRE(stride.completed());
  CHECK(relative_error(stride.period, reference_period) < 0.03);
  CHECK(relative_error(stride.step_length, reference_step_length) < 0.03);
  CHECK(relative_error(stride.hip_height, reference_hip_height) < 0.03);
  CHECK(stride.foot_spacing == doctest::Approx(0.389).epsilon(0.03));
  CHECK(stride.swing_clearance > 0.0);
  CHECK(stride.swing_clearance < 0.01);  // about 0.003: the foot barely clears the ramp
  CHECK(stride.scuffs == 0);
}

TEST_CASE("walker: from its fixed point the nominal walker walks 20 steps without falling") {
  const Params params = nominal();
  const World world = build_world(params);
  const FixedPoint& fixed_point = nominal_fixed_point();
  REQUIRE(fixed_point.converged);
  WalkOptions options;
  options.duration = 30.0;
  options.max_heel_strikes = 20;
  const WalkResult result = walk(world, params, make_state(params, fixed_point.state, Leg::left), Leg::left, options);
  CHECK(result.outcome == WalkOutcome::walking);
  REQUIRE(result.heel_strikes.size() == 20);
  CHECK(result.scuffs == 0);
  CHECK(result.max_abs_roll < 0.03);  // stance roll stays within about +-0.022 rad
  for (std::size_t k = 1; k < result.heel_strikes.size(); ++k) {
    const HeelStrike& previous = result.heel_strikes[k - 1];
    const HeelStrike& strike = result.heel_strikes[k];
    CAPTURE(k);
    CHECK(strike.leg == other(previous.leg));
    CHECK(relative_error(strike.time - previous.time, reference_period) < 0.03);
    CHECK(relative_error(strike.point.x() - previous.point.x(), reference_step_length) < 0.03);
    CHECK(std::abs(strike.yaw) == doctest::Approx(0.10).epsilon(0.1));  // yaw alternates, about +-0.10
    CHECK(strike.yaw * previous.yaw < 0.0);
  }
}

TEST_CASE("walker: a walker rolled 0.02 rad off its fixed point falls within a few steps") {
  const Params params = nominal();
  const World world = build_world(params);
  for (const double roll_offset : {-0.02, 0.02}) {
    CAPTURE(roll_offset);
    GaitState start = nominal_fixed_point().state;
    start.roll += roll_offset;
    WalkOptions options;
    options.duration = 10.0;
    const WalkResult result = walk(world, params, make_state(params, start, Leg::left), Leg::left, options);
    CHECK(result.outcome == WalkOutcome::fell);
    CHECK(result.heel_strikes.size() <= 5);
    CHECK(result.min_hip_height < options.fall.min_hip_height);
  }
}

TEST_CASE("walker: a stride with heel strike steps allocates nothing") {
  const Params params = nominal();
  const World world = build_world(params);
  TimeStepper<> stepper(world);
  GaitTracker tracker(world, params, Leg::left);
  State state = make_state(params, nominal_fixed_point().state, Leg::left);
  const int steps = static_cast<int>(1.5 * reference_period / time_step);
  const test::AllocationCounter allocations;
  for (int k = 0; k < steps; ++k) stepper.step(tracker, state, k * time_step, time_step);
  CHECK(allocations.count() == 0);
  CHECK(tracker.heel_strike_count() == 1);
}

TEST_CASE("walker: the nominal cycle is found from the published near-periodic state") {
  // The published state just after a heel strike misses periodicity by about 0.05 (robots.md).
  GaitState published{0.098668, -0.0092486, -0.160166, 3.43583 - std::numbers::pi, -0.13221, -0.019910, 0.47124, -0.39256};
  const FixedPoint cycle = find_fixed_point(nominal(), published);
  REQUIRE(cycle.converged);
  CHECK(cycle.residual < 1e-8);
  CHECK(cycle.stable);
  CHECK(relative_error(cycle.stride.period, reference_period) < 0.03);
  CHECK(relative_error(cycle.stride.step_length, reference_step_length) < 0.03);
  CHECK(relative_error(cycle.stride.hip_height, reference_hip_height) < 0.03);
}

namespace {
constexpr auto walker_spread = distributions(field<&Params::m1>("m1", normal_relative(0.05)), field<&Params::alpha>("alpha", normal_relative(0.05)));
using WalkerParticle = Particle<WalkerModel, decltype(walker_spread), PassiveController>;
}  // namespace

TEST_CASE("walker particles: the nominal walker walks 30 time units, a doubled slope falls at a time") {
  ParticleOptions options;
  options.duration = 30.0;
  options.time_step = time_step;
  options.nominal_first = true;
  const Trace nominal_trace = WalkerParticle(walker_spread, nominal(), options).run(1, 0);
  CHECK(nominal_trace.outcome == Outcome::success);
  CHECK(nominal_trace.end_time == doctest::Approx(30.0));
  // On its limit cycle it walks one step length per period down the ramp; the feet's midpoint,
  // which the metric reads, lags that by up to a step depending on the phase at either end.
  // Measured: 7.401 l against 7.511 l.
  const Stride& stride = nominal_fixed_point().stride;
  const double expected_distance = options.duration / stride.period * stride.step_length;
  CHECK(std::abs(*nominal_trace.metric("distance_down_ramp") - expected_distance) < stride.step_length);
  Params steep = nominal();
  steep.alpha *= 2.0;
  const Trace steep_trace = WalkerParticle(walker_spread, steep, options).run(1, 0);
  CHECK(steep_trace.outcome == Outcome::failure);
  CHECK(steep_trace.outcome_detail.find("fell") != std::string::npos);
  CHECK(steep_trace.end_time > 0.0);
  CHECK(steep_trace.end_time < 30.0);
  ParticleOptions other_step = options;
  other_step.time_step = 2e-3;
  CHECK_THROWS_WITH_AS(WalkerParticle(walker_spread, nominal(), other_step),
                       doctest::Contains("time_step = 0.002, but the model is discretised at its time_step = 0.001"), std::invalid_argument);
}

TEST_CASE("walker particles: a short run is bit-identical on 1 and 2 threads") {
  ParticleOptions options;
  options.duration = 3.0;
  options.time_step = time_step;
  const Ensemble<WalkerParticle> ensemble(WalkerParticle(walker_spread, nominal(), options), 6, 21);
  const std::vector<Trace> one = ensemble.run({.threads = 1});
  const std::vector<Trace> two = ensemble.run({.threads = 2});
  REQUIRE(one.size() == two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    CHECK(one[i].events.size() > 0);
    CHECK(test::first_trace_difference(one[i], two[i]) == "");
  }
}

TEST_CASE("walker particles: perturbed inertias are moved onto physical tensors") {
  Params thin = nominal();
  thin.Ixx *= 0.9;  // breaks the triangle inequality of the near line mass
  CHECK_THROWS_AS(validate_rotational_inertia(left_leg_inertia(thin), "leg"), std::invalid_argument);
  const Params fixed = with_physical_inertia(thin);
  CHECK_NOTHROW(validate_rotational_inertia(left_leg_inertia(fixed), "leg"));
  CHECK(std::abs(fixed.Ixx - thin.Ixx) < 0.02);
  const Params already = with_physical_inertia(nominal());
  CHECK(already.Ixx == nominal().Ixx);
  CHECK(already.Iyz == nominal().Iyz);
}

TEST_CASE("walker: legs of unequal mass walk from their two-stride cycle, not from a mirrored one-stride one") {
  // With m1 != m2 the walker is not mirror-symmetric: its gait repeats every two steps. Legs
  // 1 % apart in mass still have a stable cycle (measured: moduli up to 0.82 per cycle, periods
  // 1.031 and 1.010); a few percent apart they have none.
  Params params = nominal();
  params.m1 = 1.005;
  params.m2 = 0.995;
  const World world = build_world(params);
  WalkOptions options;
  options.duration = 30.0;
  options.max_heel_strikes = 20;

  const FixedPoint cycle = find_fixed_point(params);
  CAPTURE(cycle.failure);
  CHECK(cycle.strides_per_cycle == 2);
  REQUIRE(cycle.converged);
  CHECK(cycle.residual < 1e-8);
  CHECK(cycle.stable);
  REQUIRE(cycle.second_stride.completed());
  // The two steps differ: the heavier left leg swings differently from the lighter right one.
  CHECK(std::abs(cycle.stride.period - cycle.second_stride.period) > 1e-4);
  const WalkResult walked = walk(world, params, make_state(params, cycle.state, Leg::left), Leg::left, options);
  CHECK(walked.outcome == WalkOutcome::walking);
  CHECK(walked.heel_strikes.size() == 20);

  // The fixed point of the mirrored one-stride map is no gait of this walker (it falls after
  // about five steps).
  FixedPointOptions one_stride;
  one_stride.strides_per_cycle = 1;
  const FixedPoint mirrored = find_fixed_point(params, reference_fixed_point, one_stride);
  CAPTURE(mirrored.failure);
  REQUIRE(mirrored.converged);
  const WalkResult fell = walk(world, params, make_state(params, mirrored.state, Leg::left), Leg::left, options);
  CHECK(fell.outcome == WalkOutcome::fell);
  CHECK_THROWS_WITH_AS(CycleMap(params, 3), doctest::Contains("strides must be 1 or 2"), std::invalid_argument);
}

}  // namespace test_walker

namespace test_walker {

TEST_CASE("walker: the nominal cycle's linearisation in the parameters guesses a perturbed walker's cycle") {
  // Independent oracle: the perturbed walker's own cycle, found by the plain search from the
  // nominal state. Measured: the prediction is 0.092 of x0's distance from it (1.46e-2 against
  // 0.158), and the search from it, started with the nominal Jacobian, takes 50 strides instead
  // of 68 to reach the same cycle (1.4e-9 apart).
  const CyclePrediction prediction(nominal());
  REQUIRE(prediction.valid());
  Params params = nominal();
  params.m1 = 1.005;
  params.m2 = 0.995;
  params.alpha *= 1.005;
  params.zcm *= 0.995;
  const FixedPoint plain = find_fixed_point(params);
  REQUIRE(plain.converged);
  const GaitState guess = prediction.guess(params);
  const double nominal_distance = (prediction.fixed_point().vector() - plain.state.vector()).cwiseAbs().maxCoeff();
  const double guess_distance = (guess.vector() - plain.state.vector()).cwiseAbs().maxCoeff();
  CAPTURE(nominal_distance);
  CAPTURE(guess_distance);
  CHECK(guess_distance < 0.2 * nominal_distance);

  const FixedPoint predicted = prediction.search(params);
  CAPTURE(predicted.failure);
  REQUIRE(predicted.converged);
  CHECK((predicted.state.vector() - plain.state.vector()).cwiseAbs().maxCoeff() < 1e-7);
  CHECK(predicted.strides_simulated < plain.strides_simulated);
  // The nominal walker itself is predicted at its own cycle.
  CHECK((prediction.guess(nominal()).vector() - prediction.fixed_point().vector()).cwiseAbs().maxCoeff() == 0.0);
}

}  // namespace test_walker
