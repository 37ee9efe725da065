#pragma once
/// \file
/// Definitions of partrace/sim/world.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sim/world.hpp>

namespace partrace {

PARTRACE_DECL World::World(Model model, geometry::CollisionModel collision, contact::ContactSettings settings)
    : model_(std::move(model)), collision_(std::move(collision)), settings_(settings) {
  settings_.validate();
  if (!(model_.gravity.norm() <= max_gravity)) {
    throw std::invalid_argument("World: gravity of " + std::to_string(model_.gravity.norm()) + " m/s^2 is beyond " +
                                std::to_string(max_gravity) + " m/s^2 (100 g)");
  }
  if (collision_.body_count() != model_.body_count()) {
    throw std::invalid_argument("World: the collision model was made for " + std::to_string(collision_.body_count()) +
                                " bodies, the model has " + std::to_string(model_.body_count()));
  }
  collision_.finalize();
  const auto& geoms = collision_.geoms();
  for (const geometry::GeomPair& pair : collision_.candidate_pairs()) {
    const geometry::Material& a = geoms[pair.a].material;
    const geometry::Material& b = geoms[pair.b].material;
    pair_materials_.push_back({std::max(a.friction, b.friction), std::max(a.restitution, b.restitution)});
  }
}

PARTRACE_DECL void World::set_pair_material(std::string_view a, std::string_view b, const geometry::Material& material) {
  const int index = pair_index(collision_.geom_index(a), collision_.geom_index(b));
  if (index < 0) {
    throw std::invalid_argument("World::set_pair_material('" + std::string(a) + "', '" + std::string(b) +
                                "'): these geoms never collide (same body, joined, filtered or excluded)");
  }
  set_pair_material(index, material);
}

PARTRACE_DECL void World::set_pair_material(int index, const geometry::Material& material) {
  const auto who = [&] {
    const geometry::GeomPair& pair = collision_.candidate_pairs()[static_cast<std::size_t>(index)];
    return "World::set_pair_material('" + geom_name(pair.a) + "', '" + geom_name(pair.b) + "')";
  };
  if (index < 0 || index >= static_cast<int>(pair_materials_.size())) {
    throw std::invalid_argument("World::set_pair_material: pair index " + std::to_string(index) + " out of range; the world has " +
                                std::to_string(pair_materials_.size()) + " candidate pairs");
  }
  if (!(std::isfinite(material.friction) && material.friction >= 0.0)) {
    throw std::invalid_argument(who() + ": friction must be finite and >= 0, got " + std::to_string(material.friction));
  }
  if (!(material.restitution >= 0.0 && material.restitution <= 1.0)) {
    throw std::invalid_argument(who() + ": restitution must be in [0, 1], got " + std::to_string(material.restitution));
  }
  pair_materials_[static_cast<std::size_t>(index)] = material;
}

PARTRACE_DECL int World::pair_index(int a, int b) const {
  const geometry::GeomPair key = a < b ? geometry::GeomPair{a, b} : geometry::GeomPair{b, a};
  const auto& pairs = collision_.candidate_pairs();
  const auto found = std::lower_bound(pairs.begin(), pairs.end(), key);
  return found != pairs.end() && *found == key ? static_cast<int>(found - pairs.begin()) : -1;
}

}  // namespace partrace
