#pragma once
/// \file
/// Definitions of partrace/contact/friction_cone.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/friction_cone.hpp>

namespace partrace::contact {

PARTRACE_DECL void tangent_basis(const Vector3& normal, Vector3& t1, Vector3& t2) {
  const Vector3 helper = std::abs(normal.x()) < 0.57 ? Vector3::UnitX() : Vector3::UnitY();
  t1 = helper.cross(normal).normalized();
  t2 = normal.cross(t1);
}

PARTRACE_DECL Eigen::Vector2d cone_edge(int j, int edges) {
  const double angle = 2.0 * M_PI * static_cast<double>(j) / static_cast<double>(edges);
  return {std::cos(angle), std::sin(angle)};
}

PARTRACE_DECL FrictionPolygon::FrictionPolygon(int edges) : edges_(edges), apothem_(std::cos(M_PI / edges)) {
  if (edges < 3 || edges > max_edges) throw std::invalid_argument("FrictionPolygon: edges = " + std::to_string(edges) + "; need 3 to 64");
  for (int j = 0; j < edges; ++j) {
    vertices_[j] = cone_edge(j, edges);
    outward_normals_[j] = cone_edge(2 * j + 1, 2 * edges);
  }
}

PARTRACE_DECL FrictionPolygon::Place FrictionPolygon::place(const Eigen::Vector2d& f, double limit, double slack) const {
  const int facing = facing_edge(f);
  if (outward_normals_[facing].dot(f) < (1.0 - slack) * limit * apothem_) return {Place::inside, 0};
  const Eigen::Vector2d a = limit * vertices_[facing];
  const Eigen::Vector2d edge = limit * vertices_[(facing + 1) % edges_] - a;
  const double s = (f - a).dot(edge) / edge.squaredNorm();
  if (s <= slack) return {Place::vertex, facing};
  if (s >= 1.0 - slack) return {Place::vertex, (facing + 1) % edges_};
  return {Place::edge, facing};
}

PARTRACE_DECL Eigen::Vector2d FrictionPolygon::project(const Eigen::Vector2d& f, double limit) const {
  if (limit <= 0.0) return Eigen::Vector2d::Zero();
  const int facing = facing_edge(f);
  if (outward_normals_[facing].dot(f) <= limit * apothem_) return f;
  const Eigen::Vector2d a = limit * vertices_[facing];
  const Eigen::Vector2d edge = limit * vertices_[(facing + 1) % edges_] - a;
  const double s = std::clamp((f - a).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
  return a + s * edge;
}

PARTRACE_DECL bool FrictionPolygon::contains(const Eigen::Vector2d& f, double limit) const {
  if (limit <= 0.0) return f.isZero(0.0);
  return outward_normals_[facing_edge(f)].dot(f) <= limit * apothem_;
}

PARTRACE_DECL int FrictionPolygon::facing_edge(const Eigen::Vector2d& f) const {
  int facing = 0;
  double reach = outward_normals_[0].dot(f);
  for (int j = 1; j < edges_; ++j) {
    const double along = outward_normals_[j].dot(f);
    if (along > reach) {
      reach = along;
      facing = j;
    }
  }
  return facing;
}

}  // namespace partrace::contact
