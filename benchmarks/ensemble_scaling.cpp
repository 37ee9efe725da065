// Ensemble throughput on 1 and 2 threads, parallel efficiency, and peak memory per particle in
// flight, for the cart-pole of the tutorial (examples/custom_particle.cpp, copied here so the
// benchmark does not change when the tutorial does). Prints one JSON object per line:
//
//   {"threads", "particles", "duration", "wall_s", "particles_per_second", "mean_simulated_s", "steps_per_second"}   (per thread count)
//   {"parallel_efficiency"}                                   rate(2 threads) / (2 rate(1 thread))
//   {"particles_in_flight", "peak_bytes_per_particle", "trace_bytes_per_particle"}
//
// Memory: the process's resident high-water mark (VmHWM, /proc/self/status) above its resident
// size before an ensemble of exactly two particles on two threads, divided by those two particles;
// it includes their traces, whose size is printed beside it.
//
//   build/release/benchmarks/ensemble_scaling [--particles N] [--duration SECONDS]

#include <partrace/partrace.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace {

using namespace partrace;

/// The tutorial's cart-pole: a cart on a rail (prismatic, x) carrying a hinged pole (about y).
struct CartPole {
  struct Params {
    double cart_mass = 1.0;      ///< kg
    double pole_mass = 0.2;      ///< kg
    double pole_length = 0.6;    ///< m
    double initial_angle = 0.0;  ///< rad from upright
  };
  static World build_world(const Params& p) {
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
  static std::vector<std::string> channel_names() { return {"angle", "cart_position"}; }
  static void record(const World&, const State& x, double, std::span<double> channels) {
    channels[0] = x.q(1);
    channels[1] = x.q(0);
  }
  static std::optional<std::string> failure(const World&, const State& x, double) {
    if (std::abs(x.q(1)) > 1.4) return "the pole fell";
    return std::nullopt;
  }
};

/// The tutorial's PD balancer on noisy sensors, every 10 ms.
struct Balancer {
  explicit Balancer(const CartPole::Params&) {}
  double period() const { return 0.01; }  // s
  void control(const SensorReadings& sensors, Eigen::Ref<Eigen::VectorXd> force) {
    const auto& q = sensors.joint_position;
    const auto& v = sensors.joint_velocity;
    force(0) = 40.0 * q(1) + 8.0 * v(1) + 1.0 * q(0) + 2.0 * v(0);  // N on the cart
  }
};

constexpr auto uncertainty = distributions(field<&CartPole::Params::pole_length>("pole_length", normal_relative(0.15)),
                                           field<&CartPole::Params::pole_mass>("pole_mass", normal_relative(0.2)),
                                           field<&CartPole::Params::initial_angle>("initial_angle", uniform(-0.2, 0.2)));

using CartPoleParticle = Particle<CartPole, decltype(uncertainty), Balancer>;

/// An ensemble of `particles` cart-poles traced for `duration` seconds, as the tutorial sets them up.
Ensemble<CartPoleParticle> make_ensemble(std::size_t particles, double duration) {
  ParticleOptions options;
  options.duration = duration;
  options.sensor_noise.joint_position = 0.005;  // rad (and m)
  options.sensor_noise.joint_velocity = 0.05;   // rad/s (and m/s)
  options.control_lag = {0.06, 0.03};           // s
  options.nominal_first = true;
  return Ensemble<CartPoleParticle>(CartPoleParticle(uncertainty, {}, options), particles, 1);
}

/// A field of /proc/self/status in bytes ("VmRSS", "VmHWM"; the file gives kB).
double status_bytes(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field + ":", 0) == 0) return 1024.0 * std::atof(line.c_str() + field.size() + 1);
  }
  throw std::runtime_error("ensemble_scaling: /proc/self/status has no " + field);
}

/// Bytes held by the telemetry, events and final state of `trace`.
double trace_bytes(const Trace& trace) {
  return static_cast<double>(sizeof(double) * (trace.telemetry.times.size() + trace.telemetry.values.size() + trace.final_state.size()) +
                             sizeof(TraceEvent) * trace.events.size());
}

/// Particles per second of `ensemble` on `threads` threads; prints its JSON line.
double measure_rate(const Ensemble<CartPoleParticle>& ensemble, int threads, double duration, double time_step) {
  Execution execution;
  execution.threads = threads;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Trace> traces = ensemble.run(execution);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double simulated = 0.0;  // s, over all particles: a particle whose pole fell ends early
  for (const Trace& trace : traces) simulated += trace.end_time;
  const double rate = static_cast<double>(traces.size()) / wall;
  std::printf(
      "{\"threads\": %d, \"particles\": %zu, \"duration\": %g, \"wall_s\": %.3f, \"particles_per_second\": %.2f, "
      "\"mean_simulated_s\": %.3f, \"steps_per_second\": %.0f}\n",
      threads, traces.size(), duration, wall, rate, simulated / static_cast<double>(traces.size()), simulated / time_step / wall);
  std::fflush(stdout);
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t particles = 2000;
  double duration = 5.0;  // s of simulated time per particle
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--particles") == 0 && i + 1 < argc) {
      particles = static_cast<std::size_t>(std::atol(argv[++i]));
    } else if (std::strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
      duration = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--particles N (default 2000)] [--duration SECONDS (default 5)]\n", argv[0]);
      return 2;
    }
  }
  if (particles < 2 || !(duration > 0.0)) {
    std::fprintf(stderr, "ensemble_scaling: need --particles >= 2 and --duration > 0\n");
    return 2;
  }
  try {
    // Memory first, while the high-water mark is still near the resident size.
    const int in_flight = 2;
    const Ensemble<CartPoleParticle> pair = make_ensemble(in_flight, duration);
    const double resident_before = status_bytes("VmRSS");
    Execution both;
    both.threads = in_flight;
    const std::vector<Trace> pair_traces = pair.run(both);
    const double peak = status_bytes("VmHWM");
    const double kept = (trace_bytes(pair_traces[0]) + trace_bytes(pair_traces[1])) / in_flight;

    const Ensemble<CartPoleParticle> ensemble = make_ensemble(particles, duration);
    const double time_step = ensemble.groups().front().particle.options().time_step;
    const double one_thread = measure_rate(ensemble, 1, duration, time_step);
    const double two_threads = measure_rate(ensemble, 2, duration, time_step);
    std::printf("{\"parallel_efficiency\": %.3f}\n", two_threads / (2.0 * one_thread));
    std::printf("{\"particles_in_flight\": %d, \"peak_bytes_per_particle\": %.0f, \"trace_bytes_per_particle\": %.0f}\n", in_flight,
                std::max(0.0, peak - resident_before) / in_flight, kept);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ensemble_scaling: %s\n", error.what());
    return 1;
  }
  return 0;
}
