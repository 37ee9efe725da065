#pragma once
/// \file
/// Definitions of partrace/multibody/energy.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/multibody/energy.hpp>

namespace partrace {

PARTRACE_DECL double kinetic_energy(const Model& model, const Data& data) {
  double energy = 0.0;
  for (int i = 0; i < model.body_count(); ++i) {
    energy += 0.5 * data.velocity[i].dot(model.bodies[i].inertia * data.velocity[i]);
  }
  energy += 0.5 * data.v.dot(model.armature.cwiseProduct(data.v));
  return energy;
}

PARTRACE_DECL double potential_energy(const Model& model, const Data& data) {
  double energy = 0.0;
  for (int i = 0; i < model.body_count(); ++i) {
    const SpatialInertia& inertia = model.bodies[i].inertia;
    if (inertia.mass() > 0.0) energy -= inertia.mass() * model.gravity.dot(data.X_world[i].apply(inertia.com()));
  }
  return energy;
}

PARTRACE_DECL Vector3 centre_of_mass(const Model& model, const Data& data) {
  Vector3 weighted = Vector3::Zero();
  double mass = 0.0;
  for (int i = 0; i < model.body_count(); ++i) {
    const SpatialInertia& inertia = model.bodies[i].inertia;
    if (inertia.mass() > 0.0) weighted += inertia.mass() * data.X_world[i].apply(inertia.com());
    mass += inertia.mass();
  }
  return weighted / mass;
}

PARTRACE_DECL Vector6 spatial_momentum(const Model& model, const Data& data) {
  Vector6 momentum = Vector6::Zero();
  for (int i = 0; i < model.body_count(); ++i) {
    momentum += data.X_world[i].act_force(model.bodies[i].inertia * data.velocity[i]);
  }
  return momentum;
}

}  // namespace partrace
