// The particle layer: control lag and jitter measured on a plant with a closed-form response,
// sensor noise statistics, failure predicates, numerical failures, and bit-identical traces
// across thread counts, shards and resumed runs.

#include "allocation_counter.hpp"

#include <partrace/multibody/model_builder.hpp>
#include <partrace/particle.hpp>
#include <partrace/sampling.hpp>
#include <partrace/sim/free_body.hpp>

#include "fixtures/trace_equality.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace test_particle {

using namespace partrace;

namespace {

// A 1 kg block on a frictionless rail along x (no gravity along it), started at rest.
struct Slider {
  struct Params {
    double mass = 1.0;            ///< kg
    double initial_velocity = 0;  ///< m/s; NaN makes the state non-finite (a planted failure)
    double fail_beyond = 1e9;     ///< m: the task fails when the block passes this position
  };
  static World build_world(const Params& params) {
    ModelBuilder builder;
    builder.add_body("block", "world", JointSpec::prismatic("rail", Vector3::UnitX()), point_mass(params.mass, Vector3::Zero()));
    Model model = builder.build();
    geometry::CollisionModel collision(model);
    return World(std::move(model), std::move(collision));
  }
  static State initial_state(const Params& params, const World& world) {
    State state = State::neutral(world.model());
    state.v(0) = params.initial_velocity;
    return state;
  }
  static std::vector<std::string> channel_names() { return {"position", "velocity"}; }
  static void record(const World&, const State& x, double, std::span<double> channels) {
    channels[0] = x.q(0);
    channels[1] = x.v(0);
  }
  static std::optional<std::string> failure(const World&, const State& x, double) {
    if (x.q(0) > 0.05 && x.q(0) > fail_threshold(x)) return "passed the end of the rail";
    return std::nullopt;
  }
  // The threshold travels in the state's velocity sign only for this test; a real model would keep it in Params.
  static double fail_threshold(const State&) { return threshold; }
  static inline double threshold = 1e9;
  static std::vector<NamedValue> metrics(const World&, const State& x, double) {
    return {{"final_position", x.q(0)}, {"final_velocity", x.v(0)}};
  }
};

// Pushes with 1 N from its 10th iteration (t = 0.1 s) on, at 100 Hz.
struct StepPusher {
  explicit StepPusher(const Slider::Params&) {}
  double period() const { return 0.01; }
  void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
    command(0) = readings.time >= 0.1 - 1e-9 ? 1.0 : 0.0;
  }
};

// Holds the block at the origin by PD on its noisy, lagged encoder.
struct Holder {
  explicit Holder(const Slider::Params& nominal) : mass(nominal.mass) {}
  double mass;
  double period() const { return 0.005; }
  void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
    command(0) = -mass * (40.0 * readings.joint_position(0) + 12.0 * readings.joint_velocity(0));
  }
};

constexpr auto no_uncertainty = distributions();
constexpr auto slider_uncertainty = distributions(field<&Slider::Params::mass>("mass", normal_relative(0.1)),
                                                  field<&Slider::Params::initial_velocity>("initial_velocity", uniform(-0.2, 0.2)));

void check_identical(const Trace& a, const Trace& b) { CHECK(test::first_trace_difference(a, b) == ""); }

}  // namespace

TEST_CASE("a command reaches the plant after the lag plus a jitter re-drawn every iteration") {
  using P = Particle<Slider, decltype(no_uncertainty), StepPusher>;
  ParticleOptions options;
  options.duration = 0.5;
  options.control_lag = {0.013, 0.0};
  const P exact(no_uncertainty, Slider::Params{}, options);
  // v(T) = (F / m) (T - t_on) for a unit force switched on at t_on (exact for semi-implicit
  // Euler, whose velocity update is exact under a constant force): invert for t_on.
  auto switch_on_time = [&](const Trace& trace, double mass) { return options.duration - mass * *trace.metric("final_velocity"); };
  CHECK(switch_on_time(exact.run(1, 0), 1.0) == doctest::Approx(0.113).epsilon(1e-6));
  options.control_lag = {0.02, 0.004};
  const P jittered(no_uncertainty, Slider::Params{}, options);
  double earliest = 1.0;
  double latest = 0.0;
  for (std::size_t i = 0; i < 40; ++i) {
    const double t_on = switch_on_time(jittered.run(7, i), 1.0);
    earliest = std::min(earliest, t_on);
    latest = std::max(latest, t_on);
  }
  CHECK(earliest >= 0.12 - 0.004 - 1e-6);
  CHECK(latest <= 0.12 + 0.004 + 1e-6);
  CHECK(latest - earliest > 0.004);  // the jitter is really drawn: 40 draws span most of its 8 ms range
}

