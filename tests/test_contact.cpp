// The contact engine: the validation scenes of issue 3 against closed forms (see
// fixtures/contact_scenes.hpp), the friction cone, the contact solvers on contact problems,
// events, continuous collision, Boost.Odeint compatibility, failure statuses and allocation.

#include "allocation_counter.hpp"
#include "fixtures/contact_scenes.hpp"

#include <partrace/contact/contact_solvers.hpp>
#include <partrace/contact/friction_cone.hpp>
#include <partrace/sim/time_stepper.hpp>

#include <boost/numeric/odeint/integrate/integrate_const.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace test_contact {

using namespace partrace;
using namespace partrace::test;

namespace {

// A 0.2 x 0.15 x 0.1 m box of 500 kg/m^3 over the ground (mu 0.5), placed by the test.
World box_on_ground() {
  SceneBuilder scene;
  const Vector3 size(0.2, 0.15, 0.1);
  scene.free_body("box", solid_box(500.0, size), geometry::Box::from_size(size), material(0.5));
  scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.5));
  return scene.build();
}

void check_scene(const SceneResult& result) {
  CAPTURE(result.scene);
  CAPTURE(result.measured);
  CAPTURE(result.expected);
  CHECK(std::isfinite(result.measured));
  CHECK(result.error() <= result.tolerance);
}

// For a scene whose closed form the engine meets to rounding: the scene's own (documented,
// accuracy-report) tolerance, and `bound`, about a hundred times the error measured, so that a
// regression far inside the documented tolerance still fails.
void check_scene_to_rounding(const SceneResult& result, double bound) {
  check_scene(result);
  CHECK(result.error() <= bound);
}

}  // namespace

TEST_CASE("scene 1: a box at rest on a plane for 10 s neither sinks, drifts nor moves") {
  for (const SceneResult& result : box_at_rest()) check_scene(result);
}

TEST_CASE("scene 2: a block sliding at 2 m/s with mu = 0.3 stops after v^2 / (2 mu g) within 1 %") {
  check_scene(sliding_block());
}

TEST_CASE("scene 3: a block on an incline sticks below the friction angle and slides at g (sin - mu cos) above it") {
  check_scene(block_on_incline(0.2, 0.5));  // tan 0.2 = 0.20 < 0.5: sticks
  check_scene_to_rounding(block_on_incline(0.5, 0.3), 1e-12);  // tan 0.5 = 0.55 > 0.3: slides (measured 4e-15)
}

TEST_CASE("isotropic friction: a block slides straight downhill at g (sin - mu cos) whatever the heading of the incline and the block, "
          "to 1e-10") {
  const double headings[] = {0.0, 0.3, 0.785, 1.1, 1.9, 2.6, 3.7, 5.1};
  int k = 0;
  for (const auto& [tilt, friction] : {std::pair{0.4, 0.3}, std::pair{0.6, 0.3}, std::pair{0.9, 0.6}}) {
    for (const double heading : headings) {
      // Measured: acceleration to 4e-15 relative, sideways drift to 2.4e-13 of the downhill speed.
      for (const SceneResult& result : turned_incline(tilt, friction, heading, 0.37 * k++)) check_scene_to_rounding(result, 1e-10);
    }
  }
}

TEST_CASE("a sliding block's solves are each one active-set solve on its sliding modes, and it slows at mu g") {
  // The box of box_on_ground (mu 0.5) thrown at 2 m/s along a heading off the world axes: each of
  // its four corners slides, its friction on the edge of its polygon opposite the slip (the
  // tangents turn with the slip), and the active-set solve from the warm start answers every step
  // with those modes (solve_sliding_modes: four normal impulses and one unknown along each edge),
  // so no sweep runs after the landing. While it slides its speed falls by mu g per second.
  const World world = box_on_ground();
  State x = State::neutral(world.model());
  const double heading = 0.7;
  place_free_body(world.model(), x, 0, Vector3(0, 0, 0.05), Quaternion::Identity(),
                  spatial(Vector3::Zero(), Vector3(2.0 * std::cos(heading), 2.0 * std::sin(heading), 0.0)));
  TimeStepper<> stepper(world);
  Unactuated passive;
  const double dt = 1e-3;
  for (int k = 0; k < 20; ++k) REQUIRE(stepper.step(passive, x, k * dt, dt) == StepStatus::ok);
  const StepperStatistics landed = stepper.statistics();
  const double speed_before = x.v.tail<3>().head<2>().norm();
  const int steps = 200;
  for (int k = 0; k < steps; ++k) REQUIRE(stepper.step(passive, x, 0.02 + k * dt, dt) == StepStatus::ok);
  const double speed_after = x.v.tail<3>().head<2>().norm();
  CHECK(stepper.contact_problem().contact_count() == 4);
  CHECK(stepper.statistics().solver_iterations == landed.solver_iterations);
  CHECK(stepper.statistics().solver_fallbacks == landed.solver_fallbacks);
  CHECK(stepper.statistics().contact_solves - landed.contact_solves >= steps);
  CHECK((speed_before - speed_after) / (steps * dt) == doctest::Approx(0.5 * standard_gravity).epsilon(1e-9));
}

