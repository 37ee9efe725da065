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
#include <partrace/particle/ensemble.hpp>
#ifdef PARTRACE_WITH_MPI
#include <partrace/io/mpi_ensemble.hpp>
#endif

#include <atomic>
#include <csignal>
#include <exception>
#include <iostream>
#include <set>
#include <string>
#include <vector>

namespace partrace::io {

/// What a binary says about its experiment.
struct Experiment {
  std::string name;                         ///< e.g. "passive_walker": names the run in summary.json
  std::string summary;                      ///< one sentence for the usage text
  CommonOptions defaults = {};              ///< the paper's run as written
  nlohmann::ordered_json configuration = nlohmann::ordered_json::object();  ///< extra settings to record
  analysis::AnalysisOptions analysis = {};  ///< analysis settings
  PlotOptions plots = {};                   ///< which channel the fan plot shows, heat map, rendering
};

namespace detail {
inline std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}
extern "C" inline void on_interrupt(int) { interrupted().store(true); }
}  // namespace detail

/// Runs an experiment binary and returns its exit status: 0 when it finished, 2 for a bad option
/// or configuration (reported before any simulation, naming the field), 1 for a run-time
/// failure (e.g. an unwritable folder), 130 when interrupted (finished particles are kept;
/// rerun with `--resume`). Built with PARTRACE_WITH_MPI and started by mpirun with several
/// ranks, each rank runs its share and rank 0 gathers the traces and writes the folder (it
/// appends the other ranks' traces when they arrive at the end; --shard and --resume are then
/// refused). `add_options(CommandLine&)` registers the experiment's own options;
/// `make_ensemble(const CommonOptions&)` returns the Ensemble to run, and may throw
/// std::invalid_argument for a bad configuration.
template <typename AddOptions, typename MakeEnsemble>
int run_experiment(int argc, char** argv, const Experiment& experiment, AddOptions&& add_options, MakeEnsemble&& make_ensemble) {
  CommandLine command_line(argc > 0 ? argv[0] : experiment.name, experiment.summary, experiment.defaults);
  bool resume = false;
  command_line.add_flag("--resume", "keep the finished particles of an interrupted run in --out and run the rest", &resume);
  add_options(command_line);
  if (std::optional<int> status = command_line.handle(command_line.parse(argc, argv))) return *status;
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
  if (layout.size > 1 && (options.shard.count > 1 || resume)) {
    std::cerr << program << ": --shard and --resume cannot be combined with several MPI ranks\n";
    return 2;
  }
  const bool writer = layout.rank == 0;
#else
  const bool writer = true;
#endif
  try {
    const auto ensemble = make_ensemble(options);
    nlohmann::ordered_json configuration = experiment.configuration;
    configuration["particles"] = options.particles;
    configuration["duration"] = options.duration;
    configuration["groups"] = nlohmann::ordered_json::array();
    for (const auto& group : ensemble.groups()) configuration["groups"].push_back({{"name", group.name}, {"particles", group.particles}});
    if (!writer) {
#ifdef PARTRACE_WITH_MPI
      Execution execution;
      execution.threads = static_cast<int>(options.threads);
      run_distributed(ensemble, execution, layout);
#endif
      return 0;
    }
    OutputFolder folder(options.out, {experiment.name, options.seed, configuration}, resume ? OpenMode::resume : OpenMode::overwrite);
    Execution execution;
    execution.threads = static_cast<int>(options.threads);
    execution.shard = options.shard;
    for (const Trace& trace : folder.resumed()) execution.finished.insert(trace.index);
    PoseFile poses(options.out, options.poses, folder.resumed());
    std::size_t remaining = 0;
    for (std::size_t i = 0; i < ensemble.size(); ++i) remaining += options.shard.owns(i) && !execution.finished.contains(i);
    ProgressReporter progress(remaining, options.quiet);
    execution.on_finished = [&](const Trace& trace) {
      folder.append(trace);
      poses.append(trace);
      progress.completed();
    };
    detail::interrupted().store(false);
    execution.cancel = &detail::interrupted();
    const auto previous_handler = std::signal(SIGINT, detail::on_interrupt);
#ifdef PARTRACE_WITH_MPI
    std::vector<Trace> traces;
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
      traces = ensemble.run(execution);
    }
#else
    std::vector<Trace> traces = ensemble.run(execution);
#endif
    std::signal(SIGINT, previous_handler);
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
    const HtmlReport page = write_html_report(options.out, folder.run(), traces, reports);
    if (!options.quiet) {
      for (const analysis::GroupReport& report : reports) {
        std::cerr << program << ": " << report.name << ": " << report.outcomes.success << " success, " << report.outcomes.failure
                  << " failure, " << report.outcomes.numerical_failure << " numerical failure\n";
      }
      std::cerr << program << ": wrote " << finished.summary.string() << " and " << page.file.string()
                << (page.replay ? "" : " (summary only: " + page.why_no_replay + ")") << "\n";
    }
    return 0;
  } catch (const std::invalid_argument& error) {
    std::cerr << program << ": " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << program << ": " << error.what() << "\n";
    return 1;
  }
}

}  // namespace partrace::io