TEST_CASE("the command pipeline delays, orders and never overtakes") {
  CommandPipeline pipeline(1, 4);
  sampling::RandomStream stream(1, 0, sampling::StreamId::control_jitter);
  Eigen::VectorXd command(1);
  command << 1.0;
  CHECK(pipeline.push(command, 0.0, {0.05, 0.0}, stream) == doctest::Approx(0.05));
  command << 2.0;
  // A shorter lag would land before the first command; it waits for it instead.
  CHECK(pipeline.push(command, 0.01, {0.01, 0.0}, stream) == doctest::Approx(0.05));
  pipeline.release(0.049);
  CHECK(pipeline.active()(0) == 0.0);
  pipeline.release(0.05);
  CHECK(pipeline.active()(0) == 2.0);
  CHECK(std::isinf(pipeline.next_release()));
  for (int i = 0; i < 4; ++i) pipeline.push(command, 1.0, {1.0, 0.0}, stream);
  CHECK_THROWS_AS(pipeline.push(command, 1.0, {1.0, 0.0}, stream), std::length_error);
}

TEST_CASE("sensor noise has the configured spread and a lagged, noisy PD still holds the block") {
  using P = Particle<Slider, decltype(slider_uncertainty), Holder>;
  ParticleOptions options;
  options.duration = 2.0;
  options.sensor_noise.joint_position = 1e-3;
  options.control_lag = {0.01, 0.002};
  const P particle(slider_uncertainty, Slider::Params{}, options);
  const Trace trace = particle.run(3, 5);
  CHECK(trace.outcome == Outcome::success);
  CHECK(trace.wall_time > 0.0);
  CHECK(trace.wall_time < 60.0);
  CHECK(std::abs(*trace.metric("final_position")) < 0.01);
  // The encoder noise: read the same state many times.
  const World world = Slider::build_world({});
  SensorSuite sensors(world, {.joint_position = 0.01, .joint_velocity = 0.1});
  sampling::RandomStream noise(1, 2, sampling::StreamId::sensor_noise);
  const State state = State::neutral(world.model());
  double sum = 0.0, sum_squares = 0.0;
  const int reads = 20000;
  for (int i = 0; i < reads; ++i) {
    const double value = sensors.read(world, state, 0.001 * i, 0.001, [](int) { return 0.0; }, noise).joint_position(0);
    sum += value;
    sum_squares += value * value;
  }
  const double mean = sum / reads;
  const double sigma = std::sqrt(sum_squares / reads - mean * mean);
  CHECK(std::abs(mean) < 5.0 * 0.01 / std::sqrt(reads));
  CHECK(sigma == doctest::Approx(0.01).epsilon(0.03));
}

TEST_CASE("a failure predicate ends the trace early and records the time") {
  using P = Particle<Slider, decltype(no_uncertainty), StepPusher>;
  ParticleOptions options;
  options.duration = 2.0;
  Slider::threshold = 0.125;  // reached 0.5 s after the push begins: x = t^2 / 2
  const P particle(no_uncertainty, Slider::Params{}, options);
  const Trace trace = particle.run(1, 0);
  Slider::threshold = 1e9;
  CHECK(trace.outcome == Outcome::failure);
  CHECK(trace.outcome_detail == "passed the end of the rail");
  CHECK(trace.end_time == doctest::Approx(0.6).epsilon(0.01));
  CHECK(trace.telemetry.times.back() <= trace.end_time);
}

