// The paper's stability map of the passive walker: a grid over the centre-of-mass offset xcm
// (from 0) and the leg mass m1 (from 1.0); each cell is one walker started from its own walking
// cycle and walked for 8 time units, coloured by how long it stays upright. Cells run in parallel.
//
// The boundary (--boundary). After the map, every xcm column of the grid is bisected, to 0.02
// cells, between its last upright and first falling cell on each side of its upright run (the one
// through its upright cell nearest m1 = 1): points of the boundary across the (xcm, m1) plane, each
// checked against the grid's ridge (it must lie between those two cells) and given a normal from
// the same edge in the neighbouring columns (in units of one cell, upright toward falling). They
// go to walker_boundary.csv. The xcm = 0 column gives the interval of m1 in which the nominal
// walker's neighbours stay upright, and the robust change of m1, which moves the walker to that
// interval's middle (the paper reads "increase m1 by about 0.02" off its map). For the check it
// prints the same interval as the grid alone shows it (halfway between the last upright and the
// first falling cell), which a finer map (--cells, --m1-range) resolves without any bisection.
// Every bisection step is a walker that finds its own cycle first, 7 per edge (one to confirm the
// falling cell, six halvings), two edges per column with an upright cell: the default 11 x 11 map
// adds 98 simulations to its 121, minutes rather than seconds.
//
//   walker_stability_map [--cells N (per axis) --threads T --duration UNITS --out DIR --boundary --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/walker/walker.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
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

/// One edge of a grid column's upright run of m1: the grid's bracket (its last upright and first
/// falling cell) and the switch bisected between them, with the normal from the neighbouring
/// columns' edges.
struct ColumnEdge {
  double xcm = 0.0;
  bool below = true;                             ///< the run's lower edge (falling at smaller m1), else its upper edge
  std::size_t upright = 0;                       ///< the last upright cell (index into the points)
  std::size_t falling = 0;                       ///< the first falling cell
  std::optional<search::BoundaryPoint> switch_;  ///< the bisected switch (nothing if the two cells differ by noise alone)
  std::optional<std::array<double, 2>> normal;   ///< unit normal in cells (xcm, m1), upright toward falling
};

/// The cells of each xcm column, by increasing m1, columns by increasing xcm.
std::vector<std::vector<std::size_t>> grid_columns(const std::vector<search::LabelledPoint>& points) {
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a].x < points[b].x; });
  std::vector<std::vector<std::size_t>> columns;
  for (std::size_t i : order) {
    if (columns.empty() || std::abs(points[columns.back().front()].x[0] - points[i].x[0]) > 1e-12) columns.emplace_back();
    columns.back().push_back(i);
  }
  return columns;
}

