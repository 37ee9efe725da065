#pragma once
/// \file
/// Definitions of partrace/contact/contact_solvers.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/contact_solvers.hpp>

namespace partrace::contact {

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

}  // namespace partrace::contact
