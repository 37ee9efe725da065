#pragma once

/// \file
/// Lemke's complementary pivoting method for the linear complementarity problem (see lcp.hpp).

#include <partrace/compilation.hpp>
#include "partrace/contact/lcp.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace partrace::contact {

/// Tuning knobs of `LemkeSolver`. The tolerances apply to the equilibrated problem (see
/// LemkeSolver), so they do not depend on the scale of M or q.
struct LemkeOptions {
  /// Pivot budget of each complementary pivoting path (a solve runs one, and up to three more
  /// regularised ones when the first fails; see LemkeSolver); when empty, a problem of size n gets
  /// 50 n + 100 pivots per path. Must be at least 1 when set.
  std::optional<int> max_pivots;
  /// An entry of the entering column counts as positive (so its row can block) only if it
  /// exceeds pivot_tolerance * max(1, largest magnitude in that column). Finite and >= 0.
  double pivot_tolerance = 1e-12;
  /// Two ratios closer than tie_tolerance * max(1, |smallest ratio|) are treated as a tie and
  /// resolved by the lexicographic rule. Finite and >= 0.
  double tie_tolerance = 1e-12;
  /// An answer is `solved` only if its relative residual (LcpResult::relative_residual, on the
  /// equilibrated problem) is at most this; a complementary basis whose answer misses it is
  /// `inaccurate`. Finite and > 0.
  double residual_tolerance = 1e-9;
  /// When the first path ends without an answer within residual_tolerance, the solve is repeated
  /// on the equilibrated problem with this (then 100 and 10^4 times this) added to its diagonal
  /// (a positive-definite nearby problem for a positive semi-definite M), and the best answer,
  /// judged on the original problem, is kept. 0 disables the retries. Finite and >= 0.
  double retry_regularization = 1e-10;
};

/// Lemke's complementary pivoting method with covering vector d = (1, ..., 1).
///
/// The method works on the augmented system w = M z + q + d z0 with an artificial variable
/// z0 >= 0. It starts from z = 0, z0 = max_i(-q_i), and walks along almost-complementary basic
/// feasible solutions: each pivot brings in the complement of the variable that just left the
/// basis. It stops when
/// - z0 leaves the basis: the basis is complementary and z solves the LCP (`solved`);
/// - the entering column has no positive entry: the path leaves along a ray
///   (`ray_termination`; for copositive-plus M, e.g. positive semi-definite M, the LCP then has
///   no solution);
/// - the pivot budget is spent (`max_iterations`).
/// For positive definite (more generally P-) matrices and for feasible positive semi-definite
/// problems the method ends with a solution.
///
/// Degenerate steps are resolved with the lexicographic minimum-ratio rule on the rows of
/// [x_B, B^-1] (x_B: values of the basic variables, B: basis matrix), which in exact
/// arithmetic never revisits a basis, so the method terminates. When z0's row is among the
/// tied candidates it is chosen, which ends the solve as early as possible.
///
/// Equilibration: the method runs on the equivalent LCP(D M D, D q / s), z = s D z', where the
/// positive diagonal D brings every row and column of D M D to a largest magnitude of about 1
/// (symmetric Ruiz scaling, which keeps M's copositivity and definiteness) and s = |D q|_inf. So
/// the pivot and tie tolerances, and the reported `relative_residual`, are the same whatever the
/// units or scale of M and q: problems scaled by 1e-13 or 1e12 pivot exactly as at scale 1.
///
/// After a successful solve the values of the basic variables are polished by iterative
/// refinement of the basis system B x_B = q, using the B^-1 kept in the tableau.
///
/// Verification: the answer is judged by its relative residual on the original M and q, never by
/// the path's label. With a rank-deficient M (redundant contact rows, e.g. the four corners of a
/// box face) the path can reach a complementary basis that is numerically singular, and its
/// answer is then far off. Such a solve, or one that ends on a ray or the pivot budget, is
/// repeated once on the regularised problem D M D + r I (LemkeOptions::retry_regularization),
/// which is positive definite when M is semi-definite; its answer solves the original problem to
/// a relative residual of about r |z'|. Up to three shifts r, 100 r, 10^4 r are tried until one
/// meets residual_tolerance (also after a path spent its pivot budget: a path that cycles through
/// degenerate bases of redundant contacts is the case regularisation helps most); the
/// best answer is returned, `solved` only when it is within residual_tolerance, and otherwise with
/// the first path's status (`inaccurate` for a complementary basis). A caller with a looser
/// tolerance, such as LemkeContactSolver, may accept such an answer by its residual.
///
/// All workspace is reserved by the constructor for problems of size up to `capacity()`;
/// `solve` allocates no memory. Pass M as a column-major matrix or block of one, so that
/// Eigen::Ref binds to it without a copy.
class LemkeSolver {
 public:
  /// Reserves workspace for problems with n <= capacity. Throws std::invalid_argument if
  /// capacity < 0 or an option is out of range (the message names the offending value).
  explicit LemkeSolver(int capacity, LemkeOptions options = {})
      : capacity_(checked_capacity(capacity)),
        options_(checked_options(options)),
        tableau_(capacity, 2 * Eigen::Index{capacity} + 2),
        basis_(capacity),
        pivot_row_(2 * Eigen::Index{capacity} + 2),
        entering_column_(capacity),
        candidate_rows_(capacity),
        basis_residual_(capacity),
        basis_correction_(capacity),
        scale_(capacity),
        scale_update_(capacity),
        scaled_offset_(capacity),
        best_z_(capacity) {}

