#pragma once
/// \file
/// The pick plans as joint-space trajectories: hand poses along the plan (arm_params.hpp's Plan),
/// inverse kinematics by damped least squares, and the reference the controller tracks. Built
/// from the nominal Params only. Units and frames as in arm_params.hpp.
///
/// A plan is a list of moves. A move takes the grasp frame (the hand frame moved `grasp_depth`
/// along the approach axis) in a straight line, and turning at a steady rate, to a target pose,
/// with a minimum-jerk time law; it also takes the gripper from its previous closure to the move's
/// closure (0 open, 1 closed). A move that keeps the pose closes or holds the gripper in place.

#include <partrace/multibody/jacobian.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/robots/arm/arm_model.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace partrace::robots::arm {

/// Where the grasp frame should be: its point and the direction of its pinch axis. The hand may
/// turn freely about the pinch axis (the fingers still close on the ball's centre), which leaves
/// the seven-joint arm the freedom it needs to keep its motions in a plane.
struct GraspPose {
  Vector3 position = Vector3::Zero();        ///< grasp point, world (m)
  Vector3 pinch_axis = Vector3::UnitY();     ///< the hand's z axis in the world (unit)
};

/// One move of a plan: where it ends and how closed the gripper is by then.
struct Move {
  GraspPose target;        ///< the grasp frame at the end of the move
  double closure = 0.0;    ///< gripper closure at the end (0 open, 1 closed)
  double duration = 0.0;   ///< s
};

/// Solves for the arm angles (rad) that put the grasp frame of `model` (the robot alone) at
/// `target`, by damped least squares from `seed`; the finger angles are left at the seed's.
/// Throws std::runtime_error when it does not converge (the pose is out of reach).
inline Eigen::VectorXd solve_inverse_kinematics(const Model& model, Data& data, const Params& params, const GraspPose& target,
                                                Eigen::VectorXd seed) {
  const int hand = model.body_index(hand_name);
  const Vector3 grasp_point(grasp_depth(params), 0.0, 0.0);
  Eigen::MatrixXd jacobian(6, model.nv);
  const double damping_squared = params.gains.ik_damping * params.gains.ik_damping;
  for (int iteration = 0; iteration < 300; ++iteration) {
    update_poses(model, data, seed);
    const Transform& X_WH = data.X_world[hand];
    const Vector3 pinch = X_WH.rotation.col(2);
    Vector6 error;
    error.head<3>() = target.pinch_axis - pinch;
    error.tail<3>() = target.position - X_WH.apply(grasp_point);
    if (error.head<3>().norm() < 1e-8 && error.tail<3>().norm() < 1e-8) return seed;
    frame_jacobian(model, data, hand, grasp_point, jacobian);
    Eigen::Matrix<double, 6, arm_joint_count> arm_columns = jacobian.leftCols<arm_joint_count>();
    // The pinch axis turns as d(pinch)/dt = omega x pinch = -[pinch]x omega.
    arm_columns.topRows<3>() = -skew(pinch) * arm_columns.topRows<3>();
    const Eigen::Matrix<double, 6, 6> damped = arm_columns * arm_columns.transpose() + damping_squared * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, arm_joint_count, 1> step = arm_columns.transpose() * damped.ldlt().solve(error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > 0.2) step *= 0.2 / largest;
    seed.head<arm_joint_count>() += step;
  }
  throw std::runtime_error("arm inverse kinematics: no convergence for the grasp point (" + std::to_string(target.position.x()) + ", " +
                           std::to_string(target.position.y()) + ", " + std::to_string(target.position.z()) + ") m");
}

/// The moves of `params.plan` from the grasp pose `start`, aimed at `params.ball_estimate`. Both
/// plans pinch along world y; path A descends onto the ball from above, path B descends behind it
/// (toward the base, by `side_offset`) and slides in along +x so the open fingers pass either side.
inline std::vector<Move> plan_moves(const Params& params, const GraspPose& start) {
  const Vector3 grasp(params.ball_estimate[0], params.ball_estimate[1], resting_ball_height(params));
  const Vector3 up = params.approach_height * Vector3::UnitZ();
  const Vector3 lifted = grasp + params.lift_height * Vector3::UnitZ();
  const Vector3 pinch = Vector3::UnitY();
  std::vector<Move> moves;
  if (params.plan == Plan::path_a) {
    moves = {{{grasp + up, pinch}, 0.0}, {{grasp, pinch}, 0.0}, {{grasp, pinch}, 1.0}, {{grasp, pinch}, 1.0}, {{lifted, pinch}, 1.0}};
  } else {
    const Vector3 behind = grasp - params.side_offset * Vector3::UnitX();
    moves = {{{behind + up, pinch}, 0.0}, {{behind, pinch}, 0.0}, {{grasp, pinch}, 0.0}, {{grasp, pinch}, 1.0}, {{grasp, pinch}, 1.0},
             {{lifted, pinch}, 1.0}};
  }
  const ControlGains& gains = params.gains;
  GraspPose from = start;
  double closure = 0.0;
  for (Move& move : moves) {
    const double travel = (move.target.position - from.position).norm();
    const double turn = std::acos(std::clamp(move.target.pinch_axis.dot(from.pinch_axis), -1.0, 1.0));
    if (travel > 0.0 || turn > 0.0) {
      move.duration = std::max({gains.shortest_move, travel / gains.cruise_speed, turn / gains.turn_rate});
    } else {
      move.duration = move.closure != closure ? gains.close_duration : gains.settle_duration;
    }
    from = move.target;
    closure = move.closure;
  }
  return moves;
}

