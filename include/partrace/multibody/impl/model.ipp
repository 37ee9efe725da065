#pragma once
/// \file
/// Definitions of partrace/multibody/model.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/multibody/model.hpp>

namespace partrace {

PARTRACE_DECL int Model::body_index(std::string_view name) const {
  for (int i = 0; i < body_count(); ++i) {
    if (bodies[i].name == name) return i;
  }
  throw std::out_of_range("Model: no body named '" + std::string(name) + "'");
}

PARTRACE_DECL int Model::joint_body_index(std::string_view name) const {
  for (int i = 0; i < body_count(); ++i) {
    if (bodies[i].joint_name == name) return i;
  }
  throw std::out_of_range("Model: no joint named '" + std::string(name) + "'");
}

PARTRACE_DECL bool Model::is_ancestor(int ancestor, int body) const {
  for (int b = body; b != world_index; b = bodies[b].parent) {
    if (b == ancestor) return true;
  }
  return false;
}

PARTRACE_DECL int Model::common_ancestor(int a, int b) const {
  // A parent's index is below its children's, and world_index below every body's.
  while (a != b) {
    if (a > b) {
      a = bodies[a].parent;
    } else {
      b = bodies[b].parent;
    }
  }
  return a;
}

PARTRACE_DECL double Model::total_mass() const {
  double mass = 0.0;
  for (const Body& body : bodies) mass += body.inertia.mass();
  return mass;
}

}  // namespace partrace

namespace partrace {
namespace detail {

PARTRACE_DECL void check_body(const Model& model, int body, std::string_view function) {
  if (body < 0 || body >= model.body_count()) {
    throw std::out_of_range(std::string(function) + ": body index " + std::to_string(body) + " is not in [0, " +
                            std::to_string(model.body_count()) + ")");
  }
}

}  // namespace detail
}  // namespace partrace
