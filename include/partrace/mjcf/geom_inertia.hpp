#pragma once
/// \file
/// Volume and inertia of MJCF geoms as MuJoCo's compiler computes them (mjCGeom::GetVolume,
/// SetInertia): a capsule is a cylinder with two hemispheres whose inertia MuJoCo shifts by its own
/// formula, which this reproduces so that body inertias agree with MuJoCo's to rounding.

#include <partrace/mjcf/model_description.hpp>
#include <partrace/mjcf/principal_inertia.hpp>

#include <cmath>
#include <stdexcept>

namespace partrace::mjcf {

/// Volume (m^3) of a geom of `kind` with MuJoCo's `size`; 0 for a plane. Throws
/// std::invalid_argument for a mesh, whose volume comes from its MeshProperties.
inline double geom_volume(GeomKind kind, const Vector3& size) {
  switch (kind) {
    case GeomKind::mesh: throw std::invalid_argument("geom_volume: a mesh's volume comes from its MeshProperties, not its size");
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
/// Throws std::invalid_argument for a mesh, whose moments are those of its inertia box.
inline Vector3 geom_principal_inertia(GeomKind kind, const Vector3& size, double mass) {
  switch (kind) {
    case GeomKind::mesh: throw std::invalid_argument("geom_principal_inertia: a mesh's moments are those of its inertia box");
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

/// The geom's spatial inertia in its body frame (zero for a massless geom).
inline SpatialInertia geom_inertia_in_body(const GeomDescription& geom) {
  if (geom.mass == 0.0) return {};
  const Vector3 moments = geom.kind == GeomKind::mesh ? geom_principal_inertia(GeomKind::box, geom.inertia_box, geom.mass)
                                                      : geom_principal_inertia(geom.kind, geom.size, geom.mass);
  const Matrix3 about_com = geom.pose.rotation * moments.asDiagonal() * geom.pose.rotation.transpose();
  return {geom.mass, geom.pose.translation, about_com};
}

}  // namespace partrace::mjcf
