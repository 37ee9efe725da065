#pragma once
/// \file
/// Volume and inertia of MJCF geoms as MuJoCo's compiler computes them (mjCGeom::GetVolume,
/// SetInertia): a capsule is a cylinder with two hemispheres whose inertia MuJoCo shifts by its own
/// formula, which this reproduces so that body inertias agree with MuJoCo's to rounding.

#include <partrace/mjcf/model_description.hpp>

#include <cmath>

namespace partrace::mjcf {

/// Volume (m^3) of a geom of `kind` with MuJoCo's `size`; 0 for a plane.
inline double geom_volume(GeomKind kind, const Vector3& size) {
  switch (kind) {
    case GeomKind::sphere: return 4.0 * M_PI * size(0) * size(0) * size(0) / 3.0;
    case GeomKind::capsule: return M_PI * (size(0) * size(0) * 2.0 * size(1) + 4.0 * size(0) * size(0) * size(0) / 3.0);
    case GeomKind::cylinder: return M_PI * size(0) * size(0) * 2.0 * size(1);
    case GeomKind::ellipsoid: return 4.0 * M_PI * size(0) * size(1) * size(2) / 3.0;
    case GeomKind::box: return 8.0 * size(0) * size(1) * size(2);
    case GeomKind::plane: return 0.0;
  }
  return 0.0;
}

/// Principal moments (kg m^2, about the geom frame axes at its origin) of a geom of `mass` (kg).
inline Vector3 geom_principal_inertia(GeomKind kind, const Vector3& size, double mass) {
  switch (kind) {
    case GeomKind::sphere: return Vector3::Constant(2.0 * mass * size(0) * size(0) / 5.0);
    case GeomKind::capsule: {
      const double height = 2.0 * size(1);
      const double radius = size(0);
      const double sphere_mass = mass * 4.0 * radius / (4.0 * radius + 3.0 * height);
      const double cylinder_mass = mass - sphere_mass;
      const double sphere_inertia = 2.0 * sphere_mass * radius * radius / 5.0;
      const double transverse = cylinder_mass * (3.0 * radius * radius + height * height) / 12.0 + sphere_inertia +
                                sphere_mass * height * (3.0 * radius + 2.0 * height) / 8.0;
      return {transverse, transverse, cylinder_mass * radius * radius / 2.0 + sphere_inertia};
    }
    case GeomKind::cylinder: {
      const double height = 2.0 * size(1);
      const double transverse = mass * (3.0 * size(0) * size(0) + height * height) / 12.0;
      return {transverse, transverse, mass * size(0) * size(0) / 2.0};
    }
    case GeomKind::ellipsoid: {
      const Vector3 s = size.cwiseAbs2();
      return mass / 5.0 * Vector3(s(1) + s(2), s(0) + s(2), s(0) + s(1));
    }
    case GeomKind::box: {
      const Vector3 s = size.cwiseAbs2();
      return mass / 3.0 * Vector3(s(1) + s(2), s(0) + s(2), s(0) + s(1));
    }
    case GeomKind::plane: return Vector3::Zero();
  }
  return Vector3::Zero();
}

/// Principal axes (columns) and moments (kg m^2) of a rotational inertia.
struct PrincipalInertia {
  Matrix3 axes = Matrix3::Identity();   ///< rotation whose columns are the principal axes
  Vector3 moments = Vector3::Zero();    ///< moments about those axes

  /// The inertia these axes and moments describe: axes diag(moments) axes^T.
  Matrix3 matrix() const { return axes * moments.asDiagonal() * axes.transpose(); }
};

/// The principal axes of `inertia` as MuJoCo's compiler finds them (mju_eig3: Jacobi rotations
/// accumulated in a quaternion, stopping when the largest off-diagonal term is below 1e-12 or the
/// next rotation's cosine is within 1e-12 of 1). MuJoCo stores a body's inertia this way whenever
/// it diagonalizes one (fullinertia, or several geoms), and its early stop leaves differences up
/// to about 1e-8 relative from the exact decomposition; reproducing it keeps partrace's bodies
/// those of MuJoCo's compiled model.
inline PrincipalInertia mujoco_principal_inertia(const Matrix3& inertia) {
  constexpr double tolerance = 1e-12;
  Quaternion rotation = Quaternion::Identity();
  PrincipalInertia result;
  for (int iteration = 0; iteration < 500; ++iteration) {
    result.axes = rotation.toRotationMatrix();
    const Matrix3 rotated = result.axes.transpose() * inertia * result.axes;
    result.moments = rotated.diagonal();
    // The largest off-diagonal term (row, column) and the axis the rotation that removes it turns about.
    int row = 1, column = 2, axis = 0;
    if (std::abs(rotated(0, 1)) > std::abs(rotated(0, 2)) && std::abs(rotated(0, 1)) > std::abs(rotated(1, 2))) {
      row = 0, column = 1, axis = 2;
    } else if (std::abs(rotated(0, 2)) > std::abs(rotated(1, 2))) {
      row = 0, column = 2, axis = 1;
    }
    const double off_diagonal = rotated(row, column);
    if (std::abs(off_diagonal) < tolerance) break;
    const double tau = (rotated(column, column) - rotated(row, row)) / (2.0 * off_diagonal);
    const double t = tau >= 0.0 ? 1.0 / (tau + std::sqrt(1.0 + tau * tau)) : -1.0 / (-tau + std::sqrt(1.0 + tau * tau));
    const double cosine = 1.0 / std::sqrt(1.0 + t * t);
    if (cosine > 1.0 - tolerance) break;
    double half_sine = std::sqrt(0.5 - 0.5 * cosine);
    if (tau >= 0.0) half_sine = -half_sine;
    if (axis == 1) half_sine = -half_sine;
    Eigen::Vector4d step(std::sqrt(1.0 - half_sine * half_sine), 0.0, 0.0, 0.0);
    step(axis + 1) = half_sine;
    step.normalize();
    rotation = (rotation * Quaternion(step(0), step(1), step(2), step(3))).normalized();
  }
  return result;
}

/// The geom's spatial inertia in its body frame (zero for a massless geom).
inline SpatialInertia geom_inertia_in_body(const GeomDescription& geom) {
  if (geom.mass == 0.0) return {};
  const Matrix3 about_com = geom.pose.rotation * geom_principal_inertia(geom.kind, geom.size, geom.mass).asDiagonal() *
                            geom.pose.rotation.transpose();
  return {geom.mass, geom.pose.translation, about_com};
}

}  // namespace partrace::mjcf
