#pragma once
/// \file
/// The uncertainty of the Links particles (the paper's Figure 3, ranges from reference/robots.md).
///
/// Densities are perturbed relative to the nominal values (which make the robot weigh 3.8 kg,
/// see links_params.hpp) rather than drawn from the paper's absolute ranges; lengths, radii,
/// axes, zero offsets, friction and the initial state use the paper's spreads.

#include <partrace/particle/particle.hpp>
#include <partrace/robots/quadruped/gait_controller.hpp>
#include <partrace/robots/quadruped/links_model.hpp>
#include <partrace/sampling.hpp>

namespace partrace::robots::quadruped {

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
    field<&Params::initial_joint_angles>("initial_joint_angles", offset_normal(0.01)),
    field<&Params::initial_joint_velocities>("initial_joint_velocities", uniform(-0.01, 0.01)),
    field<&Params::initial_base_offset>("initial_base_offset", uniform(-0.01, 0.01)),
    field<&Params::initial_base_rotation>("initial_base_rotation", uniform(-0.01, 0.01)),
    field<&Params::initial_base_velocity>("initial_base_velocity", uniform(-0.01, 0.01)),
    field<&Params::initial_base_angular_velocity>("initial_base_angular_velocity", uniform(-0.01, 0.01)));

/// The particle type of the Links experiments.
using LinksParticle = Particle<Links, decltype(links_uncertainty), GaitController>;

}  // namespace partrace::robots::quadruped
