#pragma once
/// \file
/// `load_run` / `load_traces`: read an output folder back into traces — for resuming a run and for
/// re-analysing one without simulating again.

#include <partrace/compilation.hpp>
#include <partrace/io/detail/csv_fields.hpp>
#include <partrace/io/detail/exact_numbers.hpp>
#include <partrace/io/detail/line_reader.hpp>
#include <partrace/io/folder_format.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace partrace::io {

/// What an output folder holds.
struct LoadedRun {
  RunDescription run;                 ///< from the header of traces.jsonl
  std::vector<Trace> traces;          ///< every committed trace, in ascending (group, index)
  std::vector<std::string> channels;  ///< the telemetry columns of traces.csv
  std::vector<std::string> warnings;  ///< what was tolerated (a cut-off last line, leftover rows)
};

namespace detail {

/// A trace's identity within a folder.
using TraceKey = std::pair<int, std::size_t>;  // (group, index)

/// Reads traces.jsonl: the header and every committed record, into `loaded`; returns, per trace,
/// the number of telemetry samples its record promises.
PARTRACE_DECL std::map<TraceKey, std::size_t> read_records(const std::filesystem::path& path, LoadedRun& loaded);

/// Reads the telemetry of traces.csv into the committed traces of `loaded`; checks every trace
/// got the samples its record promises.
PARTRACE_DECL void read_telemetry(const std::filesystem::path& path, const std::map<TraceKey, std::size_t>& samples,
                                  LoadedRun& loaded);

/// Reads wall_times.csv, when the folder has one (folders of older runs do not), into the
/// committed traces of `loaded`; rows of traces without a record (an interrupted write) and a
/// cut-off last line are skipped.
PARTRACE_DECL void read_wall_times(const std::filesystem::path& path, LoadedRun& loaded);

/// Checks that events.csv is there and has the expected header (its rows repeat what the records
/// hold, for people; the records are what is read back).
PARTRACE_DECL void check_events_file(const std::filesystem::path& path);

}  // namespace detail

/// Reads the output folder `directory`: the run description, every committed trace with its
/// telemetry, and warnings about what was tolerated — a cut-off last line in a file (an
/// interrupted write), rows of a trace whose record was never written. Throws
/// std::runtime_error naming the file (and the line) when a file is missing, a line other than
/// the last is malformed, a trace's rows and record disagree, or the folder was written in
/// another format version.
PARTRACE_DECL LoadedRun load_run(const std::filesystem::path& directory);

/// The body poses in poses.jsonl of the output folder `directory`, in the file's order; empty when
/// the folder has no poses file (an older run, or `--poses none`). Throws std::runtime_error
/// naming the file and line of a malformed record (a cut-off last line is ignored).
PARTRACE_DECL std::vector<RecordedPoses> load_poses(const std::filesystem::path& directory);

/// The traces of the output folder `directory` (see load_run); each warning is written to
/// `warnings` (default: standard error) as "partrace: warning: ...".
PARTRACE_DECL std::vector<Trace> load_traces(const std::filesystem::path& directory, std::ostream& warnings = std::cerr);

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/load_traces.ipp>
#endif
