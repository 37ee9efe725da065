#pragma once
/// \file
/// Internal to gjk_distance.hpp: the GJK simplex and the closest point of a simplex (point,
/// segment, triangle, tetrahedron) to the origin, found by Voronoi-region tests.

#include <partrace/compilation.hpp>
#include <partrace/math/frames.hpp>

#include <array>

namespace partrace::geometry::detail {

/// A vertex of the Minkowski difference A - B with the support points it came from (world, m).
struct SimplexVertex {
  Vector3 difference;  ///< on_a - on_b
  Vector3 on_a;        ///< support point of A
  Vector3 on_b;        ///< support point of B
};

/// Up to four vertices of A - B and the barycentric weights of the point of their hull closest
/// to the origin.
struct Simplex {
  std::array<SimplexVertex, 4> vertex;
  std::array<double, 4> weight{};
  int size = 0;

  /// The weighted point of A - B (m).
  Vector3 closest() const;
  /// The weighted point of A (m).
  Vector3 closest_on_a() const;
  /// The weighted point of B (m).
  Vector3 closest_on_b() const;
};

/// A sub-simplex (indices into a Simplex) with weights, and the squared distance of its
/// weighted point from the origin.
struct Feature {
  std::array<int, 3> index{};
  std::array<double, 3> weight{};
  int size = 0;
  double squared_distance = 0.0;
};

PARTRACE_DECL Feature make_feature(const Simplex& s, std::array<int, 3> index, std::array<double, 3> weight, int size);

inline Feature vertex_feature(const Simplex& s, int i) { return make_feature(s, {i, 0, 0}, {1.0, 0.0, 0.0}, 1); }

/// Closest point of segment (i, j) to the origin.
PARTRACE_DECL Feature closest_on_segment(const Simplex& s, int i, int j);

/// Closest point of triangle (i, j, k) to the origin, by the regions of its vertices, edges and face.
PARTRACE_DECL Feature closest_on_triangle(const Simplex& s, int i, int j, int k);

/// True when the origin lies strictly on the other side of plane (i, j, k) from vertex `opposite`,
/// or the tetrahedron is flat there (then every face must be examined).
PARTRACE_DECL bool origin_outside_face(const Simplex& s, int i, int j, int k, int opposite);

/// Reduces `s` to the sub-simplex that holds its point closest to the origin and sets the
/// weights. Returns false when the origin lies inside the tetrahedron (the shapes overlap).
PARTRACE_DECL bool reduce_to_closest(Simplex& s);

}  // namespace partrace::geometry::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/detail/impl/simplex.ipp>
#endif
