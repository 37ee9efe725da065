#pragma once
/// \file
/// Principal axes and moments of a rotational inertia exactly as MuJoCo 2.2.2's compiler finds
/// them (mju_eig3), so that the frames partrace compiles are MuJoCo's to rounding.

#include <partrace/math/frames.hpp>

#include <cmath>
#include <utility>

namespace partrace::mjcf {

/// Principal axes (columns) and moments (kg m^2) of a rotational inertia.
struct PrincipalInertia {
  Matrix3 axes = Matrix3::Identity();   ///< rotation whose columns are the principal axes
  Vector3 moments = Vector3::Zero();    ///< moments about those axes
  Quaternion rotation = Quaternion::Identity();  ///< the rotation `axes` as MuJoCo's quaternion

  /// The inertia these axes and moments describe: axes diag(moments) axes^T.
  Matrix3 matrix() const { return axes * moments.asDiagonal() * axes.transpose(); }
};

/// The principal axes of `inertia` as MuJoCo's compiler finds them (mju_eig3: Jacobi rotations
/// accumulated in a quaternion, stopping when the largest off-diagonal term is below 1e-12 or the
/// next rotation's cosine is within 1e-12 of 1). MuJoCo stores a body's inertia this way whenever
/// it diagonalizes one (fullinertia, or several geoms), and its early stop leaves differences up
/// to about 1e-8 relative from the exact decomposition; reproducing it keeps partrace's bodies
/// those of MuJoCo's compiled model.
inline PrincipalInertia mujoco_principal_inertia(const Matrix3& inertia) {
  constexpr double tolerance = 1e-12;
  Quaternion rotation = Quaternion::Identity();
  PrincipalInertia result;
  for (int iteration = 0; iteration < 500; ++iteration) {
    result.rotation = rotation;
    result.axes = rotation.toRotationMatrix();
    const Matrix3 rotated = result.axes.transpose() * inertia * result.axes;
    result.moments = rotated.diagonal();
    // The largest off-diagonal term (row, column) and the axis the rotation that removes it turns about.
    int row = 1, column = 2, axis = 0;
    if (std::abs(rotated(0, 1)) > std::abs(rotated(0, 2)) && std::abs(rotated(0, 1)) > std::abs(rotated(1, 2))) {
      row = 0, column = 1, axis = 2;
    } else if (std::abs(rotated(0, 2)) > std::abs(rotated(1, 2))) {
      row = 0, column = 2, axis = 1;
    }
    const double off_diagonal = rotated(row, column);
    if (std::abs(off_diagonal) < tolerance) break;
    const double tau = (rotated(column, column) - rotated(row, row)) / (2.0 * off_diagonal);
    const double t = tau >= 0.0 ? 1.0 / (tau + std::sqrt(1.0 + tau * tau)) : -1.0 / (-tau + std::sqrt(1.0 + tau * tau));
    const double cosine = 1.0 / std::sqrt(1.0 + t * t);
    if (cosine > 1.0 - tolerance) break;
    double half_sine = std::sqrt(0.5 - 0.5 * cosine);
    if (tau >= 0.0) half_sine = -half_sine;
    if (axis == 1) half_sine = -half_sine;
    Eigen::Vector4d step(std::sqrt(1.0 - half_sine * half_sine), 0.0, 0.0, 0.0);
    step(axis + 1) = half_sine;
    step.normalize();
    rotation = (rotation * Quaternion(step(0), step(1), step(2), step(3))).normalized();
  }
  return result;
}

/// `mujoco_principal_inertia` with the moments sorted in decreasing order as mju_eig3 sorts them
/// (three swaps of neighbours, each turning the axes a quarter turn about the third axis). This is
/// the frame MuJoCo gives a mesh.
inline PrincipalInertia mujoco_sorted_principal_inertia(const Matrix3& inertia) {
  PrincipalInertia result = mujoco_principal_inertia(inertia);
  for (int j = 0; j < 3; ++j) {
    const int lead = j % 2;
    if (result.moments(lead) < result.moments(lead + 1)) {
      std::swap(result.moments(lead), result.moments(lead + 1));
      Eigen::Vector4d quarter_turn(0.707106781186548, 0.0, 0.0, 0.0);
      quarter_turn((lead + 2) % 3 + 1) = quarter_turn(0);
      result.rotation = (result.rotation * Quaternion(quarter_turn(0), quarter_turn(1), quarter_turn(2), quarter_turn(3))).normalized();
    }
  }
  result.axes = result.rotation.toRotationMatrix();
  return result;
}

}  // namespace partrace::mjcf
