#pragma once
/// \file
/// Definitions of partrace/geometry/broad_phase.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/broad_phase.hpp>

#include <algorithm>

namespace partrace::geometry {

PARTRACE_DECL BroadPhase::BroadPhase(const CollisionModel& model)
    : aabbs_(model.geoms().size()), candidate_count_(model.candidate_pairs().size()) {
  overlapping_pairs_.reserve(candidate_count_);
  const std::size_t geoms = aabbs_.size();
  if (candidate_count_ <= sweep_pairs_per_geom * geoms) return;
  sweep_order_.resize(geoms);
  for (std::size_t g = 0; g < geoms; ++g) sweep_order_[g] = static_cast<int>(g);
  first_candidate_.assign(geoms + 1, 0);
  for (const GeomPair& pair : model.candidate_pairs()) ++first_candidate_[static_cast<std::size_t>(pair.a) + 1];
  for (std::size_t g = 0; g < geoms; ++g) first_candidate_[g + 1] += first_candidate_[g];
}

PARTRACE_DECL bool BroadPhase::is_candidate(const std::vector<GeomPair>& candidates, int a, int b) const {
  // The candidates are sorted by (a, b), so those of geom a are a run sorted by b.
  const auto begin = candidates.begin() + first_candidate_[static_cast<std::size_t>(a)];
  const auto end = candidates.begin() + first_candidate_[static_cast<std::size_t>(a) + 1];
  const auto found = std::lower_bound(begin, end, b, [](const GeomPair& pair, int geom) { return pair.b < geom; });
  return found != end && found->b == b;
}

PARTRACE_DECL int BroadPhase::widest_axis() const {
  // The spread of the finite boxes' centres along each axis (a ground plane's box is infinite).
  Vector3 sum = Vector3::Zero();
  Vector3 sum_of_squares = Vector3::Zero();
  int finite = 0;
  for (const Aabb& box : aabbs_) {
    if (!box.min.allFinite() || !box.max.allFinite()) continue;
    const Vector3 centre = 0.5 * (box.min + box.max);
    sum += centre;
    sum_of_squares += centre.cwiseProduct(centre);
    ++finite;
  }
  if (finite == 0) return sweep_axis_;
  const Vector3 spread = sum_of_squares - sum.cwiseProduct(sum) / static_cast<double>(finite);
  int axis = 0;
  spread.maxCoeff(&axis);
  return axis;
}

PARTRACE_DECL void BroadPhase::sweep_and_prune(const std::vector<GeomPair>& candidates) {
  const int axis = widest_axis();
  const auto lower = [this, axis](int geom) { return aabbs_[static_cast<std::size_t>(geom)].min(axis); };
  if (axis != sweep_axis_) {
    sweep_axis_ = axis;
    std::sort(sweep_order_.begin(), sweep_order_.end(), [&](int a, int b) { return lower(a) < lower(b); });
  } else {
    // Insertion sort: the last update's order is nearly right.
    for (std::size_t i = 1; i < sweep_order_.size(); ++i) {
      const int geom = sweep_order_[i];
      const double key = lower(geom);
      std::size_t j = i;
      for (; j > 0 && lower(sweep_order_[j - 1]) > key; --j) sweep_order_[j] = sweep_order_[j - 1];
      sweep_order_[j] = geom;
    }
  }
  for (std::size_t i = 0; i < sweep_order_.size(); ++i) {
    const Aabb& box = aabbs_[static_cast<std::size_t>(sweep_order_[i])];
    for (std::size_t j = i + 1; j < sweep_order_.size(); ++j) {
      const Aabb& other = aabbs_[static_cast<std::size_t>(sweep_order_[j])];
      if (other.min(axis) > box.max(axis)) break;  // and so are all that follow
      if (!box.overlaps(other)) continue;
      const int a = std::min(sweep_order_[i], sweep_order_[j]);
      const int b = std::max(sweep_order_[i], sweep_order_[j]);
      if (is_candidate(candidates, a, b)) overlapping_pairs_.push_back({a, b});
    }
  }
  std::sort(overlapping_pairs_.begin(), overlapping_pairs_.end());  // into candidate order
}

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
  if (sweeps()) {
    sweep_and_prune(candidates);
    return overlapping_pairs_;
  }
  for (const GeomPair& pair : candidates) {
    if (aabbs_[pair.a].overlaps(aabbs_[pair.b])) overlapping_pairs_.push_back(pair);
  }
  return overlapping_pairs_;
}

}  // namespace partrace::geometry