namespace {

// The slider whose failures are classed by how fast the block passed the end, read from the
// finished trace's metrics, as a model's failure_class reads a whole record.
struct ClassedSlider : Slider {
  static std::optional<std::string> failure_class(const Params& nominal, const Trace& trace) {
    const std::optional<double> speed = trace.metric("final_velocity");
    if (!speed) return std::nullopt;
    return *speed * nominal.mass > 0.4 ? "overrun" : "creep";  // momentum, kg m/s
  }
};

}  // namespace

TEST_CASE("a model's failure class leads the outcome detail of a failed trace, and only of a failed one") {
  using P = Particle<ClassedSlider, decltype(no_uncertainty), StepPusher>;
  ParticleOptions options;
  options.duration = 2.0;
  Slider::threshold = 0.125;  // passed 0.5 s after the 1 N push on 1 kg begins, at 0.5 m/s
  const Trace failed = P(no_uncertainty, Slider::Params{}, options).run(1, 0);
  Slider::threshold = 1e9;
  CHECK(failed.outcome == Outcome::failure);
  CHECK(failed.outcome_detail == "overrun: passed the end of the rail");
  options.duration = 0.3;
  const Trace succeeded = P(no_uncertainty, Slider::Params{}, options).run(1, 0);
  CHECK(succeeded.outcome == Outcome::success);
  CHECK(succeeded.outcome_detail.empty());
}

TEST_CASE("a particle whose state goes non-finite is a numerical failure while the others complete") {
  constexpr auto uncertainty = distributions(field<&Slider::Params::initial_velocity>("initial_velocity", uniform(-1.0, 1.0)));
  struct NanAbove {
    explicit NanAbove(const Slider::Params&) {}
    double period() const { return 0.01; }
    void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
      command(0) = readings.joint_velocity(0) > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    }
  };
  using P = Particle<Slider, decltype(uncertainty), NanAbove>;
  ParticleOptions options;
  options.duration = 0.2;
  const Ensemble<P> ensemble(P(uncertainty, Slider::Params{}, options), 40, 11);
  const std::vector<Trace> traces = ensemble.run({.threads = 2});
  int failed = 0;
  for (const Trace& trace : traces) {
    const bool fast = *trace.parameter("initial_velocity") > 0.5;
    CHECK(trace.outcome == (fast ? Outcome::numerical_failure : Outcome::success));
    if (fast) {
      ++failed;
      CHECK(trace.outcome_detail.find("non_finite_state") != std::string::npos);
    } else {
      CHECK(trace.end_time == doctest::Approx(0.2));
    }
  }
  CHECK(failed > 0);
  CHECK(failed < 40);
}

TEST_CASE("traces are bit-identical for 1 and 2 threads, for shards and for a resumed run") {
  using P = Particle<Slider, decltype(slider_uncertainty), Holder>;
  ParticleOptions options;
  options.duration = 0.5;
  options.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2};
  options.control_lag = {0.004, 0.002};
  Ensemble<P> ensemble(5);
  ensemble.add_group("slow", 6, P(slider_uncertainty, Slider::Params{}, options));
  options.control_lag = {0.008, 0.002};
  ensemble.add_group("laggy", 5, P(slider_uncertainty, Slider::Params{.mass = 2.0}, options));
  const std::vector<Trace> serial = ensemble.run({.threads = 1});
  const std::vector<Trace> parallel = ensemble.run({.threads = 2});
  REQUIRE(serial.size() == 11);
  REQUIRE(parallel.size() == 11);
  for (std::size_t i = 0; i < serial.size(); ++i) check_identical(serial[i], parallel[i]);
  CHECK(serial[7].group == 1);
  CHECK(serial[7].group_name == "laggy");
  // Two shards together are the whole run.
  std::vector<Trace> shards = ensemble.run({.threads = 2, .shard = {0, 2}});
  for (Trace& trace : ensemble.run({.threads = 1, .shard = {1, 2}})) shards.push_back(std::move(trace));
  std::sort(shards.begin(), shards.end(), [](const Trace& a, const Trace& b) { return a.index < b.index; });
  REQUIRE(shards.size() == 11);
  for (std::size_t i = 0; i < shards.size(); ++i) check_identical(serial[i], shards[i]);
  // A resumed run computes only what is missing, and the same bits.
  int delivered = 0;
  const std::vector<Trace> resumed = ensemble.run({.threads = 2, .finished = {0, 1, 2, 3, 9}, .on_finished = [&](const Trace&) { ++delivered; }});
  CHECK(delivered == 6);
  for (const Trace& trace : resumed) check_identical(serial[trace.index], trace);
  // Different seeds give different particles.
  Ensemble<P> other(6);
  other.add_group("slow", 6, P(slider_uncertainty, Slider::Params{}, options));
  CHECK(other.run_one(0).parameters[0].value != serial[0].parameters[0].value);
}

