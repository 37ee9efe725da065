#pragma once
/// \file
/// Command-line handling shared by the shipped binaries: `--particles N --threads T --seed S
/// --duration SECONDS --out DIR --shard K/N --quiet --help`, plus options each experiment
/// registers. Parsing never exits the process: it returns a ParseResult, and `handle` prints what
/// is due and gives the binary its exit status:
/// ```cpp
/// io::CommandLine command_line("passive_walker", "The passive walker of the paper.", defaults);
/// command_line.add_option("--slope", "RADIANS", "ramp slope", &slope);
/// // prints help (returns 0) or the error and usage (returns 2); nothing when the options are good:
/// if (auto exit_status = command_line.handle(command_line.parse(argc, argv))) return *exit_status;
/// const io::CommonOptions& options = command_line.options();
/// ```

#include <partrace/io/detail/exact_numbers.hpp>
#include <partrace/io/folder_format.hpp>
#include <partrace/particle/ensemble.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace partrace::io {

namespace detail {

/// What an experiment's own option may write into: a number (not bool: use a flag) or a string.
template <typename Value>
concept CommandLineValue =
    (std::is_arithmetic_v<Value> && !std::is_same_v<Value, bool>) || std::is_same_v<Value, std::string>;

}  // namespace detail

/// The options every shipped binary takes. A binary passes its own defaults (the paper's run).
struct CommonOptions {
  std::size_t particles = 100;            ///< number of particles (at least 1)
  std::size_t threads = 1;                ///< worker threads (at least 1)
  std::uint64_t seed = 1;                 ///< the ensemble's seed
  double duration = 10.0;                 ///< s: simulated time per particle (positive)
  std::filesystem::path out = "results";  ///< output folder
  bool quiet = false;                     ///< no progress line
  Shard shard;                            ///< the slice of the ensemble to run (particle/ensemble.hpp)
  PoseRecording poses = PoseRecording::automatic;  ///< which traces keep body poses for the replay (io/folder_format.hpp)
};

/// What parse found.
enum class ParseStatus {
  run,          ///< options are good: run the experiment
  help,         ///< --help was given: print usage, exit 0
  usage_error,  ///< a bad option or value: print the message and usage, exit 2
};

/// The outcome of CommandLine::parse.
struct ParseResult {
  ParseStatus status = ParseStatus::run;  ///< what to do
  std::string option;                     ///< the offending option (usage_error)
  std::string message;                    ///< what is wrong with it, naming it (usage_error)

  /// The process exit status for help (0) and usage errors (2).
  int exit_status() const { return status == ParseStatus::usage_error ? 2 : 0; }
};

