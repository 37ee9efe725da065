#pragma once
/// \file
/// Joint-space inertia: the composite-rigid-body algorithm and a tree-sparse factorisation.

#include <partrace/multibody/data.hpp>

#include <cmath>
#include <span>
#include <stdexcept>

namespace partrace {

/// Composite-rigid-body algorithm: fills `data.mass_matrix` (nv x nv, symmetric, armature on the
/// diagonal) and `data.composite_inertia` (of the bodies with a dof at or above them; the others
/// keep their own inertia). Needs the poses from forward_kinematics.
inline const Eigen::MatrixXd& mass_matrix(const Model& model, Data& data) {
  Eigen::MatrixXd& M = data.mass_matrix;
  // Whether body b or one of its ancestors has a dof: the composite inertia of a body that has
  // none (a base welded to the world) and the forces carried up into it are never read.
  const auto carries_dofs = [&model](int b) {
    for (; b != world_index; b = model.bodies[b].parent) {
      if (model.bodies[b].nv > 0) return true;
    }
    return false;
  };
  for (int i = 0; i < model.body_count(); ++i) data.composite_inertia[i] = model.bodies[i].inertia;
  for (int i = model.body_count() - 1; i >= 0; --i) {
    const Body& body = model.bodies[i];
    if (body.parent != world_index && carries_dofs(body.parent)) {
      data.composite_inertia[body.parent] += data.composite_inertia[i].expressed_in(data.X_parent[i]);
    }
    // The dofs on the path from i's parent to the root, each an entry of M in every row of i.
    const std::size_t ancestor_dofs = body.nv > 0 ? model.ancestors_of_dof(body.v_index).size() : 0;
    for (int k = 0; k < body.nv; ++k) {
      const int row = body.v_index + k;
      // F: the spatial force needed to accelerate the subtree of i along dof `row`, carried up
      // the tree; its projection onto each ancestor dof is one entry of M.
      Vector6 force = data.composite_inertia[i] * detail::motion_subspace_column(body.joint_type, body.joint_axis, data.joint_rotation[i], k);
      for (int kk = 0; kk <= k; ++kk) {
        const double entry = detail::project_force(body.joint_type, body.joint_axis, data.joint_rotation[i], kk, force);
        M(row, body.v_index + kk) = entry;
        M(body.v_index + kk, row) = entry;
      }
      std::size_t entries_left = ancestor_dofs;
      for (int j = i; entries_left > 0;) {
        force = data.X_parent[j].act_force(force);
        j = model.bodies[j].parent;
        const Body& ancestor = model.bodies[j];
        for (int kk = 0; kk < ancestor.nv; ++kk) {
          const double entry = detail::project_force(ancestor.joint_type, ancestor.joint_axis, data.joint_rotation[j], kk, force);
          M(row, ancestor.v_index + kk) = entry;
          M(ancestor.v_index + kk, row) = entry;
        }
        entries_left -= static_cast<std::size_t>(ancestor.nv);
      }
    }
  }
  M.diagonal() += model.armature;
  return M;
}

/// Factors `data.mass_matrix` as L^T D L exploiting the tree's sparsity (Featherstone's LTDL):
/// `data.mass_matrix_factor` holds D on its diagonal and L below it. Needs mass_matrix. Throws
/// std::runtime_error if the matrix is not positive definite (a degenerate model).
inline const RowMajorMatrix& factor_mass_matrix(const Model& model, Data& data) {
  RowMajorMatrix& H = data.mass_matrix_factor;
  // Only the entries (k, k) and (k, ancestor of k) of either matrix are ever non-zero, so only
  // they are copied: the rest of the lower triangle (most of it for a model of many trees, such
  // as 22 humanoids, whose dense copy cost 8 % of a step) stays zero from Data's construction.
  for (int k = 0; k < model.nv; ++k) {
    H(k, k) = data.mass_matrix(k, k);
    for (const int i : model.ancestors_of_dof(k)) H(k, i) = data.mass_matrix(k, i);
  }
  // Row k's entries are contiguous; the ancestors of ancestor i of k are the rest of k's list
  // after i, and when that list is one run of consecutive dofs (a chain), they are the dofs
  // below i down to its last one.
  const Eigen::Index stride = H.outerStride();
  for (int k = model.nv - 1; k >= 0; --k) {
    const double pivot = H(k, k);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) {
      throw std::runtime_error("factor_mass_matrix: the mass matrix is not positive definite at dof " + std::to_string(k));
    }
    const std::span<const int> ancestors = model.ancestors_of_dof(k);
    if (ancestors.empty()) continue;
    const bool chain = ancestors.front() - ancestors.back() == static_cast<int>(ancestors.size()) - 1;
    double* const row_k = H.data() + k * stride;
    for (std::size_t m = 0; m < ancestors.size(); ++m) {
      const int i = ancestors[m];
      const double ratio = row_k[i] / pivot;
      double* const row_i = H.data() + i * stride;
      row_i[i] -= ratio * row_k[i];
      if (chain) {
        for (int j = i - 1; j >= ancestors.back(); --j) row_i[j] -= ratio * row_k[j];
      } else {
        for (std::size_t n = m + 1; n < ancestors.size(); ++n) row_i[ancestors[n]] -= ratio * row_k[ancestors[n]];
      }
      row_k[i] = ratio;
    }
  }
  return H;
}

