#pragma once
/// \file
/// Distributed ensembles over MPI (Open MPI from Debian; an optional component: include this
/// header only when building with MPI, see the CMake option PARTRACE_WITH_MPI). Rank r of n runs
/// the particles i with i % n == r — the shard {r, n} — and rank 0 gathers every trace, so the
/// result is bit-identical to a single-process run with the same seed. `--until-ci` splits each of
/// its rounds the same way (run_until_interval_distributed).

#include <partrace/io/folder_format.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/search/stopping_rule.hpp>

#include <mpi.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::io {

namespace detail {

// One trace as a line of JSON, telemetry and body poses included, for sending between ranks.
inline std::string trace_message(const Trace& trace) {
  Json record = trace_record(trace);
  Json times = Json::array();
  for (double t : trace.telemetry.times) times.push_back(exact_json(t));
  Json values = Json::array();
  for (double v : trace.telemetry.values) values.push_back(exact_json(v));
  record["telemetry_times"] = std::move(times);
  record["telemetry_values"] = std::move(values);
  if (!trace.poses.empty()) record["body_poses"] = pose_record(trace);
  return record.dump();
}

inline Trace read_trace_message(const std::string& line) {
  const Json record = Json::parse(line);
  std::size_t samples = 0;
  Trace trace = read_trace_record(record, samples);
  for (const Json& t : record.at("telemetry_times")) trace.telemetry.times.push_back(read_exact(t));
  for (const Json& v : record.at("telemetry_values")) trace.telemetry.values.push_back(read_exact(v));
  if (trace.telemetry.times.size() != samples) throw std::runtime_error("MPI trace message: telemetry does not match its record");
  if (record.contains("body_poses")) trace.poses = read_pose_record(record.at("body_poses")).poses;
  return trace;
}

}  // namespace detail

/// This process's rank and the number of ranks in MPI_COMM_WORLD (MPI must be initialised).
struct MpiLayout {
  int rank = 0;
  int size = 1;
  static MpiLayout world() {
    MpiLayout layout;
    MPI_Comm_rank(MPI_COMM_WORLD, &layout.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &layout.size);
    return layout;
  }
};

namespace detail {

/// Gathers the `local` traces of every rank on rank 0 (`every_rank` false) or on every rank
/// (true, an all-gather); returns them all in index order there and an empty vector elsewhere.
inline std::vector<Trace> gather_traces(std::vector<Trace> local, const MpiLayout& layout, bool every_rank) {
  std::string outgoing;
  for (const Trace& trace : local) outgoing += trace_message(trace) + '\n';
  const int length = static_cast<int>(outgoing.size());
  const bool receives = every_rank || layout.rank == 0;
  std::vector<int> lengths(receives ? layout.size : 0);
  if (every_rank) {
    MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD);
  } else {
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  }
  std::vector<int> offsets(lengths.size(), 0);
  std::string incoming;
  if (receives) {
    for (std::size_t r = 1; r < lengths.size(); ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
    incoming.resize(lengths.empty() ? 0 : static_cast<std::size_t>(offsets.back() + lengths.back()));
  }
  if (every_rank) {
    MPI_Allgatherv(outgoing.data(), length, MPI_CHAR, incoming.data(), lengths.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
  } else {
    MPI_Gatherv(outgoing.data(), length, MPI_CHAR, incoming.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  }
  if (!receives) return {};
  std::vector<Trace> traces = std::move(local);
  for (int r = 0; r < layout.size; ++r) {
    if (r == layout.rank) continue;
    std::size_t begin = static_cast<std::size_t>(offsets[r]);
    const std::size_t end = begin + static_cast<std::size_t>(lengths[r]);
    while (begin < end) {
      const std::size_t newline = incoming.find('\n', begin);
      traces.push_back(read_trace_message(incoming.substr(begin, newline - begin)));
      begin = newline + 1;
    }
  }
  std::sort(traces.begin(), traces.end(), [](const Trace& a, const Trace& b) { return a.index < b.index; });
  return traces;
}

}  // namespace detail

/// Runs this rank's shard of `ensemble` with `execution` (its shard is replaced by {rank, size};
/// `on_finished` sees this rank's traces as they finish), then gathers all traces on rank 0.
/// Returns every trace in index order on rank 0 and an empty vector on the other ranks.
template <class P>
std::vector<Trace> run_distributed(const Ensemble<P>& ensemble, Execution execution, const MpiLayout& layout) {
  execution.shard = {static_cast<std::size_t>(layout.rank), static_cast<std::size_t>(layout.size)};
  return detail::gather_traces(ensemble.run(execution), layout, false);
}

/// search::run_until_interval over the ranks: each round's particles are split as run_distributed
/// splits an ensemble (rank r runs the indices i with i % size == r, with `execution`'s threads;
/// `on_finished` sees this rank's traces as they finish), every rank gathers the round's traces and
/// plans the next round from the same outcomes, so every rank takes the same rounds and the traces
/// are those of one process, bit for bit. `execution.cancel` on any rank ends the run after the
/// round under way on every rank. Returns every trace run, in index order, on every rank.
template <class P>
std::vector<Trace> run_until_interval_distributed(const Ensemble<P>& ensemble, const search::StoppingRule& rule, const Execution& execution,
                                                  const MpiLayout& layout) {
  return search::detail::grow_until_interval(ensemble, rule, {}, [&](const std::vector<std::size_t>& indices) {
    std::vector<std::size_t> own;
    for (std::size_t index : indices) {
      if (index % static_cast<std::size_t>(layout.size) == static_cast<std::size_t>(layout.rank)) own.push_back(index);
    }
    search::RoundTraces round = search::detail::run_round(ensemble, own, execution);
    int cancelled = round.cancelled ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &cancelled, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return search::RoundTraces{detail::gather_traces(std::move(round.traces), layout, true), cancelled != 0};
  });
}

}  // namespace partrace::io
