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
///
/// The template is a thin shell: it wraps the ensemble's particle-dependent operations in an
/// `ExperimentEnsemble` and hands them to the driver, `run_experiment_driver`, whose body does not
/// depend on the particle type (compiled once with PARTRACE_SEPARATE_COMPILATION).

#include <partrace/compilation.hpp>
#include <partrace/analysis/analysis_options.hpp>
#include <partrace/analysis/group_report.hpp>
#include <partrace/io/command_line.hpp>
#include <partrace/io/plots.hpp>
#include <partrace/io/search_run.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/search/particle_boundaries.hpp>
#include <partrace/search/stopping_rule.hpp>
#ifdef PARTRACE_WITH_MPI
#include <partrace/io/mpi_ensemble.hpp>
#endif

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace partrace::io {

/// What an experiment's own post-run step is given: the finished run.
struct FinishedRun {
  const std::filesystem::path& folder;                ///< the output folder
  const std::vector<Trace>& traces;                   ///< every trace of the run (resumed ones too), in index order
  const std::vector<analysis::GroupReport>& reports;  ///< the analysis of each group, as in summary.json
  const analysis::AnalysisOptions& analysis;          ///< the options it was made with
};

/// What a binary says about its experiment.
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

/// This process's place among the MPI ranks of a distributed run (rank 0 of 1 otherwise).
struct RankLayout {
  int rank = 0;  ///< this process's rank
  int size = 1;  ///< number of ranks
};

/// What run_experiment's driver needs of the ensemble it runs, whatever its particle type.
struct ExperimentEnsemble {
  /// One group: its name and its number of particles.
  struct Group {
    std::string name;
    std::size_t particles = 0;
  };
  std::vector<Group> groups;  ///< the groups, in order
  std::size_t size = 0;       ///< particles in all groups
  /// Runs the ensemble (Ensemble::run).
  std::function<std::vector<Trace>(const Execution&)> run;
  /// Grows the groups until their intervals are narrow (search::run_until_interval), given the
  /// traces of an earlier run.
  std::function<std::vector<Trace>(const search::StoppingRule&, const Execution&, const std::vector<Trace>&)> run_until_interval;
  /// This rank's share over MPI, with rank 0 gathering every trace (io/mpi_ensemble.hpp); empty
  /// without PARTRACE_WITH_MPI.
  std::function<std::vector<Trace>(const Execution&)> run_distributed;
  /// run_until_interval with each round split over the MPI ranks and gathered on every rank
  /// (io/mpi_ensemble.hpp); empty without PARTRACE_WITH_MPI.
  std::function<std::vector<Trace>(const search::StoppingRule&, const Execution&)> run_until_interval_distributed;
  /// The --search step (io::run_searches) on the run's traces.
  std::function<std::vector<GroupSearch>(const std::vector<Trace>&, const SearchOptions&, const CommonOptions&, const search::TraceLabeller&,
                                         SearchJournal*, const std::atomic<bool>*)>
      run_searches;
};

/// How the driver starts and ends MPI; every member is empty without PARTRACE_WITH_MPI.
struct RankControl {
  std::function<RankLayout()> start;     ///< initialises MPI when needed, once the command line is parsed
  std::function<void(int status)> abort;  ///< ends every rank of the job with `status`
};

namespace detail {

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

/// Bytes an ensemble holds per particle at least, whatever its model: the trace's slot and
/// bookkeeping (its telemetry and events come on top).
inline constexpr double bytes_per_particle_at_least = 512.0;

/// Throws std::invalid_argument when `particles` traces cannot fit in this machine's memory,
/// saying what they would need.
PARTRACE_DECL void check_memory(std::size_t particles);

}  // namespace detail

/// Prints what went wrong in rendering the plots, and returns the exit status it deserves: 0
/// when every plot rendered or gnuplot is not installed (the scripts wait for it), 1 when
/// gnuplot failed to write a picture.
PARTRACE_DECL int report_rendering(const std::string& program, const RenderReport& rendering);

/// The body of run_experiment (see there): `add_options` registers the experiment's own options,
/// `make_ensemble(options, record_poses)` makes the ensemble to run (without pose recording when
/// `record_poses` is false), and `ranks` starts and ends MPI.
PARTRACE_DECL int run_experiment_driver(int argc, char** argv, const Experiment& experiment, const std::function<void(CommandLine&)>& add_options,
                                        const std::function<ExperimentEnsemble(const CommonOptions&, bool record_poses)>& make_ensemble,
                                        const RankControl& ranks);

/// Runs an experiment binary and returns its exit status: 0 when it finished; 2 for a bad
/// command line (a bad option, or an output folder holding other results without --resume or
/// --overwrite), reported before the folder is touched; 1 when the experiment cannot be run or
/// fails (a bad configuration, an unwritable folder, a write that fails); 130 when interrupted
/// (finished particles are kept; rerun with `--resume`). The folder records the run's
/// configuration with every experiment option's value and the shard, and `--resume` continues
/// only a run with the same ones. Built with PARTRACE_WITH_MPI and started by mpirun with several
/// ranks, each rank runs its share and rank 0 gathers the traces and writes the folder (it
/// appends the other ranks' traces when they arrive at the end; with --until-ci every round is
/// split over the ranks and gathered before the next is planned; --shard and --resume are then
/// refused); a rank that fails aborts the whole job with its message.
/// `add_options(CommandLine&)` registers the experiment's own options;
/// `make_ensemble(const CommonOptions&)` returns the Ensemble to run, and throws for a
/// configuration it cannot run. `--until-ci WIDTH` grows the groups in batches
/// (search/stopping_rule.hpp) and `--search METHOD` runs an adaptive study per group after the
/// analysis, adding to summary.json and the plots (io/search_run.hpp, io/search_output.hpp).
template <typename AddOptions, typename MakeEnsemble>
int run_experiment(int argc, char** argv, const Experiment& experiment, AddOptions&& add_options, MakeEnsemble&& make_ensemble) {
  using EnsembleType = std::remove_cvref_t<std::invoke_result_t<MakeEnsemble&, const CommonOptions&>>;
  // The ensemble outlives the driver's calls into it: the operations below refer to it.
  std::optional<EnsembleType> ensemble;
  const auto erase = [&](const CommonOptions& options, bool record_poses) {
    EnsembleType made = make_ensemble(options);
    ensemble.emplace(record_poses ? std::move(made) : detail::without_pose_recording(made));
    ExperimentEnsemble erased;
    for (const auto& group : ensemble->groups()) erased.groups.push_back({group.name, group.particles});
    erased.size = ensemble->size();
    erased.run = [&](const Execution& execution) { return ensemble->run(execution); };
    erased.run_until_interval = [&](const search::StoppingRule& rule, const Execution& execution, const std::vector<Trace>& earlier) {
      return search::run_until_interval(*ensemble, rule, execution, earlier);
    };
    erased.run_searches = [&](const std::vector<Trace>& traces, const SearchOptions& search, const CommonOptions& common,
                              const search::TraceLabeller& label, SearchJournal* journal, const std::atomic<bool>* cancel) {
      return run_searches(detail::without_pose_recording(*ensemble), traces, search, common, label, journal, cancel);
    };
#ifdef PARTRACE_WITH_MPI
    erased.run_distributed = [&](const Execution& execution) { return run_distributed(*ensemble, execution, MpiLayout::world()); };
    erased.run_until_interval_distributed = [&](const search::StoppingRule& rule, const Execution& execution) {
      return run_until_interval_distributed(*ensemble, rule, execution, MpiLayout::world());
    };
#endif
    return erased;
  };
  // The caller's own add_options, not a copy: options it registers may point into its captures.
  const auto register_options = [&](CommandLine& command_line) { add_options(command_line); };
  RankControl ranks;
#ifdef PARTRACE_WITH_MPI
  bool started_mpi = false;
  ranks.start = [&] {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) MPI_Init(&argc, &argv);
    started_mpi = true;
    const MpiLayout layout = MpiLayout::world();
    return RankLayout{layout.rank, layout.size};
  };
  ranks.abort = [](int status) { MPI_Abort(MPI_COMM_WORLD, status); };
  const int status = run_experiment_driver(argc, argv, experiment, register_options, erase, ranks);
  if (started_mpi) MPI_Finalize();
  return status;
#else
  return run_experiment_driver(argc, argv, experiment, register_options, erase, ranks);
#endif
}

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/experiment.ipp>
#endif
