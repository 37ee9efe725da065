// The paper's stability map of the passive walker: a grid over the centre-of-mass offset xcm
// (from 0) and the leg mass m1 (from 1.0); each cell is one walker started from its own walking
// cycle and walked for 8 time units, coloured by how long it stays upright. Cells run in parallel.
//
//   walker_stability_map [--cells N (per axis) --threads T --duration UNITS --out DIR --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/walker/walker.hpp>

#include <thread>

using namespace partrace;
using robots::walker::WalkerModel;
using Params = robots::walker::Params;

// Each cell's own parameters are its nominal ones; these zero-width distributions only record them.
constexpr auto cell_parameters = distributions(field<&Params::xcm>("xcm", offset_normal(0.0)), field<&Params::m1>("m1", offset_normal(0.0)));
using CellParticle = Particle<WalkerModel, decltype(cell_parameters), PassiveController>;

int main(int argc, char** argv) {
  io::Experiment experiment{"walker_stability_map", "Maps how long the passive walker stays upright over a grid of xcm and m1."};
  experiment.defaults.duration = 8.0;
  experiment.defaults.threads = std::max(1u, std::thread::hardware_concurrency());
  experiment.defaults.out = "results/walker_stability_map";
  experiment.plots.telemetry_channel = "roll";
  experiment.plots.heat_map = io::HeatMapPlot{"xcm", "m1", "upright time (sqrt(l/g))", {}};
  std::size_t cells = 11;
  double xcm_range = 0.02;
  double m1_range = 0.2;
  return io::run_experiment(
      argc, argv, experiment,
      [&](io::CommandLine& command_line) {
        command_line.add_option("--cells", "N", "grid cells per axis", &cells);
        command_line.add_option("--xcm-range", "L", "xcm spans [-L, L] (l)", &xcm_range);
        command_line.add_option("--m1-range", "M", "m1 spans [1 - M, 1 + M]", &m1_range);
      },
      [&](const io::CommonOptions& options) {
        const auto grid = grid_design(GridAxis{-xcm_range, xcm_range, cells}, GridAxis{1.0 - m1_range, 1.0 + m1_range, cells});
        ParticleOptions particle;
        particle.duration = options.duration;
        particle.time_step = robots::walker::time_step;
        particle.telemetry_period = 0.05;
        Ensemble<CellParticle> ensemble(options.seed);
        for (std::size_t i = 0; i < grid.size(); ++i) {
          const auto point = grid.point(i);
          Params cell;
          cell.xcm = point[0];
          cell.m1 = point[1];
          ensemble.add_group("cell_" + std::to_string(i), 1, CellParticle(cell_parameters, cell, particle));
        }
        return ensemble;
      });
}
