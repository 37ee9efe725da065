// Microseconds per call of the multibody algorithms on the 18-DoF quadruped-shaped tree and the
// 11-DoF arm-shaped tree, then (with the MJCF layer) on MJCF files in partrace and in MuJoCo side
// by side: the work both engines do on every step before contact. Prints one JSON object per line.
//
//   build/release/benchmarks/dynamics [--seconds S] [--mjcf all|none|FILE]

#include "fixtures/trees.hpp"

#include <partrace/io/option_parser.hpp>
#include <partrace/multibody.hpp>

#ifdef PARTRACE_WITH_MJCF
#include <partrace/mjcf/parser.hpp>
#include <partrace/mjcf/world_builder.hpp>
#endif
#ifdef PARTRACE_WITH_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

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

#ifdef PARTRACE_WITH_MJCF

// The MJCF files of `--mjcf all`: rtf's robot mirrors, and MuJoCo's humanoid when its samples are installed.
std::vector<std::string> default_mjcf_files() {
  const std::string folder = PARTRACE_BENCHMARK_MJCF;
  std::vector<std::string> files = {folder + "/walker.xml", folder + "/quadruped.xml", folder + "/arm.xml"};
  const std::string humanoid = std::string(PARTRACE_MUJOCO_MODEL_DIR) + "/humanoid/humanoid.xml";
  if (!std::string(PARTRACE_MUJOCO_MODEL_DIR).empty() && std::filesystem::exists(humanoid)) files.push_back(humanoid);
  return files;
}

