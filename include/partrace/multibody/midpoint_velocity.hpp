#pragma once
/// \file
/// The velocity one step reaches with the velocity-product forces (gyroscopic, Coriolis,
/// centrifugal) taken at the step's mid velocity: the implicit midpoint rule at the step's
/// configuration.
///
/// Semi-implicit Euler with explicit bias forces, v+ = v + h M^-1 (f - C(q, v) v - g), pumps
/// energy into a spinning body: a free body turning about a generic axis at 100 rad/s gains some
/// 14 % of its kinetic energy per second at h = 1 ms (implicit Euler loses as much). With
/// C(q, v_mid) v_mid, v_mid = (v + v+) / 2, the update of a free body's angular velocity is the
/// implicit midpoint rule for Euler's equations, which conserves their quadratic invariants: the
/// kinetic energy and the magnitude of the angular momentum are kept to the fixed-point tolerance.
/// For other trees it stays a second-order treatment of the velocity-product forces.

#include <partrace/multibody/inverse_dynamics.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/multibody/mass_matrix.hpp>

#include <algorithm>
#include <cmath>

namespace partrace {

/// How the fixed-point iteration of midpoint_velocity ended.
struct MidpointIterations {
  int iterations = 0;      ///< fixed-point sweeps taken (each one RNEA and one mass-matrix solve)
  bool converged = false;  ///< the last sweep changed v+ by at most the tolerance
};

/// Refines `v_next` in place to v+ = v + h M^-1 (f - C(q, v_mid) v_mid - g(q)) with
/// v_mid = (v + v+) / 2, by fixed-point iteration from the first guess `v_next` holds on entry
/// (the explicit step v + h M^-1 (f - bias) is a good one). `applied_force` (nv, N or N m) is
/// every generalised force but the bias (actuation and passive forces); `h` is in seconds. Stops
/// when a sweep changes no entry of v+ by more than `tolerance` times the largest |v| or |v+|, or
/// after `max_iterations` sweeps, or as soon as v+ is no longer finite (a diverging iteration,
/// reported as not converged); the iteration contracts while h |omega| stays below about 1.
/// Needs forward_kinematics and factor_mass_matrix at (q, v); overwrites data.tau,
/// data.acceleration, data.body_force and the midpoint scratch fields, never the kinematics.
template <typename Velocity, typename Force, typename VelocityOut>
MidpointIterations midpoint_velocity(const Model& model, Data& data, const Eigen::MatrixBase<Velocity>& v,
                                     const Eigen::MatrixBase<Force>& applied_force, double h, Eigen::MatrixBase<VelocityOut>& v_next,
                                     int max_iterations = 16, double tolerance = 1e-8) {
  detail::check_size(v, model.nv, "v", "midpoint_velocity");
  detail::check_size(applied_force, model.nv, "applied_force", "midpoint_velocity");
  detail::check_size(v_next, model.nv, "v_next", "midpoint_velocity");
  MidpointIterations result;
  while (result.iterations < max_iterations) {
    ++result.iterations;
    data.midpoint_v = 0.5 * (v + v_next);
    detail::body_velocities(model, data, data.midpoint_v, data.midpoint_velocity, data.midpoint_velocity_product);
    detail::newton_euler(model, data, static_cast<const double*>(nullptr), &data.midpoint_velocity, &data.midpoint_velocity_product);
    data.midpoint_v = applied_force - data.tau;
    solve_mass_matrix(model, data, data.midpoint_v);
    double change = 0.0;
    double scale = 0.0;
    bool finite = true;
    for (int i = 0; i < model.nv; ++i) {
      const double next = v(i) + h * data.midpoint_v(i);
      finite = finite && std::isfinite(next);
      change = std::max(change, std::abs(next - v_next(i)));
      scale = std::max({scale, std::abs(v(i)), std::abs(next)});
      v_next(i) = next;
    }
    if (!finite) break;  // diverged (h |omega| too large): not converged
    if (!(change <= tolerance * scale)) continue;
    result.converged = true;
    break;
  }
  return result;
}

/// Overload for temporaries such as `Eigen::Ref` or blocks.
template <typename Velocity, typename Force, typename VelocityOut>
MidpointIterations midpoint_velocity(const Model& model, Data& data, const Eigen::MatrixBase<Velocity>& v,
                                     const Eigen::MatrixBase<Force>& applied_force, double h, Eigen::MatrixBase<VelocityOut>&& v_next,
                                     int max_iterations = 16, double tolerance = 1e-8) {
  return midpoint_velocity(model, data, v, applied_force, h, v_next, max_iterations, tolerance);
}

/// How substepped_midpoint_velocity ended.
struct MidpointSubsteps {
  int pieces = 1;          ///< equal sub-intervals the step was split into
  int iterations = 0;      ///< fixed-point sweeps over all attempts
  bool converged = false;  ///< every sub-interval's iteration converged
};

/// v+ after `h` seconds with the velocity-product forces taken by the implicit midpoint rule, at
/// the step's configuration, on 1, 2, 4, ... up to `max_pieces` equal sub-intervals: the first
/// count whose every sub-interval's fixed-point iteration (midpoint_velocity) converges is used.
/// The iteration contracts only while (h / pieces) |omega| stays below about 1, so a body spun up
/// to 1000 rad/s by an impact at h = 2 ms needs 4 or more pieces; each piece keeps free
/// rotation's kinetic energy and angular-momentum magnitude, so the whole step does. `v_next`
/// holds the first guess for the single interval on entry and v+ on return; `piece_start` (nv)
/// is scratch. When no count up to max_pieces converges, v_next holds the last attempt and
/// `converged` is false.
template <typename Velocity, typename Force>
MidpointSubsteps substepped_midpoint_velocity(const Model& model, Data& data, const Eigen::MatrixBase<Velocity>& v,
                                              const Eigen::MatrixBase<Force>& applied_force, double h, Eigen::VectorXd& v_next,
                                              Eigen::VectorXd& piece_start, int max_pieces = 256, int max_iterations = 16,
                                              double tolerance = 1e-8) {
  detail::check_size(piece_start, model.nv, "piece_start", "substepped_midpoint_velocity");
  MidpointSubsteps result;
  const MidpointIterations whole = midpoint_velocity(model, data, v, applied_force, h, v_next, max_iterations, tolerance);
  result.iterations = whole.iterations;
  result.converged = whole.converged;
  for (int pieces = 2; !result.converged && pieces <= max_pieces; pieces *= 2) {
    const double piece = h / pieces;
    piece_start = v;
    result.pieces = pieces;
    result.converged = true;
    for (int k = 0; k < pieces && result.converged; ++k) {
      v_next = piece_start;
      const MidpointIterations part = midpoint_velocity(model, data, piece_start, applied_force, piece, v_next, max_iterations, tolerance);
      result.iterations += part.iterations;
      result.converged = part.converged;
      piece_start = v_next;
    }
  }
  return result;
}

}  // namespace partrace
