// The paper's stability map of the passive walker: a grid over the centre-of-mass offset xcm
// (from 0) and the leg mass m1 (from 1.0); each cell is one walker started from its own walking
// cycle and walked for 8 time units, coloured by how long it stays upright. Cells run in parallel.
//
// The boundary (--boundary). After the map, boundary search bisects between the 8 nearest pairs of
// cells that stay upright ("success") and fall ("failure"), to 0.02 cells, each point with its
// normal (search::find_boundaries over (xcm, m1), in units of one cell); they go to
// walker_boundary.csv. Through the nominal walker (xcm = 0, m1 = 1) it bisects up and down m1 to
// the first falling cell of the grid's xcm = 0 column: the interval of m1 in which the nominal's
// neighbours stay upright, and the robust change of m1, which moves the walker to that interval's
// middle (the paper reads "increase m1 by about 0.02" off its map). For the check it prints the same
// interval as the grid alone shows it (halfway between the last upright and the first falling
// cell), which a finer map (--cells, --m1-range) resolves without any bisection.
//
//   walker_stability_map [--cells N (per axis) --threads T --duration UNITS --out DIR --boundary --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/walker/walker.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace partrace;
using robots::walker::WalkerModel;
using Params = robots::walker::Params;

// Each cell's own parameters are its nominal ones; these zero-width distributions only record them.
constexpr auto cell_parameters = distributions(field<&Params::xcm>("xcm", offset_normal(0.0)), field<&Params::m1>("m1", offset_normal(0.0)));
using CellParticle = Particle<WalkerModel, decltype(cell_parameters), PassiveController>;

namespace {

/// The map's walker at any (xcm, m1) as a boundary problem: its outcome.
struct CellProblem {
  ParticleOptions options;
  std::uint64_t seed = 0;
  std::size_t dimensions() const { return 2; }
  std::string label(std::span<const double> x, std::size_t index) const {
    Params cell;
    cell.xcm = x[0];
    cell.m1 = x[1];
    return search::outcome_label(CellParticle(cell_parameters, cell, options).run(seed, index));
  }
};

/// The grid's cells as labelled points (xcm, m1).
std::vector<search::LabelledPoint> cell_points(const std::vector<Trace>& traces) {
  std::vector<search::LabelledPoint> points;
  for (const Trace& trace : traces) points.push_back({{*trace.parameter("xcm"), *trace.parameter("m1")}, search::outcome_label(trace), trace.index});
  return points;
}

/// The upright interval of m1 through the nominal cell along the xcm = 0 column, from the grid
/// alone (edges halfway between the last upright and the first falling cell; the grid's ends when
/// none falls) and by bisection from the nominal to those falling cells.
void report_nominal_interval(const CellProblem& problem, const std::vector<search::LabelledPoint>& points, double m1_step,
                             const search::BoundaryOptions& options) {
  std::optional<std::size_t> nominal;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::abs(points[i].x[0]) < 1e-12 && std::abs(points[i].x[1] - 1.0) < 1e-12) nominal = i;
  }
  if (!nominal || points[*nominal].label != "success") {
    std::printf("  the grid has no upright nominal cell (xcm = 0, m1 = 1): no robust change to give (use an odd --cells)\n");
    return;
  }
  double grid_edge[2];
  double bisected_edge[2];
  for (int side = 0; side < 2; ++side) {
    const double direction = side == 0 ? -1.0 : 1.0;
    std::optional<std::size_t> falling;
    double last_upright = 1.0;
    for (int step = 1;; ++step) {
      const double m1 = 1.0 + direction * step * m1_step;
      std::optional<std::size_t> cell;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (std::abs(points[i].x[0]) < 1e-12 && std::abs(points[i].x[1] - m1) < 1e-9) cell = i;
      }
      if (!cell) break;
      if (points[*cell].label != "success") {
        falling = cell;
        break;
      }
      last_upright = m1;
    }
    if (!falling) {
      grid_edge[side] = bisected_edge[side] = last_upright;
      std::printf("  no falling cell %s the nominal in the xcm = 0 column: the interval is cut at the grid's end\n", side == 0 ? "below" : "above");
      continue;
    }
    grid_edge[side] = last_upright + 0.5 * direction * m1_step;
    search::BoundaryOptions one = options;
    one.max_pairs = 1;
    one.normal_step = 0.0;
    const std::vector<search::BoundaryPoint> found =
        search::find_boundaries(problem, {points[*nominal], points[*falling]}, {1.0, m1_step}, one);
    bisected_edge[side] = found.empty() ? grid_edge[side] : found.front().point[1];
  }
  const double middle = 0.5 * (bisected_edge[0] + bisected_edge[1]);
  std::printf("  upright m1 interval through the nominal (xcm = 0): by bisection %.4f to %.4f, from the grid alone %.4f to %.4f\n", bisected_edge[0],
              bisected_edge[1], grid_edge[0], grid_edge[1]);
  std::printf("  robust change: m1 %+.4f (to the middle %.4f of the bisected interval; from the grid alone %+.4f)\n", middle - 1.0, middle,
              0.5 * (grid_edge[0] + grid_edge[1]) - 1.0);
  std::fflush(stdout);
}

