// The paper's gait-period experiment: Links walks a circle of one foot (0.3048 m) diameter at
// 0.05 m/s for 20 s with gait periods of 0.6, 0.8, 1.0, 1.2 and 1.5 s, 24 particles per period.
// The summary gives each period's falls and their Kaplan-Meier time to fall; the roll fan shows
// the body rocking, and time_to_failure_sweep.png the mean time to fall against the gait period
// (the paper's figure).
//
//   quadruped_gait [--particles N (per gait period) --threads T --seed S --duration SECONDS --out DIR
//                   --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/quadruped/quadruped.hpp>

#include <array>
#include <string>

using namespace partrace;
using namespace partrace::robots::quadruped;

namespace {
constexpr std::array<double, 5> gait_periods{0.6, 0.8, 1.0, 1.2, 1.5};  // s
}  // namespace

int main(int argc, char** argv) {
  io::Experiment experiment{"quadruped_gait", "Walks the Links quadruped around a one-foot circle with five gait periods and finds which fall."};
  experiment.defaults.particles = 24;
  experiment.defaults.duration = 20.0;
  experiment.defaults.out = "results/quadruped_gait";
  experiment.configuration["circle"] = "0.3048 m diameter at 0.05 m/s: one lap in about 19 s";
  experiment.plots.telemetry_channel = "roll";
  experiment.plots.group_sweep = io::GroupSweepPlot{"gait period (s)", {gait_periods.begin(), gait_periods.end()}};
  return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {}, [](const io::CommonOptions& options) {
    ParticleOptions particle;
    particle.duration = options.duration;
    particle.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2, .orientation = 1e-3, .angular_velocity = 1e-2};
    particle.control_lag = {0.002, 0.0005};  // s: 2 ms +- 0.5 ms
    Ensemble<LinksParticle> ensemble(options.seed);
    for (const double period : gait_periods) {
      Params nominal;
      nominal.task.gait_period = period;
      nominal.task.forward_speed = 0.05;              // m/s
      nominal.task.yaw_rate = 0.05 / (0.5 * 0.3048);  // rad/s: forward speed over the circle's radius
      ensemble.add_group("gait_period=" + std::to_string(period).substr(0, 3), options.particles,
                         LinksParticle(links_uncertainty, nominal, particle));
    }
    return ensemble;
  });
}
