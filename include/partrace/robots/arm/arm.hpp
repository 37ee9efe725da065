#pragma once
/// \file
/// The 11-DoF arm picking a ball (the paper's "Assessing grasping plan robustness"): its
/// parameters, World and particle model, its pick plans and controller, the classification of
/// failed picks, and the uncertainty the experiment samples.

#include <partrace/robots/arm/arm_controller.hpp>
#include <partrace/robots/arm/arm_failures.hpp>
#include <partrace/robots/arm/arm_model.hpp>
#include <partrace/robots/arm/arm_params.hpp>
#include <partrace/robots/arm/arm_particle.hpp>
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

}  // namespace partrace::robots::arm
