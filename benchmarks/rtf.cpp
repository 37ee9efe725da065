// Real-time factor (simulated time per wall-clock second, one thread) of partrace on six scenes,
// each followed in the same process by the same scene in MuJoCo when built with it
// (PARTRACE_WITH_MUJOCO; the MJCF files are in benchmarks/mujoco/). Prints one JSON object per line:
//
//   {"scene", "dt", "steps", "time_unit", "repetitions", "rtf", "us_per_step", "us_per_step_spread",
//    "contacts_per_step", "check", "mujoco_rtf", "mujoco_us_per_step", "mujoco_us_per_step_spread",
//    "mujoco_contacts_per_step", "mujoco_check", "ratio"}
//
// Each scene runs `--repetitions` times (default 3) in each engine, alternating; the figures are
// those of the run with the median wall time, the spread is [fastest, slowest] in us per step,
// and ratio = rtf / mujoco_rtf of the medians. Without MuJoCo its fields are null. "check" says whether the
// scene behaved in that engine: the sphere rolled, the stack stood, the walker walked, the
// quadruped stood or walked without falling, the arm lifted the ball.
//
// The scenes: rolling_sphere and box_stack as in tests/fixtures/contact_scenes.hpp; the passive
// walker from its fixed point, nondimensional (its dt, rtf and durations are in units of
// sqrt(l / g); time_unit says which); the nominal Links quadruped standing (quadruped_standing)
// and walking its 0.6 s gait around the one-foot circle of examples/quadruped_gait.cpp
// (quadruped_walking), 5 s each; the nominal 11-DoF arm executing Path A and holding the ball for
// 1 s (arm_path_a). The robots run their partrace controllers closed-loop in both engines, as the
// particle layer runs them but without noise or lag: every control period the SensorSuite reads
// the true state (MuJoCo's, carried over by benchmarks/mujoco_mirror.hpp, which first checks that
// the MJCF model is partrace's), the controller sets the command, and at every step the robot's
// actuator model turns it into joint torques. Only the stepping and control loop is timed.
//
//   build/release/benchmarks/rtf [--scene NAME] [--repetitions N]

#include "fixtures/contact_scenes.hpp"

#include <partrace/io/option_parser.hpp>
#include <partrace/particle/particle.hpp>
#include <partrace/particle/sensors.hpp>
#include <partrace/robots/arm/arm_controller.hpp>
#include <partrace/robots/arm/arm_particle.hpp>
#include <partrace/robots/quadruped/gait_controller.hpp>
#include <partrace/robots/quadruped/links_model.hpp>
#include <partrace/robots/walker/walker.hpp>

#ifdef PARTRACE_WITH_MUJOCO
#include "mujoco_mirror.hpp"

#include <mujoco/mujoco.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace partrace;

/// What one engine measured on one scene.
struct Measurement {
  double wall_seconds = 0.0;       ///< wall-clock time of the stepping (and control) loop (s)
  double contacts_per_step = 0.0;  ///< contact points per step, averaged over the run
  std::string check;               ///< how the scene behaved, e.g. "top box drift 1.2e-04 m"
  double fastest_wall_seconds = 0.0;  ///< of several runs: the fastest wall time (s)
  double slowest_wall_seconds = 0.0;  ///< of several runs: the slowest wall time (s)
};

/// One scene's figures for partrace and, when built with it, MuJoCo.
struct SceneReport {
  std::string scene;
  double dt = 0.0;              ///< step (s, or sqrt(l / g) for the walker)
  long steps = 0;               ///< steps of dt taken by each engine
  std::string time_unit;        ///< "s" or "sqrt(l/g)"
  Measurement partrace;         ///< the run with the median wall time (after median_of)
  std::optional<Measurement> mujoco;
  int repetitions = 1;          ///< runs of the scene in each engine
};

constexpr double ramp_tilt = 0.2;       ///< rolling_sphere: ramp slope (rad)
constexpr double ball_radius = 0.05;    ///< rolling_sphere: ball radius (m)
constexpr double speed_start_time = 0.2;  ///< rolling_sphere: the acceleration is measured from this time (s) to the end

