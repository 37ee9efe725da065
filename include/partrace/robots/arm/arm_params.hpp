#pragma once
/// \file
/// The parameters of the 11-DoF arm picking a ball (reference/robots.md, "Fixed-base arm"): the
/// arm's links and joints, the two-finger gripper, the ball on its table, the ball's estimated
/// position, the pick plan and the controller's gains. Lengths in metres, masses in kilograms,
/// angles in radians, times in seconds.
///
/// Frames. The world has z up; the ground is the plane z = 0 and the table's top is the plane
/// z = `table_top_height`. The base cube is welded to the world at `base_position`; joint 1 sits
/// on its +x face and each link i is a box laid along its own x axis, with joint i at its inboard
/// end and joint i + 1 at its outboard end, `link_length[i - 1]` further along x. Link 7 is the
/// hand: the fingers hang from its outboard end. The hand frame is link 7's body frame: x points
/// out of the hand toward the fingertips (the *approach* axis), z is the *pinch* axis along which
/// the fingers close, and the fingers turn about y.
///
/// Departures from robots.md, so that the gripper can hold a ball: the finger bases sit
/// +-`finger_base_offset` along the hand's z (the pinch axis) rather than along its y, so both
/// fingers close in one plane through the ball's centre; the outer finger joint turns so as to keep
/// the distal link parallel to the approach axis (a stiff parallel-jaw linkage, see
/// PickController); each distal link carries a flat pad beside its tip sphere (`pad_size`); the
/// base stands on a 0.4 m pedestal; the start pose `start_arm_angles` holds the hand above the
/// table rather than every joint at pi/2 (a singular pose); and the arm's links 1-6 carry no
/// collision shapes (only the palm and the fingers touch the world).
///
/// Why the start pose bends out of the vertical plane through the base: links 1, 4 and 7 only
/// roll (their joints turn about their own x), so in a pose in that plane the two pitch joints
/// (2 and 5) cannot set the hand's height, reach and pitch at once; such poses are singular and
/// the pointing-down grasps are out of their reach. The start pose was found once by inverse
/// kinematics from random seeds (the grasp point at (0.30, 0, 0.33) m, the fingers 17 degrees
/// from straight down toward +x, closing along y), keeping the seed whose plans run smoothest.

#include <partrace/contact/contact_settings.hpp>
#include <partrace/math/field_check.hpp>
#include <partrace/math/frames.hpp>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace::robots::arm {

inline constexpr int arm_joint_count = 7;     ///< revolute joints of the arm
inline constexpr int finger_joint_count = 4;  ///< revolute joints of the gripper (two per finger)
inline constexpr int robot_dof = arm_joint_count + finger_joint_count;  ///< the robot's 11 degrees of freedom

/// The two pick plans the paper compares.
enum class Plan {
  path_a,  ///< straight line from the start to above the ball, descend onto it (fingers closing along y), close, lift
  path_b,  ///< to above the ball, move sideways (+y) and down beside it, slide in along -y so the fingers (closing along x) straddle it, close, lift
};

/// "path_A" or "path_B", as the example names its groups.
constexpr std::string_view to_string(Plan plan) { return plan == Plan::path_a ? "path_A" : "path_B"; }

/// The controller's gains and limits, and the pace of the plan.
struct ControlGains {
  double period = 1e-3;                ///< control period (s)
  double arm_stiffness = 80.0;         ///< arm joint PD stiffness (N m/rad)
  double arm_damping = 3.0;            ///< arm joint PD damping (N m s/rad)
  double finger_stiffness = 2.0;       ///< inner finger joint PD stiffness (N m/rad)
  double finger_damping = 0.02;        ///< inner finger joint PD damping (N m s/rad)
  double distal_stiffness = 10.0;      ///< outer finger joint PD stiffness (N m/rad): stiff, as the parallel-jaw linkage it stands for
  double distal_damping = 0.03;        ///< outer finger joint PD damping (N m s/rad)
  double finger_torque_limit = 0.25;   ///< the gripper's force limit: the most torque a finger joint applies (N m)
  double cruise_speed = 0.15;          ///< mean hand speed along a straight segment (m/s)
  double turn_rate = 1.0;              ///< mean hand turning rate (rad/s)
  double shortest_move = 0.6;          ///< shortest duration of a hand move (s)
  double close_duration = 0.5;         ///< time the gripper takes to close (s)
  double settle_duration = 0.3;        ///< pause between closing and lifting (s)
  double ik_damping = 0.05;            ///< damped-least-squares damping (m or rad)
  double ik_sample_spacing = 0.005;    ///< hand travel between inverse-kinematics samples of a move (m)
};

