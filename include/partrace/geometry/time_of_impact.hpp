#pragma once
/// \file
/// Continuous collision: conservative-advancement time of impact for shapes on an articulated
/// tree moving with constant joint velocities over a step.

#include <partrace/geometry/collision_model.hpp>
#include <partrace/geometry/narrow_phase.hpp>
#include <partrace/multibody/configuration.hpp>
#include <partrace/multibody/kinematics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

namespace partrace::geometry {

/// The sums over the joints on a geom's path that its speed bounds are made of (see
/// geom_speed_bound and geom_motion_speed_bound), found in one walk from its body up the tree.
struct GeomPathSpeeds {
  double speed = 0.0;    ///< geom_speed_bound (m/s)
  double turning = 0.0;  ///< the sum of the |qdot| of the path's rotational dofs (rad/s)
};

/// geom_speed_bound and the turning rate of `geom`'s path, in one walk (see GeomPathSpeeds).
template <typename Velocity>
GeomPathSpeeds geom_path_speeds(const Model& model, const Data& data, const Geom& geom, const Transform& X_WG,
                                const Eigen::MatrixBase<Velocity>& v, int relative_to = world_index) {
  GeomPathSpeeds sums;
  if (geom.body == world_index) return sums;
  const double radius = bounding_radius(geom.shape);
  for (int j = geom.body; j != relative_to; j = model.bodies[j].parent) {
    const Body& body = model.bodies[j];
    const auto lever = [&] { return (X_WG.translation - data.X_world[j].translation).norm() + radius; };
    switch (body.joint_type) {
      case JointType::fixed: break;
      case JointType::revolute:
        sums.speed += std::abs(v(body.v_index)) * lever();
        sums.turning += std::abs(v(body.v_index));
        break;
      case JointType::prismatic: sums.speed += std::abs(v(body.v_index)); break;
      case JointType::free: {
        const double arm = lever();
        for (int k = 0; k < 3; ++k) sums.speed += std::abs(v(body.v_index + k)) * arm + std::abs(v(body.v_index + 3 + k));
        sums.turning += v.template segment<3>(body.v_index).cwiseAbs().sum();
        break;
      }
      case JointType::ball: {
        const double arm = lever();
        for (int k = 0; k < 3; ++k) sums.speed += std::abs(v(body.v_index + k)) * arm;
        sums.turning += v.template segment<3>(body.v_index).cwiseAbs().sum();
        break;
      }
    }
  }
  return sums;
}

/// An upper bound (m/s) on the speed of every point of geom `geom` (world pose `X_WG`) while the
/// tree moves with joint velocity `v` from the poses in `data`: each revolute dof on the path to
/// the root adds |qdot| times the distance from its axis origin to the geom centre plus the
/// geom's bounding radius, each prismatic dof |qdot|, a free joint |omega_i| lever arms and
/// |v_i|. Exact for a single free body; for chains the lever arms are taken at the start of the
/// step, which is conservative to first order in the step. Static geoms do not move (0);
/// an unbounded shape on a moving body gives infinity.
///
/// With `relative_to` an ancestor of the geom's body, the bound is on its speed in that body's
/// frame: only the joints below it count. Two geoms on one tree change their distance only
/// through the joints below their common ancestor (a common rigid motion keeps every distance),
/// so their pair's bound is the sum of both taken relative to it (pair_speed_bound).
template <typename Velocity>
double geom_speed_bound(const Model& model, const Data& data, const Geom& geom, const Transform& X_WG,
                        const Eigen::MatrixBase<Velocity>& v, int relative_to = world_index) {
  return geom_path_speeds(model, data, geom, X_WG, v, relative_to).speed;
}

/// A bound (m/s) on the speed of every point of geom `geom` over `horizon` (s) of the tree moving
/// with constant joint velocity `v` from the poses in `data`, from the geom's motion at the start:
///
///     |v_c| + |omega| radius + 3 Omega B horizon (1 + Omega horizon),
///
/// where `twist` is its body's twist along v (body frame, angular first), v_c its centre's velocity
/// and omega the body's angular velocity, `path.speed` is B = geom_speed_bound and `path.turning`
/// Omega, the sum of the |qdot| of the rotational dofs on its path to the root (both from
/// geom_path_speeds). The last term bounds how much the speed changes: the velocity of a point p
/// is the sum over the path's joints j of qdot_j u_j x (p - o_j), whose rate is at most
/// |qdot_j| (2 Omega |p - o_j| + B) for each, in all at most 3 Omega B, with the levers growing by
/// at most B t over the step (the factor 1 + Omega horizon). Where the joints' motions cancel (a
/// limb jittering at rest, a body turning slowly about a far axis) this is far below B, which
/// sums every dof's speed. Static geoms give 0.
inline double geom_motion_speed_bound(const Geom& geom, const Vector6& twist, const GeomPathSpeeds& path, double horizon) {
  if (geom.body == world_index) return 0.0;
  const Vector3 omega = twist.head<3>();
  const Vector3 centre_velocity = twist.tail<3>() + omega.cross(geom.X_BG.translation);
  return centre_velocity.norm() + omega.norm() * bounding_radius(geom.shape) +
         3.0 * path.turning * path.speed * horizon * (1.0 + path.turning * horizon);
}

/// An upper bound (m/s) on how fast the distance between geoms `a` (world pose `X_a`) and `b`
/// (`X_b`) changes while the tree moves with `v`: their speed bounds `speed_a` and `speed_b`
/// (geom_speed_bound, or the tighter geom_motion_speed_bound) summed, or, when the two lie on one
/// tree and that is less, both taken relative to their common ancestor (see geom_speed_bound).
template <typename Velocity>
double pair_speed_bound(const Model& model, const Data& data, const Geom& a, const Transform& X_a, double speed_a, const Geom& b,
                        const Transform& X_b, double speed_b, const Eigen::MatrixBase<Velocity>& v) {
  const int shared = model.common_ancestor(a.body, b.body);
  if (shared == world_index) return speed_a + speed_b;
  return std::min(speed_a + speed_b, geom_speed_bound(model, data, a, X_a, v, shared) + geom_speed_bound(model, data, b, X_b, v, shared));
}

/// Workspace for conservative advancement on one Model (private buffers, so the caller's Data is
/// left untouched). Sized when made; `advance` never allocates.
class TimeOfImpact {
 public:
  /// Result of one search: the time (s) at which the pair first comes within the tolerance, or
  /// the full horizon when it does not, and the conservative-advancement iterations used.
  struct Result {
    double time = 0.0;
    bool impact = false;
    int iterations = 0;
  };