TEST_CASE("particle 0 can be the nominal robot, and sampled parameters are recorded") {
  using P = Particle<Slider, decltype(slider_uncertainty), Holder>;
  ParticleOptions options;
  options.duration = 0.05;
  options.nominal_first = true;
  const P particle(slider_uncertainty, Slider::Params{.mass = 1.5}, options);
  const Trace nominal = particle.run(9, 0);
  CHECK(*nominal.parameter("mass") == 1.5);
  CHECK(*nominal.parameter("initial_velocity") == 0.0);
  const Trace sampled = particle.run(9, 1);
  CHECK(*sampled.parameter("mass") != 1.5);
  CHECK(std::abs(*sampled.parameter("mass") - 1.5) <= 3 * 0.15 + 1e-12);
}

TEST_CASE("a particle replays with given true parameters: its own give the same bits, changed ones the new physics") {
  using P = Particle<Slider, decltype(slider_uncertainty), StepPusher>;
  ParticleOptions options;
  options.duration = 0.5;
  options.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2};
  const P particle(slider_uncertainty, Slider::Params{}, options);
  const Trace sampled = particle.run(3, 4);
  check_identical(particle.run(particle.true_parameters(3, 4), 3, 4), sampled);
  // A 4 kg block moving at 0.1 m/s, pushed with 1 N from t = 0.1 s: x(0.5) = 0.1 * 0.5 + 0.5 *
  // (1 / 4) * 0.4^2 = 0.07 m (semi-implicit Euler at 1 ms is within 1e-3 m of it).
  Slider::Params changed = particle.true_parameters(3, 4);
  changed.mass = 4.0;
  changed.initial_velocity = 0.1;
  const Trace replayed = particle.run(changed, 3, 4);
  CHECK(*replayed.parameter("mass") == 4.0);
  CHECK(*replayed.metric("final_position") == doctest::Approx(0.07).epsilon(1e-3 / 0.07));
  CHECK(replayed.index == 4);
}

