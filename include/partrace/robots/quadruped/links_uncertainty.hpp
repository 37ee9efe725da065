#pragma once
/// \file
/// The uncertainty of the Links particles (the paper's Figure 3, ranges from reference/robots.md).
///
/// Densities are perturbed relative to the nominal values (which make the robot weigh 3.8 kg,
/// see links_params.hpp) rather than drawn from the paper's absolute ranges; lengths, radii,
/// axes, zero offsets, friction and the initial state use the paper's spreads.
///
/// The curb experiment samples the initial state alone: the paper runs its step-height policies
/// "with parameters otherwise fixed" and counts the search space as the quadruped's
/// 36-dimensional state (18 positions, 18 velocities).

#include <partrace/particle/particle.hpp>
#include <partrace/robots/quadruped/gait_controller.hpp>
#include <partrace/robots/quadruped/links_model.hpp>
#include <partrace/sampling.hpp>

namespace partrace::robots::quadruped {

namespace detail {

// The spreads of the initial state: joint angles (rad) and rates (rad/s), base offset (m),
// attitude (rotation vector, rad), velocity (m/s) and angular velocity (rad/s).
inline constexpr auto initial_joint_angle_spread = field<&Params::initial_joint_angles>("initial_joint_angles", offset_normal(0.01));
inline constexpr auto initial_joint_velocity_spread =
    field<&Params::initial_joint_velocities>("initial_joint_velocities", uniform(-0.01, 0.01));
inline constexpr auto initial_base_offset_spread = field<&Params::initial_base_offset>("initial_base_offset", uniform(-0.01, 0.01));
inline constexpr auto initial_base_rotation_spread = field<&Params::initial_base_rotation>("initial_base_rotation", uniform(-0.01, 0.01));
inline constexpr auto initial_base_velocity_spread = field<&Params::initial_base_velocity>("initial_base_velocity", uniform(-0.01, 0.01));
inline constexpr auto initial_base_angular_velocity_spread =
    field<&Params::initial_base_angular_velocity>("initial_base_angular_velocity", uniform(-0.01, 0.01));

}  // namespace detail

/// The sampled model, environment and initial-state parameters of a Links particle.
inline constexpr auto links_uncertainty = distributions(
    field<&Params::base_density>("base_density", normal_relative(0.05)),
    field<&Params::base_size>("base_size", offset_normal(0.001)),
    field<&Params::hip_density>("hip_density", normal_relative(0.05)),
    field<&Params::thigh_density>("thigh_density", normal_relative(0.05)),
    field<&Params::shin_density>("shin_density", normal_relative(0.05)),
    field<&Params::foot_density>("foot_density", normal_relative(0.05)),
    field<&Params::hip_length>("hip_length", offset_normal(0.0025)),
    field<&Params::thigh_length>("thigh_length", offset_normal(0.0025)),
    field<&Params::shin_length>("shin_length", offset_normal(0.0025)),
    field<&Params::hip_radius>("hip_radius", uniform(0.007, 0.012)),
    field<&Params::thigh_radius>("thigh_radius", uniform(0.007, 0.012)),
    field<&Params::shin_radius>("shin_radius", uniform(0.007, 0.012)),
    field<&Params::foot_radius>("foot_radius", uniform(0.007, 0.012)),
    field<&Params::joint_axis>("joint_axis", conical_axis_error(0.01)),
    field<&Params::joint_zero_offset>("joint_zero_offset", offset_normal(0.025)),
    field<&Params::ground_friction>("ground_friction", uniform(0.4, 0.6)),
    detail::initial_joint_angle_spread, detail::initial_joint_velocity_spread, detail::initial_base_offset_spread,
    detail::initial_base_rotation_spread, detail::initial_base_velocity_spread, detail::initial_base_angular_velocity_spread);

/// The curb experiment's uncertainty: the initial state of links_uncertainty, the model nominal.
inline constexpr auto links_initial_state_uncertainty =
    distributions(detail::initial_joint_angle_spread, detail::initial_joint_velocity_spread, detail::initial_base_offset_spread,
                  detail::initial_base_rotation_spread, detail::initial_base_velocity_spread, detail::initial_base_angular_velocity_spread);

/// The particle type of the Links experiments.
using LinksParticle = Particle<Links, decltype(links_uncertainty), GaitController>;

/// The particle type of the curb experiment: only the initial state is sampled.
using LinksInitialStateParticle = Particle<Links, decltype(links_initial_state_uncertainty), GaitController>;

}  // namespace partrace::robots::quadruped
