// The paper's grazing-bifurcation experiment ("Detecting grazing bifurcation for a quadruped"):
// Links walks (gait period 0.6 s) and turns at -0.75 rad/s into a 0.03 m curb with foot step heights
// of 0.02, 0.03 and 0.04 m, 24 particles per step height for 2 s. A strike is any contact of the
// robot with the curb.
//
// The scene. The paper's figure shows the robot stepping *over* the obstacle or *into* it, and the
// contact sequence of its clearing traces has no obstacle contact at all ({RH/ground, LH/ground,
// RF/ground, LF/ground}) while a striking trace adds one (RF/obstacle, then RF/ground): a cleared
// foot lands on the ground beyond the curb, never on top of it. So the curb is a sill the feet
// step across (a strip 3 mm thick, 0.03 m tall, 0.3 m long), not a platform to climb. It runs from
// beside the robot's right flank, between its right feet, out to the right (Params' curb
// defaults), so that the first step of the right front foot crosses it mid-swing at about 0.38 s;
// while the robot turns, no other part of it comes near the sill.
//
// The command. Turning clockwise in place, the right front foot steps only 5 cm: too little to lift
// off and land clear of a sill when the start pose is uncertain by +-1 cm. So the base also backs
// up at 0.06 m/s, pivoting about a point 8 cm to its left, and the right front foot, on the outside
// of the turn, steps 8 cm. Two settings of the walk make the swing foot's height the step height:
// the swing feet are levelled (Params::level_swing_feet; without it the foot dips with the base as
// it tips toward the lifted corner, and a 0.03 m step lifts it only about 0.027 m), and the base
// sways 3 mm away from the lifted foot (Params::sway), which lessens its tipping onto that corner
// and the creep of the stance feet back toward the sill.
//
// The uncertainty. The policies differ in step height "with parameters otherwise fixed", and the
// paper counts the search as one over the quadruped's 36-dimensional state: the particles sample
// the initial state (links_initial_state_uncertainty: base pose +-0.01 m and rad, joint angles
// N(0, 0.01) rad, velocities +-0.01), with noisy encoders and IMU and a jittered control lag. The
// physics steps at the paper's 0.5 ms.
//
// What happens. At 0.04 m every foot, shin and stance position keeps at least 4 mm from the sill
// and the robot keeps turning; at 0.02 m the foot, then the shin, runs into the sill, the foot is
// caught behind it step after step and the turn stops; at 0.03 m the foot's lowest point passes within half a
// millimetre of the sill's top edge, so whether it grazes it is decided by the sampled start.
//
// The analysis clusters the contact sequences of the crossing step (0.25 to 0.7 s, the paper's
// sequences; AnalysisOptions::sequence_begin and sequence_end), so summary.json's clusters are
// those. After the run the strike rate of each step height is printed with its Wilson 95 %
// interval, with those clusters and the clusters of the whole traces, each with how many of its
// traces struck; every particle's first strike is written to curb_strikes.csv and each step
// height's strike rate with its interval to curb_strike_rates.csv in the output folder.
//
// The switching step height (--step-boundary). Every particle of the run, whatever its group, is
// one draw of the start; keeping its start and its noise streams, the step height is bisected
// between 0.02 m (strikes) and 0.04 m (clears) to 0.1 mm, labelled by whether any contact with the
// curb begins (search::design_boundaries with search::touch_label("obstacle")). Each particle so
// gets the height h* at which striking turns into clearing, with the contact pairs that differ on
// the two sides; they go to curb_step_boundary.csv. The check against plain Monte Carlo: at each
// step height d, the fraction of the *other* groups' particles with h* above d (they strike at d)
// against the strike rate that d's own group measured, both with Wilson 95 % intervals, and for
// d's own particles whether h* > d says what their trace at d did. `--search boundary` bisects
// within each group between striking and clearing starts (the same label).
//
//   quadruped_curb [--particles N (per step height) --threads T --seed S --duration SECONDS --out DIR
//                   --step-boundary --search boundary --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/quadruped/quadruped.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <span>
#include <string>
#include <vector>

using namespace partrace;
using namespace partrace::robots::quadruped;