/// The ramp's downhill direction (world) for rolling_sphere.
Vector3 downhill() { return rotation_y(ramp_tilt) * Vector3::UnitX(); }

/// "acceleration A m/s^2 (rolling without slip: E)" for the rolling sphere, whose downhill speed
/// went from `speed_at_start` at speed_start_time to `speed_at_end` at `duration` (m/s, s).
std::string rolling_check(double speed_at_start, double speed_at_end, double duration) {
  const double acceleration = (speed_at_end - speed_at_start) / (duration - speed_start_time);
  const double rolling = 5.0 / 7.0 * standard_gravity * std::sin(ramp_tilt);
  char text[128];
  std::snprintf(text, sizeof text, "downhill acceleration %.4f m/s^2 (rolling without slip: %.4f)", acceleration, rolling);
  return text;
}

/// "top box drift D m" for the box stack, whose top box ended at `top` (m).
std::string stack_check(const Vector3& top) {
  char text[96];
  std::snprintf(text, sizeof text, "top box drift %.2e m", (top - Vector3(0.006, -0.003, 0.35)).norm());
  return text;
}

/// "lowest hip height H l (walking|fell)" for the walker, whose hip was at least `lowest_hip` (l).
std::string walker_check(double lowest_hip) {
  char text[96];
  std::snprintf(text, sizeof text, "lowest hip height %.3f l (%s)", lowest_hip,
                lowest_hip < robots::walker::FallCriteria{}.min_hip_height ? "fell" : "walking");
  return text;
}

/// Steps of `dt` in `duration`.
long step_count(double duration, double dt) { return std::lround(duration / dt); }

// Partrace runs: each builds its scene as tests/fixtures/contact_scenes.hpp does and steps it on
// one thread with the default TimeStepper.

Measurement partrace_rolling_sphere(double dt, double duration) {
  test::SceneBuilder scene;
  scene.free_body("ball", solid_sphere(1000.0, ball_radius), geometry::Sphere{ball_radius}, test::material(0.8));
  scene.fixed_shape("ramp", test::ground_pose(ramp_tilt), geometry::HalfSpace{}, test::material(0.8));
  const World world = scene.build();
  TimeStepper<> stepper(world);
  State x = State::neutral(world.model());
  test::place_free_body(world.model(), x, 0, rotation_y(ramp_tilt) * Vector3(0.0, 0.0, ball_radius));
  Unactuated passive;
  test::SceneResult timing;
  double speed_at_start = 0.0;
  test::run_scene(stepper, passive, x, dt, step_count(duration, dt), timing, [&](const State& state, double t) {
    if (std::abs(t - speed_start_time) < 0.5 * dt) speed_at_start = test::free_body_velocity(world.model(), state, 0).dot(downhill());
  });
  const double speed_at_end = test::free_body_velocity(world.model(), x, 0).dot(downhill());
  return {timing.microseconds_per_step * 1e-6 * static_cast<double>(step_count(duration, dt)), timing.contacts_per_step,
          rolling_check(speed_at_start, speed_at_end, duration)};
}

Measurement partrace_box_stack(double dt, double duration) {
  test::SceneBuilder scene;
  const Vector3 size(0.1, 0.1, 0.1);
  for (int i = 0; i < 4; ++i) scene.free_body("box" + std::to_string(i), solid_box(500.0, size), geometry::Box::from_size(size), test::material(0.6));
  scene.fixed_shape("ground", test::ground_pose(), geometry::HalfSpace{}, test::material(0.6));
  const World world = scene.build();
  TimeStepper<> stepper(world);
  State x = State::neutral(world.model());
  for (int i = 0; i < 4; ++i) test::place_free_body(world.model(), x, i, Vector3(0.002 * i, -0.001 * i, 0.05 + 0.1 * i + 1e-4 * i));
  Unactuated passive;
  test::SceneResult timing;
  test::run_scene(stepper, passive, x, dt, step_count(duration, dt), timing, [](const State&, double) {});
  const Vector3 top = x.q.segment<3>(world.model().bodies[3].q_index);
  return {timing.microseconds_per_step * 1e-6 * static_cast<double>(step_count(duration, dt)), timing.contacts_per_step, stack_check(top)};
}

