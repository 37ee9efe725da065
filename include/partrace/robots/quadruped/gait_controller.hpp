#pragma once
/// \file
/// `GaitController`: the gait planner used on Links (reference/robots.md), made from the nominal
/// Params only.
///
/// Every control period it
///   1. takes the gait phase frac(t / T) and, per foot, whether it is in stance or swing;
///   2. moves each stance foot opposite to the commanded planar base twist (forward speed, yaw
///      rate), and each swing foot along a spline from where it lifted off to its goal: up by the
///      step height, across at that height, down onto the goal (the foot's nominal position under
///      the base pose predicted for the middle of its next stance);
///   3. holds the stance targets, planned in the heading frame (base origin, gravity-aligned z, x
///      along the base heading), as positions in the base frame, so the legs carry the base however
///      it tilts (there is no attitude feedback); with `Params::level_swing_feet` it turns the swing
///      targets into the base frame with the IMU's roll and pitch, so that a swing foot's lift is
///      its height above level ground even while the base tips toward it;
///   4. solves the nominal legs' inverse kinematics and tracks the joint angles by PD on the noisy
///      encoders, adding the torques that carry the robot's nominal weight on the stance feet.

#include <partrace/particle/sensors.hpp>
#include <partrace/robots/quadruped/leg_kinematics.hpp>
#include <partrace/robots/quadruped/links_params.hpp>

#include <array>
#include <cmath>

namespace partrace::robots::quadruped {

/// When each foot touches down and how long it stays down, as fractions of the gait period.
struct GaitSchedule {
  std::array<double, leg_count> touchdown{};  ///< phase of touchdown per leg, in [0, 1)
  double duty = 1.0;                          ///< fraction of the period a foot is in stance
};

/// The schedule of `gait` (robots.md); a standing gait keeps every foot down.
inline GaitSchedule gait_schedule(Gait gait) {
  switch (gait) {
    case Gait::walk: return {{0.25, 0.75, 0.0, 0.5}, 0.75};
    case Gait::trot: return {{0.25, 0.75, 0.75, 0.25}, 0.6};
    case Gait::stand: break;
  }
  return {{0.0, 0.0, 0.0, 0.0}, 1.0};
}

/// How far through its swing a foot of `schedule` is at gait phase `phase` (in [0, 1)): in [0, 1)
/// during the swing, negative in stance.
inline double swing_progress(const GaitSchedule& schedule, int leg, double phase) {
  const double swing = 1.0 - schedule.duty;
  if (swing <= 0.0) return -1.0;
  const double since_lift_off = phase - (schedule.touchdown[leg] - swing);
  const double wrapped = since_lift_off - std::floor(since_lift_off);
  return wrapped < swing ? wrapped / swing : -1.0;
}

/// The swing foot position at `progress` in [0, 1] of a swing from `lift_off` to `goal` with the
/// lift `height` (m): a spline through lift-off, lift-off + height up, goal + height up and goal,
/// one cubic segment per third of the swing, each starting and ending at rest.
inline Vector3 swing_position(const Vector3& lift_off, const Vector3& goal, double height, double progress) {
  const Vector3 up(0.0, 0.0, height);
  auto smooth = [](double s) { return s * s * (3.0 - 2.0 * s); };
  const double scaled = 3.0 * std::clamp(progress, 0.0, 1.0);
  if (scaled < 1.0) return lift_off + smooth(scaled) * up;
  if (scaled < 2.0) return lift_off + up + smooth(scaled - 1.0) * (goal - lift_off);
  return goal + (1.0 - smooth(scaled - 2.0)) * up;
}

/// The Links gait planner and joint tracker (see the file comment). Writes joint torques (N m)
/// into the command's actuated dofs.
class GaitController {
 public:
  /// A controller for the robot `nominal` describes, with its gait settings.
  explicit GaitController(const Params& nominal)
      : schedule_(gait_schedule(nominal.task.gait)),
        period_(nominal.task.gait_period),
        step_height_(nominal.task.step_height),
        forward_speed_(nominal.task.forward_speed),
        yaw_rate_(nominal.task.yaw_rate),
        control_period_(nominal.task.control_period),
        stiffness_(nominal.task.joint_stiffness),
        damping_(nominal.task.joint_damping_gain),
        weight_(total_mass(nominal) * 9.80665),
        sway_(nominal.task.sway),
        level_swing_feet_(nominal.task.level_swing_feet),
        nominal_gait_(nominal.task.gait) {
    nominal.validate();
    for (int leg = 0; leg < leg_count; ++leg) {
      legs_[leg] = nominal.leg_geometry(leg);
      const Vector3 angles(nominal.initial_joint_angles[3 * leg], nominal.initial_joint_angles[3 * leg + 1],
                           nominal.initial_joint_angles[3 * leg + 2]);
      nominal_feet_[leg] = foot_position(legs_[leg], angles);
      targets_[leg] = nominal_feet_[leg];
      lift_off_[leg] = nominal_feet_[leg];
    }
  }

  /// The control period (s).
  double period() const { return control_period_; }

  /// The planned foot centres in the heading frame (m), as of the last control iteration.
  const std::array<Vector3, leg_count>& foot_targets() const { return targets_; }

  /// One control iteration on `readings`: writes the 12 joint torques (N m) into dofs 6 .. 17 of
  /// `command` and leaves the base dofs at zero.
  void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
    const double step = has_run_ ? readings.time - last_time_ : 0.0;
    last_time_ = readings.time;
    const double cycles = readings.time / period_;
    const double phase = cycles - std::floor(cycles);