TEST_CASE("isotropic friction: a block thrown on a plane stops after v^2 / (2 mu g) on its line whatever its heading") {
  int k = 0;
  for (const double heading : {0.0, 0.4, 0.785, 1.3, 2.2, 3.0, 4.4}) {
    // The stopping distance carries the time step's error (1.5e-3 relative); the sideways drift is at
    // rounding (1.6e-13 of the distance).
    for (const SceneResult& result : sliding_block_heading(heading, 0.53 * k++)) {
      if (result.scene.find("sideways") != std::string::npos) {
        check_scene_to_rounding(result, 1e-10);
      } else {
        check_scene(result);
      }
    }
  }
}

TEST_CASE("local regularisation: a 1000 kg box beside a 1 mg pebble and a needle-like bar sinks no more than 1e-4 m") {
  for (const SceneResult& result : mass_ratio_rest()) check_scene(result);
}

TEST_CASE("the regularisation scale lies between a third of a block's smallest eigenvalue and that eigenvalue") {
  // Blocks Q diag(l) Q^T with eigenvalues spread over eight decades, coinciding in pairs and all
  // three, and one zero; Q from the QR of a fixed pseudo-random matrix per case.
  const std::array<Eigen::Vector3d, 7> spectra = {Eigen::Vector3d(1.0, 2.0, 3.0),     Eigen::Vector3d(1e-4, 1.0, 1e4),
                                                  Eigen::Vector3d(2.0, 2.0, 5.0),     Eigen::Vector3d(0.5, 7.0, 7.0),
                                                  Eigen::Vector3d(3.0, 3.0, 3.0),     Eigen::Vector3d(1e-4, 1e-4, 1e4),
                                                  Eigen::Vector3d(0.0, 1.0, 2.0)};
  std::uint64_t seed = 12345;
  const auto uniform = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  for (const Eigen::Vector3d& spectrum : spectra) {
    Eigen::Matrix3d random;
    for (int i = 0; i < 9; ++i) random(i) = uniform();
    const Eigen::Matrix3d Q = random.householderQr().householderQ();
    const Eigen::Matrix3d block = Q * spectrum.asDiagonal() * Q.transpose();
    const double smallest = spectrum.minCoeff();
    const double measure = contact::smallest_eigenvalue_measure(block);
    CAPTURE(spectrum.transpose());
    CAPTURE(measure);
    // Rounding: the determinant of a block of largest eigenvalue L carries an error of about 1e-16 L^3.
    const double rounding = 1e-12 * spectrum.maxCoeff();
    CHECK(measure >= smallest / 3.0 - rounding);
    CHECK(measure <= smallest + rounding);
  }
  // Three equal eigenvalues give exactly a third; a zero block gives zero.
  CHECK(contact::smallest_eigenvalue_measure(2.0 * Eigen::Matrix3d::Identity()) == doctest::Approx(2.0 / 3.0).epsilon(1e-15));
  CHECK(contact::smallest_eigenvalue_measure(Eigen::Matrix3d::Zero()) == 0.0);
}

TEST_CASE("scene 4: a sphere rolls down an incline at 5/7 g sin(theta), to 3e-8 relative") {
  check_scene_to_rounding(rolling_sphere(0.2), 3e-8);  // measured 2.75e-10
}

TEST_CASE("scene 5: a ball with restitution e bounces to e^2 of its height and with e = 0 stays down") {
  for (const SceneResult& result : bouncing_ball_apex(0.7)) check_scene(result);
  for (const SceneResult& result : bouncing_ball_apex(0.0)) check_scene(result);
}

TEST_CASE("scene 6: a 1 cm pellet at 50 m/s never tunnels through a 2 mm plate and first touches on time") {
  for (const SceneResult& result : tunnelling()) check_scene(result);
}

TEST_CASE("scene 7: a stack of four boxes stays standing for 5 s") {
  check_scene(box_stack());
}

TEST_CASE("scene 8: a sphere squeezed between position-controlled pads is lifted 10 cm without slipping") {
  for (const SceneResult& result : squeeze_lift()) check_scene(result);
}

TEST_CASE("scene 9: a disk rolling on its edge keeps rolling for 2 s without slip or bounce") {
  for (const SceneResult& result : rolling_disk()) check_scene(result);
}

TEST_CASE("scene 10: a bouncing ball's begin and end events come at the analytic impact times") {
  for (const SceneResult& result : bouncing_ball_events()) check_scene(result);
}

