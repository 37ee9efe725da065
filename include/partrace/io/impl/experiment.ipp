#pragma once
/// \file
/// Definitions of partrace/io/experiment.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/experiment.hpp>

#include <partrace/analysis.hpp>
#include <partrace/io/html_report.hpp>
#include <partrace/io/output_folder.hpp>
#include <partrace/io/pose_file.hpp>
#include <partrace/io/progress.hpp>

#include <algorithm>
#include <csignal>
#include <exception>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include <unistd.h>

namespace partrace::io {
namespace detail {

PARTRACE_DECL std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

extern "C" inline void on_interrupt(int) { interrupted().store(true); }

/// Installs the Ctrl-C handler that asks the ensemble to stop, and puts the previous one back
/// when it goes out of scope, however the run ends.
class InterruptHandler {
 public:
  InterruptHandler() : previous_(std::signal(SIGINT, on_interrupt)) {}
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
  ~InterruptHandler() { std::signal(SIGINT, previous_); }

 private:
  void (*previous_)(int);
};

/// Bytes of memory on this machine (0 when the system does not say).
PARTRACE_DECL double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page_size > 0 ? static_cast<double>(pages) * static_cast<double>(page_size) : 0.0;
}

PARTRACE_DECL void check_memory(std::size_t particles) {
  const double needed = static_cast<double>(particles) * bytes_per_particle_at_least;
  const double available = physical_memory_bytes();
  if (available > 0.0 && needed > available) {
    std::ostringstream message;
    message << particles << " particles need at least " << needed / double(1 << 30) << " GiB of memory for their traces; this machine has "
            << available / double(1 << 30) << " GiB (run fewer, or split the run with --shard K/N)";
    throw std::invalid_argument(message.str());
  }
}

}  // namespace detail

PARTRACE_DECL int report_rendering(const std::string& program, const RenderReport& rendering) {
  for (const std::string& failure : rendering.failures) std::cerr << program << ": " << failure << "\n";
  return rendering.gnuplot_found && !rendering.failures.empty() ? 1 : 0;
}

