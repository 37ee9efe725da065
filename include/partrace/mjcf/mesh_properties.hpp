#pragma once
/// \file
/// A mesh asset compiled as MuJoCo 2.2.2's compiler compiles it (mjCMesh::Process): moved by
/// -refpos, turned by refquat's inverse and scaled; then its centroid and principal axes from the
/// triangles (each a pyramid to the centroid of the faces), the vertices re-expressed in that
/// frame, and the half sizes of the box with the same principal moments, from which MuJoCo takes a
/// mesh geom's volume and inertia. The arithmetic is MuJoCo's, single precision where MuJoCo keeps
/// single precision, so that masses, inertias and frames agree with MuJoCo's to rounding.

#include <partrace/mjcf/mesh_file.hpp>
#include <partrace/mjcf/principal_inertia.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::mjcf {

/// The `asset/mesh` attributes that change the geometry.
struct MeshTransform {
  Vector3 scale = Vector3::Ones();                  ///< per-axis scale
  Vector3 reference_position = Vector3::Zero();     ///< refpos (file units): subtracted first
  Eigen::Vector4d reference_quaternion{1.0, 0.0, 0.0, 0.0};  ///< refquat (w, x, y, z): its inverse turns the mesh
};

/// A mesh in its own frame: origin at the centroid, axes the principal axes (moments decreasing).
struct MeshProperties {
  std::vector<Vector3> vertices;          ///< vertex positions in the mesh frame (m), single-precision values
  std::vector<std::array<int, 3>> faces;  ///< triangles, counter-clockwise seen from outside
  Vector3 position = Vector3::Zero();     ///< the mesh frame's origin in the file's (scaled) frame (m)
  Quaternion orientation = Quaternion::Identity();  ///< the mesh frame's axes in the file's frame
  double volume = 0.0;                    ///< m^3, sum of the pyramids' absolute volumes (signed if exact)
  Vector3 inertia_box = Vector3::Zero();  ///< half sizes (m) of the box with the mesh's principal moments
  Vector3 half_extents = Vector3::Zero(); ///< largest |coordinate| of a vertex along each axis (m): MuJoCo's geom size
};

namespace detail {

struct FaceMeasure {
  double area = 0.0;
  Vector3 normal = Vector3::Zero();
  Vector3 centre = Vector3::Zero();
};

// MuJoCo's _areaNrmCen: the centre and edges in single precision, the normal and area in double.
inline FaceMeasure measure_face(const std::array<float, 3>& a, const std::array<float, 3>& b, const std::array<float, 3>& c) {
  FaceMeasure face;
  double edge_b[3], edge_c[3];
  for (int i = 0; i < 3; ++i) {
    face.centre(i) = static_cast<float>((a[i] + b[i] + c[i]) / 3.0f);
    edge_b[i] = static_cast<float>(b[i] - a[i]);
    edge_c[i] = static_cast<float>(c[i] - a[i]);
  }
  face.normal = {edge_b[1] * edge_c[2] - edge_b[2] * edge_c[1], edge_b[2] * edge_c[0] - edge_b[0] * edge_c[2],
                 edge_b[0] * edge_c[1] - edge_b[1] * edge_c[0]};
  const double length = std::sqrt(face.normal(0) * face.normal(0) + face.normal(1) * face.normal(1) + face.normal(2) * face.normal(2));
  if (length < 1e-15) return face;  // mjMINVAL: a degenerate face adds nothing
  face.normal /= length;
  face.area = length / 2;
  return face;
}

inline double dot3(const Vector3& a, const Vector3& b) { return a(0) * b(0) + a(1) * b(1) + a(2) * b(2); }

}  // namespace detail

