#pragma once
/// \file
/// The output folder's files and their formats: what `OutputFolder` writes as particles finish
/// and `load_run` reads back.
///
/// - `traces.jsonl`: line 1 is a header (format name and version, partrace version, experiment,
///   seed, configuration); then one JSON object per finished trace with everything but the
///   telemetry: index, group, group_name, outcome, outcome_detail, end_time, parameters and
///   metrics (objects name -> value, in the trace's order), final_state, channels (names),
///   samples (telemetry sample count), events. A trace's line is written last, so it commits the
///   trace: rows in the CSV files of a trace without a line are leftovers of an interrupted write.
/// - `traces.csv`: decimated telemetry, header `index,group,time,<channel names>`, one row per
///   sample.
/// - `events.csv`: `index,group,time,kind,shape_a,shape_b,body_a,body_b,x,y,z,nx,ny,nz,impulse`,
///   one row per event (world frame, metres, N s), for people and spreadsheets.
/// - `wall_times.csv`: `index,group,wall_time`, the seconds of computer time each trace took, kept
///   apart so that the other files are the same bits on every run.
/// - `poses.jsonl`: body poses for the report's replay (see PoseRecording for which traces), one
///   JSON object per trace: index, group, bodies (names), parents (per body, -1 for the world), shapes ([{name, type, size, body,
///   position, quaternion}], body -1 for the fixed environment, pose on the body, quaternion
///   w, x, y, z), times (s: telemetry samples every ParticleOptions::pose_period, and the end),
///   poses (base64 of little-endian float32: per sample, per body x, y, z in m then the
///   quaternion w, x, y, z). A folder without it (an older run, or
///   `--poses none`) still reads back; its report has no replay.
///
/// Numbers are written as the shortest decimal that reads back to the same double; non-finite
/// numbers in `traces.jsonl` are the strings "nan", "inf", "-inf".

#include <partrace/compilation.hpp>
#include <partrace/io/detail/base64.hpp>
#include <partrace/io/detail/csv_fields.hpp>
#include <partrace/io/detail/exact_numbers.hpp>
#include <partrace/particle/trace.hpp>
#include <partrace/version.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::io {

/// What was run: written into the header of `traces.jsonl` when the folder is opened (so an
/// interrupted run still says what it was) and into `summary.json`.
struct RunDescription {
  std::string experiment;  ///< the experiment's name, e.g. "passive_walker"
  std::uint64_t seed = 0;  ///< the ensemble's seed
  /// Free-form settings worth keeping with the results (options, nominal constants, ...).
  nlohmann::ordered_json configuration = nlohmann::ordered_json::object();
  /// The partrace version that made the run, "major.minor.patch" (empty: this one).
  std::string partrace_version;
};

inline constexpr const char* summary_file_name = "summary.json";      ///< the analysis, written by finish
inline constexpr const char* records_file_name = "traces.jsonl";      ///< one line per finished trace
inline constexpr const char* telemetry_file_name = "traces.csv";      ///< decimated telemetry
inline constexpr const char* events_file_name = "events.csv";         ///< every event
inline constexpr const char* wall_times_file_name = "wall_times.csv";  ///< computer time per trace
inline constexpr const char* poses_file_name = "poses.jsonl";         ///< body poses for the replay
inline constexpr const char* folder_format_name = "partrace.traces";  ///< `format` in the header line
inline constexpr int folder_format_version = 1;  ///< `format_version` in the header line; bumped on any change

/// The library version as "major.minor.patch".
PARTRACE_DECL std::string version_text();

/// Which traces keep their body poses in poses.jsonl.
enum class PoseRecording {
  automatic,  ///< each group's first particle (the nominal one), every failure, every divergent particle, a capped sample of the rest
  all,        ///< every trace
  none,       ///< no poses file
};

/// The name of a pose-recording policy, as `--poses` takes it.
constexpr std::string_view to_string(PoseRecording recording) {
  switch (recording) {
    case PoseRecording::automatic: return "auto";
    case PoseRecording::all: return "all";
    case PoseRecording::none: return "none";
  }
  return "unknown";
}

