#pragma once
/// \file
/// Forward dynamics: joint accelerations from generalised forces.

#include <partrace/multibody/inverse_dynamics.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/multibody/mass_matrix.hpp>

namespace partrace {

/// Joint accelerations qdd = M^-1 (tau + passive - bias) for the kinematics already in `data`.
/// Runs mass_matrix, factor_mass_matrix, bias_forces and passive_forces; fills and returns
/// `data.qdd`.
template <typename ForceVector>
const Eigen::VectorXd& forward_dynamics(const Model& model, Data& data, const Eigen::MatrixBase<ForceVector>& tau) {
  detail::check_size(tau, model.nv, "tau", "forward_dynamics");
  mass_matrix(model, data);
  factor_mass_matrix(model, data);
  bias_forces(model, data);
  passive_forces(model, data);
  data.qdd = tau;
  data.qdd += data.passive_forces - data.bias_forces;
  solve_mass_matrix(model, data, data.qdd);
  return data.qdd;
}

/// Forward dynamics at (q, v): runs forward_kinematics first.
template <typename ConfigVector, typename VelocityVector, typename ForceVector>
const Eigen::VectorXd& forward_dynamics(const Model& model, Data& data, const Eigen::MatrixBase<ConfigVector>& q,
                                        const Eigen::MatrixBase<VelocityVector>& v, const Eigen::MatrixBase<ForceVector>& tau) {
  forward_kinematics(model, data, q, v);
  return forward_dynamics(model, data, tau);
}

}  // namespace partrace
