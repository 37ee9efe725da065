#pragma once
/// \file
/// `Kinematics`: what a model's record, failure and metrics hooks may take in place of the bare
/// `State` — the state with its body poses and twists, computed by the particle in a workspace it
/// owns, at most once per state and only when a hook first reads them (nothing is allocated).
/// Poses are X_WB (body in world), positions in m, velocities in m/s and rad/s, world frame.

#include <partrace/compilation.hpp>
#include <partrace/multibody/data.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <string_view>

namespace partrace {

class Kinematics;

/// The workspace a Kinematics view computes in: one Data for a World. A particle owns one; a test
/// or benchmark judging a state outside a particle makes its own (it allocates once, here).
class KinematicsWorkspace {
 public:
  explicit KinematicsWorkspace(const World& world) : world_(world), data_(world.model()) {}

  /// The view of `state`, whose poses and twists are computed on its first read (and stay valid
  /// until the next call of `of`, which starts afresh: the state may have moved).
  Kinematics of(const State& state);

  const World& world() const { return world_; }  ///< the world it is made for

 private:
  friend class Kinematics;
  const Data& data_for(const State& state);

  const World& world_;
  Data data_;
  bool current_ = false;
};

/// A state and its kinematics, as a model's hook sees them (see the file comment); made by
/// KinematicsWorkspace::of. A view: valid during the hook call it is given to.
class Kinematics {
 public:

  const State& state() const { return state_; }  ///< the state itself (q, v)
  const World& world() const { return world_; }  ///< the world it is a state of

  /// The whole workspace after forward_kinematics (X_world, X_parent, body twists, ...).
  const Data& data() const { return workspace_->data_for(state_); }

  /// The pose of body `body` (an index of the World's Model) in the world; throws
  /// std::out_of_range for an index out of range.
  const Transform& pose(int body) const;
  /// The pose of the body called `body` in the world; throws std::out_of_range for no such body.
  const Transform& pose(std::string_view body) const { return pose(world_.model().body_index(body)); }

  /// The pose of geom `geom` (an index of the World's CollisionModel) in the world; a static
  /// geom's own placement.
  Transform geom_pose(int geom) const;
  /// The pose of the geom called `geom` in the world; throws std::invalid_argument for no such geom.
  Transform geom_pose(std::string_view geom) const { return geom_pose(world_.collision().geom_index(geom)); }

  /// World position (m) of the point fixed in body `body` at `point_in_body` (body frame).
  Vector3 point_position(int body, const Vector3& point_in_body) const {
    return partrace::point_position(world_.model(), data(), body, point_in_body);
  }
  /// World velocity (m/s) of the point fixed in body `body` at `point_in_body` (body frame).
  Vector3 point_velocity(int body, const Vector3& point_in_body) const {
    return partrace::point_velocity(world_.model(), data(), body, point_in_body);
  }
  /// Angular velocity (rad/s, world frame) of body `body`.
  Vector3 angular_velocity(int body) const { return angular_velocity_world(world_.model(), data(), body); }

 private:
  friend class KinematicsWorkspace;
  Kinematics(const World& world, const State& state, KinematicsWorkspace& workspace) : world_(world), state_(state), workspace_(&workspace) {}

  const World& world_;
  const State& state_;
  KinematicsWorkspace* workspace_;  // computes on the first read; a view's reads are const
};


}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/kinematics.ipp>
#endif