Measurement partrace_walker(const robots::walker::Params& params, const State& start, double duration) {
  const World world = robots::walker::build_world(params);
  TimeStepper<> stepper(world);
  State x = start;
  Unactuated passive;
  test::SceneResult timing;
  double lowest_hip = std::numeric_limits<double>::infinity();
  const double dt = robots::walker::time_step;
  test::run_scene(stepper, passive, x, dt, step_count(duration, dt), timing, [&](const State& state, double) {
    lowest_hip = std::min(lowest_hip, robots::walker::posture(params, state).hip_height);
  });
  return {timing.microseconds_per_step * 1e-6 * static_cast<double>(step_count(duration, dt)), timing.contacts_per_step,
          walker_check(lowest_hip)};
}

/// A partrace controller closed around a robot as the particle layer closes it
/// (partrace/particle/particle.hpp), without sensor noise or control lag: every control period it
/// reads the SensorSuite from the true state and runs the controller; the command is held in
/// between, and at every step the robot's actuators (`Robot::apply_command`, when it has one) turn
/// it into generalised forces. Both engines drive it with a partrace State.
template <class Robot, class Controller>
class ClosedLoop {
 public:
  /// The controller of `params` for `world`, stepped every `dt` seconds; throws
  /// std::runtime_error unless its control period is a whole number of steps.
  ClosedLoop(const World& world, const typename Robot::Params& params, double dt)
      : world_(world),
        controller_(params),
        sensors_(world, SensorNoise{}),
        noise_stream_(0, 0, sampling::StreamId::sensor_noise),
        command_(Eigen::VectorXd::Zero(world.model().nv)),
        geom_impulse_(world.collision().geom_count(), 0.0),
        steps_per_control_(std::lround(controller_.period() / dt)) {
    if (steps_per_control_ < 1 || std::abs(static_cast<double>(steps_per_control_) * dt - controller_.period()) > 1e-12) {
      throw std::runtime_error("rtf: the control period " + std::to_string(controller_.period()) + " s is not a multiple of the step " +
                               std::to_string(dt) + " s");
    }
  }

  /// Whether a control iteration starts at step `step` (counted from 0).
  bool control_due(long step) const { return step % steps_per_control_ == 0; }

  /// Each geom's normal impulse over the last step (N s), for the contact-force sensors; the
  /// engine writes it before control().
  std::span<double> geom_impulses() { return geom_impulse_; }

  /// One control iteration at `time` (s) on the true state `x`, reached by a step of `last_step`
  /// seconds (0 at the start).
  void control(const State& x, double time, double last_step) {
    const SensorReadings& readings =
        sensors_.read(world_, x, time, last_step, [this](int geom) { return geom_impulse_[geom]; }, noise_stream_);
    command_.setZero();
    controller_.control(readings, command_);
  }

  /// The generalised forces (N m or N per dof) the held command produces at state `x`.
  void actuate(const State& x, Eigen::Ref<Eigen::VectorXd> tau) const {
    if constexpr (requires { Robot::apply_command(world_, x, command_, tau); }) {
      Robot::apply_command(world_, x, command_, tau);
    } else {
      tau = command_;
    }
  }

 private:
  const World& world_;
  Controller controller_;
  SensorSuite sensors_;
  sampling::RandomStream noise_stream_;  // drawn from by the sensors, each draw scaled by a zero sigma
  Eigen::VectorXd command_;              // (nv) the controller's last command
  std::vector<double> geom_impulse_;     // (geoms) N s
  long steps_per_control_;
};

/// `Robot` under `Controller` in partrace for `steps` steps of `dt` from its initial state.
/// `watch.observe(world, state, time)` sees the start and every step; `watch.verdict(world,
/// state)` at the end gives the check.
template <class Robot, class Controller, class Watch>
Measurement partrace_closed_loop(const typename Robot::Params& params, double dt, long steps, Watch watch) {
  const World world = Robot::build_world(params);
  State x = Robot::initial_state(params, world);
  ClosedLoop<Robot, Controller> loop(world, params, dt);
  TimeStepper<> stepper(world);
  auto actuation = [&loop](const State& state, double, Eigen::Ref<Eigen::VectorXd> tau) { loop.actuate(state, tau); };
  watch.observe(world, x, 0.0);
  long contacts = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    const double time = static_cast<double>(i) * dt;
    if (loop.control_due(i)) {
      stepper.normal_impulse_per_geom(loop.geom_impulses());
      loop.control(x, time, i > 0 ? dt : 0.0);
    }
    stepper.do_step(std::ref(actuation), x, time, dt);
    contacts += stepper.contact_problem().contact_count();
    watch.observe(world, x, static_cast<double>(i + 1) * dt);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {elapsed, static_cast<double>(contacts) / static_cast<double>(steps), watch.verdict(world, x)};
}

