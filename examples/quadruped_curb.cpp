// The paper's grazing-bifurcation experiment: Links, trotting with a 0.6 s gait period, turns into
// a 0.03 m curb at -0.75 rad/s with foot step heights of 0.02, 0.03 and 0.04 m, 24 particles per
// step height for 2 s. A foot that grazes the curb starts a contact sequence of its own, so the
// summary's clusters separate the curb strikes from the clean steps; the yaw fan shows the turn.
//
//   quadruped_curb [--particles N (per step height) --threads T --seed S --duration SECONDS --out DIR
//                   --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/quadruped/quadruped.hpp>

#include <array>
#include <string>

using namespace partrace;
using namespace partrace::robots::quadruped;

int main(int argc, char** argv) {
  io::Experiment experiment{"quadruped_curb", "Turns the Links quadruped into a curb with three foot step heights and finds which steps strike it."};
  experiment.defaults.particles = 24;
  experiment.defaults.duration = 2.0;
  experiment.defaults.out = "results/quadruped_curb";
  experiment.configuration["curb"] = "0.03 m curb; gait period 0.6 s; yaw rate -0.75 rad/s";
  experiment.plots.telemetry_channel = "yaw";
  return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {}, [](const io::CommonOptions& options) {
    ParticleOptions particle;
    particle.duration = options.duration;
    particle.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2, .orientation = 1e-3, .angular_velocity = 1e-2};
    particle.control_lag = {0.002, 0.0005};  // s: 2 ms +- 0.5 ms
    Ensemble<LinksParticle> ensemble(options.seed);
    const std::array<double, 3> step_heights{0.02, 0.03, 0.04};  // m
    for (const double step_height : step_heights) {
      Params nominal;
      nominal.curb = true;
      nominal.yaw_rate = -0.75;
      nominal.gait_period = 0.6;
      nominal.step_height = step_height;
      ensemble.add_group("step_height=" + std::to_string(step_height).substr(0, 4), options.particles,
                         LinksParticle(links_uncertainty, nominal, particle));
    }
    return ensemble;
  });
}
