// The paper's passive dynamic walker experiment: 400 particles of Coleman and Ruina's 3D toy,
// every one of its 15 parameters drawn from N(mu, 0.05 mu) cut at 3 sigma, each started from its
// own walking cycle (a fixed-point search on its cycle map: two strides, since m1 != m2 makes the
// legs differ) and traced for 30 time units down the ramp. Each trace's metrics say whether its
// cycle was found and is linearly stable (cycle_found, cycle_spectral_radius, cycle_stable).
// Falls (hip below 0.8 l, or roll beyond pi/2) are circled on the roll fan and binned in the
// fall-time histogram; the sensitivity ranking says which parameters drive them.
//
// Units are nondimensional (g = 1, leg length l = 1): time in sqrt(l / g), so 30 units are about
// 29 steps (9.6 s for a 1 m leg).
//
//   walker_particles [--particles N --threads T --seed S --duration UNITS --out DIR --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/walker/walker.hpp>

#include <thread>

using namespace partrace;
using robots::walker::WalkerModel;
using Params = robots::walker::Params;

constexpr auto uncertainty = distributions(
    field<&Params::Ixx>("Ixx", normal_relative(0.05)), field<&Params::Iyy>("Iyy", normal_relative(0.05)),
    field<&Params::Izz>("Izz", normal_relative(0.05)), field<&Params::Ixy>("Ixy", normal_relative(0.05)),
    field<&Params::Ixz>("Ixz", normal_relative(0.05)), field<&Params::Iyz>("Iyz", normal_relative(0.05)),
    field<&Params::m1>("m1", normal_relative(0.05)), field<&Params::alpha>("alpha", normal_relative(0.05)),
    field<&Params::xcm>("xcm", normal_relative(0.05)), field<&Params::ycm>("ycm", normal_relative(0.05)),
    field<&Params::zcm>("zcm", normal_relative(0.05)), field<&Params::l>("l", normal_relative(0.05)),
    field<&Params::w>("w", normal_relative(0.05)), field<&Params::r>("r", normal_relative(0.05)),
    field<&Params::m2>("m2", normal_relative(0.05)));

using WalkerParticle = Particle<WalkerModel, decltype(uncertainty), PassiveController>;

int main(int argc, char** argv) {
  io::Experiment experiment{"passive_walker",
                            "Traces 400 perturbed passive walkers from their own walking cycles and finds which ones fall, and why."};
  experiment.defaults.particles = 400;
  experiment.defaults.duration = 30.0;
  experiment.defaults.threads = std::max(1u, std::thread::hardware_concurrency());
  experiment.defaults.out = "results/walker_particles";
  experiment.configuration["units"] = "nondimensional: g = 1, l = 1, time in sqrt(l/g)";
  experiment.configuration["uncertainty"] = "all 15 parameters N(mu, 0.05 mu) truncated at 3 sigma; inertia projected onto physical tensors";
  experiment.plots.telemetry_channel = "roll";
  return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {}, [](const io::CommonOptions& options) {
    ParticleOptions particle;
    particle.duration = options.duration;
    particle.time_step = robots::walker::time_step;
    particle.telemetry_period = 0.05;
    particle.nominal_first = true;
    return Ensemble<WalkerParticle>(WalkerParticle(uncertainty, Params{}, particle), options.particles, options.seed);
  });
}
