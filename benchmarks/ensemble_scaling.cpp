// Ensemble throughput on 1 and 2 threads, parallel efficiency, and peak memory per particle in
// flight, for passive-walker particles (each searches its own walking cycle, then walks). Prints
// one JSON object per line:
//
//   {"threads", "repetition", "particles", "duration", "wall_s", "cpu_s", "busy", "particles_per_second", "mean_simulated_s", "steps_per_second"}
//   {"parallel_efficiency", "parallel_efficiency_spread", "repetitions"}
//
// The one-thread and two-thread runs alternate (1, 2, 1, 2, ...; --repetitions pairs), so that a
// drift of the machine's speed, which on a shared VM can be tens of percent over minutes, falls on
// both alike: each pair gives rate(2 threads) / (2 rate(1 thread)), and the median over the pairs
// is reported with their spread [lowest, highest]. `cpu_s` is the process's user and system time
// in the run and `busy` = cpu_s / (threads wall_s), the share of the threads' time spent working:
// below 1 where a thread waits (the ensemble's last particles), while a two-thread cpu_s above the
// one-thread one is work that running side by side added (shared caches, memory).
//   {"particles_in_flight", "peak_bytes_per_particle", "trace_bytes_per_particle", "peak_bytes_per_particle_without_trace"}
//
// Memory: the process's resident high-water mark (VmHWM, /proc/self/status) above its resident
// size before an ensemble of exactly two particles on two threads, divided by those two particles;
// it includes their traces, whose size is printed beside it and taken off in the last figure
// (issue 14's target: at most 256 KiB per particle in flight, its trace aside).
//
//   build/release/benchmarks/ensemble_scaling [--particles N] [--duration UNITS] [--repetitions R] [--help]

#include <partrace/partrace.hpp>
#include <partrace/robots/walker/walker.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <sys/resource.h>
#include <vector>

namespace {

using namespace partrace;

// Passive walkers with their mass and slope perturbed: each particle searches its own walking
// cycle (a few hundred stride simulations) and then walks, a realistic per-particle load.
using robots::walker::WalkerModel;
using WalkerParams = robots::walker::Params;
constexpr auto uncertainty = distributions(field<&WalkerParams::m1>("m1", normal_relative(0.02)),
                                           field<&WalkerParams::alpha>("alpha", normal_relative(0.02)));
using WalkerParticle = Particle<WalkerModel, decltype(uncertainty), PassiveController>;

/// An ensemble of `particles` walkers traced for `duration` time units (sqrt(l/g)).
Ensemble<WalkerParticle> make_ensemble(std::size_t particles, double duration) {
  ParticleOptions options;
  options.duration = duration;
  options.time_step = robots::walker::time_step;
  options.telemetry_period = 0.05;
  return Ensemble<WalkerParticle>(WalkerParticle(uncertainty, WalkerParams{}, options), particles, 1);
}

/// A field of /proc/self/status in bytes ("VmRSS", "VmHWM"; the file gives kB).
double status_bytes(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field + ":", 0) == 0) return 1024.0 * std::atof(line.c_str() + field.size() + 1);
  }
  throw std::runtime_error("ensemble_scaling: /proc/self/status has no " + field);
}

/// User plus system CPU time of the process so far (s).
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

/// Bytes held by the telemetry, events and final state of `trace`.
double trace_bytes(const Trace& trace) {
  return static_cast<double>(sizeof(double) * (trace.telemetry.times.size() + trace.telemetry.values.size() + trace.final_state.size()) +
                             sizeof(TraceEvent) * trace.events.size());
}

