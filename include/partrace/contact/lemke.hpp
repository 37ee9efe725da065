#pragma once

/// \file
/// Lemke's complementary pivoting method for the linear complementarity problem (see lcp.hpp).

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
  [[nodiscard]] int max_pivots(int problem_size) const noexcept {
    if (options_.max_pivots) {
      return *options_.max_pivots;
    }
    const long long automatic = 50LL * problem_size + 100LL;
    return static_cast<int>(std::min<long long>(automatic, std::numeric_limits<int>::max()));
  }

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
                  const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> z) {
    detail::check_lcp_sizes("LemkeSolver::solve", M, q.size(), z.size());
    if (M.rows() > capacity_) {
      throw std::invalid_argument("LemkeSolver::solve: M is " + std::to_string(M.rows()) + " x " +
                                  std::to_string(M.cols()) + ", larger than capacity " +
                                  std::to_string(capacity_));
    }
    if (!M.allFinite() || !q.allFinite()) {
      z.setZero();
      return {LcpStatus::invalid_input, 0, std::numeric_limits<double>::infinity()};
    }
    if ((q.array() >= 0.0).all()) {
      z.setZero();
      return {LcpStatus::solved, 0, 0.0, 0.0};
    }

    size_ = M.rows();
    equilibrate(M, q);
    diagonal_shift_ = 0.0;
    LcpResult result = run_path(M, q, z);
    if (result.relative_residual <= options_.residual_tolerance || options_.retry_regularization == 0.0) {
      return verified(result);
    }
    const LcpStatus first_status = result.status;
    auto best = best_z_.head(size_);
    best = z;
    int pivots = result.iterations;
    diagonal_shift_ = options_.retry_regularization;
    for (int retry = 0; retry < regularised_retries && !(result.relative_residual <= options_.residual_tolerance); ++retry) {
      const LcpResult attempt = run_path(M, q, z);
      pivots += attempt.iterations;
      if (attempt.relative_residual <= result.relative_residual || std::isnan(result.relative_residual)) {
        result = attempt;
        best = z;
      }
      diagonal_shift_ *= retry_growth;
    }
    diagonal_shift_ = 0.0;
    z = best;
    result.iterations = pivots;
    // Unless an answer met the tolerance, the status is the first path's own (a ray still says
    // what it says about the problem), while z and the residuals are the best answer's.
    result.status = first_status;
    return verified(result);
  }

 private:
  /// The result with its status judged by the residual: a path that reached a complementary
  /// basis but whose answer misses residual_tolerance is `inaccurate`, and any path whose answer
  /// meets it is `solved`.
  [[nodiscard]] LcpResult verified(LcpResult result) const {
    if (result.relative_residual <= options_.residual_tolerance) {
      result.status = LcpStatus::solved;
    } else if (result.status == LcpStatus::solved) {
      result.status = LcpStatus::inaccurate;
    }
    return result;
  }

  /// One complementary pivoting path on the equilibrated problem (shifted by diagonal_shift_),
  /// its answer written to z; the status is the path's own.
  LcpResult run_path(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& q,
                     Eigen::Ref<Eigen::VectorXd> z) {
    load_tableau(M);
    const int pivot_budget = max_pivots(static_cast<int>(size_));
    LcpStatus status = LcpStatus::max_iterations;
    Eigen::Index entering = artificial_column();
    Eigen::Index artificial_row = -1;
    int pivots = 0;
    while (pivots < pivot_budget) {
      const Eigen::Index row = find_leaving_row(entering, artificial_row);
      if (row < 0) {
        status = LcpStatus::ray_termination;
        break;
      }
      const Eigen::Index leaving = basis_(row);
      pivot(row, entering);
      ++pivots;
      if (leaving == artificial_column()) {
        status = LcpStatus::solved;
        break;
      }
      if (entering == artificial_column()) {
        artificial_row = row;
      }
      entering = complement_of(leaving);
    }

    if (status == LcpStatus::solved) {
      refine_basic_values(M);
    }
    write_z(z);
    return {status, pivots, complementarity_residual(M, q, z), relative_residual(M, q, z)};
  }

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

  static int checked_capacity(int capacity) {
    if (capacity < 0) {
      throw std::invalid_argument("LemkeSolver: capacity must be >= 0, got " +
                                  std::to_string(capacity));
    }
    return capacity;
  }

  static LemkeOptions checked_options(const LemkeOptions& options) {
    if (options.max_pivots && *options.max_pivots < 1) {
      throw std::invalid_argument("LemkeOptions::max_pivots must be >= 1, got " +
                                  std::to_string(*options.max_pivots));
    }
    if (!std::isfinite(options.pivot_tolerance) || options.pivot_tolerance < 0.0) {
      throw std::invalid_argument("LemkeOptions::pivot_tolerance must be finite and >= 0, got " +
                                  detail::format_number(options.pivot_tolerance));
    }
    if (!std::isfinite(options.tie_tolerance) || options.tie_tolerance < 0.0) {
      throw std::invalid_argument("LemkeOptions::tie_tolerance must be finite and >= 0, got " +
                                  detail::format_number(options.tie_tolerance));
    }
    if (!std::isfinite(options.residual_tolerance) || options.residual_tolerance <= 0.0) {
      throw std::invalid_argument("LemkeOptions::residual_tolerance must be finite and > 0, got " +
                                  detail::format_number(options.residual_tolerance));
    }
    if (!std::isfinite(options.retry_regularization) || options.retry_regularization < 0.0) {
      throw std::invalid_argument("LemkeOptions::retry_regularization must be finite and >= 0, got " +
                                  detail::format_number(options.retry_regularization));
    }
    return options;
  }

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
                   const Eigen::Ref<const Eigen::VectorXd>& q) {
    auto scale = scale_.head(size_);
    auto largest = scale_update_.head(size_);
    scale.setOnes();
    for (int pass = 0; pass < equilibration_passes; ++pass) {
      largest.setZero();
      for (Eigen::Index j = 0; j < size_; ++j) {
        for (Eigen::Index i = 0; i < size_; ++i) {
          const double magnitude = std::abs(scaled_entry(M, i, j));
          largest(i) = std::max(largest(i), magnitude);
          largest(j) = std::max(largest(j), magnitude);
        }
      }
      bool balanced = true;
      for (Eigen::Index k = 0; k < size_; ++k) {
        if (largest(k) > 0.0) {
          scale(k) /= std::sqrt(largest(k));
          balanced = balanced && largest(k) <= equilibration_spread && largest(k) >= 1.0 / equilibration_spread;
        }
      }
      if (balanced) break;
    }
    rhs_scale_ = scale.cwiseProduct(q).cwiseAbs().maxCoeff();
    scaled_offset_.head(size_) = scale.cwiseProduct(q) / rhs_scale_;
  }

  /// Writes the starting tableau [I, -(D M D + shift I), -d, D q / s] with basis w.
  void load_tableau(const Eigen::Ref<const Eigen::MatrixXd>& M) {
    auto tableau = active_tableau();
    tableau.leftCols(size_).setIdentity();
    for (Eigen::Index j = 0; j < size_; ++j) {
      for (Eigen::Index i = 0; i < size_; ++i) {
        tableau(i, size_ + j) = -path_entry(M, i, j);
      }
    }
    tableau.col(artificial_column()).setConstant(-1.0);
    tableau.col(rhs_column()) = scaled_offset_.head(size_);
    for (Eigen::Index row = 0; row < size_; ++row) {
      basis_(row) = static_cast<int>(row);
    }
  }

  /// Row whose basic variable leaves when `entering` enters, or -1 if no row blocks (a ray).
  ///
  /// Basic values move as x_B(t) = x_B - t * column. Normally rows with a positive column entry
  /// block, at ratio x_B / column. On the first step (z0 entering, column = -d) x_B = q has
  /// negative entries, and z0 must rise until the most negative one reaches zero: every row
  /// takes part with ratio x_B / d, and the smallest ratio again marks the leaving row. Hence
  /// `orientation` = -1 there and +1 afterwards.
  Eigen::Index find_leaving_row(Eigen::Index entering, Eigen::Index artificial_row) {
    auto tableau = active_tableau();
    const double orientation = entering == artificial_column() ? -1.0 : 1.0;
    entering_column_.head(size_) = orientation * tableau.col(entering);
    const auto divisors = entering_column_.head(size_);
    const double threshold =
        options_.pivot_tolerance * std::max(1.0, divisors.cwiseAbs().maxCoeff());

    Eigen::Index candidate_count = 0;
    for (Eigen::Index row = 0; row < size_; ++row) {
      if (divisors(row) > threshold) {
        candidate_rows_(candidate_count++) = static_cast<int>(row);
      }
    }
    if (candidate_count == 0) {
      return -1;
    }
    candidate_count = keep_smallest_ratios(candidate_count, rhs_column());
    for (Eigen::Index k = 0; k < candidate_count; ++k) {
      if (candidate_rows_(k) == artificial_row) {
        return artificial_row;
      }
    }
    for (Eigen::Index column = 0; column < size_ && candidate_count > 1; ++column) {
      candidate_count = keep_smallest_ratios(candidate_count, column);
    }
    return candidate_rows_(0);
  }

  /// Keeps, among the first `candidate_count` candidate rows, those whose ratio
  /// tableau(row, key_column) / divisor(row) is smallest up to the tie tolerance; returns how
  /// many remain. Applied to the right-hand side and then to the columns of B^-1, this is the
  /// lexicographic minimum-ratio test.
  Eigen::Index keep_smallest_ratios(Eigen::Index candidate_count, Eigen::Index key_column) {
    auto tableau = active_tableau();
    const auto ratio_of = [&](Eigen::Index k) {
      const Eigen::Index row = candidate_rows_(k);
      return tableau(row, key_column) / entering_column_(row);
    };
    double smallest = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < candidate_count; ++k) {
      smallest = std::min(smallest, ratio_of(k));
    }
    const double limit = smallest + options_.tie_tolerance * std::max(1.0, std::abs(smallest));
    Eigen::Index kept = 0;
    for (Eigen::Index k = 0; k < candidate_count; ++k) {
      if (ratio_of(k) <= limit) {
        candidate_rows_(kept++) = candidate_rows_(k);
      }
    }
    return kept;
  }

  /// Gauss-Jordan pivot on (row, entering): the rank-1 update tableau -= multipliers *
  /// normalised_row, applied column by column and skipping columns whose pivot-row entry is
  /// zero. Those include every basic column other than the leaving one (unit vectors stay
  /// exact under this update), which halves the work.
  void pivot(Eigen::Index row, Eigen::Index entering) {
    auto tableau = active_tableau();
    auto normalised_row = pivot_row_.head(tableau_width());
    normalised_row = tableau.row(row) / tableau(row, entering);
    auto multipliers = entering_column_.head(size_);
    multipliers = tableau.col(entering);
    multipliers(row) = 0.0;
    for (Eigen::Index column = 0; column < tableau_width(); ++column) {
      const double factor = normalised_row(column);
      if (factor != 0.0) {
        tableau.col(column) -= factor * multipliers;
      }
    }
    tableau.row(row) = normalised_row;
    basis_(row) = static_cast<int>(entering);
  }

  /// Iterative refinement of B x_B = D q / s for a complementary basis (z0 non-basic), B made of
  /// columns of [I, -(D M D + shift I)]. The tableau's w columns hold B^-1; a pass whose
  /// correction does not reduce the residual is undone.
  void refine_basic_values(const Eigen::Ref<const Eigen::MatrixXd>& M) {
    auto tableau = active_tableau();
    auto basic_values = tableau.col(rhs_column());
    auto residual = basis_residual_.head(size_);
    auto correction = basis_correction_.head(size_);
    correction.setZero();
    double previous_norm = std::numeric_limits<double>::infinity();
    for (int pass = 0; pass <= refinement_passes; ++pass) {
      residual = scaled_offset_.head(size_);
      for (Eigen::Index row = 0; row < size_; ++row) {
        const Eigen::Index variable = basis_(row);
        if (variable < size_) {
          residual(variable) -= basic_values(row);
        } else {
          const Eigen::Index column = variable - size_;
          for (Eigen::Index i = 0; i < size_; ++i) {
            residual(i) += basic_values(row) * path_entry(M, i, column);
          }
        }
      }
      const double norm = residual.lpNorm<Eigen::Infinity>();
      if (!(norm < previous_norm)) {
        basic_values -= correction;
        return;
      }
      if (norm == 0.0 || pass == refinement_passes) {
        return;
      }
      previous_norm = norm;
      correction.noalias() = tableau.leftCols(size_) * residual;
      basic_values += correction;
    }
  }

  /// Reads z = s D z' off the basis; non-basic z are zero and rounding-level negatives are
  /// clamped.
  void write_z(Eigen::Ref<Eigen::VectorXd> z) const {
    z.setZero();
    for (Eigen::Index row = 0; row < size_; ++row) {
      const Eigen::Index variable = basis_(row);
      if (variable >= size_ && variable < artificial_column()) {
        const Eigen::Index index = variable - size_;
        z(index) = rhs_scale_ * scale_(index) * std::max(0.0, tableau_(row, rhs_column()));
      }
    }
  }

  /// max_i |min(z'_i, w'_i)| for z' = z / (s D_i), w' = D_i (M z + q)_i / s: the natural-map
  /// residual of the equilibrated problem, computed from the original M, q and z.
  [[nodiscard]] double relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& z) const {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < size_; ++i) {
      const double w_i = M.row(i).dot(z) + q(i);
      const double scaled = std::abs(std::min(z(i) / (rhs_scale_ * scale_(i)), scale_(i) * w_i / rhs_scale_));
      if (std::isnan(scaled)) {
        return std::numeric_limits<double>::quiet_NaN();
      }
      worst = std::max(worst, scaled);
    }
    return worst;
  }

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
