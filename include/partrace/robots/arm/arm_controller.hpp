#pragma once
/// \file
/// `PickController`: the arm's controller, made from the nominal Params only. Joint-space PD on
/// the (noisy, lagged) encoders tracking the plan's joint trajectory (arm_plan.hpp), plus gravity
/// compensation computed on the nominal robot at the measured angles; the gripper closes its inner
/// finger joints by PD toward a pose past the ball's surface with each finger joint's torque capped
/// at `finger_torque_limit`, so the squeeze is force limited, while the stiffer outer joints keep
/// the distal links (and their pads) parallel to the approach axis.

#include <partrace/multibody/inverse_dynamics.hpp>
#include <partrace/particle/sensors.hpp>
#include <partrace/robots/arm/arm_plan.hpp>

#include <algorithm>

namespace partrace::robots::arm {

/// Tracks the pick plan of the nominal Params.
class PickController {
 public:
  /// Plans on the nominal robot of `nominal`; throws std::runtime_error if the plan is out of reach.
  explicit PickController(const Params& nominal)
      : gains_(nominal.task.gains),
        model_(robot_model(nominal)),
        data_(model_),
        trajectory_(model_, nominal),
        open_angle_(nominal.task.open_angle),
        closed_angle_(contact_angle(nominal) + nominal.task.squeeze_angle) {}

  /// Control period (s).
  double period() const { return gains_.period; }

  /// The plan this controller tracks.
  const JointTrajectory& trajectory() const { return trajectory_; }

  /// Writes the 11 robot joint torques (N m) into the first entries of `command`; the ball's
  /// entries stay zero.
  void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
    const Eigen::VectorXd& angles = readings.joint_position;
    update_poses(model_, data_, angles);
    const Eigen::VectorXd& gravity = gravity_forces(model_, data_);
    const Reference reference = trajectory_.at(readings.time);
    for (int j = 0; j < arm_joint_count; ++j) {
      command(j) = gravity(j) + gains_.arm_stiffness * (reference.arm_angles(j) - angles(j)) +
                   gains_.arm_damping * (reference.arm_rates(j) - readings.joint_velocity(j));
    }
    // Inner joints swing from open to past the ball's surface; each outer joint keeps its distal
    // link parallel to the approach axis by turning back what its inner joint measures, as a
    // parallel-jaw linkage would, so the pads meet the ball square however far the inner joint closes.
    const double inner = open_angle_ + reference.closure * (closed_angle_ - open_angle_);
    for (int finger = 0; finger < 2; ++finger) {
      for (int link = 0; link < 2; ++link) {
        const int j = arm_joint_count + 2 * finger + link;
        const double target = link == 0 ? inner : -angles(j - 1);
        const double stiffness = link == 0 ? gains_.finger_stiffness : gains_.distal_stiffness;
        const double damping = link == 0 ? gains_.finger_damping : gains_.distal_damping;
        const double torque = gravity(j) + stiffness * (target - angles(j)) - damping * readings.joint_velocity(j);
        command(j) = std::clamp(torque, -gains_.finger_torque_limit, gains_.finger_torque_limit);
      }
    }
  }

 private:
  ControlGains gains_;
  Model model_;
  Data data_;
  JointTrajectory trajectory_;
  double open_angle_;
  double closed_angle_;
};

}  // namespace partrace::robots::arm