TEST_CASE("bad ensemble input is refused before anything runs") {
  using P = Particle<Slider, decltype(slider_uncertainty), Holder>;
  ParticleOptions options;
  Ensemble<P> ensemble(1);
  CHECK_THROWS_WITH_AS(ensemble.run(), doctest::Contains("no groups"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(ensemble.add_group("g", 0, P(slider_uncertainty, Slider::Params{}, options)), doctest::Contains("zero particles"),
                       std::invalid_argument);
  ensemble.add_group("g", 2, P(slider_uncertainty, Slider::Params{}, options));
  CHECK_THROWS_WITH_AS(ensemble.add_group("g", 2, P(slider_uncertainty, Slider::Params{}, options)), doctest::Contains("twice"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(ensemble.run({.threads = 0}), doctest::Contains("threads"), std::invalid_argument);
  options.duration = -1.0;
  CHECK_THROWS_WITH_AS(P(slider_uncertainty, Slider::Params{}, options), doctest::Contains("duration"), std::invalid_argument);
  options = {};
  options.control_lag.jitter = -0.1;
  CHECK_THROWS_WITH_AS(P(slider_uncertainty, Slider::Params{}, options), doctest::Contains("jitter"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(ensemble.run({.shard = {3, 2}}), doctest::Contains("shard 3/2"), std::invalid_argument);
  // A lag of 0.2 s at Holder's 5 ms period has 42 commands in flight: 16 cannot hold them.
  options = {};
  options.control_lag = {0.2, 0.0};
  options.command_capacity = 16;
  CHECK_THROWS_WITH_AS(P(slider_uncertainty, Slider::Params{}, options), doctest::Contains("raise it to at least 42"),
                       std::invalid_argument);
  options.command_capacity = 42;
  CHECK(P(slider_uncertainty, Slider::Params{}, options).run(1, 0).outcome == Outcome::success);
  Slider::Params massless;
  massless.mass = 0.0;
  CHECK_THROWS_AS(P(slider_uncertainty, massless, ParticleOptions{}), std::invalid_argument);
}

namespace {
// The slider with its channels named where they are written; and one that swaps two after 0.1 s.
struct NamedSlider : Slider {
  static void record(const World&, const State& x, double, TelemetryChannels& channels) {
    channels.add("position", x.q(0));  // m
    channels.add("velocity", x.v(0));  // m/s
  }
};
struct SwappingSlider : Slider {
  static void record(const World&, const State& x, double time, TelemetryChannels& channels) {
    if (time > 0.1) channels.add("velocity", x.v(0));
    channels.add("position", x.q(0));
    if (time <= 0.1) channels.add("velocity", x.v(0));
  }
};
}  // namespace

TEST_CASE("telemetry named where it is written gives the traces of a name list, and a change of order stops the run") {
  ParticleOptions options;
  options.duration = 0.3;
  const Trace listed = Particle<Slider, decltype(slider_uncertainty), StepPusher>(slider_uncertainty, {}, options).run(3, 1);
  const Trace named = Particle<NamedSlider, decltype(slider_uncertainty), StepPusher>(slider_uncertainty, {}, options).run(3, 1);
  CHECK(named.telemetry.channel_names == std::vector<std::string>{"position", "velocity"});
  CHECK(named.telemetry.sample_count() > 20);
  CHECK(test::first_trace_difference(listed, named) == "");
  using Swapping = Particle<SwappingSlider, decltype(slider_uncertainty), StepPusher>;
  CHECK_THROWS_WITH_AS(Swapping(slider_uncertainty, {}, options).run(3, 1),
                       doctest::Contains("channel 'velocity' added where 'position' was declared"), std::logic_error);
}

namespace {
// The Slider with its hooks reading the block through the particle's kinematics, in each form.
struct KinematicSlider : Slider {
  static void record(const Params&, const World&, const Kinematics& x, double, std::span<double> channels) {
    channels[0] = x.pose("block").translation.x();
    channels[1] = x.point_velocity(0, Vector3::Zero()).x();
  }
  static std::optional<std::string> failure(const World&, const Kinematics& x, double time) {
    return Slider::failure(x.world(), x.state(), time);
  }
  static std::vector<NamedValue> metrics(const Params&, const World&, const Kinematics& x, double) {
    return {{"final_position", x.point_position(0, Vector3::Zero()).x()}, {"final_velocity", x.data().velocity[0].tail<3>().x()}};
  }
};
}  // namespace

TEST_CASE("hooks reading body poses through the particle's kinematics give the bits of hooks reading the state") {
  ParticleOptions options;
  options.duration = 0.3;
  const Trace from_state = Particle<Slider, decltype(slider_uncertainty), StepPusher>(slider_uncertainty, {}, options).run(3, 1);
  const Trace from_kinematics = Particle<KinematicSlider, decltype(slider_uncertainty), StepPusher>(slider_uncertainty, {}, options).run(3, 1);
  REQUIRE(from_state.telemetry.sample_count() > 20);
  CHECK(from_state.telemetry.values.back() != 0.0);  // the block moves: the channels are not trivially equal
  CHECK(test::first_trace_difference(from_state, from_kinematics) == "");
}

namespace {
// A controller with a programming error: it writes past the command's end.
struct OutOfRangeController {
  explicit OutOfRangeController(const Slider::Params&) {}
  double period() const { return 0.01; }
  void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd> command) {
    if (command.size() < 2) throw std::out_of_range("command has " + std::to_string(command.size()) + " entries, wrote entry 1");
  }
};
}  // namespace

TEST_CASE("a programming error in a particle stops the ensemble naming the particle, it is no numerical failure") {
  using P = Particle<Slider, decltype(no_uncertainty), OutOfRangeController>;
  ParticleOptions options;
  options.duration = 0.1;
  Ensemble<P> ensemble(P(no_uncertainty, Slider::Params{}, options), 3, 7);
  CHECK_THROWS_WITH_AS(ensemble.run(), doctest::Contains("wrote entry 1"), std::logic_error);
  CHECK_THROWS_WITH_AS(P(no_uncertainty, Slider::Params{}, options).run(7, 2), doctest::Contains("particle 2: "), std::logic_error);
}

TEST_CASE("a free body placed and set moving through the kit reads back through the kinematics") {
  ModelBuilder builder;
  const Transform placement{rotation_from_roll_pitch_yaw(Vector3(0.2, -0.1, 0.7)), Vector3(0.5, -0.3, 0.1)};
  builder.add_body("base", "world", JointSpec::free("float", placement), SpatialInertia(2.0, Vector3::Zero(), Matrix3::Identity() * 0.1));
  builder.add_body("arm", "base", JointSpec::revolute("shoulder", Vector3::UnitY()), SpatialInertia(1.0, Vector3(0, 0, 0.2), Matrix3::Identity() * 0.01));
  const Model model = builder.build();
  State state = State::neutral(model);
  const Transform X_WB{rotation_from_roll_pitch_yaw(Vector3(0.4, 0.3, -2.0)), Vector3(1.0, 2.0, 0.7)};
  const Vector3 omega_world(0.3, -1.2, 2.0);
  const Vector3 velocity_world(-0.5, 0.25, 1.5);
  set_free_body_pose(model, state, 0, X_WB);
  set_free_body_velocity(model, state, 0, omega_world, velocity_world);
  Data data(model);
  forward_kinematics(model, data, state.q, state.v);
  CHECK((data.X_world[0].rotation - X_WB.rotation).norm() < 1e-14);
  CHECK((data.X_world[0].translation - X_WB.translation).norm() < 1e-14);
  CHECK((angular_velocity_world(model, data, 0) - omega_world).norm() < 1e-14);
  CHECK((point_velocity(model, data, 0, Vector3::Zero()) - velocity_world).norm() < 1e-14);
  CHECK((free_body_pose(model, state, 0).translation - X_WB.translation).norm() < 1e-14);
  CHECK((free_body_linear_velocity(model, state, 0) - velocity_world).norm() < 1e-14);
  CHECK((free_body_angular_velocity(model, state, 0) - omega_world).norm() < 1e-14);
  CHECK((free_body_roll_pitch_yaw(model, state, 0) - Vector3(0.4, 0.3, -2.0)).norm() < 1e-12);
  CHECK_THROWS_WITH_AS(set_free_body_pose(model, state, 1, X_WB), doctest::Contains("\"arm\" is not a free body"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(free_body_pose(model, state, 7), doctest::Contains("body index 7"), std::invalid_argument);
}

namespace {

// Two boxes and a ball on the ground: the left box pushed back and forth (within its friction) by
// a controller reading every sensor (with noise on each) through a jittered lag, the right box
// dropped askew, the ball bouncing. Contacts begin and end: all the particle loop's paths run.
struct ShovedBoxes {
  struct Params {
    double friction = 0.6;
  };
  static World build_world(const Params& params) {
    ModelBuilder builder;
    const Vector3 size(0.1, 0.1, 0.1);
    builder.add_body("left", "world", JointSpec::free("left_root"), solid_box(500.0, size));
    builder.add_body("right", "world", JointSpec::free("right_root"), solid_box(500.0, size));
    builder.add_body("ball", "world", JointSpec::free("ball_root"), solid_sphere(500.0, 0.05));
    Model model = builder.build();
    geometry::CollisionModel collision(model);
    collision.add({"left", 0, {}, geometry::Box::from_size(size), {params.friction, 0.0}});
    collision.add({"right", 1, {}, geometry::Box::from_size(size), {params.friction, 0.0}});
    collision.add({"ball", 2, {}, geometry::Sphere::make(0.05), {params.friction, 0.6}});
    collision.add({"ground", world_index, {}, geometry::HalfSpace{}, {params.friction, 0.0}});
    return World(std::move(model), std::move(collision));
  }
  static State initial_state(const Params&, const World& world) {
    State state = State::neutral(world.model());
    state.set_free_body(world.model(), 0, Vector3(-0.3, 0.0, 0.05), Quaternion::Identity());
    state.set_free_body(world.model(), 1, Vector3(0.3, 0.0, 0.07), Quaternion(Eigen::AngleAxisd(0.3, Vector3(0.2, 0.1, 1.0).normalized())));
    state.set_free_body(world.model(), 2, Vector3(0.0, 0.3, 0.3), Quaternion::Identity());
    return state;
  }
  static std::vector<std::string> channel_names() { return {"left_x", "ball_z"}; }
  // record and failure read body poses through the particle's kinematics, so the loop computes them at every step.
  static void record(const World&, const Kinematics& x, double, std::span<double> channels) {
    channels[0] = x.pose(0).translation.x();
    channels[1] = x.pose("ball").translation.z();
  }
  static std::optional<std::string> failure(const World&, const Kinematics& x, double) {
    if (x.geom_pose(2).translation.z() < 0.0) return "the ball sank below the ground";
    return std::nullopt;
  }
  static std::vector<NamedValue> metrics(const World&, const State& x, double) { return {{"ball_z", x.q(16)}}; }
};

// Pushes the left box along x with 2 N (friction holds 2.9 N), reversing every 0.1 s, and notes the thread's
// allocation count at every control iteration from the second on (the first step is behind it).
struct CountingShover {
  explicit CountingShover(const ShovedBoxes::Params&) {}
  double period() const { return 0.004; }
  void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
    if (++iterations == 2) {
      Eigen::internal::set_is_malloc_allowed(false);  // Eigen's allocations are counted from here on
      allocations_at_second = test::thread_allocation_count();
    }
    allocations_at_last = test::thread_allocation_count();
    const bool forward = std::fmod(readings.time, 0.2) < 0.1;
    command(3) = forward ? 2.0 : -2.0;
  }
  static inline int iterations = 0;
  static inline std::size_t allocations_at_second = 0;
  static inline std::size_t allocations_at_last = 0;
};

}  // namespace

TEST_CASE("the whole particle loop allocates nothing after the first step, events, noisy sensors and hook kinematics included") {
  using P = Particle<ShovedBoxes, decltype(no_uncertainty), CountingShover>;
  ParticleOptions options;
  options.duration = 1.0;
  options.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-3, .orientation = 1e-3, .angular_velocity = 1e-3,
                          .linear_acceleration = 0.01, .base_position = 1e-3, .contact_force = 0.1};
  options.control_lag = {0.006, 0.002};
  const P particle(no_uncertainty, ShovedBoxes::Params{}, options);
  CountingShover::iterations = 0;
  const Trace trace = particle.run(5, 1);
  Eigen::internal::set_is_malloc_allowed(true);
  CAPTURE(trace.outcome_detail);
  REQUIRE(trace.outcome == Outcome::success);
  CHECK(CountingShover::iterations == 250);
  CHECK(CountingShover::allocations_at_last - CountingShover::allocations_at_second == 0);
  // Contact-rich: the right box lands, then the ball bounces, so events keep coming after the start.
  int late_events = 0;
  for (const TraceEvent& event : trace.events) late_events += event.time > 0.1 ? 1 : 0;
  CHECK(late_events >= 6);
  CHECK(trace.events.front().shape_b == "ground");
}

TEST_CASE("a sensor with zero sigma draws nothing from the noise stream") {
  const World world = ShovedBoxes::build_world({});
  const State state = ShovedBoxes::initial_state({}, world);
  SensorSuite quiet(world, {});
  sampling::RandomStream used(4, 2, sampling::StreamId::sensor_noise);
  sampling::RandomStream fresh(4, 2, sampling::StreamId::sensor_noise);
  for (int i = 0; i < 10; ++i) quiet.read(world, state, 0.01 * i, 0.01, [](int) { return 0.0; }, used);
  CHECK(test::same_bits(used.normal(), fresh.normal()));
  // One noisy channel draws exactly its own: three per read for the gyro.
  SensorSuite gyro(world, {.angular_velocity = 0.1});
  gyro.read(world, state, 0.0, 0.01, [](int) { return 0.0; }, used);
  for (int i = 0; i < 3; ++i) fresh.normal();
  CHECK(test::same_bits(used.normal(), fresh.normal()));
}

TEST_CASE("each joint sensor channel names the dof its command acts on") {
  // A floating base (dofs 0-5) carrying a hinge (dof 6) carrying a slider (dof 7).
  ModelBuilder builder;
  builder.add_body("base", "world", JointSpec::free("root"), solid_box(100.0, Vector3(0.2, 0.2, 0.2)));
  builder.add_body("arm", "base", JointSpec::revolute("hinge", Vector3::UnitY()), solid_box(100.0, Vector3(0.1, 0.1, 0.3)));
  builder.add_body("tip", "arm", JointSpec::prismatic("slide", Vector3::UnitZ()), solid_sphere(100.0, 0.05));
  Model model = builder.build();
  geometry::CollisionModel collision(model);
  const World world(std::move(model), std::move(collision));
  State state = State::neutral(world.model());
  state.q(7) = 0.25;   // the hinge's angle follows the base's 7 configuration entries
  state.q(8) = -0.1;   // the slider's extension
  state.v(6) = 1.5;
  state.v(7) = -0.5;
  SensorSuite sensors(world, {});
  sampling::RandomStream stream(1, 0, sampling::StreamId::sensor_noise);
  const SensorReadings& readings = sensors.read(world, state, 0.0, 0.01, [](int) { return 0.0; }, stream);
  REQUIRE(readings.joint_dof.size() == 2);
  CHECK(readings.joint_dof[0] == 6);
  CHECK(readings.joint_dof[1] == 7);
  CHECK(readings.joint_position(0) == 0.25);
  CHECK(readings.joint_position(1) == -0.1);
  CHECK(readings.joint_velocity(0) == state.v(readings.joint_dof[0]));
  CHECK(readings.joint_velocity(1) == state.v(readings.joint_dof[1]));
}

TEST_CASE("meaningless particle options and initial states are refused naming the field") {
  using P = Particle<Slider, decltype(no_uncertainty), StepPusher>;
  auto refused = [](auto change, const char* field) {
    ParticleOptions options;
    change(options);
    CHECK_THROWS_WITH_AS(P(no_uncertainty, Slider::Params{}, options), doctest::Contains(field), std::invalid_argument);
  };
  refused([](ParticleOptions& o) { o.time_step = 10.0; }, "time_step");
  refused([](ParticleOptions& o) { o.time_step = 1e-9; }, "time_step");
  refused([](ParticleOptions& o) { o.duration = 1e9; }, "duration");
  refused([](ParticleOptions& o) { o.telemetry_period = 1e-9; }, "telemetry_period");
  refused([](ParticleOptions& o) { o.command_capacity = 0; }, "command_capacity");
  refused([](ParticleOptions& o) { o.event_capacity = -1; }, "event_capacity");
  refused([](ParticleOptions& o) { o.sensor_noise.orientation = -1.0; }, "orientation");
  // A zero quaternion is no orientation: the setter refuses it, and a model handing one out ends its trace with the field named.
  const World world = ShovedBoxes::build_world({});
  State state = State::neutral(world.model());
  CHECK_THROWS_WITH_AS(state.set_free_body(world.model(), 0, Vector3::Zero(), Quaternion(0, 0, 0, 0)), doctest::Contains("orientation"),
                       std::invalid_argument);
  state.q.segment<4>(3).setZero();
  CHECK_THROWS_WITH_AS(validate_state(world.model(), state, "state"), doctest::Contains("left_root"), std::invalid_argument);
  struct ZeroQuaternion : ShovedBoxes {
    static State initial_state(const Params&, const World& world) {
      State state = State::neutral(world.model());
      state.q.segment<4>(3).setZero();
      return state;
    }
  };
  struct Idle {
    explicit Idle(const ShovedBoxes::Params&) {}
    double period() const { return 0.01; }
    void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>) {}
  };
  const Trace trace = Particle<ZeroQuaternion, decltype(no_uncertainty), Idle>(no_uncertainty, {}, {}).run(1, 0);
  CHECK(trace.outcome == Outcome::numerical_failure);
  CHECK(trace.outcome_detail.find("quaternion of free joint 'left_root'") != std::string::npos);
}

}  // namespace test_particle