PARTRACE_DECL int run_experiment_driver(int argc, char** argv, const Experiment& experiment, const std::function<void(CommandLine&)>& add_options,
                                        const std::function<ExperimentEnsemble(const CommonOptions&, bool record_poses)>& make_ensemble,
                                        const RankControl& ranks) {
  CommandLine command_line(argc > 0 ? argv[0] : experiment.name, experiment.summary, experiment.defaults);
  bool resume = false;
  bool overwrite = false;
  command_line.add_flag("--resume", "keep the finished particles of an interrupted run in --out and run the rest", &resume);
  command_line.add_flag("--overwrite", "replace the results of an earlier run in --out", &overwrite);
  const std::size_t common_option_count = command_line.values().size();
  SearchOptions search;
  add_search_options(command_line, search);
  add_options(command_line);
  if (std::optional<int> status = command_line.handle(command_line.parse(argc, argv))) return *status;
  if (resume && overwrite) {
    return *command_line.handle(command_line.usage_error("--overwrite", "--resume and --overwrite exclude each other"));
  }
  if (const std::optional<ParseResult> error = search_options_error(command_line, search)) return *command_line.handle(*error);
  const CommonOptions& options = command_line.options();
  const std::string program = experiment.name;
  const RankLayout layout = ranks.start ? ranks.start() : RankLayout{};
  if (layout.size > 1 && (options.shard.count > 1 || resume)) {
    std::cerr << program << ": --shard and --resume cannot be combined with several MPI ranks\n";
    return 2;
  }
  const bool writer = layout.rank == 0;
  // A failing rank ends the whole job: the others would otherwise wait for it forever.
  const auto fail = [&](int status) {
    if (layout.size > 1 && ranks.abort) ranks.abort(status);
    return status;
  };
  try {
    const ExperimentEnsemble ensemble = make_ensemble(options, options.poses != PoseRecording::none);
    experiment.analysis.validate();
    detail::check_memory(ensemble.size / options.shard.count + 1);
    nlohmann::ordered_json configuration = experiment.configuration;
    configuration["particles"] = options.particles;
    configuration["duration"] = options.duration;
    configuration["groups"] = nlohmann::ordered_json::array();
    // With --until-ci the groups grow until their intervals are narrow: their sizes are not known.
    for (const ExperimentEnsemble::Group& group : ensemble.groups) {
      if (search.until_ci > 0.0) {
        configuration["groups"].push_back({{"name", group.name}});
      } else {
        configuration["groups"].push_back({{"name", group.name}, {"particles", group.particles}});
      }
    }
    configuration["shard"] = {{"index", options.shard.index}, {"count", options.shard.count}};
    nlohmann::ordered_json own_options = nlohmann::ordered_json::object();
    const auto values = command_line.values();
    for (std::size_t i = common_option_count; i < values.size(); ++i) own_options[values[i].first] = values[i].second;
    configuration["options"] = std::move(own_options);
    const search::StoppingRule stopping_rule{search.until_ci, search.budget};
    if (!writer) {
      Execution execution;
      execution.threads = static_cast<int>(options.threads);
      if (search.until_ci > 0.0) {
        ensemble.run_until_interval_distributed(stopping_rule, execution);
      } else {
        ensemble.run_distributed(execution);
      }
      return 0;
    }
    const OpenMode mode = resume ? OpenMode::resume : overwrite ? OpenMode::overwrite : OpenMode::create;
    OutputFolder folder(options.out, {experiment.name, options.seed, configuration}, mode);
    Execution execution;
    execution.threads = static_cast<int>(options.threads);
    execution.shard = options.shard;
    for (const Trace& trace : folder.resumed()) execution.finished.insert(trace.index);
    PoseFile poses(options.out, options.poses, folder.resumed());
    std::size_t remaining = 0;
    for (std::size_t i = 0; i < ensemble.size; ++i) remaining += options.shard.owns(i) && !execution.finished.contains(i);
    ProgressReporter progress(remaining, options.quiet);
    execution.on_finished = [&](const Trace& trace) {
      folder.append(trace);
      poses.append(trace);
      progress.completed();
    };
    detail::interrupted().store(false);
    execution.cancel = &detail::interrupted();
    std::vector<Trace> traces;
    {
      const detail::InterruptHandler interrupt_handler;
      if (layout.size > 1) {
        traces = search.until_ci > 0.0 ? ensemble.run_until_interval_distributed(stopping_rule, execution) : ensemble.run_distributed(execution);
        // Rank 0's own traces (index % size == 0) went to the folder as they finished.
        for (const Trace& trace : traces) {
          if (trace.index % static_cast<std::size_t>(layout.size) != 0) {
            folder.append(trace);
            poses.append(trace);
            progress.completed();
          }
        }
      } else {
        traces = search.until_ci > 0.0 ? ensemble.run_until_interval(stopping_rule, execution, folder.resumed()) : ensemble.run(execution);
      }
    }
    progress.finish();
    if (detail::interrupted().load()) {
      std::cerr << program << ": interrupted; " << folder.resumed().size() + traces.size() << " finished particles are kept in "
                << options.out.string() << " (rerun with --resume to finish)\n";
      return 130;
    }
    traces.insert(traces.end(), folder.resumed().begin(), folder.resumed().end());
    std::sort(traces.begin(), traces.end(), [](const Trace& a, const Trace& b) { return a.index < b.index; });
    const std::vector<analysis::GroupReport> reports = analysis::analyse(traces, experiment.analysis);
    const FinishReport finished = folder.finish(traces, reports, experiment.plots);
    poses.keep(pose_selection(traces, reports, options.poses));
    if (experiment.after_analysis) experiment.after_analysis({options.out, traces, reports, experiment.analysis});
    if (!options.quiet) {
      for (const analysis::GroupReport& report : reports) {
        std::cerr << program << ": " << report.name << ": " << report.outcomes.success << " success, " << report.outcomes.failure
                  << " failure, " << report.outcomes.numerical_failure << " numerical failure\n";
      }
    }
    if (search.method != "none") {
      std::vector<GroupSearch> searches;
      {
        // Ctrl-C stops the search at its next evaluation; --resume continues it from the journal.
        SearchJournal journal(options.out / "search_journal.tsv", resume);
        detail::interrupted().store(false);
        const detail::InterruptHandler interrupt_handler;
        try {
          searches = ensemble.run_searches(traces, search, options, experiment.boundary_label, &journal, &detail::interrupted());
        } catch (const SearchInterrupted&) {
          std::cerr << program << ": interrupted during --search " << search.method << "; its " << journal.size() << " evaluations are kept in "
                    << (options.out / "search_journal.tsv").string() << " (rerun with --resume to finish)\n";
          return 130;
        }
      }
      add_search_results(options.out, searches);
      write_search_plots(options.out, traces, searches, experiment.plots.render);
      if (!options.quiet) {
        for (const GroupSearch& result : searches) {
          const std::string& name = ensemble.groups[result.group].name;
          if (result.failure_probability) {
            const search::FailureProbability& p = *result.failure_probability;
            std::cerr << program << ": " << name << ": P(margin < 0) = " << p.estimate << " (cv " << p.cv << ", 95 % " << p.ci95.low << " to "
                      << p.ci95.high << ") from " << p.simulations << " simulations (" << p.method << ")\n";
          } else {
            std::cerr << program << ": " << name << ": " << result.boundaries.size() << " boundary points\n";
          }
        }
      }
    }
    // After the searches: the page shows their results from summary.json.
    const HtmlReport page = write_html_report(options.out, folder.run(), traces, reports);
    if (!options.quiet) {
      std::cerr << program << ": wrote " << finished.summary.string() << " and " << page.file.string()
                << (page.replay ? "" : " (summary only: " + page.why_no_replay + ")") << "\n";
    }
    return report_rendering(program, finished.plots.rendering);
  } catch (const FolderInUse& error) {
    std::cerr << program << ": " << error.what() << "\n";
    return fail(2);
  } catch (const std::exception& error) {
    std::cerr << program << ": " << error.what() << "\n";
    return fail(1);
  }
}

}  // namespace partrace::io
