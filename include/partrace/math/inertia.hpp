#pragma once
/// \file
/// Spatial inertia of a rigid body, and the inertias of solids made from size and density.

#include <partrace/math/transform.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace {

/// Throws std::invalid_argument unless `inertia` (kg m^2, about the centre of mass) is a physical
/// rotational inertia: finite, symmetric, positive definite and obeying the triangle inequality of
/// its principal moments. `what` names the owner in the message (e.g. "body 'thigh'").
inline void validate_rotational_inertia(const Matrix3& inertia, std::string_view what) {
  auto fail = [&](std::string_view problem) {
    std::ostringstream message;
    message << what << ": rotational inertia " << problem << " (rows: " << inertia.row(0) << " | "
            << inertia.row(1) << " | " << inertia.row(2) << ")";
    throw std::invalid_argument(message.str());
  };
  if (!inertia.allFinite()) fail("is not finite");
  const double scale = inertia.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) fail("is zero");
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) fail("is not symmetric");
  const Eigen::SelfAdjointEigenSolver<Matrix3> eigen(inertia, Eigen::EigenvaluesOnly);
  const Vector3 moments = eigen.eigenvalues();
  if (!(moments.minCoeff() > 0.0)) fail("is not positive definite");
  const double slack = 1e-12 * moments.sum();
  for (int i = 0; i < 3; ++i) {
    if (moments((i + 1) % 3) + moments((i + 2) % 3) + slack < moments(i)) {
      std::ostringstream problem;
      problem << "breaks the triangle inequality: principal moments " << moments.transpose();
      fail(problem.str());
    }
  }
}

/// The spatial inertia of a rigid body about the origin of the frame it is expressed in.
///
/// Stored as mass m (kg), first moment h = m c (kg m, c the centre of mass) and the rotational
/// inertia about the frame origin (kg m^2); these make sums and frame changes cheap. Composite
/// (summed) inertias are spatial inertias too.
class SpatialInertia {
 public:
  /// The zero inertia (no mass); the neutral element of `+`.
  SpatialInertia() = default;

  /// A body of `mass` (kg) with centre of mass `com` (m) and rotational inertia `inertia_about_com`
  /// (kg m^2) about it. Not validated: use `validated` for user input.
  SpatialInertia(double mass, const Vector3& com, const Matrix3& inertia_about_com)
      : mass_(mass), first_moment_(mass * com),
        inertia_about_origin_(inertia_about_com + mass * (com.squaredNorm() * Matrix3::Identity() - com * com.transpose())) {}

  /// As the constructor, after checking that mass, centre of mass and inertia are physical; the
  /// message of the std::invalid_argument names `what`.
  static SpatialInertia validated(double mass, const Vector3& com, const Matrix3& inertia_about_com,
                                  std::string_view what) {
    if (!(std::isfinite(mass) && mass > 0.0)) {
      std::ostringstream message;
      message << what << ": mass must be positive and finite, got " << mass;
      throw std::invalid_argument(message.str());
    }
    if (!com.allFinite()) {
      std::ostringstream message;
      message << what << ": centre of mass is not finite (" << com.transpose() << ")";
      throw std::invalid_argument(message.str());
    }
    validate_rotational_inertia(inertia_about_com, what);
    return {mass, com, inertia_about_com};
  }

  /// Mass in kg.
  double mass() const { return mass_; }
  /// First moment m c in kg m.
  const Vector3& first_moment() const { return first_moment_; }
  /// Centre of mass in metres (undefined for zero mass).
  Vector3 com() const { return first_moment_ / mass_; }
  /// Rotational inertia about the frame origin, kg m^2.
  const Matrix3& inertia_about_origin() const { return inertia_about_origin_; }
  /// Rotational inertia about the centre of mass, kg m^2.
  Matrix3 inertia_about_com() const {
    const Vector3 c = com();
    return inertia_about_origin_ - mass_ * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  }

  /// Momentum `I v` of the body moving with twist `v` (both about this frame's origin).
  Vector6 operator*(const Vector6& v) const {
    const auto w = v.head<3>();
    const auto linear_velocity = v.tail<3>();
    Vector6 h;
    h.tail<3>() = mass_ * linear_velocity + w.cross(first_moment_);
    h.head<3>() = inertia_about_origin_ * w + first_moment_.cross(linear_velocity);
    return h;
  }

