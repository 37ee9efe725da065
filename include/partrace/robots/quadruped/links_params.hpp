#pragma once
/// \file
/// The parameters of the Links quadruped (reference/robots.md, the paper's Figure 3): the model
/// quantities and the initial state, which the uncertainty perturbs, and the task (`Task`: the
/// curb's placement and the gait experiment's settings), which it does not.
///
/// Per-leg arrays are indexed by `Leg` (LF, RF, LH, RH); per-joint arrays by
/// `3 * leg + joint` with joints (abduction, hip pitch, knee), the order of the model's dofs.
///
/// Masses follow from density and size. The densities are chosen so that the nominal robot
/// weighs what Links weighs (a 2.6 kg base and 0.1 kg links, 3.8 kg in all): the solid
/// steel-and-servo links are denser than the paper's sampled ranges, which would make a 1.6 kg
/// robot, so the uncertainty is applied relative to these values instead.

#include <partrace/math/field_check.hpp>
#include <partrace/robots/quadruped/leg_kinematics.hpp>

#include <array>
#include <cmath>
#include <utility>
#include <stdexcept>
#include <string>

namespace partrace::robots::quadruped {

/// Which feet the gait planner moves.
enum class Gait {
  stand,  ///< every foot stays in stance (the base still follows the commanded twist)
  walk,   ///< one foot at a time: touchdown phases (LF, RF, LH, RH) = (0.25, 0.75, 0, 0.5), duty 0.75
  trot,   ///< diagonal pairs: touchdown phases (0.25, 0.75, 0.75, 0.25), duty 0.6
};

/// Servo torque limit (N m), the same for every joint.
inline constexpr double actuator_torque_limit = 7.3;
/// Servo no-load speed (rad/s): the torque a servo can add in the direction it turns falls
/// linearly from the limit at rest to zero at this speed.
inline constexpr double actuator_speed_limit = 15.0;

namespace detail {

// The nominal joint axes: abduction about -x on the front legs and +x on the hind legs, hip
// pitch about the outward y axis, knee about the inward y axis (robots.md's start angles then
// put every foot under its hip with the knees bent toward the middle of the body).
inline std::array<Vector3, joint_count> nominal_joint_axes() {
  std::array<Vector3, joint_count> axes;
  for (int leg = 0; leg < leg_count; ++leg) {
    axes[3 * leg + 0] = -longitudinal_side(leg) * Vector3::UnitX();
    axes[3 * leg + 1] = lateral_side(leg) * Vector3::UnitY();
    axes[3 * leg + 2] = -lateral_side(leg) * Vector3::UnitY();
  }
  return axes;
}

// The density (kg/m^3) of a solid cylinder of `mass` (kg), `radius` and `length` (m).
constexpr double cylinder_density(double mass, double radius, double length) { return mass / (M_PI * radius * radius * length); }

// The same value for every leg.
constexpr std::array<double, leg_count> per_leg(double value) { return {value, value, value, value}; }

inline std::array<double, joint_count> start_joint_angles() {
  return {0.2, 0.8, 1.2, -0.2, -0.8, -1.2, -0.2, -0.8, -1.2, 0.2, 0.8, 1.2};
}

}  // namespace detail

/// What a Links experiment sets up and the controller plays, which the uncertainty does not
/// perturb: the curb's placement and the gait (its schedule, commanded twist and joint gains).
struct Task {
  // --- Curb ----------------------------------------------------------------------------------
  /// Place the curb: a box named "obstacle" standing on the ground, `curb_length` long,
  /// `curb_depth` thick and `curb_height` tall. The defaults make the curb experiment's sill
  /// (examples/quadruped_curb.cpp): it runs from beside the robot's right flank, between its right
  /// feet, out to the right, across the first step of the right front foot in that turn.
  bool curb = false;
  double curb_height = 0.03;                  ///< m
  double curb_depth = 0.003;                  ///< thickness across its long axis, what a foot steps over (m)
  double curb_length = 0.3;                   ///< along its long axis (m)
  Eigen::Vector2d curb_centre{0.033, -0.205}; ///< world x, y of the middle of its footprint (m)
  double curb_heading = 5.0 * M_PI / 9.0;     ///< angle of its long axis from world x, about z (rad): 100 degrees