/// The pick the arm is asked to make, which the uncertainty does not perturb: the plan, where it
/// believes the ball is, where the arm starts, and how the controller drives the gripper.
struct PickTask {
  Plan plan = Plan::path_a;                        ///< which approach
  std::array<double, 2> ball_estimate{0.25, 0.0};  ///< where the plan believes the ball is (x, y, m): the estimation parameter
  std::array<double, arm_joint_count> start_arm_angles{1.655, 2.581, 2.493, -2.456, 0.985, -2.253, -2.576};  ///< arm pose at t = 0 (rad): the grasp point at (0.3, 0, 0.33) m
  double open_angle = -0.785;     ///< inner finger joint angle of the open gripper (rad; negative opens): robots.md's start pose of the fingers
  double squeeze_angle = 0.35;    ///< how far past the ball's surface the closing gripper aims its inner joints (rad)
  double approach_height = 0.1;   ///< height of the hover point above the grasp (m)
  double side_offset = 0.08;      ///< path B: how far beside the ball (along +y) the hand comes down before it slides in (m)
  double lift_height = 0.1;       ///< how far the ball is lifted (m)
  double hold_duration = 1.0;     ///< how long the arm holds the lifted ball after its plan before the pick is judged (s)
  ControlGains gains;             ///< controller gains and pace

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const {
    const FieldCheck check("arm::PickTask");
    check.finite("ball_estimate", ball_estimate);
    check.finite("start_arm_angles", start_arm_angles);
    check.finite("open_angle", open_angle);
    check.finite("squeeze_angle", squeeze_angle);
    check.positive("lift_height", lift_height);
    check.positive("hold_duration", hold_duration);
    check.positive("approach_height", approach_height);
    check.positive("side_offset", side_offset);
    check.positive("gains.period", gains.period);
    check.positive("gains.cruise_speed", gains.cruise_speed);
    check.positive("gains.turn_rate", gains.turn_rate);
    check.positive("gains.shortest_move", gains.shortest_move);
    check.positive("gains.close_duration", gains.close_duration);
    check.positive("gains.ik_sample_spacing", gains.ik_sample_spacing);
  }
};

/// Everything that defines one arm, its ball and its pick: the physics, which the uncertainty
/// perturbs, and the task (`PickTask`), which it does not.
struct Params {
  // The arm.
  Vector3 base_position{0.0, 0.0, 0.4};       ///< centre of the base cube in the world (m)
  double base_size = 0.05;                    ///< edge of the base cube (m)
  double base_mass = 1.0;                     ///< kg
  std::array<double, arm_joint_count> link_length{0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};  ///< joint i to joint i + 1 (link 7: joint 7 to the finger bases) (m)
  double link_width = 0.02;                   ///< square cross-section of the link boxes (m)
  double link_density = 2500.0;               ///< kg/m^3: 0.1 kg for a 0.1 x 0.02 x 0.02 m link
  std::array<Vector3, arm_joint_count> joint_axis{Vector3::UnitX(), Vector3::UnitY(), Vector3::UnitZ(), Vector3::UnitX(),
                                                  Vector3::UnitY(), Vector3::UnitZ(), Vector3::UnitX()};  ///< in each joint frame (unit after normalising)
  /// The angle (rad) by which each joint's true zero is turned from its encoder's zero, in model
  /// order (7 arm joints, then left proximal, left distal, right proximal, right distal).
  std::array<double, robot_dof> joint_zero_offset{};
  double arm_armature = 0.01;                 ///< rotor inertia of each arm joint (kg m^2)
  double finger_armature = 1e-4;              ///< rotor inertia of each finger joint (kg m^2)
  double joint_damping = 0.01;                ///< viscous friction of every joint (N m s/rad)

  // The gripper.
  double finger_base_offset = 0.035;  ///< the finger bases' distance from the hand axis, along the pinch axis (m)
  double proximal_length = 0.04;      ///< inner finger link (m)
  double distal_length = 0.04;        ///< outer finger link, joint to tip-sphere centre (m)
  double finger_width = 0.01;         ///< square cross-section of the finger links (m)
  double finger_link_mass = 0.05;     ///< each of the four finger links (kg): 0.1 kg a finger
  double tip_radius = 0.01;           ///< fingertip spheres (m)
  /// The flat pad on the inner side of each distal link, its face flush with the fingertip
  /// sphere's innermost point and ending at the sphere's centre: length along the link, width
  /// across the finger and thickness (m). A parallel-jaw gripper pinches between flat pads, so a
  /// ball held off-centre across the fingers is still squeezed straight along the pinch axis;
  /// pinched between the two tip spheres alone it would be squeezed out sideways, or swing about
  /// the line through the two contact points.
  Vector3 pad_size{0.03, 0.03, 0.005};
  double finger_friction = 1.0;       ///< Coulomb friction of the fingers and palm

