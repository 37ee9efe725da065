#pragma once
// The bad-input table of issue 18 for benchmarks/robustness: bad command lines and bad models,
// each run through io::run_experiment against a folder that holds an earlier run, with the exit
// status, the first line of what the run printed, and whether the folder was left byte for byte
// as it was. A bad model is run with --overwrite, so only the up-front checks keep the earlier
// results. One JSON line per row, then the counts:
//
//   {"table": "bad_command_line"|"bad_model", "input", "exit_status", "message", "folder_unchanged"}
//   {"table": "bad_inputs", "rows", "exited_0", "touched_folder"}

#include <partrace/experiment.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace bad_inputs {

using namespace partrace;

/// A ball dropped onto the ground from a perturbed height; every field can be made bad.
struct DroppedBall {
  struct Params {
    double mass = 0.2;      ///< kg
    double radius = 0.05;   ///< m
    double height = 0.3;    ///< m, of the centre at the start
    double gravity = 9.81;  ///< m/s^2, downwards
    Quaternion orientation = Quaternion::Identity();  ///< at the start
    double regularization = 1e-6;  ///< ContactSettings::regularization
    bool duplicate_body = false;   ///< adds a second body of the same name
  };
  static World build_world(const Params& p) {
    ModelBuilder builder;
    builder.set_gravity({0, 0, -p.gravity});
    const double volume = 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;  // m^3
    builder.add_body("ball", "world", JointSpec::free("ball_joint"), solid_sphere(p.mass / volume, p.radius));
    if (p.duplicate_body) builder.add_body("ball", "world", JointSpec::free("second_joint"), solid_sphere(1000.0, p.radius));
    Model model = builder.build();
    geometry::CollisionModel collision(model);
    collision.add({"ball", model.body_index("ball"), {}, geometry::Sphere::make(p.radius), {0.5, 0.0}});
    collision.add({"ground", world_index, {}, geometry::HalfSpace{}, {0.5, 0.0}});
    contact::ContactSettings settings;
    settings.regularization = p.regularization;
    return World(std::move(model), std::move(collision), settings);
  }
  static State initial_state(const Params& p, const World& world) {
    State x = State::neutral(world.model());
    x.set_free_body(world.model(), world.model().body_index("ball"), {0, 0, p.height}, p.orientation);
    return x;
  }
  static void record(const World&, const State& x, double, TelemetryChannels& channels) { channels.add("height", x.q(2)); }
  static std::optional<std::string> failure(const World&, const State&, double) { return std::nullopt; }
};

/// Acts every `period` seconds (the command stays zero).
struct IdleController {
  explicit IdleController(const DroppedBall::Params&) {}
  double period() const { return 0.01; }  // s
  void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>) {}
};

constexpr auto uncertainty = distributions(field<&DroppedBall::Params::height>("height", uniform(0.2, 0.4)));
using BallParticle = Particle<DroppedBall, decltype(uncertainty), IdleController>;

/// What a bad model changes in the nominal parameters or the particle options.
struct ModelFault {
  std::string input;
  std::function<void(DroppedBall::Params&, ParticleOptions&)> apply;
};

/// Every file of `folder` with its bytes.
inline std::map<std::string, std::string> snapshot(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream input(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << input.rdbuf();
    files[entry.path().lexically_relative(folder).string()] = bytes.str();
  }
  return files;
}

inline std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// The exit status of the experiment on `arguments` (after the program name) with `fault`
/// applied, and the first line it printed to std::cerr.
inline std::pair<int, std::string> run(const std::vector<std::string>& arguments, const ModelFault& fault) {
  std::vector<std::string> words{"bad_inputs"};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  io::Experiment experiment{"bad_inputs", "A ball dropped from a perturbed height, run with bad inputs."};
  experiment.defaults.particles = 4;
  experiment.defaults.duration = 0.2;
  experiment.plots.render = false;
  std::ostringstream printed;
  std::streambuf* const previous = std::cerr.rdbuf(printed.rdbuf());
  const int status = io::run_experiment(static_cast<int>(words.size()), argv.data(), experiment, [](io::CommandLine&) {},
                                        [&](const io::CommonOptions& options) {
                                          DroppedBall::Params nominal;
                                          ParticleOptions particle;
                                          particle.duration = options.duration;
                                          fault.apply(nominal, particle);
                                          return Ensemble<BallParticle>(BallParticle(uncertainty, nominal, particle), options.particles, options.seed);
                                        });
  std::cerr.rdbuf(previous);
  const std::string text = printed.str();
  return {status, text.substr(0, text.find('\n'))};
}

