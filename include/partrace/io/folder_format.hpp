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
inline std::string version_text() {
  return std::to_string(version.major) + "." + std::to_string(version.minor) + "." + std::to_string(version.patch);
}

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
inline std::optional<PoseRecording> pose_recording_named(std::string_view name) {
  for (auto recording : {PoseRecording::automatic, PoseRecording::all, PoseRecording::none}) {
    if (to_string(recording) == name) return recording;
  }
  return std::nullopt;
}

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
inline Json exact_json(double value) {
  if (std::isfinite(value)) return value;
  return exact_text(value);
}

/// Reads a number written by exact_json; throws std::invalid_argument otherwise.
inline double read_exact(const Json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    if (const auto parsed = parse_double(value.get<std::string>()); parsed && !std::isfinite(*parsed)) return *parsed;
  }
  throw std::invalid_argument("expected a number, got " + value.dump());
}

/// The header line of traces.jsonl for `run` (without the line break).
inline Json header_record(const RunDescription& run) {
  Json header;
  header["format"] = folder_format_name;
  header["format_version"] = folder_format_version;
  header["partrace_version"] = version_text();
  header["experiment"] = run.experiment;
  header["seed"] = run.seed;
  header["configuration"] = run.configuration;
  return header;
}

/// Reads a header written by header_record; throws std::invalid_argument saying what is wrong.
inline RunDescription read_header(const Json& header) {
  if (!header.is_object() || !header.contains("format") || header["format"] != folder_format_name) {
    throw std::invalid_argument(std::string("not a partrace trace file (no \"format\": \"") + folder_format_name +
                                "\" header)");
  }
  const Json& format_version = header.at("format_version");
  if (!format_version.is_number_integer() || format_version.get<int>() != folder_format_version) {
    throw std::invalid_argument("written in format version " + format_version.dump() + " by partrace " +
                                header.value("partrace_version", std::string("?")) + "; this is partrace " +
                                version_text() + ", which reads format version " +
                                std::to_string(folder_format_version));
  }
  RunDescription run;
  run.experiment = header.at("experiment").get<std::string>();
  run.seed = header.at("seed").get<std::uint64_t>();
  run.configuration = header.at("configuration");
  run.partrace_version = header.value("partrace_version", std::string("?"));
  return run;
}

}  // namespace detail

/// What differs between the run `earlier` (read from a folder) and `now`, in words naming the
/// first difference (experiment, seed, partrace version, or a configuration entry such as
/// `particles` or `options.--cells`), or nothing when they are the same run. Configuration
/// entries named in `ignored` (e.g. "shard" when merging shards) are not compared.
inline std::optional<std::string> run_difference(const RunDescription& earlier, const RunDescription& now,
                                                 const std::vector<std::string>& ignored = {}) {
  const auto quoted = [](const std::string& text) { return "\"" + text + "\""; };
  if (earlier.experiment != now.experiment)
    return "experiment " + quoted(earlier.experiment) + " there, " + quoted(now.experiment) + " here";
  if (earlier.seed != now.seed)
    return "seed " + std::to_string(earlier.seed) + " there, " + std::to_string(now.seed) + " here";
  const std::string earlier_version = earlier.partrace_version.empty() ? version_text() : earlier.partrace_version;
  const std::string now_version = now.partrace_version.empty() ? version_text() : now.partrace_version;
  if (earlier_version != now_version) return "partrace version " + earlier_version + " there, " + now_version + " here";
  // The first entry of `there` or `here` (objects) that differs, skipping `skipped` names.
  const auto entry_difference = [](const detail::Json& there, const detail::Json& here, const std::string& prefix,
                                   const std::vector<std::string>& skipped) -> std::optional<std::string> {
    const auto is_skipped = [&](const std::string& key) {
      return std::find(skipped.begin(), skipped.end(), prefix + key) != skipped.end();
    };
    for (const auto& [key, value] : there.items()) {
      if (is_skipped(key)) continue;
      if (!here.contains(key)) return prefix + key + " = " + value.dump() + " there, not set here";
      if (here.at(key) != value) return prefix + key + " = " + value.dump() + " there, " + here.at(key).dump() + " here";
    }
    for (const auto& [key, value] : here.items()) {
      if (!is_skipped(key) && !there.contains(key)) return prefix + key + " = " + value.dump() + " here, not set there";
    }
    return std::nullopt;
  };
  const detail::Json& there = earlier.configuration;
  const detail::Json& here = now.configuration;
  if (!there.is_object() || !here.is_object()) {
    if (there != here) return "configuration " + there.dump() + " there, " + here.dump() + " here";
    return std::nullopt;
  }
  const detail::Json no_options = detail::Json::object();
  const detail::Json& options_there = there.contains("options") ? there["options"] : no_options;
  const detail::Json& options_here = here.contains("options") ? here["options"] : no_options;
  if (options_there.is_object() && options_here.is_object()) {
    if (auto difference = entry_difference(options_there, options_here, "options.", ignored)) return difference;
  }
  std::vector<std::string> skipped = ignored;
  if (options_there.is_object() && options_here.is_object()) skipped.push_back("options");
  if (auto difference = entry_difference(there, here, "", skipped)) return difference;
  return std::nullopt;
}