namespace {

/// s: the step that crosses the curb. The right front foot swings from 0.3 to 0.45 s (a quarter of
/// the 0.6 s period); the window adds the touchdowns either side of that swing (the right hind
/// foot's before, the left feet's after), so that its contact sequence is the one the paper lists.
constexpr double crossing_step_begin = 0.25;
constexpr double crossing_step_end = 0.7;

/// m: the experiment's step heights.
constexpr std::array<double, 3> step_heights{0.02, 0.03, 0.04};

/// The particle of one step-height group (see main).
LinksInitialStateParticle curb_particle(double step_height, const io::CommonOptions& options) {
  ParticleOptions particle;
  particle.duration = options.duration;
  particle.time_step = 5e-4;  // s: the paper's step
  particle.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2, .orientation = 1e-3, .angular_velocity = 1e-2};
  particle.control_lag = {0.002, 0.0005};  // s: 2 ms +- 0.5 ms
  Params nominal;
  nominal.task = curb_crossing_task(step_height);
  return LinksInitialStateParticle(links_initial_state_uncertainty, nominal, particle);
}

/// Sets the step height (m), the one design coordinate of the step-boundary search.
void set_step_height(Params& params, std::span<const double> design) { params.task.step_height = design[0]; }

/// The first contact of the robot with the curb in `trace`, if any.
std::optional<TraceEvent> first_strike(const Trace& trace) {
  std::optional<TraceEvent> first;
  for (const TraceEvent& event : trace.events) {
    const bool with_curb = event.shape_a == "obstacle" || event.shape_b == "obstacle";
    if (event.kind == contact::ContactEventKind::begin && with_curb && (!first || event.time < first->time)) first = event;
  }
  return first;
}

/// Prints `clusters` with how many of their traces struck the curb.
void print_clusters(const std::vector<analysis::SequenceCluster>& clusters, const std::set<std::size_t>& struck, bool with_signature) {
  for (const analysis::SequenceCluster& cluster : clusters) {
    std::size_t strikes = 0;
    for (std::size_t index : cluster.particles) strikes += struck.contains(index) ? 1 : 0;
    std::printf("    %2zu traces, %2zu striking%s%s%s\n", cluster.size(), strikes, cluster.novel ? " (novel)" : "", with_signature ? ": " : "",
                with_signature ? cluster.signature.c_str() : "");
  }
}

/// Prints one step height's strike rate and contact-sequence clusters (of the crossing steps, as
/// in summary.json, and of the whole traces) to stdout, and writes one line per particle to `table`
/// and the strike rate with its interval to `rates`.
void report_group(const analysis::TraceGroup& group, const analysis::AnalysisOptions& options, std::ostream& table, std::ostream& rates) {
  std::set<std::size_t> struck;
  for (const Trace* trace : group.traces) {
    const std::optional<TraceEvent> strike = first_strike(*trace);
    if (strike) struck.insert(trace->index);
    char line[160];
    std::snprintf(line, sizeof line, "%zu,%s,%d,%.4f,%s\n", trace->index, group.name.c_str(), strike ? 1 : 0, strike ? strike->time : 0.0,
                  strike ? strike->pair().c_str() : "");
    table << line;
  }
  const std::size_t count = group.traces.size();
  const analysis::ProportionInterval interval = analysis::wilson_interval(struck.size(), count);
  std::printf("%s: %zu of %zu strike the curb: %.1f %% (95 %% CI %.1f-%.1f %%)\n", group.name.c_str(), struck.size(), count,
              count > 0 ? 100.0 * static_cast<double>(struck.size()) / static_cast<double>(count) : 0.0, 100.0 * interval.low,
              100.0 * interval.high);
  char rate_line[160];
  std::snprintf(rate_line, sizeof rate_line, "%s,%zu,%zu,%.6f,%.6f,%.6f\n", group.name.c_str(), struck.size(), count,
                count > 0 ? static_cast<double>(struck.size()) / static_cast<double>(count) : 0.0, interval.low, interval.high);
  rates << rate_line;
  const std::vector<analysis::SequenceCluster> crossing = analysis::cluster_sequences(group.traces, options);
  std::printf("  %zu clusters of the crossing step's contact sequences (%.2f to %.2f s, summary.json)\n", crossing.size(),
              options.sequence_begin, options.sequence_end);
  print_clusters(crossing, struck, true);
  analysis::AnalysisOptions whole_traces = options;
  whole_traces.sequence_begin = analysis::AnalysisOptions{}.sequence_begin;
  whole_traces.sequence_end = analysis::AnalysisOptions{}.sequence_end;
  const std::vector<analysis::SequenceCluster> whole = analysis::cluster_sequences(group.traces, whole_traces);
  std::printf("  %zu clusters of whole-trace contact sequences\n", whole.size());
  print_clusters(whole, struck, false);
}

