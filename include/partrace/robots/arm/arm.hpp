#pragma once
/// \file
/// The 11-DoF arm picking a ball (the paper's "Assessing grasping plan robustness"): its
/// parameters, World and particle model, its pick plans and controller, the uncertainty the
/// experiment samples, and the verdict on a trace.

#include <partrace/particle/trace.hpp>
#include <partrace/robots/arm/arm_controller.hpp>
#include <partrace/robots/arm/arm_model.hpp>
#include <partrace/robots/arm/arm_params.hpp>
#include <partrace/robots/arm/arm_plan.hpp>
#include <partrace/sampling.hpp>

namespace partrace::robots::arm {

/// The experiment's uncertainty: link lengths (1 % sigma), joint axes (conical, 0.005 rad),
/// joint zeros (0.005 rad), ball size (2 %) and mass (10 %), frictions (10 %), and the ball's
/// true position around its estimate (1 cm per axis).
inline constexpr auto pick_uncertainty = distributions(
    field<&Params::link_length>("link_length", normal_relative(0.01)), field<&Params::joint_axis>("joint_axis", conical_axis_error(0.005)),
    field<&Params::joint_zero_offset>("joint_zero_offset", offset_normal(0.005)),
    field<&Params::ball_radius>("ball_radius", normal_relative(0.02)), field<&Params::ball_mass>("ball_mass", normal_relative(0.1)),
    field<&Params::finger_friction>("finger_friction", normal_relative(0.1)),
    field<&Params::ball_friction>("ball_friction", normal_relative(0.1)), field<&Params::ball_position>("ball_position", offset_normal(0.01)));

/// The verdict on one pick.
struct PickVerdict {
  bool held = false;       ///< the ball ended between the fingers, off the table
  double miss = 0.0;       ///< distance (m) from the ball's final centre to where the plan put it
  bool success = false;    ///< held and miss <= success_tolerance
};

/// Judges `trace` (of a particle whose nominal Params are `nominal`) from its metrics: success is
/// the ball held and within success_tolerance of planned_ball_position(nominal). A trace without
/// the metrics (a numerical failure) is not a success.
inline PickVerdict judge_pick(const Trace& trace, const Params& nominal) {
  PickVerdict verdict;
  const auto x = trace.metric("ball_x");
  const auto y = trace.metric("ball_y");
  const auto z = trace.metric("ball_z");
  const auto held = trace.metric("held");
  if (!x || !y || !z || !held || trace.outcome == Outcome::numerical_failure) return verdict;
  verdict.held = *held > 0.5;
  verdict.miss = (Vector3(*x, *y, *z) - planned_ball_position(nominal)).norm();
  verdict.success = verdict.held && verdict.miss <= success_tolerance;
  return verdict;
}

}  // namespace partrace::robots::arm