  /// Largest problem size this solver has workspace for.
  [[nodiscard]] int capacity() const noexcept { return capacity_; }

  /// Options fixed at construction.
  [[nodiscard]] const LemkeOptions& options() const noexcept { return options_; }

  /// Pivot budget of each path that `solve` runs for a problem of size `problem_size`.
  [[nodiscard]] int max_pivots(int problem_size) const noexcept;

  /// Solves LCP(M, q) into z (see lcp.hpp for the problem statement).
  ///
  /// Returns at once with z = 0 when q >= 0. Non-finite entries in M or q give
  /// `invalid_input` with z = 0. On `ray_termination` and `max_iterations`, z holds the z part
  /// of the last almost-complementary point (not a solution, unless its residual says so). The
  /// returned residual is `complementarity_residual(M, q, z)` and the relative residual the
  /// same measure on the equilibrated problem, evaluated from M, q and the returned z. Throws
  /// std::invalid_argument if M is not square, q or z do not match M, or M is larger than
  /// `capacity()`.
  LcpResult solve(const Eigen::Ref<const Eigen::MatrixXd>& M,
                  const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> z);

 private:
  /// The result with its status judged by the residual: a path that reached a complementary
  /// basis but whose answer misses residual_tolerance is `inaccurate`, and any path whose answer
  /// meets it is `solved`.
  [[nodiscard]] LcpResult verified(LcpResult result) const;

  /// One complementary pivoting path on the equilibrated problem (shifted by diagonal_shift_),
  /// its answer written to z; the status is the path's own.
  LcpResult run_path(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& q,
                     Eigen::Ref<Eigen::VectorXd> z);

  /// Regularised paths tried after a failed first path, with shifts retry_regularization times
  /// 1, retry_growth, retry_growth^2: a larger shift moves the path further from a singular basis
  /// and the answer further from the exact one (residual about shift |z'|), so the shifts grow
  /// only until an answer meets residual_tolerance, and the best answer is kept.
  static constexpr int regularised_retries = 3;
  static constexpr double retry_growth = 100.0;
  /// Maximum number of iterative-refinement passes applied to a complementary basis.
  static constexpr int refinement_passes = 3;
  /// Most passes of the Ruiz equilibration, and the spread of row and column sizes (largest
  /// magnitudes within [1 / 2, 2]) at which it stops early.
  static constexpr int equilibration_passes = 10;
  static constexpr double equilibration_spread = 2.0;

  static int checked_capacity(int capacity);

  static LemkeOptions checked_options(const LemkeOptions& options);

  // Tableau column layout for the current problem size n: [0, n) w, [n, 2n) z, 2n the
  // artificial z0, 2n + 1 the right-hand side. A variable is identified by its column.
  [[nodiscard]] Eigen::Index artificial_column() const noexcept { return 2 * size_; }
  [[nodiscard]] Eigen::Index rhs_column() const noexcept { return 2 * size_ + 1; }
  [[nodiscard]] Eigen::Index tableau_width() const noexcept { return 2 * size_ + 2; }
  [[nodiscard]] Eigen::Index complement_of(Eigen::Index variable) const noexcept {
    return variable < size_ ? variable + size_ : variable - size_;
  }
  [[nodiscard]] auto active_tableau() { return tableau_.topLeftCorner(size_, tableau_width()); }

  /// Entry (i, j) of the equilibrated matrix D M D.
  [[nodiscard]] double scaled_entry(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index i,
                                    Eigen::Index j) const {
    return scale_(i) * M(i, j) * scale_(j);
  }

  /// Entry (i, j) of the matrix the path pivots on: D M D + diagonal_shift_ I.
  [[nodiscard]] double path_entry(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index i,
                                  Eigen::Index j) const {
    return scaled_entry(M, i, j) + (i == j ? diagonal_shift_ : 0.0);
  }

