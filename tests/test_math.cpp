// Spatial algebra: transforms, spatial cross products, inertias and quaternions, checked against
// the 6 x 6 matrix forms of Featherstone's "Rigid Body Dynamics Algorithms" and closed forms.

#include <partrace/math.hpp>

#include <doctest/doctest.h>

#include <random>

namespace test_math {

using namespace partrace;

namespace {

double uniform(std::mt19937_64& random, double low, double high) {
  return low + (high - low) * (static_cast<double>(random() >> 11) * 0x1.0p-53);
}

Vector3 random_vector(std::mt19937_64& random, double scale = 1.0) {
  return Vector3(uniform(random, -scale, scale), uniform(random, -scale, scale), uniform(random, -scale, scale));
}

Transform random_transform(std::mt19937_64& random) {
  return {quaternion_exp(random_vector(random, 2.0)).toRotationMatrix(), random_vector(random)};
}

Vector6 random_spatial(std::mt19937_64& random) {
  Vector6 s;
  s << random_vector(random), random_vector(random);
  return s;
}

}  // namespace

TEST_CASE("transforms compose, invert and act on points") {
  std::mt19937_64 random(1);
  const Transform X_AB = random_transform(random);
  const Transform X_BC = random_transform(random);
  const Vector3 p_C = random_vector(random);
  CHECK((X_AB * X_BC).apply(p_C).isApprox(X_AB.apply(X_BC.apply(p_C)), 1e-14));
  CHECK(X_AB.inverse().apply(X_AB.apply(p_C)).isApprox(p_C, 1e-14));
  CHECK(X_AB.apply_inverse(X_AB.apply(p_C)).isApprox(p_C, 1e-14));
  const Transform identity = X_AB * X_AB.inverse();
  CHECK(identity.rotation.isApprox(Matrix3::Identity(), 1e-14));
  CHECK(identity.translation.norm() < 1e-14);
}

TEST_CASE("motion and force transforms match Featherstone's matrices and preserve power") {
  std::mt19937_64 random(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Transform X_AB = random_transform(random);
    const Vector6 m_B = random_spatial(random);
    const Vector6 f_B = random_spatial(random);
    const Matrix6 X = X_AB.motion_matrix();
    CHECK(X_AB.act_motion(m_B).isApprox(X * m_B, 1e-13));
    // Force transform is the inverse transpose of the motion transform.
    CHECK(X_AB.act_force(f_B).isApprox(X.inverse().transpose() * f_B, 1e-12));
    CHECK(X_AB.inverse_act_motion(X_AB.act_motion(m_B)).isApprox(m_B, 1e-13));
    CHECK(X_AB.inverse_act_force(X_AB.act_force(f_B)).isApprox(f_B, 1e-13));
    // Power is frame independent.
    CHECK(X_AB.act_motion(m_B).dot(X_AB.act_force(f_B)) == doctest::Approx(m_B.dot(f_B)).epsilon(1e-12));
  }
}

TEST_CASE("spatial cross products match their matrix forms and are dual") {
  std::mt19937_64 random(3);
  const Vector6 v = random_spatial(random);
  const Vector6 m = random_spatial(random);
  const Vector6 f = random_spatial(random);
  Matrix6 crm = Matrix6::Zero();
  crm.topLeftCorner<3, 3>() = skew(v.head<3>());
  crm.bottomRightCorner<3, 3>() = skew(v.head<3>());
  crm.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  CHECK(cross_motion(v, m).isApprox(crm * m, 1e-14));
  CHECK(cross_force(v, f).isApprox(-crm.transpose() * f, 1e-14));
  CHECK(cross_motion(v, v).norm() < 1e-14);
}

TEST_CASE("spatial inertia: momentum, frame change and sums match the 6 x 6 form") {
  std::mt19937_64 random(4);
  const SpatialInertia inertia(2.5, Vector3(0.1, -0.2, 0.05), Vector3(0.3, 0.2, 0.25).asDiagonal());
  const Vector6 v = random_spatial(random);
  CHECK((inertia * v).isApprox(inertia.matrix() * v, 1e-14));
  const Transform X_AB = random_transform(random);
  // I_A = X_AB^-T I_B X_AB^-1 (Featherstone 2.66).
  const Matrix6 X_inverse = X_AB.motion_matrix().inverse();
  CHECK(inertia.expressed_in(X_AB).matrix().isApprox(X_inverse.transpose() * inertia.matrix() * X_inverse, 1e-12));
  CHECK(inertia.expressed_in(X_AB).com().isApprox(X_AB.apply(inertia.com()), 1e-13));
  CHECK(inertia.expressed_in(X_AB).inertia_about_com().isApprox(
      X_AB.rotation * inertia.inertia_about_com() * X_AB.rotation.transpose(), 1e-12));
  // Two point-like halves sum to the parallel-axis result.
  const SpatialInertia half(1.0, Vector3(0.0, 0.0, 0.5), Matrix3::Zero());
  const SpatialInertia other(1.0, Vector3(0.0, 0.0, -0.5), Matrix3::Zero());
  const SpatialInertia sum = half + other;
  CHECK(sum.mass() == doctest::Approx(2.0));
  CHECK(sum.com().norm() < 1e-15);
  CHECK(sum.inertia_about_com()(0, 0) == doctest::Approx(0.5));
  CHECK(sum.inertia_about_com()(2, 2) == doctest::Approx(0.0));
}

TEST_CASE("solid inertias from size and density match the closed forms") {
  const SpatialInertia box = solid_box(1000.0, Vector3(0.1, 0.2, 0.3));
  const double box_mass = 1000.0 * 0.1 * 0.2 * 0.3;
  CHECK(box.mass() == doctest::Approx(box_mass));
  CHECK(box.inertia_about_com()(0, 0) == doctest::Approx(box_mass * (0.04 + 0.09) / 12.0));
  CHECK(box.inertia_about_com()(1, 1) == doctest::Approx(box_mass * (0.01 + 0.09) / 12.0));
  CHECK(box.inertia_about_com()(2, 2) == doctest::Approx(box_mass * (0.01 + 0.04) / 12.0));
  const SpatialInertia cylinder = solid_cylinder(7800.0, 0.01, 0.1);
  const double cylinder_mass = 7800.0 * M_PI * 1e-4 * 0.1;
  CHECK(cylinder.mass() == doctest::Approx(cylinder_mass));
  CHECK(cylinder.inertia_about_com()(2, 2) == doctest::Approx(0.5 * cylinder_mass * 1e-4));
  CHECK(cylinder.inertia_about_com()(0, 0) == doctest::Approx(cylinder_mass * (3e-4 + 0.01) / 12.0));
  const SpatialInertia sphere = solid_sphere(2000.0, 0.05);
  const double sphere_mass = 2000.0 * 4.0 / 3.0 * M_PI * 0.05 * 0.05 * 0.05;
  CHECK(sphere.mass() == doctest::Approx(sphere_mass));
  CHECK(sphere.inertia_about_com()(1, 1) == doctest::Approx(0.4 * sphere_mass * 0.0025));
}

TEST_CASE("bad sizes, densities and inertias are rejected with the field named") {
  CHECK_THROWS_WITH_AS(solid_box(1000.0, Vector3(0.1, -0.2, 0.3)), doctest::Contains("solid_box: size"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solid_box(0.0, Vector3(0.1, 0.2, 0.3)), doctest::Contains("density"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solid_cylinder(1000.0, 0.0, 0.3), doctest::Contains("radius"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(solid_sphere(1000.0, -1.0), doctest::Contains("radius"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(SpatialInertia::validated(-1.0, Vector3::Zero(), Matrix3::Identity(), "body 'leg'"),
                       doctest::Contains("body 'leg': mass"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(validate_rotational_inertia(Vector3(1.0, 1.0, -0.1).asDiagonal(), "body 'leg'"),
                       doctest::Contains("not positive definite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(validate_rotational_inertia(Vector3(1.0, 1.0, 2.5).asDiagonal(), "body 'leg'"),
                       doctest::Contains("triangle inequality"), std::invalid_argument);
  Matrix3 asymmetric = Matrix3::Identity();
  asymmetric(0, 1) = 0.1;
  CHECK_THROWS_WITH_AS(validate_rotational_inertia(asymmetric, "body 'leg'"), doctest::Contains("not symmetric"),
                       std::invalid_argument);
  // A thin rod at the edge of the inequality is accepted.
  CHECK_NOTHROW(validate_rotational_inertia(Vector3(1.0, 1.0, 1e-9).asDiagonal(), "rod"));
}

TEST_CASE("quaternion exponential and logarithm are inverse and match axis-angle") {
  std::mt19937_64 random(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 rotation_vector = random_vector(random, 1.7);
    const Quaternion q = quaternion_exp(rotation_vector);
    CHECK(q.norm() == doctest::Approx(1.0).epsilon(1e-15));
    CHECK(quaternion_log(q).isApprox(rotation_vector, 1e-12));
    CHECK(q.toRotationMatrix().isApprox(rotation_about(rotation_vector.normalized(), rotation_vector.norm()), 1e-13));
  }
  CHECK(quaternion_log(quaternion_exp(Vector3(1e-10, 0, 0))).isApprox(Vector3(1e-10, 0, 0), 1e-12));
}

TEST_CASE("twist exponential equals the integral of a constant body twist") {
  // A body twist of constant [omega; v]: integrate R' = R [omega], p' = R v with tiny steps.
  const Vector6 twist = spatial(Vector3(0.3, -0.7, 1.1), Vector3(0.5, 0.2, -0.4));
  Transform pose;
  const int steps = 20000;
  const double dt = 1.0 / steps;
  for (int i = 0; i < steps; ++i) {
    // Midpoint rule for the translation keeps the reference second-order accurate.
    const Matrix3 half_step = pose.rotation * quaternion_exp(twist.head<3>() * (0.5 * dt)).toRotationMatrix();
    pose.translation += half_step * twist.tail<3>() * dt;
    pose.rotation = pose.rotation * quaternion_exp(twist.head<3>() * dt).toRotationMatrix();
  }
  const Transform exact = twist_exp(twist);
  CHECK(exact.rotation.isApprox(pose.rotation, 1e-10));
  CHECK((exact.translation - pose.translation).norm() < 1e-8);
  const Transform small = twist_exp(twist * 1e-7);
  CHECK((small.translation - twist.tail<3>() * 1e-7).norm() < 1e-13);
}

TEST_CASE("roll, pitch and yaw invert Rz(yaw) Ry(pitch) Rx(roll)") {
  for (const Vector3& angles : {Vector3(0.3, -0.4, 2.5), Vector3(-3.0, 1.2, -0.1), Vector3(0.0, 0.0, 0.0)}) {
    const Matrix3 rotation = rotation_from_roll_pitch_yaw(angles);
    const Matrix3 by_hand = (Eigen::AngleAxisd(angles.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(angles.y(), Vector3::UnitY()) *
                             Eigen::AngleAxisd(angles.x(), Vector3::UnitX()))
                                .toRotationMatrix();
    CHECK((rotation - by_hand).norm() < 1e-15);
    CHECK((roll_pitch_yaw(rotation) - angles).norm() < 1e-12);
  }
  // A pure roll of 0.5 rad tips the body's y axis toward world z by sin 0.5.
  CHECK(rotation_from_roll_pitch_yaw(Vector3(0.5, 0.0, 0.0))(2, 1) == doctest::Approx(std::sin(0.5)).epsilon(1e-15));
}

}  // namespace test_math