/// quadruped_standing and quadruped_walking: where the base went, how low it got and whether the
/// robot fell (Links::failure), against what the gait of `commanded` asks for.
struct QuadrupedWatch {
  robots::quadruped::Params commanded;
  std::optional<Vector3> start;                                  ///< base position at the start (m)
  double lowest_base = std::numeric_limits<double>::infinity();  ///< lowest base height (m)
  bool fell = false;
  double last_time = 0.0;  ///< of the last observation (s)

  void observe(const World& world, const State& x, double now) {
    if (!start) start = x.q.head<3>();
    lowest_base = std::min(lowest_base, x.q(2));
    fell = fell || robots::quadruped::Links::failure(world, x, now).has_value();
    last_time = now;
  }

  /// Standing: "base drift D m, lowest base height H m (standing|fell)". Walking: "base moved D m
  /// and turned Y rad (commanded arc: D0 m, Y0 rad), lowest base height H m (walking|fell)", D the
  /// straight distance from the start, Y the base's yaw.
  std::string verdict(const World&, const State& x) const {
    char text[192];
    if (commanded.task.gait == robots::quadruped::Gait::stand) {
      std::snprintf(text, sizeof text, "base drift %.2e m, lowest base height %.4f m (%s)", (x.q.head<3>() - *start).norm(), lowest_base,
                    fell ? "fell" : "standing");
      return text;
    }
    const double turn = commanded.task.yaw_rate * last_time;
    const double arc = commanded.task.forward_speed * last_time;
    const double chord = turn != 0.0 ? arc * std::sin(0.5 * turn) / (0.5 * turn) : arc;
    const Quaternion attitude(x.q(3), x.q(4), x.q(5), x.q(6));
    const double yaw = roll_pitch_yaw(attitude.normalized().toRotationMatrix())(2);
    std::snprintf(text, sizeof text, "base moved %.3f m and turned %.2f rad (commanded arc: %.3f m, %.2f rad), lowest base height %.3f m (%s)",
                  (x.q.head<2>() - start->head<2>()).norm(), yaw, chord, turn, lowest_base, fell ? "fell" : "walking");
    return text;
  }
};

/// arm_path_a: how high the ball got above its resting height, where it ended and whether the
/// pick succeeded (arm::pick_failure: the ball held within 2 cm of where the plan puts it).
struct ArmWatch {
  robots::arm::Params params;
  double highest_lift = -std::numeric_limits<double>::infinity();  ///< m above the resting height

  void observe(const World&, const State& x, double) {
    highest_lift = std::max(highest_lift, robots::arm::ball_centre(x).z() - robots::arm::resting_ball_height(params));
  }

  /// "ball lifted L m at most (plan: P m), ends M mm from its planned position (picked|why not)".
  std::string verdict(const World& world, const State& x) const {
    KinematicsWorkspace kinematics(world);
    const std::optional<std::string> failure = robots::arm::pick_failure(params, kinematics.of(x));
    char text[192];
    std::snprintf(text, sizeof text, "ball lifted %.4f m at most (plan: %.3f m), ends %.1f mm from its planned position (%s)", highest_lift,
                  params.task.lift_height, 1e3 * robots::arm::miss_distance(params, x), failure ? failure->c_str() : "picked");
    return text;
  }
};

#ifdef PARTRACE_WITH_MUJOCO

