// The paper's grazing-bifurcation experiment: Links turns into a 0.03 m curb with step heights
// of 0.02, 0.03 and 0.04 m; prints one JSON line per policy with its strike rate and falls.

#include <partrace/particle.hpp>
#include <partrace/robots/quadruped/quadruped.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

using namespace partrace;
using namespace partrace::robots::quadruped;

namespace {

struct Options {
  std::size_t particles = 24;  // per policy
  int threads = 1;
  std::uint64_t seed = 1;
  double duration = 2.0;       // s
  std::string out;             // output folder (written by the shared output module later)
  bool quiet = false;
};

[[noreturn]] void usage(int status) {
  std::fprintf(status == 0 ? stdout : stderr,
               "usage: quadruped_curb [--particles N] [--threads T] [--seed S] [--duration SECONDS] [--out DIR] [--quiet] [--help]\n");
  std::exit(status);
}

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help") usage(0);
    if (flag == "--quiet") {
      options.quiet = true;
      continue;
    }
    if (i + 1 >= argc) usage(2);
    const char* value = argv[++i];
    char* end = nullptr;
    if (flag == "--particles") options.particles = std::strtoul(value, &end, 10);
    else if (flag == "--threads") options.threads = static_cast<int>(std::strtol(value, &end, 10));
    else if (flag == "--seed") options.seed = std::strtoull(value, &end, 10);
    else if (flag == "--duration") options.duration = std::strtod(value, &end);
    else if (flag == "--out") options.out = value, end = const_cast<char*>(value) + std::strlen(value);
    else usage(2);
    if (end == value || *end != '\0' || options.particles == 0 || options.threads < 1 || !(options.duration > 0.0)) usage(2);
  }
  return options;
}

bool strikes_obstacle(const Trace& trace) {
  for (const TraceEvent& event : trace.events) {
    if (event.kind == contact::ContactEventKind::begin && (event.shape_a == "obstacle" || event.shape_b == "obstacle")) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  ParticleOptions particle_options;
  particle_options.duration = options.duration;
  particle_options.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2, .orientation = 1e-3, .angular_velocity = 1e-2};
  particle_options.control_lag = {0.002, 0.0005};
  Ensemble<LinksParticle> ensemble(options.seed);
  const double step_heights[] = {0.02, 0.03, 0.04};
  for (const double step_height : step_heights) {
    Params nominal;
    nominal.curb = true;
    nominal.yaw_rate = -0.75;
    nominal.gait_period = 0.6;
    nominal.step_height = step_height;
    ensemble.add_group("step_height=" + std::to_string(step_height).substr(0, 4), options.particles,
                       LinksParticle(links_uncertainty, nominal, particle_options));
  }
  const std::vector<Trace> traces = ensemble.run({.threads = options.threads});
  for (std::size_t group = 0; group < ensemble.groups().size(); ++group) {
    int count = 0, strikes = 0, falls = 0, numerical = 0;
    for (const Trace& trace : traces) {
      if (trace.group != static_cast<int>(group)) continue;
      ++count;
      strikes += strikes_obstacle(trace) ? 1 : 0;
      falls += trace.outcome == Outcome::failure ? 1 : 0;
      numerical += trace.outcome == Outcome::numerical_failure ? 1 : 0;
    }
    std::printf("{\"group\": \"%s\", \"particles\": %d, \"strikes\": %d, \"strike_rate\": %.4f, \"falls\": %d, \"numerical_failures\": %d}\n",
                ensemble.groups()[group].name.c_str(), count, strikes, count > 0 ? double(strikes) / count : 0.0, falls, numerical);
  }
  return 0;
}
