#pragma once
/// \file
/// Definitions of partrace/geometry/detail/simplex.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/detail/simplex.hpp>

namespace partrace::geometry::detail {

PARTRACE_DECL Vector3 Simplex::closest() const {
  Vector3 point = Vector3::Zero();
  for (int i = 0; i < size; ++i) point += weight[i] * vertex[i].difference;
  return point;
}

PARTRACE_DECL Vector3 Simplex::closest_on_a() const {
  Vector3 point = Vector3::Zero();
  for (int i = 0; i < size; ++i) point += weight[i] * vertex[i].on_a;
  return point;
}

PARTRACE_DECL Vector3 Simplex::closest_on_b() const {
  Vector3 point = Vector3::Zero();
  for (int i = 0; i < size; ++i) point += weight[i] * vertex[i].on_b;
  return point;
}

PARTRACE_DECL Feature make_feature(const Simplex& s, std::array<int, 3> index, std::array<double, 3> weight, int size) {
  Feature f{index, weight, size, 0.0};
  Vector3 point = Vector3::Zero();
  for (int k = 0; k < size; ++k) point += weight[k] * s.vertex[index[k]].difference;
  f.squared_distance = point.squaredNorm();
  return f;
}

PARTRACE_DECL Feature closest_on_segment(const Simplex& s, int i, int j) {
  const Vector3& a = s.vertex[i].difference;
  const Vector3 ab = s.vertex[j].difference - a;
  const double length_squared = ab.squaredNorm();
  const double t = length_squared > 0.0 ? -a.dot(ab) / length_squared : 0.0;
  if (t <= 0.0) return vertex_feature(s, i);
  if (t >= 1.0) return vertex_feature(s, j);
  return make_feature(s, {i, j, 0}, {1.0 - t, t, 0.0}, 2);
}

PARTRACE_DECL Feature closest_on_triangle(const Simplex& s, int i, int j, int k) {
  const Vector3& a = s.vertex[i].difference;
  const Vector3& b = s.vertex[j].difference;
  const Vector3& c = s.vertex[k].difference;
  const Vector3 ab = b - a;
  const Vector3 ac = c - a;
  const double d1 = -ab.dot(a);
  const double d2 = -ac.dot(a);
  if (d1 <= 0.0 && d2 <= 0.0) return vertex_feature(s, i);
  const double d3 = -ab.dot(b);
  const double d4 = -ac.dot(b);
  if (d3 >= 0.0 && d4 <= d3) return vertex_feature(s, j);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 - d3 > 0.0 ? d1 / (d1 - d3) : 0.0;
    return make_feature(s, {i, j, 0}, {1.0 - t, t, 0.0}, 2);
  }
  const double d5 = -ab.dot(c);
  const double d6 = -ac.dot(c);
  if (d6 >= 0.0 && d5 <= d6) return vertex_feature(s, k);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 - d6 > 0.0 ? d2 / (d2 - d6) : 0.0;
    return make_feature(s, {i, k, 0}, {1.0 - t, t, 0.0}, 2);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double denominator = (d4 - d3) + (d5 - d6);
    const double t = denominator > 0.0 ? (d4 - d3) / denominator : 0.0;
    return make_feature(s, {j, k, 0}, {1.0 - t, t, 0.0}, 2);
  }
  const double area = va + vb + vc;
  if (!(area > 0.0)) {
    // Degenerate (collinear) triangle: the answer lies on one of its edges.
    Feature best = closest_on_segment(s, i, j);
    for (const Feature& edge : {closest_on_segment(s, i, k), closest_on_segment(s, j, k)}) {
      if (edge.squared_distance < best.squared_distance) best = edge;
    }
    return best;
  }
  const double v = vb / area;
  const double w = vc / area;
  return make_feature(s, {i, j, k}, {1.0 - v - w, v, w}, 3);
}

PARTRACE_DECL bool origin_outside_face(const Simplex& s, int i, int j, int k, int opposite) {
  const Vector3& a = s.vertex[i].difference;
  const Vector3 normal = (s.vertex[j].difference - a).cross(s.vertex[k].difference - a);
  const double side_of_origin = -normal.dot(a);
  const double side_of_opposite = normal.dot(s.vertex[opposite].difference - a);
  const double flatness_tolerance = 1e-12 * normal.squaredNorm();
  return side_of_origin * side_of_opposite < 0.0 || side_of_opposite * side_of_opposite <= flatness_tolerance;
}

PARTRACE_DECL bool reduce_to_closest(Simplex& s) {
  Feature best;
  switch (s.size) {
    case 1:
      s.weight[0] = 1.0;
      return true;
    case 2:
      best = closest_on_segment(s, 0, 1);
      break;
    case 3:
      best = closest_on_triangle(s, 0, 1, 2);
      break;
    default: {
      static constexpr int faces[4][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}};
      bool outside_any = false;
      for (const auto& face : faces) {
        if (!origin_outside_face(s, face[0], face[1], face[2], face[3])) continue;
        const Feature candidate = closest_on_triangle(s, face[0], face[1], face[2]);
        if (!outside_any || candidate.squared_distance < best.squared_distance) best = candidate;
        outside_any = true;
      }
      if (!outside_any) return false;
    }
  }
  const std::array<SimplexVertex, 4> previous = s.vertex;
  for (int k = 0; k < best.size; ++k) {
    s.vertex[k] = previous[best.index[k]];
    s.weight[k] = best.weight[k];
  }
  s.size = best.size;
  return true;
}

}  // namespace partrace::geometry::detail
