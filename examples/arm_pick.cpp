// arm_pick: the paper's "Assessing grasping plan robustness". Forty particles per plan (groups
// "path_A" and "path_B") of the 11-DoF arm picking a ball under pick_uncertainty, noisy encoders
// and a jittered control lag; prints each plan's success rate with its Wilson 95 % interval and
// every particle's final ball position as JSON lines.
//
// Options: --particles N (per plan) --threads T --seed S --duration SECONDS (hold after the plan)
// --out DIR --quiet --help.

#include <partrace/analysis/statistics.hpp>
#include <partrace/particle.hpp>
#include <partrace/robots/arm/arm.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>

namespace {

using namespace partrace;
using namespace partrace::robots::arm;
using PickParticle = Particle<Arm, decltype(pick_uncertainty), PickController>;

struct Options {
  std::size_t particles = 40;  // per plan
  int threads = 1;
  std::uint64_t seed = 1;
  double hold = 1.0;           // s held after the plan ends
  std::string out;             // folder for picks.jsonl, empty for none
  bool quiet = false;
};

void print_usage(std::FILE* stream) {
  std::fprintf(stream,
               "usage: arm_pick [--particles N] [--threads T] [--seed S] [--duration SECONDS] [--out DIR] [--quiet] [--help]\n"
               "  --particles N      particles per plan (default 40)\n"
               "  --threads T        worker threads (default 1)\n"
               "  --seed S           ensemble seed (default 1)\n"
               "  --duration SECONDS time the ball is held after the plan ends (default 1)\n"
               "  --out DIR          also write the JSON lines to DIR/picks.jsonl\n"
               "  --quiet            no progress on stderr\n");
}

[[noreturn]] void bad_option(const std::string& message) {
  std::fprintf(stderr, "arm_pick: %s\n", message.c_str());
  print_usage(stderr);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view name = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) bad_option(std::string(name) + " needs a value");
      return argv[++i];
    };
    try {
      std::size_t used = 0;
      if (name == "--help") {
        print_usage(stdout);
        std::exit(0);
      } else if (name == "--quiet") {
        options.quiet = true;
      } else if (name == "--particles") {
        const std::string text = value();
        const long long count = std::stoll(text, &used);
        if (used != text.size() || count < 1) bad_option("--particles needs a positive integer, got " + text);
        options.particles = static_cast<std::size_t>(count);
      } else if (name == "--threads") {
        const std::string text = value();
        options.threads = std::stoi(text, &used);
        if (used != text.size() || options.threads < 1) bad_option("--threads needs a positive integer, got " + text);
      } else if (name == "--seed") {
        const std::string text = value();
        options.seed = std::stoull(text, &used);
        if (used != text.size()) bad_option("--seed needs a non-negative integer, got " + text);
      } else if (name == "--duration") {
        const std::string text = value();
        options.hold = std::stod(text, &used);
        if (used != text.size() || !(options.hold > 0.0)) bad_option("--duration needs a positive number of seconds, got " + text);
      } else if (name == "--out") {
        options.out = value();
      } else {
        bad_option("unknown option " + std::string(name));
      }
    } catch (const std::logic_error&) {
      bad_option("bad value for " + std::string(name));
    }
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  ParticleOptions particle_options;
  particle_options.sensor_noise.joint_position = 2e-4;
  particle_options.sensor_noise.joint_velocity = 5e-3;
  particle_options.control_lag = {0.002, 0.001};

  Ensemble<PickParticle> ensemble(options.seed);
  const std::array<Plan, 2> plans{Plan::path_a, Plan::path_b};
  for (const Plan plan : plans) {
    const Params params = nominal(plan);
    particle_options.duration = JointTrajectory(robot_model(params), params).end_time() + options.hold;
    ensemble.add_group(std::string(to_string(plan)), options.particles, PickParticle(pick_uncertainty, params, particle_options));
  }

  std::size_t finished = 0;
  Execution execution;
  execution.threads = options.threads;
  execution.on_finished = [&](const Trace&) {
    ++finished;
    if (!options.quiet) std::fprintf(stderr, "\r%zu/%zu particles", finished, ensemble.size());
  };
  const std::vector<Trace> traces = ensemble.run(execution);
  if (!options.quiet) std::fprintf(stderr, "\n");

  std::ofstream file;
  if (!options.out.empty()) {
    std::filesystem::create_directories(options.out);
    file.open(std::filesystem::path(options.out) / "picks.jsonl");
  }
  std::array<std::size_t, 2> successes{};
  for (const Trace& trace : traces) {
    const Params params = nominal(plans[trace.group]);
    const PickVerdict verdict = judge_pick(trace, params);
    if (verdict.success) ++successes[trace.group];
    char line[512];
    std::snprintf(line, sizeof line,
                  "{\"group\": \"%s\", \"particle\": %zu, \"ball\": [%.5f, %.5f, %.5f], \"held\": %s, \"miss\": %.5f, \"success\": %s, "
                  "\"outcome\": \"%s\"}",
                  trace.group_name.c_str(), trace.index, trace.metric("ball_x").value_or(0.0), trace.metric("ball_y").value_or(0.0),
                  trace.metric("ball_z").value_or(0.0), verdict.held ? "true" : "false", verdict.miss, verdict.success ? "true" : "false",
                  std::string(to_string(trace.outcome)).c_str());
    std::cout << line << '\n';
    if (file) file << line << '\n';
  }
  for (std::size_t g = 0; g < plans.size(); ++g) {
    const analysis::ProportionInterval interval = analysis::wilson_interval(successes[g], options.particles);
    std::printf("{\"group\": \"%s\", \"success_rate\": %.3f, \"ci95\": [%.3f, %.3f], \"particles\": %zu}\n",
                std::string(to_string(plans[g])).c_str(), static_cast<double>(successes[g]) / static_cast<double>(options.particles),
                interval.low, interval.high, options.particles);
  }
  return 0;
}
