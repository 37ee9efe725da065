// Robustness (issue 18): free rotation keeps its energy, meaningless settings and states are
// refused naming the field, and a small slice of the LCP and scene fuzzers of
// benchmarks/robustness.cpp, so that the sanitized run covers them too.

#include "fixtures/robustness_fuzz.hpp"

#include <partrace/multibody/energy.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/sim/time_stepper.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>

namespace test_robustness {

using namespace partrace;

namespace {

// A 3 kg body with principal inertias 0.02, 0.03, 0.045 kg m^2 about its origin (its centre of
// mass), no gravity and no geometry: its rotation is torque-free.
World spinning_body_world() {
  ModelBuilder builder;
  builder.set_gravity(Vector3::Zero());
  builder.add_body("body", "world", JointSpec::free("root"), SpatialInertia(3.0, Vector3::Zero(), Vector3(0.02, 0.03, 0.045).asDiagonal()));
  Model model = builder.build();
  geometry::CollisionModel collision(model);
  return World(std::move(model), std::move(collision));
}

struct Invariants {
  double energy = 0.0;            // J
  double angular_momentum = 0.0;  // kg m^2/s, magnitude about the centre of mass
};

Invariants invariants(const Model& model, Data& data, const State& x) {
  forward_kinematics(model, data, x.q, x.v);
  const Vector6 momentum = spatial_momentum(model, data);
  const Vector3 centre = centre_of_mass(model, data);
  return {kinetic_energy(model, data), (momentum.head<3>() - centre.cross(momentum.tail<3>())).norm()};
}

}  // namespace

TEST_CASE("free rotation about a generic axis keeps its kinetic energy and angular momentum to 0.1 % over 10 s at 1 ms") {
  const World world = spinning_body_world();
  const Model& model = world.model();
  Data data(model);
  for (const double rate : {10.0, 30.0, 100.0}) {
    CAPTURE(rate);
    TimeStepper<> stepper(world);
    State x = State::neutral(model);
    x.set_free_body(model, 0, Vector3::Zero(), Quaternion::Identity(), rate * Vector3(1.0, 2.0, 3.0).normalized(), Vector3(0.3, 0.1, -0.2));
    const Invariants start = invariants(model, data, x);
    double worst_energy = 0.0;
    double worst_momentum = 0.0;
    Unactuated torque_free;
    for (int i = 0; i < 10000; ++i) {
      REQUIRE(stepper.step(torque_free, x, i * 1e-3, 1e-3) == StepStatus::ok);
      const Invariants now = invariants(model, data, x);
      worst_energy = std::max(worst_energy, std::abs(now.energy / start.energy - 1.0));
      worst_momentum = std::max(worst_momentum, std::abs(now.angular_momentum / start.angular_momentum - 1.0));
    }
    CHECK(worst_energy < 1e-3);
    CHECK(worst_momentum < 1e-3);
    CHECK(stepper.statistics().midpoint_unconverged == 0);
    // The body really tumbles (the intermediate axis is not near the spin axis): the body-frame
    // angular velocity has turned away from where it started.
    CHECK(x.v.head<3>().normalized().dot(Vector3(1.0, 2.0, 3.0).normalized()) < 0.999);
  }
  // The check can fail: the explicit velocity-product forces of plain semi-implicit Euler gain
  // more than 1 % within the same 10 s even at 10 rad/s.
  State x = State::neutral(model);
  x.set_free_body(model, 0, Vector3::Zero(), Quaternion::Identity(), 10.0 * Vector3(1.0, 2.0, 3.0).normalized());
  const Invariants start = invariants(model, data, x);
  Eigen::VectorXd acceleration(model.nv);
  for (int i = 0; i < 10000; ++i) {
    forward_kinematics(model, data, x.q, x.v);
    acceleration = forward_dynamics(model, data, Eigen::VectorXd::Zero(model.nv));
    x.v += 1e-3 * acceleration;
    integrate_configuration(model, x.q, x.v, 1e-3, x.q);
  }
  CHECK(std::abs(invariants(model, data, x).energy / start.energy - 1.0) > 0.01);
}

TEST_CASE("settings and states that cannot give a meaningful simulation are refused naming the field") {
  auto refused = [](auto change, const char* field) {
    contact::ContactSettings settings;
    change(settings);
    CHECK_THROWS_WITH_AS(settings.validate(), doctest::Contains(field), std::invalid_argument);
  };
  refused([](contact::ContactSettings& s) { s.regularization = 1e10; }, "regularization");
  refused([](contact::ContactSettings& s) { s.max_contacts = 1'000'000; }, "max_contacts");
  refused([](contact::ContactSettings& s) { s.margin = 1e3; }, "margin");
  refused([](contact::ContactSettings& s) { s.touch_distance = 0.5; }, "touch_distance");
  refused([](contact::ContactSettings& s) { s.min_substep = 10.0; }, "min_substep");
  refused([](contact::ContactSettings& s) { s.friction_edges = 1000; }, "friction_edges");
  refused([](contact::ContactSettings& s) { s.max_substeps = 2'000'000'000; }, "max_substeps");
  contact::ContactSettings defaults;
  CHECK_NOTHROW(defaults.validate());

  ModelBuilder heavy;
  heavy.set_gravity(Vector3(0.0, 0.0, -1e6));
  heavy.add_body("body", "world", JointSpec::free("root"), solid_sphere(1000.0, 0.1));
  Model model = heavy.build();
  geometry::CollisionModel collision(model);
  CHECK_THROWS_WITH_AS(World(std::move(model), std::move(collision)), doctest::Contains("gravity"), std::invalid_argument);

  // A zero quaternion is no orientation: the step refuses it, naming the joint, and leaves the state.
  const World world = spinning_body_world();
  TimeStepper<> stepper(world);
  State x = State::neutral(world.model());
  x.q.segment<4>(3).setZero();
  Unactuated none;
  CHECK(stepper.step(none, x, 0.0, 1e-3) == StepStatus::invalid_state);
  CHECK(stepper.failure_detail().find("'root'") != std::string::npos);
  CHECK(x.q.segment<4>(3).norm() == 0.0);
  CHECK_THROWS_WITH_AS(x.set_free_body(world.model(), 0, Vector3::Zero(), Quaternion(0.0, 0.0, 0.0, 0.0)), doctest::Contains("orientation"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(x.set_free_body(world.model(), 0, Vector3(NAN, 0.0, 0.0), Quaternion::Identity()), doctest::Contains("position"),
                       std::invalid_argument);
}

TEST_CASE("LCP fuzz slice: non-finite problems are refused, solvable well-posed ones solved, and no claimed answer is wrong") {
  for (const test::LcpClass kind : test::lcp_classes) {
    CAPTURE(test::to_string(kind));
    const test::LcpFuzzCounts counts = test::fuzz_lcp(kind, 200, 18);
    CHECK(counts.problems == 200);
    CHECK(counts.solved_correct + counts.rejected + counts.claimed_solved_but_wrong == counts.problems);
    if (kind == test::LcpClass::non_finite) {
      CHECK(counts.rejected == counts.problems);
      CHECK(counts.reasons.at("invalid_input") == counts.problems);
    }
    CHECK(counts.claimed_solved_but_wrong == 0);
    if (kind == test::LcpClass::positive_definite || kind == test::LcpClass::rank_deficient || kind == test::LcpClass::degenerate) {
      CHECK(counts.solvable_rejected == 0);
    }
  }
  // The rank-deficient problem of the 1e6 fuzz that Lemke once claimed solved with relative error 1
  // (n = 13, smallest singular value 1.5e-16): its first path ends on a numerically singular basis.
  // Without the regularised retries that answer is reported inaccurate, not solved; with them it
  // is solved, and correct by the independent judge.
  {
    sampling::RandomStream random(18, 116742, sampling::user_stream(static_cast<std::uint64_t>(test::LcpClass::rank_deficient)));
    const test::FuzzedLcp problem = test::fuzzed_lcp(test::LcpClass::rank_deficient, random, 24);
    REQUIRE(problem.q.size() == 13);
    Eigen::VectorXd z(problem.q.size());
    contact::LemkeOptions single_path;
    single_path.retry_regularization = 0.0;
    contact::LemkeSolver first_path_only(24, single_path);
    const contact::LcpResult unverified = first_path_only.solve(problem.M, problem.q, z);
    CHECK(unverified.status != contact::LcpStatus::solved);
    CHECK(test::lcp_solution_error(problem.M, problem.q, z) > test::lcp_solution_tolerance);
    contact::LemkeSolver retrying(24);
    const contact::LcpResult result = retrying.solve(problem.M, problem.q, z);
    CHECK(result.status == contact::LcpStatus::solved);
    CHECK(test::lcp_solution_error(problem.M, problem.q, z) <= test::lcp_solution_tolerance);
  }
  // The judge is independent and strict: a perturbed solution is found wrong.
  sampling::RandomStream random(1, 2, sampling::user_stream(0));
  const test::FuzzedLcp problem = test::fuzzed_lcp(test::LcpClass::positive_definite, random, 8);
  contact::LemkeSolver lemke(8);
  Eigen::VectorXd z(problem.q.size());
  REQUIRE(lemke.solve(problem.M, problem.q, z).status == contact::LcpStatus::solved);
  CHECK(test::lcp_solution_error(problem.M, problem.q, z) <= test::lcp_solution_tolerance);
  z.array() += 1e-3 * (1.0 + z.cwiseAbs().maxCoeff());
  CHECK(test::lcp_solution_error(problem.M, problem.q, z) > test::lcp_solution_tolerance);
}

TEST_CASE("scene fuzz slice: random drops and throws at dt <= 2 ms end no step non-finite, and drops from rest neither sink nor gain energy") {
  test::SceneFuzzCounts drops;
  test::SceneFuzzCounts all;
  for (std::uint64_t index = 0; index < 24; ++index) {
    const test::SceneFuzzResult result = test::fuzz_scene(18, index, 0.25);
    CAPTURE(index);
    CAPTURE(result.failure_detail);
    if (result.time_step > 2e-3) continue;
    all.add(result);
    if (!result.thrown) drops.add(result);
  }
  REQUIRE(drops.scenes >= 4);
  CHECK(all.non_finite == 0);
  CHECK(drops.penetration_over_limit == 0);
  CHECK(drops.energy_gain_over_limit == 0);
  CHECK(drops.failure_reported == 0);
}

TEST_CASE("scene fuzz: the scenes of seed 18 that once failed, gained energy or went non-finite at dt <= 2 ms now end ok") {
  // Found by benchmarks/robustness (2000 scenes) on the code before issue 18's solver work:
  // - energy gains of 13 to 70 % in drops: a 2.7 g cylinder squeezed between a sphere and the
  //   ground, where Newton restitution at both contacts did work (now re-solved inelastically);
  // - contact solver failures in drops: redundant box-face contacts whose Lemke path ended on a ray
  //   or on a numerically singular basis (now re-solved with growing regularisation);
  // - non-finite throws: a 0.3 g box spun to 3000 rad/s by an impact, where the mid-velocity
  //   iteration diverged (now split into midpoint sub-intervals), and energy blow-ups from the
  //   explicit fallback at h |omega| > 1.
  const struct {
    std::uint64_t index;
    const char* was;
  } scenes[] = {{116, "energy +13 %"}, {761, "energy +21 %"}, {1066, "energy +70 %"}, {1737, "energy +14 %"},
                {335, "solver failure"}, {453, "solver failure"}, {666, "solver failure"}, {1460, "solver failure"},
                {1560, "solver failure"}, {1713, "solver failure"}, {1726, "solver failure"},
                {73, "non-finite"}, {134, "non-finite"}, {848, "non-finite"}, {513, "energy x 1e9"}};
  for (const auto& scene : scenes) {
    const test::SceneFuzzResult result = test::fuzz_scene(18, scene.index, 1.0);
    CAPTURE(scene.index);
    CAPTURE(scene.was);
    CAPTURE(result.failure_detail);
    REQUIRE(result.time_step <= 2e-3);
    CHECK(result.status == StepStatus::ok);
    if (!result.thrown) {
      CHECK(result.energy_gain <= test::fuzz_energy_gain_limit);
      CHECK(result.deepest_penetration <= test::fuzz_penetration_limit);
    }
  }
}

TEST_CASE("scene fuzz: drops of seed 18 that sank over 1 cm or found no contact solver now end ok and within 1 cm") {
  // Found by benchmarks/robustness --scenes 10000 --print-failures:
  // - sank 1.5, 2.8 and 1.3 cm: a light body under a falling heavy one is spun to 100-250 rad/s and
  //   turns into its neighbour at a feature the pair's single contact point does not hold (the
  //   far rim of a cylinder, a box's other corner), while that point separates; now the pair's
  //   distance at the end of the mini-step gives it a predicted contact point there;
  // - no contact solver: a box resting on four coplanar corners plus one more contact, whose
  //   Delassus operator has six directions held only by the regularisation: Lemke's path ends on
  //   a ray (residual 3e-6 to 3e-5) and warm-started sweeps stall; sweeps from zero converge.
  const struct {
    std::uint64_t index;
    const char* was;
  } scenes[] = {{4206, "sank 1.5 cm"}, {7706, "sank 2.8 cm"}, {8551, "sank 1.3 cm"},
                {2938, "solver failure"}, {2999, "solver failure"}, {8254, "solver failure"}, {8716, "solver failure"}};
  for (const auto& scene : scenes) {
    const test::SceneFuzzResult result = test::fuzz_scene(18, scene.index, 1.0);
    const std::string was = scene.was;
    CAPTURE(scene.index);
    CAPTURE(was);
    CAPTURE(result.failure_detail);
    REQUIRE(!result.thrown);
    REQUIRE(result.time_step <= 2e-3);
    CHECK(result.status == StepStatus::ok);
    CHECK(result.deepest_penetration <= test::fuzz_penetration_limit);
    CHECK(result.energy_gain <= test::fuzz_energy_gain_limit);
  }
}

// The default solver, except that it refuses the inelastic re-solve of every impact whose elastic
// answer would add energy (the solve that follows a solved one with restitution targets and
// positive impulse work), as a solver that fails on it would.
struct RefusesInelasticResolves {
  explicit RefusesInelasticResolves(const contact::ContactProblem& problem) : solver(problem) {}
  contact::ContactSolveReport solve(contact::ContactProblem& problem) {
    if (resolve_pending) {
      resolve_pending = false;
      ++refused;
      return {};
    }
    const contact::ContactSolveReport report = solver.solve(problem);
    resolve_pending = report.solved && problem.restitution_contacts() > 0 && problem.impulse_work() > 0.0;
    return report;
  }
  contact::DefaultContactSolver solver;
  bool resolve_pending = false;
  inline static long refused = 0;
};

TEST_CASE("an impact whose inelastic re-solve finds no answer keeps its elastic answer instead of failing the step") {
  // Scene 1066 of seed 18, a drop whose Newton bounces at simultaneous contacts would add energy
  // (70 % before they were solved again inelastically).
  RefusesInelasticResolves::refused = 0;
  const test::SceneFuzzResult result = test::fuzz_scene<RefusesInelasticResolves>(18, 1066, 1.0);
  CAPTURE(result.failure_detail);
  REQUIRE(RefusesInelasticResolves::refused > 0);
  CHECK(result.status == StepStatus::ok);
  // The same scene with the default solver re-solves those impacts and ends ok too.
  CHECK(test::fuzz_scene(18, 1066, 1.0).status == StepStatus::ok);
}

TEST_CASE("free rotation spun far past h |omega| = 1 keeps its energy: the mid-velocity update splits into sub-intervals") {
  const World world = spinning_body_world();
  const Model& model = world.model();
  Data data(model);
  TimeStepper<> stepper(world);
  State x = State::neutral(model);
  // 2000 rad/s at 2 ms: h |omega| = 4, where one fixed-point iteration diverges.
  x.set_free_body(model, 0, Vector3::Zero(), Quaternion::Identity(), 2000.0 * Vector3(1.0, 2.0, 3.0).normalized());
  const Invariants start = invariants(model, data, x);
  Unactuated torque_free;
  double worst_energy = 0.0;
  double worst_momentum = 0.0;
  for (int i = 0; i < 500; ++i) {
    REQUIRE(stepper.step(torque_free, x, i * 2e-3, 2e-3) == StepStatus::ok);
    const Invariants now = invariants(model, data, x);
    worst_energy = std::max(worst_energy, std::abs(now.energy / start.energy - 1.0));
    worst_momentum = std::max(worst_momentum, std::abs(now.angular_momentum / start.angular_momentum - 1.0));
  }
  CHECK(stepper.statistics().midpoint_split > 0);
  CHECK(stepper.statistics().midpoint_unconverged == 0);
  CHECK(worst_energy < 1e-3);
  CHECK(worst_momentum < 1e-3);
}

}  // namespace test_robustness
