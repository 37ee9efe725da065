#pragma once
/// \file
/// `ConvexHull`: the convex hull of a point set (a mesh's vertices), built once, and the bounded
/// convex `Shape` it gives the narrow phase through its support function. Lengths in metres, in
/// the shape frame of the points.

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
  static ConvexHull of_points(const std::vector<Vector3>& points) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite()) {
        std::ostringstream message;
        message << "ConvexHull: point " << i << " is not finite: (" << points[i].transpose() << ")";
        throw std::invalid_argument(message.str());
      }
    }
    // Repeated points (an STL's shared corners) are one point.
    std::vector<Vector3> distinct = points;
    auto lexicographic = [](const Vector3& a, const Vector3& b) { return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3); };
    std::sort(distinct.begin(), distinct.end(), lexicographic);
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (distinct.size() < 4) throw std::invalid_argument("ConvexHull: needs at least 4 distinct points, got " + std::to_string(distinct.size()));
    ConvexHull hull;
    hull.build(distinct);
    return hull;
  }

  /// The hull's vertices (shape frame, m).
  const std::vector<Vector3>& vertices() const { return vertices_; }
  /// The hull's faces as indices into `vertices()`, counter-clockwise seen from outside.
  const std::vector<std::array<int, 3>>& faces() const { return faces_; }

  /// The vertex farthest along `direction` (shape frame, m; the first of equals).
  Vector3 support(const Vector3& direction) const {
    std::size_t best = 0;
    double best_projection = vertices_[0].dot(direction);
    for (std::size_t i = 1; i < vertices_.size(); ++i) {
      const double projection = vertices_[i].dot(direction);
      if (projection > best_projection) {
        best_projection = projection;
        best = i;
      }
    }
    return vertices_[best];
  }

  /// Radius (m) of the smallest sphere about the shape-frame origin that contains the hull.
  double bounding_radius() const {
    double radius = 0.0;
    for (const Vector3& vertex : vertices_) radius = std::max(radius, vertex.norm());
    return radius;
  }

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

  void build(const std::vector<Vector3>& input) {
    const int count = static_cast<int>(input.size());
    Vector3 lowest = input[0], highest = input[0];
    for (const Vector3& p : input) {
      lowest = lowest.cwiseMin(p);
      highest = highest.cwiseMax(p);
    }
    const double extent = std::max((highest - lowest).maxCoeff(), 1e-300);
    // Meshes are full of collinear and coplanar points (a cylinder's rows of vertices), on which
    // an incremental hull makes sliver faces with meaningless normals. Moving every point by a
    // fixed pseudo-random 1e-9 of the extent puts them in general position; the hull is built on
    // the moved points and keeps the original ones, so a support value is off by at most that.
    std::vector<Vector3> points(input.size());
    std::mt19937_64 jitter_stream(20261218);
    std::uniform_real_distribution<double> jitter(-1e-9 * extent, 1e-9 * extent);
    for (int i = 0; i < count; ++i) {
      points[i] = input[i];
      for (int k = 0; k < 3; ++k) points[i](k) += jitter(jitter_stream);
    }
    const double tolerance = 1e-13 * extent;
    const double flatness = 1e-7 * extent;  // thinner than this (and than the jitter's reach) spans no volume
    auto degenerate = [&]() {
      std::ostringstream message;
      message << "ConvexHull: the " << count << " points span no volume (they lie within " << flatness
              << " m of a plane), so they have no convex hull to collide";
      return std::invalid_argument(message.str());
    };
    // The first tetrahedron: the lowest x, the point farthest from it, from their line, from their plane.
    auto farthest = [&](auto&& distance) {
      int best = 0;
      for (int i = 1; i < count; ++i) {
        if (distance(points[i]) > distance(points[best])) best = i;
      }
      return best;
    };
    const int p0 = farthest([](const Vector3& p) { return -p.x(); });
    const int p1 = farthest([&](const Vector3& p) { return (p - points[p0]).squaredNorm(); });
    const Vector3 line = (points[p1] - points[p0]).normalized();
    const int p2 = farthest([&](const Vector3& p) { return (p - points[p0]).cross(line).squaredNorm(); });
    const Vector3 plane_normal = (points[p1] - points[p0]).cross(points[p2] - points[p0]);
    if (!(plane_normal.norm() > flatness * (points[p1] - points[p0]).norm())) throw degenerate();
    const Vector3 unit_plane_normal = plane_normal.normalized();
    const int p3 = farthest([&](const Vector3& p) { return std::abs(unit_plane_normal.dot(p - points[p0])); });
    const double lift = unit_plane_normal.dot(points[p3] - points[p0]);
    if (!(std::abs(lift) > flatness)) throw degenerate();
    Surface surface{points, {}, {}, 0};
    if (lift < 0.0) {
      surface.add(p0, p1, p2), surface.add(p0, p3, p1), surface.add(p1, p3, p2), surface.add(p2, p3, p0);
    } else {
      surface.add(p0, p2, p1), surface.add(p0, p1, p3), surface.add(p1, p2, p3), surface.add(p2, p0, p3);
    }
    // Each further point outside the hull: the faces it sees, searched from the one it sees most
    // through shared edges (so they form one patch), give way to a fan from the patch's rim.
    std::vector<int> patch, stack;
    std::vector<std::array<int, 2>> rim;
    for (int i = 0; i < count; ++i) {
      if (i == p0 || i == p1 || i == p2 || i == p3) continue;
      const Vector3& point = points[i];
      int first = -1;
      double highest_face = tolerance;
      for (int f = 0; f < static_cast<int>(surface.faces.size()); ++f) {
        const Face& face = surface.faces[f];
        if (!face.alive) continue;
        const double height = face.height(point);
        if (height > highest_face) highest_face = height, first = f;
      }
      if (first < 0) continue;
      patch.clear();
      rim.clear();
      stack.assign(1, first);
      surface.faces[first].seen_by = i;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        patch.push_back(f);
        for (int k = 0; k < 3; ++k) {
          const int a = surface.faces[f].corners[k], b = surface.faces[f].corners[(k + 1) % 3];
          const auto across = surface.face_of_edge.find(Surface::edge(b, a));
          if (across == surface.face_of_edge.end()) continue;
          Face& neighbour = surface.faces[across->second];
          if (neighbour.seen_by == i) continue;  // already in the patch
          if (neighbour.height(point) > tolerance) {
            neighbour.seen_by = i;
            stack.push_back(across->second);
          } else {
            rim.push_back({a, b});
          }
        }
      }
      for (const int f : patch) surface.remove(f);
      for (const auto& [a, b] : rim) surface.add(a, b, i);
      surface.compact();
    }
    std::vector<int> vertex_of_point(points.size(), -1);
    for (const Face& face : surface.faces) {
      if (!face.alive) continue;
      std::array<int, 3> corners{};
      for (int k = 0; k < 3; ++k) {
        int& vertex = vertex_of_point[face.corners[k]];
        if (vertex < 0) {
          vertex = static_cast<int>(vertices_.size());
          vertices_.push_back(input[face.corners[k]]);
        }
        corners[k] = vertex;
      }
      faces_.push_back(corners);
    }
  }

  std::vector<Vector3> vertices_;
  std::vector<std::array<int, 3>> faces_;
};

/// The hull as a bounded convex shape for the narrow phase (its support function reads the
/// shared hull; copies of the shape share it).
inline Convex convex_shape(std::shared_ptr<const ConvexHull> hull) {
  const double radius = hull->bounding_radius();
  return Convex::make([hull = std::move(hull)](const Vector3& direction) { return hull->support(direction); }, radius);
}

}  // namespace partrace::geometry
