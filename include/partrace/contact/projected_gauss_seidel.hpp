#pragma once

/// \file
/// Projected Gauss-Seidel (PGS) iteration for the linear complementarity problem (see lcp.hpp).

#include "partrace/contact/lcp.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace partrace::contact {

/// Settings of `ProjectedGaussSeidel`, checked by its constructor.
struct PgsOptions {
  /// Largest number of full sweeps over the unknowns; must be >= 1.
  int max_iterations = 200;
  /// The solve succeeds once `complementarity_residual` drops below this (units of z and w);
  /// must be finite and > 0.
  double tolerance = 1e-10;
  /// Over-relaxation factor omega in the open interval (0, 2); 1 is plain Gauss-Seidel.
  double relaxation = 1.0;
};

/// Projected (successive over-relaxed) Gauss-Seidel for LCP(M, q), requiring M_ii > 0.
///
/// Each sweep visits i = 0 .. n-1 and sets
///
///     z_i <- max(0, z_i - relaxation * w_i / M_ii),   w_i = (M z)_i + q_i,
///
/// using the entries of z already updated in the same sweep. It converges for symmetric
/// positive definite M and relaxation in (0, 2); for other M it may stall, which is reported as
/// `max_iterations`. The iteration keeps no state, and a good warm start (the previous time
/// step's z) cuts the sweep count sharply. `solve` allocates no memory.
class ProjectedGaussSeidel {
 public:
  /// Throws std::invalid_argument naming the field and its value if an option is out of range.
  explicit ProjectedGaussSeidel(PgsOptions options = {}) : options_(checked_options(options)) {}

  /// Options fixed at construction.
  [[nodiscard]] const PgsOptions& options() const noexcept { return options_; }

  /// Solves LCP(M, q) in place: z is the warm start on entry (negative entries are clamped to
  /// zero) and the iterate on return.
  ///
  /// Stops with `solved` once `complementarity_residual(M, q, z) < tolerance`, or with
  /// `max_iterations` after the sweep budget. A non-finite entry in M, q or z, or a diagonal
  /// entry M_ii <= 0, gives `invalid_input` with z = 0. `iterations` counts full sweeps.
  /// Throws std::invalid_argument if M is not square or q, z do not match it.
  LcpResult solve(const Eigen::Ref<const Eigen::MatrixXd>& M,
                  const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> z) const {
    detail::check_lcp_sizes("ProjectedGaussSeidel::solve", M, q.size(), z.size());
    if (!M.allFinite() || !q.allFinite() || !z.allFinite() ||
        (M.diagonal().array() <= 0.0).any()) {
      z.setZero();
      return {LcpStatus::invalid_input, 0, std::numeric_limits<double>::infinity()};
    }
    z = z.cwiseMax(0.0);

    for (int sweep = 1; sweep <= options_.max_iterations; ++sweep) {
      // Natural-map residual seen by each row as it is visited; cheaper than the exact
      // residual and equal to it at a fixed point, so the exact one is computed only when
      // this estimate says the sweep may have converged.
      double sweep_residual = 0.0;
      for (Eigen::Index i = 0; i < M.rows(); ++i) {
        const double w_i = M.row(i).dot(z) + q(i);
        sweep_residual = std::max(sweep_residual, std::abs(std::min(z(i), w_i)));
        z(i) = std::max(0.0, z(i) - options_.relaxation * w_i / M(i, i));
      }
      if (sweep_residual < options_.tolerance) {
        const double residual = complementarity_residual(M, q, z);
        if (residual < options_.tolerance) {
          return {LcpStatus::solved, sweep, residual};
        }
      }
    }
    return {LcpStatus::max_iterations, options_.max_iterations,
            complementarity_residual(M, q, z)};
  }

 private:
  static PgsOptions checked_options(const PgsOptions& options) {
    if (options.max_iterations < 1) {
      throw std::invalid_argument("PgsOptions::max_iterations must be >= 1, got " +
                                  std::to_string(options.max_iterations));
    }
    if (!std::isfinite(options.tolerance) || options.tolerance <= 0.0) {
      throw std::invalid_argument("PgsOptions::tolerance must be finite and > 0, got " +
                                  detail::format_number(options.tolerance));
    }
    if (!(options.relaxation > 0.0 && options.relaxation < 2.0)) {
      throw std::invalid_argument("PgsOptions::relaxation must lie in (0, 2), got " +
                                  detail::format_number(options.relaxation));
    }
    return options;
  }

  PgsOptions options_;
};

}  // namespace partrace::contact
