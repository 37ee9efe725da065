#pragma once
/// \file
/// Definitions of partrace/io/command_line.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/command_line.hpp>

namespace partrace::io {

PARTRACE_DECL CommandLine::CommandLine(std::string program, std::string summary, CommonOptions defaults)
    : OptionParser(std::move(program), std::move(summary)), options_(std::move(defaults)) {
  add_option("--particles", "N", "number of particles", &options_.particles, {.min = 1});
  add_option("--threads", "T", "worker threads", &options_.threads, {.min = 1, .max = double(max_threads)});
  add_option("--seed", "S", "seed of the ensemble's random streams", &options_.seed);
  add_option("--duration", "SECONDS", "simulated time per particle", &options_.duration,
             {.min = std::numeric_limits<double>::min(), .max = max_duration});
  add("--out", "DIR", "output folder", options_.out.string(), [this](std::string_view text) -> std::optional<std::string> {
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

PARTRACE_DECL std::optional<std::string> CommandLine::parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return "expected K/N";
  const auto index = detail::parse_integer<std::size_t>(text.substr(0, slash));
  const auto count = detail::parse_integer<std::size_t>(text.substr(slash + 1));
  if (!index || !count) return "expected K/N with integers K and N";
  if (*count == 0 || *index >= *count) return "expected K/N with 0 <= K < N";
  options_.shard = {*index, *count};
  return std::nullopt;
}

PARTRACE_DECL void add_search_options(CommandLine& command_line, SearchOptions& search) {
  command_line.add_option("--search", "METHOD",
                          "after the run, per group: none, subset or cross-entropy (estimate P(margin < 0)), or boundary "
                          "(bisect between particles with different outcomes)",
                          &search.method);
  command_line.add_option("--until-ci", "WIDTH",
                          "add particles in batches until each group's success-rate 95 % interval is narrower (0: off)", &search.until_ci);
  command_line.add_option(
      "--budget", "N", "simulations per group at most for --until-ci and --search (0: 100 batches, or the search's own)", &search.budget);
}

PARTRACE_DECL std::optional<ParseResult> search_options_error(const CommandLine& command_line, const SearchOptions& search) {
  if (search.method != "none" && search.method != "subset" && search.method != "cross-entropy" && search.method != "boundary") {
    return command_line.usage_error("--search",
                                    "--search: expected none, subset, cross-entropy or boundary, got \"" + search.method + "\"");
  }
  if (!(search.until_ci >= 0.0 && search.until_ci < 1.0)) {
    return command_line.usage_error("--until-ci", "--until-ci: expected a width in [0, 1), got " + std::to_string(search.until_ci));
  }
  if (search.until_ci > 0.0 && command_line.options().shard.count > 1) {
    return command_line.usage_error("--until-ci", "--until-ci needs every group's count: it cannot be combined with --shard");
  }
  return std::nullopt;
}

}  // namespace partrace::io