TEST_CASE("the friction polygon projection keeps inner points and projects outer ones onto the boundary") {
  const Eigen::Vector2d inside(0.2, 0.1);
  CHECK(contact::project_onto_friction_polygon(inside, 1.0, 4).isApprox(inside));
  // The 4-edge polygon of radius 1 is the diamond |x| + |y| <= 1.
  const Eigen::Vector2d outside(2.0, 0.0);
  CHECK(contact::project_onto_friction_polygon(outside, 1.0, 4).isApprox(Eigen::Vector2d(1.0, 0.0)));
  const Eigen::Vector2d diagonal(1.0, 1.0);
  CHECK(contact::project_onto_friction_polygon(diagonal, 1.0, 4).isApprox(Eigen::Vector2d(0.5, 0.5)));
  for (int edges : {4, 6, 8, 16}) {
    const Eigen::Vector2d projected = contact::project_onto_friction_polygon(Eigen::Vector2d(3.0, -2.0), 0.5, edges);
    CHECK(projected.norm() <= 0.5 + 1e-12);
    CHECK(projected.norm() >= 0.5 * std::cos(M_PI / edges) - 1e-12);
  }
  CHECK(contact::project_onto_friction_polygon(Eigen::Vector2d(1.0, 1.0), 0.0, 4).norm() == 0.0);
  Vector3 t1, t2;
  const Vector3 normal = Vector3(0.3, -0.4, 0.8).normalized();
  contact::tangent_basis(normal, t1, t2);
  CHECK(std::abs(t1.dot(normal)) < 1e-15);
  CHECK(std::abs(t2.dot(normal)) < 1e-15);
  CHECK(t1.cross(t2).isApprox(normal, 1e-14));
}

TEST_CASE("the Delassus operator of a one-tree problem is J M^-1 J^T plus the regularisation") {
  // A box tilted onto one edge and spinning, so that its rows couple through every dof.
  const World world = box_on_ground();
  State x = State::neutral(world.model());
  place_free_body(world.model(), x, 0, Vector3(0, 0, 0.07), Quaternion(Eigen::AngleAxisd(0.3, Vector3(1.0, 0.4, 0.0).normalized())));
  x.v << 0.4, -0.2, 1.1, 0.05, 0.0, -0.1;
  TimeStepper<> stepper(world);
  Unactuated passive;
  const double dt = 1e-3;
  const contact::ContactProblem& problem = stepper.contact_problem();
  int step = 0;
  for (; step < 500 && problem.contact_count() < 2; ++step) REQUIRE(stepper.step(passive, x, step * dt, dt) == StepStatus::ok);
  REQUIRE(problem.contact_count() >= 2);
  const Eigen::MatrixXd J = problem.jacobian();
  const Eigen::MatrixXd dense = J * stepper.data().mass_matrix.ldlt().solve(J.transpose());
  Eigen::MatrixXd formed = problem.delassus();
  formed.diagonal() -= problem.regularization();
  CHECK((formed - dense).cwiseAbs().maxCoeff() <= 1e-12 * dense.cwiseAbs().maxCoeff());
}

TEST_CASE("Lemke and PGS contact solvers agree on a resting box, and their impulses balance gravity") {
  const World world = box_on_ground();
  const double dt = 1e-3;
  auto normal_impulse = [&](auto& stepper) {
    State x = State::neutral(world.model());
    place_free_body(world.model(), x, 0, Vector3(0, 0, 0.05));
    Unactuated passive;
    for (int i = 0; i < 20; ++i) REQUIRE(stepper.step(passive, x, i * dt, dt) == StepStatus::ok);
    const contact::ContactProblem& problem = stepper.contact_problem();
    double total = 0.0;
    for (int c = 0; c < problem.contact_count(); ++c) total += problem.impulse()(problem.normal_row(c));
    return total;
  };
  TimeStepper<contact::LemkeContactSolver> lemke(world);
  TimeStepper<contact::PgsContactSolver> pgs(world);
  const double weight_impulse = world.model().total_mass() * standard_gravity * dt;
  CHECK(normal_impulse(lemke) == doctest::Approx(weight_impulse).epsilon(1e-6));
  CHECK(normal_impulse(pgs) == doctest::Approx(weight_impulse).epsilon(1e-5));
}

TEST_CASE("the fast solver answers a resting stack as Lemke does, from its warm start without a sweep") {
  SceneBuilder scene;
  const Vector3 size(0.1, 0.1, 0.1);
  for (int i = 0; i < 3; ++i) scene.free_body("box" + std::to_string(i), solid_box(500.0, size), geometry::Box::from_size(size), material(0.6));
  scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.6));
  const World world = scene.build();
  const double dt = 1e-3;
  const auto settle = [&](auto& stepper, int steps) {
    State x = State::neutral(world.model());
    for (int i = 0; i < 3; ++i) place_free_body(world.model(), x, i, Vector3(0.002 * i, -0.001 * i, 0.05 + 0.1 * i + 1e-4 * i));
    Unactuated passive;
    for (int k = 0; k < steps; ++k) REQUIRE(stepper.step(passive, x, k * dt, dt) == StepStatus::ok);
    return x;
  };
  TimeStepper<contact::ReferenceContactSolver> reference(world);
  TimeStepper<> fast(world);
  const State by_lemke = settle(reference, 500);
  const State by_default = settle(fast, 500);
  // Both reach the same rest, to well within the stack's own settling (boxes dropped by 0.1 mm).
  CHECK((by_lemke.q - by_default.q).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(by_default.v.cwiseAbs().maxCoeff() < 1e-6);
  // Once at rest every solve is the stick solve from the warm start: no sweep, no fallback.
  const StepperStatistics settled = fast.statistics();
  State x = by_default;
  Unactuated passive;
  for (int k = 0; k < 200; ++k) REQUIRE(fast.step(passive, x, 0.5 + k * dt, dt) == StepStatus::ok);
  CHECK(fast.statistics().solver_iterations == settled.solver_iterations);
  CHECK(fast.statistics().solver_fallbacks == settled.solver_fallbacks);
  CHECK(fast.statistics().contact_solves - settled.contact_solves >= 200);
}

