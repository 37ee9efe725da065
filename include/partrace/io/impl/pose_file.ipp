#pragma once
/// \file
/// Definitions of partrace/io/pose_file.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/pose_file.hpp>

namespace partrace::io {
namespace detail {

PARTRACE_DECL PoseKey pose_line_key(const std::string& line) {
  const Json key = Json::parse(line.substr(0, line.find(",\"bodies\"")) + "}");
  return {key.at("group").get<int>(), key.at("index").get<std::size_t>()};
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL std::set<PoseKey> divergent_traces(const std::vector<analysis::GroupReport>& reports) {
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

PARTRACE_DECL std::set<PoseKey> pose_selection(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                                               PoseRecording recording, std::size_t sample_per_group) {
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

PARTRACE_DECL PoseFile::PoseFile(std::filesystem::path directory, PoseRecording recording, const std::vector<Trace>& resumed)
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

PARTRACE_DECL void PoseFile::append(const Trace& trace) {
  if (recording_ == PoseRecording::none || trace.poses.empty()) return;
  const std::string line = detail::pose_record(trace).dump(-1, ' ', false, detail::Json::error_handler_t::replace) + "\n";
  const std::lock_guard lock(mutex_);
  output_ << line;
  output_.flush();
  if (!output_) throw std::runtime_error("failed while writing " + path_.string());
}

PARTRACE_DECL void PoseFile::keep(const std::set<PoseKey>& selected) {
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

}  // namespace partrace::io
