#pragma once
/// \file
/// The stopping rule on interval width (`--until-ci WIDTH`): an ensemble's groups grow in
/// batches until each group's 95 % Wilson interval of its success rate is narrower than WIDTH,
/// or the group has spent its budget of particles.
///
/// So that one group can grow without renumbering the others, particle k of group g (of G) is
/// index k G + g here (an Ensemble numbers groups one after another). Round r gives every group
/// that is still too wide its configured number of particles again; the decision to go on reads
/// only the traces of earlier rounds, so the result depends only on the seed, WIDTH and the budget,
/// never on the thread count, and particles already finished (a resumed run) are not run again.
/// Because of that, the rounds can also be split over MPI ranks whose traces are gathered on every
/// rank before the next decision (io/mpi_ensemble.hpp, run_until_interval_distributed).

#include <partrace/compilation.hpp>
#include <partrace/analysis/statistics.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/search/detail/parallel_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace partrace::search {

/// When the stopping rule stops.
struct StoppingRule {
  double interval_width = 0.1;  ///< stop a group once its success-rate 95 % interval is narrower than this
  std::size_t budget = 0;       ///< particles per group at most; 0: 100 batches

  /// Throws std::invalid_argument unless 0 < interval_width < 1.
  void validate() const;
};

/// The width of the 95 % Wilson interval of the success rate of `traces` (numerical failures not
/// counted); 1 with no trial.
PARTRACE_DECL double success_interval_width(std::size_t successes, std::size_t failures);

/// What one round of the stopping rule ran.
struct RoundTraces {
  std::vector<Trace> traces;  ///< the round's finished traces, in any order
  bool cancelled = false;     ///< the run was cancelled during the round: no further round starts
};

namespace detail {

/// Runs the particles `indices` (numbered as run_until_interval numbers them) with `execution`'s
/// threads, sink and cancellation; a cancelled run returns the traces that finished.
template <class P>
RoundTraces run_round(const Ensemble<P>& ensemble, const std::vector<std::size_t>& indices, const Execution& execution) {
  const auto& groups = ensemble.groups();
  std::vector<std::optional<Trace>> slots(indices.size());
  std::mutex sink_mutex;
  parallel_for(indices.size(), execution.threads, [&](std::size_t k) {
    if (execution.cancel != nullptr && execution.cancel->load()) return;
    const std::size_t g = indices[k] % groups.size();
    Trace trace = groups[g].particle.run(ensemble.seed(), indices[k]);
    trace.group = static_cast<int>(g);
    trace.group_name = groups[g].name;
    if (execution.on_finished) {
      const std::lock_guard<std::mutex> lock(sink_mutex);
      execution.on_finished(trace);
    }
    slots[k] = std::move(trace);
  });
  RoundTraces round;
  for (std::optional<Trace>& slot : slots) {
    if (slot) round.traces.push_back(std::move(*slot));
  }
  round.cancelled = execution.cancel != nullptr && execution.cancel->load();
  return round;
}

/// The rounds of run_until_interval, each run by `run_round(indices)` (returning RoundTraces)
/// for the indices of the round not among `finished`. The plan of every round reads only the
/// outcomes of the rounds before, whoever ran them.
template <class P, class RunRound>
std::vector<Trace> grow_until_interval(const Ensemble<P>& ensemble, const StoppingRule& rule, const std::vector<Trace>& finished, RunRound&& run_round) {
  rule.validate();
  const auto& groups = ensemble.groups();
  const std::size_t group_count = groups.size();
  if (group_count == 0) throw std::invalid_argument("until-ci: the ensemble has no groups");
  std::vector<std::size_t> successes(group_count, 0);
  std::vector<std::size_t> failures(group_count, 0);
  std::vector<std::size_t> planned(group_count, 0);
  auto count = [&](const Trace& trace) {
    const auto g = static_cast<std::size_t>(trace.group);
    if (trace.outcome == Outcome::success) ++successes[g];
    if (trace.outcome == Outcome::failure) ++failures[g];
  };
  std::map<std::size_t, const Trace*> known;
  for (const Trace& trace : finished) known[trace.index] = &trace;
  std::vector<Trace> traces;
  for (;;) {
    std::vector<std::size_t> indices;
    for (std::size_t g = 0; g < group_count; ++g) {
      const std::size_t budget = rule.budget > 0 ? rule.budget : 100 * groups[g].particles;
      if (planned[g] > 0 && success_interval_width(successes[g], failures[g]) < rule.interval_width) continue;
      const std::size_t batch = std::min(groups[g].particles, budget - std::min(budget, planned[g]));
      for (std::size_t k = planned[g]; k < planned[g] + batch; ++k) indices.push_back(k * group_count + g);
      planned[g] += batch;
    }
    if (indices.empty()) break;
    std::sort(indices.begin(), indices.end());
    std::vector<std::size_t> to_run;
    for (std::size_t index : indices) {
      if (const auto found = known.find(index); found != known.end()) {
        count(*found->second);
      } else {
        to_run.push_back(index);
      }
    }
    RoundTraces round = run_round(std::as_const(to_run));
    for (Trace& trace : round.traces) {
      count(trace);
      traces.push_back(std::move(trace));
    }
    if (round.cancelled) break;
  }
  std::sort(traces.begin(), traces.end(), [](const Trace& a, const Trace& b) { return a.index < b.index; });
  return traces;
}

}  // namespace detail

/// Runs the groups of `ensemble` under `rule` (see the file comment) with `execution`'s threads,
/// sink and cancellation (its shard is not used: the rule needs every group's count), skipping the
/// `finished` traces (indices as numbered here) but counting them; returns the traces it ran in index
/// order (when cancelled, those that finished).
template <class P>
std::vector<Trace> run_until_interval(const Ensemble<P>& ensemble, const StoppingRule& rule, const Execution& execution,
                                      const std::vector<Trace>& finished = {}) {
  return detail::grow_until_interval(ensemble, rule, finished,
                                     [&](const std::vector<std::size_t>& indices) { return detail::run_round(ensemble, indices, execution); });
}

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/stopping_rule.ipp>
#endif
