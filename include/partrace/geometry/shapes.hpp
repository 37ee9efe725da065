#pragma once
/// \file
/// Collision shapes. Each shape lives in its own shape frame S (see math/frames.hpp); a geom
/// places it with a pose. Lengths are in metres.
///
/// Every shape except the half-space is convex and bounded and is described to the general
/// algorithms (GJK, MPR) by a support function: the point of the shape farthest along a
/// direction. Spheres and capsules are handled as a *core* (a point, a segment) swept by a
/// sphere, which keeps GJK exact on them; `detail::core_support` and `detail::sweep_radius`
/// give that split.

#include <partrace/math/frames.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace partrace::geometry {

namespace detail {

/// Throws std::invalid_argument "`shape`: `field` must be positive and finite, got `value`".
inline void require_positive(double value, std::string_view shape, std::string_view field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream message;
    message << shape << ": " << field << " must be positive and finite, got " << value;
    throw std::invalid_argument(message.str());
  }
}

/// Throws std::invalid_argument unless each component of `vector` is positive and finite,
/// naming the component ("Box: size.y must be ...").
inline void require_positive(const Vector3& vector, std::string_view shape, std::string_view field) {
  static constexpr std::string_view component[] = {".x", ".y", ".z"};
  for (int i = 0; i < 3; ++i) require_positive(vector(i), shape, std::string(field) + std::string(component[i]));
}

}  // namespace detail

/// A ball of `radius` (m) centred at the shape-frame origin.
struct Sphere {
  double radius = 0.0;  ///< m, > 0

  /// A validated sphere; throws std::invalid_argument naming the radius if it is not positive.
  static Sphere make(double radius) {
    const Sphere sphere{radius};
    sphere.validate();
    return sphere;
  }
  /// Throws std::invalid_argument unless the fields describe a real sphere.
  void validate() const { detail::require_positive(radius, "Sphere", "radius"); }
};

/// A box centred at the origin with edges along the shape-frame axes.
struct Box {
  Vector3 half_extents = Vector3::Zero();  ///< half edge lengths along x, y, z (m), each > 0

  /// A validated box from its half edge lengths (m).
  static Box make(const Vector3& half_extents) {
    const Box box{half_extents};
    box.validate();
    return box;
  }
  /// A validated box from its full edge lengths (m); errors name `size`.
  static Box from_size(const Vector3& size) {
    detail::require_positive(size, "Box", "size");
    return Box{0.5 * size};
  }
  /// Throws std::invalid_argument unless every half extent is positive and finite.
  void validate() const { detail::require_positive(half_extents, "Box", "half_extents"); }
};

/// A solid cylinder centred at the origin with its axis along z: |z| <= half_length, x^2 + y^2 <= radius^2.
struct Cylinder {
  double radius = 0.0;       ///< m, > 0
  double half_length = 0.0;  ///< half the length along z (m), > 0

  /// A validated cylinder of `radius` and `half_length` (m).
  static Cylinder make(double radius, double half_length) {
    const Cylinder cylinder{radius, half_length};
    cylinder.validate();
    return cylinder;
  }
  /// Throws std::invalid_argument unless radius and half length are positive and finite.
  void validate() const {
    detail::require_positive(radius, "Cylinder", "radius");
    detail::require_positive(half_length, "Cylinder", "half_length");
  }
};

/// The points within `radius` of the segment from (0, 0, -half_length) to (0, 0, +half_length).
struct Capsule {
  double radius = 0.0;       ///< m, > 0
  double half_length = 0.0;  ///< half the segment length along z (m), >= 0 (0 is a sphere)

  /// A validated capsule of `radius` and `half_length` (m).
  static Capsule make(double radius, double half_length) {
    const Capsule capsule{radius, half_length};
    capsule.validate();
    return capsule;
  }
  /// Throws std::invalid_argument unless the radius is positive and the half length non-negative.
  void validate() const {
    detail::require_positive(radius, "Capsule", "radius");
    if (!(std::isfinite(half_length) && half_length >= 0.0)) {
      std::ostringstream message;
      message << "Capsule: half_length must be non-negative and finite, got " << half_length;
      throw std::invalid_argument(message.str());
    }
  }
};

/// The solid z <= 0 of its frame; its boundary is the plane z = 0 and its outward normal +z.
/// Used for the ground and for ramps (the pose tilts and lifts it). Unbounded, so it has no
/// support function; every pair with a half-space has a closed-form test.
struct HalfSpace {};

/// A thin disk of `radius` (m) in the shape-frame x-y plane, centred at the origin, axis z: the
/// flat disk bounded by the circle (a torus of zero tube radius, filled). Contacts with a
/// half-space touch its rim; the passive walker's feet are disk edges.
struct DiskEdge {
  double radius = 0.0;  ///< m, > 0

  /// A validated disk edge of `radius` (m).
  static DiskEdge make(double radius) {
    const DiskEdge disk{radius};
    disk.validate();
    return disk;
  }
  /// Throws std::invalid_argument unless the radius is positive and finite.
  void validate() const { detail::require_positive(radius, "DiskEdge", "radius"); }
};

/// Any bounded convex shape given by its support function.
struct Convex {
  /// Support function in the shape frame: the point of the shape farthest along `direction`
  /// (m; `direction` need not be unit length, and is never zero when called by partrace).
  std::function<Vector3(const Vector3& direction)> support;
  /// Radius (m) of a sphere about the shape-frame origin that contains the shape.
  double bounding_radius = 0.0;