  explicit TimeOfImpact(const Model& model) : q_(Eigen::VectorXd::Zero(model.nq)) { chain_.reserve(model.bodies.size()); }

  /// The first time in [0, horizon] (s) at which geoms `a` and `b`, starting `distance` apart
  /// (m, > tolerance) with combined speed bound `speed_bound` (m/s), come within `tolerance` (m)
  /// when the tree moves from `q` with constant velocity `v`. Each iteration advances by the
  /// remaining gap over the speed bound, so it never steps past the first contact; it stops
  /// within the tolerance band (tolerance / 2, tolerance].
  template <typename Config, typename Velocity>
  Result advance(const Model& model, const CollisionModel& collision, int a, int b, double distance, double speed_bound,
                 const Eigen::MatrixBase<Config>& q, const Eigen::MatrixBase<Velocity>& v, double horizon, double tolerance,
                 int max_iterations = 100) {
    Result result;
    if (!(speed_bound > 0.0) || distance - tolerance >= speed_bound * horizon) {
      result.time = horizon;
      return result;
    }
    const Geom& geom_a = collision.geoms()[a];
    const Geom& geom_b = collision.geoms()[b];
    double time = 0.0;
    double gap = distance;
    while (gap > tolerance && result.iterations < max_iterations) {
      time += (gap - 0.5 * tolerance) / speed_bound;
      ++result.iterations;
      if (time >= horizon) {
        result.time = horizon;
        return result;
      }
      const Transform pose_a = geom_pose_at(model, geom_a, q, v, time);
      const Transform pose_b = geom_pose_at(model, geom_b, q, v, time);
      gap = signed_distance(geom_a.shape, pose_a, geom_b.shape, pose_b).distance;
    }
    result.time = time;
    result.impact = true;
    return result;
  }

  /// Where geoms `a` and `b` are after `time` (s) of the tree moving with constant velocity `v`
  /// from `q`: their world poses and signed distance (with witness points, world, m).
  struct Placement {
    Transform pose_a;
    Transform pose_b;
    DistanceResult distance;
  };

  /// The Placement of geoms `a` and `b` at `time` (s) along `v` from `q`.
  template <typename Config, typename Velocity>
  Placement placement_at(const Model& model, const CollisionModel& collision, int a, int b, const Eigen::MatrixBase<Config>& q,
                         const Eigen::MatrixBase<Velocity>& v, double time) {
    const Geom& geom_a = collision.geoms()[a];
    const Geom& geom_b = collision.geoms()[b];
    Placement placement;
    placement.pose_a = geom_pose_at(model, geom_a, q, v, time);
    placement.pose_b = geom_pose_at(model, geom_b, q, v, time);
    placement.distance = signed_distance(geom_a.shape, placement.pose_a, geom_b.shape, placement.pose_b);
    return placement;
  }

 private:
  // The world pose of `geom` after `time` (s) along `v` from `q`. Only the joints on the path from
  // its body to the root are integrated and composed, root first, in the order and with the
  // operations of integrate_configuration and update_poses, so the pose has the same bits as
  // theirs.
  template <typename Config, typename Velocity>
  Transform geom_pose_at(const Model& model, const Geom& geom, const Eigen::MatrixBase<Config>& q, const Eigen::MatrixBase<Velocity>& v,
                         double time) {
    if (geom.body == world_index) return geom.X_BG;
    chain_.clear();
    for (int j = geom.body; j != world_index; j = model.bodies[j].parent) chain_.push_back(j);
    Transform X_world;
    for (auto j = chain_.rbegin(); j != chain_.rend(); ++j) {
      const Body& body = model.bodies[*j];
      integrate_joint(body, q, v, time, q_);
      partrace::detail::pose_in_parent(body, q_.data() + body.q_index, X_parent_, free_joint_rotation_);
      X_world = body.parent == world_index ? X_parent_ : X_world * X_parent_;
    }
    return X_world * geom.X_BG;
  }

  Eigen::VectorXd q_;       // (nq) the joints of one chain after `time`; geom_pose_at
  Transform X_parent_;             // one body's pose in its parent; geom_pose_at
  Matrix3 free_joint_rotation_;    // a free joint's R_JB, unused; geom_pose_at
  std::vector<int> chain_;  // bodies from a geom's body to the root; geom_pose_at
};

}  // namespace partrace::geometry
