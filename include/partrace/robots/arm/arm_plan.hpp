#pragma once
/// \file
/// The pick plans as joint-space trajectories: hand poses along the plan (arm_params.hpp's Plan),
/// inverse kinematics by damped least squares, and the reference the controller tracks. Built
/// from the nominal Params only. Units and frames as in arm_params.hpp.
///
/// A plan is a list of moves. A move takes the grasp frame (the hand frame moved `grasp_depth`
/// along the approach axis) in a straight line to a target pose while turning it about one fixed
/// axis at a steady rate (a slerp), with a minimum-jerk time law; it also takes the gripper from
/// its previous closure to the move's closure (0 open, 1 closed). A move that keeps the pose
/// closes or holds the gripper in place.
///
/// The two grasps. Both point the fingers straight down (approach -z). Path A closes them along
/// world y and comes down onto the ball; Path B closes them along world x and comes in sideways,
/// along -y at the ball's height, so the open fingers pass either side of it.

#include <partrace/math/quaternion.hpp>
#include <partrace/multibody/jacobian.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/robots/arm/arm_model.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace partrace::robots::arm {

/// Where the grasp frame should be: its point and its orientation, given by the approach axis
/// (the hand's x: the way the fingers point) and the pinch axis (the hand's z: the way they close).
struct GraspPose {
  Vector3 position = Vector3::Zero();          ///< grasp point, world (m)
  Vector3 approach_axis = -Vector3::UnitZ();   ///< the hand's x axis in the world (unit)
  Vector3 pinch_axis = Vector3::UnitY();       ///< the hand's z axis in the world (unit, normal to approach_axis)

  /// The hand's orientation in the world: columns approach, pinch x approach, pinch.
  Matrix3 orientation() const {
    Matrix3 rotation;
    rotation.col(0) = approach_axis;
    rotation.col(1) = pinch_axis.cross(approach_axis);
    rotation.col(2) = pinch_axis;
    return rotation;
  }
};

/// The grasp pose of Path A at `point` (world, m): fingers pointing down, closing along y.
inline GraspPose grasp_from_above(const Vector3& point) { return {point, -Vector3::UnitZ(), Vector3::UnitY()}; }

/// The grasp pose of Path B at `point` (world, m): fingers pointing down, closing along x, so that
/// they straddle the ball when the hand moves along y.
inline GraspPose grasp_from_side(const Vector3& point) { return {point, -Vector3::UnitZ(), Vector3::UnitX()}; }

/// The angle (rad) the hand turns from `from` to `to`.
inline double turn_angle(const GraspPose& from, const GraspPose& to) {
  return Eigen::AngleAxisd(to.orientation() * from.orientation().transpose()).angle();
}

/// The pose a fraction `s` (0 .. 1) of the way from `from` to `to`: the point on the straight line,
/// the orientation on the slerp.
inline GraspPose interpolate(const GraspPose& from, const GraspPose& to, double s) {
  const Quaternion start(from.orientation());
  const Matrix3 turned = start.slerp(s, Quaternion(to.orientation())).toRotationMatrix();
  return {from.position + s * (to.position - from.position), turned.col(0), turned.col(2)};
}

/// One move of a plan: where it ends and how closed the gripper is by then.
struct Move {
  GraspPose target;        ///< the grasp frame at the end of the move
  double closure = 0.0;    ///< gripper closure at the end (0 open, 1 closed)
  double duration = 0.0;   ///< s
};

