// Multibody dynamics against closed forms (pendulum period, torque-free precession, energy and
// momentum conservation) and against each other (RNEA = M a + b, forward inverts inverse
// dynamics, Jacobians = finite differences), on small trees and on trees shaped like the paper's
// 18-DoF quadruped and 11-DoF arm.

#include "allocation_counter.hpp"
#include "fixtures/trees.hpp"

#include <partrace/multibody.hpp>

#include <boost/numeric/odeint.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <span>
#include <vector>

namespace test_multibody {

using namespace partrace;
namespace odeint = boost::numeric::odeint;

namespace {

using State = std::vector<double>;

double uniform(std::mt19937_64& random, double low, double high) {
  return low + (high - low) * (static_cast<double>(random() >> 11) * 0x1.0p-53);
}

// A contact-free tree as a first-order system x = [q; v] for Boost.Odeint.
struct TreeSystem {
  const Model& model;
  Data& data;
  Eigen::VectorXd q, v, q_rate, zero_tau;
  TreeSystem(const Model& m, Data& d)
      : model(m), data(d), q(m.nq), v(m.nv), q_rate(m.nq), zero_tau(Eigen::VectorXd::Zero(m.nv)) {}
  void operator()(const State& x, State& dxdt, double) {
    for (int i = 0; i < model.nq; ++i) q(i) = x[i];
    for (int i = 0; i < model.nv; ++i) v(i) = x[model.nq + i];
    configuration_rate(model, q, v, q_rate);
    const Eigen::VectorXd& qdd = forward_dynamics(model, data, q, v, zero_tau);
    for (int i = 0; i < model.nq; ++i) dxdt[i] = q_rate(i);
    for (int i = 0; i < model.nv; ++i) dxdt[model.nq + i] = qdd(i);
  }
};

State pack(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  State x(q.size() + v.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) x[i] = q(i);
  for (Eigen::Index i = 0; i < v.size(); ++i) x[q.size() + i] = v(i);
  return x;
}

void unpack(const Model& model, const State& x, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  for (int i = 0; i < model.nq; ++i) q(i) = x[i];
  for (int i = 0; i < model.nv; ++i) v(i) = x[model.nq + i];
}

// A random configuration: joint angles in [-1, 1] rad, a random unit quaternion for free and ball joints.
Eigen::VectorXd random_configuration(const Model& model, std::mt19937_64& random) {
  Eigen::VectorXd q(model.nq);
  for (int i = 0; i < model.nq; ++i) q(i) = uniform(random, -1.0, 1.0);
  for (const Body& body : model.bodies) {
    if (body.joint_type == JointType::free) q.segment<4>(body.q_index + 3).normalize();
    if (body.joint_type == JointType::ball) q.segment<4>(body.q_index).normalize();
  }
  return q;
}

Eigen::VectorXd random_vector(int size, std::mt19937_64& random) {
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = uniform(random, -2.0, 2.0);
  return v;
}

// A physical pendulum: a sphere of radius 0.02 m, 1 kg, at distance `length` below a hinge about y.
Model pendulum(double length) {
  ModelBuilder builder;
  builder.add_body("bob", "world", JointSpec::revolute("hinge", Vector3::UnitY()),
                   SpatialInertia(1.0, Vector3(0, 0, -length), Matrix3::Identity() * (0.4 * 0.02 * 0.02)));
  return builder.build();
}

Model double_pendulum() {
  ModelBuilder builder;
  builder.add_body("upper", "world", JointSpec::revolute("shoulder", Vector3(0.0, 1.0, 0.2)),
                   solid_box(500.0, Vector3(0.05, 0.05, 0.5)).expressed_in(Transform::from_translation(Vector3(0, 0, -0.25))));
  builder.add_body("lower", "upper",
                   JointSpec::revolute("elbow", Vector3::UnitY(), Transform::from_translation(Vector3(0, 0, -0.5))),
                   solid_box(500.0, Vector3(0.04, 0.04, 0.4)).expressed_in(Transform::from_translation(Vector3(0, 0, -0.2))));
  return builder.build();
}

Model free_body(const Matrix3& inertia) {
  ModelBuilder builder;
  builder.set_gravity(Vector3::Zero());
  builder.add_body("body", "world", JointSpec::free("root"), SpatialInertia(3.0, Vector3::Zero(), inertia));
  return builder.build();
}

std::vector<Model> test_trees() {
  std::vector<Model> trees;
  trees.push_back(double_pendulum());
  trees.push_back(free_body(Vector3(0.2, 0.3, 0.4).asDiagonal()));
  trees.push_back(test::links_like_tree());
  trees.push_back(test::arm_like_tree());
  return trees;
}

}  // namespace

TEST_CASE("simple pendulum: small-angle period within 0.1 %") {
  const double length = 0.8;
  const Model model = pendulum(length);
  Data data(model);
  TreeSystem system(model, data);
  const double amplitude = 0.01;
  State x = pack(Eigen::VectorXd::Constant(1, amplitude), Eigen::VectorXd::Zero(1));
  const double pivot_inertia = 0.4 * 0.02 * 0.02 + length * length;
  const double expected_period = 2.0 * M_PI * std::sqrt(pivot_inertia / (standard_gravity * length));
  // Time the downward zero crossings of the angle over a few periods, interpolating linearly.
  odeint::runge_kutta4<State> stepper;
  const double dt = 1e-4;
  std::vector<double> crossings;
  double t = 0.0;
  while (crossings.size() < 4) {
    const double previous = x[0];
    stepper.do_step(std::ref(system), x, t, dt);
    t += dt;
    if (previous > 0.0 && x[0] <= 0.0) crossings.push_back(t - dt * x[0] / (x[0] - previous));
  }
  const double measured_period = (crossings.back() - crossings.front()) / 3.0;
  CHECK(measured_period == doctest::Approx(expected_period).epsilon(1e-3));
}

TEST_CASE("double pendulum integrated by Boost.Odeint conserves energy to 1e-6 over 10 s") {
  const Model model = double_pendulum();
  Data data(model);
  TreeSystem system(model, data);
  Eigen::VectorXd q(2), v(2);
  q << 1.2, -0.7;
  v << 0.5, 2.0;
  State x = pack(q, v);
  auto energy = [&](const State& state) {
    Eigen::VectorXd qq(2), vv(2);
    unpack(model, state, qq, vv);
    forward_kinematics(model, data, qq, vv);
    return kinetic_energy(model, data) + potential_energy(model, data);
  };
  const double initial = energy(x);
  double worst = 0.0;
  odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_dopri5<State>>(1e-11, 1e-11), std::ref(system), x, 0.0,
                             10.0, 1e-3, [&](const State& state, double) { worst = std::max(worst, std::abs(energy(state) - initial)); });
  const double scale = std::abs(initial) + kinetic_energy(model, data);
  CHECK(worst / scale < 1e-6);
}

