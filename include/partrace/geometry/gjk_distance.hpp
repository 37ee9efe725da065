#pragma once
/// \file
/// Separation distance of two convex sets by the Gilbert-Johnson-Keerthi (GJK) algorithm on
/// their support functions. libccd has intersection and penetration tests but no distance, so
/// partrace carries its own; penetration is left to MPR (see detail/ccd_adapter.hpp).

#include <partrace/geometry/detail/simplex.hpp>

#include <cmath>
#include <limits>

namespace partrace::geometry {

/// What GJK found about two convex sets A and B (world frame, m).
struct GjkResult {
  /// True when the sets overlap or touch (closer than `GjkOptions::touching_distance`); the
  /// distance is then 0 and the points are a pair of nearby points of A and B.
  bool overlapping = false;
  /// Separation distance (m). When it exceeds the `stop_beyond` of the call, the search stopped
  /// early and this is a lower bound.
  double distance = 0.0;
  Vector3 point_on_a = Vector3::Zero();  ///< closest point of A, m
  Vector3 point_on_b = Vector3::Zero();  ///< closest point of B, m
  int iterations = 0;                    ///< support-function evaluations made
};

/// Accuracy and budget of `gjk_distance`.
struct GjkOptions {
  double tolerance = 1e-10;          ///< m: stop when the distance is known to within this
  double touching_distance = 1e-10;  ///< m: closer than this counts as overlapping
  int max_iterations = 128;          ///< support evaluations before returning the best estimate
};

/// The distance between convex sets A and B given by support functions in the world frame:
/// `support_a(d)` returns the point of A farthest along `d` (m), likewise `support_b`.
/// `initial_direction` is a guess of the direction from B to A (e.g. centre_a - centre_b); the
/// search stops as soon as the distance is proven larger than `stop_beyond` (m). Allocates nothing.
template <typename SupportA, typename SupportB>
GjkResult gjk_distance(const SupportA& support_a, const SupportB& support_b, const Vector3& initial_direction,
                       double stop_beyond = std::numeric_limits<double>::infinity(), const GjkOptions& options = {}) {
  // Vertices of A - B are on_a - on_b with on_a = support_a(-v), on_b = support_b(v), where v
  // is the current guess of the point of A - B closest to the origin.
  auto vertex_along = [&](const Vector3& v) {
    detail::SimplexVertex vertex;
    vertex.on_a = support_a(-v);
    vertex.on_b = support_b(v);
    vertex.difference = vertex.on_a - vertex.on_b;
    return vertex;
  };
  detail::Simplex simplex;
  simplex.vertex[0] = vertex_along(initial_direction.squaredNorm() > 0.0 ? initial_direction : Vector3::UnitX());
  simplex.weight[0] = 1.0;
  simplex.size = 1;
  GjkResult result;
  result.iterations = 1;
  Vector3 closest = simplex.vertex[0].difference;
  const double touching_squared = options.touching_distance * options.touching_distance;
  while (true) {
    const double closest_squared = closest.squaredNorm();
    if (closest_squared <= touching_squared) {
      result.overlapping = true;
      result.point_on_a = simplex.closest_on_a();
      result.point_on_b = simplex.closest_on_b();
      return result;
    }
    if (result.iterations >= options.max_iterations) break;
    const detail::SimplexVertex candidate = vertex_along(closest);
    ++result.iterations;
    const double closest_norm = std::sqrt(closest_squared);
    const double projection = closest.dot(candidate.difference);  // |closest| times a lower bound on the distance
    if (projection > stop_beyond * closest_norm) {
      result.distance = projection / closest_norm;
      result.point_on_a = simplex.closest_on_a();
      result.point_on_b = simplex.closest_on_b();
      return result;
    }
    // The upper bound |closest| and the lower bound projection / |closest| agree: converged.
    if (closest_squared - projection <= options.tolerance * closest_norm) break;
    bool repeated = false;
    for (int i = 0; i < simplex.size; ++i) {
      repeated = repeated || (simplex.vertex[i].difference - candidate.difference).squaredNorm() <= 1e-24 * closest_squared;
    }
    if (repeated) break;
    const detail::Simplex previous = simplex;
    simplex.vertex[simplex.size++] = candidate;
    if (!detail::reduce_to_closest(simplex)) {
      // The origin is inside the tetrahedron; report the last face's points as the estimate.
      --simplex.size;
      result.overlapping = true;
      result.point_on_a = simplex.closest_on_a();
      result.point_on_b = simplex.closest_on_b();
      return result;
    }
    const Vector3 next = simplex.closest();
    if (next.squaredNorm() >= closest_squared) {  // floating point allows no further progress
      simplex = previous;
      break;
    }
    closest = next;
  }
  result.point_on_a = simplex.closest_on_a();
  result.point_on_b = simplex.closest_on_b();
  result.distance = (result.point_on_a - result.point_on_b).norm();
  return result;
}

}  // namespace partrace::geometry
