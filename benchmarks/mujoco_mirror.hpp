#pragma once
/// \file
/// A partrace robot mirrored in MuJoCo, for benchmarks/rtf.cpp. `MujocoMirror` checks that an MJCF
/// model is a partrace World (the same bodies, inertias, joints, motors and geoms, in the same
/// order and at the same poses), then carries states, contact impulses and joint torques between
/// the two engines. Needs MuJoCo (PARTRACE_WITH_MUJOCO).
///
/// The MJCF names its bodies, joints and geoms as partrace does, lists them in partrace's order and
/// puts each body frame on partrace's joint frame. Then qpos is partrace's q (a free joint is
/// [position; quaternion w x y z] in both) and qvel is partrace's v, except that MuJoCo writes a
/// free joint's twist as [linear velocity, world; angular velocity, body] and partrace as
/// [angular velocity, body; linear velocity, world].

#include <partrace/multibody/kinematics.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace partrace::benchmarks {

namespace detail {

[[noreturn]] inline void mismatch(const std::string& what) { throw std::runtime_error("the MJCF model is not partrace's: " + what); }

inline Vector3 vector_at(const mjtNum* values) { return {values[0], values[1], values[2]}; }

inline Matrix3 row_major_matrix_at(const mjtNum* values) { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values); }

// Lengths and angles agree to this (m, rad, or relative for masses and inertias): what printing
// partrace's numbers to 17 digits and MuJoCo's compiler leave of them.
inline constexpr double tolerance = 1e-9;

// Throws unless MuJoCo geom `id` has the type and sizes (m) of partrace's `shape`.
inline void check_shape(const mjModel* model, int id, const geometry::Shape& shape, const std::string& name) {
  const Vector3 size = vector_at(model->geom_size + 3 * id);
  const int type = model->geom_type[id];
  const bool same = std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, geometry::Sphere>) return type == mjGEOM_SPHERE && std::abs(size.x() - s.radius) < tolerance;
        else if constexpr (std::is_same_v<S, geometry::Box>) return type == mjGEOM_BOX && (size - s.half_extents).norm() < tolerance;
        else if constexpr (std::is_same_v<S, geometry::Cylinder>) {
          return type == mjGEOM_CYLINDER && std::abs(size.x() - s.radius) < tolerance && std::abs(size.y() - s.half_length) < tolerance;
        } else if constexpr (std::is_same_v<S, geometry::Capsule>) {
          return type == mjGEOM_CAPSULE && std::abs(size.x() - s.radius) < tolerance && std::abs(size.y() - s.half_length) < tolerance;
        } else if constexpr (std::is_same_v<S, geometry::HalfSpace>) return type == mjGEOM_PLANE;
        else return false;  // disk edges and general convex shapes have no MJCF counterpart
      },
      shape);
  if (!same) mismatch("geom " + name + " has another shape or size");
}

}  // namespace detail

/// A partrace World and the MJCF model that mirrors it (see the file comment).
class MujocoMirror {
 public:
  /// Checks `model` against `world` and leaves `data` at the state `x` (partrace's layout) with its
  /// kinematics computed. Throws std::runtime_error naming the first difference: a body's parent,
  /// mass, centre of mass or inertia; a joint's kind, name, address, axis, damping or armature; a
  /// motor that is not a gear-1 joint motor, or a joint without one; a geom's body, shape, size,
  /// friction or pose at `x`; a colliding MuJoCo geom partrace does not have.
  MujocoMirror(const World& world, const State& x, const mjModel* model, mjData* data) : model_(model) {
    const Model& robot = world.model();
    if (model->nq != robot.nq || model->nv != robot.nv) {
      detail::mismatch("nq, nv = " + std::to_string(model->nq) + ", " + std::to_string(model->nv) + " against partrace's " +
                       std::to_string(robot.nq) + ", " + std::to_string(robot.nv));
    }
    if ((detail::vector_at(model->opt.gravity) - robot.gravity).norm() > detail::tolerance) detail::mismatch("gravity");
    if (model->nbody != robot.body_count() + 1) detail::mismatch("it has " + std::to_string(model->nbody - 1) + " bodies besides the world");
    for (int b = 0; b < robot.body_count(); ++b) check_body(robot, b);
    check_motors();
    write_state(x, data);
    mj_kinematics(model, data);
    check_poses(world, x, data);
    map_colliding_geoms(world);
  }

  /// Writes the partrace state `x` into MuJoCo's qpos and qvel.
  void write_state(const State& x, mjData* data) const {
    for (int i = 0; i < model_->nq; ++i) data->qpos[i] = x.q(i);
    for (int i = 0; i < model_->nv; ++i) data->qvel[i] = x.v(i);
    for (const int dof : free_dofs_) {
      for (int k = 0; k < 3; ++k) {
        data->qvel[dof + k] = x.v(dof + 3 + k);
        data->qvel[dof + 3 + k] = x.v(dof + k);
      }
    }
  }