/// Compiles `mesh` with `transform` as MuJoCo does, with `density` (kg/m^3, the mesh's default
/// geom density, which cancels from everything returned but rounding) and MuJoCo's compiler flag
/// `exact_inertia` (exactmeshinertia: signed pyramid volumes). Throws std::invalid_argument with
/// MuJoCo's reasons: surface area or volume too small, or principal moments that are not positive
/// or violate A + B >= C.
inline MeshProperties compile_mesh(TriangleMesh mesh, const MeshTransform& transform, double density, bool exact_inertia) {
  std::vector<std::array<float, 3>>& vertices = mesh.vertices;
  if (transform.scale.prod() < 0.0) {
    for (std::array<int, 3>& face : mesh.faces) std::swap(face[1], face[2]);  // a mirror turns the faces inside out
  }
  const Vector3& refpos = transform.reference_position;
  if (refpos(0) != 0.0 || refpos(1) != 0.0 || refpos(2) != 0.0) {
    const float shift[3] = {static_cast<float>(refpos(0)), static_cast<float>(refpos(1)), static_cast<float>(refpos(2))};
    for (std::array<float, 3>& v : vertices) {
      for (int k = 0; k < 3; ++k) v[k] -= shift[k];
    }
  }
  const Eigen::Vector4d& q = transform.reference_quaternion;
  if (q(0) != 1.0 || q(1) != 0.0 || q(2) != 0.0 || q(3) != 0.0) {
    const Eigen::Vector4d unit = q / q.norm();
    const Matrix3 rotation = Quaternion(unit(0), unit(1), unit(2), unit(3)).toRotationMatrix();
    for (std::array<float, 3>& v : vertices) {
      const Vector3 turned = rotation.transpose() * Vector3(v[0], v[1], v[2]);
      for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(turned(k));
    }
  }
  if (transform.scale != Vector3::Ones()) {
    for (std::array<float, 3>& v : vertices) {
      for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(v[k] * transform.scale(k));
    }
  }
  auto measure = [&](const std::array<int, 3>& face) { return detail::measure_face(vertices[face[0]], vertices[face[1]], vertices[face[2]]); };

  // Centroid of the faces (area-weighted), then the volume and centroid of the pyramids to it.
  Vector3 face_centroid = Vector3::Zero();
  double area = 0.0;
  for (const std::array<int, 3>& face : mesh.faces) {
    const detail::FaceMeasure m = measure(face);
    face_centroid += m.area * m.centre;
    area += m.area;
  }
  if (area < 1e-15) throw std::invalid_argument("mesh surface area is too small (" + std::to_string(area) + " m^2)");
  face_centroid /= area;
  double volume = 0.0;
  Vector3 centroid = Vector3::Zero();
  for (const std::array<int, 3>& face : mesh.faces) {
    const detail::FaceMeasure m = measure(face);
    const double signed_pyramid = detail::dot3(m.centre - face_centroid, m.normal) * m.area / 3;
    const double pyramid = exact_inertia ? signed_pyramid : std::abs(signed_pyramid);
    volume += pyramid;
    for (int j = 0; j < 3; ++j) centroid(j) += pyramid * (m.centre(j) * 3.0 / 4.0 + face_centroid(j) / 4.0);
  }
  if (volume < 1e-15) {
    throw std::invalid_argument("mesh volume is too small (" + std::to_string(volume) + " m^3); are its faces oriented outward?");
  }
  centroid /= volume;
  for (std::array<float, 3>& v : vertices) {
    for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(v[k] - centroid(k));
  }

  // Products of inertia of the pyramids to the centroid, in MuJoCo's order of operations.
  static constexpr int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  double products[6] = {0, 0, 0, 0, 0, 0};
  volume = 0.0;
  for (const std::array<int, 3>& face : mesh.faces) {
    const detail::FaceMeasure m = measure(face);
    double pyramid = detail::dot3(m.centre, m.normal) * m.area / 3;
    if (!exact_inertia) pyramid = std::abs(pyramid);
    volume += pyramid;
    const std::array<float, 3>& d = vertices[face[0]];
    const std::array<float, 3>& e = vertices[face[1]];
    const std::array<float, 3>& f = vertices[face[2]];
    for (int j = 0; j < 6; ++j) {
      const int r = pair[j][0], c = pair[j][1];
      const float corners = 2 * (d[r] * d[c] + e[r] * e[c] + f[r] * f[c]) + d[r] * e[c] + d[c] * e[r] + d[r] * f[c] + d[c] * f[r] +
                            e[r] * f[c] + e[c] * f[r];
      products[j] += density * pyramid / 20 * corners;
    }
  }
  Matrix3 inertia;
  inertia << products[1] + products[2], -products[3], -products[4], -products[3], products[0] + products[2], -products[5],
      -products[4], -products[5], products[0] + products[1];
  const PrincipalInertia principal = mujoco_sorted_principal_inertia(inertia);
  const Vector3& moments = principal.moments;
  if (!(moments(2) > 0.0)) throw std::invalid_argument("the mesh's principal moments of inertia must be positive");
  if (moments(0) + moments(1) < moments(2) || moments(0) + moments(2) < moments(1) || moments(1) + moments(2) < moments(0)) {
    throw std::invalid_argument("the mesh's principal moments of inertia violate A + B >= C");
  }
  MeshProperties result;
  const double mass = volume * density;
  result.inertia_box = {std::sqrt(6 * (moments(1) + moments(2) - moments(0)) / mass) / 2,
                        std::sqrt(6 * (moments(0) + moments(2) - moments(1)) / mass) / 2,
                        std::sqrt(6 * (moments(0) + moments(1) - moments(2)) / mass) / 2};
  result.volume = volume;
  result.position = centroid;
  result.orientation = principal.rotation;
  const Matrix3 to_mesh_frame = principal.rotation.toRotationMatrix().transpose();
  for (std::array<float, 3>& v : vertices) {
    const Vector3 turned = to_mesh_frame * Vector3(v[0], v[1], v[2]);
    for (int k = 0; k < 3; ++k) {
      v[k] = static_cast<float>(turned(k));
      result.half_extents(k) = std::max(result.half_extents(k), static_cast<double>(std::abs(v[k])));
    }
    result.vertices.emplace_back(v[0], v[1], v[2]);
  }
  result.faces = std::move(mesh.faces);
  return result;
}

}  // namespace partrace::mjcf