/// Parser of a binary's command line: the common options plus registered extras.
class CommandLine {
 public:
  /// A parser for `program`, described by `summary` in the usage text, starting from `defaults`.
  CommandLine(std::string program, std::string summary, CommonOptions defaults = {})
      : program_(std::move(program)), summary_(std::move(summary)), options_(std::move(defaults)) {
    add("--particles", "N", "number of particles", std::to_string(options_.particles),
        [this](std::string_view text) { return parse_count(text, options_.particles); });
    add("--threads", "T", "worker threads", std::to_string(options_.threads),
        [this](std::string_view text) { return parse_count(text, options_.threads); });
    add("--seed", "S", "seed of the ensemble's random streams", std::to_string(options_.seed),
        [this](std::string_view text) -> std::optional<std::string> {
          const auto seed = detail::parse_integer<std::uint64_t>(text);
          if (!seed) return "expected an unsigned integer";
          options_.seed = *seed;
          return std::nullopt;
        });
    add("--duration", "SECONDS", "simulated time per particle", value_text(options_.duration),
        [this](std::string_view text) -> std::optional<std::string> {
          const auto duration = detail::parse_double(text);
          if (!duration || !std::isfinite(*duration) || *duration <= 0.0)
            return "expected a positive number of seconds";
          options_.duration = *duration;
          return std::nullopt;
        });
    add("--out", "DIR", "output folder", options_.out.string(),
        [this](std::string_view text) -> std::optional<std::string> {
          if (text.empty()) return "expected a folder";
          options_.out = std::string(text);
          return std::nullopt;
        });
    add("--shard", "K/N", "run only the particles i with i % N == K (0 <= K < N)",
        std::to_string(options_.shard.index) + "/" + std::to_string(options_.shard.count),
        [this](std::string_view text) { return parse_shard(text); });
    add_flag("--quiet", "no progress line on standard error", &options_.quiet);
    add("--poses", "auto|all|none", "which traces keep body poses for report.html's replay", std::string(to_string(options_.poses)),
        [this](std::string_view text) -> std::optional<std::string> {
          const auto recording = pose_recording_named(text);
          if (!recording) return "expected auto, all or none";
          options_.poses = *recording;
          return std::nullopt;
        });
  }

  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  /// Registers `--name VALUE` writing into `*value` (a number or a std::string), whose value when
  /// registered is shown as the default. The binary checks ranges after parsing (see usage_error).
  /// Throws std::invalid_argument when the name is not `--something` or is taken.
  template <detail::CommandLineValue Value>
  void add_option(std::string name, std::string placeholder, std::string help, Value* value) {
    const std::string default_text = value_text(*value);
    add(std::move(name), std::move(placeholder), std::move(help), default_text,
        [value](std::string_view text) -> std::optional<std::string> {
          if constexpr (std::is_same_v<Value, std::string>) {
            *value = std::string(text);
          } else if constexpr (std::is_floating_point_v<Value>) {
            const auto parsed = detail::parse_double(text);
            if (!parsed || !std::isfinite(*parsed)) return "expected a number";
            *value = static_cast<Value>(*parsed);
          } else {
            const auto parsed = detail::parse_integer<Value>(text);
            if (!parsed) return "expected an integer";
            *value = *parsed;
          }
          return std::nullopt;
        });
  }

  /// Registers the flag `--name` (no value), which sets `*value` to true. Throws as add_option.
  void add_flag(std::string name, std::string help, bool* value) {
    Option option;
    option.name = std::move(name);
    option.help = std::move(help);
    option.flag = value;
    register_option(std::move(option));
  }

  /// Parses `argv[1 .. argc)`: `--name VALUE`, `--name=VALUE` or `--flag`; an option given twice
  /// keeps its last value. Writes the values it reads into options() and the registered
  /// extras; the first bad option stops it with a usage error naming that option.
  ParseResult parse(int argc, const char* const* argv) {
    for (int i = 1; i < argc; ++i) {
      const std::string_view argument(argv[i]);
      if (argument == "--help" || argument == "-h") return {ParseStatus::help, std::string(argument), {}};
      const std::size_t equals = argument.find('=');
      const std::string name(argument.substr(0, equals));
      Option* option = find(name);
      if (!argument.starts_with("--") || option == nullptr) {
        return usage_error(
            name, argument.starts_with("-") ? "unknown option " + name : "unexpected argument \"" + name + "\"");
      }
      if (option->flag != nullptr) {
        if (equals != std::string_view::npos) return usage_error(name, name + " takes no value");
        *option->flag = true;
        continue;
      }
      std::string_view text;
      if (equals != std::string_view::npos) {
        text = argument.substr(equals + 1);
      } else if (i + 1 < argc) {
        text = argv[++i];
      } else {
        return usage_error(name, name + " needs a value " + option->placeholder);
      }
      if (const std::optional<std::string> problem = option->read(text)) {
        return usage_error(name, name + ": " + *problem + ", got \"" + std::string(text) + "\"");
      }
    }
    return {};
  }

  /// The common options, as parsed.
  const CommonOptions& options() const { return options_; }

  /// A usage error about `option`, for checks the binary makes after parsing (pass it to handle).
  ParseResult usage_error(std::string option, std::string message) const {
    return {ParseStatus::usage_error, std::move(option), std::move(message)};
  }

