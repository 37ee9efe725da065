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

#include <partrace/compilation.hpp>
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
PARTRACE_DECL void require_positive(double value, std::string_view shape, std::string_view field);

/// Throws std::invalid_argument unless each component of `vector` is positive and finite,
/// naming the component ("Box: size.y must be ...").
PARTRACE_DECL void require_positive(const Vector3& vector, std::string_view shape, std::string_view field);

}  // namespace detail

/// A ball of `radius` (m) centred at the shape-frame origin.
struct Sphere {
  double radius = 0.0;  ///< m, > 0

  /// A validated sphere; throws std::invalid_argument naming the radius if it is not positive.
  static Sphere make(double radius);
  /// Throws std::invalid_argument unless the fields describe a real sphere.
  void validate() const { detail::require_positive(radius, "Sphere", "radius"); }
};

/// A box centred at the origin with edges along the shape-frame axes.
struct Box {
  Vector3 half_extents = Vector3::Zero();  ///< half edge lengths along x, y, z (m), each > 0

  /// A validated box from its half edge lengths (m).
  static Box make(const Vector3& half_extents);
  /// A validated box from its full edge lengths (m); errors name `size`.
  static Box from_size(const Vector3& size);
  /// Throws std::invalid_argument unless every half extent is positive and finite.
  void validate() const { detail::require_positive(half_extents, "Box", "half_extents"); }
};

/// A solid cylinder centred at the origin with its axis along z: |z| <= half_length, x^2 + y^2 <= radius^2.
struct Cylinder {
  double radius = 0.0;       ///< m, > 0
  double half_length = 0.0;  ///< half the length along z (m), > 0

  /// A validated cylinder of `radius` and `half_length` (m).
  static Cylinder make(double radius, double half_length);
  /// Throws std::invalid_argument unless radius and half length are positive and finite.
  void validate() const;
};

/// The points within `radius` of the segment from (0, 0, -half_length) to (0, 0, +half_length).
struct Capsule {
  double radius = 0.0;       ///< m, > 0
  double half_length = 0.0;  ///< half the segment length along z (m), >= 0 (0 is a sphere)

  /// A validated capsule of `radius` and `half_length` (m).
  static Capsule make(double radius, double half_length);
  /// Throws std::invalid_argument unless the radius is positive and the half length non-negative.
  void validate() const;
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
  static DiskEdge make(double radius);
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
  static Convex make(std::function<Vector3(const Vector3& direction)> support, double bounding_radius);
  /// Throws std::invalid_argument if the support function is empty, the bounding radius is not
  /// positive, or a support point along one of the six axis directions is not finite or lies
  /// outside the bounding sphere.
  void validate() const;
};

/// Any collision shape.
using Shape = std::variant<Sphere, Box, Cylinder, Capsule, HalfSpace, DiskEdge, Convex>;

/// Throws std::invalid_argument (naming the shape and field) unless `shape` is valid.
PARTRACE_DECL void validate(const Shape& shape);

/// Lower-case name of the kind of `shape`, e.g. "half-space", for messages.
PARTRACE_DECL std::string_view shape_name(const Shape& shape);

namespace detail {

// Core support points (shape frame). For a zero direction any point of the core is returned.

inline Vector3 core_support(const Sphere&, const Vector3&) { return Vector3::Zero(); }

inline Vector3 core_support(const Capsule& capsule, const Vector3& direction) {
  return {0.0, 0.0, direction.z() >= 0.0 ? capsule.half_length : -capsule.half_length};
}

PARTRACE_DECL Vector3 core_support(const Box& box, const Vector3& direction);

/// The point of a circle of `radius` in the plane at height `z` (axis z) farthest along
/// `direction`; along the axis every point of the face supports, and the centre is returned.
PARTRACE_DECL Vector3 rim_support(double radius, double z, const Vector3& direction);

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
PARTRACE_DECL Vector3 support(const Shape& shape, const Vector3& direction_in_shape_frame);

/// Radius (m) of a sphere about the shape-frame origin containing the shape; infinity for a half-space.
inline double bounding_radius(const Shape& shape) {
  return std::visit([](const auto& s) { return detail::bounding_radius_of(s); }, shape);
}

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/shapes.ipp>
#endif
