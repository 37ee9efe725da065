#pragma once
/// \file
/// Definitions of partrace/contact/pgs_contact_solver.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/pgs_contact_solver.hpp>

namespace partrace::contact {

PARTRACE_DECL PgsContactSolver::PgsContactSolver(const ContactProblem& problem, Options options)
    : polygon_(problem.settings().friction_edges),
      options_(options),
      offset_(Eigen::VectorXd::Zero(problem.row_capacity())),
      inverse_blocks_(static_cast<std::size_t>(problem.contact_capacity())),
      mode_matrix_(Eigen::MatrixXd::Zero(problem.row_capacity(), problem.row_capacity())),
      mode_rhs_(Eigen::VectorXd::Zero(problem.row_capacity())),
      guess_(Eigen::VectorXd::Zero(problem.row_capacity())),
      mode_answer_(Eigen::VectorXd::Zero(problem.row_capacity())),
      before_iteration_(Eigen::VectorXd::Zero(problem.row_capacity())),
      held_rows_(static_cast<std::size_t>(problem.row_capacity())),
      mode_unknowns_(static_cast<std::size_t>(problem.row_capacity())),
      dof_matrix_(problem.dof_count(), problem.dof_count()),  // left uninitialised: each use clears its corner
      dof_vector_(problem.dof_count()),
      held_rhs_(Eigen::VectorXd::Zero(problem.row_capacity())),
      held_correction_(Eigen::VectorXd::Zero(problem.row_capacity())),
      row_entry_dofs_(static_cast<std::size_t>(problem.dof_count())),
      row_entries_(problem.dof_count()),
      product_dofs_(Eigen::VectorXd::Zero(problem.dof_count())),
      sweep_dofs_(Eigen::VectorXd::Zero(problem.dof_count())),
      mode_diagonal_(Eigen::VectorXd::Zero(problem.row_capacity())),
      mode_solution_(Eigen::VectorXd::Zero(problem.row_capacity())),
      condition_entry_dofs_(static_cast<std::size_t>(problem.dof_count())),
      condition_entries_(problem.dof_count()),
      dof_pivots_(static_cast<std::size_t>(problem.dof_count())),
      mode_pivots_(static_cast<std::size_t>(problem.row_capacity())),
      product_(Eigen::VectorXd::Zero(problem.row_capacity())) {
  if (options_.max_sweeps < 1)
    throw std::invalid_argument("PgsContactSolver: max_sweeps = " + std::to_string(options_.max_sweeps) + "; need >= 1");
  if (options_.cold_restart_sweeps < 0) {
    throw std::invalid_argument("PgsContactSolver: cold_restart_sweeps = " + std::to_string(options_.cold_restart_sweeps) + "; need >= 0");
  }
  if (!(options_.tolerance > 0.0))
    throw std::invalid_argument("PgsContactSolver: tolerance = " + detail::format_number(options_.tolerance) + "; need > 0");
}

PARTRACE_DECL ContactSolveReport PgsContactSolver::solve(ContactProblem& problem) {
  const int rows = problem.active_row_count();
  if (rows == 0) return {true, 0.0, 0, false};
  const int nl = problem.limit_count();
  const int nc = problem.active_contact_count();
  auto x = problem.impulse().head(rows);
  if (options_.warm_start) {
    problem.warm_start();
  } else {
    x.setZero();
  }
  // b: the row velocities at zero impulse relative to the targets (normal and limit rows).
  auto b = offset_.head(rows);
  b = problem.free_row_velocity().head(rows);
  for (int l = 0; l < nl; ++l) b(l) -= problem.target()(l);
  for (int c = 0; c < nc; ++c) b(problem.normal_row(c)) -= problem.target()(problem.normal_row(c));
  double stopping_impulse = 0.0;
  for (int l = 0; l < nl; ++l) stopping_impulse = std::max(stopping_impulse, -b(l) / problem.delassus_diagonal(l));
  for (int c = 0; c < nc; ++c) {
    const int row = problem.normal_row(c);
    stopping_impulse = std::max(stopping_impulse, -b(row) / problem.delassus_diagonal(row));
    inverse_blocks_[c] = problem.tangent_block(c).inverse();
  }
  double residual = std::numeric_limits<double>::infinity();
  if (options_.warm_start && active_set_solves(problem, b, stopping_impulse, residual)) return report(true, residual, 0);
  int sweeps = 0;
  if (run_sweeps(problem, b, stopping_impulse, options_.max_sweeps, sweeps, residual)) return report(true, residual, sweeps);
  if (options_.warm_start && options_.cold_restart_sweeps > 0) {
    x.setZero();
    int cold_sweeps = 0;
    const bool solved = run_sweeps(problem, b, stopping_impulse, options_.cold_restart_sweeps, cold_sweeps, residual);
    return report(solved, residual, sweeps + cold_sweeps);
  }
  return report(false, residual, sweeps);
}

PARTRACE_DECL ContactSolveReport PgsContactSolver::report(bool solved, double residual, int sweeps) {
  ContactSolveReport result{solved, residual, sweeps, false};
  result.add({"pgs", solved ? LcpStatus::solved : LcpStatus::max_iterations, residual, sweeps, solved});
  return result;
}

PARTRACE_DECL Eigen::Vector2d PgsContactSolver::friction_subproblem(const Eigen::Matrix2d& B, const Eigen::Vector2d& u,
                                                                    double limit) const {
  if (limit <= 0.0) return Eigen::Vector2d::Zero();
  if (polygon_.contains(u, limit)) return u;
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double best_value = std::numeric_limits<double>::infinity();
  for (int j = 0; j < polygon_.edges(); ++j) {
    const Eigen::Vector2d a = limit * polygon_.vertex(j);
    const Eigen::Vector2d edge = limit * polygon_.vertex((j + 1) % polygon_.edges()) - a;
    const Eigen::Vector2d B_edge = B * edge;
    const double s = std::clamp(-B_edge.dot(a - u) / B_edge.dot(edge), 0.0, 1.0);
    const Eigen::Vector2d candidate = a + s * edge;
    const Eigen::Vector2d offset = candidate - u;
    const double value = offset.dot(B * offset);
    if (value < best_value) {
      best_value = value;
      best = candidate;
    }
  }
  return best;
}

}  // namespace partrace::contact
