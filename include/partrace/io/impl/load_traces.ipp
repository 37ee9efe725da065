#pragma once
/// \file
/// Definitions of partrace/io/load_traces.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/load_traces.hpp>

namespace partrace::io {
namespace detail {

PARTRACE_DECL std::map<TraceKey, std::size_t> read_records(const std::filesystem::path& path, LoadedRun& loaded) {
  LineReader reader(path);
  std::string line;
  if (!reader.next(line) || !reader.finished()) {
    throw std::runtime_error(path.string() + " line 1: no header line (not a partrace output folder, or cut off)");
  }
  try {
    loaded.run = read_header(Json::parse(line));
  } catch (const std::exception& error) {
    throw std::runtime_error(reader.where() + error.what());
  }
  std::map<TraceKey, std::size_t> samples;
  while (reader.next(line)) {
    if (!reader.finished()) {
      loaded.warnings.push_back(reader.where() + "ignored a cut-off last line (an interrupted write)");
      break;
    }
    try {
      std::size_t promised = 0;
      Trace trace = read_trace_record(Json::parse(line), promised);
      const TraceKey key{trace.group, trace.index};
      if (!samples.emplace(key, promised).second) {
        throw std::invalid_argument("a second record of group " + std::to_string(trace.group) + " particle " + std::to_string(trace.index));
      }
      loaded.traces.push_back(std::move(trace));
    } catch (const std::exception& error) {
      throw std::runtime_error(reader.where() + "malformed trace record: " + error.what());
    }
  }
  return samples;
}

PARTRACE_DECL void read_telemetry(const std::filesystem::path& path, const std::map<TraceKey, std::size_t>& samples, LoadedRun& loaded) {
  std::map<TraceKey, Trace*> by_key;
  for (Trace& trace : loaded.traces) by_key[{trace.group, trace.index}] = &trace;
  LineReader reader(path);
  std::string line;
  const auto header = reader.next(line) && reader.finished() ? split_csv_line(line) : std::nullopt;
  if (!header || header->size() < 3 || (*header)[0] != "index" || (*header)[1] != "group" || (*header)[2] != "time") {
    throw std::runtime_error(path.string() + " line 1: expected the header index,group,time,<channels>");
  }
  loaded.channels.assign(header->begin() + 3, header->end());
  std::size_t leftover_rows = 0;
  while (reader.next(line)) {
    if (!reader.finished()) {
      loaded.warnings.push_back(reader.where() + "ignored a cut-off last line (an interrupted write)");
      break;
    }
    const auto fields = split_csv_line(line);
    if (!fields || fields->size() != header->size()) {
      throw std::runtime_error(reader.where() + "expected " + std::to_string(header->size()) + " fields");
    }
    const auto index = parse_integer<std::size_t>((*fields)[0]);
    const auto group = parse_integer<int>((*fields)[1]);
    if (!index || !group) throw std::runtime_error(reader.where() + "index and group must be integers");
    const auto found = by_key.find({*group, *index});
    if (found == by_key.end()) {
      ++leftover_rows;
      continue;
    }
    Telemetry& telemetry = found->second->telemetry;
    for (std::size_t column = 2; column < fields->size(); ++column) {
      const auto value = parse_double((*fields)[column]);
      if (!value) throw std::runtime_error(reader.where() + "column " + (*header)[column] + " is not a number");
      (column == 2 ? telemetry.times : telemetry.values).push_back(*value);
    }
  }
  if (leftover_rows > 0) {
    loaded.warnings.push_back(path.string() + ": ignored " + std::to_string(leftover_rows) + " rows of traces without a record in " +
                              records_file_name + " (an interrupted write)");
  }
  for (Trace& trace : loaded.traces) {
    const std::size_t promised = samples.at({trace.group, trace.index});
    const std::size_t found = trace.telemetry.sample_count();
    if (found != promised) {
      throw std::runtime_error(path.string() + ": group " + std::to_string(trace.group) + " particle " + std::to_string(trace.index) +
                               " has " + std::to_string(found) + " telemetry rows, its record promises " + std::to_string(promised));
    }
    if (promised > 0 && trace.telemetry.channel_names != loaded.channels) {
      throw std::runtime_error(path.string() + ": group " + std::to_string(trace.group) + " particle " + std::to_string(trace.index) +
                               " records other channels than the header's");
    }
  }
}

PARTRACE_DECL void read_wall_times(const std::filesystem::path& path, LoadedRun& loaded) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return;
  std::map<TraceKey, Trace*> by_key;
  for (Trace& trace : loaded.traces) by_key[{trace.group, trace.index}] = &trace;
  LineReader reader(path);
  std::string line;
  if (!reader.next(line) || !reader.finished() || line != wall_times_header) {
    throw std::runtime_error(path.string() + " line 1: expected the header " + std::string(wall_times_header));
  }
  while (reader.next(line) && reader.finished()) {
    const auto fields = split_csv_line(line);
    if (!fields || fields->size() != 3) throw std::runtime_error(reader.where() + "expected 3 fields");
    const auto index = parse_integer<std::size_t>((*fields)[0]);
    const auto group = parse_integer<int>((*fields)[1]);
    const auto seconds = parse_double((*fields)[2]);
    if (!index || !group || !seconds) throw std::runtime_error(reader.where() + "expected index,group,wall_time");
    if (const auto found = by_key.find({*group, *index}); found != by_key.end()) found->second->wall_time = *seconds;
  }
}

PARTRACE_DECL void check_events_file(const std::filesystem::path& path) {
  LineReader reader(path);
  std::string line;
  if (!reader.next(line) || !reader.finished() || line != events_header) {
    throw std::runtime_error(path.string() + " line 1: expected the header " + std::string(events_header));
  }
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL LoadedRun load_run(const std::filesystem::path& directory) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) throw std::runtime_error("no output folder at " + directory.string());
  LoadedRun loaded;
  const auto samples = detail::read_records(directory / records_file_name, loaded);
  detail::read_telemetry(directory / telemetry_file_name, samples, loaded);
  detail::check_events_file(directory / events_file_name);
  detail::read_wall_times(directory / wall_times_file_name, loaded);
  std::sort(loaded.traces.begin(), loaded.traces.end(),
            [](const Trace& a, const Trace& b) { return a.group != b.group ? a.group < b.group : a.index < b.index; });
  return loaded;
}

PARTRACE_DECL std::vector<RecordedPoses> load_poses(const std::filesystem::path& directory) {
  const std::filesystem::path path = directory / poses_file_name;
  std::error_code error;
  std::vector<RecordedPoses> recorded;
  if (!std::filesystem::exists(path, error)) return recorded;
  detail::LineReader reader(path);
  std::string line;
  while (reader.next(line)) {
    if (!reader.finished()) break;
    try {
      recorded.push_back(detail::read_pose_record(detail::Json::parse(line)));
    } catch (const std::exception& error) {
      throw std::runtime_error(reader.where() + "malformed pose record: " + error.what());
    }
  }
  return recorded;
}

PARTRACE_DECL std::vector<Trace> load_traces(const std::filesystem::path& directory, std::ostream& warnings) {
  LoadedRun loaded = load_run(directory);
  for (const std::string& warning : loaded.warnings) warnings << "partrace: warning: " << warning << '\n';
  return std::move(loaded.traces);
}

}  // namespace partrace::io