TEST_CASE("a free spinning body conserves linear and angular momentum") {
  const Model model = free_body((Matrix3() << 0.2, 0.01, 0.0, 0.01, 0.3, -0.02, 0.0, -0.02, 0.4).finished());
  Data data(model);
  TreeSystem system(model, data);
  Eigen::VectorXd q = neutral_configuration(model);
  q.head<3>() << 0.3, -0.1, 0.5;
  Eigen::VectorXd v(6);
  v << 1.5, -2.0, 3.0, 0.4, 0.1, -0.3;
  forward_kinematics(model, data, q, v);
  const Vector6 initial = spatial_momentum(model, data);
  State x = pack(q, v);
  odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_dopri5<State>>(1e-12, 1e-12), std::ref(system), x, 0.0,
                             10.0, 1e-3);
  unpack(model, x, q, v);
  forward_kinematics(model, data, q, v);
  const Vector6 final_momentum = spatial_momentum(model, data);
  CHECK((final_momentum - initial).norm() / initial.norm() < 1e-8);
}

TEST_CASE("torque-free precession matches the analytic rates") {
  SUBCASE("axisymmetric body: body-frame precession at omega3 (I3 - I1) / I1") {
    const double I1 = 0.3;
    const double I3 = 0.5;
    const Model model = free_body(Vector3(I1, I1, I3).asDiagonal());
    Data data(model);
    TreeSystem system(model, data);
    Eigen::VectorXd v(6);
    const double omega3 = 4.0;
    v << 0.8, 0.0, omega3, 0.0, 0.0, 0.0;
    State x = pack(neutral_configuration(model), v);
    const double duration = 2.0;
    odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_dopri5<State>>(1e-12, 1e-12), std::ref(system), x, 0.0,
                               duration, 1e-3);
    // The transverse body angular velocity rotates at the precession rate; unwrap its angle.
    const double rate = omega3 * (I3 - I1) / I1;
    const double expected_angle = rate * duration;
    const double measured = std::atan2(x[7 + 1], x[7 + 0]);
    const double wrapped = std::remainder(expected_angle, 2.0 * M_PI);
    CHECK(std::abs(std::remainder(measured - wrapped, 2.0 * M_PI)) < 1e-6);
    CHECK(x[7 + 2] == doctest::Approx(omega3).epsilon(1e-10));
  }
  SUBCASE("asymmetric body: wobble about the major axis at omega3 sqrt((I3-I1)(I3-I2)/(I1 I2))") {
    const double I1 = 0.2, I2 = 0.3, I3 = 0.45;
    const Model model = free_body(Vector3(I1, I2, I3).asDiagonal());
    Data data(model);
    TreeSystem system(model, data);
    const double omega3 = 3.0;
    Eigen::VectorXd v(6);
    v << 1e-4, 0.0, omega3, 0.0, 0.0, 0.0;
    State x = pack(neutral_configuration(model), v);
    const double expected_period = 2.0 * M_PI / (omega3 * std::sqrt((I3 - I1) * (I3 - I2) / (I1 * I2)));
    odeint::runge_kutta4<State> stepper;
    const double dt = 1e-4;
    std::vector<double> crossings;
    double t = 0.0;
    while (crossings.size() < 3) {
      const double previous = x[7];
      stepper.do_step(std::ref(system), x, t, dt);
      t += dt;
      if (previous > 0.0 && x[7] <= 0.0) crossings.push_back(t - dt * x[7] / (x[7] - previous));
    }
    CHECK((crossings.back() - crossings.front()) / 2.0 == doctest::Approx(expected_period).epsilon(1e-4));
  }
}

