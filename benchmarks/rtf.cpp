// Real-time factor (simulated time per wall-clock second, one thread) of partrace on nine scenes,
// each followed in the same process by the same scene in MuJoCo when built with it
// (PARTRACE_WITH_MUJOCO). Prints one JSON object per line:
//
//   {"scene", "file", "partrace_model", "dt", "steps", "duration", "time_unit", "repetitions", "rtf",
//    "us_per_step", "us_per_step_spread", "contacts_per_step", "check", "mujoco_rtf",
//    "mujoco_us_per_step", "mujoco_us_per_step_spread", "mujoco_contacts_per_step", "mujoco_check",
//    "ratio"}
//
// "file" is the MJCF file MuJoCo loaded; "partrace_model" says whether partrace loaded the same
// file ("the same file", through the MJCF layer) or runs a robot built in C++ that the file
// mirrors. Each scene runs `--repetitions` times (default 3) in each engine, alternating; the
// figures are those of the run with the median wall time, the spread is [fastest, slowest] in us
// per step, and ratio = rtf / mujoco_rtf of the medians. Without MuJoCo its fields are null.
// "check" says whether the scene behaved in that engine: the sphere rolled, the stack and the
// pyramid stood, the walker walked, the quadruped stood or walked without falling, the arm lifted
// the ball, the humanoids fell and lie on the floor.
//
// Scenes from MJCF files both engines load (partrace through include/partrace/mjcf, so only when
// tinyxml2 is found: PARTRACE_WITH_MJCF), at rest from the file's pose with zero control at the
// file's step: rolling_sphere, box_stack and box_pyramid (benchmarks/mujoco/; box_pyramid's 21
// boxes resting on each other make one contact island of about 144 points; --scene all leaves it
// out, since partrace fails on it), MuJoCo's own
// humanoid.xml (humanoid, 5 ms) and 22_humanoids.xml (humanoids_22, 5 ms: 22 kinematic trees, so
// 22 contact islands once they lie apart), 4 s each, from the libmujoco-samples package. Robots
// built in C++ and mirrored by an MJCF file: the passive walker from its fixed
// point, nondimensional (its dt, rtf and durations are in units of sqrt(l / g); time_unit says
// which); the nominal Links quadruped standing (quadruped_standing) and walking its 0.6 s gait
// around the one-foot circle of examples/quadruped_gait.cpp (quadruped_walking), 5 s each; the
// nominal 11-DoF arm executing Path A and holding the ball for 1 s (arm_path_a). The robots run
// their partrace controllers closed-loop in both engines, as the particle layer runs them but
// without noise or lag: every control period the SensorSuite reads the true state (MuJoCo's,
// carried over by benchmarks/mujoco_mirror.hpp, which first checks that the MJCF model is
// partrace's), the controller sets the command, and at every step the robot's actuator model
// turns it into joint torques. Only the stepping and control loop is timed.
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

#ifdef PARTRACE_WITH_MJCF
#include <partrace/mjcf/parser.hpp>
#include <partrace/mjcf/world_builder.hpp>
#endif

#ifdef PARTRACE_WITH_MUJOCO
#include "mujoco_mirror.hpp"

#include <mujoco/mujoco.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
  std::string file;             ///< the MJCF file MuJoCo loaded
  std::string partrace_model;   ///< "the same file" (partrace loaded it too) or the C++ robot the file mirrors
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

/// benchmarks/mujoco/<name>.xml: the MJCF file of a scene.
std::string benchmark_file(const std::string& name) { return std::string(PARTRACE_BENCHMARK_MJCF) + "/" + name + ".xml"; }

/// A scene that cannot run on this machine (a file it needs is not installed); `--scene all`
/// skips it with a note.
struct SceneUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The scenes both engines load from one MJCF file start at rest from the file's qpos0, have no
// control and step at the file's timestep. Their watches read MuJoCo's qpos and qvel (partrace's
// q, and its v in MuJoCo's layout), so both engines are judged by the same code.

