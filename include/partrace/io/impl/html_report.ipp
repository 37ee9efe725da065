#pragma once
/// \file
/// Definitions of partrace/io/html_report.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/html_report.hpp>

#include <partrace/analysis/group_report.hpp>
#include <partrace/io/detail/atomic_file.hpp>
#include <partrace/io/detail/base64.hpp>
#include <partrace/io/detail/html_report_page.hpp>
#include <partrace/io/detail/line_reader.hpp>
#include <partrace/io/folder_format.hpp>
#include <partrace/io/summary.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <system_error>
#include <tuple>

namespace partrace::io {
namespace detail {

PARTRACE_DECL std::optional<std::string> read_whole_file(const std::filesystem::path& path) {
  std::ifstream input(path, std::ios::binary);
  if (!input) return std::nullopt;
  std::string text((std::istreambuf_iterator<char>(input)), std::istreambuf_iterator<char>());
  if (input.bad()) return std::nullopt;
  return text;
}

PARTRACE_DECL std::string script_safe(std::string_view json) {
  std::string safe;
  safe.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    safe += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') safe += '\\';
  }
  return safe;
}

PARTRACE_DECL std::string html_escaped(std::string_view text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

PARTRACE_DECL Json report_data(const RunDescription& run, const std::vector<Trace>& traces,
                               const std::vector<analysis::GroupReport>& reports, const std::set<PoseKey>& replayed,
                               const std::string& why_no_replay, const Json& searches) {
  Json data;
  data["experiment"] = run.experiment;
  data["seed"] = run.seed;
  data["partrace_version"] = version_text();
  data["replay"] = why_no_replay.empty();
  data["why_no_replay"] = why_no_replay;
  Json groups = Json::array();
  for (const analysis::GroupReport& report : reports) {
    Json group = group_json(report);
    if (searches.contains(std::to_string(report.group))) group["search"] = searches.at(std::to_string(report.group));
    groups.push_back(std::move(group));
  }
  data["groups"] = std::move(groups);
  Json entries = Json::array();
  for (const Trace& trace : traces) {
    Json entry{{"index", trace.index},
               {"group", trace.group},
               {"group_name", trace.group_name},
               {"outcome", to_string(trace.outcome)},
               {"outcome_detail", trace.outcome_detail},
               {"end_time", number_or_null(trace.end_time)}};
    if (replayed.contains({trace.group, trace.index})) {
      Json events = Json::array();
      for (const TraceEvent& event : trace.events) {
        events.push_back(Json::array({number_or_null(event.time), to_string(event.kind), event.pair(), event.body_a + "/" + event.body_b}));
      }
      entry["events"] = std::move(events);
    }
    entries.push_back(std::move(entry));
  }
  data["traces"] = std::move(entries);
  return data;
}

PARTRACE_DECL Json search_results(const std::filesystem::path& directory) {
  Json results = Json::object();
  const std::optional<std::string> text = read_whole_file(directory / summary_file_name);
  if (!text) return results;
  try {
    const Json summary = Json::parse(*text);
    if (!summary.contains("groups")) return results;
    for (const Json& group : summary.at("groups")) {
      const bool estimated = group.contains("failure_probability") && !group.at("failure_probability").is_null();
      const bool bounded = group.contains("boundaries") && !group.at("boundaries").empty();
      if (!estimated && !bounded) continue;
      Json search = Json::object();
      if (estimated) {
        Json estimate = group.at("failure_probability");
        for (const char* bulky : {"failing", "convergence", "thresholds"}) estimate.erase(bulky);
        search["failure_probability"] = std::move(estimate);
      }
      search["boundaries"] = bounded ? group.at("boundaries") : Json::array();
      results[std::to_string(group.at("group").get<int>())] = std::move(search);
    }
  } catch (const std::exception& problem) {
    throw std::runtime_error((directory / summary_file_name).string() + ": malformed summary: " + problem.what());
  }
  return results;
}

PARTRACE_DECL std::vector<PoseKey> replay_priority(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports) {
  const std::set<PoseKey> divergent = divergent_traces(reports);
  std::map<int, std::size_t> first_of_group;
  for (const Trace& trace : traces) {
    const auto [place, added] = first_of_group.try_emplace(trace.group, trace.index);
    if (!added) place->second = std::min(place->second, trace.index);
  }
  // (kind, turn within its group and kind, group, index)
  std::vector<std::tuple<int, std::size_t, int, std::size_t>> order;
  for (const Trace& trace : traces) {
    const PoseKey id{trace.group, trace.index};
    const int kind = first_of_group.at(trace.group) == trace.index ? 0
                     : trace.outcome != Outcome::success           ? 1
                     : divergent.contains(id)                      ? 2
                                                                   : 3;
    order.emplace_back(kind, 0, trace.group, trace.index);
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<2>(a), std::get<0>(a), std::get<3>(a)) < std::tie(std::get<2>(b), std::get<0>(b), std::get<3>(b));
  });
  for (std::size_t i = 1; i < order.size(); ++i) {
    const bool same = std::get<2>(order[i]) == std::get<2>(order[i - 1]) && std::get<0>(order[i]) == std::get<0>(order[i - 1]);
    if (same) std::get<1>(order[i]) = std::get<1>(order[i - 1]) + 1;
  }
  std::sort(order.begin(), order.end());
  std::vector<PoseKey> keys;
  for (const auto& [kind, turn, group, index] : order) keys.emplace_back(group, index);
  return keys;
}