/// The grasp frame of `model` (the robot alone, or its World's model: the robot's bodies come
/// first in both) with the arm at `params.start_arm_angles`: where every plan starts.
inline GraspPose start_grasp_pose(const Model& model, const Params& params) {
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(model.nq);
  for (int j = 0; j < arm_joint_count; ++j) angles(j) = params.start_arm_angles[j];
  const Transform X_WH = detail::pose_in_ancestor(model, angles, model.body_index(hand_name), world_index);
  return {X_WH.apply(Vector3(grasp_depth(params), 0.0, 0.0)), X_WH.rotation.col(2)};
}

/// How long the plan of `params` on `model` (as in start_grasp_pose) lasts (s): the sum of its
/// moves' durations, which is JointTrajectory::end_time() without solving any kinematics.
inline double plan_duration(const Model& model, const Params& params) {
  double duration = 0.0;
  for (const Move& move : plan_moves(params, start_grasp_pose(model, params))) duration += move.duration;
  return duration;
}

/// The minimum-jerk time law s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1], and its rate ds/dtau.
inline std::pair<double, double> minimum_jerk(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  const double s = t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
  const double rate = 30.0 * t * t * (1.0 - t) * (1.0 - t);
  return {s, rate};
}

/// What the controller tracks at one instant.
struct Reference {
  Eigen::Matrix<double, arm_joint_count, 1> arm_angles;  ///< rad
  Eigen::Matrix<double, arm_joint_count, 1> arm_rates;   ///< rad/s
  double closure = 0.0;                                  ///< gripper closure, 0 open .. 1 closed
};

/// A plan sampled into joint space: each move's arm angles at evenly spaced points of its path.
class JointTrajectory {
 public:
  /// Plans `params.plan` on the nominal robot `model` (made by robot_model(params)) from the
  /// start pose `params.start_arm_angles`. Throws std::runtime_error if a pose is out of reach.
  JointTrajectory(const Model& model, const Params& params) {
    Data data(model);
    Eigen::VectorXd angles = Eigen::VectorXd::Zero(model.nq);
    for (int j = 0; j < arm_joint_count; ++j) angles(j) = params.start_arm_angles[j];
    GraspPose from = start_grasp_pose(model, params);
    double start_time = 0.0;
    double closure = 0.0;
    for (const Move& move : plan_moves(params, from)) {
      Segment segment{start_time, move.duration, closure, move.closure, {}};
      const double travel = (move.target.position - from.position).norm();
      const int intervals = std::max(1, static_cast<int>(std::ceil(travel / params.gains.ik_sample_spacing)));
      segment.samples.resize(arm_joint_count, intervals + 1);
      segment.samples.col(0) = angles.head<arm_joint_count>();
      for (int k = 1; k <= intervals; ++k) {
        const double s = static_cast<double>(k) / intervals;
        const GraspPose along{from.position + s * (move.target.position - from.position),
                              (from.pinch_axis + s * (move.target.pinch_axis - from.pinch_axis)).normalized()};
        angles = solve_inverse_kinematics(model, data, params, along, angles);
        segment.samples.col(k) = angles.head<arm_joint_count>();
      }
      segments_.push_back(std::move(segment));
      start_time += move.duration;
      from = move.target;
      closure = move.closure;
    }
    end_time_ = start_time;
  }

  /// When the plan ends (s): the lift is done and the arm holds its last pose from then on.
  double end_time() const { return end_time_; }

  /// The arm angles of the plan's last pose (rad).
  Eigen::Matrix<double, arm_joint_count, 1> final_angles() const {
    const Segment& last = segments_.back();
    return last.samples.col(last.samples.cols() - 1);
  }

  /// The reference at time `time` (s).
  Reference at(double time) const {
    for (const Segment& segment : segments_) {
      if (time < segment.start_time + segment.duration) return segment.at(std::max(0.0, time - segment.start_time));
    }
    return {final_angles(), Eigen::Matrix<double, arm_joint_count, 1>::Zero(), segments_.back().end_closure};
  }

 private:
  struct Segment {
    double start_time = 0.0;     // s
    double duration = 0.0;       // s
    double start_closure = 0.0;  // gripper closure at the start
    double end_closure = 0.0;    // and at the end
    Eigen::MatrixXd samples;     // (7 x intervals + 1) arm angles at evenly spaced path parameters

    Reference at(double elapsed) const {
      const auto [s, rate] = minimum_jerk(elapsed / duration);
      const int intervals = static_cast<int>(samples.cols()) - 1;
      const double position = s * intervals;
      const int k = std::min(intervals - 1, static_cast<int>(position));
      const double fraction = position - k;
      Reference reference;
      reference.arm_angles = (1.0 - fraction) * samples.col(k) + fraction * samples.col(k + 1);
      reference.arm_rates = (samples.col(k + 1) - samples.col(k)) * (intervals * rate / duration);
      reference.closure = start_closure + s * (end_closure - start_closure);
      return reference;
    }
  };

  std::vector<Segment> segments_;
  double end_time_ = 0.0;
};

}  // namespace partrace::robots::arm
