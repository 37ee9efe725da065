#pragma once
/// \file
/// `run_searches`: the `--search` step of run_experiment, per group of an ensemble after its
/// Monte Carlo run:
///   - `subset` / `cross-entropy`: P(margin < 0) over the group's own distributions (the model
///     must declare a margin), N = --particles (rounded up to a multiple of 10) samples per level,
///     levels while the --budget allows; the evaluations of group g are indices (g + 1) 2^32 on, so
///     they never share noise streams with the run's own particles;
///   - `boundary`: bisection between the nearest pairs of the group's traces with different
///     labels (`boundary_label`: outcomes, or e.g. whether the robot touches an obstacle; 8 pairs,
///     tolerance 0.02 standard deviations, one normal refinement).
/// Every step is deterministic, so the results depend only on the seed and the options. Given a
/// journal (io/search_journal.hpp), every evaluation goes through it: a search interrupted through
/// `cancel` (Ctrl-C in run_experiment) throws SearchInterrupted, and run again with the journal
/// read back it continues where it stopped, to the same bits. The searches run on erased problems
/// (search/erased_problems.hpp), so their algorithms are compiled once for every model.

#include <partrace/io/command_line.hpp>
#include <partrace/io/search_journal.hpp>
#include <partrace/io/search_output.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/search/erased_problems.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace partrace::io {

/// Runs the search `search.method` on every group of `ensemble` (see the file comment), given the
/// run's `traces`; throws std::invalid_argument when the method needs a margin the model lacks.
template <class P>
std::vector<GroupSearch> run_searches(const Ensemble<P>& ensemble, const std::vector<Trace>& traces, const SearchOptions& search,
                                      const CommonOptions& options, const search::TraceLabeller& boundary_label = search::outcome_label,
                                      SearchJournal* journal = nullptr, const std::atomic<bool>* cancel = nullptr) {
  using Model = typename P::model_type;
  using Set = std::remove_cvref_t<decltype(std::declval<const P&>().distributions())>;
  std::vector<GroupSearch> results;
  if (search.method == "none") return results;
  if constexpr (!requires { Set::value_count(); }) {
    throw std::invalid_argument("--search " + search.method +
                                ": the searches need distributions bound at compile time (distributions(field<...>(...), ...)); "
                                "a set bound at run time, such as an MJCF model's RuntimeFields, cannot be searched yet");
  } else {
    const std::size_t per_level = (options.particles + 9) / 10 * 10;
    for (int g = 0; g < static_cast<int>(ensemble.groups().size()); ++g) {
      const P& particle = ensemble.groups()[g].particle;
      GroupSearch result;
      result.group = g;
      const std::size_t first_index = static_cast<std::size_t>(g + 1) << 32;
      if (search.method == "boundary") {
        std::vector<Trace> group_traces;
        for (const Trace& trace : traces) {
          if (trace.group == g) group_traces.push_back(trace);
        }
        search::BoundaryOptions boundary;
        boundary.normal_iterations = 1;
        boundary.threads = static_cast<int>(options.threads);
        const search::ParticleBoundaryProblem<P> particle_problem(particle, ensemble.seed(), boundary_label);
        const search::AnyTracingBoundaryProblem problem =
            journal ? search::AnyTracingBoundaryProblem(JournaledBoundaryProblem(particle_problem, *journal, cancel))
                    : search::AnyTracingBoundaryProblem(particle_problem);
        result.boundaries = search::trace_boundaries(problem, group_traces, boundary);
        for (const NamedValue& value : particle.distributions().values(particle.nominal())) result.parameter_names.push_back(value.name);
      } else if constexpr (HasMargin<Model>) {
        const search::ParticleLimitState<P> limit_state(particle, ensemble.seed());
        const search::AnyLimitState erased = journal ? search::AnyLimitState(JournaledLimitState(limit_state, *journal, cancel))
                                                     : search::AnyLimitState(limit_state);
        const std::size_t steps_per_level = per_level - per_level / 10;
        const std::size_t levels = search.budget > per_level ? 1 + (search.budget - per_level) / steps_per_level : (search.budget > 0 ? 1 : 20);
        if (search.method == "subset") {
          search::SubsetSimulationOptions subset;
          subset.samples_per_level = per_level;
          subset.max_levels = levels;
          subset.seed = ensemble.seed();
          subset.first_index = first_index;
          subset.threads = static_cast<int>(options.threads);
          result.failure_probability = search::subset_simulation(erased, subset);
        } else {
          search::CrossEntropyOptions entropy;
          entropy.samples_per_level = per_level;
          entropy.final_samples = per_level;
          entropy.max_levels = search.budget > 0 ? std::max<std::size_t>(1, search.budget / per_level - 1) : 20;
          entropy.seed = ensemble.seed();
          entropy.first_index = first_index;
          entropy.threads = static_cast<int>(options.threads);
          result.failure_probability = search::cross_entropy(erased, entropy);
        }
        for (const search::Sample& sample : result.failure_probability->failing) {
          result.failing.push_back({sample.index, sample.margin, particle.distributions().values(limit_state.params(sample.z))});
        }
      } else {
        throw std::invalid_argument("--search " + search.method + ": the model declares no margin; add `static double margin(const Params& truth, "
                                    "const Trace&)` to it");
      }
      results.push_back(std::move(result));
    }
    return results;
  }
}

}  // namespace partrace::io
