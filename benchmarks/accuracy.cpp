// Runs the contact validation scenes of issue 3 (tests/fixtures/contact_scenes.hpp, the same code
// the tests assert) and prints one JSON object per line:
//   {"scene": ..., "measured": x, "expected": y, "rel_error": e, "tolerance": t, "tolerance_kind": "relative",
//    "pass": true, "us_per_step": ..., "contacts_per_step": ...}
// A relative check reports rel_error = |measured - expected| / |expected|; an absolute one (a bound,
// often with expected 0) reports abs_error = |measured - expected| in the scene's unit instead, and
// its tolerance_kind is "absolute".
//
//   build/release/benchmarks/accuracy

#include "fixtures/contact_scenes.hpp"

#include <partrace/contact/lemke.hpp>
#include <partrace/io/option_parser.hpp>

#include <cstdio>
#include <functional>
#include <optional>
#include <random>

namespace {

using partrace::test::SceneResult;

void print(const SceneResult& result) {
  std::printf(
      "{\"scene\": \"%s\", \"measured\": %.9g, \"expected\": %.9g, \"%s\": %.3g, \"tolerance\": %.3g, \"tolerance_kind\": \"%s\", "
      "\"pass\": %s, \"us_per_step\": %.3f, \"contacts_per_step\": %.2f}\n",
      result.scene.c_str(), result.measured, result.expected, result.relative ? "rel_error" : "abs_error", result.error(), result.tolerance,
      result.relative ? "relative" : "absolute", result.pass() ? "true" : "false", result.microseconds_per_step, result.contacts_per_step);
  std::fflush(stdout);
}

// 11. Lemke on random positive definite and positive semi-definite LCPs: the worst residual.
std::vector<SceneResult> random_lcps() {
  std::mt19937_64 random(42);
  auto uniform = [&] { return static_cast<double>(random() >> 11) * 0x1.0p-53 * 2.0 - 1.0; };
  partrace::contact::LemkeSolver solver(60);
  double worst_definite = 0.0;
  double worst_semidefinite = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 5 + trial % 50;
    const int rank = trial % 2 == 0 ? n : n / 2;
    Eigen::MatrixXd A(n, rank);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < rank; ++j) A(i, j) = uniform();
    Eigen::MatrixXd M = A * A.transpose();
    Eigen::VectorXd q(n);
    if (rank == n) {
      M += 0.01 * Eigen::MatrixXd::Identity(n, n);
      for (int i = 0; i < n; ++i) q(i) = uniform();
    } else {  // q = w0 - M x0 with complementary x0, w0 >= 0, so a solution exists
      Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n), w0 = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n; ++i) (i % 2 == 0 ? x0(i) : w0(i)) = std::abs(uniform());
      q = w0 - M * x0;
    }
    Eigen::VectorXd z(n);
    const auto result = solver.solve(M, q, z);
    const double residual = result.status == partrace::contact::LcpStatus::solved ? result.residual : 1.0;
    (rank == n ? worst_definite : worst_semidefinite) = std::max(rank == n ? worst_definite : worst_semidefinite, residual);
  }
  return {{"lemke_random_positive_definite_residual", worst_definite, 0.0, 1e-10, false},
          {"lemke_random_positive_semidefinite_residual", worst_semidefinite, 0.0, 1e-10, false}};
}

}  // namespace

int main(int argc, char** argv) {
  partrace::io::OptionParser parser("accuracy", "The contact validation scenes against their closed forms, one JSON object per check.");
  if (const std::optional<int> exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
  using namespace partrace::test;
  const std::vector<std::function<std::vector<SceneResult>()>> scenes = {
      [] { return box_at_rest(); },
      [] { return std::vector<SceneResult>{sliding_block()}; },
      [] { return std::vector<SceneResult>{block_on_incline(0.2, 0.5), block_on_incline(0.5, 0.3)}; },
      [] {
        // Isotropic friction: inclines turned about the vertical, with the default 4-edge cone.
        std::vector<SceneResult> results;
        for (const double heading : {0.3, 0.785, 2.6}) {
          for (const SceneResult& r : turned_incline(0.6, 0.3, heading, 0.5 * heading)) results.push_back(r);
        }
        for (const SceneResult& r : sliding_block_heading(0.785, 0.3)) results.push_back(r);
        return results;
      },
      [] { return mass_ratio_rest(); },
      [] { return std::vector<SceneResult>{rolling_sphere(0.2)}; },
      [] {
        auto results = bouncing_ball_apex(0.7);
        for (const auto& r : bouncing_ball_apex(0.0)) results.push_back(r);
        return results;
      },
      [] { return tunnelling(); },
      [] { return std::vector<SceneResult>{box_stack()}; },
      [] { return squeeze_lift(); },
      [] { return rolling_disk(); },
      [] { return bouncing_ball_events(); },
      [] { return random_lcps(); }};
  bool all_pass = true;
  for (const auto& scene : scenes) {
    try {
      for (const SceneResult& result : scene()) {
        print(result);
        all_pass = all_pass && result.pass();
      }
    } catch (const std::exception& error) {
      std::printf("{\"error\": \"%s\"}\n", error.what());
      all_pass = false;
    }
  }
  return all_pass ? 0 : 1;
}
