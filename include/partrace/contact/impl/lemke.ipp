#pragma once
/// \file
/// Definitions of partrace/contact/lemke.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/lemke.hpp>

namespace partrace::contact {

PARTRACE_DECL int LemkeSolver::max_pivots(int problem_size) const noexcept {
  if (options_.max_pivots) {
    return *options_.max_pivots;
  }
  const long long automatic = 50LL * problem_size + 100LL;
  return static_cast<int>(std::min<long long>(automatic, std::numeric_limits<int>::max()));
}

PARTRACE_DECL LcpResult LemkeSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& q,
                                           Eigen::Ref<Eigen::VectorXd> z) {
  detail::check_lcp_sizes("LemkeSolver::solve", M, q.size(), z.size());
  if (M.rows() > capacity_) {
    throw std::invalid_argument("LemkeSolver::solve: M is " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                                ", larger than capacity " + std::to_string(capacity_));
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

PARTRACE_DECL LcpResult LemkeSolver::verified(LcpResult result) const {
  if (result.relative_residual <= options_.residual_tolerance) {
    result.status = LcpStatus::solved;
  } else if (result.status == LcpStatus::solved) {
    result.status = LcpStatus::inaccurate;
  }
  return result;
}

PARTRACE_DECL LcpResult LemkeSolver::run_path(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& q,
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

PARTRACE_DECL int LemkeSolver::checked_capacity(int capacity) {
  if (capacity < 0) {
    throw std::invalid_argument("LemkeSolver: capacity must be >= 0, got " + std::to_string(capacity));
  }
  return capacity;
}

PARTRACE_DECL LemkeOptions LemkeSolver::checked_options(const LemkeOptions& options) {
  if (options.max_pivots && *options.max_pivots < 1) {
    throw std::invalid_argument("LemkeOptions::max_pivots must be >= 1, got " + std::to_string(*options.max_pivots));
  }
  if (!std::isfinite(options.pivot_tolerance) || options.pivot_tolerance < 0.0) {
    throw std::invalid_argument("LemkeOptions::pivot_tolerance must be finite and >= 0, got " +
                                detail::format_number(options.pivot_tolerance));
  }
  if (!std::isfinite(options.tie_tolerance) || options.tie_tolerance < 0.0) {
    throw std::invalid_argument("LemkeOptions::tie_tolerance must be finite and >= 0, got " + detail::format_number(options.tie_tolerance));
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

PARTRACE_DECL void LemkeSolver::equilibrate(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& q) {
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

PARTRACE_DECL void LemkeSolver::load_tableau(const Eigen::Ref<const Eigen::MatrixXd>& M) {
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

PARTRACE_DECL Eigen::Index LemkeSolver::find_leaving_row(Eigen::Index entering, Eigen::Index artificial_row) {
  auto tableau = active_tableau();
  const double orientation = entering == artificial_column() ? -1.0 : 1.0;
  entering_column_.head(size_) = orientation * tableau.col(entering);
  const auto divisors = entering_column_.head(size_);
  const double threshold = options_.pivot_tolerance * std::max(1.0, divisors.cwiseAbs().maxCoeff());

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

PARTRACE_DECL Eigen::Index LemkeSolver::keep_smallest_ratios(Eigen::Index candidate_count, Eigen::Index key_column) {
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

PARTRACE_DECL void LemkeSolver::pivot(Eigen::Index row, Eigen::Index entering) {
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

PARTRACE_DECL void LemkeSolver::refine_basic_values(const Eigen::Ref<const Eigen::MatrixXd>& M) {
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

PARTRACE_DECL void LemkeSolver::write_z(Eigen::Ref<Eigen::VectorXd> z) const {
  z.setZero();
  for (Eigen::Index row = 0; row < size_; ++row) {
    const Eigen::Index variable = basis_(row);
    if (variable >= size_ && variable < artificial_column()) {
      const Eigen::Index index = variable - size_;
      z(index) = rhs_scale_ * scale_(index) * std::max(0.0, tableau_(row, rhs_column()));
    }
  }
}

PARTRACE_DECL double LemkeSolver::relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& q,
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

}  // namespace partrace::contact
