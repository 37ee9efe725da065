#pragma once
/// \file
/// Definitions of partrace/contact/contact_solvers.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/contact_solvers.hpp>

namespace partrace::contact {

PARTRACE_DECL void ContactSolveReport::add(const SolverAttempt& attempt) {
  if (attempt_count < static_cast<int>(attempts.size())) {
    attempts[attempt_count++] = attempt;
  } else {
    attempts.back() = attempt;
  }
}

PARTRACE_DECL std::string ContactSolveReport::describe() const {
  std::string text;
  for (int k = 0; k < attempt_count; ++k) {
    const SolverAttempt& attempt = attempts[k];
    if (!text.empty()) text += "; ";
    text += std::string(attempt.solver) + ": " + std::string(to_string(attempt.status)) + ", residual " +
            detail::format_number(attempt.residual) + " after " + std::to_string(attempt.iterations) + " iterations, " +
            (attempt.accepted ? "accepted" : "rejected");
  }
  return text.empty() ? "residual " + detail::format_number(residual) + " after " + std::to_string(iterations) + " iterations" : text;
}

PARTRACE_DECL LemkeContactSolver::LemkeContactSolver(const ContactProblem& problem, double tolerance, int max_contacts)
    : edges_(problem.settings().friction_edges),
      tolerance_(checked_tolerance(tolerance)),
      max_contacts_(std::min(checked_max_contacts(max_contacts), problem.contact_capacity())),
      capacity_(lcp_size(max_contacts_, problem.limit_capacity(), edges_)),
      lemke_(capacity_),
      matrix_(Eigen::MatrixXd::Zero(capacity_, capacity_)),
      offset_(Eigen::VectorXd::Zero(capacity_)),
      solution_(Eigen::VectorXd::Zero(capacity_)),
      cosines_(edges_),
      sines_(edges_) {
  const FrictionPolygon polygon(edges_);
  for (int j = 0; j < edges_; ++j) {
    cosines_(j) = polygon.vertex(j).x();
    sines_(j) = polygon.vertex(j).y();
  }
}

PARTRACE_DECL ContactSolveReport LemkeContactSolver::solve(ContactProblem& problem) {
  const int nc = problem.active_contact_count();
  const int nl = problem.limit_count();
  const int nn = nl + nc;
  const int n = lcp_size(nc, nl, edges_);
  auto impulse = problem.impulse();
  if (problem.active_row_count() == 0) return {true, 0.0, 0, false};
  if (nc > max_contacts_) {
    ContactSolveReport report{false, std::numeric_limits<double>::infinity(), 0, false};
    report.add({"lemke", LcpStatus::too_large, report.residual, 0, false});
    return report;
  }
  build(problem, nc, nl, n);
  auto z = solution_.head(n);
  const LcpResult result = lemke_.solve(matrix_.topLeftCorner(n, n), offset_.head(n), z);
  const bool accepted = result.relative_residual <= tolerance_;
  for (int i = 0; i < nn; ++i) impulse(row_of_normal(problem, i)) = z(i);
  for (int c = 0; c < nc; ++c) {
    const auto beta = z.segment(nn + c * edges_, edges_);
    impulse(problem.tangent_row(c)) = beta.dot(cosines_);
    impulse(problem.tangent_row(c) + 1) = beta.dot(sines_);
  }
  ContactSolveReport report{accepted, result.relative_residual, result.iterations, false};
  report.add({"lemke", result.status, result.relative_residual, result.iterations, accepted});
  return report;
}

PARTRACE_DECL int LemkeContactSolver::checked_max_contacts(int max_contacts) {
  if (max_contacts < 1) throw std::invalid_argument("LemkeContactSolver: max_contacts = " + std::to_string(max_contacts) + "; need >= 1");
  return max_contacts;
}

PARTRACE_DECL double LemkeContactSolver::checked_tolerance(double tolerance) {
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    throw std::invalid_argument("LemkeContactSolver: tolerance = " + detail::format_number(tolerance) +
                                " is invalid; need a finite value > 0");
  }
  return tolerance;
}

PARTRACE_DECL int LemkeContactSolver::row_of_normal(const ContactProblem& problem, int i) {
  const int nl = problem.limit_count();
  return i < nl ? i : problem.normal_row(i - nl);
}

PARTRACE_DECL void LemkeContactSolver::build(const ContactProblem& problem, int nc, int nl, int n) {
  const int nn = nl + nc;
  const auto G = problem.active_delassus();
  const auto free_velocity = problem.free_row_velocity();
  const auto target = problem.target();
  auto A = matrix_.topLeftCorner(n, n);
  A.setZero();
  const int beta0 = nn;
  const int gamma0 = nn + nc * edges_;
  for (int i = 0; i < nn; ++i) {
    const int ri = row_of_normal(problem, i);
    for (int j = 0; j < nn; ++j) A(i, j) = G(ri, row_of_normal(problem, j));
    for (int c = 0; c < nc; ++c) {
      const int tangent = problem.tangent_row(c);
      for (int e = 0; e < edges_; ++e) {
        const double value = G(ri, tangent) * cosines_(e) + G(ri, tangent + 1) * sines_(e);
        A(i, beta0 + c * edges_ + e) = value;
        A(beta0 + c * edges_ + e, i) = value;
      }
    }
    offset_(i) = free_velocity(ri) - target(ri);
  }
  for (int c = 0; c < nc; ++c) {
    for (int d = 0; d < nc; ++d) {
      const Eigen::Matrix2d block = G.block<2, 2>(problem.tangent_row(c), problem.tangent_row(d));
      for (int e = 0; e < edges_; ++e) {
        const Eigen::RowVector2d left(cosines_(e), sines_(e));
        const Eigen::RowVector2d projected = left * block;
        for (int f = 0; f < edges_; ++f) {
          A(beta0 + c * edges_ + e, beta0 + d * edges_ + f) = projected.x() * cosines_(f) + projected.y() * sines_(f);
        }
      }
    }
    for (int e = 0; e < edges_; ++e) {
      const int row = beta0 + c * edges_ + e;
      A(row, gamma0 + c) = 1.0;
      A(gamma0 + c, row) = -1.0;
      offset_(row) = free_velocity(problem.tangent_row(c)) * cosines_(e) + free_velocity(problem.tangent_row(c) + 1) * sines_(e);
    }
    A(gamma0 + c, nl + c) = problem.contacts()[c].friction;
    offset_(gamma0 + c) = 0.0;
  }
}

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
      row_entries_(problem.dof_count()) {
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
  const auto G = problem.active_delassus();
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
  for (int l = 0; l < nl; ++l) stopping_impulse = std::max(stopping_impulse, -b(l) / G(l, l));
  for (int c = 0; c < nc; ++c) {
    const int row = problem.normal_row(c);
    stopping_impulse = std::max(stopping_impulse, -b(row) / G(row, row));
    const int tangent = problem.tangent_row(c);
    inverse_blocks_[c] = G.block<2, 2>(tangent, tangent).inverse();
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
