#pragma once
/// \file
/// Definitions of partrace/particle/pose_recorder.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/pose_recorder.hpp>

namespace partrace::detail {

PARTRACE_DECL ShapeRecord shape_record(const geometry::Geom& geom) {
  ShapeRecord record;
  record.name = geom.name;
  record.body = geom.body;
  record.position = geom.X_BG.translation;
  const Eigen::Quaterniond rotation(geom.X_BG.rotation);
  record.quaternion = {rotation.w(), rotation.x(), rotation.y(), rotation.z()};
  std::visit(
      [&](const auto& shape) {
        using S = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<S, geometry::Sphere>) {
          record.type = "sphere";
          record.size = {shape.radius};
        } else if constexpr (std::is_same_v<S, geometry::Box>) {
          record.type = "box";
          record.size = {shape.half_extents.x(), shape.half_extents.y(), shape.half_extents.z()};
        } else if constexpr (std::is_same_v<S, geometry::Cylinder>) {
          record.type = "cylinder";
          record.size = {shape.radius, shape.half_length};
        } else if constexpr (std::is_same_v<S, geometry::Capsule>) {
          record.type = "capsule";
          record.size = {shape.radius, shape.half_length};
        } else if constexpr (std::is_same_v<S, geometry::HalfSpace>) {
          record.type = "half_space";
        } else if constexpr (std::is_same_v<S, geometry::DiskEdge>) {
          record.type = "disk_edge";
          record.size = {shape.radius};
        } else {
          static_assert(std::is_same_v<S, geometry::Convex>, "shape_record: a new shape type needs a replay description");
          record.type = "convex";
          record.size = {shape.bounding_radius};
        }
      },
      geom.shape);
  return record;
}

PARTRACE_DECL PoseRecorder::PoseRecorder(const World& world, BodyPoses& poses, std::size_t expected_samples)
    : model_(world.model()), data_(world.model()), poses_(poses) {
  poses_.body_names.clear();
  poses_.body_parents.clear();
  for (const Body& body : model_.bodies) {
    poses_.body_names.push_back(body.name);
    poses_.body_parents.push_back(body.parent);  // world_index is -1
  }
  poses_.shapes.clear();
  for (const geometry::Geom& geom : world.collision().geoms()) poses_.shapes.push_back(shape_record(geom));
  poses_.times.reserve(expected_samples);
  poses_.values.reserve(expected_samples * poses_.body_count() * BodyPoses::floats_per_pose);
}

PARTRACE_DECL void PoseRecorder::record(const State& state, double time) {
  update_poses(model_, data_, state.q);
  poses_.times.push_back(time);
  for (const Transform& X_WB : data_.X_world) {
    const Eigen::Quaterniond rotation(X_WB.rotation);
    for (double value :
         {X_WB.translation.x(), X_WB.translation.y(), X_WB.translation.z(), rotation.w(), rotation.x(), rotation.y(), rotation.z()}) {
      poses_.values.push_back(static_cast<float>(value));
    }
  }
}

}  // namespace partrace::detail