namespace detail {

/// Named values as a JSON object, in their order.
inline Json named_values_json(const std::vector<NamedValue>& values) {
  Json object = Json::object();
  for (const NamedValue& value : values) object[value.name] = exact_json(value.value);
  return object;
}

/// Reads an object written by named_values_json.
inline std::vector<NamedValue> read_named_values(const Json& object) {
  if (!object.is_object()) throw std::invalid_argument("expected an object of named values, got " + object.dump());
  std::vector<NamedValue> values;
  for (const auto& [name, value] : object.items()) values.push_back({name, read_exact(value)});
  return values;
}

/// A 3-vector as a JSON array.
inline Json vector_json(const Vector3& v) {
  return Json::array({exact_json(v.x()), exact_json(v.y()), exact_json(v.z())});
}

/// Reads an array written by vector_json.
inline Vector3 read_vector(const Json& array) {
  if (!array.is_array() || array.size() != 3) throw std::invalid_argument("expected [x, y, z], got " + array.dump());
  return {read_exact(array[0]), read_exact(array[1]), read_exact(array[2])};
}

/// The event kind called `name`; throws std::invalid_argument for an unknown name.
inline contact::ContactEventKind event_kind_named(std::string_view name) {
  for (auto kind : {contact::ContactEventKind::begin, contact::ContactEventKind::end, contact::ContactEventKind::slip,
                    contact::ContactEventKind::stick}) {
    if (to_string(kind) == name) return kind;
  }
  throw std::invalid_argument("unknown event kind \"" + std::string(name) + "\"");
}

/// The outcome called `name`; throws std::invalid_argument for an unknown name.
inline Outcome outcome_named(std::string_view name) {
  for (auto outcome : {Outcome::success, Outcome::failure, Outcome::numerical_failure}) {
    if (to_string(outcome) == name) return outcome;
  }
  throw std::invalid_argument("unknown outcome \"" + std::string(name) + "\"");
}

/// The traces.jsonl record of `trace`: everything except the telemetry samples.
inline Json trace_record(const Trace& trace) {
  Json record;
  record["index"] = trace.index;
  record["group"] = trace.group;
  record["group_name"] = trace.group_name;
  record["outcome"] = to_string(trace.outcome);
  record["outcome_detail"] = trace.outcome_detail;
  record["end_time"] = exact_json(trace.end_time);
  record["parameters"] = named_values_json(trace.parameters);
  record["metrics"] = named_values_json(trace.metrics);
  Json final_state = Json::array();
  for (double value : trace.final_state) final_state.push_back(exact_json(value));
  record["final_state"] = std::move(final_state);
  record["channels"] = trace.telemetry.channel_names;
  record["samples"] = trace.telemetry.sample_count();
  Json events = Json::array();
  for (const TraceEvent& event : trace.events) {
    events.push_back(Json{{"time", exact_json(event.time)},
                          {"kind", to_string(event.kind)},
                          {"shape_a", event.shape_a},
                          {"shape_b", event.shape_b},
                          {"body_a", event.body_a},
                          {"body_b", event.body_b},
                          {"point", vector_json(event.point)},
                          {"normal", vector_json(event.normal)},
                          {"impulse", exact_json(event.impulse)}});
  }
  record["events"] = std::move(events);
  return record;
}

/// A trace read from its record (telemetry names only; the samples live in traces.csv), and the
/// number of samples the record promises. Throws std::invalid_argument or nlohmann::json::exception.
inline Trace read_trace_record(const Json& record, std::size_t& samples) {
  Trace trace;
  trace.index = record.at("index").get<std::size_t>();
  trace.group = record.at("group").get<int>();
  trace.group_name = record.at("group_name").get<std::string>();
  trace.outcome = outcome_named(record.at("outcome").get<std::string>());
  trace.outcome_detail = record.at("outcome_detail").get<std::string>();
  trace.end_time = read_exact(record.at("end_time"));
  trace.parameters = read_named_values(record.at("parameters"));
  trace.metrics = read_named_values(record.at("metrics"));
  for (const Json& value : record.at("final_state")) trace.final_state.push_back(read_exact(value));
  trace.telemetry.channel_names = record.at("channels").get<std::vector<std::string>>();
  samples = record.at("samples").get<std::size_t>();
  for (const Json& item : record.at("events")) {
    TraceEvent event;
    event.time = read_exact(item.at("time"));
    event.kind = event_kind_named(item.at("kind").get<std::string>());
    event.shape_a = item.at("shape_a").get<std::string>();
    event.shape_b = item.at("shape_b").get<std::string>();
    event.body_a = item.at("body_a").get<std::string>();
    event.body_b = item.at("body_b").get<std::string>();
    event.point = read_vector(item.at("point"));
    event.normal = read_vector(item.at("normal"));
    event.impulse = read_exact(item.at("impulse"));
    trace.events.push_back(std::move(event));
  }
  return trace;
}

/// The header line of traces.csv for `channels`, with its line break.
inline std::string telemetry_header(const std::vector<std::string>& channels) {
  std::string line = "index,group,time";
  for (const std::string& channel : channels) {
    line += ',';
    append_csv_field(line, channel);
  }
  line += '\n';
  return line;
}

/// The traces.csv rows of `trace`, one per sample.
inline std::string telemetry_rows(const Trace& trace) {
  const Telemetry& telemetry = trace.telemetry;
  const std::string key = std::to_string(trace.index) + "," + std::to_string(trace.group) + ",";
  std::string rows;
  for (std::size_t sample = 0; sample < telemetry.sample_count(); ++sample) {
    rows += key;
    append_exact(rows, telemetry.times[sample]);
    for (std::size_t channel = 0; channel < telemetry.channel_count(); ++channel) {
      rows += ',';
      append_exact(rows, telemetry.at(sample, channel));
    }
    rows += '\n';
  }
  return rows;
}

/// The events.csv rows of `trace`, one per event.
inline std::string event_rows(const Trace& trace) {
  const std::string key = std::to_string(trace.index) + "," + std::to_string(trace.group) + ",";
  std::string rows;
  for (const TraceEvent& event : trace.events) {
    rows += key;
    append_exact(rows, event.time);
    rows += ',';
    rows += to_string(event.kind);
    for (const std::string* name : {&event.shape_a, &event.shape_b, &event.body_a, &event.body_b}) {
      rows += ',';
      append_csv_field(rows, *name);
    }
    for (double value : {event.point.x(), event.point.y(), event.point.z(), event.normal.x(), event.normal.y(),
                         event.normal.z(), event.impulse}) {
      rows += ',';
      append_exact(rows, value);
    }
    rows += '\n';
  }
  return rows;
}

/// The wall_times.csv row of `trace`.
inline std::string wall_time_row(const Trace& trace) {
  std::string row = std::to_string(trace.index) + "," + std::to_string(trace.group) + ",";
  append_exact(row, trace.wall_time);
  row += '\n';
  return row;
}

/// The poses.jsonl record of `trace` (which has poses).
inline Json pose_record(const Trace& trace) {
  const BodyPoses& poses = trace.poses;
  Json record;
  record["index"] = trace.index;
  record["group"] = trace.group;
  record["bodies"] = poses.body_names;
  record["parents"] = poses.body_parents;
  Json shapes = Json::array();
  for (const ShapeRecord& shape : poses.shapes) {
    Json size = Json::array();
    for (double value : shape.size) size.push_back(exact_json(value));
    shapes.push_back(Json{{"name", shape.name},
                          {"type", shape.type},
                          {"size", std::move(size)},
                          {"body", shape.body},
                          {"position", vector_json(shape.position)},
                          {"quaternion", Json::array({exact_json(shape.quaternion(0)), exact_json(shape.quaternion(1)),
                                                      exact_json(shape.quaternion(2)), exact_json(shape.quaternion(3))})}});
  }
  record["shapes"] = std::move(shapes);
  Json times = Json::array();
  for (double time : poses.times) times.push_back(exact_json(time));
  record["times"] = std::move(times);
  record["poses"] = floats_to_base64(poses.values);
  return record;
}

/// Reads a record written by pose_record. Throws std::invalid_argument or
/// nlohmann::json::exception saying what is wrong.
inline RecordedPoses read_pose_record(const Json& record) {
  RecordedPoses recorded;
  recorded.index = record.at("index").get<std::size_t>();
  recorded.group = record.at("group").get<int>();
  BodyPoses& poses = recorded.poses;
  poses.body_names = record.at("bodies").get<std::vector<std::string>>();
  poses.body_parents = record.at("parents").get<std::vector<int>>();
  if (poses.body_parents.size() != poses.body_count())
    throw std::invalid_argument("parents has " + std::to_string(poses.body_parents.size()) + " entries for " +
                                std::to_string(poses.body_count()) + " bodies");
  for (const Json& item : record.at("shapes")) {
    ShapeRecord shape;
    shape.name = item.at("name").get<std::string>();
    shape.type = item.at("type").get<std::string>();
    for (const Json& value : item.at("size")) shape.size.push_back(read_exact(value));
    shape.body = item.at("body").get<int>();
    if (shape.body < -1 || shape.body >= static_cast<int>(poses.body_count())) {
      throw std::invalid_argument("shape \"" + shape.name + "\" is on body " + std::to_string(shape.body) + " of " +
                                  std::to_string(poses.body_count()));
    }
    shape.position = read_vector(item.at("position"));
    const Json& quaternion = item.at("quaternion");
    if (!quaternion.is_array() || quaternion.size() != 4)
      throw std::invalid_argument("expected a quaternion [w, x, y, z], got " + quaternion.dump());
    for (int k = 0; k < 4; ++k) shape.quaternion(k) = read_exact(quaternion[k]);
    poses.shapes.push_back(std::move(shape));
  }
  for (const Json& time : record.at("times")) poses.times.push_back(read_exact(time));
  std::optional<std::vector<float>> values = base64_to_floats(record.at("poses").get<std::string>());
  if (!values) throw std::invalid_argument("poses is not base64 of float32 values");
  const std::size_t expected = poses.sample_count() * poses.body_count() * BodyPoses::floats_per_pose;
  if (values->size() != expected) {
    throw std::invalid_argument("poses holds " + std::to_string(values->size()) + " floats, " +
                                std::to_string(poses.sample_count()) + " samples of " +
                                std::to_string(poses.body_count()) + " bodies need " + std::to_string(expected));
  }
  poses.values = std::move(*values);
  return recorded;
}

}  // namespace detail
}  // namespace partrace::io
