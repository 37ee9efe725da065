#pragma once
/// \file
/// `PoseRecorder`: fills a trace's `BodyPoses` for the replay — the world's shapes once, then the
/// world pose of every body at each telemetry sample. It has its own kinematics workspace, so
/// the simulation's state and its bits are untouched, and it reserves every buffer up front, so
/// the step loop allocates no more than the telemetry already does.

#include <partrace/compilation.hpp>
#include <partrace/multibody/data.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/particle/trace.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <type_traits>
#include <variant>

namespace partrace::detail {

/// The replay's description of one geom: type name, size (m), body and pose on the body.
PARTRACE_DECL ShapeRecord shape_record(const geometry::Geom& geom);

/// Records body poses of one particle into `poses`.
class PoseRecorder {
 public:
  /// Writes the bodies and shapes of `world` into `poses` and reserves room for `expected_samples`.
  PoseRecorder(const World& world, BodyPoses& poses, std::size_t expected_samples);

  /// Appends the world pose of every body in configuration `state` at `time` (s).
  void record(const State& state, double time);

 private:
  const Model& model_;
  Data data_;
  BodyPoses& poses_;
};

}  // namespace partrace::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/pose_recorder.ipp>
#endif
