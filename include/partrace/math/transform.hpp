#pragma once
/// \file
/// Rigid transforms (poses) and their action on points and spatial vectors.

#include <partrace/math/frames.hpp>

namespace partrace {

/// A rigid transform `X_AB`: the pose of frame B in frame A (see frames.hpp).
///
/// `rotation` is `R_AB` (the columns are B's axes in A) and `translation` is `p_AB`, the position of
/// B's origin in A, in metres.
struct Transform {
  Matrix3 rotation = Matrix3::Identity();      ///< R_AB, orthonormal with determinant +1.
  Vector3 translation = Vector3::Zero();       ///< p_AB, metres.

  /// The identity transform.
  static Transform identity() { return {}; }

  /// A pure translation by `p` (metres).
  static Transform from_translation(const Vector3& p) { return {Matrix3::Identity(), p}; }

  /// A pure rotation.
  static Transform from_rotation(const Matrix3& r) { return {r, Vector3::Zero()}; }

  /// `X_AC = X_AB * X_BC`.
  Transform operator*(const Transform& X_BC) const {
    return {rotation * X_BC.rotation, rotation * X_BC.translation + translation};
  }

  /// `X_BA`, the inverse pose.
  Transform inverse() const {
    const Matrix3 r_t = rotation.transpose();
    return {r_t, -(r_t * translation)};
  }

  /// Maps a point from B coordinates to A coordinates (metres).
  Vector3 apply(const Vector3& p_B) const { return rotation * p_B + translation; }

  /// Maps a point from A coordinates to B coordinates (metres).
  Vector3 apply_inverse(const Vector3& p_A) const { return rotation.transpose() * (p_A - translation); }

  /// Re-expresses a spatial motion vector given in B (about B's origin) in A (about A's origin).
  Vector6 act_motion(const Vector6& m_B) const {
    Vector6 m_A;
    m_A.head<3>().noalias() = rotation * m_B.head<3>();
    m_A.tail<3>().noalias() = rotation * m_B.tail<3>();
    m_A.tail<3>() += translation.cross(m_A.head<3>());
    return m_A;
  }

  /// Re-expresses a spatial motion vector given in A in B: the inverse of act_motion.
  Vector6 inverse_act_motion(const Vector6& m_A) const {
    Vector6 m_B;
    m_B.head<3>().noalias() = rotation.transpose() * m_A.head<3>();
    m_B.tail<3>().noalias() = rotation.transpose() * (m_A.tail<3>() - translation.cross(m_A.head<3>()));
    return m_B;
  }

  /// Re-expresses a spatial force vector given in B (moment about B's origin) in A.
  Vector6 act_force(const Vector6& f_B) const {
    Vector6 f_A;
    f_A.tail<3>().noalias() = rotation * f_B.tail<3>();
    f_A.head<3>().noalias() = rotation * f_B.head<3>();
    f_A.head<3>() += translation.cross(f_A.tail<3>());
    return f_A;
  }

  /// Re-expresses a spatial force vector given in A in B: the inverse of act_force.
  Vector6 inverse_act_force(const Vector6& f_A) const {
    Vector6 f_B;
    f_B.tail<3>().noalias() = rotation.transpose() * f_A.tail<3>();
    f_B.head<3>().noalias() = rotation.transpose() * (f_A.head<3>() - translation.cross(f_A.tail<3>()));
    return f_B;
  }

  /// The 6 x 6 matrix of act_motion (Featherstone's X), for tests and dense work.
  Matrix6 motion_matrix() const {
    Matrix6 x = Matrix6::Zero();
    x.topLeftCorner<3, 3>() = rotation;
    x.bottomRightCorner<3, 3>() = rotation;
    x.bottomLeftCorner<3, 3>() = skew(translation) * rotation;
    return x;
  }
};

}  // namespace partrace
