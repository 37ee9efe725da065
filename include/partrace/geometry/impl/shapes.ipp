#pragma once
/// \file
/// Definitions of partrace/geometry/shapes.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/shapes.hpp>

namespace partrace::geometry {
namespace detail {

PARTRACE_DECL void require_positive(double value, std::string_view shape, std::string_view field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream message;
    message << shape << ": " << field << " must be positive and finite, got " << value;
    throw std::invalid_argument(message.str());
  }
}

PARTRACE_DECL void require_positive(const Vector3& vector, std::string_view shape, std::string_view field) {
  static constexpr std::string_view component[] = {".x", ".y", ".z"};
  for (int i = 0; i < 3; ++i) require_positive(vector(i), shape, std::string(field) + std::string(component[i]));
}

}  // namespace detail
}  // namespace partrace::geometry

namespace partrace::geometry {

PARTRACE_DECL Sphere Sphere::make(double radius) {
  const Sphere sphere{radius};
  sphere.validate();
  return sphere;
}

PARTRACE_DECL Box Box::make(const Vector3& half_extents) {
  const Box box{half_extents};
  box.validate();
  return box;
}

PARTRACE_DECL Box Box::from_size(const Vector3& size) {
  detail::require_positive(size, "Box", "size");
  return Box{0.5 * size};
}

PARTRACE_DECL Cylinder Cylinder::make(double radius, double half_length) {
  const Cylinder cylinder{radius, half_length};
  cylinder.validate();
  return cylinder;
}

PARTRACE_DECL void Cylinder::validate() const {
  detail::require_positive(radius, "Cylinder", "radius");
  detail::require_positive(half_length, "Cylinder", "half_length");
}

PARTRACE_DECL Capsule Capsule::make(double radius, double half_length) {
  const Capsule capsule{radius, half_length};
  capsule.validate();
  return capsule;
}

PARTRACE_DECL void Capsule::validate() const {
  detail::require_positive(radius, "Capsule", "radius");
  if (!(std::isfinite(half_length) && half_length >= 0.0)) {
    std::ostringstream message;
    message << "Capsule: half_length must be non-negative and finite, got " << half_length;
    throw std::invalid_argument(message.str());
  }
}

PARTRACE_DECL DiskEdge DiskEdge::make(double radius) {
  const DiskEdge disk{radius};
  disk.validate();
  return disk;
}

PARTRACE_DECL Convex Convex::make(std::function<Vector3(const Vector3& direction)> support, double bounding_radius) {
  Convex convex{std::move(support), bounding_radius};
  convex.validate();
  return convex;
}

PARTRACE_DECL void Convex::validate() const {
  if (!support) throw std::invalid_argument("Convex: support must be a callable, got an empty function");
  detail::require_positive(bounding_radius, "Convex", "bounding_radius");
  static constexpr std::string_view axis_name[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int k = 0; k < 6; ++k) {
    const Vector3 direction = (k % 2 == 0 ? 1.0 : -1.0) * Vector3::Unit(k / 2);
    const Vector3 point = support(direction);
    if (!point.allFinite() || point.norm() > bounding_radius * (1.0 + 1e-9)) {
      std::ostringstream message;
      message << "Convex: support(" << axis_name[k] << ") = (" << point.transpose() << ") is not finite or lies outside bounding_radius "
              << bounding_radius;
      throw std::invalid_argument(message.str());
    }
  }
}

PARTRACE_DECL void validate(const Shape& shape) {
  std::visit(
      [](const auto& s) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(s)>, HalfSpace>) s.validate();
      },
      shape);
}

PARTRACE_DECL std::string_view shape_name(const Shape& shape) {
  static constexpr std::string_view names[] = {"sphere", "box", "cylinder", "capsule", "half-space", "disk edge", "convex"};
  return names[shape.index()];
}

}  // namespace partrace::geometry

namespace partrace::geometry {
namespace detail {

PARTRACE_DECL Vector3 core_support(const Box& box, const Vector3& direction) {
  const Vector3& h = box.half_extents;
  return {direction.x() >= 0.0 ? h.x() : -h.x(), direction.y() >= 0.0 ? h.y() : -h.y(), direction.z() >= 0.0 ? h.z() : -h.z()};
}

PARTRACE_DECL Vector3 rim_support(double radius, double z, const Vector3& direction) {
  const double planar = std::sqrt(direction.x() * direction.x() + direction.y() * direction.y());  // directions are of order 1
  if (!(planar > 0.0)) return {0.0, 0.0, z};
  return {radius * direction.x() / planar, radius * direction.y() / planar, z};
}

}  // namespace detail
}  // namespace partrace::geometry

namespace partrace::geometry {

PARTRACE_DECL Vector3 support(const Shape& shape, const Vector3& direction_in_shape_frame) {
  return std::visit(
      [&](const auto& s) -> Vector3 {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, HalfSpace>) {
          throw std::invalid_argument("support: a half-space is unbounded and has no support point");
        } else {
          return detail::full_support(s, direction_in_shape_frame);
        }
      },
      shape);
}

}  // namespace partrace::geometry
