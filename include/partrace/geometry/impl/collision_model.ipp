#pragma once
/// \file
/// Definitions of partrace/geometry/collision_model.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/collision_model.hpp>

namespace partrace::geometry {

PARTRACE_DECL CollisionModel::CollisionModel(const Model& model) {
  body_parent_.reserve(model.bodies.size());
  for (const Body& body : model.bodies) body_parent_.push_back(body.parent);
}

PARTRACE_DECL int CollisionModel::add(Geom geom) {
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

PARTRACE_DECL void CollisionModel::exclude_pair(std::string_view name_a, std::string_view name_b) {
  excluded_names_.emplace_back(std::string(name_a), std::string(name_b));
  finalized_ = false;
}

PARTRACE_DECL void CollisionModel::finalize() {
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

PARTRACE_DECL const std::vector<GeomPair>& CollisionModel::candidate_pairs() const {
  if (!finalized_) throw std::logic_error("CollisionModel: call finalize() after adding geoms or exclusions");
  return candidate_pairs_;
}

PARTRACE_DECL int CollisionModel::contact_point_bound() const {
  int bound = 0;
  for (const GeomPair& pair : candidate_pairs()) {
    const Shape& a = geoms_[pair.a].shape;
    const Shape& b = geoms_[pair.b].shape;
    if (std::holds_alternative<HalfSpace>(a) && std::holds_alternative<HalfSpace>(b)) continue;
    bound += std::holds_alternative<Sphere>(a) || std::holds_alternative<Sphere>(b) ? 1 : ContactManifold::capacity;
  }
  return bound;
}

PARTRACE_DECL int CollisionModel::geom_index(std::string_view name) const {
  const int index = find(name);
  if (index < 0) throw std::invalid_argument("CollisionModel: no geom named '" + std::string(name) + "'");
  return index;
}

PARTRACE_DECL void CollisionModel::geom_world_poses(std::span<const Transform> body_poses, std::span<Transform> geom_poses) const {
  if (static_cast<int>(body_poses.size()) != body_count() || static_cast<int>(geom_poses.size()) != geom_count()) {
    throw std::invalid_argument("CollisionModel::geom_world_poses: got " + std::to_string(body_poses.size()) + " body poses and " +
                                std::to_string(geom_poses.size()) + " geom poses, the model has " + std::to_string(body_count()) +
                                " bodies and " + std::to_string(geom_count()) + " geoms");
  }
  for (int g = 0; g < geom_count(); ++g) {
    const Geom& geom = geoms_[g];
    geom_poses[g] = geom.body == world_index ? geom.X_BG : body_poses[geom.body] * geom.X_BG;
  }
}

PARTRACE_DECL int CollisionModel::find(std::string_view name) const {
  for (int i = 0; i < geom_count(); ++i) {
    if (geoms_[i].name == name) return i;
  }
  return -1;
}

PARTRACE_DECL bool CollisionModel::may_collide(const Geom& a, const Geom& b) const {
  if (a.body == b.body) return false;  // one body, or both static
  auto joined_to_parent = [&](const Geom& child, const Geom& parent) {
    return child.body != world_index && parent.body != world_index && body_parent_[child.body] == parent.body;
  };
  if (joined_to_parent(a, b) || joined_to_parent(b, a)) return false;
  if (!((a.group & b.mask) && (b.group & a.mask))) return false;
  return !(std::holds_alternative<HalfSpace>(a.shape) && std::holds_alternative<HalfSpace>(b.shape));
}

PARTRACE_DECL void CollisionModel::validate_pose(const Transform& X, const std::string& who) {
  if (!X.rotation.allFinite() || !X.translation.allFinite()) throw std::invalid_argument(who + ": X_BG is not finite");
  const double orthogonality_error = (X.rotation.transpose() * X.rotation - Matrix3::Identity()).cwiseAbs().maxCoeff();
  const double determinant = X.rotation.determinant();
  if (orthogonality_error > 1e-9 || determinant < 0.0) {
    std::ostringstream message;
    message << who << ": X_BG.rotation is not a proper rotation (max |R^T R - I| = " << orthogonality_error << ", det R = " << determinant
            << ")";
    throw std::invalid_argument(message.str());
  }
}

PARTRACE_DECL void CollisionModel::validate_material(const Material& material, const std::string& who) {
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

}  // namespace partrace::geometry