  /// Symmetric Ruiz equilibration: D starts at I and each pass divides D_k by the square root
  /// of the largest magnitude in row k and column k of D M D (rows and columns of zeros keep
  /// D_k). Then s = |D q|_inf (> 0, as q has a negative entry).
  void equilibrate(const Eigen::Ref<const Eigen::MatrixXd>& M,
                   const Eigen::Ref<const Eigen::VectorXd>& q);

  /// Writes the starting tableau [I, -(D M D + shift I), -d, D q / s] with basis w.
  void load_tableau(const Eigen::Ref<const Eigen::MatrixXd>& M);

  /// Row whose basic variable leaves when `entering` enters, or -1 if no row blocks (a ray).
  ///
  /// Basic values move as x_B(t) = x_B - t * column. Normally rows with a positive column entry
  /// block, at ratio x_B / column. On the first step (z0 entering, column = -d) x_B = q has
  /// negative entries, and z0 must rise until the most negative one reaches zero: every row
  /// takes part with ratio x_B / d, and the smallest ratio again marks the leaving row. Hence
  /// `orientation` = -1 there and +1 afterwards.
  Eigen::Index find_leaving_row(Eigen::Index entering, Eigen::Index artificial_row);

  /// Keeps, among the first `candidate_count` candidate rows, those whose ratio
  /// tableau(row, key_column) / divisor(row) is smallest up to the tie tolerance; returns how
  /// many remain. Applied to the right-hand side and then to the columns of B^-1, this is the
  /// lexicographic minimum-ratio test.
  Eigen::Index keep_smallest_ratios(Eigen::Index candidate_count, Eigen::Index key_column);

  /// Gauss-Jordan pivot on (row, entering): the rank-1 update tableau -= multipliers *
  /// normalised_row, applied column by column and skipping columns whose pivot-row entry is
  /// zero. Those include every basic column other than the leaving one (unit vectors stay
  /// exact under this update), which halves the work.
  void pivot(Eigen::Index row, Eigen::Index entering);

  /// Iterative refinement of B x_B = D q / s for a complementary basis (z0 non-basic), B made of
  /// columns of [I, -(D M D + shift I)]. The tableau's w columns hold B^-1; a pass whose
  /// correction does not reduce the residual is undone.
  void refine_basic_values(const Eigen::Ref<const Eigen::MatrixXd>& M);

  /// Reads z = s D z' off the basis; non-basic z are zero and rounding-level negatives are
  /// clamped.
  void write_z(Eigen::Ref<Eigen::VectorXd> z) const;

  /// max_i |min(z'_i, w'_i)| for z' = z / (s D_i), w' = D_i (M z + q)_i / s: the natural-map
  /// residual of the equilibrated problem, computed from the original M, q and z.
  [[nodiscard]] double relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& z) const;

  int capacity_;
  LemkeOptions options_;
  // Size n of the problem being solved, set by solve().
  Eigen::Index size_ = 0;
  // (capacity x 2 capacity + 2) tableau B^-1 [I, -M, -d, q]; only the top-left n x (2n + 2)
  // block is used. Filled by load_tableau(), updated by pivot() and refine_basic_values().
  Eigen::MatrixXd tableau_;
  // (capacity) basic variable (as a tableau column) of each row, maintained by pivot().
  Eigen::VectorXi basis_;
  // (2 capacity + 2) pivot row divided by the pivot element, filled by pivot().
  Eigen::RowVectorXd pivot_row_;
  // (capacity) oriented entering column (ratio divisors) from find_leaving_row(), then the
  // elimination multipliers in pivot().
  Eigen::VectorXd entering_column_;
  // (capacity) rows still tied in the lexicographic ratio test, filled by find_leaving_row().
  Eigen::VectorXi candidate_rows_;
  // (capacity) residual q - B x_B and its correction B^-1 (q - B x_B), refine_basic_values().
  Eigen::VectorXd basis_residual_;
  Eigen::VectorXd basis_correction_;
  // (capacity) the equilibration D, and each pass's largest row / column magnitudes; filled by
  // equilibrate().
  Eigen::VectorXd scale_;
  Eigen::VectorXd scale_update_;
  // s = |D q|_inf and (capacity) D q / s, filled by equilibrate().
  double rhs_scale_ = 1.0;
  Eigen::VectorXd scaled_offset_;
  // Added to the diagonal of D M D on the regularised second path (see solve), else 0.
  double diagonal_shift_ = 0.0;
  // (capacity) the first path's answer while the second runs, solve().
  Eigen::VectorXd best_z_;
};

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/lemke.ipp>
#endif
