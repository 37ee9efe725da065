#pragma once
/// \file
/// Point and frame Jacobians in world coordinates.

#include <partrace/multibody/data.hpp>

namespace partrace {

/// Frame Jacobian of the point `point_in_body` (body frame, m) of body `body`: writes the 6 x nv
/// matrix `J` with `[omega_W; v_point_W] = J v` (world-aligned angular velocity and the point's
/// world velocity). Columns of dofs not on the body's path to the root are zero. Needs poses.
template <typename Derived>
void frame_jacobian(const Model& model, const Data& data, int body, const Vector3& point_in_body,
                    const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  detail::check_body(model, body, "frame_jacobian");
  if (J.rows() != 6 || J.cols() != model.nv) {
    throw std::invalid_argument("frame_jacobian: J is " + std::to_string(J.rows()) + " x " + std::to_string(J.cols()) +
                                ", expected 6 x " + std::to_string(model.nv));
  }
  J.setZero();
  const Vector3 point_world = data.X_world[body].apply(point_in_body);
  for (int j = body; j != world_index; j = model.bodies[j].parent) {
    const Body& b = model.bodies[j];
    for (int k = 0; k < b.nv; ++k) {
      const Vector6 column = data.X_world[j].act_motion(detail::motion_subspace_column(b.joint_type, b.joint_axis, data.joint_rotation[j], k));
      J.col(b.v_index + k).template head<3>() = column.head<3>();
      J.col(b.v_index + k).template tail<3>() = column.tail<3>() + column.head<3>().cross(point_world);
    }
  }
}

/// Point Jacobian: the 3 x nv matrix `J` with `v_point_W = J v`. Needs poses.
template <typename Derived>
void point_jacobian(const Model& model, const Data& data, int body, const Vector3& point_in_body,
                    const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  detail::check_body(model, body, "point_jacobian");
  if (J.rows() != 3 || J.cols() != model.nv) {
    throw std::invalid_argument("point_jacobian: J is " + std::to_string(J.rows()) + " x " + std::to_string(J.cols()) +
                                ", expected 3 x " + std::to_string(model.nv));
  }
  J.setZero();
  const Vector3 point_world = data.X_world[body].apply(point_in_body);
  for (int j = body; j != world_index; j = model.bodies[j].parent) {
    const Body& b = model.bodies[j];
    for (int k = 0; k < b.nv; ++k) {
      const Vector6 column = data.X_world[j].act_motion(detail::motion_subspace_column(b.joint_type, b.joint_axis, data.joint_rotation[j], k));
      J.col(b.v_index + k) = column.tail<3>() + column.head<3>().cross(point_world);
    }
  }
}

/// Adds `scale * direction^T J_point` to the row vector `row` (1 x nv) without forming J: the
/// generalised direction of a force along `direction` (world) at a point of body `body`. This is
/// the form contact constraints use. Needs poses.
template <typename Derived>
void add_directional_jacobian(const Model& model, const Data& data, int body, const Vector3& point_world,
                              const Vector3& direction, double scale, Eigen::MatrixBase<Derived>& row) {
  for (int j = body; j != world_index; j = model.bodies[j].parent) {
    const Body& b = model.bodies[j];
    for (int k = 0; k < b.nv; ++k) {
      const Vector6 column = data.X_world[j].act_motion(detail::motion_subspace_column(b.joint_type, b.joint_axis, data.joint_rotation[j], k));
      const Vector3 point_velocity = column.tail<3>() + column.head<3>().cross(point_world);
      row(b.v_index + k) += scale * direction.dot(point_velocity);
    }
  }
}

/// Adds `scale * directions^T J_point` to the rows x nv block `rows` (one row per column of
/// `directions`, world frame): add_directional_jacobian for several directions at one point,
/// walking the body's chain once. A contact's normal and two tangents take one call.
template <int Directions, typename Derived>
void add_directional_jacobians(const Model& model, const Data& data, int body, const Vector3& point_world,
                               const Eigen::Matrix<double, 3, Directions>& directions, double scale, Eigen::MatrixBase<Derived>& rows) {
  for (int j = body; j != world_index; j = model.bodies[j].parent) {
    const Body& b = model.bodies[j];
    for (int k = 0; k < b.nv; ++k) {
      const Vector6 column = data.X_world[j].act_motion(detail::motion_subspace_column(b.joint_type, b.joint_axis, data.joint_rotation[j], k));
      const Vector3 point_velocity = column.tail<3>() + column.head<3>().cross(point_world);
      rows.col(b.v_index + k) += scale * (directions.transpose() * point_velocity);
    }
  }
}

/// Overload for temporaries such as blocks.
template <int Directions, typename Derived>
void add_directional_jacobians(const Model& model, const Data& data, int body, const Vector3& point_world,
                               const Eigen::Matrix<double, 3, Directions>& directions, double scale, Eigen::MatrixBase<Derived>&& rows) {
  add_directional_jacobians(model, data, body, point_world, directions, scale, rows);
}

}  // namespace partrace