  /// Sum of two inertias expressed in the same frame.
  SpatialInertia operator+(const SpatialInertia& other) const {
    SpatialInertia sum = *this;
    sum += other;
    return sum;
  }
  /// Adds an inertia expressed in the same frame.
  SpatialInertia& operator+=(const SpatialInertia& other) {
    mass_ += other.mass_;
    first_moment_ += other.first_moment_;
    inertia_about_origin_ += other.inertia_about_origin_;
    return *this;
  }

  /// This inertia, given in frame B, expressed in frame A, where `X_AB` is B's pose in A.
  SpatialInertia expressed_in(const Transform& X_AB) const {
    const Matrix3& r = X_AB.rotation;
    const Vector3& t = X_AB.translation;
    const Vector3 rotated_moment = r * first_moment_;
    SpatialInertia out;
    out.mass_ = mass_;
    out.first_moment_ = rotated_moment + mass_ * t;
    // Parallel-axis shift written without dividing by the mass.
    out.inertia_about_origin_.noalias() = r * inertia_about_origin_ * r.transpose();
    out.inertia_about_origin_ += (2.0 * t.dot(rotated_moment) + mass_ * t.squaredNorm()) * Matrix3::Identity();
    out.inertia_about_origin_.noalias() -= t * rotated_moment.transpose() + rotated_moment * t.transpose();
    out.inertia_about_origin_.noalias() -= (mass_ * t) * t.transpose();
    return out;
  }

  /// The 6 x 6 matrix of this inertia, for tests and dense work.
  Matrix6 matrix() const {
    Matrix6 m;
    m.topLeftCorner<3, 3>() = inertia_about_origin_;
    m.topRightCorner<3, 3>() = skew(first_moment_);
    m.bottomLeftCorner<3, 3>() = -skew(first_moment_);
    m.bottomRightCorner<3, 3>() = mass_ * Matrix3::Identity();
    return m;
  }

 private:
  double mass_ = 0.0;
  Vector3 first_moment_ = Vector3::Zero();
  Matrix3 inertia_about_origin_ = Matrix3::Zero();
};

namespace detail {
inline void require_positive(double value, std::string_view name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream message;
    message << name << " must be positive and finite, got " << value;
    throw std::invalid_argument(message.str());
  }
}
}  // namespace detail

/// A solid box of `density` (kg/m^3) with full edge lengths `size` (m), centred at the origin,
/// edges along the frame axes.
inline SpatialInertia solid_box(double density, const Vector3& size) {
  detail::require_positive(density, "solid_box: density");
  for (int i = 0; i < 3; ++i) detail::require_positive(size(i), "solid_box: size");
  const double mass = density * size.prod();
  const Vector3 sq = size.cwiseAbs2();
  const Vector3 moments = mass / 12.0 * Vector3(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y());
  return {mass, Vector3::Zero(), moments.asDiagonal()};
}

/// A solid cylinder of `density` (kg/m^3), `radius` and `length` (m), centred at the origin with
/// its axis along z.
inline SpatialInertia solid_cylinder(double density, double radius, double length) {
  detail::require_positive(density, "solid_cylinder: density");
  detail::require_positive(radius, "solid_cylinder: radius");
  detail::require_positive(length, "solid_cylinder: length");
  const double mass = density * M_PI * radius * radius * length;
  const double transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
  return {mass, Vector3::Zero(), Vector3(transverse, transverse, 0.5 * mass * radius * radius).asDiagonal()};
}

/// A solid sphere of `density` (kg/m^3) and `radius` (m) centred at the origin.
inline SpatialInertia solid_sphere(double density, double radius) {
  detail::require_positive(density, "solid_sphere: density");
  detail::require_positive(radius, "solid_sphere: radius");
  const double mass = density * 4.0 / 3.0 * M_PI * radius * radius * radius;
  return {mass, Vector3::Zero(), Matrix3::Identity() * (0.4 * mass * radius * radius)};
}

/// A point mass (kg) at `position` (m), with a tiny isotropic inertia so that it is a valid body.
inline SpatialInertia point_mass(double mass, const Vector3& position, double gyration_radius = 1e-3) {
  detail::require_positive(mass, "point_mass: mass");
  return {mass, position, Matrix3::Identity() * (mass * gyration_radius * gyration_radius)};
}

}  // namespace partrace