/// Solves M x = b in place with the factors from factor_mass_matrix; `x` holds b on entry.
/// Works on a vector or on each column of a matrix with nv rows.
template <typename Derived>
void solve_mass_matrix(const Model& model, const Data& data, Eigen::MatrixBase<Derived>& x) {
  const RowMajorMatrix& H = data.mass_matrix_factor;
  if (x.rows() != model.nv) {
    throw std::invalid_argument("solve_mass_matrix: right-hand side has " + std::to_string(x.rows()) +
                                " rows, the model expects " + std::to_string(model.nv));
  }
  if constexpr (Derived::ColsAtCompileTime == 1) {
    // A vector: scalar loops, without the per-row block expressions of the matrix case.
    for (int i = model.nv - 1; i >= 0; --i) {
      const double xi = x(i);
      for (const int j : model.ancestors_of_dof(i)) x(j) -= H(i, j) * xi;
    }
    for (int i = 0; i < model.nv; ++i) {
      double xi = x(i) / H(i, i);
      for (const int j : model.ancestors_of_dof(i)) xi -= H(i, j) * x(j);
      x(i) = xi;
    }
  } else {
    for (int i = model.nv - 1; i >= 0; --i) {
      for (const int j : model.ancestors_of_dof(i)) x.row(j) -= H(i, j) * x.row(i);
    }
    for (int i = 0; i < model.nv; ++i) x.row(i) /= H(i, i);
    for (int i = 0; i < model.nv; ++i) {
      for (const int j : model.ancestors_of_dof(i)) x.row(i) -= H(i, j) * x.row(j);
    }
  }
}

