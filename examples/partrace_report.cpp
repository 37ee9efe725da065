// Re-analyses a finished (or interrupted) output folder without simulating again: reads the
// traces back, runs the divergence analysis, and rewrites summary.json (keeping the results of a
// --search), the plots and report.html (with the 3D replay of the traces in poses.jsonl; a
// folder without one gets the summary alone). A folder that is missing, broken or from another
// partrace format is reported, naming the file, and nothing in it is touched. So is a folder cut
// short by an interrupted run, unless --partial asks to analyse the traces it did finish.
//
//   partrace_report DIR [--channel NAME] [--heat-map X,Y] [--max-replayed N] [--partial] [--help]

#include <partrace/analysis.hpp>
#include <partrace/io.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace partrace;

/// The command line: the folder, the fan plot's channel, the heat map's parameters.
struct ReportOptions {
  std::string directory;
  std::string channel;
  std::optional<io::HeatMapPlot> heat_map;
  bool partial = false;
  std::size_t max_replayed = io::HtmlReportOptions{}.max_replayed_traces;
};

/// Parses the command line into `options`; returns the exit status when the program should stop.
std::optional<int> parse(int argc, char** argv, ReportOptions& options) {
  io::OptionParser parser("partrace_report",
                          "Recomputes the analysis (summary.json) and the plots of the output folder DIR from its\n"
                          "traces.jsonl, traces.csv and events.csv.");
  std::vector<std::string> folders;
  std::string heat_map;
  parser.set_positionals("DIR", "the output folder", &folders, 1, 1);
  parser.add_option("--channel", "NAME", "telemetry channel of the fan plot (default: the first channel)", &options.channel);
  parser.add_option("--heat-map", "X,Y", "also plot the end time over the sampled parameters X and Y (grid designs)", &heat_map);
  parser.add_option("--max-replayed", "N", "traces report.html's replay embeds at most (nominal, failures, divergent first)",
                    &options.max_replayed, {.min = 1});
  parser.add_flag("--partial", "analyse a folder cut short by an interrupted run (its finished traces)", &options.partial);
  io::ParseResult result = parser.parse(argc, argv);
  if (result.status == io::ParseStatus::run && !heat_map.empty()) {
    const std::size_t comma = heat_map.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == heat_map.size()) {
      result = parser.usage_error("--heat-map", "--heat-map needs two parameter names X,Y, got \"" + heat_map + "\"");
    } else {
      options.heat_map = io::HeatMapPlot{heat_map.substr(0, comma), heat_map.substr(comma + 1), "end time (s)", {}};
    }
  }
  if (const std::optional<int> exit_status = parser.handle(result)) return exit_status;
  options.directory = folders.front();
  return std::nullopt;
}

/// `summary` with the search results (failure_probability, boundaries) of the groups of the
/// summary.json in `directory` it replaces: a re-analysis does not redo a --search.
void keep_search_results(const std::string& directory, nlohmann::ordered_json& summary) {
  std::ifstream input(std::filesystem::path(directory) / io::summary_file_name);
  if (!input) return;
  const nlohmann::ordered_json earlier = nlohmann::ordered_json::parse(input, nullptr, false);
  if (earlier.is_discarded() || !earlier.contains("groups") || !summary.contains("groups")) return;
  for (const auto& old_group : earlier["groups"]) {
    for (auto& group : summary["groups"]) {
      if (!old_group.contains("group") || group["group"] != old_group["group"]) continue;
      for (const char* key : {"failure_probability", "boundaries"}) {
        if (old_group.contains(key)) group[key] = old_group[key];
      }
    }
  }
}

/// A sequence as the paper writes it, its middle elided when it is long.
std::string abbreviated(const analysis::ContactSequence& sequence) {
  constexpr std::size_t shown = 8;
  if (sequence.size() <= shown) return analysis::signature_text(sequence);
  const analysis::ContactSequence head(sequence.begin(), sequence.begin() + shown / 2);
  const analysis::ContactSequence tail(sequence.end() - shown / 2, sequence.end());
  std::string text = analysis::signature_text(head);
  text.pop_back();
  return text + ", ... " + std::to_string(sequence.size() - shown) + " more ..., " +
         analysis::signature_text(tail).substr(1);
}

