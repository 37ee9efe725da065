#pragma once
/// \file
/// `ConvexHull`: the convex hull of a point set (a mesh's vertices), built once, and the bounded
/// convex `Shape` it gives the narrow phase through its support function. Lengths in metres, in
/// the shape frame of the points.

#include <partrace/compilation.hpp>
#include <partrace/geometry/shapes.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

namespace partrace::geometry {

/// The convex hull of a finite point set: its vertices (a subset of the points) and its
/// triangular faces, each listed counter-clockwise seen from outside.
class ConvexHull {
 public:
  /// The hull of `points` (shape frame, m), by incremental construction: a first tetrahedron of
  /// extreme points, then each point outside the current hull replaces the faces it sees with a
  /// fan from the rim of that patch. Points within 1e-9 of the extent from the hull may or may
  /// not become vertices (see `build`), so a support value is exact to that. Throws
  /// std::invalid_argument if a point is not finite or the points span no volume (fewer than
  /// four, or all within 1e-7 of their extent of one plane).
  static ConvexHull of_points(const std::vector<Vector3>& points);

  /// The hull's vertices (shape frame, m).
  const std::vector<Vector3>& vertices() const { return vertices_; }
  /// The hull's faces as indices into `vertices()`, counter-clockwise seen from outside.
  const std::vector<std::array<int, 3>>& faces() const { return faces_; }

  /// The vertex farthest along `direction` (shape frame, m; the first of equals).
  Vector3 support(const Vector3& direction) const;

  /// Radius (m) of the smallest sphere about the shape-frame origin that contains the hull.
  double bounding_radius() const;

 private:
  struct Face {
    std::array<int, 3> corners;  // indices into the input points, counter-clockwise from outside
    Vector3 normal;              // unit outward normal (zero for a degenerate sliver, which nothing sees)
    double offset;               // normal . x on the face plane (m)
    bool alive = true;           // false once a point beyond it has replaced it
    int seen_by = -1;            // the last point whose visible region was searched through this face
    double height(const Vector3& point) const { return normal.dot(point) - offset; }
  };

  // The faces built so far and, for each directed edge of a live face, that face.
  struct Surface {
    const std::vector<Vector3>& points;
    std::vector<Face> faces;
    std::unordered_map<std::uint64_t, int> face_of_edge;
    int alive = 0;

    static std::uint64_t edge(int from, int to) { return (static_cast<std::uint64_t>(from) << 32) | static_cast<std::uint32_t>(to); }

    void add(int a, int b, int c) {
      Vector3 normal = (points[b] - points[a]).cross(points[c] - points[a]);
      const double length = normal.norm();
      normal = length > 0.0 ? Vector3(normal / length) : Vector3::Zero();
      const int index = static_cast<int>(faces.size());
      faces.push_back({{a, b, c}, normal, normal.dot(points[a])});
      face_of_edge[edge(a, b)] = index;
      face_of_edge[edge(b, c)] = index;
      face_of_edge[edge(c, a)] = index;
      ++alive;
    }

    void remove(int index) {
      Face& face = faces[index];
      face.alive = false;
      for (int k = 0; k < 3; ++k) {
        const auto found = face_of_edge.find(edge(face.corners[k], face.corners[(k + 1) % 3]));
        if (found != face_of_edge.end() && found->second == index) face_of_edge.erase(found);
      }
      --alive;
    }

    // Drops the dead faces once they outnumber the live ones, so that scans stay short.
    void compact() {
      if (static_cast<int>(faces.size()) < 2 * alive + 64) return;
      std::vector<Face> live;
      live.reserve(static_cast<std::size_t>(alive));
      for (const Face& face : faces) {
        if (face.alive) live.push_back(face);
      }
      faces = std::move(live);
      face_of_edge.clear();
      for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
        for (int k = 0; k < 3; ++k) face_of_edge[edge(faces[f].corners[k], faces[f].corners[(k + 1) % 3])] = f;
      }
    }
  };

  void build(const std::vector<Vector3>& input);

  std::vector<Vector3> vertices_;
  std::vector<std::array<int, 3>> faces_;
};

/// The hull as a bounded convex shape for the narrow phase (its support function reads the
/// shared hull; copies of the shape share it).
PARTRACE_DECL Convex convex_shape(std::shared_ptr<const ConvexHull> hull);

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/convex_hull.ipp>
#endif
