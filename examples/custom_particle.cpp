// Tutorial: a particle trace experiment composed from scratch. A cart-pole (a cart on a rail with
// a hinged pole) is balanced by a PD controller that reads a noisy encoder through a lagged,
// jittery control loop. The pole's length and mass and the starting angle are uncertain; some
// particles fall, and the analysis says which parameter drives the falls.
//
//   custom_particle [--particles N --threads T --seed S --duration SECONDS --out DIR --quiet --resume --help]
#include <partrace/experiment.hpp>

using namespace partrace;

// 1. The model: what a particle simulates, built from its (true) parameters.
struct CartPole {
  struct Params {
    double cart_mass = 1.0;      ///< kg
    double pole_mass = 0.2;      ///< kg
    double pole_length = 0.6;    ///< m
    double initial_angle = 0.0;  ///< rad from upright
    void validate() const {      // a bad number is refused naming its field
      const FieldCheck check("CartPole::Params");
      for (const auto& [field, value] : {std::pair{"cart_mass", cart_mass}, {"pole_mass", pole_mass}, {"pole_length", pole_length}}) {
        check.positive(field, value);
      }
      check.finite("initial_angle", initial_angle);
    }
  };
  static World build_world(const Params& p) {
    p.validate();
    ModelBuilder builder;
    builder.add_body("cart", "world", JointSpec::prismatic("rail", Vector3::UnitX(), Transform::from_translation({0, 0, 0.1})),
                     point_mass(p.cart_mass, Vector3::Zero(), 0.05));
    const double rod = p.pole_mass * p.pole_length * p.pole_length / 12.0;  // thin rod about its centre
    builder.add_body("pole", "cart", JointSpec::revolute("hinge", Vector3::UnitY()),
                     SpatialInertia(p.pole_mass, {0, 0, p.pole_length / 2}, Vector3(rod, rod, 1e-6).asDiagonal()));
    Model model = builder.build();
    geometry::CollisionModel collision(model);
    collision.add({"pole", model.body_index("pole"), Transform::from_translation({0, 0, p.pole_length / 2}),
                   geometry::Capsule::make(0.02, p.pole_length / 2), {0.5, 0.0}});
    collision.add({"ground", world_index, {}, geometry::HalfSpace{}, {0.5, 0.0}});
    return World(std::move(model), std::move(collision));
  }
  static State initial_state(const Params& p, const World& world) {
    State x = State::neutral(world.model());
    x.q(1) = p.initial_angle;
    return x;
  }
  // The telemetry: each channel named where it is written.
  static void record(const World&, const State& x, double, TelemetryChannels& channels) {
    channels.add("angle", x.q(1));          // rad
    channels.add("cart_position", x.q(0));  // m
  }
  // The task fails when the pole has fallen past 80 degrees.
  static std::optional<std::string> failure(const World&, const State& x, double) {
    if (std::abs(x.q(1)) > 1.4) return "the pole fell";
    return std::nullopt;
  }
  // Optional: the distance to failure (rad), negative exactly when the pole fell; it lets
  // --search estimate rare falls. The final state [q; v] holds the angle that ended a fall.
  static double margin(const Params&, const Trace& trace) {
    double largest = std::abs(trace.final_state[1]);
    for (std::size_t i = 0; i < trace.telemetry.sample_count(); ++i) largest = std::max(largest, std::abs(trace.telemetry.at(i, 0)));
    return 1.4 - largest;
  }
};

// 2. The controller: made from the nominal parameters only; it sees noisy sensors, every 10 ms.
struct Balancer {
  explicit Balancer(const CartPole::Params&) {}
  double period() const { return 0.01; }  // s
  void control(const SensorReadings& sensors, Eigen::Ref<Eigen::VectorXd> force) {
    const auto& q = sensors.joint_position;
    const auto& v = sensors.joint_velocity;
    force(0) = 40.0 * q(1) + 8.0 * v(1) + 1.0 * q(0) + 2.0 * v(0);  // N on the cart; the pole's dof gets none
  }
};

// 3. The uncertainty: which fields of Params are sampled, and how.
constexpr auto uncertainty = distributions(field<&CartPole::Params::pole_length>("pole_length", normal_relative(0.15)),
                                           field<&CartPole::Params::pole_mass>("pole_mass", normal_relative(0.2)),
                                           field<&CartPole::Params::initial_angle>("initial_angle", uniform(-0.2, 0.2)));

using CartPoleParticle = Particle<CartPole, decltype(uncertainty), Balancer>;

int main(int argc, char** argv) {
  io::Experiment experiment{"cart_pole", "Balances a cart-pole through a noisy, lagged control loop; some particles fall."};
  experiment.defaults.particles = 200;
  experiment.defaults.duration = 10.0;
  experiment.defaults.out = "results/cart_pole";
  experiment.plots.telemetry_channel = "angle";
  return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {}, [](const io::CommonOptions& options) {
    ParticleOptions particle;
    particle.duration = options.duration;
    particle.sensor_noise.joint_position = 0.005;  // rad (and m)
    particle.sensor_noise.joint_velocity = 0.05;   // rad/s (and m/s)
    particle.control_lag = {0.06, 0.03};           // s: 60 ms +- 30 ms, re-drawn every iteration
    particle.nominal_first = true;
    return Ensemble<CartPoleParticle>(CartPoleParticle(uncertainty, {}, particle), options.particles, options.seed);
  });
}
