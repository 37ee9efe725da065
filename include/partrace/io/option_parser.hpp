#pragma once
/// \file
/// `OptionParser`: the command-line rules every shipped binary follows (experiments, tools,
/// benchmarks). `--name VALUE`, `--name=VALUE` and `--flag`; numbers parsed strictly (no trailing
/// garbage, no wrap-around: `5abc` and `--threads 4294967297` are errors) and checked against the
/// range each option declares; positional arguments declared with their count; `--help` prints
/// the usage and exits 0, a bad command line prints the message and the usage and exits 2.
/// Parsing never exits the process: it returns a ParseResult and `handle` turns it into the exit
/// status.
/// ```cpp
/// io::OptionParser parser("dynamics", "Times the multibody algorithms.");
/// double seconds = 0.2;
/// parser.add_option("--seconds", "S", "time per measurement", &seconds, {.min = 1e-3, .max = 3600});
/// if (auto exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
/// ```

#include <partrace/compilation.hpp>
#include <partrace/io/detail/exact_numbers.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iostream>
#include <limits>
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

/// What an option may write into: a number (not bool: use a flag) or a string.
template <typename Value>
concept CommandLineValue =
    (std::is_arithmetic_v<Value> && !std::is_same_v<Value, bool>) || std::is_same_v<Value, std::string>;

}  // namespace detail

/// The closed interval of values a numeric option accepts (both ends included).
struct ValueRange {
  double min = -std::numeric_limits<double>::infinity();  ///< smallest accepted value
  double max = std::numeric_limits<double>::infinity();   ///< largest accepted value
};

/// What parse found.
enum class ParseStatus {
  run,          ///< options are good: run the experiment
  help,         ///< --help was given: print usage, exit 0
  usage_error,  ///< a bad option or value: print the message and usage, exit 2
};

/// The outcome of OptionParser::parse.
struct ParseResult {
  ParseStatus status = ParseStatus::run;  ///< what to do
  std::string option;                     ///< the offending option (usage_error)
  std::string message;                    ///< what is wrong with it, naming it (usage_error)

  /// The process exit status for help (0) and usage errors (2).
  int exit_status() const { return status == ParseStatus::usage_error ? 2 : 0; }
};

/// A command-line parser of registered options, flags and positional arguments.
class OptionParser {
 public:
  /// A parser for `program`, described by `summary` in the usage text.
  OptionParser(std::string program, std::string summary) : program_(std::move(program)), summary_(std::move(summary)) {}

  OptionParser(const OptionParser&) = delete;
  OptionParser& operator=(const OptionParser&) = delete;
  virtual ~OptionParser() = default;

  /// Registers `--name VALUE` writing into `*value` (a number or a std::string), whose value when
  /// registered is shown as the default. A number must be of the option's type (an integer that
  /// fits) and inside `range`. Throws std::invalid_argument when the name is not `--something`
  /// or is taken.
  template <detail::CommandLineValue Value>
  void add_option(std::string name, std::string placeholder, std::string help, Value* value, ValueRange range = {}) {
    const std::string default_text = value_text(*value);
    add(std::move(name), std::move(placeholder), std::move(help), default_text,
        [value, range](std::string_view text) -> std::optional<std::string> {
          if constexpr (std::is_same_v<Value, std::string>) {
            *value = std::string(text);
          } else if constexpr (std::is_floating_point_v<Value>) {
            const auto parsed = detail::parse_double(text);
            if (!parsed || !std::isfinite(*parsed)) return "expected a number";
            if (*parsed < range.min || *parsed > range.max) return range_text(range);
            *value = static_cast<Value>(*parsed);
          } else {
            const auto parsed = detail::parse_integer<Value>(text);
            if (!parsed) return "expected an integer from " + value_text(std::numeric_limits<Value>::lowest()) + " to " +
                                value_text(std::numeric_limits<Value>::max());
            if (static_cast<double>(*parsed) < range.min || static_cast<double>(*parsed) > range.max) {
              return range_text(range);
            }
            *value = *parsed;
          }
          return std::nullopt;
        });
  }

  /// Registers the flag `--name` (no value), which sets `*value` to true. Throws as add_option.
  void add_flag(std::string name, std::string help, bool* value);

  /// Declares the positional arguments (those not starting with `-`), collected into `*values` in
  /// order: at least `min_count` and at most `max_count`. `synopsis` shows them in the usage
  /// line (e.g. "OUT SHARD_DIR..."). Without this declaration a positional argument is an error.
  void set_positionals(std::string synopsis, std::string help, std::vector<std::string>* values, std::size_t min_count,
                       std::size_t max_count = std::numeric_limits<std::size_t>::max());

  /// Parses `argv[1 .. argc)`; an option given twice keeps its last value. Writes the values it
  /// reads into the registered places; the first bad argument stops it with a usage error
  /// naming it.
  ParseResult parse(int argc, const char* const* argv);

  /// A usage error about `option`, for checks the binary makes after parsing (pass it to handle).
  ParseResult usage_error(std::string option, std::string message) const;

  /// Every option and flag with the text of its value: the one given on the command line (the
  /// last, if given twice), else its default; flags as "true" or "false". In registration order.
  std::vector<std::pair<std::string, std::string>> values() const;

  /// The usage text: a line of synopsis, the summary, one line per option with its default.
  std::string usage() const;

  /// Acts on `result`: for help, prints the usage to `out` and returns 0; for a usage error,
  /// prints the message and the usage to `errors` and returns 2; to run, returns nothing.
  std::optional<int> handle(const ParseResult& result, std::ostream& out = std::cout,
                            std::ostream& errors = std::cerr) const;

 protected:
  /// Registers `--name VALUE` read by `read`, which returns what is wrong with a value, if
  /// anything. Throws as add_option.
  void add(std::string name, std::string placeholder, std::string help, std::string default_text,
           std::function<std::optional<std::string>(std::string_view)> read);

  /// `value` as the usage text shows it.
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

  /// "expected a value from MIN to MAX" for `range`.
  static std::string range_text(const ValueRange& range);

 private:
  /// One option: a value read by `read` (which returns what is wrong, if anything), or a flag.
  struct Option {
    std::string name;
    std::string placeholder;
    std::string help;
    std::string default_text;
    std::function<std::optional<std::string>(std::string_view)> read;
    bool* flag = nullptr;
    std::optional<std::string> given_text;  // the value given on the command line, if any
  };

  /// Adds `option`; throws std::invalid_argument when its name is not `--something` or is taken.
  void register_option(Option option);

  Option* find(const std::string& name);

  std::string program_;
  std::string summary_;
  std::vector<Option> options_list_;
  std::string positional_synopsis_;
  std::string positional_help_;
  std::vector<std::string>* positionals_ = nullptr;
  std::size_t positional_min_ = 0;
  std::size_t positional_max_ = 0;
};

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/option_parser.ipp>
#endif