// MuJoCo runs: each loads benchmarks/mujoco/<scene>.xml (its time step must be `dt`), lets
// `setup` set the initial state, then times `steps` calls of mj_step, calling `before_step(model,
// data, step)` before each (step counted from 0) and `observe(model, data, time)` after each as
// the partrace runs do.
template <typename Setup, typename BeforeStep, typename Observe>
Measurement run_mujoco(const std::string& scene, double dt, long steps, Setup&& setup, BeforeStep&& before_step, Observe&& observe) {
  const std::string path = std::string(PARTRACE_MUJOCO_SCENES) + "/" + scene + ".xml";
  char error[1000] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (model == nullptr) throw std::runtime_error("rtf: MuJoCo could not load " + path + ": " + error);
  if (model->opt.timestep != dt) {
    const double file_step = model->opt.timestep;
    mj_deleteModel(model);
    throw std::runtime_error("rtf: " + path + " has timestep " + std::to_string(file_step) + ", the partrace scene " + std::to_string(dt));
  }
  mjData* data = mj_makeData(model);
  setup(model, data);
  long contacts = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    before_step(model, data, i);
    mj_step(model, data);
    contacts += data->ncon;
    observe(model, data, static_cast<double>(i + 1) * dt);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  mj_deleteData(data);
  mj_deleteModel(model);
  return {elapsed, static_cast<double>(contacts) / static_cast<double>(steps), ""};
}

/// The before_step of a passive scene: nothing.
void no_action(const mjModel*, mjData*, long) {}

/// The id of body `name` in `model`; throws if the MJCF has none.
int mujoco_body(const mjModel* model, const char* name) {
  const int id = mj_name2id(model, mjOBJ_BODY, name);
  if (id < 0) throw std::runtime_error(std::string("rtf: the MJCF scene has no body ") + name);
  return id;
}

std::optional<Measurement> mujoco_rolling_sphere(double dt, double duration) {
  double speed_at_start = 0.0;
  double speed_now = 0.0;
  auto downhill_speed = [](const mjData* data) { return Vector3(data->qvel[0], data->qvel[1], data->qvel[2]).dot(downhill()); };
  Measurement measured = run_mujoco("rolling_sphere", dt, step_count(duration, dt), [](const mjModel*, mjData*) {}, no_action,
                                    [&](const mjModel*, const mjData* data, double t) {
                                      speed_now = downhill_speed(data);
                                      if (std::abs(t - speed_start_time) < 0.5 * dt) speed_at_start = speed_now;
                                    });
  measured.check = rolling_check(speed_at_start, speed_now, duration);
  return measured;
}

std::optional<Measurement> mujoco_box_stack(double dt, double duration) {
  Vector3 top = Vector3::Zero();
  Measurement measured = run_mujoco("box_stack", dt, step_count(duration, dt), [](const mjModel*, mjData*) {}, no_action,
                                    [&](const mjModel*, const mjData* data, double) {
                                      // qpos of the fourth free joint: the top box's position.
                                      top = Vector3(data->qpos[21], data->qpos[22], data->qpos[23]);
                                    });
  measured.check = stack_check(top);
  return measured;
}

/// The walker from partrace's `start` state. partrace's v is [angular velocity, leg frame; disk
/// centre velocity, world; hip rate], MuJoCo's free joint takes the linear part first; q agrees.
std::optional<Measurement> mujoco_walker(const robots::walker::Params& params, const State& start, double duration) {
  double lowest_hip = std::numeric_limits<double>::infinity();
  int left_leg = -1;
  int right_leg = -1;
  Measurement measured = run_mujoco(
      "walker", robots::walker::time_step, step_count(duration, robots::walker::time_step),
      [&](const mjModel* model, mjData* data) {
        left_leg = mujoco_body(model, "left_leg");
        right_leg = mujoco_body(model, "right_leg");
        for (int i = 0; i < robots::walker::state_q_size; ++i) data->qpos[i] = start.q(i);
        for (int i = 0; i < 3; ++i) {
          data->qvel[i] = start.v(3 + i);
          data->qvel[3 + i] = start.v(i);
        }
        data->qvel[robots::walker::hip_rate_index] = start.v(robots::walker::hip_rate_index);
      },
      no_action,
      [&](const mjModel*, const mjData* data, double) {
        // mj_step leaves xpos and xmat at the step's start state. The left hip is l up the left
        // leg's z axis from its disk centre; the right leg's body frame sits on the hinge.
        const double* left_axes = data->xmat + 9 * left_leg;
        const double left_hip = data->xpos[3 * left_leg + 2] + params.l * left_axes[8];
        const double right_hip = data->xpos[3 * right_leg + 2];
        lowest_hip = std::min(lowest_hip, 0.5 * (left_hip + right_hip));
      });
  measured.check = walker_check(lowest_hip);
  return measured;
}