TEST_CASE("a resting stack's active-set answer is exact: G x + b = 0 on every held row") {
  // The four-box stack of scene 7 (24 dofs, four corners on each face): at rest every loaded
  // contact sticks, and the fast solver answers from its warm start with the active-set solve,
  // whose answer must be the held rows' exact solution, checked on the problem's own G and b.
  const FourBoxStack stack = four_box_stack();
  TimeStepper<> stepper(stack.world);
  State x = stack.start;
  Unactuated passive;
  const double dt = 1e-3;
  for (int k = 0; k < 300; ++k) REQUIRE(stepper.step(passive, x, k * dt, dt) == StepStatus::ok);
  double worst = 0.0;
  int fewest_held = stepper.contact_problem().row_capacity();
  for (int k = 0; k < 50; ++k) {
    REQUIRE(stepper.step(passive, x, 0.3 + k * dt, dt) == StepStatus::ok);
    const HeldRowsError error = held_rows_error(stepper.contact_problem());
    REQUIRE_FALSE(error.sliding);
    worst = std::max(worst, error.worst);
    fewest_held = std::min(fewest_held, error.held);
  }
  CHECK(fewest_held >= 2 * stack.world.model().nv);
  CHECK(worst <= 1e-13);
  CHECK(stepper.statistics().solver_fallbacks == 0);
}

namespace {
// Two-box stacks of 0.1 m cubes on the ground (mu 0.6), one per entry of `x_positions` (m), the
// upper box of each dropped from 0.1 mm and a little off centre.
struct Stacks {
  World world;
  State start;
};
Stacks two_box_stacks(std::initializer_list<double> x_positions) {
  SceneBuilder scene;
  const Vector3 size(0.1, 0.1, 0.1);
  int count = 0;
  for (std::size_t s = 0; s < x_positions.size(); ++s) {
    for (int i = 0; i < 2; ++i) scene.free_body("box" + std::to_string(count++), solid_box(500.0, size), geometry::Box::from_size(size), material(0.6));
  }
  scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.6));
  Stacks stacks{scene.build(), {}};
  stacks.start = State::neutral(stacks.world.model());
  int body = 0;
  for (const double x : x_positions) {
    place_free_body(stacks.world.model(), stacks.start, body++, Vector3(x, 0.0, 0.05));
    place_free_body(stacks.world.model(), stacks.start, body++, Vector3(x + 0.003, -0.002, 0.1501));
  }
  return stacks;
}
}  // namespace