/// One paragraph per group on standard output.
void print_group(const analysis::GroupReport& report) {
  std::printf("group %d %s: %zu particles, %zu success, %zu failure, %zu numerical failure\n", report.group,
              report.name.c_str(), report.particles, report.outcomes.success, report.outcomes.failure,
              report.outcomes.numerical_failure);
  if (report.success.rate) {
    std::printf("  success rate %.3f (95 %% CI %.3f to %.3f)\n", *report.success.rate, report.success.ci95.low,
                report.success.ci95.high);
  }
  const auto novel_clusters = std::count_if(report.clusters.begin(), report.clusters.end(),
                                            [](const analysis::SequenceCluster& cluster) { return cluster.novel; });
  std::printf("  %zu contact-sequence clusters (%td novel), %zu novel events, %zu outcome outliers\n",
              report.clusters.size(), novel_clusters, report.novel_events.size(), report.outliers.size());
  if (!report.clusters.empty()) {
    const analysis::SequenceCluster& common = report.clusters.front();
    std::printf("  most common (%zu traces): %s\n", common.size(), abbreviated(common.sequence).c_str());
  }
  if (!report.sensitivity.empty()) {
    const analysis::ParameterSensitivity& top = report.sensitivity.front();
    std::printf("  most telling parameter: %s (rank-biserial %.3f, %s)\n", top.parameter.c_str(), top.rank_biserial,
                std::string(analysis::to_string(top.direction)).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  ReportOptions options;
  if (const std::optional<int> exit_status = parse(argc, argv, options)) return *exit_status;

  io::LoadedRun loaded;
  try {
    loaded = io::load_run(options.directory);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "partrace_report: %s\nnothing was written.\n", error.what());
    return 1;
  }
  for (const std::string& warning : loaded.warnings) {
    std::fprintf(stderr, "partrace_report: %s%s\n", options.partial ? "warning: " : "", warning.c_str());
  }
  if (!loaded.warnings.empty() && !options.partial) {
    std::fprintf(stderr,
                 "partrace_report: %s was cut short by an interrupted run; nothing was written. Pass --partial to "
                 "analyse its %zu finished traces.\n",
                 options.directory.c_str(), loaded.traces.size());
    return 1;
  }
  if (loaded.traces.empty()) {
    std::fprintf(stderr, "partrace_report: %s holds no finished trace; nothing was written.\n",
                 options.directory.c_str());
    return 1;
  }
  if (!options.channel.empty() &&
      std::find(loaded.channels.begin(), loaded.channels.end(), options.channel) == loaded.channels.end()) {
    std::string known;
    for (const std::string& channel : loaded.channels) known += " " + channel;
    std::fprintf(stderr, "partrace_report: --channel %s: no such channel; %s has:%s\n", options.channel.c_str(),
                 options.directory.c_str(), known.empty() ? " none" : known.c_str());
    return 2;
  }

  try {
    const std::vector<analysis::GroupReport> reports = analysis::analyse(loaded.traces);
    auto summary_document = io::summary_json(loaded.run, loaded.traces, reports);
    keep_search_results(options.directory, summary_document);
    if (summary_document.contains("complete") && !summary_document["complete"].get<bool>()) {
      std::fprintf(stderr, "partrace_report: warning: %s is incomplete: %zu of its particles are missing (summary.json says \"complete\": false)\n",
                   options.directory.c_str(), summary_document["missing_particles"].get<std::size_t>());
    }
    const auto summary = io::write_summary(options.directory, summary_document);
    io::PlotOptions plot_options;
    plot_options.telemetry_channel = options.channel;
    plot_options.heat_map = options.heat_map;
    const io::PlotReport plots = io::write_plots(options.directory, loaded.traces, reports, plot_options);
    std::printf("%s: %zu traces of experiment \"%s\" (seed %llu)\n", options.directory.c_str(), loaded.traces.size(),
                loaded.run.experiment.c_str(), static_cast<unsigned long long>(loaded.run.seed));
    for (const analysis::GroupReport& report : reports) print_group(report);
    std::printf("wrote %s and %zu plot scripts\n", summary.string().c_str(), plots.scripts.size());
    for (const std::string& skipped : plots.skipped) std::printf("  skipped %s\n", skipped.c_str());
    for (const std::string& image : plots.rendering.rendered) std::printf("  rendered %s\n", image.c_str());
    if (const int status = io::report_rendering("partrace_report", plots.rendering); status != 0) return status;
    io::HtmlReportOptions page_options;
    page_options.max_replayed_traces = options.max_replayed;
    const io::HtmlReport page = io::write_html_report(options.directory, loaded.run, loaded.traces, reports, page_options);
    std::printf("wrote %s (%.1f MB, %s)\n", page.file.string().c_str(), static_cast<double>(page.bytes) / 1e6,
                page.replay ? (std::to_string(page.replayed) + " traces in the replay" +
                               (page.left_out ? ", " + std::to_string(page.left_out) + " left out" : std::string()))
                                  .c_str()
                            : page.why_no_replay.c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "partrace_report: %s\n", error.what());
    return 1;
  }
  return 0;
}
