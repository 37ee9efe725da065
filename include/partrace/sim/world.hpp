#pragma once
/// \file
/// `World`: what is simulated. A Model, the shapes on its bodies and in its environment, and the
/// contact settings and materials; constant once a stepper runs on it, and shared read-only by
/// every stepper that simulates it.

#include <partrace/compilation.hpp>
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
  World(Model model, geometry::CollisionModel collision, contact::ContactSettings settings = {});

  static constexpr double max_gravity = 1000.0;  ///< m/s^2, the strongest gravity a World accepts

  const Model& model() const { return model_; }                              ///< the kinematic tree
  const geometry::CollisionModel& collision() const { return collision_; }   ///< shapes and candidate pairs
  const contact::ContactSettings& settings() const { return settings_; }     ///< contact-engine settings

  /// Overrides friction and restitution for the pair of geoms named `a` and `b`. Throws
  /// std::invalid_argument if either is unknown, the pair can never collide, or the material is
  /// out of range.
  void set_pair_material(std::string_view a, std::string_view b, const geometry::Material& material);

  /// Overrides friction and restitution for candidate pair `index` (of
  /// collision().candidate_pairs(), as pair_index gives it): the same without the two name
  /// look-ups, for a loader setting many pairs. Throws std::invalid_argument if the index or the
  /// material is out of range.
  void set_pair_material(int index, const geometry::Material& material);

  /// Friction and restitution of candidate pair `index`.
  const geometry::Material& pair_material(int index) const { return pair_materials_[index]; }

  /// Index of the candidate pair of geoms `a` and `b` (either order), or -1 if they never collide.
  int pair_index(int a, int b) const;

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

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sim/impl/world.ipp>
#endif