  // --- Gait (read by the controller) ---------------------------------------------------------
  Gait gait = Gait::walk;           ///< foot schedule
  double gait_period = 0.6;         ///< s
  double step_height = 0.03;        ///< swing lift of the foot (m)
  double sway = 0.0;                ///< walk: amplitude of the base's lean away from the swinging foot (m)
  /// Swing feet follow their spline in the gravity-aligned heading frame (turned into the base
  /// frame with the IMU's roll and pitch), so the step height is the foot's lift above level
  /// ground however the base tilts; when false they follow it in the base frame and dip with the
  /// base as it tips toward them.
  bool level_swing_feet = false;
  double forward_speed = 0.0;       ///< commanded base speed along its x axis (m/s)
  double yaw_rate = 0.0;            ///< commanded base yaw rate (rad/s)
  double control_period = 0.002;    ///< s
  double joint_stiffness = 20.0;    ///< joint PD gain (N m/rad)
  double joint_damping_gain = 0.3;  ///< joint PD gain (N m s/rad)

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// The curb experiment's task (examples/quadruped_curb.cpp) with swing lift `step_height` (m): the
/// curb, and a walk of period 0.6 s turning at -0.75 rad/s while backing at 0.06 m/s (a pivot 0.08 m
/// to its left), with level swing feet and 3 mm of sway.
inline Task curb_crossing_task(double step_height) {
  Task task;
  task.curb = true;
  task.gait_period = 0.6;       // s
  task.yaw_rate = -0.75;        // rad/s
  task.forward_speed = -0.06;   // m/s
  task.level_swing_feet = true;
  task.sway = 0.003;            // m
  task.step_height = step_height;
  return task;
}

/// Everything that defines one Links particle. SI units throughout: the model and the initial
/// state, which the uncertainty perturbs, and the task (`Task`), which it does not.
struct Params {
  // --- Model -------------------------------------------------------------------------------
  double base_density = 2.6 / (0.15 * 0.08 * 0.05);        ///< kg/m^3 (2.6 kg for the nominal box)
  Vector3 base_size{0.15, 0.08, 0.05};                      ///< base box edge lengths x, y, z (m)
  Vector3 hip_position{0.0775, 0.0625, 0.0};                ///< LF abduction joint in the base frame (m); others mirrored in x and y
  std::array<double, leg_count> hip_length{0.025, 0.025, 0.025, 0.025};      ///< m
  std::array<double, leg_count> thigh_length{0.077, 0.077, 0.077, 0.077};    ///< m
  std::array<double, leg_count> shin_length{0.100, 0.100, 0.100, 0.100};     ///< knee to foot centre (m)
  std::array<double, leg_count> hip_radius{0.01, 0.01, 0.01, 0.01};          ///< cylinder radius (m)
  std::array<double, leg_count> thigh_radius{0.01, 0.01, 0.01, 0.01};        ///< m
  std::array<double, leg_count> shin_radius{0.01, 0.01, 0.01, 0.01};         ///< m
  std::array<double, leg_count> foot_radius{0.01, 0.01, 0.01, 0.01};         ///< sphere radius (m)
  std::array<double, leg_count> hip_density = detail::per_leg(detail::cylinder_density(0.1, 0.01, 0.025));    ///< kg/m^3 (0.1 kg hip link)
  std::array<double, leg_count> thigh_density = detail::per_leg(detail::cylinder_density(0.1, 0.01, 0.077));  ///< kg/m^3 (0.1 kg thigh)
  std::array<double, leg_count> shin_density = detail::per_leg(detail::cylinder_density(0.1, 0.01, 0.100));   ///< kg/m^3 (0.1 kg shin)
  std::array<double, leg_count> foot_density = detail::per_leg(0.01 / (4.0 / 3.0 * M_PI * 1e-6));            ///< kg/m^3 (0.01 kg foot)
  std::array<Vector3, joint_count> joint_axis = detail::nominal_joint_axes();  ///< in the parent link's frame (unit)
  std::array<double, joint_count> joint_zero_offset{};  ///< rad: the link sits at q + offset when the encoder reads q
  double joint_armature = 2e-3;     ///< reflected servo rotor inertia per joint (kg m^2)
  double joint_damping = 0.01;      ///< viscous joint friction (N m s/rad)

  // --- Environment ---------------------------------------------------------------------------
  double ground_friction = 0.5;     ///< Coulomb friction of feet on the ground and the curb

  // --- Initial state -------------------------------------------------------------------------
  std::array<double, joint_count> initial_joint_angles = detail::start_joint_angles();  ///< rad
  std::array<double, joint_count> initial_joint_velocities{};  ///< rad/s
  /// Base position offset (m): x and y shift the start; z lifts the lowest foot above the ground
  /// (a negative z starts it touching).
  Vector3 initial_base_offset = Vector3::Zero();
  Vector3 initial_base_rotation = Vector3::Zero();          ///< rotation vector of the start attitude (rad)
  Vector3 initial_base_velocity = Vector3::Zero();          ///< world frame (m/s)
  Vector3 initial_base_angular_velocity = Vector3::Zero();  ///< base frame (rad/s)

