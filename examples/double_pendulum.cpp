// A contact-free double pendulum built with ModelBuilder and integrated by Boost.Odeint's
// adaptive Dormand-Prince stepper: the smallest complete use of the multibody layer. Writes the
// angles and the energy drift to `trajectory.csv` in the output folder.
//
//   double_pendulum [--duration SECONDS] [--out DIR] [--quiet] [--help]

#include <partrace/io/option_parser.hpp>
#include <partrace/multibody.hpp>

#include <boost/numeric/odeint.hpp>

#include <cstdio>
#include <optional>
#include <system_error>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace partrace;
using OdeState = std::vector<double>;

Model double_pendulum() {
  ModelBuilder builder;
  builder.add_body("upper", "world", JointSpec::revolute("shoulder", Vector3::UnitY()),
                   solid_box(500.0, Vector3(0.05, 0.05, 0.5)).expressed_in(Transform::from_translation(Vector3(0, 0, -0.25))));
  builder.add_body("lower", "upper", JointSpec::revolute("elbow", Vector3::UnitY(), Transform::from_translation(Vector3(0, 0, -0.5))),
                   solid_box(500.0, Vector3(0.04, 0.04, 0.4)).expressed_in(Transform::from_translation(Vector3(0, 0, -0.2))));
  return builder.build();
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 10.0;
  std::string out = "results/double_pendulum";
  bool quiet = false;
  io::OptionParser parser("double_pendulum",
                          "Integrates a double pendulum with Boost.Odeint's dopri5 and writes its trajectory and energy drift.");
  parser.add_option("--duration", "SECONDS", "simulated time", &duration, {.min = 1e-3, .max = 1e6});
  parser.add_option("--out", "DIR", "output folder (trajectory.csv)", &out);
  parser.add_flag("--quiet", "print nothing", &quiet);
  if (const std::optional<int> exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
  if (out.empty()) return *parser.handle(parser.usage_error("--out", "--out: expected a folder"));
  const Model model = double_pendulum();
  Data data(model);
  Eigen::VectorXd q(2), v(2), q_rate(2);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(2);
  auto system = [&](const OdeState& x, OdeState& dxdt, double) {
    q << x[0], x[1];
    v << x[2], x[3];
    configuration_rate(model, q, v, q_rate);
    const Eigen::VectorXd& qdd = forward_dynamics(model, data, q, v, tau);
    dxdt = {q_rate(0), q_rate(1), qdd(0), qdd(1)};
  };
  auto energy = [&](const OdeState& x) {
    q << x[0], x[1];
    v << x[2], x[3];
    forward_kinematics(model, data, q, v);
    return kinetic_energy(model, data) + potential_energy(model, data);
  };
  OdeState x{1.2, -0.7, 0.0, 0.0};
  const double initial_energy = energy(x);
  std::error_code folder_error;
  std::filesystem::create_directories(out, folder_error);
  const std::filesystem::path csv_path = std::filesystem::path(out) / "trajectory.csv";
  std::ofstream csv(csv_path);
  if (folder_error || !csv) {
    std::fprintf(stderr, "double_pendulum: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  csv << "time,shoulder,elbow,energy_drift\n";
  double worst_drift = 0.0;
  namespace odeint = boost::numeric::odeint;
  odeint::integrate_const(odeint::make_dense_output(1e-10, 1e-10, odeint::runge_kutta_dopri5<OdeState>()), system, x, 0.0, duration, 0.01,
                          [&](const OdeState& state, double t) {
                            const double drift = energy(state) - initial_energy;
                            worst_drift = std::max(worst_drift, std::abs(drift));
                            csv << t << ',' << state[0] << ',' << state[1] << ',' << drift << '\n';
                          });
  csv.flush();
  if (!csv) {
    std::fprintf(stderr, "double_pendulum: failed while writing %s\n", csv_path.c_str());
    return 1;
  }
  if (!quiet) {
    std::printf("double_pendulum: %.1f s simulated, worst energy drift %.3e J of %.3f J; wrote %s/trajectory.csv\n", duration,
                worst_drift, std::abs(initial_energy), out.c_str());
  }
  return 0;
}
