#pragma once
/// \file
/// The broad phase: which candidate pairs of a CollisionModel have overlapping world bounding
/// boxes at the current poses. Its buffers are sized once, so `update` never allocates.

#include <partrace/compilation.hpp>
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
  const std::vector<GeomPair>& update(const CollisionModel& model, std::span<const Transform> geom_poses, double margin);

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

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/broad_phase.ipp>
#endif