TEST_CASE("the mass matrix is symmetric positive definite and RNEA equals M a + b") {
  std::mt19937_64 random(11);
  for (const Model& model : test_trees()) {
    CAPTURE(model.nv);
    Data data(model);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = random_configuration(model, random);
      const Eigen::VectorXd v = random_vector(model.nv, random);
      const Eigen::VectorXd a = random_vector(model.nv, random);
      forward_kinematics(model, data, q, v);
      const Eigen::MatrixXd M = mass_matrix(model, data);
      CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(M);
      CHECK(eigen.eigenvalues().minCoeff() > 0.0);
      const Eigen::VectorXd b = bias_forces(model, data);
      const Eigen::VectorXd tau = inverse_dynamics(model, data, a);
      CHECK((tau - (M * a + b)).cwiseAbs().maxCoeff() < 1e-10 * (1.0 + tau.cwiseAbs().maxCoeff()));
      // The mass matrix is the Hessian of kinetic energy: T = v' M v / 2.
      CHECK(kinetic_energy(model, data) == doctest::Approx(0.5 * v.dot(M * v)).epsilon(1e-12));
      // The tree-sparse factorisation solves like a dense one.
      factor_mass_matrix(model, data);
      Eigen::VectorXd x = a;
      solve_mass_matrix(model, data, x);
      CHECK((x - M.llt().solve(a)).cwiseAbs().maxCoeff() < 1e-9 * (1.0 + x.cwiseAbs().maxCoeff()));
    }
  }
}