/// The edges of every column's upright run through its upright cell nearest m1 = 1, bisected
/// between the grid's last upright and first falling cell (in parallel), each edge's normal from
/// the same edge in the neighbouring columns: perpendicular to their central difference (one-sided
/// at the grid's side or a gap), as search/boundary_search.hpp takes its normals, one cell apart.
std::vector<ColumnEdge> column_edges(const CellProblem& problem, const std::vector<search::LabelledPoint>& points, double xcm_step, double m1_step,
                                     const search::BoundaryOptions& options) {
  std::vector<ColumnEdge> edges;
  for (const std::vector<std::size_t>& column : grid_columns(points)) {
    std::optional<std::size_t> start;
    for (std::size_t k = 0; k < column.size(); ++k) {
      if (points[column[k]].label != "success") continue;
      if (!start || std::abs(points[column[k]].x[1] - 1.0) < std::abs(points[column[*start]].x[1] - 1.0)) start = k;
    }
    if (!start) continue;
    for (const bool below : {true, false}) {
      std::size_t k = *start;
      while (below ? k > 0 : k + 1 < column.size()) {
        const std::size_t next = below ? k - 1 : k + 1;
        if (points[column[next]].label != "success") {
          edges.push_back({points[column[k]].x[0], below, column[k], column[next], std::nullopt, std::nullopt});
          break;
        }
        k = next;
      }
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const ColumnEdge& edge : edges) pairs.emplace_back(edge.upright, edge.falling);
  search::BoundaryOptions bisection = options;
  bisection.normal_step = 0.0;  // the normals come from the neighbouring columns
  std::vector<std::optional<search::BoundaryPoint>> switches = search::boundaries_between(problem, points, pairs, {xcm_step, m1_step}, bisection);
  for (std::size_t e = 0; e < edges.size(); ++e) edges[e].switch_ = std::move(switches[e]);
  // The same edge one column to each side, if it was bisected.
  const auto neighbour = [&](const ColumnEdge& edge, double direction) -> const search::BoundaryPoint* {
    for (const ColumnEdge& other : edges) {
      if (other.below == edge.below && other.switch_ && std::abs(other.xcm - (edge.xcm + direction * xcm_step)) < 1e-9 * xcm_step) return &*other.switch_;
    }
    return nullptr;
  };
  for (ColumnEdge& edge : edges) {
    if (!edge.switch_) continue;
    const search::BoundaryPoint* left = neighbour(edge, -1.0);
    const search::BoundaryPoint* right = neighbour(edge, 1.0);
    if (left == nullptr && right == nullptr) continue;
    const std::vector<double>& from = left != nullptr ? left->point : edge.switch_->point;
    const std::vector<double>& to = right != nullptr ? right->point : edge.switch_->point;
    const double tangent_xcm = (to[0] - from[0]) / xcm_step;
    const double tangent_m1 = (to[1] - from[1]) / m1_step;
    const double length = std::hypot(tangent_xcm, tangent_m1);
    std::array<double, 2> normal{-tangent_m1 / length, tangent_xcm / length};
    // Upright toward falling: the falling cell lies at smaller m1 below the run, larger above.
    if ((normal[1] < 0.0) != edge.below) normal = {-normal[0], -normal[1]};
    edge.normal = normal;
  }
  return edges;
}

/// The upright interval of m1 through the nominal cell (xcm = 0, m1 = 1) from its column's edges,
/// by bisection and from the grid alone (halfway between the last upright and the first falling
/// cell; the grid's end when none falls), and the robust change of m1 to the bisected middle.
void report_nominal_interval(const std::vector<search::LabelledPoint>& points, const std::vector<ColumnEdge>& edges, double m1_step) {
  const auto nominal = std::find_if(points.begin(), points.end(),
                                    [](const search::LabelledPoint& p) { return std::abs(p.x[0]) < 1e-12 && std::abs(p.x[1] - 1.0) < 1e-12; });
  if (nominal == points.end() || nominal->label != "success") {
    std::printf("  the grid has no upright nominal cell (xcm = 0, m1 = 1): no robust change to give (use an odd --cells)\n");
    return;
  }
  double grid_edge[2];
  double bisected_edge[2];
  for (int side = 0; side < 2; ++side) {
    const bool below = side == 0;
    const auto edge = std::find_if(edges.begin(), edges.end(), [&](const ColumnEdge& e) { return std::abs(e.xcm) < 1e-12 && e.below == below; });
    if (edge == edges.end()) {
      double end = 1.0;
      for (const search::LabelledPoint& point : points) {
        if (std::abs(point.x[0]) < 1e-12) end = below ? std::min(end, point.x[1]) : std::max(end, point.x[1]);
      }
      grid_edge[side] = bisected_edge[side] = end;
      std::printf("  no falling cell %s the nominal in the xcm = 0 column: the interval is cut at the grid's end\n", below ? "below" : "above");
      continue;
    }
    grid_edge[side] = points[edge->upright].x[1] + (below ? -0.5 : 0.5) * m1_step;
    bisected_edge[side] = edge->switch_ ? edge->switch_->point[1] : grid_edge[side];
  }
  const double middle = 0.5 * (bisected_edge[0] + bisected_edge[1]);
  std::printf("  upright m1 interval through the nominal (xcm = 0): by bisection %.4f to %.4f, from the grid alone %.4f to %.4f\n", bisected_edge[0],
              bisected_edge[1], grid_edge[0], grid_edge[1]);
  std::printf("  robust change: m1 %+.4f (to the middle %.4f of the bisected interval; from the grid alone %+.4f)\n", middle - 1.0, middle,
              0.5 * (grid_edge[0] + grid_edge[1]) - 1.0);
}

/// The boundary search of --boundary (see the file comment) into the run's folder; throws
/// std::runtime_error when the table cannot be written.
void report_boundary(const io::FinishedRun& run, const CellProblem& problem, double xcm_step, double m1_step, int threads) {
  const std::vector<search::LabelledPoint> points = cell_points(run.traces);
  search::BoundaryOptions options;
  options.tolerance = 0.02;  // cells
  options.threads = threads;
  const std::vector<ColumnEdge> edges = column_edges(problem, points, xcm_step, m1_step, options);
  report_nominal_interval(points, edges, m1_step);
  std::size_t evaluations = 0;
  std::size_t within = 0;
  std::size_t bisected = 0;
  for (const ColumnEdge& edge : edges) {
    if (!edge.switch_) continue;
    ++bisected;
    evaluations += edge.switch_->evaluations;
    const double m1 = edge.switch_->point[1];
    within += std::min(points[edge.upright].x[1], points[edge.falling].x[1]) < m1 && m1 < std::max(points[edge.upright].x[1], points[edge.falling].x[1]);
  }
  std::printf("walker boundary: %zu column edges bisected to 0.02 cells (%zu simulations), %zu of them between their column's last upright and "
              "first falling cell; normals in cells, upright toward falling\n",
              bisected, evaluations, within);
  const std::filesystem::path path = run.folder / "walker_boundary.csv";
  std::ofstream table(path);
  table << "xcm,edge,m1,normal_xcm,normal_m1,grid_upright_m1,grid_falling_m1,offset_from_grid_halfway_cells,evaluations\n";
  for (const ColumnEdge& edge : edges) {
    if (!edge.switch_) continue;
    const double upright = points[edge.upright].x[1];
    const double falling = points[edge.falling].x[1];
    const double offset = (edge.switch_->point[1] - 0.5 * (upright + falling)) / m1_step;
    // Without a neighbouring column's edge there is no normal: empty fields in the table.
    char normal[64] = "no neighbouring edge";
    char normal_fields[64] = ",";
    if (edge.normal) {
      std::snprintf(normal, sizeof normal, "(%+.2f, %+.2f)", (*edge.normal)[0], (*edge.normal)[1]);
      std::snprintf(normal_fields, sizeof normal_fields, "%.4f,%.4f", (*edge.normal)[0], (*edge.normal)[1]);
    }
    std::printf("  xcm %+.4f %s edge: m1 %.4f (grid: upright %.2f, falling %.2f; %+.2f cells from halfway)  normal %s\n", edge.xcm,
                edge.below ? "lower" : "upper", edge.switch_->point[1], upright, falling, offset, normal);
    char line[256];
    std::snprintf(line, sizeof line, "%.6f,%s,%.6f,%s,%.6f,%.6f,%.4f,%zu\n", edge.xcm, edge.below ? "lower" : "upper", edge.switch_->point[1],
                  normal_fields, upright, falling, offset, edge.switch_->evaluations);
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
