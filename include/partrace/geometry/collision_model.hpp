#pragma once
/// \file
/// `CollisionModel`: the geoms (placed shapes with materials and filters) of a Model and its
/// static environment, and the pairs of geoms that may ever touch. Constant once finalized;
/// shared read-only by every particle.

#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/math/transform.hpp>
#include <partrace/multibody/model.hpp>

#include <algorithm>
#include <cmath>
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

/// Two geoms, by index into `CollisionModel::geoms()`, with `a < b`.
struct GeomPair {
  int a = 0;
  int b = 0;

  friend bool operator==(const GeomPair&, const GeomPair&) = default;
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
  explicit CollisionModel(const Model& model) {
    body_parent_.reserve(model.bodies.size());
    for (const Body& body : model.bodies) body_parent_.push_back(body.parent);
  }

  /// Adds `geom` and returns its index. Throws std::invalid_argument naming the geom if its name
  /// is empty or taken, its body does not exist, its pose is not a finite proper rigid transform,
  /// its shape is invalid or its material is out of range.
  int add(Geom geom) {
    if (geom.name.empty()) throw std::invalid_argument("CollisionModel: geom " + std::to_string(geoms_.size()) + " has an empty name");
    const std::string who = "CollisionModel: geom '" + geom.name + "'";
    if (find(geom.name) >= 0) throw std::invalid_argument(who + " is defined twice");
    if (geom.body != world_index && (geom.body < 0 || geom.body >= static_cast<int>(body_parent_.size()))) {
      throw std::invalid_argument(who + ": body index " + std::to_string(geom.body) + " is neither world_index (-1) nor in [0, " +
                                  std::to_string(body_parent_.size()) + ")");
    }
    validate_pose(geom.X_BG, who);
    try {
      validate(geom.shape);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(who + ": " + error.what());
    }
    validate_material(geom.material, who);
    geoms_.push_back(std::move(geom));
    finalized_ = false;
    return static_cast<int>(geoms_.size()) - 1;
  }

  /// Keeps the geoms called `name_a` and `name_b` from ever colliding. The names are resolved by
  /// `finalize()`, so geoms may be added later.
  void exclude_pair(std::string_view name_a, std::string_view name_b) {
    excluded_names_.emplace_back(std::string(name_a), std::string(name_b));
    finalized_ = false;
  }

