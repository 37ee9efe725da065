#pragma once
/// \file
/// Mesh files as MuJoCo 2.2.2 reads them for `asset/mesh`: Wavefront OBJ (the first group's
/// triangles and quads) and STL, binary and ASCII. Coordinates stay single precision, as MuJoCo
/// stores them, so that what is computed from them agrees with MuJoCo's compiled model. A
/// malformed file throws `MeshFileError` naming the file and the line (text) or byte offset (binary).

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::mjcf {

/// A triangle mesh as read from a file: vertices referenced by faces, in first-use order.
struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices;  ///< positions (file units)
  std::vector<std::array<int, 3>> faces;       ///< vertex indices, counter-clockwise seen from outside
};

/// A mesh file that cannot be read; the message starts with "file:line:" or "file at byte N:".
class MeshFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::string read_whole_file(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw MeshFileError(path + ": cannot be read");
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

/// Appends `corner` (an index into `positions`) to `mesh`'s vertices on first use; returns its index there.
inline int use_vertex(const std::vector<std::array<float, 3>>& positions, int corner, std::vector<int>& vertex_of_position,
                      TriangleMesh& mesh) {
  int& vertex = vertex_of_position[corner];
  if (vertex < 0) {
    vertex = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(positions[corner]);
  }
  return vertex;
}

inline bool parse_float(const std::string& token, float& value) {
  if (token.empty()) return false;
  char* end = nullptr;
  value = std::strtof(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(value);
}

}  // namespace detail

/// Reads an OBJ file: `v` positions and `f` faces (`i`, `i/t`, `i//n`, `i/t/n`, negative indices
/// counting back), everything else ignored. As MuJoCo (through tinyobjloader) does, only the first
/// group's faces are read, and a quad (0 1 2 3) is split into (0 1 2) and (0 2 3). Faces with more than
/// four corners are refused, as MuJoCo refuses them.
inline TriangleMesh read_obj(const std::string& path) {
  const std::string text = detail::read_whole_file(path);
  std::istringstream lines(text);
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<int, 4>> polygons;  // position indices; [3] = -1 for a triangle
  std::string line;
  int line_number = 0;
  bool faces_done = false;
  auto fail = [&](const std::string& problem) -> MeshFileError { return MeshFileError(path + ":" + std::to_string(line_number) + ": " + problem); };
  while (std::getline(lines, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword)) continue;
    if (keyword == "v") {
      std::array<float, 3> position{};
      std::string token;
      for (float& coordinate : position) {
        if (!(words >> token) || !detail::parse_float(token, coordinate)) throw fail("a vertex needs three finite numbers, got '" + line + "'");
      }
      positions.push_back(position);
    } else if ((keyword == "o" || keyword == "g") && !polygons.empty()) {
      faces_done = true;  // tinyobjloader starts a new shape; MuJoCo reads the first one only
    } else if (keyword == "f" && !faces_done) {
      std::array<int, 4> corners{-1, -1, -1, -1};
      int count = 0;
      std::string token;
      while (words >> token) {
        if (count == 4) throw fail("a face has more than four corners; MuJoCo reads triangles and quads only");
        const std::string index_text = token.substr(0, token.find('/'));
        char* end = nullptr;
        const long index = std::strtol(index_text.c_str(), &end, 10);
        if (index_text.empty() || end != index_text.c_str() + index_text.size() || index == 0) throw fail("bad vertex index '" + token + "'");
        const long resolved = index > 0 ? index - 1 : static_cast<long>(positions.size()) + index;
        if (resolved < 0 || resolved >= static_cast<long>(positions.size())) {
          throw fail("vertex index " + std::to_string(index) + " is out of range (" + std::to_string(positions.size()) + " vertices so far)");
        }
        corners[count++] = static_cast<int>(resolved);
      }
      if (count < 3) throw fail("a face needs at least three corners, got " + std::to_string(count));
      polygons.push_back(corners);
    }
  }
  if (polygons.empty()) throw MeshFileError(path + ": has no faces; partrace needs a mesh's triangles to compute its mass properties");
  TriangleMesh mesh;
  std::vector<int> vertex_of_position(positions.size(), -1);
  auto add = [&](int a, int b, int c) {
    mesh.faces.push_back({detail::use_vertex(positions, a, vertex_of_position, mesh), detail::use_vertex(positions, b, vertex_of_position, mesh),
                          detail::use_vertex(positions, c, vertex_of_position, mesh)});
  };
  for (const std::array<int, 4>& corners : polygons) {
    add(corners[0], corners[1], corners[2]);
    if (corners[3] >= 0) add(corners[0], corners[2], corners[3]);
  }
  return mesh;
}

