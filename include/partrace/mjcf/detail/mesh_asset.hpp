#pragma once
/// \file
/// An `asset/mesh` element read into a MeshDescription: the mesh file (OBJ or STL, found through
/// the compiler's meshdir) or inline vertex and face data, MuJoCo's orientation check on the
/// faces, the compiled mesh and its convex hull. Internal to the loader.

#include <partrace/geometry/convex_hull.hpp>
#include <partrace/mjcf/detail/attributes.hpp>
#include <partrace/mjcf/mesh_file.hpp>
#include <partrace/mjcf/mesh_properties.hpp>
#include <partrace/mjcf/model_description.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <utility>

namespace partrace::mjcf::detail {

/// What compiling a mesh needs from the rest of the model.
struct MeshAssetSettings {
  std::filesystem::path model_directory;  ///< folder of the main MJCF file
  std::string mesh_directory;             ///< the compiler's meshdir (or assetdir), relative to it unless absolute
  double density = 1000.0;                ///< kg/m^3, the geom density of the mesh's default class
  bool exact_inertia = false;             ///< the compiler's exactmeshinertia
};

/// The mesh whose element's attributes are `a` (read and finished here). Every problem, in the
/// element or in its file, is a LoadError at the element naming what is wrong.
inline MeshDescription read_mesh_asset(Attributes& a, const MeshAssetSettings& settings) {
    MeshDescription mesh;
    mesh.where = a.where();
    MeshTransform transform;
    transform.scale = a.vector3("scale", Vector3::Ones());
    transform.reference_position = a.vector3("refpos", Vector3::Zero());
    if (const auto q = a.numbers("refquat", 4, 4)) {
      transform.reference_quaternion = Eigen::Vector4d((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
      if (!(transform.reference_quaternion.norm() > 1e-14)) a.fail("refquat is zero");
    }
    const auto file = a.text("file");
    const auto vertex = a.numbers("vertex", 0, 100000000);
    const auto face = a.numbers("face", 0, 100000000);
    TriangleMesh triangles;
    bool check_orientation = true;  // MuJoCo checks OBJ files and inline faces, not STL files
    if (file) {
      if (vertex || face) a.fail("has both a file and vertex or face data");
      const std::filesystem::path given(*file);
      const std::filesystem::path directory(settings.mesh_directory);
      const std::filesystem::path path = given.is_absolute() ? given : directory.is_absolute() ? directory / given : settings.model_directory / directory / given;
      mesh.file = path.lexically_normal().string();
      std::string extension = path.extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (extension != ".obj" && extension != ".stl") a.fail("file '" + *file + "': partrace reads OBJ and STL meshes only");
      check_orientation = extension == ".obj";
      try {
        triangles = extension == ".obj" ? read_obj(mesh.file) : read_stl(mesh.file);
      } catch (const MeshFileError& error) {
        a.fail(error.what());
      }
      mesh.name = a.text("name").value_or(given.stem().string());
    } else {
      if (!vertex || !face) a.fail("needs a file, or vertex and face data (partrace needs the faces for the mass properties)");
      if (vertex->size() < 12 || vertex->size() % 3 != 0) a.fail("vertex must be at least 4 points of 3 numbers");
      if (face->size() % 3 != 0) a.fail("face must be triangles of 3 vertex indices");
      for (std::size_t i = 0; i < vertex->size(); i += 3) {
        triangles.vertices.push_back({static_cast<float>((*vertex)[i]), static_cast<float>((*vertex)[i + 1]), static_cast<float>((*vertex)[i + 2])});
      }
      for (std::size_t i = 0; i < face->size(); i += 3) {
        std::array<int, 3> corners{};
        for (int k = 0; k < 3; ++k) {
          const double index = (*face)[i + static_cast<std::size_t>(k)];
          if (index != std::floor(index) || index < 0 || index >= static_cast<double>(triangles.vertices.size())) {
            a.fail("face index " + std::to_string(index) + " is not a vertex index");
          }
          corners[k] = static_cast<int>(index);
        }
        triangles.faces.push_back(corners);
      }
      mesh.name = a.text("name").value_or("");
      if (mesh.name.empty()) a.fail("an inline mesh needs a name");
    }
    // MuJoCo refuses faces of inconsistent orientation: a directed edge used twice.
    std::set<std::pair<int, int>> edges;
    for (const std::array<int, 3>& corners : triangles.faces) {
      for (int k = 0; k < 3 && check_orientation; ++k) {
        if (!edges.insert({corners[k], corners[(k + 1) % 3]}).second) {
          a.fail("faces have inconsistent orientation (an edge is used twice in the same direction); recompute the normals");
        }
      }
    }
    a.finish({"contenttype", "smoothnormal", "normal", "texcoord"});
    try {
      auto properties = std::make_shared<const MeshProperties>(compile_mesh(std::move(triangles), transform, settings.density, settings.exact_inertia));
      mesh.hull = std::make_shared<const geometry::ConvexHull>(geometry::ConvexHull::of_points(properties->vertices));
      mesh.properties = std::move(properties);
    } catch (const std::invalid_argument& error) {
      a.fail(error.what());
    }
    return mesh;
}

}  // namespace partrace::mjcf::detail
