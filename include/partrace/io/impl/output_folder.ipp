#pragma once
/// \file
/// Definitions of partrace/io/output_folder.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/output_folder.hpp>

namespace partrace::io {
namespace detail {

PARTRACE_DECL void check_writable(const Trace& trace) {
  const std::string which = "trace of group " + std::to_string(trace.group) + " particle " + std::to_string(trace.index);
  for (const auto* values : {&trace.parameters, &trace.metrics}) {
    std::set<std::string> names;
    for (const NamedValue& value : *values) {
      if (!names.insert(value.name).second) throw std::invalid_argument(which + ": two values named \"" + value.name + "\"");
    }
  }
  for (const std::string& channel : trace.telemetry.channel_names) {
    if (channel.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument(which + ": a line break in channel name \"" + channel + "\"");
    }
  }
  const Telemetry& telemetry = trace.telemetry;
  if (telemetry.values.size() != telemetry.sample_count() * telemetry.channel_count()) {
    throw std::invalid_argument(which + ": telemetry has " + std::to_string(telemetry.values.size()) + " values for " +
                                std::to_string(telemetry.sample_count()) + " samples of " + std::to_string(telemetry.channel_count()) +
                                " channels");
  }
}

PARTRACE_DECL std::ofstream open_for_writing(const std::filesystem::path& path, std::ios::openmode mode) {
  std::ofstream output(path, std::ios::binary | mode);
  if (!output) throw std::runtime_error("cannot write " + path.string());
  return output;
}

PARTRACE_DECL void write_through(std::ofstream& output, const std::string& text, const std::filesystem::path& path) {
  output << text;
  output.flush();
  if (!output) throw std::runtime_error("failed while writing " + path.string());
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL OutputFolder::OutputFolder(std::filesystem::path directory, RunDescription run, OpenMode mode)
    : directory_(std::move(directory)), run_(std::move(run)) {
  std::error_code error;
  const bool holds_run = std::filesystem::exists(records_path(), error) || std::filesystem::exists(directory_ / summary_file_name, error);
  if (mode == OpenMode::create && holds_run) {
    throw FolderInUse(directory_.string() + " holds the results of an earlier run; pass --resume to finish it, " +
                      "--overwrite to replace it, or another --out");
  }
  const bool earlier_run = mode == OpenMode::resume && std::filesystem::exists(records_path(), error);
  if (earlier_run) load_earlier_run();
  std::filesystem::create_directories(directory_, error);
  if (error || !std::filesystem::is_directory(directory_, error)) {
    throw std::runtime_error("cannot create output folder " + directory_.string() + (error ? ": " + error.message() : std::string()));
  }
  if (!earlier_run) std::filesystem::remove(directory_ / summary_file_name, error);
  rewrite_files();
  records_ = detail::open_for_writing(records_path(), std::ios::app);
  telemetry_ = detail::open_for_writing(telemetry_path(), std::ios::app);
  events_ = detail::open_for_writing(events_path(), std::ios::app);
  wall_times_ = detail::open_for_writing(wall_times_path(), std::ios::app);
}

PARTRACE_DECL void OutputFolder::append(const Trace& trace) {
  detail::check_writable(trace);
  const std::string telemetry_rows = detail::telemetry_rows(trace);
  const std::string event_rows = detail::event_rows(trace);
  const std::string record = detail::trace_record(trace).dump(-1, ' ', false, detail::Json::error_handler_t::replace) + "\n";
  const std::lock_guard lock(mutex_);
  if (written_.contains({trace.group, trace.index})) {
    throw std::invalid_argument("group " + std::to_string(trace.group) + " particle " + std::to_string(trace.index) + " is in " +
                                directory_.string() + " already");
  }
  if (trace.telemetry.sample_count() > 0) adopt_channels(trace);
  detail::write_through(telemetry_, telemetry_rows, telemetry_path());
  detail::write_through(events_, event_rows, events_path());
  detail::write_through(records_, record, records_path());
  detail::write_through(wall_times_, detail::wall_time_row(trace), wall_times_path());
  written_.insert({trace.group, trace.index});
  if (trace.telemetry.sample_count() > 0) telemetry_rows_written_ = true;
}

PARTRACE_DECL FinishReport OutputFolder::finish(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                                                const PlotOptions& plots) {
  const std::lock_guard lock(mutex_);
  FinishReport report;
  report.summary = write_summary(directory_, summary_json(run_, traces, reports));
  report.plots = write_plots(directory_, traces, reports, plots);
  return report;
}

PARTRACE_DECL void OutputFolder::load_earlier_run() {
  LoadedRun earlier = load_run(directory_);
  if (const std::optional<std::string> difference = run_difference(earlier.run, run_)) {
    throw FolderInUse(directory_.string() + " holds another run (" + *difference +
                      "); resume it with the same options, --overwrite it, or write elsewhere");
  }
  resumed_ = std::move(earlier.traces);
  for (const Trace& trace : resumed_) {
    written_.insert({trace.group, trace.index});
    if (trace.telemetry.sample_count() > 0) telemetry_rows_written_ = true;
  }
  if (telemetry_rows_written_) channels_ = std::move(earlier.channels);
}

PARTRACE_DECL void OutputFolder::rewrite_files() {
  detail::replace_file(telemetry_path(), [&](std::ostream& output) {
    output << detail::telemetry_header(channels_);
    for (const Trace& trace : resumed_) output << detail::telemetry_rows(trace);
  });
  detail::replace_file(events_path(), [&](std::ostream& output) {
    output << detail::events_header << '\n';
    for (const Trace& trace : resumed_) output << detail::event_rows(trace);
  });
  detail::replace_file(wall_times_path(), [&](std::ostream& output) {
    output << detail::wall_times_header << '\n';
    for (const Trace& trace : resumed_) output << detail::wall_time_row(trace);
  });
  detail::replace_file(records_path(), [&](std::ostream& output) {
    output << detail::header_record(run_).dump(-1, ' ', false, detail::Json::error_handler_t::replace) << '\n';
    for (const Trace& trace : resumed_) {
      output << detail::trace_record(trace).dump(-1, ' ', false, detail::Json::error_handler_t::replace) << '\n';
    }
  });
}

PARTRACE_DECL void OutputFolder::adopt_channels(const Trace& trace) {
  if (telemetry_rows_written_) {
    if (trace.telemetry.channel_names != channels_) {
      throw std::invalid_argument("trace of group " + std::to_string(trace.group) + " particle " + std::to_string(trace.index) +
                                  " has other telemetry channels than the traces before it");
    }
    return;
  }
  channels_ = trace.telemetry.channel_names;
  telemetry_.close();
  telemetry_ = detail::open_for_writing(telemetry_path(), std::ios::trunc);
  detail::write_through(telemetry_, detail::telemetry_header(channels_), telemetry_path());
}

}  // namespace partrace::io
