#pragma once
/// \file
/// `run_experiment`: the whole life of a shipped experiment binary in one call — the shared
/// options, the output folder (written as particles finish; `--resume` continues an interrupted
/// run), a progress line, Ctrl-C handling that keeps every finished particle, the analysis, and
/// summary.json with the plots, poses.jsonl and report.html.
///
/// ```cpp
/// int main(int argc, char** argv) {
///   io::Experiment experiment{"cart_pole", "Balances a cart-pole on a noisy, lagged sensor."};
///   experiment.defaults.particles = 100;
///   return io::run_experiment(argc, argv, experiment, [](io::CommandLine&) {},
///                             [](const io::CommonOptions& options) { return make_ensemble(options); });
/// }
/// ```

#include <partrace/analysis.hpp>
#include <partrace/io/command_line.hpp>
#include <partrace/io/html_report.hpp>
#include <partrace/io/output_folder.hpp>
#include <partrace/io/pose_file.hpp>
#include <partrace/io/progress.hpp>
#include <partrace/io/search_run.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/search/stopping_rule.hpp>
#ifdef PARTRACE_WITH_MPI
#include <partrace/io/mpi_ensemble.hpp>
#endif

#include <atomic>
#include <csignal>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

namespace partrace::io {

/// What a binary says about its experiment.
/// What an experiment's own post-run step is given: the finished run.
struct FinishedRun {
  const std::filesystem::path& folder;             ///< the output folder
  const std::vector<Trace>& traces;                ///< every trace of the run (resumed ones too), in index order
  const std::vector<analysis::GroupReport>& reports;  ///< the analysis of each group, as in summary.json
  const analysis::AnalysisOptions& analysis;       ///< the options it was made with
};

struct Experiment {
  std::string name;                         ///< e.g. "passive_walker": names the run in summary.json
  std::string summary;                      ///< one sentence for the usage text
  CommonOptions defaults = {};              ///< the paper's run as written
  nlohmann::ordered_json configuration = nlohmann::ordered_json::object();  ///< extra settings to record
  analysis::AnalysisOptions analysis = {};  ///< analysis settings
  PlotOptions plots = {};                   ///< which channel the fan plot shows, heat map, rendering
  /// Optional: the experiment's own tables and plots, made once the run is analysed and its
  /// summary written (not after an interrupted run). An exception it throws ends the run with
  /// exit status 1 and its message.
  std::function<void(const FinishedRun&)> after_analysis;
  /// What `--search boundary` tells apart: the traces' outcomes (the default), or a contact-sequence
  /// label such as search::touch_label("obstacle").
  search::TraceLabeller boundary_label = search::outcome_label;
};

namespace detail {
inline std::atomic<bool>& interrupted() {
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
inline double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page_size > 0 ? static_cast<double>(pages) * static_cast<double>(page_size) : 0.0;
}

/// Bytes an ensemble holds per particle at least, whatever its model: the trace's slot and
/// bookkeeping (its telemetry and events come on top).
inline constexpr double bytes_per_particle_at_least = 512.0;

/// `ensemble` with every group's particle recording no body poses (`--poses none`, and the
/// searches, whose traces go to no replay); the traces are otherwise the same bits.
template <class P>
Ensemble<P> without_pose_recording(const Ensemble<P>& ensemble) {
  Ensemble<P> copy(ensemble.seed());
  for (const auto& group : ensemble.groups()) {
    ParticleOptions particle_options = group.particle.options();
    particle_options.record_poses = false;
    copy.add_group(group.name, group.particles, P(group.particle.distributions(), group.particle.nominal(), particle_options));
  }
  return copy;
}

/// Throws std::invalid_argument when `particles` traces cannot fit in this machine's memory,
/// saying what they would need.
inline void check_memory(std::size_t particles) {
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

/// Prints what went wrong in rendering the plots, and returns the exit status it deserves: 0
/// when every plot rendered or gnuplot is not installed (the scripts wait for it), 1 when
/// gnuplot failed to write a picture.
inline int report_rendering(const std::string& program, const RenderReport& rendering) {
  for (const std::string& failure : rendering.failures) std::cerr << program << ": " << failure << "\n";
  return rendering.gnuplot_found && !rendering.failures.empty() ? 1 : 0;
}

/// Runs an experiment binary and returns its exit status: 0 when it finished; 2 for a bad
/// command line (a bad option, or an output folder holding other results without --resume or
/// --overwrite), reported before the folder is touched; 1 when the experiment cannot be run or
/// fails (a bad configuration, an unwritable folder, a write that fails); 130 when interrupted
/// (finished particles are kept; rerun with `--resume`). The folder records the run's
/// configuration with every experiment option's value and the shard, and `--resume` continues
/// only a run with the same ones. Built with PARTRACE_WITH_MPI and started by mpirun with several
/// ranks, each rank runs its share and rank 0 gathers the traces and writes the folder (it
/// appends the other ranks' traces when they arrive at the end; --shard and --resume are then
/// refused); a rank that fails aborts the whole job with its message.
/// `add_options(CommandLine&)` registers the experiment's own options;
/// `make_ensemble(const CommonOptions&)` returns the Ensemble to run, and throws for a
/// configuration it cannot run. `--until-ci WIDTH` grows the groups in batches
/// (search/stopping_rule.hpp) and `--search METHOD` runs an adaptive study per group after the
/// analysis, adding to summary.json and the plots (io/search_run.hpp, io/search_output.hpp).
template <typename AddOptions, typename MakeEnsemble>
int run_experiment(int argc, char** argv, const Experiment& experiment, AddOptions&& add_options, MakeEnsemble&& make_ensemble) {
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
#ifdef PARTRACE_WITH_MPI
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(&argc, &argv);
  struct Finalize {
    ~Finalize() { MPI_Finalize(); }
  } finalize;
  const MpiLayout layout = MpiLayout::world();
  if (layout.size > 1 && (options.shard.count > 1 || resume || search.until_ci > 0.0)) {
    std::cerr << program << ": --shard, --resume and --until-ci cannot be combined with several MPI ranks\n";
    return 2;
  }
  const bool writer = layout.rank == 0;
  // A failing rank ends the whole job: the others would otherwise wait for it forever.
  const auto fail = [&](int status) {
    if (layout.size > 1) MPI_Abort(MPI_COMM_WORLD, status);
    return status;
  };
#else
  const bool writer = true;
  const auto fail = [](int status) { return status; };
#endif
  try {
    const auto ensemble = [&] {
      auto made = make_ensemble(options);
      return options.poses == PoseRecording::none ? detail::without_pose_recording(made) : made;
    }();
    experiment.analysis.validate();
    detail::check_memory(ensemble.size() / options.shard.count + 1);
    nlohmann::ordered_json configuration = experiment.configuration;
    configuration["particles"] = options.particles;
    configuration["duration"] = options.duration;
    configuration["groups"] = nlohmann::ordered_json::array();
    // With --until-ci the groups grow until their intervals are narrow: their sizes are not known.
    for (const auto& group : ensemble.groups()) {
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
    if (!writer) {
#ifdef PARTRACE_WITH_MPI
      Execution execution;
      execution.threads = static_cast<int>(options.threads);
      run_distributed(ensemble, execution, layout);
#endif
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
    for (std::size_t i = 0; i < ensemble.size(); ++i) remaining += options.shard.owns(i) && !execution.finished.contains(i);
    const search::StoppingRule stopping_rule{search.until_ci, search.budget};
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
#ifdef PARTRACE_WITH_MPI
      if (layout.size > 1) {
        traces = run_distributed(ensemble, execution, layout);
        // Rank 0's own traces (index % size == 0) went to the folder as they finished.
        for (const Trace& trace : traces) {
          if (trace.index % static_cast<std::size_t>(layout.size) != 0) {
            folder.append(trace);
            poses.append(trace);
            progress.completed();
          }
        }
      } else {
        traces = search.until_ci > 0.0 ? search::run_until_interval(ensemble, stopping_rule, execution, folder.resumed())
                                       : ensemble.run(execution);
      }
#else
      traces = search.until_ci > 0.0 ? search::run_until_interval(ensemble, stopping_rule, execution, folder.resumed())
                                     : ensemble.run(execution);
#endif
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
          searches = run_searches(detail::without_pose_recording(ensemble), traces, search, options, experiment.boundary_label, &journal,
                                  &detail::interrupted());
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
          const std::string& name = ensemble.groups()[result.group].name;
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
