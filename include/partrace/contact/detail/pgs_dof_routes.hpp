#pragma once
/// \file
/// Internal to pgs_contact_solver.hpp, which includes it: PgsContactSolver's active-set systems
/// solved in the dofs by Woodbury's identity on G = S S^T + R (the held rows' and the sliding
/// modes'), member templates whose declarations there say what each does.

#include <partrace/contact/pgs_contact_solver.hpp>

namespace partrace::contact {

template <typename Offset, typename Vector>
bool PgsContactSolver::solve_sliding_modes_in_dofs(const ContactProblem& problem, const Offset& b, int unknowns, Vector& y) {
  const DofRange dofs = problem.solver_dofs();
  const auto R = problem.regularization();
  auto diagonal = mode_diagonal_.head(unknowns);
  for (int e = 0; e < unknowns; ++e) {
    const ModeUnknown& unknown = mode_unknowns_[e];
    double entry = 0.0;
    for (int p = 0; p < unknown.condition_count; ++p) {
      for (int q = 0; q < unknown.row_count; ++q) {
        if (unknown.condition_rows[p] == unknown.rows[q]) entry += unknown.condition_weights[p] * unknown.weights[q] * R(unknown.rows[q]);
      }
    }
    if (!(entry > 0.0)) return false;
    diagonal(e) = entry;
  }
  // A combination of rows of S (one contact's: they share its trees' dofs), its nonzero
  // entries and their dofs relative to dofs.first written to `at` and `values`; their count.
  const auto combine = [&](const int* rows, const double* weights, int count, std::vector<int>& at, Eigen::VectorXd& values) {
    int entries = 0;
    for (const DofRange& span : problem.row_tree_dofs(rows[0])) {
      for (int dof = span.first; dof < span.end; ++dof) {
        double value = 0.0;
        for (int k = 0; k < count; ++k) value += weights[k] * problem.scaled_entry(rows[k], dof);
        if (value == 0.0) continue;
        at[entries] = dof - dofs.first;
        values(entries++) = value;
      }
    }
    return entries;
  };
  const auto impulse_combination = [&](int u) {
    const ModeUnknown& unknown = mode_unknowns_[u];
    return combine(unknown.rows.data(), unknown.weights.data(), unknown.row_count, row_entry_dofs_, row_entries_);
  };
  const auto condition_combination = [&](int e) {
    const ModeUnknown& unknown = mode_unknowns_[e];
    return combine(unknown.condition_rows.data(), unknown.condition_weights.data(), unknown.condition_count, condition_entry_dofs_,
                   condition_entries_);
  };
  auto K = dof_matrix_.topLeftCorner(dofs.size(), dofs.size());
  K.setZero();
  K.diagonal().setOnes();
  for (int e = 0; e < unknowns; ++e) {
    const int impulse_count = impulse_combination(e);
    const int condition_count = condition_combination(e);
    for (int i = 0; i < impulse_count; ++i) {
      const double weighted = row_entries_(i) / diagonal(e);
      for (int j = 0; j < condition_count; ++j) K(row_entry_dofs_[i], condition_entry_dofs_[j]) += weighted * condition_entries_(j);
    }
  }
  if (!detail::lu_in_place(K, dof_pivots_)) return false;
  auto s = dof_vector_.head(dofs.size());
  // z = A^-1 c, by the identity.
  const auto solve = [&](const auto& c, auto& z) {
    s.setZero();
    for (int u = 0; u < unknowns; ++u) {
      const int count = impulse_combination(u);
      const double load = c(u) / diagonal(u);
      for (int i = 0; i < count; ++i) s(row_entry_dofs_[i]) += load * row_entries_(i);
    }
    detail::lu_solve(K, dof_pivots_, s);
    for (int e = 0; e < unknowns; ++e) {
      const int count = condition_combination(e);
      double moved = 0.0;
      for (int j = 0; j < count; ++j) moved += condition_entries_(j) * s(condition_entry_dofs_[j]);
      z(e) = (c(e) - moved) / diagonal(e);
    }
  };
  // The impulses of the unknowns' values z, in y.
  const auto spread = [&](const auto& z) {
    y.setZero();
    for (int u = 0; u < unknowns; ++u) {
      const ModeUnknown& column = mode_unknowns_[u];
      for (int q = 0; q < column.row_count; ++q) y(column.rows[q]) += column.weights[q] * z(u);
    }
  };
  auto c = held_rhs_.head(unknowns);
  for (int e = 0; e < unknowns; ++e) {
    const ModeUnknown& condition = mode_unknowns_[e];
    double offset = 0.0;
    for (int p = 0; p < condition.condition_count; ++p) offset += condition.condition_weights[p] * b(condition.condition_rows[p]);
    c(e) = -offset;
  }
  auto z = mode_solution_.head(unknowns);
  solve(c, z);
  // One step of refinement: c - A z, with A z = C G W z through S.
  spread(z);
  auto product = product_.head(y.size());
  problem.multiply_delassus(y, product, product_dofs_.head(problem.dof_count()));
  for (int e = 0; e < unknowns; ++e) {
    const ModeUnknown& condition = mode_unknowns_[e];
    for (int p = 0; p < condition.condition_count; ++p) c(e) -= condition.condition_weights[p] * product(condition.condition_rows[p]);
  }
  auto correction = held_correction_.head(unknowns);
  solve(c, correction);
  z += correction;
  spread(z);
  return y.allFinite();
}

inline bool PgsContactSolver::sliding_dofs_cost_less(const ContactProblem& problem, int unknowns) const {
  const double count = unknowns;
  const double dense = count * count * count / 3.0;
  const double dofs = problem.solver_dofs().size();
  double in_dofs = dofs * dofs * dofs / 3.0;
  for (int u = 0; u < unknowns && dofs_cost_share * in_dofs < dense; ++u) {
    double span = 0.0;
    for (const DofRange& range : problem.row_tree_dofs(mode_unknowns_[u].rows[0])) span += range.size();
    in_dofs += span * span + 4.0 * span;
  }
  return dofs_cost_share * in_dofs < dense;
}

inline bool PgsContactSolver::dofs_cost_less(const ContactProblem& problem, int held) const {
  const double rows = held;
  const double dense = rows * rows * rows / 6.0;
  const double dofs = problem.solver_dofs().size();
  double in_dofs = dofs * dofs * dofs / 6.0;
  for (int i = 0; i < held && dofs_cost_share * in_dofs < dense; ++i) {
    const int row = held_rows_[i];
    if (!(problem.regularization()(row) > 0.0)) return false;
    const double span = problem.row_dofs(row).size();
    in_dofs += 0.5 * span * span + 2.0 * span;
  }
  return dofs_cost_share * in_dofs < dense;
}

template <typename Vector>
bool PgsContactSolver::solve_held_rows_in_dofs(const ContactProblem& problem, int held, Vector& y) {
  const DofRange dofs = problem.solver_dofs();
  const auto R = problem.regularization();
  auto K = dof_matrix_.topLeftCorner(dofs.size(), dofs.size());
  auto u = dof_vector_.head(dofs.size());
  // Row `row`'s nonzero entries of S and their dofs (relative to dofs.first), ascending.
  const auto gather = [&](int row) {
    int count = 0;
    for (const DofRange& span : problem.row_tree_dofs(row)) {
      for (int dof = span.first; dof < span.end; ++dof) {
        const double entry = problem.scaled_entry(row, dof);
        if (entry == 0.0) continue;
        row_entry_dofs_[count] = dof - dofs.first;
        row_entries_(count++) = entry;
      }
    }
    return count;
  };
  K.setZero();
  K.diagonal().setOnes();
  for (int i = 0; i < held; ++i) {
    const int row = held_rows_[i];
    const int count = gather(row);
    const double weight = 1.0 / R(row);
    for (int p = 0; p < count; ++p) {
      const double weighted = weight * row_entries_(p);
      auto column = K.col(row_entry_dofs_[p]);
      for (int q = p; q < count; ++q) column(row_entry_dofs_[q]) += weighted * row_entries_(q);
    }
  }
  if (!detail::cholesky_in_place(K)) return false;
  // z = G_HH^-1 c on the held rows, by the identity.
  const auto solve = [&](const auto& c, auto& z) {
    u.setZero();
    for (int i = 0; i < held; ++i) {
      const int row = held_rows_[i];
      const int count = gather(row);
      const double load = c(row) / R(row);
      for (int p = 0; p < count; ++p) u(row_entry_dofs_[p]) += load * row_entries_(p);
    }
    K.template triangularView<Eigen::Lower>().solveInPlace(u);
    K.template triangularView<Eigen::Lower>().transpose().solveInPlace(u);
    for (int i = 0; i < held; ++i) {
      const int row = held_rows_[i];
      const int count = gather(row);
      double moved = 0.0;
      for (int p = 0; p < count; ++p) moved += row_entries_(p) * u(row_entry_dofs_[p]);
      z(row) = (c(row) - moved) / R(row);
    }
  };
  auto c = held_rhs_.head(y.size());
  auto correction = held_correction_.head(y.size());
  c = y;
  solve(c, y);
  if (problem.delassus_formed()) {
    const auto G = problem.active_delassus();
    for (int i = 0; i < held; ++i) {
      const int row = held_rows_[i];
      c(row) -= G.col(row).dot(y);  // y is zero off the held rows
    }
  } else {
    auto product = product_.head(y.size());
    problem.multiply_delassus(y, product, product_dofs_.head(problem.dof_count()));
    for (int i = 0; i < held; ++i) c(held_rows_[i]) -= product(held_rows_[i]);
  }
  solve(c, correction);
  for (int i = 0; i < held; ++i) y(held_rows_[i]) += correction(held_rows_[i]);
  return true;
}

}  // namespace partrace::contact
