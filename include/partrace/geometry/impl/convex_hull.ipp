#pragma once
/// \file
/// Definitions of partrace/geometry/convex_hull.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/convex_hull.hpp>

namespace partrace::geometry {

PARTRACE_DECL ConvexHull ConvexHull::of_points(const std::vector<Vector3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      std::ostringstream message;
      message << "ConvexHull: point " << i << " is not finite: (" << points[i].transpose() << ")";
      throw std::invalid_argument(message.str());
    }
  }
  // Repeated points (an STL's shared corners) are one point.
  std::vector<Vector3> distinct = points;
  auto lexicographic = [](const Vector3& a, const Vector3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(distinct.begin(), distinct.end(), lexicographic);
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 4)
    throw std::invalid_argument("ConvexHull: needs at least 4 distinct points, got " + std::to_string(distinct.size()));
  ConvexHull hull;
  hull.build(distinct);
  return hull;
}

PARTRACE_DECL Vector3 ConvexHull::support(const Vector3& direction) const {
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

PARTRACE_DECL double ConvexHull::bounding_radius() const {
  double radius = 0.0;
  for (const Vector3& vertex : vertices_) radius = std::max(radius, vertex.norm());
  return radius;
}

PARTRACE_DECL void ConvexHull::build(const std::vector<Vector3>& input) {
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

PARTRACE_DECL Convex convex_shape(std::shared_ptr<const ConvexHull> hull) {
  const double radius = hull->bounding_radius();
  return Convex::make([hull = std::move(hull)](const Vector3& direction) { return hull->support(direction); }, radius);
}

}  // namespace partrace::geometry