// The file's model at MuJoCo's qpos0 with the velocity v = 0.5 (-1 ... 1) (partrace's layout),
// timed stage by stage: partrace's forward kinematics (poses and body velocities), mass matrix
// (composite rigid bodies), its tree-sparse factorisation, bias forces (recursive Newton-Euler) and
// one solve with the factors; then MuJoCo's equivalents on the same file: mj_kinematics and
// mj_comPos (poses and the com frames its mass matrix needs), mj_crb, mj_factorM, mj_comVel with
// mj_rne (its body velocities come with the bias forces) and mj_solveM. "total_us" runs the five
// in a row. "kinetic_energy_relative_difference" checks that both engines hold the same model:
// (T_partrace - T_MuJoCo) / T_MuJoCo at that state, T = v' M v / 2 from each one's own mass
// matrix, armature included (MuJoCo's qvel from partrace's v by mjcf::mujoco_velocity).
void run_mjcf(const std::string& path, double seconds) {
  const mjcf::ModelDescription description = mjcf::load_model(path);
  const mjcf::ImportedWorld imported = mjcf::build_world(description, {});
  const Model& model = imported.world.model();
  Data data(model);
  const Eigen::VectorXd q = description.default_qpos();
  const Eigen::VectorXd v = 0.5 * Eigen::VectorXd::LinSpaced(model.nv, -1.0, 1.0);
  Eigen::VectorXd x = v;
  volatile double sink = 0.0;
  forward_kinematics(model, data, q, v);
  mass_matrix(model, data);
  factor_mass_matrix(model, data);
  const double partrace_energy = 0.5 * v.dot(data.mass_matrix * v);
  const double kinematics = microseconds_per_call([&] { forward_kinematics(model, data, q, v); sink = data.X_world.back().translation.x(); }, seconds);
  const double mass = microseconds_per_call([&] { sink = mass_matrix(model, data)(0, 0); }, seconds);
  const double factor = microseconds_per_call([&] { sink = factor_mass_matrix(model, data)(0, 0); }, seconds);
  const double bias = microseconds_per_call([&] { sink = bias_forces(model, data)(0); }, seconds);
  const double solve = microseconds_per_call([&] {
    x = v;
    solve_mass_matrix(model, data, x);
    sink = x(0);
  }, seconds);
  const double total = microseconds_per_call([&] {
    forward_kinematics(model, data, q, v);
    mass_matrix(model, data);
    factor_mass_matrix(model, data);
    bias_forces(model, data);
    x = v;
    solve_mass_matrix(model, data, x);
    sink = x(0);
  }, seconds);
  std::printf("{\"file\": \"%s\", \"nv\": %d, \"partrace_bodies\": %d, \"partrace_kinematics_us\": %.3f, \"partrace_mass_matrix_us\": %.3f, "
              "\"partrace_factor_us\": %.3f, \"partrace_bias_forces_us\": %.3f, \"partrace_solve_us\": %.3f, \"partrace_total_us\": %.3f",
              path.c_str(), model.nv, model.body_count(), kinematics, mass, factor, bias, solve, total);
#ifdef PARTRACE_WITH_MUJOCO
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (m == nullptr) throw std::runtime_error("MuJoCo could not load " + path + ": " + error);
  mjData* d = mj_makeData(m);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q(i);
  Eigen::Map<Eigen::VectorXd> qvel(d->qvel, m->nv);
  mjcf::mujoco_velocity(description, v, qvel);
  std::vector<mjtNum> bias_result(static_cast<std::size_t>(m->nv));
  std::vector<mjtNum> solution(static_cast<std::size_t>(m->nv));
  std::vector<mjtNum> momentum(static_cast<std::size_t>(m->nv));
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_mulM(m, d, momentum.data(), d->qvel);
  double mujoco_energy = 0.0;
  for (int i = 0; i < m->nv; ++i) mujoco_energy += 0.5 * d->qvel[i] * momentum[static_cast<std::size_t>(i)];
  const double mj_kinematics_us = microseconds_per_call([&] {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    sink = d->xpos[3 * (m->nbody - 1)];
  }, seconds);
  const double mj_mass = microseconds_per_call([&] {
    mj_crb(m, d);
    sink = d->qM[0];
  }, seconds);
  const double mj_factor = microseconds_per_call([&] {
    mj_factorM(m, d);
    sink = d->qLD[0];
  }, seconds);
  const double mj_bias = microseconds_per_call([&] {
    mj_comVel(m, d);
    mj_rne(m, d, 0, bias_result.data());
    sink = bias_result[0];
  }, seconds);
  const double mj_solve = microseconds_per_call([&] {
    mj_solveM(m, d, solution.data(), d->qvel, 1);
    sink = solution[0];
  }, seconds);
  const double mj_total = microseconds_per_call([&] {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_factorM(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, bias_result.data());
    mj_solveM(m, d, solution.data(), d->qvel, 1);
    sink = solution[0];
  }, seconds);
  std::printf(", \"mujoco_bodies\": %d, \"mujoco_kinematics_us\": %.3f, \"mujoco_mass_matrix_us\": %.3f, \"mujoco_factor_us\": %.3f, "
              "\"mujoco_bias_forces_us\": %.3f, \"mujoco_solve_us\": %.3f, \"mujoco_total_us\": %.3f, \"total_ratio\": %.3f, "
              "\"kinetic_energy_relative_difference\": %.2e",
              m->nbody - 1, mj_kinematics_us, mj_mass, mj_factor, mj_bias, mj_solve, mj_total, mj_total / total,
              (partrace_energy - mujoco_energy) / mujoco_energy);
  mj_deleteData(d);
  mj_deleteModel(m);
#endif
  std::printf("}\n");
}

#endif

}  // namespace

int main(int argc, char** argv) {
  double seconds = 1.0;
  std::string mjcf_files = "all";
  partrace::io::OptionParser parser("dynamics", "Microseconds per call of the multibody algorithms, as JSON lines.");
  parser.add_option("--seconds", "S", "time budget per measurement", &seconds, {.min = 1e-3, .max = 3600});
  parser.add_option("--mjcf", "FILE", "MJCF files timed in partrace and MuJoCo: all (rtf's robots and MuJoCo's humanoid), none, or one file",
                    &mjcf_files);
  if (const std::optional<int> exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
  run("links_18dof", partrace::test::links_like_tree(), seconds);
  run("arm_11dof", partrace::test::arm_like_tree(), seconds);
#ifdef PARTRACE_WITH_MJCF
  if (mjcf_files != "none") {
    try {
      for (const std::string& file : mjcf_files == "all" ? default_mjcf_files() : std::vector<std::string>{mjcf_files}) run_mjcf(file, seconds);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "dynamics: %s\n", error.what());
      return 1;
    }
  }
#else
  if (mjcf_files != "all" && mjcf_files != "none") {
    std::fprintf(stderr, "dynamics: --mjcf %s needs the MJCF layer (tinyxml2), which this build lacks\n", mjcf_files.c_str());
    return 2;
  }
#endif
  return 0;
}