namespace detail {

/// Damped-least-squares iterations from `angles` (rad, updated in place) on the grasp point of
/// `params` and its pinch axis, and, weighted by `approach_weight` (m/rad; 0 leaves it free), its
/// approach axis, toward `target`; until a step is below 1e-10 rad or `iterations` are done.
/// Returns the remaining error of the grasp point and pinch axis (m, and unit-vector difference).
inline double grasp_pose_iterations(const Model& model, Data& data, const Params& params, const GraspPose& target, double approach_weight,
                                    int iterations, Eigen::VectorXd& angles) {
  const int hand = model.body_index(hand_name);
  const Vector3 grasp_point(grasp_depth(params), 0.0, 0.0);
  Eigen::MatrixXd jacobian(6, model.nv);
  const double damping_squared = params.task.gains.ik_damping * params.task.gains.ik_damping;
  double pose_error = 0.0;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    update_poses(model, data, angles);
    const Transform& X_WH = data.X_world[hand];
    const Vector3 pinch = X_WH.rotation.col(2);
    const Vector3 approach = X_WH.rotation.col(0);
    Eigen::Matrix<double, 9, 1> error;
    error.segment<3>(0) = target.position - X_WH.apply(grasp_point);
    error.segment<3>(3) = target.pinch_axis - pinch;
    error.segment<3>(6) = approach_weight * (target.approach_axis - approach);
    pose_error = error.head<6>().norm();
    frame_jacobian(model, data, hand, grasp_point, jacobian);
    const Eigen::Matrix<double, 3, arm_joint_count> turning = jacobian.topLeftCorner<3, arm_joint_count>();
    // An axis a turns as da/dt = omega x a = -[a]x omega.
    Eigen::Matrix<double, 9, arm_joint_count> rows;
    rows.topRows<3>() = jacobian.bottomLeftCorner<3, arm_joint_count>();
    rows.middleRows<3>(3) = -skew(pinch) * turning;
    rows.bottomRows<3>() = -approach_weight * skew(approach) * turning;
    const Eigen::Matrix<double, 9, 9> damped = rows * rows.transpose() + damping_squared * Eigen::Matrix<double, 9, 9>::Identity();
    Eigen::Matrix<double, arm_joint_count, 1> step = rows.transpose() * damped.ldlt().solve(error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest < 1e-10) break;
    if (largest > 0.2) step *= 0.2 / largest;
    angles.head<arm_joint_count>() += step;
  }
  return pose_error;
}

}  // namespace detail

/// Solves for the arm angles (rad) that put the grasp point of `model` (the robot alone) at
/// `target.position` with its pinch axis along `target.pinch_axis`, the approach axis as close to
/// `target.approach_axis` as the arm allows there (this arm cannot point its fingers every way
/// at every point), by damped least squares from `seed`; the finger angles are left at the seed's.
/// First the three are weighed together, then the grasp point and pinch axis are made exact from
/// that compromise. Throws std::runtime_error when they do not converge (the pose is out of reach).
inline Eigen::VectorXd solve_inverse_kinematics(const Model& model, Data& data, const Params& params, const GraspPose& target,
                                                Eigen::VectorXd seed) {
  constexpr double approach_weight = 0.1;  // m/rad: a turn of 0.1 rad weighs as much as 1 cm
  detail::grasp_pose_iterations(model, data, params, target, approach_weight, 500, seed);
  if (detail::grasp_pose_iterations(model, data, params, target, 0.0, 500, seed) < 1e-8) return seed;
  throw std::runtime_error("arm inverse kinematics: no convergence for the grasp point (" + std::to_string(target.position.x()) + ", " +
                           std::to_string(target.position.y()) + ", " + std::to_string(target.position.z()) + ") m");
}

