#pragma once
/// \file
/// `summary.json`: the run, the analysis of every group and one line of facts per trace, as one
/// JSON document.
///
/// Schema (times in seconds; a number that is not finite, or does not exist, is `null`):
/// ```
/// { "partrace_version": "0.1.0", "experiment": str, "configuration": {...}, "seed": uint,
///   "complete": bool, "missing_particles": uint,  // when the configuration lists its groups
///   "groups": [ { "group": int, "name": str, "particles": uint,
///       "outcomes": {"success": uint, "failure": uint, "numerical_failure": uint},
///       "failure_kinds": {kind: uint},      // task failures by outcome_detail before its first ": "
///       "success_rate": num|null,            // successes / (successes + failures)
///       "success_ci95": [low, high],         // Wilson score interval
///       "time_to_failure": {"mean": num, "median": num|null, "horizon": num,
///                           "survival": {"times": [num], "survival": [num]}},
///       "sequence_clusters": [{"signature": str, "count": uint, "particles": [uint],
///                              "representative": uint, "novel": bool}],
///       "novel_events": [{"particle": uint, "time": num, "pair": str, "kind": str,
///                         "location": [x, y, z], "rarity": num}],
///       "outliers": [{"particle": uint, "cluster": uint, "metric": str, "value": num, "score": num}],
///       "sensitivity": [{"parameter": str, "auc": num, "rank_biserial": num, "direction": str,
///                        "failures": uint, "successes": uint}] } ],
///   "traces": [ { "index": uint, "group": int, "params": {name: num}, "outcome": str,
///                 "outcome_detail": str, "end_time": num, "event_count": uint,
///                 "metrics": {name: num} } ] }
/// ```
/// `mean` is the restricted mean time to failure up to `horizon` (successes censored at their end);
/// `median` is null when fewer than half the group is seen to fail. An outlier's `cluster` is the
/// position of its cluster in `sequence_clusters`. A run with `--search` adds `failure_probability`
/// and `boundaries` to each group (schema in io/search_output.hpp).

#include <partrace/compilation.hpp>
#include <partrace/analysis/group_report.hpp>
#include <partrace/io/detail/atomic_file.hpp>
#include <partrace/io/folder_format.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <vector>

namespace partrace::io {

namespace detail {

/// `value` as a JSON number, or null when it is not finite (JSON has no NaN or infinity).
PARTRACE_DECL Json number_or_null(double value);

/// Named values as a JSON object of numbers (or nulls).
PARTRACE_DECL Json named_numbers(const std::vector<NamedValue>& values);

/// Numbers as a JSON array (nulls for non-finite ones).
PARTRACE_DECL Json number_array(const std::vector<double>& values);

/// The "groups" entry of one group report.
PARTRACE_DECL Json group_json(const analysis::GroupReport& report);

/// The "traces" entry of one trace.
PARTRACE_DECL Json trace_summary_json(const Trace& trace);

}  // namespace detail

/// How many particles the run `run` owes its folder: the particles of the groups its
/// configuration lists (`groups`: [{name, particles}]) that its shard (`shard`: {index, count},
/// the whole run when absent) runs; nothing when the configuration does not say.
PARTRACE_DECL std::optional<std::size_t> expected_particles(const RunDescription& run);

/// The summary document of a run (schema in this file's comment).
PARTRACE_DECL nlohmann::ordered_json summary_json(const RunDescription& run, const std::vector<Trace>& traces,
                                                  const std::vector<analysis::GroupReport>& reports);

/// Writes `summary` to `directory`/summary.json through a temporary file and a rename, so a
/// failure never leaves a partial summary over a good one. Throws std::runtime_error naming the
/// file when it cannot be written.
PARTRACE_DECL std::filesystem::path write_summary(const std::filesystem::path& directory,
                                                  const nlohmann::ordered_json& summary);

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/summary.ipp>
#endif
