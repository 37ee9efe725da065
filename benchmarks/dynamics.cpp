// Microseconds per call of the multibody algorithms on the 18-DoF quadruped-shaped tree and the
// 11-DoF arm-shaped tree. Prints one JSON object per line.
//
//   build/release/benchmarks/dynamics [--seconds S]

#include "fixtures/trees.hpp"

#include <partrace/io/option_parser.hpp>
#include <partrace/multibody.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

namespace {

using namespace partrace;

// Runs `work` repeatedly for about `seconds` and returns microseconds per call (best of 5 rounds).
template <typename Work>
double microseconds_per_call(Work&& work, double seconds) {
  using clock = std::chrono::steady_clock;
  long calls = 1;
  for (;;) {  // calibrate the batch size to about a fifth of the budget
    const auto start = clock::now();
    for (long i = 0; i < calls; ++i) work();
    const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
    if (elapsed > seconds / 25.0) break;
    calls *= 2;
  }
  double best = 1e300;
  for (int round = 0; round < 5; ++round) {
    const auto start = clock::now();
    for (long i = 0; i < calls; ++i) work();
    best = std::min(best, std::chrono::duration<double>(clock::now() - start).count() / static_cast<double>(calls));
  }
  return best * 1e6;
}

void run(const std::string& name, const Model& model, double seconds) {
  Data data(model);
  std::mt19937_64 random(1);
  Eigen::VectorXd q = neutral_configuration(model);
  for (const Body& body : model.bodies) {
    if (body.joint_type == JointType::revolute) q(body.q_index) = 0.3 * std::sin(static_cast<double>(body.q_index));
  }
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(model.nv, -1.0, 1.0);
  const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(model.nv, 0.5, -0.5);
  volatile double sink = 0.0;
  const double kinematics = microseconds_per_call([&] { forward_kinematics(model, data, q, v); sink = data.X_world.back().translation.x(); }, seconds);
  const double crba = microseconds_per_call([&] {
    mass_matrix(model, data);
    factor_mass_matrix(model, data);
    sink = data.mass_matrix_factor(0, 0);
  }, seconds);
  const double bias = microseconds_per_call([&] { sink = bias_forces(model, data)(0); }, seconds);
  const double forward = microseconds_per_call([&] {
    forward_kinematics(model, data, q, v);
    sink = forward_dynamics(model, data, tau)(0);
  }, seconds);
  std::printf(
      "{\"tree\": \"%s\", \"nv\": %d, \"kinematics_us\": %.3f, \"mass_matrix_and_factor_us\": %.3f, \"bias_forces_us\": %.3f, "
      "\"forward_dynamics_us\": %.3f}\n",
      name.c_str(), model.nv, kinematics, crba, bias, forward);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 1.0;
  partrace::io::OptionParser parser("dynamics", "Microseconds per call of the multibody algorithms, as JSON lines.");
  parser.add_option("--seconds", "S", "time budget per measurement", &seconds, {.min = 1e-3, .max = 3600});
  if (const std::optional<int> exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
  run("links_18dof", partrace::test::links_like_tree(), seconds);
  run("arm_11dof", partrace::test::arm_like_tree(), seconds);
  return 0;
}