/// `Robot` under `Controller` in MuJoCo, benchmarks/mujoco/<scene>.xml, as partrace_closed_loop
/// runs it in partrace: the same controller, sensors and actuator model on MuJoCo's state, which
/// MujocoMirror carries into a partrace State (after checking the MJCF against the partrace World)
/// and whose motors take the torques.
template <class Robot, class Controller, class Watch>
std::optional<Measurement> mujoco_closed_loop(const std::string& scene, const typename Robot::Params& params, double dt, long steps, Watch watch) {
  const World world = Robot::build_world(params);
  State x = Robot::initial_state(params, world);
  ClosedLoop<Robot, Controller> loop(world, params, dt);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(world.model().nv);
  std::optional<benchmarks::MujocoMirror> mirror;
  Measurement measured = run_mujoco(
      scene, dt, steps,
      [&](const mjModel* model, mjData* data) {
        mirror.emplace(world, x, model, data);
        watch.observe(world, x, 0.0);
      },
      [&](const mjModel*, mjData* data, long step) {
        if (loop.control_due(step)) {
          const double last_step = step > 0 ? dt : 0.0;
          mirror->geom_impulses(data, last_step, loop.geom_impulses());
          loop.control(x, static_cast<double>(step) * dt, last_step);
        }
        loop.actuate(x, tau);
        mirror->actuate(tau, data);
      },
      [&](const mjModel*, const mjData* data, double time) {
        mirror->read_state(data, x);
        watch.observe(world, x, time);
      });
  measured.check = watch.verdict(world, x);
  return measured;
}

#else

// Without MuJoCo there is nothing to compare with.
std::optional<Measurement> mujoco_rolling_sphere(double, double) { return std::nullopt; }
std::optional<Measurement> mujoco_box_stack(double, double) { return std::nullopt; }
std::optional<Measurement> mujoco_walker(const robots::walker::Params&, const State&, double) { return std::nullopt; }
template <class Robot, class Controller, class Watch>
std::optional<Measurement> mujoco_closed_loop(const std::string&, const typename Robot::Params&, double, long, Watch) {
  return std::nullopt;
}

#endif

/// The JSON value of an optional number: the number, or null.
std::string number_or_null(std::optional<double> value, const char* format) {
  if (!value) return "null";
  char text[64];
  std::snprintf(text, sizeof text, format, *value);
  return text;
}

void print(const SceneReport& report) {
  const double simulated = static_cast<double>(report.steps) * report.dt;
  const double rtf = simulated / report.partrace.wall_seconds;
  std::optional<double> mujoco_rtf;
  std::optional<double> mujoco_us_per_step;
  std::optional<double> mujoco_contacts;
  std::optional<double> ratio;
  std::string mujoco_check = "null";
  if (report.mujoco) {
    mujoco_rtf = simulated / report.mujoco->wall_seconds;
    mujoco_us_per_step = 1e6 * report.mujoco->wall_seconds / static_cast<double>(report.steps);
    mujoco_contacts = report.mujoco->contacts_per_step;
    ratio = rtf / *mujoco_rtf;
    mujoco_check = "\"" + report.mujoco->check + "\"";
  }
  const auto per_step = [&](double seconds) { return 1e6 * seconds / static_cast<double>(report.steps); };
  const auto spread = [&](const Measurement& measured) {
    char text[64];
    std::snprintf(text, sizeof text, "[%.2f, %.2f]", per_step(measured.fastest_wall_seconds), per_step(measured.slowest_wall_seconds));
    return std::string(text);
  };
  const std::string mujoco_spread = report.mujoco ? spread(*report.mujoco) : "null";
  std::printf(
      "{\"scene\": \"%s\", \"dt\": %g, \"steps\": %ld, \"time_unit\": \"%s\", \"repetitions\": %d, \"rtf\": %.1f, \"us_per_step\": %.2f, "
      "\"us_per_step_spread\": %s, \"contacts_per_step\": %.2f, \"check\": \"%s\", \"mujoco_rtf\": %s, \"mujoco_us_per_step\": %s, "
      "\"mujoco_us_per_step_spread\": %s, \"mujoco_contacts_per_step\": %s, \"mujoco_check\": %s, \"ratio\": %s}\n",
      report.scene.c_str(), report.dt, report.steps, report.time_unit.c_str(), report.repetitions, rtf, per_step(report.partrace.wall_seconds),
      spread(report.partrace).c_str(), report.partrace.contacts_per_step, report.partrace.check.c_str(), number_or_null(mujoco_rtf, "%.1f").c_str(),
      number_or_null(mujoco_us_per_step, "%.2f").c_str(), mujoco_spread.c_str(), number_or_null(mujoco_contacts, "%.2f").c_str(),
      mujoco_check.c_str(), number_or_null(ratio, "%.3f").c_str());
  std::fflush(stdout);
}