/// The moves of `params.task.plan` from the grasp pose `start`, aimed at `params.task.ball_estimate`.
/// Path A: a straight line to `approach_height` above the ball, turning the fingers down; descend
/// onto it; close; settle; lift. Path B: a straight line to the same point above the ball, the
/// fingers turned to close along x; sideways (along +y) and down to `side_offset` beside the
/// ball at its height; slide in along -y so that the open fingers pass either side of it; close;
/// settle; lift.
inline std::vector<Move> plan_moves(const Params& params, const GraspPose& start) {
  const Vector3 grasp(params.task.ball_estimate[0], params.task.ball_estimate[1], resting_ball_height(params));
  const Vector3 above = grasp + params.task.approach_height * Vector3::UnitZ();
  std::vector<Move> moves;
  GraspPose held;
  if (params.task.plan == Plan::path_a) {
    held = grasp_from_above(grasp);
    moves = {{grasp_from_above(above), 0.0}, {held, 0.0}};
  } else {
    held = grasp_from_side(grasp);
    moves = {{grasp_from_side(above), 0.0}, {grasp_from_side(grasp + params.task.side_offset * Vector3::UnitY()), 0.0}, {held, 0.0}};
  }
  GraspPose lifted = held;
  lifted.position += params.task.lift_height * Vector3::UnitZ();
  moves.push_back({held, 1.0});
  moves.push_back({held, 1.0});
  moves.push_back({lifted, 1.0});

  const ControlGains& gains = params.task.gains;
  GraspPose from = start;
  double closure = 0.0;
  for (Move& move : moves) {
    const double travel = (move.target.position - from.position).norm();
    const double turn = turn_angle(from, move.target);
    if (travel > 0.0 || turn > 1e-12) {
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
/// first in both) with the arm at `params.task.start_arm_angles`: where every plan starts.
inline GraspPose start_grasp_pose(const Model& model, const Params& params) {
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(model.nq);
  for (int j = 0; j < arm_joint_count; ++j) angles(j) = params.task.start_arm_angles[j];
  const Transform X_WH = detail::pose_in_ancestor(model, angles, model.body_index(hand_name), world_index);
  return {X_WH.apply(Vector3(grasp_depth(params), 0.0, 0.0)), X_WH.rotation.col(0), X_WH.rotation.col(2)};
}

/// When the phases of a plan begin (s from its start).
struct PlanPhases {
  double closing = 0.0;  ///< the gripper starts to close: the approach is over
  double lifting = 0.0;  ///< the lift starts: the gripper has closed and settled
  double end = 0.0;      ///< the lift is done; the arm holds its last pose from then on
};

/// The phases of the plan of `params` on `model` (as in start_grasp_pose), from its moves'
/// durations without solving any kinematics.
inline PlanPhases plan_phases(const Model& model, const Params& params) {
  PlanPhases phases;
  double closure = 0.0;
  for (const Move& move : plan_moves(params, start_grasp_pose(model, params))) {
    if (move.closure > closure) phases.closing = phases.end;
    closure = move.closure;
    phases.lifting = phases.end;  // every plan ends with its lift
    phases.end += move.duration;
  }
  return phases;
}

/// How long the plan of `params` on `model` (as in start_grasp_pose) lasts (s): the sum of its
/// moves' durations, which is JointTrajectory::end_time() without solving any kinematics.
inline double plan_duration(const Model& model, const Params& params) { return plan_phases(model, params).end; }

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
  /// Plans `params.task.plan` on the nominal robot `model` (made by robot_model(params)) from the
  /// start pose `params.task.start_arm_angles`. Throws std::runtime_error if a pose is out of reach.
  JointTrajectory(const Model& model, const Params& params) {
    Data data(model);
    Eigen::VectorXd angles = Eigen::VectorXd::Zero(model.nq);
    for (int j = 0; j < arm_joint_count; ++j) angles(j) = params.task.start_arm_angles[j];
    GraspPose from = start_grasp_pose(model, params);
    double start_time = 0.0;
    double closure = 0.0;
    for (const Move& move : plan_moves(params, from)) {
      Segment segment{start_time, move.duration, closure, move.closure, {}};
      // Samples as dense along the fingertips' path as along the grasp point's: a turn moves the
      // fingertips by the grasp depth times the angle.
      const double path = std::max((move.target.position - from.position).norm(), grasp_depth(params) * turn_angle(from, move.target));
      const int intervals = std::max(1, static_cast<int>(std::ceil(path / params.task.gains.ik_sample_spacing)));
      segment.samples.resize(arm_joint_count, intervals + 1);
      segment.samples.col(0) = angles.head<arm_joint_count>();
      for (int k = 1; k <= intervals; ++k) {
        angles = solve_inverse_kinematics(model, data, params, interpolate(from, move.target, static_cast<double>(k) / intervals), angles);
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
