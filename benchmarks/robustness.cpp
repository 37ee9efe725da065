// Robustness figures of issue 18, from the fuzzers in tests/fixtures/robustness_fuzz.hpp. Prints
// one JSON object per line:
//
//   {"fuzz": "lcp", "class", "problems", "solved_correct", "rejected", "claimed_solved_but_wrong",
//    "solvable_rejected", "worst_wrong_error", "reasons": {status: count}}   (per class)
//   {"fuzz": "scenes", "kind": "drop"|"throw", "time_steps": "<=2ms"|"5ms", "scenes", "ok",
//    "failure_reported", "penetration_over_1cm", "energy_gain_over_10pct", "non_finite",
//    "deepest_penetration_m", "largest_energy_gain", "failures": {status: count}}
//   {"fuzz": "scene", "index", "kind", "time_step_s", "bodies", "status", "deepest_penetration_m",
//    "energy_gain", "detail"}   (with --print-failures: each scene that fails, sinks or gains)
//   {"table": "bad_command_line"|"bad_model", "input", "exit_status", "message", "folder_unchanged"}
//       (bad_inputs.hpp: each bad input run against a folder holding an earlier run)
//   {"fuzz": "done", "wall_s"}
//
// A claimed LCP solution is judged independently (lcp_solution_error <= 1e-6, in long double);
// a scene's energy is kinetic plus gravitational, with no work done on it (no actuation).
//
//   build/release/benchmarks/robustness [--lcp-problems N] [--scenes N] [--first-scene I] [--scene-duration S]
//                                       [--seed S] [--print-failures] [--skip-bad-inputs]
//
// `--first-scene 4206 --scenes 1 --lcp-problems 0 --print-failures` reruns one scene alone.
//
// The full size is --lcp-problems 1000000 --scenes 10000.

#include "bad_inputs.hpp"
#include "fixtures/robustness_fuzz.hpp"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace {

using namespace partrace;

constexpr const char* usage =
    "usage: robustness [--lcp-problems N] [--scenes N] [--first-scene I] [--scene-duration SECONDS] [--seed S] [--print-failures] [--skip-bad-inputs] [--help]\n"
    "  --lcp-problems N        fuzzed LCPs in all, spread over the six classes (default 1000000, the issue's full size)\n"
    "  --scenes N              fuzzed drops and throws (default 2000; the issue's full size 10000)\n"
    "  --first-scene I         index of the first scene (default 0): scenes I .. I+N-1 run\n"
    "  --print-failures        print one line per scene that fails, sinks over 1 cm or gains over 10 % energy\n"
    "  --scene-duration S      simulated seconds per scene (default 1)\n"
    "  --seed S                seed of the fuzzers (default 18)\n"
    "  --skip-bad-inputs       leave out the table of bad command lines and bad models\n";