  /// A validated convex shape; see `validate`.
  static Convex make(std::function<Vector3(const Vector3& direction)> support, double bounding_radius) {
    Convex convex{std::move(support), bounding_radius};
    convex.validate();
    return convex;
  }
  /// Throws std::invalid_argument if the support function is empty, the bounding radius is not
  /// positive, or a support point along one of the six axis directions is not finite or lies
  /// outside the bounding sphere.
  void validate() const {
    if (!support) throw std::invalid_argument("Convex: support must be a callable, got an empty function");
    detail::require_positive(bounding_radius, "Convex", "bounding_radius");
    static constexpr std::string_view axis_name[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    for (int k = 0; k < 6; ++k) {
      const Vector3 direction = (k % 2 == 0 ? 1.0 : -1.0) * Vector3::Unit(k / 2);
      const Vector3 point = support(direction);
      if (!point.allFinite() || point.norm() > bounding_radius * (1.0 + 1e-9)) {
        std::ostringstream message;
        message << "Convex: support(" << axis_name[k] << ") = (" << point.transpose()
                << ") is not finite or lies outside bounding_radius " << bounding_radius;
        throw std::invalid_argument(message.str());
      }
    }
  }
};

/// Any collision shape.
using Shape = std::variant<Sphere, Box, Cylinder, Capsule, HalfSpace, DiskEdge, Convex>;

/// Throws std::invalid_argument (naming the shape and field) unless `shape` is valid.
inline void validate(const Shape& shape) {
  std::visit(
      [](const auto& s) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(s)>, HalfSpace>) s.validate();
      },
      shape);
}

/// Lower-case name of the kind of `shape`, e.g. "half-space", for messages.
inline std::string_view shape_name(const Shape& shape) {
  static constexpr std::string_view names[] = {"sphere", "box", "cylinder", "capsule", "half-space", "disk edge", "convex"};
  return names[shape.index()];
}

namespace detail {

// Core support points (shape frame). For a zero direction any point of the core is returned.

inline Vector3 core_support(const Sphere&, const Vector3&) { return Vector3::Zero(); }

inline Vector3 core_support(const Capsule& capsule, const Vector3& direction) {
  return {0.0, 0.0, direction.z() >= 0.0 ? capsule.half_length : -capsule.half_length};
}

inline Vector3 core_support(const Box& box, const Vector3& direction) {
  const Vector3& h = box.half_extents;
  return {direction.x() >= 0.0 ? h.x() : -h.x(), direction.y() >= 0.0 ? h.y() : -h.y(),
          direction.z() >= 0.0 ? h.z() : -h.z()};
}

/// The point of a circle of `radius` in the plane at height `z` (axis z) farthest along
/// `direction`; along the axis every point of the face supports, and the centre is returned.
inline Vector3 rim_support(double radius, double z, const Vector3& direction) {
  const double planar = std::hypot(direction.x(), direction.y());
  if (!(planar > 0.0)) return {0.0, 0.0, z};
  return {radius * direction.x() / planar, radius * direction.y() / planar, z};
}

inline Vector3 core_support(const Cylinder& cylinder, const Vector3& direction) {
  return rim_support(cylinder.radius, direction.z() >= 0.0 ? cylinder.half_length : -cylinder.half_length, direction);
}

inline Vector3 core_support(const DiskEdge& disk, const Vector3& direction) { return rim_support(disk.radius, 0.0, direction); }

inline Vector3 core_support(const Convex& convex, const Vector3& direction) { return convex.support(direction); }

/// Radius (m) of the sphere swept over the core: the shape's radius for spheres and capsules, 0 otherwise.
template <typename S>
double sweep_radius(const S& shape) {
  if constexpr (std::is_same_v<S, Sphere> || std::is_same_v<S, Capsule>) {
    return shape.radius;
  } else {
    return 0.0;
  }
}

/// Full support point (shape frame, m): the core's support point pushed out by the sweep radius.
template <typename S>
Vector3 full_support(const S& shape, const Vector3& direction) {
  const Vector3 core = core_support(shape, direction);
  const double radius = sweep_radius(shape);
  if (radius == 0.0) return core;
  const double length = direction.norm();
  return length > 0.0 ? Vector3(core + (radius / length) * direction) : core;
}

// Radius (m) of a sphere about the shape-frame origin that contains the shape.
inline double bounding_radius_of(const Sphere& s) { return s.radius; }
inline double bounding_radius_of(const Box& b) { return b.half_extents.norm(); }
inline double bounding_radius_of(const Cylinder& c) { return std::hypot(c.radius, c.half_length); }
inline double bounding_radius_of(const Capsule& c) { return c.radius + c.half_length; }
inline double bounding_radius_of(const HalfSpace&) { return std::numeric_limits<double>::infinity(); }
inline double bounding_radius_of(const DiskEdge& d) { return d.radius; }
inline double bounding_radius_of(const Convex& c) { return c.bounding_radius; }

}  // namespace detail

/// The point (shape frame, m) of `shape` farthest along `direction_in_shape_frame`. Throws
/// std::invalid_argument for a half-space, which is unbounded.
inline Vector3 support(const Shape& shape, const Vector3& direction_in_shape_frame) {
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

/// Radius (m) of a sphere about the shape-frame origin containing the shape; infinity for a half-space.
inline double bounding_radius(const Shape& shape) {
  return std::visit([](const auto& s) { return detail::bounding_radius_of(s); }, shape);
}

}  // namespace partrace::geometry
