#pragma once
/// \file
/// What a run's adaptive search adds to its output folder: per group in summary.json,
/// `failure_probability` and `boundaries`, and two plots, `search_convergence` (the estimate
/// against simulations spent) and `boundaries` (the boundary points over the scatter of the two
/// parameters that matter most there, with their normals).
///
/// Schema of the additions to a group of summary.json (see summary.hpp for the rest):
/// ```
/// "failure_probability": null | {"method": "subset"|"cross-entropy", "estimate": num, "cv": num|null,
///     "ci95": [low, high], "simulations": uint, "numerical_failures": uint, "thresholds": [num],
///     "convergence": [{"simulations": uint, "estimate": num}],
///     "failing": [{"index": uint, "margin": num|null, "params": {name: num}}]},
/// "boundaries": [{"point": {name: num}, "normal": {name: num}, "inside": str, "outside": str,
///     "index": uint, "evaluations": uint, "differing_events": [str]}]
/// ```
/// A normal is a unit vector in each parameter's standard deviations over the group, pointing from
/// the `inside` outcome to the `outside` one; a failing particle replays as
/// `particle.run(params, seed, index)`.

#include <partrace/compilation.hpp>
#include <partrace/io/summary.hpp>
#include <partrace/search/boundary_search.hpp>
#include <partrace/search/failure_probability.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::io {

/// A failing sample of an estimator with its true parameters.
struct FailingParticle {
  std::size_t index = 0;           ///< evaluation index (its noise streams)
  double margin = 0.0;             ///< its margin
  std::vector<NamedValue> params;  ///< its true parameters
};

/// The search results of one group.
struct GroupSearch {
  int group = 0;                                                   ///< group id
  std::optional<search::FailureProbability> failure_probability;  ///< from --search subset or cross-entropy
  std::vector<FailingParticle> failing;                            ///< the estimator's failing samples as particles
  std::vector<std::string> parameter_names;                        ///< names of the boundary coordinates
  std::vector<search::BoundaryPoint> boundaries;                   ///< from --search boundary
};

namespace detail {

PARTRACE_DECL Json named_vector(const std::vector<std::string>& names, const std::vector<double>& values);

}  // namespace detail

/// The summary.json additions of one group (schema in the file comment).
PARTRACE_DECL nlohmann::ordered_json search_json(const GroupSearch& search);

/// Adds `searches` to the groups of `directory`/summary.json (rewritten through a temporary file).
/// Throws std::runtime_error naming the file when it cannot be read or written.
PARTRACE_DECL void add_search_results(const std::filesystem::path& directory, const std::vector<GroupSearch>& searches);

/// Writes the `search_convergence` and `boundaries` plots for `searches` (over the parameter
/// scatter of `traces`) and renders them when `render`; returns the names of the scripts written.
PARTRACE_DECL std::vector<std::string> write_search_plots(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                                          const std::vector<GroupSearch>& searches, bool render);

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/search_output.ipp>
#endif