/// The policy called `name` ("auto", "all", "none"), if there is one.
PARTRACE_DECL std::optional<PoseRecording> pose_recording_named(std::string_view name);

/// The body poses of one trace, as poses.jsonl keeps them.
struct RecordedPoses {
  std::size_t index = 0;  ///< particle index
  int group = 0;          ///< group id
  BodyPoses poses;        ///< bodies, shapes, sample times and poses
};

namespace detail {

using Json = nlohmann::ordered_json;

/// The columns of wall_times.csv.
inline constexpr std::string_view wall_times_header = "index,group,wall_time";

/// The columns of events.csv.
inline constexpr std::string_view events_header =
    "index,group,time,kind,shape_a,shape_b,body_a,body_b,x,y,z,nx,ny,nz,impulse";

/// `value` as JSON that reads back exactly: a number, or a string for a non-finite value.
PARTRACE_DECL Json exact_json(double value);

/// Reads a number written by exact_json; throws std::invalid_argument otherwise.
PARTRACE_DECL double read_exact(const Json& value);

/// The header line of traces.jsonl for `run` (without the line break).
PARTRACE_DECL Json header_record(const RunDescription& run);

/// Reads a header written by header_record; throws std::invalid_argument saying what is wrong.
PARTRACE_DECL RunDescription read_header(const Json& header);

}  // namespace detail

/// What differs between the run `earlier` (read from a folder) and `now`, in words naming the
/// first difference (experiment, seed, partrace version, or a configuration entry such as
/// `particles` or `options.--cells`), or nothing when they are the same run. Configuration
/// entries named in `ignored` (e.g. "shard" when merging shards) are not compared.
PARTRACE_DECL std::optional<std::string> run_difference(const RunDescription& earlier, const RunDescription& now,
                                                        const std::vector<std::string>& ignored = {});

namespace detail {

/// Named values as a JSON object, in their order.
PARTRACE_DECL Json named_values_json(const std::vector<NamedValue>& values);

/// Reads an object written by named_values_json.
PARTRACE_DECL std::vector<NamedValue> read_named_values(const Json& object);

/// A 3-vector as a JSON array.
PARTRACE_DECL Json vector_json(const Vector3& v);

/// Reads an array written by vector_json.
PARTRACE_DECL Vector3 read_vector(const Json& array);

/// The event kind called `name`; throws std::invalid_argument for an unknown name.
PARTRACE_DECL contact::ContactEventKind event_kind_named(std::string_view name);

/// The outcome called `name`; throws std::invalid_argument for an unknown name.
PARTRACE_DECL Outcome outcome_named(std::string_view name);

/// The traces.jsonl record of `trace`: everything except the telemetry samples.
PARTRACE_DECL Json trace_record(const Trace& trace);

/// A trace read from its record (telemetry names only; the samples live in traces.csv), and the
/// number of samples the record promises. Throws std::invalid_argument or nlohmann::json::exception.
PARTRACE_DECL Trace read_trace_record(const Json& record, std::size_t& samples);

/// The header line of traces.csv for `channels`, with its line break.
PARTRACE_DECL std::string telemetry_header(const std::vector<std::string>& channels);

/// The traces.csv rows of `trace`, one per sample.
PARTRACE_DECL std::string telemetry_rows(const Trace& trace);

/// The events.csv rows of `trace`, one per event.
PARTRACE_DECL std::string event_rows(const Trace& trace);

/// The wall_times.csv row of `trace`.
PARTRACE_DECL std::string wall_time_row(const Trace& trace);

/// The poses.jsonl record of `trace` (which has poses).
PARTRACE_DECL Json pose_record(const Trace& trace);

/// Reads a record written by pose_record. Throws std::invalid_argument or
/// nlohmann::json::exception saying what is wrong.
PARTRACE_DECL RecordedPoses read_pose_record(const Json& record);

}  // namespace detail
}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/folder_format.ipp>
#endif
