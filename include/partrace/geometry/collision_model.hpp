#pragma once
/// \file
/// `CollisionModel`: the geoms (placed shapes with materials and filters) of a Model and its
/// static environment, and the pairs of geoms that may ever touch. Constant once finalized;
/// shared read-only by every particle.

#include <partrace/compilation.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/math/transform.hpp>
#include <partrace/multibody/model.hpp>

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstdint>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace partrace::geometry {

/// Surface properties of a geom. When two geoms touch, the contact layer combines their values.
struct Material {
  double friction = 1.0;     ///< Coulomb friction coefficient (dimensionless), >= 0
  double restitution = 0.0;  ///< Newton restitution coefficient (dimensionless), in [0, 1]
};

/// A shape fixed to a body (or to the world, for the static environment).
struct Geom {
  std::string name;                 ///< unique, non-empty
  int body = world_index;           ///< body index in the Model, or world_index for static geometry
  Transform X_BG{};                 ///< pose of the geom (shape) frame in the body frame (world frame if static)
  Shape shape{};                    ///< the shape, in the geom frame
  Material material{};              ///< surface properties
  std::uint32_t group = 1;          ///< bits naming the groups this geom belongs to
  std::uint32_t mask = 0xffffffff;  ///< bits of the groups this geom collides with
};

/// Two geoms, by index into `CollisionModel::geoms()`, with `a < b`. Pairs order by `a`, then
/// `b`: the order of `CollisionModel::candidate_pairs()`.
struct GeomPair {
  int a = 0;
  int b = 0;

  friend bool operator==(const GeomPair&, const GeomPair&) = default;
  friend auto operator<=>(const GeomPair&, const GeomPair&) = default;
};

/// The geoms of a Model and its environment, and the candidate pairs the broad phase examines.
///
/// Add geoms (each is validated at once), optionally exclude pairs, then `finalize()`. A pair is a
/// candidate unless: both geoms are on the same body, both are static, one body is the other's
/// parent (they share a joint), their group/mask filters disagree
/// (`(a.group & b.mask) && (b.group & a.mask)` must hold), both are half-spaces, or it was
/// excluded by name. A body hanging from the world may still touch static geoms.
class CollisionModel {
 public:
  /// An empty collision model for `model`, whose body tree it copies (the Model need not outlive it).
  explicit CollisionModel(const Model& model);

  /// Adds `geom` and returns its index. Throws std::invalid_argument naming the geom if its name
  /// is empty or taken, its body does not exist, its pose is not a finite proper rigid transform,
  /// its shape is invalid or its material is out of range.
  int add(Geom geom);

  /// Keeps the geoms called `name_a` and `name_b` from ever colliding. The names are resolved by
  /// `finalize()`, so geoms may be added later.
  void exclude_pair(std::string_view name_a, std::string_view name_b);

  /// Computes the candidate pairs. Throws std::invalid_argument if an excluded pair names a geom
  /// that does not exist. Call again after adding geoms or exclusions.
  void finalize();

  /// All geoms, in the order they were added.
  const std::vector<Geom>& geoms() const { return geoms_; }

  /// Number of geoms.
  int geom_count() const { return static_cast<int>(geoms_.size()); }

  /// Number of bodies of the Model this collision model was made for.
  int body_count() const { return static_cast<int>(body_parent_.size()); }

  /// True when the candidate pairs are up to date with every geom and exclusion.
  bool finalized() const { return finalized_; }

  /// The pairs the broad phase examines (a < b, ordered by a then b). Throws std::logic_error if
  /// geoms or exclusions were added since the last `finalize()`.
  const std::vector<GeomPair>& candidate_pairs() const;

  /// The most contact points the candidate pairs can produce at once: one for a pair with a
  /// sphere, none for two half-spaces, ContactManifold::capacity for any other pair. Throws
  /// std::logic_error if the model is not finalized.
  int contact_point_bound() const;

  /// Index of the geom called `name`; throws std::invalid_argument naming it if there is none.
  int geom_index(std::string_view name) const;

  /// Writes the world pose X_WG of every geom into `geom_poses` from the world poses of the bodies
  /// `body_poses` (X_WB, e.g. Data::X_world). Throws std::invalid_argument on a size mismatch.
  void geom_world_poses(std::span<const Transform> body_poses, std::span<Transform> geom_poses) const;

 private:
  int find(std::string_view name) const;

  static GeomPair ordered(int a, int b) { return a < b ? GeomPair{a, b} : GeomPair{b, a}; }

  bool may_collide(const Geom& a, const Geom& b) const;

  static void validate_pose(const Transform& X, const std::string& who);

  static void validate_material(const Material& material, const std::string& who);

  std::vector<int> body_parent_;                                     // per body: parent index or world_index
  std::vector<Geom> geoms_;                                          // in order of add()
  std::vector<std::pair<std::string, std::string>> excluded_names_;  // from exclude_pair()
  std::vector<GeomPair> candidate_pairs_;                            // filled by finalize()
  bool finalized_ = false;
};

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/collision_model.ipp>
#endif
