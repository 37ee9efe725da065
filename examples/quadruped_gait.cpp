// The paper's gait-period experiment: Links walks a circle of one foot (0.3048 m) diameter for
// 20 s with gait periods 0.6 to 1.5 s; prints one JSON line per period with falls and time to fall.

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
  std::size_t particles = 24;  // per gait period
  int threads = 1;
  std::uint64_t seed = 1;
  double duration = 20.0;      // s
  std::string out;             // output folder (written by the shared output module later)
  bool quiet = false;
};

[[noreturn]] void usage(int status) {
  std::fprintf(status == 0 ? stdout : stderr,
               "usage: quadruped_gait [--particles N] [--threads T] [--seed S] [--duration SECONDS] [--out DIR] [--quiet] [--help]\n");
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

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  ParticleOptions particle_options;
  particle_options.duration = options.duration;
  particle_options.sensor_noise = {.joint_position = 1e-3, .joint_velocity = 1e-2, .orientation = 1e-3, .angular_velocity = 1e-2};
  particle_options.control_lag = {0.002, 0.0005};
  Ensemble<LinksParticle> ensemble(options.seed);
  const double periods[] = {0.6, 0.8, 1.0, 1.2, 1.5};
  for (const double period : periods) {
    Params nominal;
    nominal.gait_period = period;
    nominal.forward_speed = 0.05;                   // m/s: one lap in about 19 s
    nominal.yaw_rate = 0.05 / (0.5 * 0.3048);       // rad/s: a circle of one foot diameter
    ensemble.add_group("gait_period=" + std::to_string(period).substr(0, 3), options.particles,
                       LinksParticle(links_uncertainty, nominal, particle_options));
  }
  const std::vector<Trace> traces = ensemble.run({.threads = options.threads});
  for (std::size_t group = 0; group < ensemble.groups().size(); ++group) {
    int count = 0, falls = 0, numerical = 0;
    double time_to_fall = 0.0;  // s, mean over the particles that fell
    for (const Trace& trace : traces) {
      if (trace.group != static_cast<int>(group)) continue;
      ++count;
      numerical += trace.outcome == Outcome::numerical_failure ? 1 : 0;
      if (trace.outcome == Outcome::failure) {
        ++falls;
        time_to_fall += trace.end_time;
      }
    }
    std::printf("{\"group\": \"%s\", \"particles\": %d, \"falls\": %d, \"mean_time_to_fall\": %.4f, \"numerical_failures\": %d}\n",
                ensemble.groups()[group].name.c_str(), count, falls, falls > 0 ? time_to_fall / falls : 0.0, numerical);
  }
  return 0;
}
