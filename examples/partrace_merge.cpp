// Merges the output folders of the shards of one run (`--shard k/n` jobs of a job array) into one
// folder, then analyses and plots it as if the run had been made in one piece. The shards must be
// of the same run (experiment, seed, configuration and options, partrace version), every shard
// 0..n-1 must be there exactly once, and each must be complete: a missing shard, a shard cut off
// by an interrupted write or a particle that appears twice is refused, naming it.
//
//   partrace_merge OUT SHARD_DIR... [--channel NAME] [--overwrite]

#include <partrace/analysis.hpp>
#include <partrace/io.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

using namespace partrace;

namespace {

/// The shard {index, count} a folder's run says it is (the whole run, 0/1, when it does not).
std::pair<std::size_t, std::size_t> shard_of(const io::RunDescription& run) {
  if (!run.configuration.contains("shard")) return {0, 1};
  const auto& shard = run.configuration["shard"];
  return {shard.at("index").get<std::size_t>(), shard.at("count").get<std::size_t>()};
}

/// What is wrong with merging `shards` (loaded from `folders`), or nothing.
std::optional<std::string> merge_problem(const std::vector<io::LoadedRun>& shards, const std::vector<std::string>& folders) {
  const io::RunDescription& first = shards.front().run;
  const std::size_t count = shard_of(first).second;
  std::map<std::size_t, std::string> seen_shards;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    if (const auto difference = io::run_difference(first, shards[s].run, {"shard"})) {
      return folders[s] + " is not a shard of the run in " + folders.front() + ": " + *difference;
    }
    if (!shards[s].warnings.empty()) {
      return folders[s] + " was cut off by an interrupted write (" + shards[s].warnings.front() +
             "); finish it with --resume before merging";
    }
    const auto [index, shard_count] = shard_of(shards[s].run);
    if (shard_count != count) {
      return folders[s] + " is shard " + std::to_string(index) + "/" + std::to_string(shard_count) + ", " + folders.front() +
             " one of " + std::to_string(count);
    }
    if (const auto [where, inserted] = seen_shards.emplace(index, folders[s]); !inserted) {
      return "shard " + std::to_string(index) + "/" + std::to_string(count) + " is given twice: " + where->second + " and " +
             folders[s];
    }
    if (const auto expected = io::expected_particles(shards[s].run); expected && *expected != shards[s].traces.size()) {
      return folders[s] + " holds " + std::to_string(shards[s].traces.size()) + " of its " + std::to_string(*expected) +
             " particles; finish it with --resume before merging";
    }
  }
  for (std::size_t index = 0; index < count; ++index) {
    if (!seen_shards.contains(index)) return "shard " + std::to_string(index) + "/" + std::to_string(count) + " is missing";
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  io::OptionParser parser("partrace_merge", "Merges the output folders of the shards of one run into OUT and analyses it.");
  std::vector<std::string> folders;
  io::PlotOptions plots;
  bool overwrite = false;
  parser.set_positionals("OUT SHARD_DIR...", "the merged folder, then every shard's folder", &folders, 2);
  parser.add_option("--channel", "NAME", "telemetry channel of the fan plot (default: the first channel)", &plots.telemetry_channel);
  parser.add_flag("--overwrite", "replace the results of an earlier run in OUT", &overwrite);
  if (const std::optional<int> exit_status = parser.handle(parser.parse(argc, argv))) return *exit_status;
  const std::string out = folders.front();
  folders.erase(folders.begin());
  try {
    std::vector<io::LoadedRun> shards;
    for (const std::string& folder : folders) shards.push_back(io::load_run(folder));
    if (const std::optional<std::string> problem = merge_problem(shards, folders)) {
      std::fprintf(stderr, "partrace_merge: %s; nothing was written\n", problem->c_str());
      return 1;
    }
    std::vector<Trace> traces;
    std::set<std::size_t> seen;
    for (std::size_t s = 0; s < shards.size(); ++s) {
      for (Trace& trace : shards[s].traces) {
        if (!seen.insert(trace.index).second) {
          std::fprintf(stderr, "partrace_merge: particle %zu appears in more than one shard (again in %s); nothing was written\n",
                       trace.index, folders[s].c_str());
          return 1;
        }
        traces.push_back(std::move(trace));
      }
    }
    std::sort(traces.begin(), traces.end(), [](const Trace& a, const Trace& b) { return a.index < b.index; });
    io::RunDescription run = shards.front().run;
    run.configuration["shard"] = {{"index", 0}, {"count", 1}};
    io::OutputFolder merged(out, run, overwrite ? io::OpenMode::overwrite : io::OpenMode::create);
    for (const Trace& trace : traces) merged.append(trace);
    const io::FinishReport report = merged.finish(traces, analysis::analyse(traces), plots);
    std::fprintf(stderr, "partrace_merge: %zu particles from %zu shards; wrote %s\n", traces.size(), shards.size(), report.summary.c_str());
    return io::report_rendering("partrace_merge", report.plots.rendering);
  } catch (const io::FolderInUse& error) {
    std::fprintf(stderr, "partrace_merge: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "partrace_merge: %s\n", error.what());
    return 1;
  }
}
