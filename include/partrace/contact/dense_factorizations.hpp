#pragma once
/// \file
/// Dense factorisations sized for contact problems (tens to a few hundred unknowns), in place on
/// Eigen blocks and without allocation: Cholesky for the held rows' symmetric systems, LU with
/// partial pivoting (factors and row swaps kept, so one factorisation serves several solves) for
/// the sliding modes' systems.

#include <Eigen/Core>

#include <cmath>
#include <utility>
#include <vector>

namespace partrace::contact::detail {

// Systems up to this size are factored by plain loops: for a few contacts (a walker's 3 rows, a
// quadruped's 12) the set-up of Eigen's matrix-vector kernel, once per column, costs more than
// the arithmetic (a walker's 3 x 3 factorisation and its two solves took 2 % of its step).
inline constexpr Eigen::Index small_cholesky_rows = 16;

// cholesky_in_place for at most small_cholesky_rows rows. Each entry takes the same operations
// in the same order as Eigen's column-major matrix-vector kernel takes them for the update in
// cholesky_in_place (below 128 columns: the row's products summed in column order from zero,
// then subtracted), so both give the same bits (checked with the Release flags, SSE2 without
// FMA, on every benchmark scene; a build that contracts a * b + c may differ in the last bit).
template <typename Block>
inline bool small_cholesky_in_place(Block& block) {
  const Eigen::Index n = block.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < j; ++k) sum += block(i, k) * block(j, k);
      block(i, j) -= sum;
    }
    const double pivot = block(j, j);
    if (!(pivot > 0.0)) return false;
    const double root = std::sqrt(pivot);
    block(j, j) = root;
    for (Eigen::Index i = j + 1; i < n; ++i) block(i, j) /= root;
  }
  return true;
}

// Solves L L^T x = v in place with L from cholesky_in_place (the lower triangle of `factor`):
// `v` holds the right-hand side on entry, x on return. Up to small_solve_rows rows by plain loops
// in the order of Eigen's triangular kernels (forward: each non-zero entry divided, then taken
// from those below it; backward: a row's products, at most three, summed in order, subtracted,
// and a non-zero entry divided), so the bits are those of Eigen's solves, which take larger
// systems.
inline constexpr Eigen::Index small_solve_rows = 4;

template <typename Factor, typename Vector>
inline void cholesky_solve_in_place(const Factor& factor, Vector& v) {
  const Eigen::Index n = factor.rows();
  if (n > small_solve_rows) {
    factor.template triangularView<Eigen::Lower>().solveInPlace(v);
    factor.template triangularView<Eigen::Lower>().transpose().solveInPlace(v);
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (v(i) == 0.0) continue;
    v(i) /= factor(i, i);
    for (Eigen::Index s = i + 1; s < n; ++s) v(s) -= v(i) * factor(s, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    if (i + 1 < n) {
      double sum = factor(i + 1, i) * v(i + 1);
      for (Eigen::Index k = i + 2; k < n; ++k) sum += factor(k, i) * v(k);
      v(i) -= sum;
    }
    if (v(i) != 0.0) v(i) /= factor(i, i);
  }
}

// The Cholesky factor L of the symmetric positive definite `block` (read from its lower
// triangle), written over that triangle; false at a pivot that is not positive. Left-looking, one
// column at a time from the columns before it: on the contact problems' sizes (12 to 100 rows)
// it takes two thirds of the time of Eigen's blocked LLT, whose packing for its matrix products
// does not pay at these sizes (measured 4.4 against 6.5 us at 48 rows, SSE2).
template <typename Block>
inline bool cholesky_in_place(Block& block) {
  const Eigen::Index n = block.rows();
  if (n <= small_cholesky_rows) return small_cholesky_in_place(block);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (j > 0) block.col(j).tail(n - j).noalias() -= block.block(j, 0, n - j, j) * block.row(j).head(j).transpose();
    const double pivot = block(j, j);
    if (!(pivot > 0.0)) return false;
    const double root = std::sqrt(pivot);
    block(j, j) = root;
    block.col(j).tail(n - j - 1) /= root;
  }
  return true;
}

// The LU factors with partial pivoting of the square matrix `A`, in place, its row swaps in
// `pivots` (row k swapped with pivots[k]); false at a pivot below 1e-13 of A's largest entry.
template <typename Matrix>
inline bool lu_in_place(Matrix& A, std::vector<int>& pivots) {
  const Eigen::Index n = A.rows();
  const double smallest_pivot = 1e-13 * A.cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index pivot_row = 0;
    const double pivot = A.col(k).tail(n - k).cwiseAbs().maxCoeff(&pivot_row);
    pivot_row += k;
    if (!(pivot > smallest_pivot)) return false;
    pivots[static_cast<std::size_t>(k)] = static_cast<int>(pivot_row);
    if (pivot_row != k) A.row(k).swap(A.row(pivot_row));
    const Eigen::Index rest = n - k - 1;
    if (rest == 0) break;
    A.col(k).tail(rest) /= A(k, k);
    A.bottomRightCorner(rest, rest).noalias() -= A.col(k).tail(rest) * A.row(k).tail(rest);
  }
  return true;
}

// Solves with lu_in_place's factors: `v` holds the right-hand side on entry, the solution on
// return. The row swaps first, then L column by column and U row by row: each entry takes the
// same operations in the same order as when eliminated alongside the matrix.
template <typename Matrix, typename Vector>
inline void lu_solve(const Matrix& factors, const std::vector<int>& pivots, Vector& v) {
  const Eigen::Index n = factors.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    const int pivot_row = pivots[static_cast<std::size_t>(k)];
    if (pivot_row != k) std::swap(v(k), v(pivot_row));
  }
  for (Eigen::Index k = 0; k + 1 < n; ++k) v.tail(n - k - 1) -= factors.col(k).tail(n - k - 1) * v(k);
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    v(k) = (v(k) - factors.row(k).tail(n - k - 1).dot(v.tail(n - k - 1))) / factors(k, k);
  }
}

}  // namespace partrace::contact::detail
