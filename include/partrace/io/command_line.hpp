#pragma once
/// \file
/// Command-line handling shared by the experiment binaries: `--particles N --threads T --seed S
/// --duration SECONDS --out DIR --shard K/N --quiet --help`, plus options each experiment
/// registers, on OptionParser's rules (strict numbers with ranges, usage on a bad option, exit
/// status 2). Parsing never exits the process: it returns a ParseResult, and `handle` prints what
/// is due and gives the binary its exit status:
/// ```cpp
/// io::CommandLine command_line("passive_walker", "The passive walker of the paper.", defaults);
/// command_line.add_option("--slope", "RADIANS", "ramp slope", &slope, {.min = 0, .max = 0.5});
/// // prints help (returns 0) or the error and usage (returns 2); nothing when the options are good:
/// if (auto exit_status = command_line.handle(command_line.parse(argc, argv))) return *exit_status;
/// const io::CommonOptions& options = command_line.options();
/// ```

#include <partrace/compilation.hpp>
#include <partrace/io/detail/exact_numbers.hpp>
#include <partrace/io/option_parser.hpp>
#include <partrace/io/folder_format.hpp>
#include <partrace/particle/ensemble.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace partrace::io {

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

/// The largest --threads value: more workers than this only add memory and contention.
inline constexpr std::size_t max_threads = 1024;
/// s: the longest --duration; beyond it a step of a millisecond would be lost in the rounding of
/// the time (and no run would finish).
inline constexpr double max_duration = 1e9;

/// Parser of an experiment binary's command line: the common options plus registered extras.
class CommandLine : public OptionParser {
 public:
  /// A parser for `program`, described by `summary` in the usage text, starting from `defaults`.
  CommandLine(std::string program, std::string summary, CommonOptions defaults = {});

  /// The common options, as parsed.
  const CommonOptions& options() const { return options_; }

 private:
  std::optional<std::string> parse_shard(std::string_view text);

  CommonOptions options_;
};

/// The options of the adaptive studies (search/) that run_experiment adds to every binary.
struct SearchOptions {
  std::string method = "none";  ///< --search: none, subset, cross-entropy or boundary
  double until_ci = 0.0;        ///< --until-ci: success-rate interval width to reach by adding particles (0: off)
  std::size_t budget = 0;       ///< --budget: simulations per group at most for --until-ci and --search (0: their defaults)
};

/// Registers --search METHOD, --until-ci WIDTH and --budget N, writing into `search`.
PARTRACE_DECL void add_search_options(CommandLine& command_line, SearchOptions& search);

/// A usage error naming the option of `search` that is out of range, or nothing when all are good.
PARTRACE_DECL std::optional<ParseResult> search_options_error(const CommandLine& command_line, const SearchOptions& search);

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/command_line.ipp>
#endif
