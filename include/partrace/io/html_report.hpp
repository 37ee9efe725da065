#pragma once
/// \file
/// `write_html_report`: report.html, one self-contained page of an output folder that opens
/// offline in any browser — the summary of every group as tables, the folder's PNG plots inline,
/// the results of a `--search` when summary.json holds them, and a 3D replay of the traces whose
/// body poses are in poses.jsonl (three.js and its orbit controls inlined from Debian's
/// libjs-three), at most HtmlReportOptions::max_replayed_traces of them: the nominal ones, the
/// failures and the divergent ones first; the page says how many were left out. A folder without
/// poses, or a machine without three.js, gives the summary alone with a sentence saying why.
///
/// ```cpp
/// io::write_html_report(options.out, run, traces, analysis::analyse(traces));
/// ```

#include <partrace/compilation.hpp>
#include <partrace/io/pose_file.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace partrace::io {

inline constexpr const char* html_report_file_name = "report.html";  ///< the page, in the output folder

/// Where report.html takes three.js from.
struct HtmlReportOptions {
  /// The libjs-three folder: build/three.min.js and examples/js/controls/OrbitControls.js below
  /// it. CMake finds it when partrace is configured (PARTRACE_THREE_JS_DIR); empty: no replay.
#ifdef PARTRACE_THREE_JS_DIR
  std::filesystem::path three_js_directory = PARTRACE_THREE_JS_DIR;
#else
  std::filesystem::path three_js_directory;
#endif
  /// Traces the replay embeds at most (each group's first particle, the failures, the divergent
  /// ones, then the rest): a 20 s quadruped trace takes about 0.25 MB of the page.
  std::size_t max_replayed_traces = 48;
};

/// What write_html_report wrote.
struct HtmlReport {
  std::filesystem::path file;   ///< the page
  bool replay = false;          ///< true when it holds the 3D replay
  std::string why_no_replay;    ///< the sentence the page shows instead (empty with a replay)
  std::size_t replayed = 0;     ///< traces in the replay
  std::size_t left_out = 0;     ///< traces with poses in poses.jsonl beyond the cap, not in the replay
  std::uintmax_t bytes = 0;     ///< size of the page
};

namespace detail {

/// The whole file at `path`, if it can be read.
PARTRACE_DECL std::optional<std::string> read_whole_file(const std::filesystem::path& path);

/// `json` as text that can sit inside a <script> element: "</" never appears in it ("<\/" is the
/// same JSON string).
PARTRACE_DECL std::string script_safe(std::string_view json);

/// `text` with the characters HTML gives a meaning escaped.
PARTRACE_DECL std::string html_escaped(std::string_view text);

/// The report block of the page: run, group analyses, and per trace its outcome (and events when
/// it is replayed).
PARTRACE_DECL Json report_data(const RunDescription& run, const std::vector<Trace>& traces,
                               const std::vector<analysis::GroupReport>& reports, const std::set<PoseKey>& replayed,
                               const std::string& why_no_replay, const Json& searches);

/// The search results of `directory`/summary.json (added by add_search_results) by group id as
/// text: per group its failure-probability estimate without the samples, and its boundary points.
/// Empty when the file is missing or holds none; throws std::runtime_error naming a malformed file.
PARTRACE_DECL Json search_results(const std::filesystem::path& directory);

/// The traces of `traces` in the order the replay takes them under a cap: each group's first
/// particle (the nominal one), then the failures, then the divergent ones (a novel cluster's,
/// novel event's or outlier's particle, a cluster's representative), then the rest; within each
/// kind the groups take turns, each in index order.
PARTRACE_DECL std::vector<PoseKey> replay_priority(const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports);

/// The lines of poses.jsonl whose traces are among `traces` (a cut-off last line is dropped), at
/// most `cap` of them chosen by replay_priority; their keys go to `keys`, and the number of
/// replayable traces beyond the cap is returned in `left_out`.
PARTRACE_DECL std::vector<std::string> replayable_pose_lines(const std::filesystem::path& path, const std::vector<Trace>& traces,
                                                             const std::vector<analysis::GroupReport>& reports, std::size_t cap,
                                                             std::set<PoseKey>& keys, std::size_t& left_out);

/// <img> elements of the PNG plots in `directory`, by name.
PARTRACE_DECL std::string inline_plots(const std::filesystem::path& directory);

}  // namespace detail

/// Writes `directory`/report.html (through a temporary file) for the run `run`, its `traces` and
/// the `reports` of analysis::analyse on them, with the plots found in the folder and the poses
/// of poses.jsonl. Throws std::runtime_error naming a file it cannot write or a malformed
/// poses.jsonl.
PARTRACE_DECL HtmlReport write_html_report(const std::filesystem::path& directory, const RunDescription& run,
                                           const std::vector<Trace>& traces, const std::vector<analysis::GroupReport>& reports,
                                           const HtmlReportOptions& options = {});

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/html_report.ipp>
#endif