    const Matrix3 attitude = readings.orientation.toRotationMatrix();
    const Matrix3 tilt = rotation_z(-std::atan2(attitude(1, 0), attitude(0, 0))) * attitude;  // R_HB
    std::array<bool, leg_count> stance{};
    for (int leg = 0; leg < leg_count; ++leg) {
      const double progress = swing_progress(schedule_, leg, phase);
      stance[leg] = progress < 0.0;
      plan_foot(leg, progress, step);
    }
    // The body sways so that the centre of mass stays inside the triangle of the stance feet.
    const Vector3 sway = nominal_gait_ == Gait::walk ? walk_sway(phase) : Vector3::Zero();
    std::array<Vector3, leg_count> feet;
    for (int leg = 0; leg < leg_count; ++leg) feet[leg] = targets_[leg] - sway;
    const std::array<double, leg_count> support = support_forces(stance, feet);
    for (int leg = 0; leg < leg_count; ++leg) {
      const bool levelled = level_swing_feet_ && !stance[leg];
      const Vector3 desired = leg_inverse_kinematics(legs_[leg], levelled ? Vector3(tilt.transpose() * feet[leg]) : feet[leg]);
      const Vector3 desired_rate = step > 0.0 ? Vector3((desired - previous_desired_[leg]) / step) : Vector3::Zero();
      previous_desired_[leg] = desired;
      const Vector3 angles = readings.joint_position.segment<3>(3 * leg);
      const Vector3 rates = readings.joint_velocity.segment<3>(3 * leg);
      Vector3 torque = stiffness_ * (desired - angles) + damping_ * (desired_rate - rates);
      // The ground pushes a stance foot up by its share of the weight; the joints hold it.
      if (stance[leg]) torque -= foot_jacobian(legs_[leg], angles).transpose() * (tilt.transpose() * Vector3(0.0, 0.0, support[leg]));
      command.segment<3>(6 + 3 * leg) = torque;
    }
    has_run_ = true;
  }

 private:
  // The vertical forces (N) the stance feet carry so that they hold the nominal weight with no
  // net moment about the base origin (the nominal centre of mass): the least-squares split,
  // with no foot pulling. A foot on the line through the others and the centre of mass carries
  // nothing it need not.
  std::array<double, leg_count> support_forces(const std::array<bool, leg_count>& stance, const std::array<Vector3, leg_count>& feet) const {
    Eigen::Matrix<double, 3, leg_count> balance = Eigen::Matrix<double, 3, leg_count>::Zero();
    for (int leg = 0; leg < leg_count; ++leg) {
      if (stance[leg]) balance.col(leg) = Vector3(1.0, feet[leg].x(), feet[leg].y());
    }
    const Vector3 wanted(weight_, 0.0, 0.0);
    const Eigen::Matrix<double, leg_count, 1> forces =
        balance.transpose() * (balance * balance.transpose() + 1e-9 * Matrix3::Identity()).ldlt().solve(wanted);
    std::array<double, leg_count> result{};
    for (int leg = 0; leg < leg_count; ++leg) result[leg] = std::max(forces(leg), 0.0);
    return result;
  }

  // The offset (heading frame, m) of the base from the middle of the feet at gait phase `phase` of
  // the walk: the walk swings LF, RH, RF, LH in turn, and the base leans away from the swinging
  // foot, across the diagonal of the two feet beside it, each time that foot lifts.
  Vector3 walk_sway(double phase) const {
    return {-sway_ * std::sin(4.0 * M_PI * phase), -sway_ * std::cos(2.0 * M_PI * phase), 0.0};
  }

  // Advances the heading-frame target of `leg` by `step` seconds at swing progress `progress`
  // (negative in stance).
  void plan_foot(int leg, double progress, double step) {
    if (progress < 0.0) {
      swinging_[leg] = false;
      // A foot fixed on the ground moves in the heading frame opposite to the base twist.
      Vector3& foot = targets_[leg];
      const Vector3 velocity(forward_speed_ - yaw_rate_ * foot.y(), yaw_rate_ * foot.x(), 0.0);
      foot -= step * velocity;
      return;
    }
    if (!swinging_[leg]) {
      swinging_[leg] = true;
      lift_off_[leg] = targets_[leg];
    }
    // The foot lands where, after half its next stance, it is back at its nominal position.
    const double half_stance = 0.5 * schedule_.duty * period_;
    const Vector3 goal = rotation_z(yaw_rate_ * half_stance) * nominal_feet_[leg] + Vector3(forward_speed_ * half_stance, 0.0, 0.0);
    targets_[leg] = swing_position(lift_off_[leg], goal, step_height_, progress);
  }

  GaitSchedule schedule_;
  double period_;          // s
  double step_height_;     // m
  double forward_speed_;   // m/s
  double yaw_rate_;        // rad/s
  double control_period_;  // s
  double stiffness_;       // N m/rad
  double damping_;         // N m s/rad
  double weight_;          // N
  double sway_;            // m
  bool level_swing_feet_;
  Gait nominal_gait_;
  std::array<LegGeometry, leg_count> legs_;
  std::array<Vector3, leg_count> nominal_feet_;      // heading frame, m
  std::array<Vector3, leg_count> targets_;           // heading frame, m
  std::array<Vector3, leg_count> lift_off_;          // heading frame, m
  std::array<Vector3, leg_count> previous_desired_;  // joint angles, rad
  std::array<bool, leg_count> swinging_{};
  double last_time_ = 0.0;
  bool has_run_ = false;
};

}  // namespace partrace::robots::quadruped