/// The particle layer's default physics step (s), the robots' step in both engines.
const double robot_step = ParticleOptions{}.time_step;

/// quadruped_standing.
SceneReport quadruped_standing() {
  using robots::quadruped::GaitController;
  using robots::quadruped::Links;
  const double quadruped_duration = 5.0;  // s
  const long quadruped_steps = step_count(quadruped_duration, robot_step);
  robots::quadruped::Params standing_params;
  standing_params.task.gait = robots::quadruped::Gait::stand;
  SceneReport standing{"quadruped_standing", robot_step, quadruped_steps, "s",
                       partrace_closed_loop<Links, GaitController>(standing_params, robot_step, quadruped_steps, QuadrupedWatch{standing_params}),
                       mujoco_closed_loop<Links, GaitController>("quadruped", standing_params, robot_step, quadruped_steps,
                                                                 QuadrupedWatch{standing_params})};
  return standing;
}

/// quadruped_walking: examples/quadruped_gait.cpp's shortest gait period, the one-foot circle at
/// 0.05 m/s.
SceneReport quadruped_walking() {
  using robots::quadruped::GaitController;
  using robots::quadruped::Links;
  const double quadruped_duration = 5.0;  // s
  const long quadruped_steps = step_count(quadruped_duration, robot_step);
  robots::quadruped::Params walking_params;
  walking_params.task.gait_period = 0.6;                 // s
  walking_params.task.forward_speed = 0.05;              // m/s
  walking_params.task.yaw_rate = 0.05 / (0.5 * 0.3048);  // rad/s
  SceneReport walking{"quadruped_walking", robot_step, quadruped_steps, "s",
                      partrace_closed_loop<Links, GaitController>(walking_params, robot_step, quadruped_steps, QuadrupedWatch{walking_params}),
                      mujoco_closed_loop<Links, GaitController>("quadruped", walking_params, robot_step, quadruped_steps,
                                                                QuadrupedWatch{walking_params})};
  return walking;
}

/// arm_path_a.
SceneReport arm_path_a() {
  using robots::arm::Arm;
  using robots::arm::PickController;
  const robots::arm::Params arm_params = robots::arm::nominal(robots::arm::Plan::path_a);
  const double hold = 1.0;  // s after the plan, as tests/test_arm.cpp holds the ball
  const long arm_steps = step_count(robots::arm::plan_duration(robots::arm::robot_model(arm_params), arm_params) + hold, robot_step);
  SceneReport arm{"arm_path_a", robot_step, arm_steps, "s", partrace_closed_loop<Arm, PickController>(arm_params, robot_step, arm_steps, ArmWatch{arm_params}),
                  mujoco_closed_loop<Arm, PickController>("arm", arm_params, robot_step, arm_steps, ArmWatch{arm_params})};
  return arm;
}