/// The boundary search of --boundary (see the file comment) into the run's folder; throws
/// std::runtime_error when the table cannot be written.
void report_boundary(const io::FinishedRun& run, const CellProblem& problem, double xcm_step, double m1_step, int threads) {
  const std::vector<search::LabelledPoint> points = cell_points(run.traces);
  search::BoundaryOptions options;
  options.tolerance = 0.02;  // cells
  options.max_pairs = 8;
  options.normal_step = 0.25;  // cells
  options.normal_iterations = 1;
  options.threads = threads;
  report_nominal_interval(problem, points, m1_step, options);
  const std::vector<search::BoundaryPoint> boundaries = search::find_boundaries(problem, points, {xcm_step, m1_step}, options);
  std::printf("walker boundary: %zu points between upright and falling cells (tolerance 0.02 cells; normals in cells, toward the second label)\n",
              boundaries.size());
  const std::filesystem::path path = run.folder / "walker_boundary.csv";
  std::ofstream table(path);
  table << "xcm,m1,normal_xcm,normal_m1,inside_label,outside_label,evaluations\n";
  for (const search::BoundaryPoint& point : boundaries) {
    const double nx = point.normal.empty() ? 0.0 : point.normal[0];
    const double nm = point.normal.empty() ? 0.0 : point.normal[1];
    std::printf("  xcm %+.4f m1 %.4f  normal (%+.2f, %+.2f)  %s -> %s\n", point.point[0], point.point[1], nx, nm, point.inside_label.c_str(),
                point.outside_label.c_str());
    char line[256];
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.4f,%.4f,%s,%s,%zu\n", point.point[0], point.point[1], nx, nm, point.inside_label.c_str(),
                  point.outside_label.c_str(), point.evaluations);
    table << line;
  }
  if (!table.flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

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
  bool boundary = false;
  CellProblem problem;
  int threads = 1;
  experiment.after_analysis = [&](const io::FinishedRun& run) {
    if (!boundary) return;
    const double spacing = cells > 1 ? 2.0 / static_cast<double>(cells - 1) : 1.0;
    report_boundary(run, problem, spacing * xcm_range, spacing * m1_range, threads);
  };
  return io::run_experiment(
      argc, argv, experiment,
      [&](io::CommandLine& command_line) {
        command_line.add_option("--cells", "N", "grid cells per axis", &cells);
        command_line.add_option("--xcm-range", "L", "xcm spans [-L, L] (l)", &xcm_range);
        command_line.add_option("--m1-range", "M", "m1 spans [1 - M, 1 + M]", &m1_range);
        command_line.add_flag("--boundary", "after the map, bisect between upright and falling cells and give the robust change of m1", &boundary);
      },
      [&](const io::CommonOptions& options) {
        const auto grid = grid_design(GridAxis{-xcm_range, xcm_range, cells}, GridAxis{1.0 - m1_range, 1.0 + m1_range, cells});
        ParticleOptions particle;
        particle.duration = options.duration;
        particle.time_step = robots::walker::time_step;
        particle.telemetry_period = 0.05;
        problem = {particle, options.seed};
        threads = static_cast<int>(options.threads);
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