/// Particles per second of `ensemble` on `threads` threads in its `repetition`-th run; prints its JSON line.
double measure_rate(const Ensemble<WalkerParticle>& ensemble, int threads, int repetition, double duration, double time_step) {
  Execution execution;
  execution.threads = threads;
  const double cpu_before = process_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Trace> traces = ensemble.run(execution);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = process_cpu_seconds() - cpu_before;
  double simulated = 0.0;  // time units, over all particles: a walker that falls ends early
  for (const Trace& trace : traces) simulated += trace.end_time;
  const double rate = static_cast<double>(traces.size()) / wall;
  std::printf(
      "{\"threads\": %d, \"repetition\": %d, \"particles\": %zu, \"duration\": %g, \"wall_s\": %.3f, \"cpu_s\": %.3f, \"busy\": %.3f, \"particles_per_second\": %.2f, "
      "\"mean_simulated_s\": %.3f, \"steps_per_second\": %.0f}\n",
      threads, repetition, traces.size(), duration, wall, cpu, cpu / (threads * wall), rate, simulated / static_cast<double>(traces.size()), simulated / time_step / wall);
  std::fflush(stdout);
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t particles = 40;
  double duration = 10.0;  // time units (sqrt(l/g)) per particle
  int repetitions = 3;     // alternating pairs of one-thread and two-thread runs
  const char* usage =
      "usage: ensemble_scaling [--particles N (>= 2, default 40)] [--duration UNITS (> 0, default 10)] [--repetitions R (>= 1, default 3)] "
      "[--help]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string_view option = argv[i];
    if (option == "--help") {
      std::printf("%s", usage);
      return 0;
    }
    const std::string_view value = i + 1 < argc ? std::string_view(argv[i + 1]) : std::string_view();
    bool good = false;
    if (option == "--particles" && i + 1 < argc) {
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), particles);
      good = error == std::errc() && end == value.data() + value.size() && particles >= 2;
    } else if (option == "--duration" && i + 1 < argc) {
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), duration);
      good = error == std::errc() && end == value.data() + value.size() && std::isfinite(duration) && duration > 0.0;
    } else if (option == "--repetitions" && i + 1 < argc) {
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), repetitions);
      good = error == std::errc() && end == value.data() + value.size() && repetitions >= 1;
    }
    if (!good) {
      std::fprintf(stderr, "ensemble_scaling: bad option or value at '%s'\n%s", argv[i], usage);
      return 2;
    }
    ++i;
  }
  try {
    // Memory first, while the high-water mark is still near the resident size.
    const int in_flight = 2;
    const Ensemble<WalkerParticle> pair = make_ensemble(in_flight, duration);
    const double resident_before = status_bytes("VmRSS");
    Execution both;
    both.threads = in_flight;
    const std::vector<Trace> pair_traces = pair.run(both);
    const double peak = status_bytes("VmHWM");
    const double kept = (trace_bytes(pair_traces[0]) + trace_bytes(pair_traces[1])) / in_flight;

    const Ensemble<WalkerParticle> ensemble = make_ensemble(particles, duration);
    const double time_step = ensemble.groups().front().particle.options().time_step;
    std::vector<double> efficiencies;
    for (int repetition = 0; repetition < repetitions; ++repetition) {
      const double one_thread = measure_rate(ensemble, 1, repetition, duration, time_step);
      const double two_threads = measure_rate(ensemble, 2, repetition, duration, time_step);
      efficiencies.push_back(two_threads / (2.0 * one_thread));
    }
    std::sort(efficiencies.begin(), efficiencies.end());
    const std::size_t middle = efficiencies.size() / 2;
    const double median = efficiencies.size() % 2 == 1 ? efficiencies[middle] : 0.5 * (efficiencies[middle - 1] + efficiencies[middle]);
    std::printf("{\"parallel_efficiency\": %.3f, \"parallel_efficiency_spread\": [%.3f, %.3f], \"repetitions\": %d}\n", median,
                efficiencies.front(), efficiencies.back(), repetitions);
    const double per_particle = std::max(0.0, peak - resident_before) / in_flight;
    std::printf(
        "{\"particles_in_flight\": %d, \"peak_bytes_per_particle\": %.0f, \"trace_bytes_per_particle\": %.0f, "
        "\"peak_bytes_per_particle_without_trace\": %.0f}\n",
        in_flight, per_particle, kept, std::max(0.0, per_particle - kept));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ensemble_scaling: %s\n", error.what());
    return 1;
  }
  return 0;
}
