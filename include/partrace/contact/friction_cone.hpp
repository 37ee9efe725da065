#pragma once
/// \file
/// The polyhedral Coulomb cone: tangent bases, edge directions and the friction polygon with its
/// projection, the one place the solvers take the friction model from.

#include <partrace/compilation.hpp>
#include <partrace/math/frames.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace partrace::contact {

/// Two unit tangents completing `normal` (unit) to a right-handed frame (t1, t2, n). The choice is
/// a fixed function of the normal, so the same contact always gets the same tangents.
PARTRACE_DECL void tangent_basis(const Vector3& normal, Vector3& t1, Vector3& t2);

/// Direction of edge `j` of a cone with `edges` edges, as (cos, sin) in the (t1, t2) basis.
PARTRACE_DECL Eigen::Vector2d cone_edge(int j, int edges);

/// The friction polygon of a cone with `edges` edges: the regular polygon inscribed in the circle
/// of radius mu * normal impulse whose vertices point along cone_edge(j). Its directions are
/// computed once, so projecting costs `edges` dot products and no trigonometry.
class FrictionPolygon {
 public:
  /// Most edges a polygon may have (ContactSettings::friction_edges allows as many).
  static constexpr int max_edges = 64;

  /// Throws std::invalid_argument unless 3 <= edges <= max_edges.
  explicit FrictionPolygon(int edges);

  int edges() const { return edges_; }                                         ///< number of edges
  const Eigen::Vector2d& vertex(int j) const { return vertices_[j]; }          ///< unit vertex j (cos, sin)
  /// Unit outward normal of edge j, the edge from vertex j to vertex j + 1.
  const Eigen::Vector2d& outward_normal(int j) const { return outward_normals_[j]; }
  /// Distance of every edge from the centre for radius 1: cos(pi / edges).
  double apothem() const { return apothem_; }

  /// Where `f` lies on the polygon of radius `limit` (> 0).
  struct Place {
    enum Kind { inside, edge, vertex } kind = inside;  ///< strictly inside, on an edge's interior, or at a vertex
    int index = 0;                                     ///< the edge or vertex
  };
  /// Classifies `f` (in the polygon or on its boundary) with the relative tolerance `slack`: on the
  /// boundary when within slack * limit of it, at a vertex when within slack of an end of its edge.
  Place place(const Eigen::Vector2d& f, double limit, double slack) const;

  /// Euclidean projection of the tangential impulse `f` (N s, in the (t1, t2) basis) onto the
  /// polygon of radius `limit` (mu times the normal impulse; none when limit <= 0). Outside the
  /// polygon, the nearest point lies on the edge whose outward normal is most aligned with f (the
  /// edge of f's angular sector), clamped to that edge's ends.
  Eigen::Vector2d project(const Eigen::Vector2d& f, double limit) const;

  /// True when `f` lies in the polygon of radius `limit` (boundary included).
  bool contains(const Eigen::Vector2d& f, double limit) const;

 private:
  // The edge whose outward normal is most aligned with f.
  int facing_edge(const Eigen::Vector2d& f) const;

  int edges_;
  double apothem_;  // distance of each edge from the centre, for radius 1
  std::array<Eigen::Vector2d, max_edges> vertices_{};
  std::array<Eigen::Vector2d, max_edges> outward_normals_{};
};

/// Euclidean projection of the tangential impulse `f` (N s, in the (t1, t2) basis) onto the
/// friction polygon of `edges` edges and radius `limit` (see FrictionPolygon, which a solver
/// should keep instead of calling this in a loop).
inline Eigen::Vector2d project_onto_friction_polygon(const Eigen::Vector2d& f, double limit, int edges) {
  return FrictionPolygon(edges).project(f, limit);
}

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/friction_cone.ipp>
#endif
