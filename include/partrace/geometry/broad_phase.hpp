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
/// A model with few candidate pairs per geom (a robot's filtered list) has every candidate pair
/// tested. One with many (a scene of many free bodies, where every shape may meet every other:
/// 22 humanoids give some 87,000 pairs over 420 geoms) is swept and pruned instead: along the
/// axis over which the boxes' centres spread the most, the geoms are kept sorted by the lower
/// bound of their boxes (an insertion sort from the last update's order, nearly linear while the
/// bodies move a little per step), each geom is tested against the ones that follow it until
/// their lower bound passes its upper one, and the overlapping pairs that are candidates are
/// sorted into candidate order. Both give the same list.
class BroadPhase {
 public:
  /// Candidate pairs per geom above which `update` sweeps and prunes.
  static constexpr std::size_t sweep_pairs_per_geom = 8;

  /// Sizes the buffers for `model`, which must be finalized (throws std::logic_error otherwise).
  explicit BroadPhase(const CollisionModel& model);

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

  /// True when `update` sweeps and prunes rather than testing every candidate pair.
  bool sweeps() const { return !sweep_order_.empty(); }

 private:
  // Lists the overlapping candidate pairs by sweep and prune (see the class comment).
  void sweep_and_prune(const std::vector<GeomPair>& candidates);
  // The axis (0, 1, 2: x, y, z) along which the finite boxes' centres spread the most.
  int widest_axis() const;
  // True when (a, b), a < b, is a candidate pair.
  bool is_candidate(const std::vector<GeomPair>& candidates, int a, int b) const;

  int sweep_axis_ = 0;                       // the axis sweep_order_ is sorted along
  std::vector<int> sweep_order_;             // (geoms, when sweeping) geoms by ascending lower bound of their box along sweep_axis_
  std::vector<int> first_candidate_;         // (geoms + 1, when sweeping) candidates with first geom g: [first_candidate_[g], first_candidate_[g + 1])
  std::vector<Aabb> aabbs_;                  // (geoms) inflated world boxes; update()
  std::vector<GeomPair> overlapping_pairs_;  // (<= candidate pairs) capacity reserved up front; update()
  std::size_t candidate_count_;              // candidate pairs of the model this was sized for
};

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/broad_phase.ipp>
#endif
