#pragma once
/// \file
/// Definitions of partrace/io/folder_format.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/folder_format.hpp>

namespace partrace::io {

PARTRACE_DECL std::string version_text() {
  return std::to_string(version.major) + "." + std::to_string(version.minor) + "." + std::to_string(version.patch);
}

PARTRACE_DECL std::optional<PoseRecording> pose_recording_named(std::string_view name) {
  for (auto recording : {PoseRecording::automatic, PoseRecording::all, PoseRecording::none}) {
    if (to_string(recording) == name) return recording;
  }
  return std::nullopt;
}

}  // namespace partrace::io

namespace partrace::io {
namespace detail {

PARTRACE_DECL Json exact_json(double value) {
  if (std::isfinite(value)) return value;
  return exact_text(value);
}

PARTRACE_DECL double read_exact(const Json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    if (const auto parsed = parse_double(value.get<std::string>()); parsed && !std::isfinite(*parsed)) return *parsed;
  }
  throw std::invalid_argument("expected a number, got " + value.dump());
}

PARTRACE_DECL Json header_record(const RunDescription& run) {
  Json header;
  header["format"] = folder_format_name;
  header["format_version"] = folder_format_version;
  header["partrace_version"] = version_text();
  header["experiment"] = run.experiment;
  header["seed"] = run.seed;
  header["configuration"] = run.configuration;
  return header;
}

PARTRACE_DECL RunDescription read_header(const Json& header) {
  if (!header.is_object() || !header.contains("format") || header["format"] != folder_format_name) {
    throw std::invalid_argument(std::string("not a partrace trace file (no \"format\": \"") + folder_format_name + "\" header)");
  }
  const Json& format_version = header.at("format_version");
  if (!format_version.is_number_integer() || format_version.get<int>() != folder_format_version) {
    throw std::invalid_argument("written in format version " + format_version.dump() + " by partrace " +
                                header.value("partrace_version", std::string("?")) + "; this is partrace " + version_text() +
                                ", which reads format version " + std::to_string(folder_format_version));
  }
  RunDescription run;
  run.experiment = header.at("experiment").get<std::string>();
  run.seed = header.at("seed").get<std::uint64_t>();
  run.configuration = header.at("configuration");
  run.partrace_version = header.value("partrace_version", std::string("?"));
  return run;
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL std::optional<std::string> run_difference(const RunDescription& earlier, const RunDescription& now,
                                                        const std::vector<std::string>& ignored) {
  const auto quoted = [](const std::string& text) { return "\"" + text + "\""; };
  if (earlier.experiment != now.experiment)
    return "experiment " + quoted(earlier.experiment) + " there, " + quoted(now.experiment) + " here";
  if (earlier.seed != now.seed) return "seed " + std::to_string(earlier.seed) + " there, " + std::to_string(now.seed) + " here";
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

}  // namespace partrace::io

namespace partrace::io {
namespace detail {

PARTRACE_DECL Json named_values_json(const std::vector<NamedValue>& values) {
  Json object = Json::object();
  for (const NamedValue& value : values) object[value.name] = exact_json(value.value);
  return object;
}

PARTRACE_DECL std::vector<NamedValue> read_named_values(const Json& object) {
  if (!object.is_object()) throw std::invalid_argument("expected an object of named values, got " + object.dump());
  std::vector<NamedValue> values;
  for (const auto& [name, value] : object.items()) values.push_back({name, read_exact(value)});
  return values;
}

PARTRACE_DECL Json vector_json(const Vector3& v) { return Json::array({exact_json(v.x()), exact_json(v.y()), exact_json(v.z())}); }

PARTRACE_DECL Vector3 read_vector(const Json& array) {
  if (!array.is_array() || array.size() != 3) throw std::invalid_argument("expected [x, y, z], got " + array.dump());
  return {read_exact(array[0]), read_exact(array[1]), read_exact(array[2])};
}

PARTRACE_DECL contact::ContactEventKind event_kind_named(std::string_view name) {
  for (auto kind : {contact::ContactEventKind::begin, contact::ContactEventKind::end, contact::ContactEventKind::slip,
                    contact::ContactEventKind::stick}) {
    if (to_string(kind) == name) return kind;
  }
  throw std::invalid_argument("unknown event kind \"" + std::string(name) + "\"");
}

PARTRACE_DECL Outcome outcome_named(std::string_view name) {
  for (auto outcome : {Outcome::success, Outcome::failure, Outcome::numerical_failure}) {
    if (to_string(outcome) == name) return outcome;
  }
  throw std::invalid_argument("unknown outcome \"" + std::string(name) + "\"");
}

PARTRACE_DECL Json trace_record(const Trace& trace) {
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

PARTRACE_DECL Trace read_trace_record(const Json& record, std::size_t& samples) {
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

PARTRACE_DECL std::string telemetry_header(const std::vector<std::string>& channels) {
  std::string line = "index,group,time";
  for (const std::string& channel : channels) {
    line += ',';
    append_csv_field(line, channel);
  }
  line += '\n';
  return line;
}

PARTRACE_DECL std::string telemetry_rows(const Trace& trace) {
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

PARTRACE_DECL std::string event_rows(const Trace& trace) {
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
    for (double value :
         {event.point.x(), event.point.y(), event.point.z(), event.normal.x(), event.normal.y(), event.normal.z(), event.impulse}) {
      rows += ',';
      append_exact(rows, value);
    }
    rows += '\n';
  }
  return rows;
}

PARTRACE_DECL std::string wall_time_row(const Trace& trace) {
  std::string row = std::to_string(trace.index) + "," + std::to_string(trace.group) + ",";
  append_exact(row, trace.wall_time);
  row += '\n';
  return row;
}

PARTRACE_DECL Json pose_record(const Trace& trace) {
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

PARTRACE_DECL RecordedPoses read_pose_record(const Json& record) {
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
    throw std::invalid_argument("poses holds " + std::to_string(values->size()) + " floats, " + std::to_string(poses.sample_count()) +
                                " samples of " + std::to_string(poses.body_count()) + " bodies need " + std::to_string(expected));
  }
  poses.values = std::move(*values);
  return recorded;
}

}  // namespace detail
}  // namespace partrace::io
