#pragma once
/// \file
/// `CyclePrediction`: the nominal walker's two-stride gait cycle linearised in its fifteen
/// parameters, the first guess (and first Jacobian) of the fixed-point search of a perturbed
/// walker. Units as in walker_params.hpp.
///
/// With C(x; p) the cycle map of the walker of parameters p and x0 its fixed point at the nominal
/// p0, the fixed point of a nearby walker is, to first order in dp = p - p0,
///
///     x*(p) = x0 + (I - C_x)^-1 C_p dp,
///
/// with C_x = dC/dx and C_p = dC/dp at (x0, p0). Both are measured once by central differences.
/// Started there, with C_x as the Broyden matrix's start, Newton's method needs neither the
/// forward-difference Jacobian of its first iteration nor the iterations that would carry it from
/// x0. Measured on legs 0.5 % to 1 % apart in mass with slope and centre of mass moved as much,
/// the guess is a tenth as far from the walker's cycle as x0 is (the two-stride map is only
/// piecewise smooth, so the differences are not exact derivatives). On the 400 walkers of
/// examples/walker_particles, search() finds 201 cycles in 31,500 strides where the search from
/// x0 found 92 in 59,400.

#include <partrace/robots/walker/fixed_point.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace partrace::robots::walker {

/// The fifteen parameters the paper perturbs, in the order of Params.
inline constexpr std::array<double Params::*, 15> perturbed_parameters = {
    &Params::Ixx, &Params::Iyy, &Params::Izz, &Params::Ixy, &Params::Ixz, &Params::Iyz, &Params::m1, &Params::alpha,
    &Params::xcm, &Params::ycm, &Params::zcm, &Params::l,   &Params::w,   &Params::r,   &Params::m2};

/// The linearised two-stride cycle of a nominal walker (see the file comment).
class CyclePrediction {
 public:
  using ParameterJacobian = Eigen::Matrix<double, 8, 15>;

  /// Newton iterations of a search from a prediction (see search).
  static constexpr int predicted_search_iterations = 30;

  /// Finds the two-stride cycle of `nominal` from `guess` and measures C_x and C_p there by
  /// central differences: steps of `state_step` (rad, rad per sqrt(l / g)) in the state and
  /// `parameter_step` times max(|p_i|, 0.01) in parameter i. A parameter whose perturbed walker is
  /// invalid (an inertia entry past the triangle inequality) or does not complete its cycle gets
  /// a one-sided difference, or none (a zero column). `valid()` is false when the nominal cycle or
  /// C_x is not found or I - C_x is singular; guess() then returns fixed_point(), the nominal
  /// cycle if it was found, else `guess`.
  explicit CyclePrediction(const Params& nominal, const GaitState& guess = reference_fixed_point, double state_step = 1e-4,
                           double parameter_step = 1e-4)
      : nominal_(nominal), fixed_point_(guess) {
    FixedPointOptions options;
    options.strides_per_cycle = 2;
    const FixedPoint found = find_fixed_point(nominal, guess, options);
    if (!found.converged) return;
    fixed_point_ = found.state;
    const CycleMap cycle(nominal, 2);
    if (!detail::central_cycle_jacobian(cycle, fixed_point_.vector(), state_step, state_jacobian_)) return;
    for (std::size_t i = 0; i < perturbed_parameters.size(); ++i) {
      parameter_jacobian_.col(static_cast<Eigen::Index>(i)) = parameter_derivative(perturbed_parameters[i], parameter_step);
    }
    const Eigen::FullPivLU<detail::GaitMatrix> lu(detail::GaitMatrix::Identity() - state_jacobian_);
    if (!lu.isInvertible()) return;
    response_ = lu.solve(parameter_jacobian_);
    valid_ = response_.allFinite();
  }

  /// True when the nominal cycle and both Jacobians were found.
  bool valid() const { return valid_; }
  const GaitState& fixed_point() const { return fixed_point_; }                 ///< x0, the nominal two-stride cycle's state
  const detail::GaitMatrix& state_jacobian() const { return state_jacobian_; }  ///< C_x at x0
  const ParameterJacobian& parameter_jacobian() const { return parameter_jacobian_; }  ///< C_p at x0 (per unit of each parameter)

  /// The predicted cycle state of the walker of `params`: x0 + (I - C_x)^-1 C_p (p - p0), or x0
  /// when not valid().
  GaitState guess(const Params& params) const {
    if (!valid_) return fixed_point_;
    Eigen::Matrix<double, 15, 1> change;
    for (std::size_t i = 0; i < perturbed_parameters.size(); ++i) {
      change(static_cast<Eigen::Index>(i)) = params.*perturbed_parameters[i] - nominal_.*perturbed_parameters[i];
    }
    return GaitState::from_vector(fixed_point_.vector() + response_ * change);
  }

  /// The fixed point of the walker of `params` (find_fixed_point) searched from guess(params)
  /// with C_x as the first Broyden matrix when it has a two-stride cycle, as the nominal does
  /// here. That search needs no continuation (the guess already moves with the mass difference,
  /// which the continuation approximates) but more Newton iterations: measured on the 400 walkers
  /// of examples/walker_particles, the continuation found 174 cycles in 45,900 strides, up to
  /// 30 iterations without it 201 in 31,500; nine of the cycles it found were within 2.5e-9 of the
  /// tolerance after 15 iterations. Other options are taken from `options`.
  FixedPoint search(const Params& params, FixedPointOptions options = {}) const {
    if (valid_ && strides_per_cycle(params) == 2) {
      options.initial_jacobian = state_jacobian_;
      options.continuation_depth = 0;
      options.max_iterations = std::max(options.max_iterations, predicted_search_iterations);
    }
    return find_fixed_point(params, guess(params), options);
  }

 private:
  // dC/dp_i at (x0, p0), or zero when neither side's walker completes a cycle.
  detail::GaitVector parameter_derivative(double Params::* field, double relative_step) const {
    const double step = relative_step * std::max(std::abs(nominal_.*field), 0.01);
    auto image = [&](double offset, detail::GaitVector& end) {
      Params perturbed = nominal_;
      perturbed.*field += offset;
      try {
        const Cycle reached = CycleMap(perturbed, 2)(fixed_point_);
        if (!reached.completed()) return false;
        end = reached.end().vector();
        return true;
      } catch (const std::invalid_argument&) {
        return false;
      }
    };
    detail::GaitVector ahead = detail::GaitVector::Zero();
    detail::GaitVector behind = detail::GaitVector::Zero();
    const bool have_ahead = image(step, ahead);
    const bool have_behind = image(-step, behind);
    if (have_ahead && have_behind) return (ahead - behind) / (2.0 * step);
    const detail::GaitVector centre = fixed_point_image();
    if (have_ahead) return (ahead - centre) / step;
    if (have_behind) return (centre - behind) / step;
    return detail::GaitVector::Zero();
  }

  detail::GaitVector fixed_point_image() const { return CycleMap(nominal_, 2)(fixed_point_).end().vector(); }

  Params nominal_;
  GaitState fixed_point_;
  detail::GaitMatrix state_jacobian_ = detail::GaitMatrix::Zero();
  ParameterJacobian parameter_jacobian_ = ParameterJacobian::Zero();
  ParameterJacobian response_ = ParameterJacobian::Zero();  // (I - C_x)^-1 C_p
  bool valid_ = false;
};

}  // namespace partrace::robots::walker