/// Reports the strikes of the finished run (see the file comment) into its folder; throws
/// std::runtime_error when a file cannot be written.
void report_strikes(const io::FinishedRun& run) {
  const std::filesystem::path path = run.folder / "curb_strikes.csv";
  const std::filesystem::path rates_path = run.folder / "curb_strike_rates.csv";
  std::ofstream table(path);
  std::ofstream rates(rates_path);
  table << "index,group,strike,first_strike_time,first_strike_pair\n";
  rates << "group,strikes,traces,strike_rate,ci95_low,ci95_high\n";
  for (const analysis::TraceGroup& group : analysis::split_by_group(run.traces)) report_group(group, run.analysis, table, rates);
  if (!table.flush()) throw std::runtime_error("cannot write " + path.string());
  if (!rates.flush()) throw std::runtime_error("cannot write " + rates_path.string());
}

/// The step-boundary search and its check against plain Monte Carlo (see the file comment), into
/// the run's folder; throws std::runtime_error when the table cannot be written.
void report_step_boundary(const io::FinishedRun& run, const io::CommonOptions& options) {
  const LinksInitialStateParticle particle = curb_particle(step_heights[1], options);
  search::BoundaryOptions boundary;
  boundary.tolerance = 0.005;  // of the 0.02 m segment: 0.1 mm
  boundary.threads = static_cast<int>(options.threads);
  const search::DesignBoundaries found = search::design_boundaries(particle, options.seed, run.traces, {{step_heights.front()}, {step_heights.back()}},
                                                                   set_step_height, search::touch_label("obstacle"), boundary);
  // h* of each particle: +inf when it strikes at both ends, -inf when it clears at both.
  std::map<std::size_t, double> switch_height;
  for (const search::BoundaryPoint& point : found.points) {
    switch_height[point.index] = point.inside_label == "touches obstacle" ? point.point[0] : -point.point[0];
  }
  for (const search::UnswitchedParticle& alike : found.same_at_both_ends) {
    switch_height[alike.index] = alike.label == "touches obstacle" ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  }
  std::map<std::size_t, int> group_of;
  for (const Trace& trace : run.traces) group_of[trace.index] = trace.group;
  std::printf("step-boundary search: %zu particles, %zu switch from striking to clearing between %.2f and %.2f m, %zu behave alike at both "
              "ends; %zu simulations\n",
              run.traces.size(), found.points.size(), step_heights.front(), step_heights.back(), found.same_at_both_ends.size(), found.simulations);
  std::vector<double> heights;
  std::map<std::string, std::size_t> differing;
  std::size_t reversed = 0;
  for (const search::BoundaryPoint& point : found.points) {
    if (point.inside_label != "touches obstacle") {
      ++reversed;
      continue;
    }
    heights.push_back(point.point[0]);
    for (const std::string& event : point.differing_events) ++differing[event];
  }
  std::sort(heights.begin(), heights.end());
  if (!heights.empty()) {
    auto quantile = [&](double q) { return heights[static_cast<std::size_t>(q * static_cast<double>(heights.size() - 1) + 0.5)]; };
    std::printf("  switching height h*: min %.5f, quartiles %.5f %.5f %.5f, max %.5f m\n", heights.front(), quantile(0.25), quantile(0.5),
                quantile(0.75), heights.back());
  }
  if (reversed > 0) std::printf("  %zu particles clear at %.2f m and strike at %.2f m\n", reversed, step_heights.front(), step_heights.back());
  std::printf("  contact pairs that differ across h* (striking side to clearing side):\n");
  for (const auto& [event, count] : differing) std::printf("    %2zu of %zu: %s\n", count, heights.size(), event.c_str());
  std::printf("  against plain Monte Carlo (strike rates with Wilson 95 %% intervals):\n");
  bool consistent = true;
  for (const analysis::TraceGroup& group : analysis::split_by_group(run.traces)) {
    const double height = step_heights.at(static_cast<std::size_t>(group.traces.front()->group));
    std::size_t measured = 0;
    std::size_t disagreeing = 0;
    std::set<std::size_t> own;
    for (const Trace* trace : group.traces) {
      own.insert(trace->index);
      const bool struck = first_strike(*trace).has_value();
      measured += struck ? 1 : 0;
      disagreeing += struck != (switch_height.at(trace->index) > height) ? 1 : 0;
    }
    std::size_t predicted = 0;
    std::size_t others = 0;
    for (const auto& [index, h] : switch_height) {
      if (own.contains(index)) continue;
      ++others;
      predicted += h > height ? 1 : 0;
    }
    const analysis::ProportionInterval measured_interval = analysis::wilson_interval(measured, group.traces.size());
    const analysis::ProportionInterval predicted_interval = analysis::wilson_interval(predicted, others);
    const bool overlap = measured_interval.low <= predicted_interval.high && predicted_interval.low <= measured_interval.high;
    consistent = consistent && overlap && disagreeing == 0;
    std::printf("    %.2f m: measured %zu of %zu (%.0f-%.0f %%); h* > %.2f m for %zu of the other %zu particles (%.0f-%.0f %%); own particles "
                "where h* disagrees with the trace: %zu\n",
                height, measured, group.traces.size(), 100.0 * measured_interval.low, 100.0 * measured_interval.high, height, predicted, others,
                100.0 * predicted_interval.low, 100.0 * predicted_interval.high, disagreeing);
  }
  std::printf("  %s\n", consistent ? "consistent: the intervals overlap at every step height and every particle's h* agrees with its own trace"
                                    : "NOT consistent with plain Monte Carlo (see above)");
  const std::filesystem::path path = run.folder / "curb_step_boundary.csv";
  std::ofstream table(path);
  table << "index,group,switch_height,inside_label,outside_label,bracket_low,bracket_high,differing_events\n";
  for (const search::BoundaryPoint& point : found.points) {
    std::string events;
    for (const std::string& event : point.differing_events) events += (events.empty() ? "" : "; ") + event;
    char line[512];
    std::snprintf(line, sizeof line, "%zu,%d,%.6f,%s,%s,%.6f,%.6f,%s\n", point.index, group_of.at(point.index), point.point[0],
                  point.inside_label.c_str(), point.outside_label.c_str(), std::min(point.inside[0], point.outside[0]),
                  std::max(point.inside[0], point.outside[0]), events.c_str());
    table << line;
  }
  if (!table.flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
  io::Experiment experiment{"quadruped_curb", "Turns the Links quadruped into a curb with three foot step heights and finds which steps strike it."};
  experiment.defaults.particles = 24;
  experiment.defaults.duration = 2.0;
  experiment.defaults.out = "results/quadruped_curb";
  experiment.configuration["curb"] = "0.03 m tall, 3 mm thick sill across the right front foot's first step";
  experiment.configuration["command"] = "walk, gait period 0.6 s, yaw rate -0.75 rad/s, forward speed -0.06 m/s (pivot 0.08 m to the left)";
  experiment.configuration["uncertainty"] = "initial state only (the model nominal), noisy sensors, jittered control lag";
  experiment.configuration["strike"] = "any contact of the robot with the curb";
  experiment.plots.telemetry_channel = "yaw";
  // A foot off the ground for less than 0.1 s has not taken a step (a swing lasts 0.15 s): it
  // bounced, or lifted while the base rocked.
  experiment.analysis.chatter_window = 0.1;
  experiment.analysis.sequence_begin = crossing_step_begin;
  experiment.analysis.sequence_end = crossing_step_end;
  experiment.configuration["contact_sequences"] = "of the crossing step, 0.25 to 0.7 s";
  experiment.boundary_label = search::touch_label("obstacle");
  bool step_boundary = false;
  io::CommonOptions run_options;
  experiment.after_analysis = [&](const io::FinishedRun& run) {
    report_strikes(run);
    if (step_boundary) report_step_boundary(run, run_options);
  };
  return io::run_experiment(
      argc, argv, experiment,
      [&](io::CommandLine& command_line) {
        command_line.add_flag("--step-boundary", "bisect each particle's step height between 0.02 and 0.04 m for where striking turns into clearing",
                              &step_boundary);
      },
      [&](const io::CommonOptions& options) {
        run_options = options;
        Ensemble<LinksInitialStateParticle> ensemble(options.seed);
        for (const double step_height : step_heights) {
          ensemble.add_group("step_height=" + std::to_string(step_height).substr(0, 4), options.particles, curb_particle(step_height, options));
        }
        return ensemble;
      });
}