TEST_CASE("contact islands: two stacks apart are two islands, each solved as if alone, as Lemke solves them together") {
  const double dt = 1e-3;
  const auto run = [&](auto& stepper, State x, int steps) {
    Unactuated passive;
    for (int k = 0; k < steps; ++k) REQUIRE(stepper.step(passive, x, k * dt, dt) == StepStatus::ok);
    return x;
  };
  const Stacks both = two_box_stacks({0.0, 1.0});
  const Stacks alone = two_box_stacks({0.0});
  TimeStepper<> island_solver(both.world);
  TimeStepper<contact::ReferenceContactSolver> whole_problem(both.world);
  TimeStepper<> single(alone.world);
  const State by_islands = run(island_solver, both.start, 300);
  // The ground joins nothing: each stack's two boxes are one island.
  CHECK(island_solver.contact_problem().island_count() == 2);
  CHECK(island_solver.contact_problem().contact_count() >= 16);
  // Lemke on the whole problem reaches the same rest (as the resting-stack test above).
  const State by_lemke = run(whole_problem, both.start, 300);
  CHECK((by_lemke.q - by_islands.q).cwiseAbs().maxCoeff() < 1e-9);
  // G, formed tree by tree, is J M^-1 J^T (from a dense factorisation of M, independently) plus
  // the regularisation on its diagonal (measured: 5e-16 of its largest entry apart), at every
  // step of a fresh run: the upper boxes land, so rows change hands between trees and islands,
  // and J and G are cleared only where the last step wrote them. A stale entry of J outside its
  // row's trees, or of G outside its islands' blocks, would show here.
  TimeStepper<> checked(both.world);
  State x_checked = both.start;
  Unactuated passive_checked;
  double worst = 0.0;
  int most_rows = 0;
  for (int k = 0; k < 300; ++k) {
    REQUIRE(checked.step(passive_checked, x_checked, k * dt, dt) == StepStatus::ok);
    const contact::ContactProblem& problem = checked.contact_problem();
    if (problem.row_count() == 0) continue;
    const Eigen::MatrixXd J = problem.jacobian();
    const Eigen::MatrixXd dense = J * checked.data().mass_matrix.ldlt().solve(J.transpose());
    Eigen::MatrixXd formed = problem.delassus();
    formed.diagonal() -= problem.regularization();
    worst = std::max(worst, (formed - dense).cwiseAbs().maxCoeff() / dense.cwiseAbs().maxCoeff());
    most_rows = std::max(most_rows, problem.row_count());
  }
  CHECK(worst <= 1e-12);
  CHECK(most_rows >= 48);  // both stacks' contacts were in play
  // The first stack moves as it does with no second stack: G's blocks are formed and solved
  // apart, so at most rounding differs.
  const State by_itself = run(single, alone.start, 300);
  CHECK((by_itself.q - by_islands.q.head(alone.world.model().nq)).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((by_itself.v - by_islands.v.head(alone.world.model().nv)).cwiseAbs().maxCoeff() < 1e-10);
  // Island by island, a step still allocates nothing.
  State x = by_islands;
  Unactuated passive;
  const AllocationCounter allocations;
  for (int k = 0; k < 50; ++k) REQUIRE(island_solver.step(passive, x, 0.3 + k * dt, dt) == StepStatus::ok);
  CHECK(allocations.count() == 0);
}

TEST_CASE("a Lemke stage sized for fewer contacts than a problem has refuses it as too_large, and the full one solves it") {
  const Stacks stacks = two_box_stacks({0.0, 1.0});
  TimeStepper<contact::ReferenceContactSolver> stepper(stacks.world);
  State x = stacks.start;
  Unactuated passive;
  for (int k = 0; k < 100; ++k) REQUIRE(stepper.step(passive, x, k * 1e-3, 1e-3) == StepStatus::ok);
  contact::ContactProblem problem = stepper.contact_problem();
  REQUIRE(problem.active_contact_count() > contact::SmallLemkeContactSolver::most_contacts);
  contact::SmallLemkeContactSolver small(problem);
  const contact::ContactSolveReport refused = small.solve(problem);
  CHECK_FALSE(refused.solved);
  REQUIRE(refused.attempt_count == 1);
  CHECK(refused.attempts[0].status == contact::LcpStatus::too_large);
  CHECK(refused.describe().find("lemke: too_large") != std::string::npos);
  contact::LemkeContactSolver full(problem);
  CHECK(full.solve(problem).solved);
  CHECK_THROWS_WITH_AS(contact::LemkeContactSolver(problem, 1e-6, 0), "LemkeContactSolver: max_contacts = 0; need >= 1", std::invalid_argument);
}

namespace {
// A contact solver whose answers never pass their check, to exercise the fallback and failure paths.
struct RejectingSolver {
  explicit RejectingSolver(const contact::ContactProblem&) {}
  contact::ContactSolveReport solve(contact::ContactProblem&) { return {false, 1.0, 1, false}; }
};
}  // namespace

TEST_CASE("a rejected contact solve falls back and is counted, and with no fallback the step fails") {
  const World world = box_on_ground();
  Unactuated passive;
  TimeStepper<contact::FallbackContactSolver<RejectingSolver, contact::LemkeContactSolver>> falling_back(world);
  State x = State::neutral(world.model());
  place_free_body(world.model(), x, 0, Vector3(0, 0, 0.05));
  for (int i = 0; i < 100; ++i) REQUIRE(falling_back.step(passive, x, i * 1e-3, 1e-3) == StepStatus::ok);
  CHECK(falling_back.statistics().solver_fallbacks == falling_back.statistics().contact_solves);
  CHECK(falling_back.statistics().contact_solves >= 100);
  CHECK(std::abs(x.q(2) - 0.05) < 1e-4);
  TimeStepper<RejectingSolver> failing(world);
  State y = State::neutral(world.model());
  place_free_body(world.model(), y, 0, Vector3(0, 0, 0.05));
  const State before = y;
  CHECK(failing.step(passive, y, 0.0, 1e-3) == StepStatus::contact_solver_failure);
  CHECK(failing.statistics().solver_failures == 1);
  CHECK(y.q == before.q);
}

namespace {
// Lemke and PGS with tolerances no answer meets, to see both solvers' outcomes in the failure.
struct UnreachableLemke : contact::LemkeContactSolver {
  explicit UnreachableLemke(const contact::ContactProblem& problem) : LemkeContactSolver(problem, 1e-300) {}
};
struct OneSweepPgs : contact::PgsContactSolver {
  explicit OneSweepPgs(const contact::ContactProblem& problem) : PgsContactSolver(problem, {1, 1e-300}) {}
};
}  // namespace

TEST_CASE("an answer outside tolerance is never accepted, and the failure names each solver's own outcome") {
  const World world = box_on_ground();
  Unactuated passive;
  TimeStepper<contact::FallbackContactSolver<UnreachableLemke, OneSweepPgs>> stepper(world);
  State x = State::neutral(world.model());
  place_free_body(world.model(), x, 0, Vector3(0, 0, 0.05));
  REQUIRE(stepper.step(passive, x, 0.0, 1e-3) == StepStatus::contact_solver_failure);
  const std::string& detail = stepper.failure_detail();
  CAPTURE(detail);
  // Lemke's pivoting ends at a complementary basis, but its residual is above the tolerance.
  CHECK(detail.find("lemke: solved, residual ") != std::string::npos);
  CHECK(detail.find("pgs: max_iterations, residual ") != std::string::npos);
  CHECK(detail.find("after 1 iterations, rejected") != std::string::npos);
  CHECK(detail.find("accepted") == std::string::npos);
  CHECK_THROWS_WITH_AS(contact::LemkeContactSolver(stepper.contact_problem(), 0.0), doctest::Contains("tolerance"), std::invalid_argument);
}

TEST_CASE("contact events: begin, slip, stick and end of a thrown block, with names") {
  SceneBuilder scene;
  const Vector3 size(0.1, 0.1, 0.05);
  scene.free_body("block", solid_box(1000.0, size), geometry::Box::from_size(size), material(0.4));
  scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.4));
  const World world = scene.build();
  TimeStepper<> stepper(world);
  State x = State::neutral(world.model());
  // Thrown forward from 2 cm up: lands sliding, stops sticking, and never leaves.
  place_free_body(world.model(), x, 0, Vector3(0, 0, 0.025 + 0.02), Quaternion::Identity(), spatial(Vector3::Zero(), Vector3(1.0, 0, 0)));
  EventLog log;
  for (int i = 0; i < 600; ++i) REQUIRE(stepper.step(log, x, i * 1e-3, 1e-3) == StepStatus::ok);
  REQUIRE(log.events.size() >= 3);
  CHECK(log.events[0].kind == contact::ContactEventKind::begin);
  CHECK(log.events[1].kind == contact::ContactEventKind::slip);
  CHECK(log.events.back().kind == contact::ContactEventKind::stick);
  CHECK(world.pair_name(log.events[0]) == "block/ground");
  CHECK(world.body_name(log.events[0].body_b) == "world");
  // Free fall of 2 cm takes sqrt(2 h / g); the landing event comes at that time.
  CHECK(log.events[0].time == doctest::Approx(std::sqrt(2 * 0.02 / standard_gravity)).epsilon(0.01));
  CHECK(log.events[0].normal.isApprox(Vector3(0, 0, -1)));
  CHECK(log.events[0].impulse > 0.0);
  // The plastic landing's normal impulse m v_z brings a friction impulse mu m v_z that takes
  // mu v_z off the forward speed; then it slides at mu g deceleration until it sticks.
  const double landing_speed = std::sqrt(2 * standard_gravity * 0.02);
  const double stop_time = log.events.back().time - log.events[1].time;
  CHECK(stop_time == doctest::Approx((1.0 - 0.4 * landing_speed) / (0.4 * standard_gravity)).epsilon(0.02));
}

