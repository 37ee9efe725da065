// arm_pick: the paper's "Assessing grasping plan robustness". Forty particles per plan (groups
// "path_A" and "path_B") of the 11-DoF arm picking a ball under pick_uncertainty, noisy encoders
// and a jittered control lag. Each particle runs its plan, holds the lifted ball for --duration
// seconds and is then judged: it succeeds when the ball is held within 2 cm of where the plan puts
// it (a failure's reason says how it failed: dropped, left on the table, on the ground, held too
// far off). The summary gives each plan's success rate with its Wilson 95 % interval; the ball_z
// fan shows the lifts.
//
// After the run, every failed particle is classified from its contact events and final state
// (robots/arm/arm_failures.hpp: finger_tap, palm_push, missed, squeezed_out, dropped,
// off_target). The classes per plan are printed with the success rates and the parameters that
// most separate failures from successes, and written to failure_classes.csv in the output folder
// with the final ball position of every particle (the paper's scatter; balls that fell off the
// table lie at z = ball radius), plotted as ball_scatter.png.
//
//   arm_pick [--particles N (per plan) --threads T --seed S --duration SECONDS (hold after the plan)
//             --out DIR --quiet --resume --help]

#include <partrace/partrace.hpp>
#include <partrace/robots/arm/arm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

using namespace partrace;
using namespace partrace::robots::arm;
using PickParticle = Particle<Arm, decltype(pick_uncertainty), PickController>;

namespace {

/// The plan a group is named after.
Plan plan_of(const std::string& group_name) {
  for (const Plan plan : {Plan::path_a, Plan::path_b}) {
    if (to_string(plan) == group_name) return plan;
  }
  throw std::runtime_error("arm_pick: the output folder holds an unknown group " + group_name);
}

/// Prints the share of `group`'s picks that succeeded by how far the ball lay from its estimate
/// along the plan's pinch axis and across it (in bins up to 1 cm, up to the open fingers'
/// clearance, beyond): the two directions its open fingers meet differently.
void report_offsets(const analysis::TraceGroup& group, const Params& nominal_params) {
  const Vector3 pinch = (nominal_params.task.plan == Plan::path_a ? grasp_from_above(Vector3::Zero()) : grasp_from_side(Vector3::Zero())).pinch_axis;
  const double clearance = open_clearance(nominal_params);
  const std::array<double, 3> edges{0.01, clearance, std::numeric_limits<double>::infinity()};  // m
  for (const bool along : {true, false}) {
    std::array<int, 3> picks{};
    std::array<int, 3> trials{};
    for (const Trace* trace : group.traces) {
      if (trace->outcome == Outcome::numerical_failure) continue;
      const Vector3 offset(trace->parameter("ball_position[0]").value_or(nominal_params.task.ball_estimate[0]) - nominal_params.task.ball_estimate[0],
                           trace->parameter("ball_position[1]").value_or(nominal_params.task.ball_estimate[1]) - nominal_params.task.ball_estimate[1], 0.0);
      const double distance = along ? std::abs(offset.dot(pinch)) : (offset - offset.dot(pinch) * pinch).norm();
      const std::size_t bin = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), distance) - edges.begin());
      ++trials[bin];
      picks[bin] += trace->outcome == Outcome::success ? 1 : 0;
    }
    std::printf("  ball off its estimate %s:", along ? "along the pinch axis" : "across the fingers  ");
    char labels[3][24];
    std::snprintf(labels[0], sizeof labels[0], "< 1 cm");
    std::snprintf(labels[1], sizeof labels[1], "1-%.1f cm", 100.0 * clearance);
    std::snprintf(labels[2], sizeof labels[2], "> %.1f cm", 100.0 * clearance);
    for (std::size_t bin = 0; bin < 3; ++bin) {
      if (trials[bin] > 0) std::printf("  %s %.0f %% of %d", labels[bin], 100.0 * picks[bin] / trials[bin], trials[bin]);
    }
    std::printf("\n");
  }
}