template <typename Value>
std::optional<Value> parse_number(std::string_view text) {
  Value value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string json_counts(const std::map<std::string, long>& counts) {
  std::string text = "{";
  for (const auto& [name, count] : counts) {
    if (text.size() > 1) text += ", ";
    text += "\"" + name + "\": " + std::to_string(count);
  }
  return text + "}";
}

void print_scenes(const char* kind, const char* time_steps, const test::SceneFuzzCounts& counts) {
  std::printf(
      "{\"fuzz\": \"scenes\", \"kind\": \"%s\", \"time_steps\": \"%s\", \"scenes\": %ld, \"ok\": %ld, \"failure_reported\": %ld, "
      "\"penetration_over_1cm\": %ld, \"energy_gain_over_10pct\": %ld, \"non_finite\": %ld, \"deepest_penetration_m\": %.3g, "
      "\"largest_energy_gain\": %.3g, \"failures\": %s}\n",
      kind, time_steps, counts.scenes, counts.ok, counts.failure_reported, counts.penetration_over_limit, counts.energy_gain_over_limit,
      counts.non_finite, counts.deepest_penetration, counts.largest_energy_gain, json_counts(counts.failures).c_str());
}

// One scene's line, for --print-failures (the detail's quotes and backslashes escaped).
void print_scene(long index, const test::SceneFuzzResult& result) {
  std::string detail;
  for (const char c : result.failure_detail) {
    if (c == '"' || c == '\\') detail += '\\';
    detail += c;
  }
  std::printf(
      "{\"fuzz\": \"scene\", \"index\": %ld, \"kind\": \"%s\", \"time_step_s\": %g, \"bodies\": %d, \"status\": \"%s\", "
      "\"deepest_penetration_m\": %.3g, \"energy_gain\": %.3g, \"detail\": \"%s\"}\n",
      index, result.thrown ? "throw" : "drop", result.time_step, result.bodies, std::string(to_string(result.status)).c_str(),
      result.deepest_penetration, result.energy_gain, detail.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  long lcp_problems = 1000000;
  long scenes = 2000;
  long first_scene = 0;
  bool print_failures = false;
  bool bad_input_table = true;
  double scene_duration = 1.0;
  std::uint64_t seed = 18;
  for (int i = 1; i < argc; ++i) {
    const std::string_view option = argv[i];
    if (option == "--help") {
      std::printf("%s", usage);
      return 0;
    }
    if (option == "--print-failures") {
      print_failures = true;
      continue;
    }
    if (option == "--skip-bad-inputs") {
      bad_input_table = false;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "robustness: %.*s needs a value\n%s", static_cast<int>(option.size()), option.data(), usage);
      return 2;
    }
    const std::string_view value = argv[++i];
    bool good = false;
    if (option == "--lcp-problems") {
      const auto parsed = parse_number<long>(value);
      good = parsed && *parsed >= 0;
      if (good) lcp_problems = *parsed;
    } else if (option == "--scenes") {
      const auto parsed = parse_number<long>(value);
      good = parsed && *parsed >= 0;
      if (good) scenes = *parsed;
    } else if (option == "--first-scene") {
      const auto parsed = parse_number<long>(value);
      good = parsed && *parsed >= 0;
      if (good) first_scene = *parsed;
    } else if (option == "--scene-duration") {
      const auto parsed = parse_number<double>(value);
      good = parsed && *parsed > 0.0 && *parsed <= 1000.0;
      if (good) scene_duration = *parsed;
    } else if (option == "--seed") {
      const auto parsed = parse_number<std::uint64_t>(value);
      good = parsed.has_value();
      if (good) seed = *parsed;
    } else {
      std::fprintf(stderr, "robustness: unknown option %.*s\n%s", static_cast<int>(option.size()), option.data(), usage);
      return 2;
    }
    if (!good) {
      std::fprintf(stderr, "robustness: bad value '%.*s' for %.*s\n%s", static_cast<int>(value.size()), value.data(),
                   static_cast<int>(option.size()), option.data(), usage);
      return 2;
    }
  }
  if (scenes > std::numeric_limits<long>::max() - first_scene) {
    std::fprintf(stderr, "robustness: --first-scene %ld with --scenes %ld runs past the last scene index\n%s", first_scene, scenes, usage);
    return 2;
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    if (bad_input_table) bad_inputs::print_table();
    std::fflush(stdout);
    const long per_class = lcp_problems / static_cast<long>(test::lcp_classes.size());
    for (std::size_t k = 0; k < test::lcp_classes.size(); ++k) {
      const test::LcpClass kind = test::lcp_classes[k];
      const long count = per_class + (static_cast<long>(k) < lcp_problems % static_cast<long>(test::lcp_classes.size()) ? 1 : 0);
      const test::LcpFuzzCounts counts = test::fuzz_lcp(kind, count, seed);
      std::printf(
          "{\"fuzz\": \"lcp\", \"class\": \"%s\", \"problems\": %ld, \"solved_correct\": %ld, \"rejected\": %ld, "
          "\"claimed_solved_but_wrong\": %ld, \"solvable_rejected\": %ld, \"worst_wrong_error\": %.3g, \"reasons\": %s}\n",
          std::string(test::to_string(kind)).c_str(), counts.problems, counts.solved_correct, counts.rejected, counts.claimed_solved_but_wrong,
          counts.solvable_rejected, counts.worst_wrong_error, json_counts(counts.reasons).c_str());
      std::fflush(stdout);
    }
    test::SceneFuzzCounts counts[2][2];  // [thrown][time step above 2 ms]
    for (long index = first_scene; index < first_scene + scenes; ++index) {
      const test::SceneFuzzResult result = test::fuzz_scene(seed, static_cast<std::uint64_t>(index), scene_duration);
      counts[result.thrown ? 1 : 0][result.time_step > 2e-3 ? 1 : 0].add(result);
      const bool bad = result.status != StepStatus::ok || result.deepest_penetration > test::fuzz_penetration_limit ||
                       result.energy_gain > test::fuzz_energy_gain_limit;
      if (print_failures && bad) print_scene(index, result);
    }
    print_scenes("drop", "<=2ms", counts[0][0]);
    print_scenes("drop", "5ms", counts[0][1]);
    print_scenes("throw", "<=2ms", counts[1][0]);
    print_scenes("throw", "5ms", counts[1][1]);
    std::printf("{\"fuzz\": \"done\", \"wall_s\": %.1f}\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "robustness: %s\n", error.what());
    return 1;
  }
  return 0;
}