// Every joint type on one tree (free, ball, prismatic, revolute about a tilted axis), under a
// gravity that is not along a world axis: the gravity_forces check's model.
Model mixed_joint_tree() {
  ModelBuilder builder;
  builder.set_gravity(Vector3(1.5, -2.0, -9.0));
  builder.add_body("torso", "world", JointSpec::free("root"), SpatialInertia(4.0, Vector3(0.05, -0.02, 0.1), Vector3(0.3, 0.2, 0.25).asDiagonal()));
  builder.add_body("shoulder", "torso", JointSpec::ball("shoulder_ball", Transform::from_translation(Vector3(0.2, 0.1, 0.3))),
                   SpatialInertia(1.2, Vector3(0.0, 0.0, -0.15), Vector3(0.02, 0.02, 0.01).asDiagonal()));
  builder.add_body("slider", "shoulder", JointSpec::prismatic("slide", Vector3(0.0, 0.6, 0.8), Transform::from_translation(Vector3(0, 0, -0.3))),
                   SpatialInertia(0.7, Vector3(0.04, 0.0, 0.0), Vector3(0.01, 0.01, 0.01).asDiagonal()));
  builder.add_body("forearm", "slider", JointSpec::revolute("elbow", Vector3(1.0, 2.0, -2.0).normalized(), Transform::from_translation(Vector3(0.1, 0, 0))),
                   SpatialInertia(0.9, Vector3(0.12, 0.03, 0.0), Vector3(0.01, 0.03, 0.03).asDiagonal()));
  builder.add_body("tail", "torso", JointSpec::revolute("tail_hinge", Vector3::UnitY(), Transform::from_translation(Vector3(-0.25, 0, 0))),
                   SpatialInertia(0.5, Vector3(-0.1, 0.0, 0.0), Vector3(0.002, 0.004, 0.004).asDiagonal()));
  return builder.build();
}

// The potential energy of the weights (J): minus the sum over the bodies of m g . c.
double potential_energy(const Model& model, Data& data, const Eigen::VectorXd& q) {
  update_poses(model, data, q);
  double energy = 0.0;
  for (int i = 0; i < model.body_count(); ++i) {
    const SpatialInertia& inertia = model.bodies[i].inertia;
    energy -= model.gravity.dot(data.X_world[i].rotation * inertia.first_moment() + inertia.mass() * data.X_world[i].translation);
  }
  return energy;
}

TEST_CASE("a revolute joint about a coordinate axis gets the general product's pose, to the bit") {
  // Each signed coordinate axis, placed by a rotation about that axis (as the arm's joints are),
  // by a general rotation and by none, at angles over several turns: pose_in_parent's shortcut
  // must equal joint_placement * joint_motion exactly (== counts -0 and +0 as equal).
  std::mt19937_64 random(13);
  int checked = 0;
  for (int k = 0; k < 3; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const Vector3 axis = sign * Vector3::Unit(k);
      const Vector3 tilted = Vector3(uniform(random, -1, 1), uniform(random, -1, 1), uniform(random, -1, 1)).normalized();
      for (const Matrix3& placement_rotation :
           {Matrix3(Matrix3::Identity()), rotation_about(axis, uniform(random, -3, 3)), rotation_about(tilted, uniform(random, -3, 3))}) {
        Body body;
        body.joint_type = JointType::revolute;
        body.joint_axis = axis;
        body.joint_placement = {placement_rotation, Vector3(uniform(random, -1, 1), uniform(random, -1, 1), uniform(random, -1, 1))};
        for (int trial = 0; trial < 50; ++trial) {
          const double angle = uniform(random, -20.0, 20.0);
          const Transform general = body.joint_placement * detail::joint_motion(body.joint_type, body.joint_axis, &angle);
          Transform shortcut;
          Matrix3 unused = Matrix3::Identity();
          detail::pose_in_parent(body, &angle, shortcut, unused);
          CHECK(shortcut.rotation == general.rotation);
          CHECK(shortcut.translation == general.translation);
          ++checked;
        }
      }
    }
  }
  CHECK(checked == 900);
}

