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

#include <partrace/compilation.hpp>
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
PARTRACE_DECL PoseKey pose_line_key(const std::string& line);
}  // namespace detail

/// The divergent traces of the analysis `reports`: every particle of a novel cluster, of a novel
/// event or of an outcome outlier, and every cluster's representative.
PARTRACE_DECL std::set<PoseKey> divergent_traces(const std::vector<analysis::GroupReport>& reports);

/// The traces whose poses `recording` keeps, given the analysis `reports` of `traces`.
PARTRACE_DECL std::set<PoseKey> pose_selection(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                                               PoseRecording recording, std::size_t sample_per_group = pose_sample_per_group);

/// The poses.jsonl of an output folder, written as traces finish.
class PoseFile {
 public:
  /// Opens `directory`/poses.jsonl for `recording`: PoseRecording::none removes a stale file and
  /// writes nothing; otherwise the file keeps the records of the `resumed` traces (a resumed run)
  /// and drops every other, then takes new ones. Throws std::runtime_error naming the file when
  /// it cannot be written.
  PoseFile(std::filesystem::path directory, PoseRecording recording, const std::vector<Trace>& resumed = {});

  /// The file.
  const std::filesystem::path& path() const { return path_; }

  /// Appends the poses of `trace` (nothing when it has none or the policy is none) and flushes.
  /// Thread-safe. Throws std::runtime_error naming the file when writing fails.
  void append(const Trace& trace);

  /// Rewrites the file (through a temporary, see detail::replace_file) with only the records of
  /// `selected`, in their order; a cut-off last line is dropped. Thread-safe.
  void keep(const std::set<PoseKey>& selected);

 private:
  std::filesystem::path path_;
  PoseRecording recording_;
  std::mutex mutex_;
  std::ofstream output_;
};

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/pose_file.ipp>
#endif
