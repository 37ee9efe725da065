#pragma once
/// \file
/// The broad phase: which candidate pairs of a CollisionModel have overlapping world bounding
/// boxes at the current poses. Its buffers are sized once, so `update` never allocates.

#include <partrace/geometry/aabb.hpp>
#include <partrace/geometry/collision_model.hpp>

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::geometry {

/// Per-particle broad-phase workspace for one CollisionModel.
///
/// Every candidate pair is tested (the candidate list is already filtered and short for the
/// robots partrace simulates), so the cost is linear in the number of candidate pairs.
class BroadPhase {
 public:
  /// Sizes the buffers for `model`, which must be finalized (throws std::logic_error otherwise).
  explicit BroadPhase(const CollisionModel& model)
      : aabbs_(model.geoms().size()), candidate_count_(model.candidate_pairs().size()) {
    overlapping_pairs_.reserve(candidate_count_);
  }

  /// Computes the world bounding box of every geom from `geom_poses` (X_WG, one per geom, e.g.
  /// from CollisionModel::geom_world_poses), each grown by margin / 2 so that two boxes overlap
  /// whenever their shapes are closer than `margin` (m, >= 0), and lists the candidate pairs whose
  /// boxes overlap. Returns that list. Throws std::invalid_argument if `model` is not the one
  /// this workspace was sized for or the number of poses is wrong.
  const std::vector<GeomPair>& update(const CollisionModel& model, std::span<const Transform> geom_poses, double margin) {
    const std::vector<GeomPair>& candidates = model.candidate_pairs();
    if (geom_poses.size() != aabbs_.size() || model.geoms().size() != aabbs_.size() || candidates.size() != candidate_count_) {
      throw std::invalid_argument("BroadPhase::update: sized for " + std::to_string(aabbs_.size()) + " geoms and " +
                                  std::to_string(candidate_count_) + " candidate pairs, got " +
                                  std::to_string(geom_poses.size()) + " poses for a model with " +
                                  std::to_string(model.geoms().size()) + " geoms and " +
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

  /// World bounding boxes (m) of the geoms, inflated by margin / 2; filled by update().
  const std::vector<Aabb>& aabbs() const { return aabbs_; }

  /// Candidate pairs whose boxes overlapped at the last update(), in candidate order.
  const std::vector<GeomPair>& overlapping_pairs() const { return overlapping_pairs_; }

 private:
  std::vector<Aabb> aabbs_;                  // (geoms) inflated world boxes; update()
  std::vector<GeomPair> overlapping_pairs_;  // (<= candidate pairs) capacity reserved up front; update()
  std::size_t candidate_count_;              // candidate pairs of the model this was sized for
};

}  // namespace partrace::geometry
