// A downstream project: builds a pendulum with the installed partrace and checks one number.
#include <partrace/partrace.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace partrace;
  ModelBuilder builder;
  builder.add_body("bob", "world", JointSpec::revolute("hinge", Vector3::UnitY()), point_mass(1.0, Vector3(0, 0, -1.0)));
  const Model model = builder.build();
  Data data(model);
  Eigen::VectorXd q(1), v(1), tau(1);
  q << 0.5;
  v << 0.0;
  tau << 0.0;
  const double qdd = forward_dynamics(model, data, q, v, tau)(0);
  const double expected = -standard_gravity * std::sin(0.5);
  std::printf("partrace %d.%d.%d: pendulum qdd = %.6f (expected %.6f)\n", version.major, version.minor, version.patch, qdd, expected);
  return std::abs(qdd - expected) < 1e-4 ? 0 : 1;
}
