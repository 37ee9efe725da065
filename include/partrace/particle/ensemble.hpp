#pragma once
/// \file
/// `Ensemble<P>`: runs many particles of one particle type P, in groups (policies, plans, grid
/// cells), serially or on a thread pool, optionally one shard of a larger run, skipping particles
/// already finished. Traces are handed to a sink as they finish and returned in index order.
///
/// Particle indices run across the groups in order (group 0 holds 0 .. n0 - 1, group 1 the next
/// n1, ...). A trace depends only on (seed, index, group configuration), so 1 thread, 2 threads,
/// a shard of a job array or a resumed run all give the same bits.

#include <partrace/particle/particle.hpp>

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace partrace {

/// Which part of the index range a process runs: the particles i with i % count == index, so
/// the shards of a job array are disjoint and together cover the ensemble.
struct Shard {
  std::size_t index = 0;  ///< this shard, 0-based: 0 <= index < count
  std::size_t count = 1;  ///< number of shards

  /// True when this shard runs particle `particle`.
  bool owns(std::size_t particle) const { return particle % count == index; }
};

/// How an ensemble runs.
struct Execution {
  int threads = 1;                                  ///< worker threads (>= 1)
  Shard shard;                                      ///< the part of the index range to run
  std::set<std::size_t> finished;                   ///< indices already done (a resumed run skips them)
  std::function<void(const Trace&)> on_finished;    ///< called (serialised) with each trace as it finishes
  const std::atomic<bool>* cancel = nullptr;        ///< when it turns true, workers start no new particle (e.g. on SIGINT)
};

/// Runs groups of particles of type P.
template <class P>
class Ensemble {
 public:
  /// One group: a label, a particle count and its particle configuration.
  struct Group {
    std::string name;      ///< e.g. "step_height=0.03"
    std::size_t particles; ///< how many
    P particle;            ///< model parameters, distributions and options of this group
  };

  /// An ensemble seeded with `seed`.
  explicit Ensemble(std::uint64_t seed) : seed_(seed) {}

  /// A one-group ensemble of `particles` particles.
  Ensemble(P particle, std::size_t particles, std::uint64_t seed) : seed_(seed) { add_group("all", particles, std::move(particle)); }

  /// Adds a group; throws std::invalid_argument for zero particles or a duplicate name.
  Ensemble& add_group(std::string name, std::size_t particles, P particle) {
    if (particles == 0) throw std::invalid_argument("Ensemble: group '" + name + "' has zero particles");
    for (const Group& group : groups_) {
      if (group.name == name) throw std::invalid_argument("Ensemble: group '" + name + "' is defined twice");
    }
    groups_.push_back({std::move(name), particles, std::move(particle)});
    return *this;
  }

  const std::vector<Group>& groups() const { return groups_; }  ///< the groups
  std::uint64_t seed() const { return seed_; }                  ///< the ensemble seed

  /// Total number of particles over all groups.
  std::size_t size() const {
    std::size_t total = 0;
    for (const Group& group : groups_) total += group.particles;
    return total;
  }

  /// The group of particle `index`.
  int group_of(std::size_t index) const {
    for (int g = 0; g < static_cast<int>(groups_.size()); ++g) {
      if (index < groups_[g].particles) return g;
      index -= groups_[g].particles;
    }
    throw std::out_of_range("Ensemble: particle index beyond the ensemble");
  }

  /// Traces particle `index` (of the whole ensemble).
  Trace run_one(std::size_t index) const {
    const int g = group_of(index);
    Trace trace = groups_[g].particle.run(seed_, index);
    trace.group = g;
    trace.group_name = groups_[g].name;
    return trace;
  }

  /// Runs every particle this shard owns and has not finished, on `execution.threads` threads;
  /// returns their traces in index order (only those finished before a cancellation). Throws
  /// std::invalid_argument for a bad thread count or an empty ensemble.
  std::vector<Trace> run(const Execution& execution = {}) const {
    if (groups_.empty()) throw std::invalid_argument("Ensemble: no groups; add one with add_group");
    if (execution.threads < 1) throw std::invalid_argument("Ensemble: threads must be >= 1, got " + std::to_string(execution.threads));
    if (execution.shard.count < 1 || execution.shard.index >= execution.shard.count) {
      throw std::invalid_argument("Ensemble: shard " + std::to_string(execution.shard.index) + "/" + std::to_string(execution.shard.count) +
                                  " is not a valid K/N with 0 <= K < N");
    }
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < size(); ++i) {
      if (execution.shard.owns(i) && !execution.finished.contains(i)) indices.push_back(i);
    }
    std::vector<std::optional<Trace>> slots(indices.size());
    std::atomic<std::size_t> next{0};
    std::mutex sink_mutex;
    std::exception_ptr failure;
    auto work = [&] {
      for (std::size_t k = next++; k < indices.size(); k = next++) {
        if (execution.cancel != nullptr && execution.cancel->load()) break;
        try {
          Trace trace = run_one(indices[k]);
          if (execution.on_finished) {
            const std::lock_guard<std::mutex> lock(sink_mutex);
            execution.on_finished(trace);
          }
          slots[k] = std::move(trace);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(sink_mutex);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    const int workers = std::min<int>(execution.threads, std::max<std::size_t>(indices.size(), 1));
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (std::thread& thread : pool) thread.join();
    if (failure) std::rethrow_exception(failure);
    std::vector<Trace> traces;
    traces.reserve(slots.size());
    for (std::optional<Trace>& slot : slots) {
      if (slot) traces.push_back(std::move(*slot));
    }
    return traces;
  }

 private:
  std::uint64_t seed_;
  std::vector<Group> groups_;
};

}  // namespace partrace