TEST_CASE("gravity forces are inverse dynamics at rest and the gradient of the weights' potential energy") {
  std::mt19937_64 random(12);
  std::vector<Model> trees = test_trees();
  trees.push_back(mixed_joint_tree());
  for (const Model& model : trees) {
    CAPTURE(model.nv);
    Data data(model);
    Data probe(model);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = random_configuration(model, random);
      forward_kinematics(model, data, q, Eigen::VectorXd::Zero(model.nv));
      const Eigen::VectorXd rnea = bias_forces(model, data);  // Newton-Euler at zero velocity: g(q)
      const Eigen::VectorXd gravity = gravity_forces(model, data);
      const double scale = 1.0 + rnea.cwiseAbs().maxCoeff();
      CHECK((gravity - rnea).cwiseAbs().maxCoeff() < 1e-12 * scale);
      // dV/dq along each dof's velocity direction, by central differences of step 1e-6 (error
      // about 1e-12 of the curvature, and 1e-10 from rounding the energy).
      const double step = 1e-6;
      Eigen::VectorXd ahead(model.nq);
      Eigen::VectorXd behind(model.nq);
      for (int dof = 0; dof < model.nv; ++dof) {
        const Eigen::VectorXd direction = Eigen::VectorXd::Unit(model.nv, dof);
        integrate_configuration(model, q, direction, step, ahead);
        integrate_configuration(model, q, direction, -step, behind);
        const double slope = (potential_energy(model, probe, ahead) - potential_energy(model, probe, behind)) / (2.0 * step);
        CHECK(gravity(dof) == doctest::Approx(slope).epsilon(1e-7).scale(scale));
      }
    }
  }
}

