#pragma once
/// \file
/// Definitions of partrace/geometry/convex_pair.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/convex_pair.hpp>

namespace partrace::geometry {
namespace detail {

PARTRACE_DECL void add_if_within(const DistanceResult& result, double margin, ContactManifold& out) {
  if (result.distance < margin) {
    out.add({0.5 * (result.point_on_a + result.point_on_b), result.normal, result.distance});
  }
}

PARTRACE_DECL DistanceResult placed_signed_distance(const PlacedConvex& a, const PlacedConvex& b, double stop_beyond) {
  auto core_a = [&](const Vector3& d) { return a.core_support(d); };
  auto core_b = [&](const Vector3& d) { return b.core_support(d); };
  const GjkResult core = gjk_distance(core_a, core_b, a.interior - b.interior, stop_beyond + a.sweep_radius + b.sweep_radius);

  DistanceResult result;
  const Vector3 centre_line = b.interior - a.interior;
  const Vector3 fallback_normal = centre_line.squaredNorm() > 0.0 ? Vector3(centre_line.normalized()) : Vector3::UnitZ();
  if (!core.overlapping) {
    const Vector3 gap = core.point_on_b - core.point_on_a;
    result.normal = gap.squaredNorm() > 0.0 ? Vector3(gap.normalized()) : fallback_normal;
    result.distance = core.distance - a.sweep_radius - b.sweep_radius;
    result.point_on_a = core.point_on_a + a.sweep_radius * result.normal;
    result.point_on_b = core.point_on_b - b.sweep_radius * result.normal;
    return result;
  }
  auto full_a = [&](const Vector3& d) { return a.full_support(d); };
  auto full_b = [&](const Vector3& d) { return b.full_support(d); };
  const Penetration penetration = mpr_penetration(full_a, a.interior, full_b, b.interior);
  if (penetration.overlapping && penetration.direction.squaredNorm() > 0.0) {
    result.normal = penetration.direction;
    result.distance = -penetration.depth;
    result.point_on_a = penetration.position + (0.5 * penetration.depth) * result.normal;
    result.point_on_b = penetration.position - (0.5 * penetration.depth) * result.normal;
  } else {
    // The cores touch and MPR found no depth beyond them: only the swept radii overlap.
    result.normal = fallback_normal;
    result.distance = -(a.sweep_radius + b.sweep_radius);
    result.point_on_a = core.point_on_a + a.sweep_radius * result.normal;
    result.point_on_b = core.point_on_b - b.sweep_radius * result.normal;
  }
  const double clearance = 0.01 * std::min(a.bounding_radius, b.bounding_radius);
  return refine_penetration(full_a, full_b, result, clearance);
}

}  // namespace detail
}  // namespace partrace::geometry