  /// Reads MuJoCo's qpos and qvel into the partrace state `x` (sized for the World).
  void read_state(const mjData* data, State& x) const {
    for (int i = 0; i < model_->nq; ++i) x.q(i) = data->qpos[i];
    for (int i = 0; i < model_->nv; ++i) x.v(i) = data->qvel[i];
    for (const int dof : free_dofs_) {
      for (int k = 0; k < 3; ++k) {
        x.v(dof + k) = data->qvel[dof + 3 + k];
        x.v(dof + 3 + k) = data->qvel[dof + k];
      }
    }
  }

  /// Writes into `impulse` (one entry per partrace geom) each geom's normal impulse (N s) over
  /// MuJoCo's last step of `step` seconds: its contacts' normal forces times the step.
  void geom_impulses(const mjData* data, double step, std::span<double> impulse) const {
    std::fill(impulse.begin(), impulse.end(), 0.0);
    for (int c = 0; c < data->ncon; ++c) {
      mjtNum force[6];
      mj_contactForce(model_, data, c, force);
      const double normal_impulse = force[0] * step;
      impulse[partrace_geom_[data->contact[c].geom1]] += normal_impulse;
      impulse[partrace_geom_[data->contact[c].geom2]] += normal_impulse;
    }
  }

  /// Sets each motor's control to the generalised force (N m or N) `tau` has at its joint's dof
  /// (partrace's v layout).
  void actuate(const Eigen::VectorXd& tau, mjData* data) const {
    for (int k = 0; k < model_->nu; ++k) data->ctrl[k] = tau(motor_dof_[k]);
  }

 private:
  // Body b of `robot` against the MuJoCo body of its name: parent, inertia, joint.
  void check_body(const Model& robot, int b) {
    const Body& body = robot.bodies[b];
    const int id = mj_name2id(model_, mjOBJ_BODY, body.name.c_str());
    if (id < 0) detail::mismatch("no body " + body.name);
    const int parent = body.parent == world_index ? 0 : mj_name2id(model_, mjOBJ_BODY, robot.bodies[body.parent].name.c_str());
    if (model_->body_parentid[id] != parent) detail::mismatch("body " + body.name + " has another parent");
    const double mass = body.inertia.mass();
    if (std::abs(model_->body_mass[id] - mass) > detail::tolerance * mass) detail::mismatch("body " + body.name + " has another mass");
    if ((detail::vector_at(model_->body_ipos + 3 * id) - body.inertia.com()).norm() > detail::tolerance) {
      detail::mismatch("body " + body.name + " has another centre of mass");
    }
    mjtNum principal_axes[9];
    mju_quat2Mat(principal_axes, model_->body_iquat + 4 * id);
    const Matrix3 axes = detail::row_major_matrix_at(principal_axes);
    const Matrix3 inertia = axes * detail::vector_at(model_->body_inertia + 3 * id).asDiagonal() * axes.transpose();
    const Matrix3 expected = body.inertia.inertia_about_com();
    if ((inertia - expected).norm() > detail::tolerance * expected.norm()) detail::mismatch("body " + body.name + " has another inertia");
    check_joint(robot, body, id);
  }

  // The joint of `body` against MuJoCo body `id`'s: none for a fixed joint, else one of the same
  // kind, name and addresses (a hinge also with partrace's axis, anchor, damping and armature).
  void check_joint(const Model& robot, const Body& body, int id) {
    const int joint_count = model_->body_jntnum[id];
    if (body.joint_type == JointType::fixed) {
      if (joint_count != 0) detail::mismatch("body " + body.name + " is welded in partrace but has a joint");
      return;
    }
    if (joint_count != 1) detail::mismatch("body " + body.name + " needs exactly one joint");
    const int joint = model_->body_jntadr[id];
    const std::string what = "joint " + body.joint_name;
    const char* name = mj_id2name(model_, mjOBJ_JOINT, joint);
    if (name == nullptr || body.joint_name != name) detail::mismatch(what + " has another name");
    if (model_->jnt_qposadr[joint] != body.q_index || model_->jnt_dofadr[joint] != body.v_index) detail::mismatch(what + " sits elsewhere in qpos or qvel");
    const int dof = body.v_index;
    switch (body.joint_type) {
      case JointType::free:
        if (model_->jnt_type[joint] != mjJNT_FREE) detail::mismatch(what + " is not a free joint");
        free_dofs_.push_back(dof);
        return;
      case JointType::revolute:
        if (model_->jnt_type[joint] != mjJNT_HINGE) detail::mismatch(what + " is not a hinge");
        if ((detail::vector_at(model_->jnt_axis + 3 * joint) - body.joint_axis).norm() > detail::tolerance) detail::mismatch(what + " turns about another axis");
        if (detail::vector_at(model_->jnt_pos + 3 * joint).norm() > detail::tolerance) detail::mismatch(what + " is not at its body's origin");
        if (std::abs(model_->dof_damping[dof] - robot.damping(dof)) > detail::tolerance) detail::mismatch(what + " has another damping");
        if (std::abs(model_->dof_armature[dof] - robot.armature(dof)) > detail::tolerance) detail::mismatch(what + " has another armature");
        hinge_dofs_.push_back(dof);
        return;
      default:
        detail::mismatch(what + " is of a kind the mirror does not handle");
    }
  }

