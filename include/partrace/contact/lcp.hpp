#pragma once

/// \file
/// Vocabulary shared by the linear complementarity problem (LCP) solvers.
///
/// The LCP(M, q), for a matrix M (n x n) and a vector q (n), asks for a vector z (n) with
///
///     z >= 0,    w = M z + q >= 0,    z_i w_i = 0 for every i.
///
/// In contact mechanics z holds contact impulses (newton seconds) or forces (newtons) and w the
/// matching separating velocities (metres per second) or accelerations; complementarity says a
/// contact either pushes or separates, never both. `LemkeSolver` reports an `LcpResult` and
/// measures its answer with `complementarity_residual`.

#include <partrace/compilation.hpp>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace::contact {

/// How an LCP solve ended.
enum class LcpStatus {
  /// A point satisfying the LCP (up to the solver's tolerance) was found.
  solved,
  /// The iteration or pivot budget ran out before a solution was reached.
  max_iterations,
  /// Lemke's method left along an unbounded ray: for copositive-plus M (for example positive
  /// semi-definite M) this proves the LCP has no solution; for other M it is inconclusive.
  ray_termination,
  /// The solver reached what should be a solution (for Lemke's method a complementary basis),
  /// but the answer fails the residual check, as with a numerically singular basis.
  inaccurate,
  /// M, q or the warm start contain a non-finite value, or M violates a solver requirement
  /// (such as a positive diagonal for projected Gauss-Seidel).
  invalid_input,
  /// The problem is larger than the solver was made for, so it was not attempted.
  too_large,
};

/// Lower-case name of `status`, e.g. "ray_termination", for logs and test messages.
[[nodiscard]] constexpr std::string_view to_string(LcpStatus status) noexcept {
  switch (status) {
    case LcpStatus::solved:
      return "solved";
    case LcpStatus::max_iterations:
      return "max_iterations";
    case LcpStatus::ray_termination:
      return "ray_termination";
    case LcpStatus::inaccurate:
      return "inaccurate";
    case LcpStatus::invalid_input:
      return "invalid_input";
    case LcpStatus::too_large:
      return "too_large";
  }
  return "unknown";
}

/// Outcome of one LCP solve; the solution itself is written into the caller's z.
struct LcpResult {
  /// Why the solver stopped.
  LcpStatus status = LcpStatus::invalid_input;
  /// Work performed: pivots for Lemke's method, full sweeps for projected Gauss-Seidel.
  int iterations = 0;
  /// `complementarity_residual` of the returned z (same units as z and w); infinity when the
  /// input was rejected as invalid.
  double residual = std::numeric_limits<double>::infinity();
  /// The same residual measured on the solver's equilibrated problem (dimensionless, the same for
  /// M and q at any scale; see LemkeSolver): what an answer is accepted by. Infinity when the
  /// input was rejected as invalid.
  double relative_residual = std::numeric_limits<double>::infinity();
};

namespace detail {

/// Shortest decimal text that reads back as `value` (e.g. "1e-12"), for error messages.
PARTRACE_DECL std::string format_number(double value);

/// Throws std::invalid_argument unless M is square and q and z both have M's row count; the
/// message starts with `caller` and names the offending argument and the sizes involved.
PARTRACE_DECL void check_lcp_sizes(std::string_view caller, const Eigen::Ref<const Eigen::MatrixXd>& M,
                            Eigen::Index q_size, Eigen::Index z_size);

}  // namespace detail

/// Natural-map residual of a candidate LCP solution, in the infinity norm:
///
///     max over i of |min(z_i, w_i)|,   w = M z + q,
///
/// which also bounds any negativity, since |min(z_i, w_i)| >= max(-z_i, -w_i). It is zero
/// exactly at solutions and is measured in the units of z and w (keep them comparably scaled).
/// Each w_i is formed from a row of M on the fly, so no memory is allocated. Returns NaN if any
/// w_i or z_i is NaN. Throws std::invalid_argument if M is not square or q, z do not match it.
[[nodiscard]] inline double complementarity_residual(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                                     const Eigen::Ref<const Eigen::VectorXd>& z) {
  detail::check_lcp_sizes("complementarity_residual", M, q.size(), z.size());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    const double w_i = M.row(i).dot(z) + q(i);
    if (std::isnan(w_i) || std::isnan(z(i))) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    worst = std::max(worst, std::abs(std::min(z(i), w_i)));
  }
  return worst;
}

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/lcp.ipp>
#endif