  /// The usage text: a line of synopsis, the summary, one line per option with its default.
  std::string usage() const {
    std::ostringstream text;
    text << "usage: " << program_ << " [options]\n" << summary_ << "\n\noptions:\n";
    auto write_line = [&](const std::string& synopsis, const std::string& help) {
      constexpr std::size_t help_column = 25;
      std::string left = "  " + synopsis;
      left.resize(std::max(left.size() + 1, help_column), ' ');
      text << left << help << "\n";
    };
    for (const Option& option : options_list_) {
      write_line(option.name + (option.placeholder.empty() ? "" : " " + option.placeholder),
                 option.help + (option.default_text.empty() ? "" : " (default " + option.default_text + ")"));
    }
    write_line("--help", "print this and exit");
    return text.str();
  }

  /// Acts on `result`: for help, prints the usage to `out` and returns 0; for a usage error,
  /// prints the message and the usage to `errors` and returns 2; to run, returns nothing.
  std::optional<int> handle(const ParseResult& result, std::ostream& out = std::cout,
                            std::ostream& errors = std::cerr) const {
    switch (result.status) {
      case ParseStatus::run:
        return std::nullopt;
      case ParseStatus::help:
        out << usage();
        break;
      case ParseStatus::usage_error:
        errors << program_ << ": " << result.message << "\n\n" << usage();
        break;
    }
    return result.exit_status();
  }

 private:
  /// One option: a value read by `read` (which returns what is wrong, if anything), or a flag.
  struct Option {
    std::string name;
    std::string placeholder;
    std::string help;
    std::string default_text;
    std::function<std::optional<std::string>(std::string_view)> read;
    bool* flag = nullptr;
  };

  void add(std::string name, std::string placeholder, std::string help, std::string default_text,
           std::function<std::optional<std::string>(std::string_view)> read) {
    Option option;
    option.name = std::move(name);
    option.placeholder = std::move(placeholder);
    option.help = std::move(help);
    option.default_text = std::move(default_text);
    option.read = std::move(read);
    register_option(std::move(option));
  }

  /// Adds `option`; throws std::invalid_argument when its name is not `--something` or is taken.
  void register_option(Option option) {
    if (!option.name.starts_with("--") || option.name.size() < 3 || option.name.find('=') != std::string::npos) {
      throw std::invalid_argument("CommandLine: option name \"" + option.name + "\" must look like --name");
    }
    if (option.name == "--help" || find(option.name) != nullptr) {
      throw std::invalid_argument("CommandLine: option " + option.name + " is registered twice");
    }
    options_list_.push_back(std::move(option));
  }

  Option* find(const std::string& name) {
    for (Option& option : options_list_) {
      if (option.name == name) return &option;
    }
    return nullptr;
  }

  template <typename Value>
  static std::string value_text(const Value& value) {
    if constexpr (std::is_same_v<Value, std::string>) {
      return value.empty() ? "\"\"" : value;
    } else if constexpr (std::is_floating_point_v<Value>) {
      std::ostringstream text;
      text << value;
      return text.str();
    } else {
      return std::to_string(value);
    }
  }

  static std::optional<std::string> parse_count(std::string_view text, std::size_t& count) {
    const auto parsed = detail::parse_integer<std::size_t>(text);
    if (!parsed || *parsed == 0) return "expected a positive integer";
    count = *parsed;
    return std::nullopt;
  }

  std::optional<std::string> parse_shard(std::string_view text) {
    const std::size_t slash = text.find('/');
    if (slash == std::string_view::npos) return "expected K/N";
    const auto index = detail::parse_integer<std::size_t>(text.substr(0, slash));
    const auto count = detail::parse_integer<std::size_t>(text.substr(slash + 1));
    if (!index || !count) return "expected K/N with integers K and N";
    if (*count == 0 || *index >= *count) return "expected K/N with 0 <= K < N";
    options_.shard = {*index, *count};
    return std::nullopt;
  }

  std::string program_;
  std::string summary_;
  CommonOptions options_;
  std::vector<Option> options_list_;
};

}  // namespace partrace::io
