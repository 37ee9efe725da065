#pragma once
/// \file
/// Definitions of partrace/particle/kinematics.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/kinematics.hpp>

namespace partrace {

PARTRACE_DECL const Data& KinematicsWorkspace::data_for(const State& state) {
  if (!current_) {
    forward_kinematics(world_.model(), data_, state.q, state.v);
    current_ = true;
  }
  return data_;
}

PARTRACE_DECL const Transform& Kinematics::pose(int body) const {
  detail::check_body(world_.model(), body, "Kinematics::pose");
  return data().X_world[body];
}

PARTRACE_DECL Transform Kinematics::geom_pose(int geom) const {
  const geometry::Geom& placed = world_.collision().geoms().at(static_cast<std::size_t>(geom));  // throws std::out_of_range
  return placed.body == world_index ? placed.X_BG : data().X_world[placed.body] * placed.X_BG;
}

PARTRACE_DECL Kinematics KinematicsWorkspace::of(const State& state) {
  current_ = false;
  return Kinematics(world_, state, *this);
}

}  // namespace partrace
