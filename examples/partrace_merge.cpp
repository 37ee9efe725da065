// Merges the output folders of the shards of one run (`--shard k/n` jobs of a job array) into one
// folder, then analyses and plots it as if the run had been made in one piece. The shards must be
// of the same experiment and seed, and no particle may appear twice.
//
//   partrace_merge OUT SHARD_DIR... [--channel NAME]

#include <partrace/analysis.hpp>
#include <partrace/io.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <set>
#include <string>
#include <vector>

using namespace partrace;

int main(int argc, char** argv) {
  std::vector<std::string> arguments(argv + 1, argv + argc);
  io::PlotOptions plots;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    if (arguments[i] == "--channel" && i + 1 < arguments.size()) {
      plots.telemetry_channel = arguments[i + 1];
      arguments.erase(arguments.begin() + static_cast<long>(i), arguments.begin() + static_cast<long>(i) + 2);
      --i;
    } else if (arguments[i] == "--help" || arguments[i].starts_with("--")) {
      std::fprintf(stderr, "usage: partrace_merge OUT SHARD_DIR... [--channel NAME]\n");
      return arguments[i] == "--help" ? 0 : 2;
    }
  }
  if (arguments.size() < 2) {
    std::fprintf(stderr, "usage: partrace_merge OUT SHARD_DIR... [--channel NAME]\n");
    return 2;
  }
  try {
    std::vector<io::LoadedRun> shards;
    for (std::size_t i = 1; i < arguments.size(); ++i) shards.push_back(io::load_run(arguments[i]));
    const io::RunDescription& run = shards.front().run;
    std::vector<Trace> traces;
    std::set<std::size_t> seen;
    for (std::size_t s = 0; s < shards.size(); ++s) {
      const std::string& folder = arguments[s + 1];
      if (shards[s].run.experiment != run.experiment || shards[s].run.seed != run.seed) {
        std::fprintf(stderr, "partrace_merge: %s holds experiment '%s' seed %llu, the first shard '%s' seed %llu\n", folder.c_str(),
                     shards[s].run.experiment.c_str(), static_cast<unsigned long long>(shards[s].run.seed), run.experiment.c_str(),
                     static_cast<unsigned long long>(run.seed));
        return 1;
      }
      for (Trace& trace : shards[s].traces) {
        if (!seen.insert(trace.index).second) {
          std::fprintf(stderr, "partrace_merge: particle %zu appears in more than one shard (again in %s)\n", trace.index, folder.c_str());
          return 1;
        }
        traces.push_back(std::move(trace));
      }
    }
    std::sort(traces.begin(), traces.end(), [](const Trace& a, const Trace& b) { return a.index < b.index; });
    io::OutputFolder merged(arguments[0], run);
    for (const Trace& trace : traces) merged.append(trace);
    const io::FinishReport report = merged.finish(traces, analysis::analyse(traces), plots);
    std::fprintf(stderr, "partrace_merge: %zu particles from %zu shards; wrote %s\n", traces.size(), shards.size(), report.summary.c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "partrace_merge: %s\n", error.what());
    return 1;
  }
}