TEST_CASE("the contact-force reading: m g for a box at rest, in a step cut by another body's impact too, and a landing ball's whole impulse") {
  SceneBuilder scene;
  const Vector3 size(0.2, 0.2, 0.2);
  scene.free_body("box", solid_box(250.0, size), geometry::Box::from_size(size), material(0.6));  // 2 kg
  scene.free_body("ball", solid_sphere(500.0, 0.05), geometry::Sphere::make(0.05), material(0.6));
  scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.6));
  const World world = scene.build();
  const double box_mass = 250.0 * size.prod();
  const double ball_mass = 500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.05, 3);
  TimeStepper<> stepper(world);
  State x = State::neutral(world.model());
  place_free_body(world.model(), x, 0, Vector3(0, 0, 0.1), Quaternion::Identity(), Vector6::Zero());  // resting on the ground
  // The ball falls 0.25 m, from rest, 1 m away: it lands at sqrt(2 h / g) = 0.226 s, inside a step.
  place_free_body(world.model(), x, 1, Vector3(1.0, 0, 0.3), Quaternion::Identity(), Vector6::Zero());
  EventLog log;
  const double dt = 1e-3;
  const int steps = 600;
  std::vector<double> impulse(3);
  double worst_box = 0.0;
  double worst_cut_box = 0.0;
  double ball_total = 0.0;
  int cut_steps = 0;
  for (int k = 0; k < steps; ++k) {
    const long cuts_before = stepper.statistics().time_of_impact_cuts;
    REQUIRE(stepper.step(log, x, k * dt, dt) == StepStatus::ok);
    stepper.normal_impulse_per_geom(impulse);
    const double box_error = std::abs(impulse[0] / dt - box_mass * standard_gravity) / (box_mass * standard_gravity);
    worst_box = std::max(worst_box, box_error);
    if (stepper.statistics().time_of_impact_cuts > cuts_before) {
      ++cut_steps;
      worst_cut_box = std::max(worst_cut_box, box_error);
    }
    ball_total += impulse[1];
  }
  // The ball's landing cuts one step (at 0.2258 s into 0.8 ms and 0.2 ms). Reading only the last
  // mini-step, the box would read a fifth of its weight there.
  CHECK(cut_steps >= 1);
  // The resting box reads its weight in every step, the cut one too. Measured: 2.5e-7 in the first
  // step (settling against the regularisation), 1.2e-7 in the cut step.
  CHECK(worst_box < 1e-5);
  CHECK(worst_cut_box < 1e-5);
  // The ball starts and ends at rest, so the ground's impulses sum to its weight times the time
  // (measured relative error 1.1e-14).
  CHECK(x.v.segment<3>(6).norm() < 1e-9);
  CHECK(ball_total == doctest::Approx(ball_mass * standard_gravity * steps * dt).epsilon(1e-12));
}

