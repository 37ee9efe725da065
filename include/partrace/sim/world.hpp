#pragma once
/// \file
/// `World`: what is simulated. A Model, the shapes on its bodies and in its environment, and the
/// contact settings and materials; constant once a stepper runs on it, and shared read-only by
/// every stepper that simulates it.

#include <partrace/contact/contact_event.hpp>
#include <partrace/contact/contact_settings.hpp>
#include <partrace/geometry/collision_model.hpp>
#include <partrace/multibody/model.hpp>

#include <algorithm>
#include <string>

namespace partrace {

/// A Model with its collision geometry and contact parameters.
///
/// Two touching geoms use the larger of their friction coefficients and the larger of their
/// restitutions (MuJoCo's rule), unless `set_pair_material` names the pair.
class World {
 public:
  /// Takes the model, its collision model (finalized here) and the contact settings; throws
  /// std::invalid_argument if they do not fit together or a setting is out of range.
  World(Model model, geometry::CollisionModel collision, contact::ContactSettings settings = {})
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

  static constexpr double max_gravity = 1000.0;  ///< m/s^2, the strongest gravity a World accepts

  const Model& model() const { return model_; }                              ///< the kinematic tree
  const geometry::CollisionModel& collision() const { return collision_; }   ///< shapes and candidate pairs
  const contact::ContactSettings& settings() const { return settings_; }     ///< contact-engine settings

  /// Overrides friction and restitution for the pair of geoms named `a` and `b`. Throws
  /// std::invalid_argument if either is unknown, the pair can never collide, or the material is
  /// out of range.
  void set_pair_material(std::string_view a, std::string_view b, const geometry::Material& material) {
    const std::string who = "World::set_pair_material('" + std::string(a) + "', '" + std::string(b) + "')";
    if (!(std::isfinite(material.friction) && material.friction >= 0.0)) {
      throw std::invalid_argument(who + ": friction must be finite and >= 0, got " + std::to_string(material.friction));
    }
    if (!(material.restitution >= 0.0 && material.restitution <= 1.0)) {
      throw std::invalid_argument(who + ": restitution must be in [0, 1], got " + std::to_string(material.restitution));
    }
    const int index = pair_index(collision_.geom_index(a), collision_.geom_index(b));
    if (index < 0) throw std::invalid_argument(who + ": these geoms never collide (same body, joined, filtered or excluded)");
    pair_materials_[index] = material;
  }

  /// Friction and restitution of candidate pair `index`.
  const geometry::Material& pair_material(int index) const { return pair_materials_[index]; }

  /// Index of the candidate pair of geoms `a` and `b` (either order), or -1 if they never collide.
  int pair_index(int a, int b) const {
    const geometry::GeomPair key = a < b ? geometry::GeomPair{a, b} : geometry::GeomPair{b, a};
    const auto& pairs = collision_.candidate_pairs();
    const auto found = std::lower_bound(pairs.begin(), pairs.end(), key, [](const geometry::GeomPair& x, const geometry::GeomPair& y) {
      return x.a != y.a ? x.a < y.a : x.b < y.b;
    });
    return found != pairs.end() && *found == key ? static_cast<int>(found - pairs.begin()) : -1;
  }

  /// Name of geom `index`.
  const std::string& geom_name(int index) const { return collision_.geoms()[index].name; }
  /// Name of body `index`, or "world".
  std::string body_name(int index) const { return index == world_index ? std::string("world") : model_.bodies[index].name; }
  /// "A/B": the event's two geoms by name, as the analysis writes pairs.
  std::string pair_name(const contact::ContactEvent& event) const { return geom_name(event.geom_a) + "/" + geom_name(event.geom_b); }

 private:
  Model model_;
  geometry::CollisionModel collision_;
  contact::ContactSettings settings_;
  std::vector<geometry::Material> pair_materials_;
};

}  // namespace partrace