/// rolling_sphere: the ball's downhill acceleration, from its free joint's linear velocity
/// (qvel 0..2, world).
struct RollingWatch {
  double dt = 0.0;              ///< s
  double speed_at_start = 0.0;  ///< downhill speed at speed_start_time (m/s)
  double speed_now = 0.0;       ///< at the last observation (m/s)
  double last_time = 0.0;       ///< s

  void observe(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>& qvel, double time) {
    speed_now = Vector3(qvel.head<3>()).dot(downhill());
    if (std::abs(time - speed_start_time) < 0.5 * dt) speed_at_start = speed_now;
    last_time = time;
  }
  std::string verdict() const { return rolling_check(speed_at_start, speed_now, last_time); }
};

/// box_stack: where the top box (the last free joint) ended.
struct StackWatch {
  int top_qpos = 0;  ///< qpos index of the top box's free joint
  Vector3 top = Vector3::Zero();

  void observe(const Eigen::Ref<const Eigen::VectorXd>& qpos, const Eigen::Ref<const Eigen::VectorXd>&, double) { top = qpos.segment<3>(top_qpos); }
  std::string verdict() const { return stack_check(top); }
};

/// box_pyramid: how far each box (each free joint) got from its start, the file's pose. The
/// pyramid stood if no box ever moved more than standing_drift.
struct PyramidWatch {
  static constexpr double standing_drift = 5e-3;  ///< m: 5 % of a box; a box that moved farther has fallen or slid off
  std::vector<int> box_qpos;                      ///< qpos index of each box's free joint, the top box last
  std::vector<Vector3> start;                     ///< each box's position in the file (m)
  double top_drift = 0.0;                         ///< the top box's distance from its start at the last observation (m)
  double largest_drift = 0.0;                     ///< the largest distance of any box from its start over the run (m)

  void observe(const Eigen::Ref<const Eigen::VectorXd>& qpos, const Eigen::Ref<const Eigen::VectorXd>&, double) {
    for (std::size_t k = 0; k < box_qpos.size(); ++k) {
      const double drift = (Vector3(qpos.segment<3>(box_qpos[k])) - start[k]).norm();
      largest_drift = std::max(largest_drift, drift);
      if (k + 1 == box_qpos.size()) top_drift = drift;
    }
  }
  /// "top box drift D m, largest box drift L m (standing|fell)".
  std::string verdict() const {
    char text[128];
    std::snprintf(text, sizeof text, "top box drift %.2e m, largest box drift %.2e m (%s)", top_drift, largest_drift,
                  largest_drift <= standing_drift ? "standing" : "fell");
    return text;
  }
};

/// humanoid and humanoids_22: the torsos' heights (each a free joint's z) at the end, each on the
/// floor when below lying_height.
struct FallWatch {
  static constexpr double lying_height = 0.4;  ///< m: a torso lower than this lies (it starts at 1.5 m, stands at about 1.3 m)
  std::vector<int> torso_qpos;                  ///< qpos index of each torso's free joint
  std::vector<double> height;                   ///< each torso's last height (m)
  double last_time = 0.0;                       ///< s

  void observe(const Eigen::Ref<const Eigen::VectorXd>& qpos, const Eigen::Ref<const Eigen::VectorXd>&, double time) {
    for (std::size_t k = 0; k < torso_qpos.size(); ++k) height[k] = qpos(torso_qpos[k] + 2);
    last_time = time;
  }
  /// "torso height H m after T s (on the floor|not on the floor)", or for several torsos "N
  /// torsos between L and H m high after T s (all on the floor|K not on the floor)".
  std::string verdict() const {
    const auto [lowest, highest] = std::minmax_element(height.begin(), height.end());
    const long standing = std::count_if(height.begin(), height.end(), [](double z) { return z >= lying_height; });
    char text[160];
    if (height.size() == 1) {
      std::snprintf(text, sizeof text, "torso height %.4f m after %.2f s (%s)", height[0], last_time, standing == 0 ? "on the floor" : "not on the floor");
    } else if (standing == 0) {
      std::snprintf(text, sizeof text, "%zu torsos between %.4f and %.4f m high after %.2f s (all on the floor)", height.size(), *lowest, *highest, last_time);
    } else {
      std::snprintf(text, sizeof text, "%zu torsos between %.4f and %.4f m high after %.2f s (%ld not on the floor)", height.size(), *lowest, *highest, last_time,
                    standing);
    }
    return text;
  }
};