TEST_CASE("a joint limit stops a falling pendulum at the bound") {
  ModelBuilder builder;
  builder.add_body("arm", "world", JointSpec::revolute("hinge", Vector3::UnitY()).with_limits(-0.5, 0.5),
                   point_mass(1.0, Vector3(0.3, 0, 0)));
  Model model = builder.build();
  geometry::CollisionModel collision(model);
  const World world(std::move(model), std::move(collision));
  TimeStepper<> stepper(world);
  State x = State::neutral(world.model());
  Unactuated passive;
  double lowest = 0.0;
  for (int i = 0; i < 2000; ++i) {
    REQUIRE(stepper.step(passive, x, i * 1e-3, 1e-3) == StepStatus::ok);
    lowest = std::max(lowest, x.q(0));
  }
  // Gravity swings the arm to positive angles about +y (x toward -z); the limit holds it at 0.5 rad.
  CHECK(lowest < 0.5 + 1e-3);
  CHECK(x.q(0) == doctest::Approx(0.5).epsilon(1e-3));
  CHECK(std::abs(x.v(0)) < 1e-6);
}

TEST_CASE("Boost.Odeint's integrate_const drives the stepper and calls its observer") {
  BouncingBall ball(0.0);
  TimeStepper<> stepper(ball.world);
  State x = State::neutral(ball.world.model());
  place_free_body(ball.world.model(), x, 0, Vector3(0, 0, 0.05 + 0.2));
  Unactuated passive;
  int observed = 0;
  double last_time = -1.0;
  const std::size_t steps = boost::numeric::odeint::integrate_const(std::ref(stepper), std::ref(passive), x, 0.0, 1.0, 1e-3,
                                                                    [&](const State&, double t) {
                                                                      ++observed;
                                                                      last_time = t;
                                                                    });
  CHECK(steps == 1000);
  CHECK(observed == 1001);
  CHECK(last_time == doctest::Approx(1.0));
  CHECK(x.q(2) == doctest::Approx(0.05).epsilon(1e-3));
}

TEST_CASE("failures end the step with a status the caller sees") {
  SUBCASE("a non-finite state") {
    BouncingBall ball(0.0);
    TimeStepper<> stepper(ball.world);
    State x = State::neutral(ball.world.model());
    x.v(3) = std::numeric_limits<double>::quiet_NaN();
    Unactuated passive;
    CHECK(stepper.step(passive, x, 0.0, 1e-3) == StepStatus::non_finite_state);
    CHECK_THROWS_AS(stepper.do_step(std::ref(passive), x, 0.0, 1e-3), StepFailure);
  }
  SUBCASE("an actuation that returns NaN") {
    BouncingBall ball(0.0);
    TimeStepper<> stepper(ball.world);
    State x = State::neutral(ball.world.model());
    auto broken = [](const State&, double, Eigen::Ref<Eigen::VectorXd> tau) { tau.setConstant(std::numeric_limits<double>::infinity()); };
    CHECK(stepper.step(broken, x, 0.0, 1e-3) == StepStatus::non_finite_state);
  }
  SUBCASE("more contact points than the reserved capacity") {
    SceneBuilder scene;
    scene.settings.max_contacts = 2;
    const Vector3 size(0.1, 0.1, 0.1);
    scene.free_body("box", solid_box(500.0, size), geometry::Box::from_size(size), material(0.5));
    scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.5));
    const World world = scene.build();
    TimeStepper<> stepper(world);
    State x = State::neutral(world.model());
    place_free_body(world.model(), x, 0, Vector3(0, 0, 0.05));
    Unactuated passive;
    CHECK(stepper.step(passive, x, 0.0, 1e-3) == StepStatus::contact_capacity_exceeded);
    CHECK(stepper.failure_detail().find("max_contacts") != std::string::npos);
  }
  SUBCASE("a bad time step") {
    BouncingBall ball(0.0);
    TimeStepper<> stepper(ball.world);
    State x = State::neutral(ball.world.model());
    Unactuated passive;
    CHECK(stepper.step(passive, x, 0.0, -1e-3) == StepStatus::invalid_time_step);
    CHECK(stepper.step(passive, x, 0.0, 0.0) == StepStatus::invalid_time_step);
  }
}