/// The walker from its fixed point, nondimensional.
SceneReport walker() {
  const double walker_duration = 10.0;  // sqrt(l / g): about ten walking steps
  const robots::walker::Params params = robots::walker::nominal();
  const robots::walker::FixedPoint fixed_point = robots::walker::find_fixed_point(params);
  if (!fixed_point.converged) throw std::runtime_error("rtf: the walker's fixed-point search failed: " + std::string(fixed_point.failure));
  const State start = robots::walker::make_state(params, fixed_point.state, robots::walker::Leg::left);
  return {"walker", robots::walker::time_step, step_count(walker_duration, robots::walker::time_step), "sqrt(l/g)",
          partrace_walker(params, start, walker_duration), mujoco_walker(params, start, walker_duration)};
}

constexpr double contact_step = 1e-3;  ///< rolling_sphere and box_stack: step (s)

SceneReport rolling_sphere() {
  const double duration = 2.0;  // s
  return {"rolling_sphere", contact_step, step_count(duration, contact_step), "s", partrace_rolling_sphere(contact_step, duration),
          mujoco_rolling_sphere(contact_step, duration)};
}

SceneReport box_stack() {
  const double duration = 5.0;  // s
  return {"box_stack", contact_step, step_count(duration, contact_step), "s", partrace_box_stack(contact_step, duration),
          mujoco_box_stack(contact_step, duration)};
}

/// A scene by name.
struct Scene {
  std::string_view name;
  SceneReport (*run)();
};

constexpr Scene scenes[] = {{"rolling_sphere", rolling_sphere}, {"box_stack", box_stack},     {"walker", walker},
                            {"quadruped_standing", quadruped_standing}, {"quadruped_walking", quadruped_walking}, {"arm_path_a", arm_path_a}};

/// Runs `scene` `repetitions` times and keeps, for each engine, the run with the median wall time
/// along with the fastest and slowest wall times.
SceneReport median_of(const Scene& scene, int repetitions) {
  std::vector<SceneReport> runs;
  for (int r = 0; r < repetitions; ++r) runs.push_back(scene.run());
  const auto median_with_spread = [&](auto member) {
    std::vector<Measurement> measured;
    for (const SceneReport& run : runs) {
      if (const std::optional<Measurement> one = member(run)) measured.push_back(*one);
    }
    if (measured.empty()) return std::optional<Measurement>{};
    std::sort(measured.begin(), measured.end(), [](const Measurement& a, const Measurement& b) { return a.wall_seconds < b.wall_seconds; });
    Measurement median = measured[measured.size() / 2];
    median.fastest_wall_seconds = measured.front().wall_seconds;
    median.slowest_wall_seconds = measured.back().wall_seconds;
    return std::optional<Measurement>{median};
  };
  SceneReport report = runs.front();
  report.partrace = *median_with_spread([](const SceneReport& run) { return std::optional<Measurement>{run.partrace}; });
  report.mujoco = median_with_spread([](const SceneReport& run) { return run.mujoco; });
  report.repetitions = repetitions;
  return report;
}

}  // namespace

int main(int argc, char** argv) {
  io::OptionParser parser("rtf", "Real-time factors of partrace and MuJoCo on the same scenes, one JSON line per scene.");
  std::string scene_name = "all";
  int repetitions = 3;
  parser.add_option("--scene", "NAME", "one scene (rolling_sphere, box_stack, walker, quadruped_standing, quadruped_walking, arm_path_a) or all",
                    &scene_name);
  parser.add_option("--repetitions", "N", "runs of each scene in each engine; the median is reported with the spread", &repetitions,
                    {.min = 1, .max = 1000});
  const io::ParseResult parsed = parser.parse(argc, argv);
  if (const std::optional<int> exit_status = parser.handle(parsed)) return *exit_status;
  const bool known = scene_name == "all" || std::any_of(std::begin(scenes), std::end(scenes), [&](const Scene& s) { return s.name == scene_name; });
  if (!known) {
    if (const std::optional<int> exit_status = parser.handle(parser.usage_error("--scene", "--scene " + scene_name + " is not a scene"))) return *exit_status;
  }
  try {
    for (const Scene& scene : scenes) {
      if (scene_name == "all" || scene.name == scene_name) print(median_of(scene, repetitions));
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rtf: %s\n", error.what());
    return 1;
  }
  return 0;
}