/// Writes `files` (a snapshot) as the whole content of `folder`.
inline void restore(const std::filesystem::path& folder, const std::map<std::string, std::string>& files) {
  std::filesystem::remove_all(folder);
  for (const auto& [name, bytes] : files) {
    std::filesystem::create_directories((folder / name).parent_path());
    std::ofstream(folder / name, std::ios::binary) << bytes;
  }
}

/// Prints the table (see the file comment), then {"table": "bad_inputs", "rows", "exited_0",
/// "touched_folder"}, which the issue wants 0 and 0. The folder is put back after a row that touched it, so each row starts
/// from the same earlier run.
inline void print_table() {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("partrace_bad_inputs_" + std::to_string(getpid()));
  std::filesystem::remove_all(folder);
  const ModelFault none{"", [](DroppedBall::Params&, ParticleOptions&) {}};
  const std::vector<std::string> common{"--out", folder.string(), "--quiet", "--threads", "1"};
  const auto with = [&](std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), common.begin(), common.end());
    return arguments;
  };
  if (run(with({}), none).first != 0) throw std::runtime_error("bad_inputs: the earlier run itself failed");
  const std::map<std::string, std::string> before = snapshot(folder);
  int rows = 0;
  int exited_zero = 0;
  int touched = 0;
  const auto row = [&](const char* table, const std::string& input, const std::pair<int, std::string>& result) {
    const bool unchanged = snapshot(folder) == before;
    ++rows;
    exited_zero += result.first == 0;
    touched += !unchanged;
    if (!unchanged) restore(folder, before);
    std::printf("{\"table\": \"%s\", \"input\": %s, \"exit_status\": %d, \"message\": %s, \"folder_unchanged\": %s}\n", table,
                json_string(input).c_str(), result.first, json_string(result.second).c_str(), unchanged ? "true" : "false");
  };
  const std::vector<std::vector<std::string>> command_lines = {
      {"--particles", "0"}, {"--bogus"}, {"--shard", "3/2"}, {"--duration", "-1"}, {"--threads", "4294967297"}, {"--particles", "5abc"},
      {"--duration", "1e300"}, {"--resume", "--overwrite"}, {}, {"--particles", "5", "--resume"}, {"--seed", "4", "--resume"},
      {"--poses", "bogus"}, {"--search", "bogus"}, {"--until-ci", "2"}, {"--budget", "-3"}, {"--particles", "1e15"}, {"--duration"}};
  for (const std::vector<std::string>& arguments : command_lines) {
    std::string input;
    for (const std::string& word : arguments) input += (input.empty() ? "" : " ") + word;
    row("bad_command_line", input.empty() ? "(no option: a new run into the folder)" : input, run(with(arguments), none));
  }
  const std::vector<ModelFault> faults = {
      {"mass = -0.2 kg", [](DroppedBall::Params& p, ParticleOptions&) { p.mass = -0.2; }},
      {"radius = 0 m", [](DroppedBall::Params& p, ParticleOptions&) { p.radius = 0.0; }},
      {"gravity = 1e9 m/s^2", [](DroppedBall::Params& p, ParticleOptions&) { p.gravity = 1e9; }},
      {"zero quaternion at the start", [](DroppedBall::Params& p, ParticleOptions&) { p.orientation = Quaternion(0, 0, 0, 0); }},
      {"contact regularization = 1e10", [](DroppedBall::Params& p, ParticleOptions&) { p.regularization = 1e10; }},
      {"two bodies named ball", [](DroppedBall::Params& p, ParticleOptions&) { p.duplicate_body = true; }},
      {"time step = 10 s", [](DroppedBall::Params&, ParticleOptions& o) { o.time_step = 10.0; }},
      {"time step = NaN", [](DroppedBall::Params&, ParticleOptions& o) { o.time_step = std::nan(""); }},
      {"control lag 1 s with 64 commands in flight every 10 ms", [](DroppedBall::Params&, ParticleOptions& o) { o.control_lag = {1.0, 0.0}; }},
      {"telemetry period = 0 s", [](DroppedBall::Params&, ParticleOptions& o) { o.telemetry_period = 0.0; }},
      {"sensor noise sigma = -1", [](DroppedBall::Params&, ParticleOptions& o) { o.sensor_noise.joint_position = -1.0; }},
  };
  for (const ModelFault& fault : faults) row("bad_model", fault.input, run(with({"--overwrite"}), fault));
  std::filesystem::remove_all(folder);
  std::printf("{\"table\": \"bad_inputs\", \"rows\": %d, \"exited_0\": %d, \"touched_folder\": %d}\n", rows, exited_zero, touched);
}

}  // namespace bad_inputs