/// Reads an STL file, binary (80-byte header, triangle count, 50 bytes per triangle, as MuJoCo
/// accepts: 1 to 200000 triangles, coordinates below 2^30) or ASCII (`solid` ... `facet` /
/// `outer loop` / three `vertex` lines / `endloop` / `endfacet` ... `endsolid`).
inline TriangleMesh read_stl(const std::string& path) {
  const std::string data = detail::read_whole_file(path);
  std::vector<std::array<float, 3>> corners;
  const bool binary_size = data.size() >= 84 && [&] {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    return data.size() == 84 + 50 * static_cast<std::size_t>(count);
  }();
  if (binary_size) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if (count < 1 || count > 200000) throw MeshFileError(path + " at byte 80: the triangle count must be 1 to 200000, got " + std::to_string(count));
    for (std::uint32_t t = 0; t < count; ++t) {
      for (int j = 0; j < 3; ++j) {
        const std::size_t offset = 84 + 50 * static_cast<std::size_t>(t) + 12 * static_cast<std::size_t>(j + 1);
        std::array<float, 3> corner{};
        std::memcpy(corner.data(), data.data() + offset, 12);
        for (const float coordinate : corner) {
          if (!(std::abs(coordinate) <= std::pow(2.0, 30))) {
            throw MeshFileError(path + " at byte " + std::to_string(offset) + ": vertex coordinate " + std::to_string(coordinate) +
                                " is not finite or exceeds 2^30");
          }
        }
        corners.push_back(corner);
      }
    }
  } else if (data.compare(0, 5, "solid") == 0) {
    std::istringstream lines(data);
    std::string line;
    int line_number = 0;
    int corners_in_facet = 0;
    bool in_facet = false;
    auto fail = [&](const std::string& problem) { return MeshFileError(path + ":" + std::to_string(line_number) + ": " + problem); };
    while (std::getline(lines, line)) {
      ++line_number;
      std::istringstream words(line);
      std::string keyword;
      if (!(words >> keyword)) continue;
      if (keyword == "facet") {
        if (in_facet) throw fail("a facet starts before the previous one ends");
        in_facet = true;
        corners_in_facet = 0;
      } else if (keyword == "vertex") {
        if (!in_facet) throw fail("a vertex outside a facet");
        std::array<float, 3> corner{};
        std::string token;
        for (float& coordinate : corner) {
          if (!(words >> token) || !detail::parse_float(token, coordinate)) throw fail("a vertex needs three finite numbers, got '" + line + "'");
        }
        if (++corners_in_facet > 3) throw fail("a facet has more than three vertices");
        corners.push_back(corner);
      } else if (keyword == "endfacet") {
        if (!in_facet || corners_in_facet != 3) throw fail("a facet must have exactly three vertices, got " + std::to_string(corners_in_facet));
        in_facet = false;
      } else if (keyword != "solid" && keyword != "outer" && keyword != "endloop" && keyword != "endsolid") {
        throw fail("'" + keyword + "' is not an ASCII STL keyword");
      }
    }
    if (in_facet) throw fail("the file ends inside a facet");
    if (corners.empty()) throw MeshFileError(path + ":1: has no facets");
  } else {
    throw MeshFileError(path + " at byte 80: a binary STL of " + std::to_string(data.size()) +
                        " bytes must be 84 + 50 per triangle, and an ASCII STL must start with 'solid'");
  }
  // Each triangle keeps its own three corners: merging repeated positions, as MuJoCo does, changes
  // neither the mass properties nor the hull.
  TriangleMesh mesh;
  for (int t = 0; t < static_cast<int>(corners.size() / 3); ++t) mesh.faces.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  mesh.vertices = std::move(corners);
  return mesh;
}

}  // namespace partrace::mjcf
