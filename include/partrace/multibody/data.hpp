#pragma once
/// \file
/// `Data`: the mutable workspace of one simulation of a Model. Every buffer is sized here, so the
/// algorithms that fill it never allocate.

#include <partrace/multibody/model.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace partrace {

/// A dense matrix stored row after row.
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Per-particle workspace for a Model. Each field says which algorithm fills it; all spatial
/// quantities of a body are in that body's frame unless the name says world.
struct Data {
  /// Sizes every buffer for `model`; the model must outlive nothing here (Data keeps no reference).
  explicit Data(const Model& model)
      : q(Eigen::VectorXd::Zero(model.nq)),
        v(Eigen::VectorXd::Zero(model.nv)),
        X_parent(model.body_count()),
        X_world(model.body_count()),
        joint_rotation(model.body_count(), Matrix3::Identity()),
        velocity(model.body_count(), Vector6::Zero()),
        velocity_product(model.body_count(), Vector6::Zero()),
        acceleration(model.body_count(), Vector6::Zero()),
        body_force(model.body_count(), Vector6::Zero()),
        composite_inertia(model.body_count()),
        mass_matrix(Eigen::MatrixXd::Zero(model.nv, model.nv)),
        mass_matrix_factor(RowMajorMatrix::Zero(model.nv, model.nv)),
        bias_forces(Eigen::VectorXd::Zero(model.nv)),
        tau(Eigen::VectorXd::Zero(model.nv)),
        qdd(Eigen::VectorXd::Zero(model.nv)),
        passive_forces(Eigen::VectorXd::Zero(model.nv)),
        midpoint_v(Eigen::VectorXd::Zero(model.nv)),
        midpoint_velocity(model.body_count(), Vector6::Zero()),
        midpoint_velocity_product(model.body_count(), Vector6::Zero()) {
    // The tree-sparse algorithms read each dof's ancestors from the model's lists; a Model not
    // made by ModelBuilder may lack them, and would be factored as if its dofs had no ancestors.
    if (model.dof_ancestor_offsets.size() != static_cast<std::size_t>(model.nv) + 1 ||
        model.dof_ancestors.size() != static_cast<std::size_t>(model.dof_ancestor_offsets.back())) {
      throw std::invalid_argument("Data: the model's dof_ancestors are not filled (" + std::to_string(model.dof_ancestor_offsets.size()) +
                                  " offsets for " + std::to_string(model.nv) + " dofs); make the Model with ModelBuilder");
    }
  }

  Eigen::VectorXd q;                        ///< (nq) configuration, copied by forward_kinematics
  Eigen::VectorXd v;                        ///< (nv) velocity, copied by forward_kinematics
  std::vector<Transform> X_parent;          ///< (bodies) X_PB, pose in the parent (world for roots); forward_kinematics
  std::vector<Transform> X_world;           ///< (bodies) X_WB, pose in the world; forward_kinematics
  std::vector<Matrix3> joint_rotation;      ///< (bodies) R_JB of free joints (identity otherwise); forward_kinematics
  std::vector<Vector6> velocity;            ///< (bodies) body twist, body frame; forward_kinematics
  std::vector<Vector6> velocity_product;    ///< (bodies) v x (S qdot), the velocity-product acceleration; forward_kinematics
  std::vector<Vector6> acceleration;        ///< (bodies) spatial acceleration incl. gravity offset; inverse_dynamics
  std::vector<Vector6> body_force;          ///< (bodies) net spatial force transmitted by the joint; inverse_dynamics
  std::vector<SpatialInertia> composite_inertia;  ///< (bodies) inertia of the subtree, body frame (a body without a dof at or above it: its own); mass_matrix
  Eigen::MatrixXd mass_matrix;              ///< (nv x nv) joint-space inertia incl. armature, symmetric; mass_matrix
  /// (nv x nv) tree-sparse L^T D L factors of the mass matrix, stored by rows (a dof's row of L
  /// holds its ancestors' entries); factor_mass_matrix
  RowMajorMatrix mass_matrix_factor;
  Eigen::VectorXd bias_forces;              ///< (nv) C(q, v) v + g(q); bias_forces
  Eigen::VectorXd tau;                      ///< (nv) generalised force; inverse_dynamics
  Eigen::VectorXd qdd;                      ///< (nv) generalised acceleration; forward_dynamics
  Eigen::VectorXd passive_forces;           ///< (nv) joint damping and spring forces -d qdot - k (q - q_ref); passive_forces
  Eigen::VectorXd midpoint_v;               ///< (nv) scratch: mid-step velocity, then M^-1 of the force at it; midpoint_velocity
  std::vector<Vector6> midpoint_velocity;   ///< (bodies) body twists at the mid-step velocity; midpoint_velocity
  std::vector<Vector6> midpoint_velocity_product;  ///< (bodies) their velocity products; midpoint_velocity
};

}  // namespace partrace
