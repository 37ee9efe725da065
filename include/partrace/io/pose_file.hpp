#pragma once
/// \file
/// `PoseFile`: writes poses.jsonl (format in folder_format.hpp) as particles finish, and once the
/// analysis is known keeps only the traces a `PoseRecording` policy selects (`pose_selection`):
/// with the default policy, each group's first particle (the nominal one when the particle type
/// puts it first), every failure, every divergent particle (novel cluster, novel event, outcome
/// outlier, a cluster's representative) and an evenly spaced sample of the rest.
///
/// ```cpp
/// io::PoseFile poses(options.out, io::PoseRecording::automatic, folder.resumed());
/// poses.append(trace);                       // as each trace finishes (thread-safe)
/// poses.keep(io::pose_selection(traces, reports, io::PoseRecording::automatic));
/// ```

#include <partrace/analysis/group_report.hpp>
#include <partrace/io/detail/atomic_file.hpp>
#include <partrace/io/detail/line_reader.hpp>
#include <partrace/io/folder_format.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace partrace::io {

/// A trace's identity in a folder: (group, particle index).
using PoseKey = std::pair<int, std::size_t>;

/// How many traces of a group beyond the nominal, failing and divergent ones keep their poses
/// under PoseRecording::automatic.
inline constexpr std::size_t pose_sample_per_group = 16;

namespace detail {
/// The key (group, index) of a poses.jsonl record, read without parsing the poses: a record
/// starts {"index":..,"group":..,"bodies":...
inline PoseKey pose_line_key(const std::string& line) {
  const Json key = Json::parse(line.substr(0, line.find(",\"bodies\"")) + "}");
  return {key.at("group").get<int>(), key.at("index").get<std::size_t>()};
}
}  // namespace detail

/// The divergent traces of the analysis `reports`: every particle of a novel cluster, of a novel
/// event or of an outcome outlier, and every cluster's representative.
inline std::set<PoseKey> divergent_traces(const std::vector<analysis::GroupReport>& reports) {
  std::set<PoseKey> divergent;
  for (const analysis::GroupReport& report : reports) {
    const int group = report.group;
    for (const analysis::SequenceCluster& cluster : report.clusters) {
      divergent.insert({group, cluster.representative});
      if (cluster.novel) {
        for (std::size_t particle : cluster.particles) divergent.insert({group, particle});
      }
    }
    for (const analysis::NovelEvent& event : report.novel_events) divergent.insert({group, event.particle});
    for (const analysis::OutcomeOutlier& outlier : report.outliers) divergent.insert({group, outlier.particle});
  }
  return divergent;
}

/// The traces whose poses `recording` keeps, given the analysis `reports` of `traces`.
inline std::set<PoseKey> pose_selection(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                                        PoseRecording recording, std::size_t sample_per_group = pose_sample_per_group) {
  std::set<PoseKey> selected;
  if (recording == PoseRecording::none) return selected;
  std::map<int, std::vector<std::size_t>> indices_by_group;
  for (const Trace& trace : traces) {
    if (recording == PoseRecording::all || trace.outcome != Outcome::success) selected.insert({trace.group, trace.index});
    indices_by_group[trace.group].push_back(trace.index);
  }
  if (recording == PoseRecording::all) return selected;
  selected.merge(divergent_traces(reports));
  for (auto& [group, indices] : indices_by_group) {
    std::sort(indices.begin(), indices.end());
    selected.insert({group, indices.front()});
    std::vector<std::size_t> rest;
    for (std::size_t index : indices) {
      if (!selected.contains({group, index})) rest.push_back(index);
    }
    const std::size_t count = std::min(sample_per_group, rest.size());
    for (std::size_t k = 0; k < count; ++k) selected.insert({group, rest[k * rest.size() / count]});
  }
  return selected;
}

/// The poses.jsonl of an output folder, written as traces finish.
class PoseFile {
 public:
  /// Opens `directory`/poses.jsonl for `recording`: PoseRecording::none removes a stale file and
  /// writes nothing; otherwise the file keeps the records of the `resumed` traces (a resumed run)
  /// and drops every other, then takes new ones. Throws std::runtime_error naming the file when
  /// it cannot be written.
  PoseFile(std::filesystem::path directory, PoseRecording recording, const std::vector<Trace>& resumed = {})
      : path_(std::move(directory) / poses_file_name), recording_(recording) {
    std::set<PoseKey> kept;
    for (const Trace& trace : resumed) kept.insert({trace.group, trace.index});
    std::error_code error;
    if (recording_ == PoseRecording::none) {
      std::filesystem::remove(path_, error);
      return;
    }
    if (kept.empty() || !std::filesystem::exists(path_, error)) {
      detail::replace_file(path_, [](std::ostream&) {});
    } else {
      keep(kept);
    }
    output_.open(path_, std::ios::binary | std::ios::app);
    if (!output_) throw std::runtime_error("cannot write " + path_.string());
  }

  /// The file.
  const std::filesystem::path& path() const { return path_; }

  /// Appends the poses of `trace` (nothing when it has none or the policy is none) and flushes.
  /// Thread-safe. Throws std::runtime_error naming the file when writing fails.
  void append(const Trace& trace) {
    if (recording_ == PoseRecording::none || trace.poses.empty()) return;
    const std::string line =
        detail::pose_record(trace).dump(-1, ' ', false, detail::Json::error_handler_t::replace) + "\n";
    const std::lock_guard lock(mutex_);
    output_ << line;
    output_.flush();
    if (!output_) throw std::runtime_error("failed while writing " + path_.string());
  }

  /// Rewrites the file (through a temporary, see detail::replace_file) with only the records of
  /// `selected`, in their order; a cut-off last line is dropped. Thread-safe.
  void keep(const std::set<PoseKey>& selected) {
    const std::lock_guard lock(mutex_);
    if (recording_ == PoseRecording::none) return;
    output_.flush();
    detail::replace_file(path_, [&](std::ostream& output) {
      detail::LineReader reader(path_);
      std::string line;
      while (reader.next(line) && reader.finished()) {
        if (selected.contains(detail::pose_line_key(line))) output << line << '\n';
      }
    });
    if (output_.is_open()) {
      output_.close();
      output_.open(path_, std::ios::binary | std::ios::app);
      if (!output_) throw std::runtime_error("cannot write " + path_.string());
    }
  }

 private:
  std::filesystem::path path_;
  PoseRecording recording_;
  std::mutex mutex_;
  std::ofstream output_;
};

}  // namespace partrace::io
