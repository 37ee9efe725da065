#pragma once
/// \file
/// The polyhedral Coulomb cone: tangent bases, edge directions and the projection onto the
/// friction polygon.

#include <partrace/math/frames.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace partrace::contact {

/// Two unit tangents completing `normal` (unit) to a right-handed frame (t1, t2, n). The choice is
/// a fixed function of the normal, so the same contact always gets the same tangents.
inline void tangent_basis(const Vector3& normal, Vector3& t1, Vector3& t2) {
  const Vector3 helper = std::abs(normal.x()) < 0.57 ? Vector3::UnitX() : Vector3::UnitY();
  t1 = helper.cross(normal).normalized();
  t2 = normal.cross(t1);
}

/// Direction of edge `j` of a cone with `edges` edges, as (cos, sin) in the (t1, t2) basis.
inline Eigen::Vector2d cone_edge(int j, int edges) {
  const double angle = 2.0 * M_PI * static_cast<double>(j) / static_cast<double>(edges);
  return {std::cos(angle), std::sin(angle)};
}

/// Euclidean projection of the tangential impulse `f` (N s, in the (t1, t2) basis) onto the
/// friction polygon whose vertices are `limit` * cone_edge(j): the regular polygon inscribed in
/// the circle of radius limit = mu * normal impulse.
inline Eigen::Vector2d project_onto_friction_polygon(const Eigen::Vector2d& f, double limit, int edges) {
  if (limit <= 0.0) return Eigen::Vector2d::Zero();
  // Inside when on the inner side of every edge; the apothem is limit * cos(pi / edges).
  const double apothem = limit * std::cos(M_PI / edges);
  bool inside = true;
  for (int j = 0; j < edges && inside; ++j) {
    const Eigen::Vector2d mid = cone_edge(2 * j + 1, 2 * edges);  // outward normal of edge j
    if (mid.dot(f) > apothem) inside = false;
  }
  if (inside) return f;
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double best_distance = std::numeric_limits<double>::infinity();
  for (int j = 0; j < edges; ++j) {
    const Eigen::Vector2d a = limit * cone_edge(j, edges);
    const Eigen::Vector2d b = limit * cone_edge(j + 1, edges);
    const Eigen::Vector2d edge = b - a;
    const double s = std::clamp((f - a).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d candidate = a + s * edge;
    const double distance = (f - candidate).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

}  // namespace partrace::contact