  /// Computes the candidate pairs. Throws std::invalid_argument if an excluded pair names a geom
  /// that does not exist. Call again after adding geoms or exclusions.
  void finalize() {
    std::vector<GeomPair> excluded;
    excluded.reserve(excluded_names_.size());
    for (const auto& [name_a, name_b] : excluded_names_) excluded.push_back(ordered(geom_index(name_a), geom_index(name_b)));
    candidate_pairs_.clear();
    const int n = geom_count();
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (may_collide(geoms_[i], geoms_[j]) && std::find(excluded.begin(), excluded.end(), GeomPair{i, j}) == excluded.end()) {
          candidate_pairs_.push_back({i, j});
        }
      }
    }
    finalized_ = true;
  }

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
  const std::vector<GeomPair>& candidate_pairs() const {
    if (!finalized_) throw std::logic_error("CollisionModel: call finalize() after adding geoms or exclusions");
    return candidate_pairs_;
  }

  /// The most contact points the candidate pairs can produce at once: one for a pair with a
  /// sphere, none for two half-spaces, ContactManifold::capacity for any other pair. Throws
  /// std::logic_error if the model is not finalized.
  int contact_point_bound() const {
    int bound = 0;
    for (const GeomPair& pair : candidate_pairs()) {
      const Shape& a = geoms_[pair.a].shape;
      const Shape& b = geoms_[pair.b].shape;
      if (std::holds_alternative<HalfSpace>(a) && std::holds_alternative<HalfSpace>(b)) continue;
      bound += std::holds_alternative<Sphere>(a) || std::holds_alternative<Sphere>(b) ? 1 : ContactManifold::capacity;
    }
    return bound;
  }

  /// Index of the geom called `name`; throws std::invalid_argument naming it if there is none.
  int geom_index(std::string_view name) const {
    const int index = find(name);
    if (index < 0) throw std::invalid_argument("CollisionModel: no geom named '" + std::string(name) + "'");
    return index;
  }

  /// Writes the world pose X_WG of every geom into `geom_poses` from the world poses of the bodies
  /// `body_poses` (X_WB, e.g. Data::X_world). Throws std::invalid_argument on a size mismatch.
  void geom_world_poses(std::span<const Transform> body_poses, std::span<Transform> geom_poses) const {
    if (static_cast<int>(body_poses.size()) != body_count() || static_cast<int>(geom_poses.size()) != geom_count()) {
      throw std::invalid_argument("CollisionModel::geom_world_poses: got " + std::to_string(body_poses.size()) + " body poses and " +
                                  std::to_string(geom_poses.size()) + " geom poses, the model has " +
                                  std::to_string(body_count()) + " bodies and " + std::to_string(geom_count()) + " geoms");
    }
    for (int g = 0; g < geom_count(); ++g) {
      const Geom& geom = geoms_[g];
      geom_poses[g] = geom.body == world_index ? geom.X_BG : body_poses[geom.body] * geom.X_BG;
    }
  }

 private:
  int find(std::string_view name) const {
    for (int i = 0; i < geom_count(); ++i) {
      if (geoms_[i].name == name) return i;
    }
    return -1;
  }

  static GeomPair ordered(int a, int b) { return a < b ? GeomPair{a, b} : GeomPair{b, a}; }

  bool may_collide(const Geom& a, const Geom& b) const {
    if (a.body == b.body) return false;  // one body, or both static
    auto joined_to_parent = [&](const Geom& child, const Geom& parent) {
      return child.body != world_index && parent.body != world_index && body_parent_[child.body] == parent.body;
    };
    if (joined_to_parent(a, b) || joined_to_parent(b, a)) return false;
    if (!((a.group & b.mask) && (b.group & a.mask))) return false;
    return !(std::holds_alternative<HalfSpace>(a.shape) && std::holds_alternative<HalfSpace>(b.shape));
  }

  static void validate_pose(const Transform& X, const std::string& who) {
    if (!X.rotation.allFinite() || !X.translation.allFinite()) throw std::invalid_argument(who + ": X_BG is not finite");
    const double orthogonality_error = (X.rotation.transpose() * X.rotation - Matrix3::Identity()).cwiseAbs().maxCoeff();
    const double determinant = X.rotation.determinant();
    if (orthogonality_error > 1e-9 || determinant < 0.0) {
      std::ostringstream message;
      message << who << ": X_BG.rotation is not a proper rotation (max |R^T R - I| = " << orthogonality_error
              << ", det R = " << determinant << ")";
      throw std::invalid_argument(message.str());
    }
  }

  static void validate_material(const Material& material, const std::string& who) {
    if (!(std::isfinite(material.friction) && material.friction >= 0.0)) {
      std::ostringstream message;
      message << who << ": material.friction must be non-negative and finite, got " << material.friction;
      throw std::invalid_argument(message.str());
    }
    if (!(material.restitution >= 0.0 && material.restitution <= 1.0)) {
      std::ostringstream message;
      message << who << ": material.restitution must be in [0, 1], got " << material.restitution;
      throw std::invalid_argument(message.str());
    }
  }

  std::vector<int> body_parent_;                                     // per body: parent index or world_index
  std::vector<Geom> geoms_;                                          // in order of add()
  std::vector<std::pair<std::string, std::string>> excluded_names_;  // from exclude_pair()
  std::vector<GeomPair> candidate_pairs_;                            // filled by finalize()
  bool finalized_ = false;
};

}  // namespace partrace::geometry