/// scale_by_inverse_mass_factor on one kinematic tree's columns: `A` (rows x span) holds the
/// columns of dofs first_dof .. first_dof + span - 1, which must be a whole tree (every ancestor
/// of each of its dofs among them), as a Jacobian's rows are zero outside their bodies' trees.
template <typename Derived>
void scale_tree_by_inverse_mass_factor(const Model& model, const Data& data, int first_dof, Eigen::MatrixBase<Derived>& A) {
  const RowMajorMatrix& H = data.mass_matrix_factor;
  const int end_dof = first_dof + static_cast<int>(A.cols());
  if (first_dof < 0 || end_dof > model.nv) {
    throw std::invalid_argument("scale_tree_by_inverse_mass_factor: dofs " + std::to_string(first_dof) + " to " + std::to_string(end_dof - 1) +
                                " of a model with " + std::to_string(model.nv));
  }
  if constexpr (Derived::InnerStrideAtCompileTime == 1 && !Derived::IsRowMajor) {
    // Contiguous columns: plain loops over their entries, which for a few contact rows cost
    // less than the column expressions' set-up.
    const Eigen::Index rows = A.rows();
    const Eigen::Index stride = A.outerStride();
    double* const entries = A.derived().data();
    const auto column = [&](int dof) { return entries + (dof - first_dof) * stride; };
    for (int i = end_dof - 1; i >= first_dof; --i) {
      const double* column_i = column(i);
      for (const int j : model.ancestors_of_dof(i)) {
        const double factor = H(i, j);
        double* column_j = column(j);
        for (Eigen::Index r = 0; r < rows; ++r) column_j[r] -= factor * column_i[r];
      }
    }
    for (int i = first_dof; i < end_dof; ++i) {
      const double scale = 1.0 / std::sqrt(H(i, i));
      double* column_i = column(i);
      for (Eigen::Index r = 0; r < rows; ++r) column_i[r] *= scale;
    }
  } else if constexpr (Derived::InnerStrideAtCompileTime == 1 && Derived::IsRowMajor) {
    // Contiguous rows (a contact problem's S, a tree's gathered rows): each row takes the column
    // operations on its own entries, in the same order as column by column (an entry's updates
    // come from the dofs below it, last first, each final by then), so the result is the same to
    // the bit while the work stays within one row instead of striding across all of them.
    // Rows are taken three at a time (a contact's normal and tangent rows share their pattern of
    // zeros), their updates interleaved: independent chains the processor overlaps, each row's
    // operations the same and in the same order as alone.
    const Eigen::Index stride = A.outerStride();
    Eigen::Index r = 0;
    for (; r + 3 <= A.rows(); r += 3) {
      double* const row_0 = A.derived().data() + r * stride;  // dof k at row_0[k - first_dof]
      double* const row_1 = row_0 + stride;
      double* const row_2 = row_1 + stride;
      for (int i = end_dof - 1; i >= first_dof; --i) {
        const double entry_0 = row_0[i - first_dof];
        const double entry_1 = row_1[i - first_dof];
        const double entry_2 = row_2[i - first_dof];
        if (entry_0 == 0.0 && entry_1 == 0.0 && entry_2 == 0.0) continue;
        for (const int j : model.ancestors_of_dof(i)) {
          const double factor = H(i, j);
          if (entry_0 != 0.0) row_0[j - first_dof] -= factor * entry_0;
          if (entry_1 != 0.0) row_1[j - first_dof] -= factor * entry_1;
          if (entry_2 != 0.0) row_2[j - first_dof] -= factor * entry_2;
        }
      }
    }
    for (; r < A.rows(); ++r) {
      double* const row = A.derived().data() + r * stride;  // dof k at row[k - first_dof]
      for (int i = end_dof - 1; i >= first_dof; --i) {
        const double entry = row[i - first_dof];
        if (entry == 0.0) continue;
        for (const int j : model.ancestors_of_dof(i)) row[j - first_dof] -= H(i, j) * entry;
      }
    }
    for (int i = first_dof; i < end_dof; ++i) {
      const double scale = 1.0 / std::sqrt(H(i, i));
      double* entry = A.derived().data() + (i - first_dof);  // column i - first_dof, a row apart
      for (Eigen::Index r = 0; r < A.rows(); ++r, entry += stride) *entry *= scale;
    }
  } else {
    for (int i = end_dof - 1; i >= first_dof; --i) {
      for (const int j : model.ancestors_of_dof(i)) A.col(j - first_dof) -= H(i, j) * A.col(i - first_dof);
    }
    for (int i = first_dof; i < end_dof; ++i) A.col(i - first_dof) *= 1.0 / std::sqrt(H(i, i));
  }
}

/// With M = L^T D L from factor_mass_matrix, replaces the rows x nv matrix `A` by A L^-1 D^-1/2
/// in place (column operations along the tree), so that A M^-1 A^T = (A L^-1 D^-1/2)(...)^T: the
/// first half of a solve, applied to a constraint Jacobian from the right.
template <typename Derived>
void scale_by_inverse_mass_factor(const Model& model, const Data& data, Eigen::MatrixBase<Derived>& A) {
  if (A.cols() != model.nv) {
    throw std::invalid_argument("scale_by_inverse_mass_factor: the matrix has " + std::to_string(A.cols()) + " columns, the model expects " +
                                std::to_string(model.nv));
  }
  scale_tree_by_inverse_mass_factor(model, data, 0, A);
}

/// The second half of that solve: replaces the nv-vector `x` by L^-1 D^-1/2 x in place, so that
/// M^-1 A^T y = L^-1 D^-1/2 (A L^-1 D^-1/2)^T y.
template <typename Derived>
void unscale_by_inverse_mass_factor(const Model& model, const Data& data, Eigen::MatrixBase<Derived>& x) {
  const RowMajorMatrix& H = data.mass_matrix_factor;
  if (x.rows() != model.nv) {
    throw std::invalid_argument("unscale_by_inverse_mass_factor: the vector has " + std::to_string(x.rows()) + " rows, the model expects " +
                                std::to_string(model.nv));
  }
  for (int i = 0; i < model.nv; ++i) x(i) /= std::sqrt(H(i, i));
  for (int i = 0; i < model.nv; ++i) {
    double xi = x(i);
    for (const int j : model.ancestors_of_dof(i)) xi -= H(i, j) * x(j);
    x(i) = xi;
  }
}

/// Overload for temporaries such as `Eigen::Ref` or blocks.
template <typename Derived>
void solve_mass_matrix(const Model& model, const Data& data, Eigen::MatrixBase<Derived>&& x) {
  solve_mass_matrix(model, data, x);
}

}  // namespace partrace