/// Prints one group's success rate, failure classes, success by the ball's offset and most
/// separating parameters to stdout, and writes one line per particle to `table`.
void report_group(const analysis::TraceGroup& group, std::ostream& table) {
  const Params nominal_params = nominal(plan_of(group.name));
  std::map<PickFailure, std::vector<std::size_t>> classes;
  std::map<PickFailure, int> fallen;
  for (const Trace* trace : group.traces) {
    const std::optional<PickFailureReport> report = classify_pick(nominal_params, *trace);
    if (report) {
      classes[report->failure].push_back(trace->index);
      fallen[report->failure] += report->ball_on_ground ? 1 : 0;
    }
    char line[256];
    std::snprintf(line, sizeof line, "%zu,%s,%s,%s,%s,%.6g,%.6g,%.6g,%.6g\n", trace->index, group.name.c_str(), to_string(trace->outcome).data(),
                  report ? to_string(report->failure).data() : "", report ? report->first_touch.c_str() : "",
                  report ? report->first_touch_time : 0.0, trace->metric("ball_x").value_or(NAN), trace->metric("ball_y").value_or(NAN),
                  trace->metric("ball_z").value_or(NAN));
    table << line;
  }
  const analysis::OutcomeCounts counts = analysis::count_outcomes(group.traces);
  const analysis::SuccessRate rate = analysis::success_rate(counts);
  std::printf("%s: %zu of %zu picked: %.1f %% (95 %% CI %.1f-%.1f %%)\n", group.name.c_str(), counts.success, counts.success + counts.failure,
              100.0 * rate.rate.value_or(0.0), 100.0 * rate.ci95.low, 100.0 * rate.ci95.high);
  for (const auto& [failure, particles] : classes) {
    std::printf("  %-13s %2zu  (%d fell off the table)  particles", to_string(failure).data(), particles.size(), fallen[failure]);
    for (std::size_t index : particles) std::printf(" %zu", index);
    std::printf("\n");
  }
  report_offsets(group, nominal_params);
  const std::vector<analysis::ParameterSensitivity> sensitivity = analysis::parameter_sensitivity(group.traces);
  for (std::size_t k = 0; k < std::min<std::size_t>(3, sensitivity.size()); ++k) {
    std::printf("  separates: %-22s AUC %.2f (%s)\n", sensitivity[k].parameter.c_str(), sensitivity[k].auc, to_string(sensitivity[k].direction).data());
  }
}

/// Classifies the failures of the finished run, prints them per plan and writes
/// failure_classes.csv and the scatter of final ball positions (ball_scatter.gp, .png) into its
/// folder; throws std::runtime_error when a file cannot be written.
void report_failure_classes(const io::FinishedRun& run) {
  const std::filesystem::path& folder = run.folder;
  const std::filesystem::path path = folder / "failure_classes.csv";
  std::ofstream table(path);
  table << "index,group,outcome,failure_class,first_touch,first_touch_time,ball_x,ball_y,ball_z\n";
  std::string script = io::gnuplot_preamble("ball_scatter", "final ball positions (left on the table: z = table top + ball radius; fallen: z = ball radius)",
                                            "ball x (m)", "ball z (m)");
  script += "set datafile separator ','\nset key outside\nplot ";
  int series = 0;
  for (const analysis::TraceGroup& group : analysis::split_by_group(run.traces)) {
    report_group(group, table);
    for (const char* outcome : {"success", "failure"}) {
      script += std::string(series > 0 ? ", \\\n     " : "") + "'failure_classes.csv' every ::1 using 7:(strcol(2) eq " +
                io::gnuplot_quoted(group.name) + " && strcol(3) eq '" + outcome + "' ? $9 : 1/0) with points pt " +
                (outcome[0] == 's' ? "7" : "6") + " lc " + std::to_string(series / 2 + 1) + " title " +
                io::gnuplot_quoted(group.name + " " + outcome);
      ++series;
    }
  }
  if (!table.flush()) throw std::runtime_error("cannot write " + path.string());
  std::ofstream(folder / "ball_scatter.gp") << script << "\n";
  for (const std::string& problem : io::render_plots(folder, {"ball_scatter"}).failures) std::cerr << "arm_pick: " << problem << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  io::Experiment experiment{"arm_pick", "Picks a ball with two plans on a perturbed 11-DoF arm and measures each plan's success rate."};
  experiment.defaults.particles = 40;
  experiment.defaults.duration = 1.0;
  experiment.defaults.out = "results/arm_pick";
  experiment.configuration["duration_meaning"] = "seconds the arm holds the lifted ball after each plan before the pick is judged";
  experiment.configuration["success"] = "at the end of the hold, the ball held within 0.02 m of its planned position";
  experiment.plots.telemetry_channel = "ball_z";
  experiment.after_analysis = report_failure_classes;
  return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {}, [](const io::CommonOptions& options) {
    ParticleOptions particle;
    particle.sensor_noise.joint_position = 2e-4;  // rad
    particle.sensor_noise.joint_velocity = 5e-3;  // rad/s
    particle.control_lag = {0.002, 0.001};        // s: 2 ms +- 1 ms
    Ensemble<PickParticle> ensemble(options.seed);
    for (const Plan plan : {Plan::path_a, Plan::path_b}) {
      Params params = nominal(plan);
      params.task.hold_duration = options.duration;
      params.validate();  // a bad --duration is a usage error (std::invalid_argument)
      particle.duration = trace_duration(params);
      ensemble.add_group(std::string(to_string(plan)), options.particles, PickParticle(pick_uncertainty, params, particle));
    }
    return ensemble;
  });
}
