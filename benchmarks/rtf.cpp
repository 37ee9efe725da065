// Real-time factor (simulated time per wall-clock second, one thread) of partrace on three scenes,
// each followed in the same process by the same scene in MuJoCo when built with it
// (PARTRACE_WITH_MUJOCO; the MJCF files are in benchmarks/mujoco/). Prints one JSON object per line:
//
//   {"scene", "dt", "steps", "time_unit", "rtf", "us_per_step", "contacts_per_step", "check",
//    "mujoco_rtf", "mujoco_us_per_step", "mujoco_contacts_per_step", "mujoco_check", "ratio"}
//
// with ratio = rtf / mujoco_rtf; without MuJoCo its fields are null. "check" says whether the
// scene behaved (the sphere rolled, the stack stood, the walker walked) in that engine. The walker
// is nondimensional: its dt, rtf and durations are in units of sqrt(l / g) (time_unit says which).
//
//   build/release/benchmarks/rtf

#include "fixtures/contact_scenes.hpp"

#include <partrace/robots/walker/walker.hpp>

#ifdef PARTRACE_WITH_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

using namespace partrace;

/// What one engine measured on one scene.
struct Measurement {
  double wall_seconds = 0.0;       ///< wall-clock time of the stepping loop (s)
  double contacts_per_step = 0.0;  ///< contact points per step, averaged over the run
  std::string check;               ///< how the scene behaved, e.g. "top box drift 1.2e-04 m"
};

/// One scene's figures for partrace and, when built with it, MuJoCo.
struct SceneReport {
  std::string scene;
  double dt = 0.0;              ///< step (s, or sqrt(l / g) for the walker)
  long steps = 0;               ///< steps of dt taken by each engine
  std::string time_unit;        ///< "s" or "sqrt(l/g)"
  Measurement partrace;
  std::optional<Measurement> mujoco;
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
  test::run_scene(stepper, passive, x, params.time_step, step_count(duration, params.time_step), timing, [&](const State& state, double) {
    lowest_hip = std::min(lowest_hip, robots::walker::posture(params, state).hip_height);
  });
  return {timing.microseconds_per_step * 1e-6 * static_cast<double>(step_count(duration, params.time_step)), timing.contacts_per_step,
          walker_check(lowest_hip)};
}

#ifdef PARTRACE_WITH_MUJOCO

// MuJoCo runs: each loads benchmarks/mujoco/<scene>.xml (its time step must be `dt`), lets
// `setup` set the initial state, then times `steps` calls of mj_step, calling `observe(model,
// data, time)` after each as the partrace runs do.
template <typename Setup, typename Observe>
Measurement run_mujoco(const std::string& scene, double dt, long steps, Setup&& setup, Observe&& observe) {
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
    mj_step(model, data);
    contacts += data->ncon;
    observe(model, data, static_cast<double>(i + 1) * dt);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  mj_deleteData(data);
  mj_deleteModel(model);
  return {elapsed, static_cast<double>(contacts) / static_cast<double>(steps), ""};
}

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
  Measurement measured = run_mujoco("rolling_sphere", dt, step_count(duration, dt), [](const mjModel*, mjData*) {},
                                    [&](const mjModel*, const mjData* data, double t) {
                                      speed_now = downhill_speed(data);
                                      if (std::abs(t - speed_start_time) < 0.5 * dt) speed_at_start = speed_now;
                                    });
  measured.check = rolling_check(speed_at_start, speed_now, duration);
  return measured;
}

std::optional<Measurement> mujoco_box_stack(double dt, double duration) {
  Vector3 top = Vector3::Zero();
  Measurement measured = run_mujoco("box_stack", dt, step_count(duration, dt), [](const mjModel*, mjData*) {},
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
      "walker", params.time_step, step_count(duration, params.time_step),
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

#else

// Without MuJoCo there is nothing to compare with.
std::optional<Measurement> mujoco_rolling_sphere(double, double) { return std::nullopt; }
std::optional<Measurement> mujoco_box_stack(double, double) { return std::nullopt; }
std::optional<Measurement> mujoco_walker(const robots::walker::Params&, const State&, double) { return std::nullopt; }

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
  std::printf(
      "{\"scene\": \"%s\", \"dt\": %g, \"steps\": %ld, \"time_unit\": \"%s\", \"rtf\": %.1f, \"us_per_step\": %.2f, "
      "\"contacts_per_step\": %.2f, \"check\": \"%s\", \"mujoco_rtf\": %s, \"mujoco_us_per_step\": %s, \"mujoco_contacts_per_step\": %s, "
      "\"mujoco_check\": %s, \"ratio\": %s}\n",
      report.scene.c_str(), report.dt, report.steps, report.time_unit.c_str(), rtf, 1e6 * report.partrace.wall_seconds / static_cast<double>(report.steps),
      report.partrace.contacts_per_step, report.partrace.check.c_str(), number_or_null(mujoco_rtf, "%.1f").c_str(),
      number_or_null(mujoco_us_per_step, "%.2f").c_str(), number_or_null(mujoco_contacts, "%.2f").c_str(), mujoco_check.c_str(),
      number_or_null(ratio, "%.3f").c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    std::fprintf(stderr, "usage: %s   (no options; prints one JSON line per scene)\n", argv[0]);
    return 2;
  }
  try {
    const double contact_step = 1e-3;         // s
    const double sphere_duration = 2.0;       // s
    const double stack_duration = 5.0;        // s
    const double walker_duration = 10.0;      // sqrt(l / g): about ten walking steps
    SceneReport sphere{"rolling_sphere", contact_step, step_count(sphere_duration, contact_step), "s",
                       partrace_rolling_sphere(contact_step, sphere_duration), mujoco_rolling_sphere(contact_step, sphere_duration)};
    print(sphere);

    SceneReport stack{"box_stack", contact_step, step_count(stack_duration, contact_step), "s", partrace_box_stack(contact_step, stack_duration),
                      mujoco_box_stack(contact_step, stack_duration)};
    print(stack);

    const robots::walker::Params params = robots::walker::nominal();
    const robots::walker::FixedPoint fixed_point = robots::walker::find_fixed_point(params);
    if (!fixed_point.converged) throw std::runtime_error("rtf: the walker's fixed-point search failed: " + std::string(fixed_point.failure));
    const State start = robots::walker::make_state(params, fixed_point.state, robots::walker::Leg::left);
    SceneReport walker{"walker", params.time_step, step_count(walker_duration, params.time_step), "sqrt(l/g)",
                       partrace_walker(params, start, walker_duration), mujoco_walker(params, start, walker_duration)};
    print(walker);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rtf: %s\n", error.what());
    return 1;
  }
  return 0;
}