  // The ball and its table.
  double ball_radius = 0.035;            ///< m
  double ball_mass = 0.1;                ///< kg
  double ball_friction = 0.5;            ///< Coulomb friction of the ball (the pair uses the larger of its two materials)
  std::array<double, 2> ball_position{0.25, 0.0};  ///< true (x, y) of the ball's centre on the table (m)
  double table_top_height = 0.1;         ///< m above the ground
  std::array<double, 2> table_centre{0.35, 0.0};    ///< (x, y) of the table's centre (m)
  std::array<double, 2> table_extent{0.5, 0.8};    ///< table top's length along x and width along y (m)
  double table_friction = 0.5;           ///< Coulomb friction of the table and the ground

  PickTask task;                       ///< the pick: plan, ball estimate, start pose, gripper settings (not perturbed)
  contact::ContactSettings contact{};  ///< contact-engine settings

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const {
    const FieldCheck check("arm::Params");
    check.positive("base_size", base_size);
    check.positive("base_mass", base_mass);
    check.positive("link_length", link_length);
    check.positive("link_width", link_width);
    check.positive("link_density", link_density);
    for (std::size_t j = 0; j < joint_axis.size(); ++j) {
      const double length = joint_axis[j].norm();
      check.require(joint_axis[j].allFinite() && length > 1e-9, "joint_axis[" + std::to_string(j) + "]", length, "a finite non-zero axis");
    }
    check.finite("joint_zero_offset", joint_zero_offset);
    check.positive("arm_armature", arm_armature);
    check.positive("finger_armature", finger_armature);
    check.non_negative("joint_damping", joint_damping);
    check.positive("proximal_length", proximal_length);
    check.positive("distal_length", distal_length);
    check.positive("finger_width", finger_width);
    check.positive("finger_link_mass", finger_link_mass);
    check.positive("tip_radius", tip_radius);
    check.positive("pad_size", pad_size);
    check.require(pad_size.x() <= distal_length, "pad_size[0]", pad_size.x(), "a pad no longer than distal_length");
    check.positive("ball_radius", ball_radius);
    check.positive("ball_mass", ball_mass);
    check.positive("table_top_height", table_top_height);
    check.positive("table_extent", table_extent);
    check.non_negative("finger_friction", finger_friction);
    check.non_negative("ball_friction", ball_friction);
    check.non_negative("table_friction", table_friction);
    const double reach = std::abs(ball_radius + tip_radius - finger_base_offset);
    check.require(reach < proximal_length, "|ball_radius + tip_radius - finger_base_offset|", reach,
                  "less than proximal_length, or the fingers cannot reach the ball's surface");
    check.nested("task", task);
    check.nested("contact", contact);
  }
};

/// The nominal arm of reference/robots.md (with the departures of the file comment) running `plan`.
inline Params nominal(Plan plan = Plan::path_a) {
  Params params;
  params.task.plan = plan;
  return params;
}

/// The inner finger joint angle (rad) at which the pads just touch a ball centred between them,
/// the distal links parallel to the approach axis.
inline double contact_angle(const Params& params) {
  return -std::asin((params.ball_radius + params.tip_radius - params.finger_base_offset) / params.proximal_length);
}

/// The gap (m) between each open fingertip and a ball centred between the fingers: how far the
/// ball may lie off the plan's grasp point along the pinch axis before an open finger meets it.
inline double open_clearance(const Params& params) {
  return params.finger_base_offset + params.proximal_length * std::sin(-params.task.open_angle) - params.tip_radius - params.ball_radius;
}

/// Depth of the grasp point along the hand's approach axis from joint 7 (m): where the ball's
/// centre sits when the closed pads touch its equator at their middle.
inline double grasp_depth(const Params& params) {
  return params.link_length[arm_joint_count - 1] + params.proximal_length * std::cos(contact_angle(params)) + params.distal_length -
         0.5 * params.pad_size.x();
}

/// Height of the ball's centre resting on the table (m).
inline double resting_ball_height(const Params& params) { return params.table_top_height + params.ball_radius; }

/// Where the plan puts the ball (world, m): its estimated position lifted by `lift_height`.
inline Vector3 planned_ball_position(const Params& params) {
  return {params.task.ball_estimate[0], params.task.ball_estimate[1], resting_ball_height(params) + params.task.lift_height};
}

}  // namespace partrace::robots::arm