  // Every motor drives one hinge with gear 1, and every hinge has one motor.
  void check_motors() {
    for (int k = 0; k < model_->nu; ++k) {
      const int joint = model_->actuator_trnid[2 * k];
      if (model_->actuator_trntype[k] != mjTRN_JOINT || model_->jnt_type[joint] != mjJNT_HINGE || model_->actuator_gear[6 * k] != 1.0) {
        detail::mismatch("actuator " + std::to_string(k) + " is not a gear-1 motor on a hinge");
      }
      motor_dof_.push_back(model_->jnt_dofadr[joint]);
    }
    for (const int dof : hinge_dofs_) {
      if (std::count(motor_dof_.begin(), motor_dof_.end(), dof) != 1) detail::mismatch("dof " + std::to_string(dof) + " needs exactly one motor");
    }
  }

  // The bodies' and partrace geoms' world poses at `data`'s state (that of `x`), and each geom's
  // body, shape and friction.
  void check_poses(const World& world, const State& x, const mjData* data) const {
    const Model& robot = world.model();
    Data kinematics(robot);
    update_poses(robot, kinematics, x.q);
    auto check_pose = [](const Transform& expected, const mjtNum* position, const mjtNum* rotation, const std::string& what) {
      if ((detail::vector_at(position) - expected.translation).norm() > detail::tolerance ||
          (detail::row_major_matrix_at(rotation) - expected.rotation).norm() > detail::tolerance) {
        detail::mismatch(what + " sits elsewhere at the start state (joint axes, zeros or offsets differ)");
      }
    };
    for (int b = 0; b < robot.body_count(); ++b) {
      const int id = mj_name2id(model_, mjOBJ_BODY, robot.bodies[b].name.c_str());
      check_pose(kinematics.X_world[b], data->xpos + 3 * id, data->xmat + 9 * id, "body " + robot.bodies[b].name);
    }
    const auto& geoms = world.collision().geoms();
    std::vector<Transform> geom_poses(geoms.size());
    world.collision().geom_world_poses(kinematics.X_world, geom_poses);
    for (std::size_t g = 0; g < geoms.size(); ++g) {
      const geometry::Geom& geom = geoms[g];
      const int id = mj_name2id(model_, mjOBJ_GEOM, geom.name.c_str());
      if (id < 0) detail::mismatch("no geom " + geom.name);
      const int body = geom.body == world_index ? 0 : mj_name2id(model_, mjOBJ_BODY, robot.bodies[geom.body].name.c_str());
      if (model_->geom_bodyid[id] != body) detail::mismatch("geom " + geom.name + " is on another body");
      detail::check_shape(model_, id, geom.shape, geom.name);
      if (std::abs(model_->geom_friction[3 * id] - geom.material.friction) > detail::tolerance) detail::mismatch("geom " + geom.name + " has another friction");
      check_pose(geom_poses[g], data->geom_xpos + 3 * id, data->geom_xmat + 9 * id, "geom " + geom.name);
    }
  }

  // partrace_geom_ for every MuJoCo geom that may collide (contype or conaffinity set).
  void map_colliding_geoms(const World& world) {
    partrace_geom_.assign(model_->ngeom, -1);
    const auto& geoms = world.collision().geoms();
    for (int id = 0; id < model_->ngeom; ++id) {
      if (model_->geom_contype[id] == 0 && model_->geom_conaffinity[id] == 0) continue;
      const char* name = mj_id2name(model_, mjOBJ_GEOM, id);
      for (std::size_t g = 0; g < geoms.size() && name != nullptr; ++g) {
        if (geoms[g].name == name) partrace_geom_[id] = static_cast<int>(g);
      }
      if (partrace_geom_[id] < 0) detail::mismatch("MuJoCo geom " + std::to_string(id) + " (" + (name ? name : "unnamed") + ") collides but partrace has no such geom");
    }
  }

  const mjModel* model_;
  std::vector<int> free_dofs_;      // first qvel index of each free joint
  std::vector<int> hinge_dofs_;     // qvel index of each hinge
  std::vector<int> motor_dof_;      // per motor: the qvel index of the hinge it drives
  std::vector<int> partrace_geom_;  // per MuJoCo geom: the partrace geom of its name, -1 if it never collides
};

}  // namespace partrace::benchmarks
