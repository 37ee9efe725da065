#pragma once
/// \file
/// Definitions of partrace/geometry/broad_phase.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/broad_phase.hpp>

namespace partrace::geometry {

PARTRACE_DECL const std::vector<GeomPair>& BroadPhase::update(const CollisionModel& model, std::span<const Transform> geom_poses,
                                                              double margin) {
  const std::vector<GeomPair>& candidates = model.candidate_pairs();
  if (geom_poses.size() != aabbs_.size() || model.geoms().size() != aabbs_.size() || candidates.size() != candidate_count_) {
    throw std::invalid_argument("BroadPhase::update: sized for " + std::to_string(aabbs_.size()) + " geoms and " +
                                std::to_string(candidate_count_) + " candidate pairs, got " + std::to_string(geom_poses.size()) +
                                " poses for a model with " + std::to_string(model.geoms().size()) + " geoms and " +
                                std::to_string(candidates.size()) + " candidate pairs");
  }
  if (!(margin >= 0.0)) throw std::invalid_argument("BroadPhase::update: margin must be non-negative");
  const std::vector<Geom>& geoms = model.geoms();
  for (std::size_t g = 0; g < aabbs_.size(); ++g) aabbs_[g] = world_aabb(geoms[g].shape, geom_poses[g]).inflated(0.5 * margin);
  overlapping_pairs_.clear();
  for (const GeomPair& pair : candidates) {
    if (aabbs_[pair.a].overlaps(aabbs_[pair.b])) overlapping_pairs_.push_back(pair);
  }
  return overlapping_pairs_;
}

}  // namespace partrace::geometry
