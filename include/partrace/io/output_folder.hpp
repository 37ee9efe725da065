#pragma once
/// \file
/// `OutputFolder`: where a run's results go, written as particles finish so that an interrupted
/// run keeps every finished particle, and finished with the summary and the plots.
///
/// Use from an ensemble:
/// ```cpp
/// // before any simulation; throws std::runtime_error naming the path if it cannot be written:
/// io::OutputFolder folder(options.out, {"passive_walker", options.seed, configuration});
/// // worker threads, as each particle finishes (thread-safe; flushed when it returns):
/// folder.append(trace);
/// // at the end, with every trace (folder.resumed() ones included when resuming):
/// folder.finish(traces, analysis::analyse(traces), {.telemetry_channel = "roll"});
/// ```

#include <partrace/compilation.hpp>
#include <partrace/analysis/group_report.hpp>
#include <partrace/io/detail/atomic_file.hpp>
#include <partrace/io/folder_format.hpp>
#include <partrace/io/load_traces.hpp>
#include <partrace/io/plots.hpp>
#include <partrace/io/summary.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace partrace::io {

/// What to do with results already in the folder.
enum class OpenMode {
  create,     ///< a new run: refused (FolderInUse) when the folder holds an earlier run's results
  overwrite,  ///< start afresh: the trace files are emptied and a stale summary.json removed
  resume,     ///< keep the finished traces (see OutputFolder::resumed) and append after them
};

/// Thrown when a folder cannot be opened as asked because of what it holds: an earlier run's
/// results (OpenMode::create) or another run's (OpenMode::resume). The message names the folder,
/// what is in it and the option that would proceed (--resume, --overwrite, another --out).
class FolderInUse : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What finish wrote.
struct FinishReport {
  std::filesystem::path summary;  ///< the summary.json written
  PlotReport plots;               ///< scripts written, plots skipped, rendering results
};

namespace detail {

/// Throws std::invalid_argument when `trace` cannot be written so that it reads back the same:
/// two parameters (or metrics) of one name, a line break in a channel name, or telemetry whose
/// sizes disagree.
PARTRACE_DECL void check_writable(const Trace& trace);

/// Opens `path` for writing (`mode` adds to std::ios::binary); throws std::runtime_error naming it.
PARTRACE_DECL std::ofstream open_for_writing(const std::filesystem::path& path, std::ios::openmode mode);

/// Writes `text` to `output` (the file `path`) and flushes; throws std::runtime_error naming the
/// file when that fails (a full disk, a removed folder).
PARTRACE_DECL void write_through(std::ofstream& output, const std::string& text, const std::filesystem::path& path);

}  // namespace detail

/// A run's output folder (file formats in folder_format.hpp). Opening it creates the folder and
/// writes the file headers, so an unusable folder fails before any simulation; `append` writes a
/// finished trace to traces.csv, events.csv and traces.jsonl (in that order: its record line
/// commits it) and flushes; `finish` writes summary.json and the plots. `append` and `finish`
/// are thread-safe (one mutex); writes go to the operating system at each flush, so killing the
/// process keeps every appended trace (a power cut may not: there is no fsync).
class OutputFolder {
 public:
  /// Opens `directory` (created if missing) for the run `run`. With OpenMode::resume and a
  /// folder of an earlier run of the same run (experiment, seed, configuration, partrace
  /// version: see run_difference), its finished traces are kept (see resumed) and the files
  /// rewritten without the leftovers of an interrupted write. Throws FolderInUse when the folder
  /// holds results that `mode` may not touch (OpenMode::create) or another run's (resume), and
  /// std::runtime_error naming the path when the folder cannot be created or written or its
  /// files are broken. Nothing in the folder is changed before these checks pass.
  OutputFolder(std::filesystem::path directory, RunDescription run, OpenMode mode = OpenMode::create);

  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The folder.
  const std::filesystem::path& directory() const { return directory_; }
  /// The run it was opened for.
  const RunDescription& run() const { return run_; }
  /// The traces an earlier run had finished (OpenMode::resume), in ascending (group, index); an
  /// ensemble skips these particles and analyses them with the new ones.
  const std::vector<Trace>& resumed() const { return resumed_; }

  /// Appends the finished `trace` and flushes. Thread-safe. Throws std::invalid_argument when the
  /// trace cannot be written faithfully (duplicate names, its telemetry channels differ from the
  /// earlier traces') or its (group, index) is in the folder already, and std::runtime_error
  /// naming the file when writing fails.
  void append(const Trace& trace);

  /// Writes summary.json (through a temporary file, so a failure never leaves a partial summary
  /// over a good one) for `traces` — every trace of the run, resumed ones included — and the
  /// `reports` of analysis::analyse on them, then the plots (see write_plots). Thread-safe.
  /// Throws std::runtime_error naming a file it cannot write; rendering problems are reported.
  FinishReport finish(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                      const PlotOptions& plots = {});

 private:
  std::filesystem::path records_path() const { return directory_ / records_file_name; }
  std::filesystem::path telemetry_path() const { return directory_ / telemetry_file_name; }
  std::filesystem::path events_path() const { return directory_ / events_file_name; }
  std::filesystem::path wall_times_path() const { return directory_ / wall_times_file_name; }

  /// Reads the earlier run in the folder into resumed_ after checking it is this run's.
  void load_earlier_run();

  /// Writes the three trace files afresh: headers, then the resumed traces. The CSV files are
  /// replaced before the records, so an interruption in between leaves no row without a record
  /// that it would not also have left before.
  void rewrite_files();

  /// Makes `trace`'s channels the columns of traces.csv (rewriting its header while it has no
  /// rows), or checks they are the columns already there. Called with the mutex held.
  void adopt_channels(const Trace& trace);

  std::filesystem::path directory_;
  RunDescription run_;
  std::vector<Trace> resumed_;
  std::set<detail::TraceKey> written_;   // (group, index) of every trace in the folder
  std::vector<std::string> channels_;    // columns of traces.csv after index, group, time
  bool telemetry_rows_written_ = false;  // once true, channels_ is fixed
  std::mutex mutex_;
  std::ofstream records_;
  std::ofstream telemetry_;
  std::ofstream events_;
  std::ofstream wall_times_;
};

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/output_folder.ipp>
#endif