// Partrace runs of the robots built in C++ (the walker here, the closed-loop robots below) step
// them on one thread with the default TimeStepper.

Measurement partrace_walker(const robots::walker::Params& params, const State& start, double duration) {
  const World world = robots::walker::build_world(params);
  TimeStepper<> stepper(world);
  State x = start;
  Unactuated passive;
  test::SceneResult timing;
  double lowest_hip = std::numeric_limits<double>::infinity();
  const double dt = robots::walker::time_step;
  test::run_scene(stepper, passive, x, dt, step_count(duration, dt), timing, [&](const State& state, double) {
    lowest_hip = std::min(lowest_hip, robots::walker::balance(params, state).hip_height);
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
      throw std::runtime_error("the control period " + std::to_string(controller_.period()) + " s is not a multiple of the step " +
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

// MuJoCo runs: each loads an MJCF file (its time step must be `dt`), lets `setup` set the
// initial state, then times `steps` calls of mj_step, calling `before_step(model,
// data, step)` before each (step counted from 0) and `observe(model, data, time)` after each as
// the partrace runs do.
template <typename Setup, typename BeforeStep, typename Observe>
Measurement run_mujoco(const std::string& path, double dt, long steps, Setup&& setup, BeforeStep&& before_step, Observe&& observe) {
  char error[1000] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (model == nullptr) throw std::runtime_error("MuJoCo could not load " + path + ": " + error);
  if (model->opt.timestep != dt) {
    const double file_step = model->opt.timestep;
    mj_deleteModel(model);
    throw std::runtime_error("" + path + " has timestep " + std::to_string(file_step) + ", the partrace scene " + std::to_string(dt));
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
  if (id < 0) throw std::runtime_error(std::string("the MJCF scene has no body ") + name);
  return id;
}

/// The walker from partrace's `start` state. partrace's v is [angular velocity, leg frame; disk
/// centre velocity, world; hip rate], MuJoCo's free joint takes the linear part first; q agrees.
std::optional<Measurement> mujoco_walker(const robots::walker::Params& params, const State& start, double duration) {
  double lowest_hip = std::numeric_limits<double>::infinity();
  int left_leg = -1;
  int right_leg = -1;
  Measurement measured = run_mujoco(
      benchmark_file("walker"), robots::walker::time_step, step_count(duration, robots::walker::time_step),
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

/// `Robot` under `Controller` in MuJoCo, benchmark_file(scene), as partrace_closed_loop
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
      benchmark_file(scene), dt, steps,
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

/// A scene MuJoCo loads from `path`, the file partrace loaded, run as partrace_from_file runs it.
template <class Watch>
std::optional<Measurement> mujoco_from_file(const std::string& path, double dt, double duration, Watch watch) {
  const auto observe = [&watch](const mjModel* model, const mjData* data, double time) {
    watch.observe(Eigen::Map<const Eigen::VectorXd>(data->qpos, model->nq), Eigen::Map<const Eigen::VectorXd>(data->qvel, model->nv), time);
  };
  Measurement measured = run_mujoco(path, dt, step_count(duration, dt), [&](const mjModel* model, mjData* data) { observe(model, data, 0.0); },
                                    no_action, observe);
  measured.check = watch.verdict();
  return measured;
}

#else

// Without MuJoCo there is nothing to compare with.
template <class Watch>
std::optional<Measurement> mujoco_from_file(const std::string&, double, double, Watch) {
  return std::nullopt;
}
std::optional<Measurement> mujoco_walker(const robots::walker::Params&, const State&, double) { return std::nullopt; }
template <class Robot, class Controller, class Watch>
std::optional<Measurement> mujoco_closed_loop(const std::string&, const typename Robot::Params&, double, long, Watch) {
  return std::nullopt;
}

#endif

#ifdef PARTRACE_WITH_MJCF

/// A scene partrace loads from an MJCF file (mjcf::load_model, mjcf::build_world with a contact
/// capacity of `max_contacts` points), stepped `duration` seconds at the file's timestep from the
/// file's qpos0 at rest with zero control.
template <class Watch>
Measurement partrace_from_file(const mjcf::ModelDescription& description, double duration, int max_contacts, Watch watch) {
  contact::ContactSettings settings;
  settings.max_contacts = max_contacts;
  const mjcf::ImportedWorld imported = mjcf::build_world(description, settings);
  TimeStepper<> stepper(imported.world);
  State x{description.default_qpos(), Eigen::VectorXd::Zero(description.nv())};
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(description.nv());  // x.v in MuJoCo's layout, for the watch
  Unactuated passive;
  const double dt = description.timestep;
  const long steps = step_count(duration, dt);
  watch.observe(x.q, qvel, 0.0);
  long contacts = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    const double time = static_cast<double>(i) * dt;
    if (stepper.step(passive, x, time, dt) != StepStatus::ok) {
      throw std::runtime_error("partrace failed on " + description.file + " at t = " + std::to_string(time) + " s: " + stepper.failure_detail());
    }
    contacts += stepper.contact_problem().contact_count();
    mjcf::mujoco_velocity(description, x.v, qvel);
    watch.observe(x.q, qvel, static_cast<double>(i + 1) * dt);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {elapsed, static_cast<double>(contacts) / static_cast<double>(steps), watch.verdict()};
}

/// `scene` in both engines from the MJCF file at `path`, for `duration` seconds of the file's
/// step; `make_watch(description)` gives each engine its watch. Throws SceneUnavailable if the
/// file does not exist.
template <class MakeWatch>
SceneReport from_file(const std::string& scene, const std::string& path, double duration, int max_contacts, MakeWatch make_watch) {
  if (!std::filesystem::exists(path)) throw SceneUnavailable("the scene " + scene + " needs " + path);
  const mjcf::ModelDescription description = mjcf::load_model(path);
  const double dt = description.timestep;
  SceneReport report{scene, dt, step_count(duration, dt), "s", partrace_from_file(description, duration, max_contacts, make_watch(description)),
                     mujoco_from_file(path, dt, duration, make_watch(description))};
  report.file = path;
  report.partrace_model = "the same file";
  return report;
}

/// MuJoCo's sample model `relative` (libmujoco-samples, found through the package at configure
/// time), or SceneUnavailable.
std::string mujoco_sample(const std::string& relative) {
  const std::string folder = PARTRACE_MUJOCO_MODEL_DIR;
  if (folder.empty()) throw SceneUnavailable("this scene needs MuJoCo's sample models (Debian package libmujoco-samples)");
  return folder + "/" + relative;
}

/// The torsos of `description`: every free joint on a body whose name ends in "torso".
FallWatch torsos_of(const mjcf::ModelDescription& description) {
  FallWatch watch;
  for (const mjcf::JointDescription& joint : description.joints) {
    const std::string& body = description.bodies[joint.body].name;
    if (joint.kind == mjcf::JointKind::free && body.size() >= 5 && body.compare(body.size() - 5, 5, "torso") == 0) watch.torso_qpos.push_back(joint.qpos_index);
  }
  if (watch.torso_qpos.empty()) throw std::runtime_error("" + description.file + " has no free-floating torso");
  watch.height.assign(watch.torso_qpos.size(), 0.0);
  return watch;
}

SceneReport rolling_sphere() {
  return from_file("rolling_sphere", benchmark_file("rolling_sphere"), 2.0, contact::ContactSettings{}.max_contacts,
                   [](const mjcf::ModelDescription& description) { return RollingWatch{description.timestep}; });
}

SceneReport box_stack() {
  return from_file("box_stack", benchmark_file("box_stack"), 5.0, contact::ContactSettings{}.max_contacts, [](const mjcf::ModelDescription& description) {
    return StackWatch{description.joints[description.joints.size() - 1].qpos_index};
  });
}

/// The boxes of `description`: every free joint, in file order, and where the file puts it.
PyramidWatch boxes_of(const mjcf::ModelDescription& description) {
  PyramidWatch watch;
  const Eigen::VectorXd qpos = description.default_qpos();
  for (const mjcf::JointDescription& joint : description.joints) {
    if (joint.kind != mjcf::JointKind::free) continue;
    watch.box_qpos.push_back(joint.qpos_index);
    watch.start.push_back(qpos.segment<3>(joint.qpos_index));
  }
  if (watch.box_qpos.empty()) throw std::runtime_error("" + description.file + " has no free-floating box");
  return watch;
}

/// box_pyramid: 21 boxes in rows of 6 down to 1, each resting on the two below it, so 36 touching
/// pairs (6 boxes on the ground, 30 box-on-box faces), each a rectangle of 4 clipped corners at
/// rest: 144 points, and 146 to 158 while it settles, a slightly turned face clipping to 6. The
/// capacity leaves room over the 288 of every pair at a manifold's 8 points.
SceneReport box_pyramid() {
  return from_file("box_pyramid", benchmark_file("box_pyramid"), 5.0, 384, boxes_of);
}

/// MuJoCo's humanoid.xml dropped from its file pose at its 5 ms step: it lands on its feet at
/// 0.21 s, falls forward and lies on the floor from about 1.5 s.
SceneReport humanoid() {
  return from_file("humanoid", mujoco_sample("humanoid/humanoid.xml"), 4.0, contact::ContactSettings{}.max_contacts, torsos_of);
}

/// MuJoCo's 22_humanoids.xml: two rows of eleven humanoids facing each other, dropped as humanoid
/// is; they fall onto each other's heads and arms between the rows. One contact problem holds
/// every contact (up to about 400 points).
SceneReport humanoids_22() {
  return from_file("humanoids_22", mujoco_sample("humanoid/22_humanoids.xml"), 4.0, 2048, torsos_of);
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
      "{\"scene\": \"%s\", \"file\": \"%s\", \"partrace_model\": \"%s\", \"dt\": %g, \"steps\": %ld, \"duration\": %g, \"time_unit\": \"%s\", \"repetitions\": %d, \"rtf\": %.1f, \"us_per_step\": %.2f, "
      "\"us_per_step_spread\": %s, \"contacts_per_step\": %.2f, \"check\": \"%s\", \"mujoco_rtf\": %s, \"mujoco_us_per_step\": %s, "
      "\"mujoco_us_per_step_spread\": %s, \"mujoco_contacts_per_step\": %s, \"mujoco_check\": %s, \"ratio\": %s}\n",
      report.scene.c_str(), report.file.c_str(), report.partrace_model.c_str(), report.dt, report.steps, simulated, report.time_unit.c_str(), report.repetitions, rtf, per_step(report.partrace.wall_seconds),
      spread(report.partrace).c_str(), report.partrace.contacts_per_step, report.partrace.check.c_str(), number_or_null(mujoco_rtf, "%.1f").c_str(),
      number_or_null(mujoco_us_per_step, "%.2f").c_str(), mujoco_spread.c_str(), number_or_null(mujoco_contacts, "%.2f").c_str(),
      mujoco_check.c_str(), number_or_null(ratio, "%.3f").c_str());
  std::fflush(stdout);
}

/// partrace_model of the robots: built in C++ (include/partrace/robots), the MJCF file a mirror
/// that benchmarks/mujoco_mirror.hpp checks against the partrace World.
constexpr const char* robots_in_cpp = "C++ (robots/), mirrored by the file";

/// The particle layer's default physics step (s), the robots' step in both engines.
const double robot_step = ParticleOptions{}.time_step;

/// A quadruped scene: the Links robot with `params` for 5 s, closed-loop in both engines.
SceneReport quadruped_scene(const char* name, const robots::quadruped::Params& params) {
  using robots::quadruped::GaitController;
  using robots::quadruped::Links;
  const double quadruped_duration = 5.0;  // s
  const long quadruped_steps = step_count(quadruped_duration, robot_step);
  SceneReport scene{name, robot_step, quadruped_steps, "s",
                    partrace_closed_loop<Links, GaitController>(params, robot_step, quadruped_steps, QuadrupedWatch{params}),
                    mujoco_closed_loop<Links, GaitController>("quadruped", params, robot_step, quadruped_steps, QuadrupedWatch{params})};
  scene.file = benchmark_file("quadruped");
  scene.partrace_model = robots_in_cpp;
  return scene;
}

/// quadruped_standing.
SceneReport quadruped_standing() {
  robots::quadruped::Params standing_params;
  standing_params.task.gait = robots::quadruped::Gait::stand;
  return quadruped_scene("quadruped_standing", standing_params);
}

/// quadruped_walking: examples/quadruped_gait.cpp's shortest gait period, the one-foot circle at
/// 0.05 m/s.
SceneReport quadruped_walking() {
  robots::quadruped::Params walking_params;
  walking_params.task.gait_period = 0.6;                 // s
  walking_params.task.forward_speed = 0.05;              // m/s
  walking_params.task.yaw_rate = 0.05 / (0.5 * 0.3048);  // rad/s
  return quadruped_scene("quadruped_walking", walking_params);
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
  arm.file = benchmark_file("arm");
  arm.partrace_model = robots_in_cpp;
  return arm;
}

/// The walker from its fixed point, nondimensional.
SceneReport walker() {
  const double walker_duration = 10.0;  // sqrt(l / g): about ten walking steps
  const robots::walker::Params params = robots::walker::nominal();
  const robots::walker::FixedPoint fixed_point = robots::walker::find_fixed_point(params);
  if (!fixed_point.converged) throw std::runtime_error("the walker's fixed-point search failed: " + std::string(fixed_point.failure));
  const State start = robots::walker::make_state(params, fixed_point.state, robots::walker::Leg::left);
  SceneReport report{"walker", robots::walker::time_step, step_count(walker_duration, robots::walker::time_step), "sqrt(l/g)",
                     partrace_walker(params, start, walker_duration), mujoco_walker(params, start, walker_duration)};
  report.file = benchmark_file("walker");
  report.partrace_model = robots_in_cpp;
  return report;
}

/// A scene by name.
struct Scene {
  std::string_view name;
  SceneReport (*run)();
  bool in_all = true;  ///< run by --scene all
};

constexpr Scene scenes[] = {
#ifdef PARTRACE_WITH_MJCF
    {"rolling_sphere", rolling_sphere},
    {"box_stack", box_stack},
#endif
    {"walker", walker},
    {"quadruped_standing", quadruped_standing},
    {"quadruped_walking", quadruped_walking},
    {"arm_path_a", arm_path_a},
#ifdef PARTRACE_WITH_MJCF
    {"humanoid", humanoid},
    {"humanoids_22", humanoids_22},
    // Not in all: partrace's contact solvers do not answer its one island of 150 points (it fails
    // at t = 0.8 s, after about 100 ms per step; README, measured figures).
    {"box_pyramid", box_pyramid, false},
#endif
};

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
  std::string scene_names;
  for (const Scene& scene : scenes) {
    scene_names += std::string(scene_names.empty() ? "" : ", ") + std::string(scene.name) + (scene.in_all ? "" : " (not in all)");
  }
  parser.add_option("--scene", "NAME", "one scene (" + scene_names + ") or all", &scene_name);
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
      if (scene_name == "all" ? !scene.in_all : scene.name != scene_name) continue;
      try {
        print(median_of(scene, repetitions));
      } catch (const SceneUnavailable& missing) {
        if (scene_name != "all") throw;
        std::fprintf(stderr, "rtf: %s; skipped\n", missing.what());
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rtf: %s\n", error.what());
    return 1;
  }
  return 0;
}