TEST_CASE("S = A L^-1 D^-1/2 gives S S^T = A M^-1 A^T, the same to the bit whether A is stored by rows or by columns") {
  std::mt19937_64 random(12);
  for (const Model& model : test_trees()) {
    CAPTURE(model.nv);
    Data data(model);
    forward_kinematics(model, data, random_configuration(model, random), random_vector(model.nv, random));
    const Eigen::MatrixXd M = mass_matrix(model, data);
    factor_mass_matrix(model, data);
    // Rows like a contact's: nonzero on one dof and its ancestors, zero elsewhere, and one dense row.
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, model.nv);
    for (int r = 0; r < 3; ++r) {
      const int deepest = model.nv - 1 - r * (model.nv / 3);
      A(r, deepest) = random_vector(1, random)(0);
      for (const int ancestor : model.ancestors_of_dof(deepest)) A(r, ancestor) = random_vector(1, random)(0);
    }
    A.row(3) = random_vector(model.nv, random).transpose();
    Eigen::MatrixXd by_columns = A;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> by_rows = A;
    scale_by_inverse_mass_factor(model, data, by_columns);
    scale_by_inverse_mass_factor(model, data, by_rows);
    CHECK((by_columns - Eigen::MatrixXd(by_rows)).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::MatrixXd expected = A * M.llt().solve(A.transpose());
    CHECK((by_columns * by_columns.transpose() - expected).cwiseAbs().maxCoeff() < 1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("each dof's ancestor list is its dof_parent chain, and Data refuses a model without the lists") {
  for (const Model& model : test_trees()) {
    CAPTURE(model.nv);
    REQUIRE(model.dof_ancestor_offsets.size() == static_cast<std::size_t>(model.nv) + 1);
    for (int k = 0; k < model.nv; ++k) {
      std::vector<int> chain;
      for (int a = model.dof_parent[k]; a != -1; a = model.dof_parent[a]) chain.push_back(a);
      const std::span<const int> listed = model.ancestors_of_dof(k);
      CHECK(std::vector<int>(listed.begin(), listed.end()) == chain);
    }
    Model stripped = model;
    stripped.dof_ancestors.clear();
    stripped.dof_ancestor_offsets.clear();
    CHECK_THROWS_WITH_AS(Data{stripped}, doctest::Contains("dof_ancestors"), std::invalid_argument);
  }
}

TEST_CASE("forward dynamics inverts inverse dynamics") {
  std::mt19937_64 random(12);
  for (const Model& model : test_trees()) {
    CAPTURE(model.nv);
    Data data(model);
    const Eigen::VectorXd q = random_configuration(model, random);
    const Eigen::VectorXd v = random_vector(model.nv, random);
    const Eigen::VectorXd tau = random_vector(model.nv, random);
    const Eigen::VectorXd qdd = forward_dynamics(model, data, q, v, tau);
    const Eigen::VectorXd recovered = inverse_dynamics(model, data, qdd) + (-passive_forces(model, data));
    CHECK((recovered - tau).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("Jacobians match finite differences of point positions") {
  std::mt19937_64 random(13);
  for (const Model& model : test_trees()) {
    CAPTURE(model.nv);
    Data data(model);
    const Eigen::VectorXd q = random_configuration(model, random);
    const Eigen::VectorXd v = random_vector(model.nv, random);
    const int body = model.body_count() - 1;
    const Vector3 point(0.03, -0.02, 0.05);
    forward_kinematics(model, data, q, v);
    Eigen::MatrixXd J(6, model.nv);
    frame_jacobian(model, data, body, point, J);
    Eigen::MatrixXd J_point(3, model.nv);
    point_jacobian(model, data, body, point, J_point);
    CHECK((J.bottomRows<3>() - J_point).cwiseAbs().maxCoeff() < 1e-14);
    CHECK(((J_point * v) - point_velocity(model, data, body, point)).norm() < 1e-12);
    CHECK(((J.topRows<3>() * v) - angular_velocity_world(model, data, body)).norm() < 1e-12);
    // Central differences along v: (p(q + h v) - p(q - h v)) / 2h.
    const double h = 1e-6;
    Eigen::VectorXd q_plus(model.nq), q_minus(model.nq);
    integrate_configuration(model, q, v, h, q_plus);
    integrate_configuration(model, q, v, -h, q_minus);
    Data shifted(model);
    update_poses(model, shifted, q_plus);
    const Vector3 p_plus = point_position(model, shifted, body, point);
    const Matrix3 R_plus = shifted.X_world[body].rotation;
    update_poses(model, shifted, q_minus);
    const Vector3 p_minus = point_position(model, shifted, body, point);
    const Matrix3 R_minus = shifted.X_world[body].rotation;
    CHECK(((p_plus - p_minus) / (2 * h) - J_point * v).norm() < 1e-7);
    const Matrix3 rotation_rate = (R_plus - R_minus) / (2 * h) * data.X_world[body].rotation.transpose();
    const Vector3 omega_fd(rotation_rate(2, 1), rotation_rate(0, 2), rotation_rate(1, 0));
    CHECK((omega_fd - J.topRows<3>() * v).norm() < 1e-7);
  }
}

TEST_CASE("configuration integration keeps quaternions unit and matches configuration_rate") {
  const Model model = test::links_like_tree();
  std::mt19937_64 random(14);
  Eigen::VectorXd q = random_configuration(model, random);
  const Eigen::VectorXd v = random_vector(model.nv, random);
  Eigen::VectorXd rate(model.nq);
  configuration_rate(model, q, v, rate);
  Eigen::VectorXd q_next(model.nq);
  const double h = 1e-7;
  integrate_configuration(model, q, v, h, q_next);
  CHECK(((q_next - q) / h - rate).cwiseAbs().maxCoeff() < 1e-5);
  for (int step = 0; step < 1000; ++step) integrate_configuration(model, q, v, 0.01, q);
  CHECK(q.segment<4>(3).norm() == doctest::Approx(1.0).epsilon(1e-14));
}

TEST_CASE("prismatic joint under gravity and armature match Newton's second law") {
  ModelBuilder builder;
  builder.add_body("slider", "world", JointSpec::prismatic("rail", Vector3(1.0, 0.0, -1.0)), solid_sphere(1000.0, 0.05));
  builder.add_body("wheel", "world", JointSpec::revolute("axle", Vector3::UnitZ()).with_damping(0.0, 0.3),
                   SpatialInertia(2.0, Vector3::Zero(), Vector3(0.1, 0.1, 0.2).asDiagonal()));
  const Model model = builder.build();
  Data data(model);
  Eigen::VectorXd tau(2);
  tau << 0.0, 1.0;
  const Eigen::VectorXd qdd = forward_dynamics(model, data, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2), tau);
  CHECK(qdd(0) == doctest::Approx(standard_gravity / std::sqrt(2.0)));
  CHECK(qdd(1) == doctest::Approx(1.0 / (0.2 + 0.3)));
}

TEST_CASE("joint damping dissipates at the rate -d qdot^2") {
  ModelBuilder builder;
  builder.set_gravity(Vector3::Zero());
  builder.add_body("wheel", "world", JointSpec::revolute("axle", Vector3::UnitZ()).with_damping(0.05),
                   SpatialInertia(2.0, Vector3::Zero(), Vector3(0.1, 0.1, 0.2).asDiagonal()));
  const Model model = builder.build();
  Data data(model);
  const Eigen::VectorXd qdd = forward_dynamics(model, data, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 3.0),
                                               Eigen::VectorXd::Zero(1));
  CHECK(qdd(0) == doctest::Approx(-0.05 * 3.0 / 0.2));
}

TEST_CASE("the 18-DoF and 11-DoF trees have the reference sizes and masses") {
  const Model links = test::links_like_tree();
  CHECK(links.nq == 19);
  CHECK(links.nv == 18);
  CHECK(links.total_mass() == doctest::Approx(3.8));
  const Model arm = test::arm_like_tree();
  CHECK(arm.nq == 11);
  CHECK(arm.nv == 11);
  CHECK(arm.bodies[arm.body_index("link3")].parent == arm.body_index("link2"));
}

TEST_CASE("kinematics, mass matrix, bias forces and forward dynamics allocate nothing") {
  for (const Model& model : test_trees()) {
    Data data(model);
    std::mt19937_64 random(15);
    const Eigen::VectorXd q = random_configuration(model, random);
    const Eigen::VectorXd v = random_vector(model.nv, random);
    const Eigen::VectorXd tau = random_vector(model.nv, random);
    Eigen::MatrixXd J(6, model.nv);
    Eigen::VectorXd q_next(model.nq);
    const test::AllocationCounter allocations;
    forward_kinematics(model, data, q, v);
    mass_matrix(model, data);
    factor_mass_matrix(model, data);
    bias_forces(model, data);
    inverse_dynamics(model, data, tau);
    forward_dynamics(model, data, q, v, tau);
    frame_jacobian(model, data, model.body_count() - 1, Vector3::Zero(), J);
    integrate_configuration(model, q, v, 1e-3, q_next);
    CHECK(allocations.count() == 0);
  }
}

TEST_CASE("the allocation counter sees Eigen and standard allocations") {
  const test::AllocationCounter allocations;
  Eigen::VectorXd grown(1);
  grown.resize(100);
  std::vector<int> list(10);
  CHECK(allocations.count() >= 2);
}

TEST_CASE("bad models and arguments throw with the body, joint or argument named") {
  const SpatialInertia unit(1.0, Vector3::Zero(), Matrix3::Identity() * 0.01);
  SUBCASE("a parent that does not exist") {
    ModelBuilder builder;
    builder.add_body("leg", "hip", JointSpec::revolute("knee", Vector3::UnitY()), unit);
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("body 'leg' names the parent 'hip'"), std::invalid_argument);
  }
  SUBCASE("a cycle") {
    ModelBuilder builder;
    builder.add_body("a", "b", JointSpec::revolute("ja", Vector3::UnitY()), unit);
    builder.add_body("b", "a", JointSpec::revolute("jb", Vector3::UnitY()), unit);
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("cycle"), std::invalid_argument);
  }
  SUBCASE("zero mass") {
    ModelBuilder builder;
    builder.add_body("ghost", "world", JointSpec::revolute("j", Vector3::UnitY()), SpatialInertia(0.0, Vector3::Zero(), Matrix3::Identity()));
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("body 'ghost': mass must be positive"), std::invalid_argument);
  }
  SUBCASE("negative mass") {
    ModelBuilder builder;
    builder.add_body("ghost", "world", JointSpec::revolute("j", Vector3::UnitY()), SpatialInertia(-2.0, Vector3::Zero(), Matrix3::Identity()));
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("-2"), std::invalid_argument);
  }
  SUBCASE("an inertia that breaks the triangle inequality") {
    ModelBuilder builder;
    builder.add_body("rod", "world", JointSpec::revolute("j", Vector3::UnitY()), SpatialInertia(1.0, Vector3::Zero(), Vector3(0.1, 0.1, 0.3).asDiagonal()));
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("body 'rod'"), std::invalid_argument);
  }
  SUBCASE("an inertia that is not positive definite") {
    ModelBuilder builder;
    builder.add_body("rod", "world", JointSpec::revolute("j", Vector3::UnitY()), SpatialInertia(1.0, Vector3::Zero(), Vector3(0.1, 0.1, -0.01).asDiagonal()));
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("not positive definite"), std::invalid_argument);
  }
  SUBCASE("a zero joint axis") {
    ModelBuilder builder;
    builder.add_body("leg", "world", JointSpec::revolute("knee", Vector3::Zero()), unit);
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("joint 'knee' has a zero or non-finite axis"), std::invalid_argument);
  }
  SUBCASE("duplicate names and inverted limits") {
    ModelBuilder builder;
    builder.add_body("leg", "world", JointSpec::revolute("knee", Vector3::UnitY()), unit);
    builder.add_body("leg", "world", JointSpec::revolute("hip", Vector3::UnitY()), unit);
    CHECK_THROWS_WITH_AS(builder.build(), doctest::Contains("body 'leg' is defined twice"), std::invalid_argument);
    ModelBuilder limits;
    limits.add_body("leg", "world", JointSpec::revolute("knee", Vector3::UnitY()).with_limits(1.0, -1.0), unit);
    CHECK_THROWS_WITH_AS(limits.build(), doctest::Contains("joint 'knee' has limits [1, -1]"), std::invalid_argument);
  }
  SUBCASE("q or v of the wrong size") {
    const Model model = test::links_like_tree();
    Data data(model);
    CHECK_THROWS_WITH_AS(forward_kinematics(model, data, Eigen::VectorXd::Zero(17), Eigen::VectorXd::Zero(18)),
                         doctest::Contains("q has size 17, the model expects 19"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(forward_kinematics(model, data, neutral_configuration(model), Eigen::VectorXd::Zero(12)),
                         doctest::Contains("v has size 12, the model expects 18"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(model.body_index("tail"), doctest::Contains("no body named 'tail'"), std::out_of_range);
  }
}

TEST_CASE("bodies may be added child first and the model orders parents first") {
  ModelBuilder builder;
  const SpatialInertia unit(1.0, Vector3::Zero(), Matrix3::Identity() * 0.01);
  builder.add_body("hand", "arm", JointSpec::revolute("wrist", Vector3::UnitX()), unit);
  builder.add_body("arm", "world", JointSpec::revolute("shoulder", Vector3::UnitY()), unit);
  const Model model = builder.build();
  CHECK(model.bodies[0].name == "arm");
  CHECK(model.bodies[1].name == "hand");
  CHECK(model.bodies[1].parent == 0);
  CHECK(model.dof_parent[1] == 0);
}

}  // namespace test_multibody