TEST_CASE("the contact capacity is the most points the geometry can produce") {
  // A ball touches anything at one point; a box on the ground or on another box at up to
  // ContactManifold::capacity (8); two half-spaces never collide.
  SceneBuilder scene;
  const Vector3 size(0.1, 0.1, 0.1);
  scene.free_body("ball", solid_sphere(1000.0, 0.05), geometry::Sphere{0.05}, material(0.5));
  scene.free_body("box", solid_box(500.0, size), geometry::Box::from_size(size), material(0.5));
  scene.fixed_shape("ground", ground_pose(), geometry::HalfSpace{}, material(0.5));
  scene.fixed_shape("wall", ground_pose(0.5), geometry::HalfSpace{}, material(0.5));
  const World world = scene.build();
  // Pairs: ball-box 1, ball-ground 1, ball-wall 1, box-ground 8, box-wall 8.
  CHECK(world.collision().contact_point_bound() == 19);
  const contact::ContactProblem problem(world.model(), world.settings(), world.collision().contact_point_bound());
  CHECK(problem.contact_capacity() == 19);
  CHECK(problem.row_capacity() == 3 * 19);
  CHECK_THROWS_WITH_AS(contact::ContactProblem(world.model(), world.settings(), 0), doctest::Contains("contact_capacity"),
                       std::invalid_argument);
}

TEST_CASE("bad contact settings and materials throw naming the field") {
  contact::ContactSettings settings;
  settings.friction_edges = 3;
  CHECK_THROWS_WITH_AS(settings.validate(), doctest::Contains("friction_edges"), std::invalid_argument);
  settings = {};
  settings.margin = -1.0;
  CHECK_THROWS_WITH_AS(settings.validate(), doctest::Contains("margin"), std::invalid_argument);
  settings = {};
  settings.max_contacts = 0;
  CHECK_THROWS_WITH_AS(settings.validate(), doctest::Contains("max_contacts"), std::invalid_argument);
  BouncingBall ball(0.0);
  CHECK_THROWS_WITH_AS(ball.world.set_pair_material("ball", "ground", {-0.1, 0.0}), doctest::Contains("friction"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(ball.world.set_pair_material("ball", "ground", {0.5, 1.5}), doctest::Contains("restitution"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(ball.world.set_pair_material("ball", "table", {0.5, 0.0}), doctest::Contains("table"), std::invalid_argument);
  ball.world.set_pair_material("ball", "ground", {0.9, 0.3});
  CHECK(ball.world.pair_material(0).friction == 0.9);
  // By candidate pair index: the same pair, the same checks, and an index out of range named.
  const int pair = ball.world.pair_index(ball.world.collision().geom_index("ball"), ball.world.collision().geom_index("ground"));
  REQUIRE(pair == 0);
  ball.world.set_pair_material(pair, {0.4, 0.2});
  CHECK(ball.world.pair_material(0).friction == 0.4);
  CHECK(ball.world.pair_material(0).restitution == 0.2);
  CHECK_THROWS_WITH_AS(ball.world.set_pair_material(pair, {0.5, 1.5}), doctest::Contains("'ball', 'ground'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(ball.world.set_pair_material(1, {0.5, 0.0}), doctest::Contains("pair index 1"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(ball.world.set_pair_material(-1, {0.5, 0.0}), doctest::Contains("pair index -1"), std::invalid_argument);
}

TEST_CASE("the step loop allocates nothing") {
  SqueezeLift scene;
  const Model& model = scene.world.model();
  TimeStepper<> stepper(scene.world);
  State x = State::neutral(model);
  x.q(1) = -0.06;
  x.q(2) = 0.06;
  place_free_body(model, x, model.body_index("ball"), Vector3(0, 0, SqueezeLift::ball_radius + 0.01));
  SqueezeLift::Controller controller{model};
  // Warm up through first contacts so every code path (time of impact, events) has run once.
  for (int i = 0; i < 300; ++i) REQUIRE(stepper.step(controller, x, i * 1e-3, 1e-3) == StepStatus::ok);
  REQUIRE(stepper.statistics().time_of_impact_cuts > 0);
  const AllocationCounter allocations;
  for (int i = 300; i < 800; ++i) REQUIRE(stepper.step(controller, x, i * 1e-3, 1e-3) == StepStatus::ok);
  CHECK(allocations.count() == 0);
  CHECK(stepper.statistics().contact_solves > 0);
}

}  // namespace test_contact