  // --- Task (not perturbed) ---------------------------------------------------------------
  Task task;  ///< the curb's placement and the gait the controller plays

  /// The nominal geometry of leg `leg`, as the controller knows it.
  LegGeometry leg_geometry(int leg) const {
    LegGeometry geometry;
    geometry.hip = Vector3(longitudinal_side(leg) * hip_position.x(), lateral_side(leg) * hip_position.y(), hip_position.z());
    geometry.side = lateral_side(leg);
    const auto axes = detail::nominal_joint_axes();
    geometry.axis_sign = {axes[3 * leg].x(), axes[3 * leg + 1].y(), axes[3 * leg + 2].y()};
    geometry.knee_bend = -longitudinal_side(leg);
    geometry.hip_length = hip_length[leg];
    geometry.thigh_length = thigh_length[leg];
    geometry.shin_length = shin_length[leg];
    return geometry;
  }

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// The total mass (kg) of the robot `params` describes, from its densities and sizes.
inline double total_mass(const Params& params) {
  double mass = params.base_density * params.base_size.prod();
  for (int leg = 0; leg < leg_count; ++leg) {
    auto cylinder = [](double density, double radius, double length) { return density * M_PI * radius * radius * length; };
    mass += cylinder(params.hip_density[leg], params.hip_radius[leg], params.hip_length[leg]) +
            cylinder(params.thigh_density[leg], params.thigh_radius[leg], params.thigh_length[leg]) +
            cylinder(params.shin_density[leg], params.shin_radius[leg], params.shin_length[leg]) +
            params.foot_density[leg] * 4.0 / 3.0 * M_PI * std::pow(params.foot_radius[leg], 3);
  }
  return mass;
}

inline void Task::validate() const {
  const FieldCheck check("Links::Task");
  check.positive("curb_height", curb_height);
  check.positive("curb_depth", curb_depth);
  check.positive("curb_length", curb_length);
  check.finite("curb_centre", curb_centre);
  check.finite("curb_heading", curb_heading);
  check.positive("gait_period", gait_period);
  check.non_negative("step_height", step_height);
  check.non_negative("sway", sway);
  check.finite("forward_speed", forward_speed);
  check.finite("yaw_rate", yaw_rate);
  check.positive("control_period", control_period);
  check.positive("joint_stiffness", joint_stiffness);
  check.non_negative("joint_damping_gain", joint_damping_gain);
}

inline void Params::validate() const {
  const FieldCheck check("Links::Params");
  check.positive("base_density", base_density);
  check.positive("base_size", base_size);
  check.finite("hip_position", hip_position);
  for (const auto& [name, values] : {std::pair{"hip_length", &hip_length}, std::pair{"thigh_length", &thigh_length},
                                     std::pair{"shin_length", &shin_length}, std::pair{"hip_radius", &hip_radius},
                                     std::pair{"thigh_radius", &thigh_radius}, std::pair{"shin_radius", &shin_radius},
                                     std::pair{"foot_radius", &foot_radius}, std::pair{"hip_density", &hip_density},
                                     std::pair{"thigh_density", &thigh_density}, std::pair{"shin_density", &shin_density},
                                     std::pair{"foot_density", &foot_density}}) {
    check.positive(name, *values);
  }
  for (int j = 0; j < joint_count; ++j) {
    const double length = joint_axis[j].norm();
    check.require(joint_axis[j].allFinite() && length > 0.5, "joint_axis[" + std::to_string(j) + "]", length, "a finite unit axis");
  }
  check.finite("joint_zero_offset", joint_zero_offset);
  check.finite("initial_joint_angles", initial_joint_angles);
  check.finite("initial_joint_velocities", initial_joint_velocities);
  check.non_negative("joint_armature", joint_armature);
  check.non_negative("joint_damping", joint_damping);
  check.non_negative("ground_friction", ground_friction);
  check.finite("initial_base_offset", initial_base_offset);
  check.finite("initial_base_rotation", initial_base_rotation);
  check.finite("initial_base_velocity", initial_base_velocity);
  check.finite("initial_base_angular_velocity", initial_base_angular_velocity);
  check.nested("task", task);
}

}  // namespace partrace::robots::quadruped
