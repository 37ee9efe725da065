// arm_pick: the paper's "Assessing grasping plan robustness". Forty particles per plan (groups
// "path_A" and "path_B") of the 11-DoF arm picking a ball under pick_uncertainty, noisy encoders
// and a jittered control lag. Each particle runs its plan and then holds the ball for --duration
// seconds; it fails when, from the plan's end on, the ball is not held within 2 cm of where the
// plan puts it (the reason says how: dropped, left on the table, missed by so much). The summary
// gives each plan's success rate with its Wilson 95 % interval; the ball_z fan shows the lifts.
//
//   arm_pick [--particles N (per plan) --threads T --seed S --duration SECONDS (hold after the plan)
//             --out DIR --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/arm/arm.hpp>

#include <array>
#include <sstream>
#include <stdexcept>
#include <string>

using namespace partrace;
using namespace partrace::robots::arm;
using PickParticle = Particle<Arm, decltype(pick_uncertainty), PickController>;

/// The shortest hold (s) after the plan: long enough for every particle's own plan, whose first
/// move lasts a little longer or shorter on its perturbed arm, to end and be judged.
constexpr double shortest_hold = 0.2;

int main(int argc, char** argv) {
  io::Experiment experiment{"arm_pick", "Picks a ball with two plans on a perturbed 11-DoF arm and measures each plan's success rate."};
  experiment.defaults.particles = 40;
  experiment.defaults.duration = 1.0;
  experiment.defaults.out = "results/arm_pick";
  experiment.configuration["duration_meaning"] = "seconds the ball is held after each plan ends";
  experiment.configuration["success"] = "from the plan's end on, the ball held within 0.02 m of its planned position";
  experiment.plots.telemetry_channel = "ball_z";
  return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {}, [](const io::CommonOptions& options) {
    if (options.duration < shortest_hold) {
      std::ostringstream message;
      message << "--duration (the hold after the plan) must be at least " << shortest_hold << " s so that every pick is judged, got "
              << options.duration;
      throw std::invalid_argument(message.str());
    }
    ParticleOptions particle;
    particle.sensor_noise.joint_position = 2e-4;  // rad
    particle.sensor_noise.joint_velocity = 5e-3;  // rad/s
    particle.control_lag = {0.002, 0.001};        // s: 2 ms +- 1 ms
    Ensemble<PickParticle> ensemble(options.seed);
    const std::array<Plan, 2> plans{Plan::path_a, Plan::path_b};
    for (const Plan plan : plans) {
      const Params params = nominal(plan);
      particle.duration = plan_duration(robot_model(params), params) + options.duration;
      ensemble.add_group(std::string(to_string(plan)), options.particles, PickParticle(pick_uncertainty, params, particle));
    }
    return ensemble;
  });
}
