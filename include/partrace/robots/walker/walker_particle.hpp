#pragma once
/// \file
/// The passive walker as a particle model: each particle's true parameters build its toy, a
/// fixed-point search finds its own walking cycle, and the trace follows it down the ramp until
/// it falls or the time is up. Units are nondimensional (g = 1, l = 1; time in sqrt(l / g)).

#include <partrace/particle/concepts.hpp>
#include <partrace/robots/walker/cycle_prediction.hpp>
#include <partrace/robots/walker/fixed_point.hpp>
#include <partrace/robots/walker/walker_model.hpp>
#include <partrace/robots/walker/walker_params.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace partrace::robots::walker {

/// `params` with its leg inertia moved to the nearest physical tensor when the entries do not
/// form one. The walker's leg is almost a line mass (principal moments 0.1985, 0.1984, 6e-5), so
/// perturbing the six entries independently by 5 %, as the paper does, breaks the triangle
/// inequality in most draws. Here the principal axes are kept and the smallest moment is raised
/// just enough that it, plus the middle one, reaches the largest (and every moment stays above
/// 1e-6); a physical tensor is returned unchanged.
inline Params with_physical_inertia(Params params) {
  const Matrix3 inertia = left_leg_inertia(params);
  const Eigen::SelfAdjointEigenSolver<Matrix3> eigen(inertia);
  Vector3 moments = eigen.eigenvalues();  // ascending
  const double slack = 1e-9 * moments.cwiseAbs().sum();
  bool changed = false;
  for (int i = 0; i < 3; ++i) {
    if (moments(i) < 1e-6) {
      moments(i) = 1e-6;
      changed = true;
    }
  }
  if (moments(0) + moments(1) < moments(2) + slack) {
    moments(0) = moments(2) - moments(1) + 2.0 * slack;
    changed = true;
  }
  if (!changed) return params;
  Matrix3 physical = eigen.eigenvectors() * moments.asDiagonal() * eigen.eigenvectors().transpose();
  physical.diagonal().array() -= inertia_diagonal_padding;  // left_leg_inertia adds it back
  params.Ixx = physical(0, 0);
  params.Iyy = physical(1, 1);
  params.Izz = physical(2, 2);
  params.Ixy = physical(0, 1);
  params.Ixz = physical(0, 2);
  params.Iyz = physical(1, 2);
  return params;
}

/// The walker as a ParticleModel (see particle/concepts.hpp). A particle whose parameters give no
/// walking cycle starts from the nominal cycle's state instead, so the trace shows how such a
/// toy fails.
struct WalkerModel {
  using Params = walker::Params;

  /// The step its cycles are found with (walker::time_step): a walker particle's ParticleOptions
  /// must have it.
  static constexpr double time_step = walker::time_step;

  /// The toy and its ramp.
  static World build_world(const Params& params) { return walker::build_world(with_physical_inertia(params)); }

  /// The post-heel-strike state of this particle's own walking cycle (left leg in stance),
  /// found by a fixed-point search from nominal_cycle()'s prediction and labelled before the
  /// trace: `cycle_found` (1 or 0),
  /// `cycle_spectral_radius` (the largest eigenvalue modulus of the linearised cycle map per
  /// stride, i.e. to the power 1 / strides_per_cycle, so that one- and two-stride cycles compare;
  /// nan when the search failed) and `cycle_stable` (1 when found with every eigenvalue inside
  /// the unit circle, else 0).
  static TraceStart initial_state(const Params& params, const World&) {
    const Params physical = with_physical_inertia(params);
    const FixedPoint cycle = nominal_cycle().search(physical);
    const double spectral_radius = cycle.converged ? std::pow(cycle.eigenvalue_moduli().maxCoeff(), 1.0 / cycle.strides_per_cycle)
                                                   : std::numeric_limits<double>::quiet_NaN();
    return {make_state(physical, cycle.converged ? cycle.state : reference_fixed_point, Leg::left),
            {{"cycle_found", cycle.converged ? 1.0 : 0.0},
             {"cycle_spectral_radius", spectral_radius},
             {"cycle_stable", cycle.stable ? 1.0 : 0.0}}};
  }

  /// The nominal walker's two-stride cycle linearised in its parameters, made once (about 200
  /// strides) on first use: every particle's search starts from its prediction
  /// (CyclePrediction::search).
  static const CyclePrediction& nominal_cycle() {
    static const CyclePrediction prediction(with_physical_inertia(nominal()));
    return prediction;
  }

  /// The telemetry: roll and yaw of the hinge axis (rad), the hip's and the feet's heights (l).
  static void record(const Params& params, const World&, const State& state, double, TelemetryChannels& channels) {
    const Posture pose = posture(params, state);  // geometry only: r, w, l
    channels.add("roll", pose.roll);
    channels.add("yaw", pose.yaw);
    channels.add("hip_height", pose.hip_height);
    channels.add("left_foot_height", pose.left_foot.z());
    channels.add("right_foot_height", pose.right_foot.z());
  }

  /// A fall: roll beyond pi/2 or the hip below 0.8 l (FallCriteria).
  static std::optional<std::string> failure(const Params& params, const World&, const State& state, double) {
    const Balance pose = balance(params, state);  // geometry only: w, l
    if (!has_fallen(pose)) return std::nullopt;
    return std::abs(pose.roll) > FallCriteria{}.max_roll ? "fell, roll beyond pi/2" : "fell, hip below 0.8 l";
  }

  /// The margin of a trace (l; nondimensional, so the roll term in rad counts as l too): the
  /// smaller of its lowest hip height above FallCriteria::min_hip_height and its smallest roll
  /// clearance below max_roll, over the telemetry samples and the final state. Negative exactly
  /// when the walker fell.
  static double margin(const Params& params, const Trace& trace) {
    const FallCriteria criteria;
    auto clearance = [&](double roll, double hip_height) { return std::min(hip_height - criteria.min_hip_height, criteria.max_roll - std::abs(roll)); };
    State final_state{Eigen::Map<const Eigen::VectorXd>(trace.final_state.data(), state_q_size),
                      Eigen::Map<const Eigen::VectorXd>(trace.final_state.data() + state_q_size, state_v_size)};
    const Posture last = posture(params, final_state);
    double lowest = clearance(last.roll, last.hip_height);
    const std::size_t roll = *trace.telemetry.channel("roll");
    const std::size_t hip_height = *trace.telemetry.channel("hip_height");
    for (std::size_t i = 0; i < trace.telemetry.sample_count(); ++i) {
      lowest = std::min(lowest, clearance(trace.telemetry.at(i, roll), trace.telemetry.at(i, hip_height)));
    }
    return lowest;
  }

  /// Distance walked down the ramp (l) and the final hip height (l).
  static std::vector<NamedValue> metrics(const Params& params, const World&, const State& state, double) {
    const Posture pose = posture(params, state);  // geometry only: r, w, l
    return {{"distance_down_ramp", 0.5 * (pose.left_foot.x() + pose.right_foot.x())}, {"final_hip_height", pose.hip_height}};
  }
};

}  // namespace partrace::robots::walker