PARTRACE_DECL std::vector<std::string> replayable_pose_lines(const std::filesystem::path& path, const std::vector<Trace>& traces,
                                                             const std::vector<analysis::GroupReport>& reports, std::size_t cap,
                                                             std::set<PoseKey>& keys, std::size_t& left_out) {
  std::set<PoseKey> recorded;
  {
    LineReader reader(path);
    std::string line;
    while (reader.next(line) && reader.finished()) recorded.insert(pose_line_key(line));
  }
  left_out = 0;
  for (const PoseKey& id : replay_priority(traces, reports)) {
    if (!recorded.contains(id) || keys.contains(id)) continue;
    if (keys.size() < cap) {
      keys.insert(id);
    } else {
      ++left_out;
    }
  }
  std::vector<std::string> lines;
  std::set<PoseKey> taken;
  LineReader reader(path);
  std::string line;
  while (reader.next(line) && reader.finished()) {
    const PoseKey id = pose_line_key(line);
    if (keys.contains(id) && taken.insert(id).second) lines.push_back(std::move(line));
  }
  return lines;
}

PARTRACE_DECL std::string inline_plots(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> images;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.path().extension() == ".png") images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end());
  std::string html;
  for (const std::filesystem::path& image : images) {
    const std::optional<std::string> bytes = read_whole_file(image);
    if (!bytes) continue;
    const std::string name = html_escaped(image.filename().string());
    html += "<img alt=\"" + name + "\" title=\"" + name + "\" src=\"data:image/png;base64," +
            bytes_to_base64({reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size()}) + "\">\n";
  }
  return html;
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL HtmlReport write_html_report(const std::filesystem::path& directory, const RunDescription& run,
                                           const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                                           const HtmlReportOptions& options) {
  HtmlReport written;
  written.file = directory / html_report_file_name;
  const std::filesystem::path poses_path = directory / poses_file_name;
  const std::filesystem::path three_path = options.three_js_directory / "build" / "three.min.js";
  const std::filesystem::path controls_path = options.three_js_directory / "examples" / "js" / "controls" / "OrbitControls.js";
  std::error_code error;
  std::optional<std::string> three;
  std::optional<std::string> controls;
  if (!options.three_js_directory.empty()) {
    three = detail::read_whole_file(three_path);
    controls = detail::read_whole_file(controls_path);
  }
  std::set<PoseKey> replayed;
  std::vector<std::string> pose_lines;
  if (!std::filesystem::exists(poses_path, error)) {
    written.why_no_replay = std::string("This folder has no ") + poses_file_name +
                            " (it was written before partrace recorded body poses, or with --poses none), so there is "
                            "no 3D replay.";
  } else if (!three || !controls) {
    written.why_no_replay = "three.js (Debian's libjs-three) was not found at " +
                            (options.three_js_directory.empty() ? std::string("configure time") : options.three_js_directory.string()) +
                            " when this report was written, so there is no 3D replay; install it and rerun "
                            "partrace_report on this folder.";
  } else {
    try {
      pose_lines = detail::replayable_pose_lines(poses_path, traces, reports, options.max_replayed_traces, replayed, written.left_out);
    } catch (const std::exception& problem) {
      throw std::runtime_error(poses_path.string() + ": malformed pose record: " + problem.what());
    }
    if (pose_lines.empty()) {
      written.why_no_replay =
          std::string("No trace of this folder kept its body poses in ") + poses_file_name + ", so there is no 3D replay.";
    }
  }
  written.replay = written.why_no_replay.empty();
  written.replayed = replayed.size();
  std::string replay_note = written.why_no_replay;
  if (written.replay && written.left_out > 0) {
    replay_note = "This replay holds " + std::to_string(written.replayed) + " of the " +
                  std::to_string(written.replayed + written.left_out) + " traces whose poses are in " + poses_file_name + " (at most " +
                  std::to_string(options.max_replayed_traces) + ": the nominal, failing and divergent ones first); " +
                  std::to_string(written.left_out) + " were left out.";
  }
  detail::Json data = detail::report_data(run, traces, reports, replayed, written.why_no_replay, detail::search_results(directory));
  data["replay_left_out"] = written.left_out;
  const std::string title = detail::html_escaped("partrace report: " + run.experiment);
  detail::replace_file(written.file, [&](std::ostream& page) {
    page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << title << "</title>\n<style>"
         << detail::html_report_style << "</style>\n</head>\n<body>\n<header><h1>" << title << " (seed " << run.seed << ", partrace "
         << version_text() << ")</h1></header>\n<main>\n"
         << "<h2>Replay</h2>\n<p id=\"replay-note\"" << (replay_note.empty() ? "" : " class=\"note\"") << ">"
         << detail::html_escaped(replay_note) << "</p>\n";
    if (written.replay) {
      page << "<div id=\"replay\"><div id=\"viewer\"><div id=\"scene\"></div>\n<div id=\"controls\"><button id=\"play\">play</button>"
              "<input id=\"time-slider\" type=\"range\" min=\"0\" value=\"0\"><span id=\"time-label\">0 s</span>"
              "<label>speed <select id=\"speed\"><option>0.1</option><option>0.25</option><option>0.5</option>"
              "<option selected>1</option><option>2</option><option>4</option></select></label>"
              "<label><input id=\"follow\" type=\"checkbox\" checked> follow</label></div>\n"
              "<div id=\"timeline\"></div>\n<small>Nominal particle solid, others ghosted, failures red. The timeline marks "
              "the selected particle's contact events (green begin, grey end, orange slip, blue stick); hover to name one, "
              "click to go there. Click a row to select it, tick to overlay.</small></div>\n"
              "<div id=\"particles\"></div></div>\n<div id=\"tooltip\"></div>\n";
    }
    page << "<h2>Summary</h2>\n<div id=\"summary\"></div>\n<h2>Plots</h2>\n<div class=\"plots\">" << detail::inline_plots(directory)
         << "</div>\n<pre id=\"partrace-status\"></pre>\n"
         << "<script type=\"application/json\" id=\"partrace-report\">"
         << detail::script_safe(data.dump(-1, ' ', false, detail::Json::error_handler_t::replace)) << "</script>\n";
    if (written.replay) {
      page << "<script type=\"application/json\" id=\"partrace-poses\">[";
      for (std::size_t i = 0; i < pose_lines.size(); ++i) page << (i ? ",\n" : "") << detail::script_safe(pose_lines[i]);
      page << "]</script>\n<script>" << *three << "</script>\n<script>" << *controls << "</script>\n";
    }
    page << "<script>" << detail::html_report_script << "</script>\n</body>\n</html>\n";
  });
  written.bytes = std::filesystem::file_size(written.file, error);
  return written;
}

}  // namespace partrace::io
