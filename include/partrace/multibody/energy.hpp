#pragma once
/// \file
/// Centre of mass, momentum and energy of the tree.

#include <partrace/compilation.hpp>
#include <partrace/multibody/data.hpp>

namespace partrace {

/// Kinetic energy (J), armature included; needs forward_kinematics.
PARTRACE_DECL double kinetic_energy(const Model& model, const Data& data);

/// Gravitational potential energy (J) relative to the world origin (joint springs not included); needs poses.
PARTRACE_DECL double potential_energy(const Model& model, const Data& data);

/// Centre of mass of the whole tree in the world (m); needs poses.
PARTRACE_DECL Vector3 centre_of_mass(const Model& model, const Data& data);

/// Spatial momentum [angular about the world origin; linear] in world coordinates (kg m^2/s,
/// kg m/s); needs forward_kinematics.
PARTRACE_DECL Vector6 spatial_momentum(const Model& model, const Data& data);

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/multibody/impl/energy.ipp>
#endif
