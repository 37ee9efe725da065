#pragma once
/// \file
/// Definitions of partrace/io/summary.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/summary.hpp>

namespace partrace::io {
namespace detail {

PARTRACE_DECL Json number_or_null(double value) {
  if (std::isfinite(value)) return value;
  return nullptr;
}

PARTRACE_DECL Json named_numbers(const std::vector<NamedValue>& values) {
  Json object = Json::object();
  for (const NamedValue& value : values) object[value.name] = number_or_null(value.value);
  return object;
}

PARTRACE_DECL Json number_array(const std::vector<double>& values) {
  Json array = Json::array();
  for (double value : values) array.push_back(number_or_null(value));
  return array;
}

PARTRACE_DECL Json group_json(const analysis::GroupReport& report) {
  Json group;
  group["group"] = report.group;
  group["name"] = report.name;
  group["particles"] = report.particles;
  group["outcomes"] = Json{
      {"success", report.outcomes.success}, {"failure", report.outcomes.failure}, {"numerical_failure", report.outcomes.numerical_failure}};
  group["failure_kinds"] = Json::object();
  for (const auto& [kind, count] : report.failure_kinds) group["failure_kinds"][kind] = count;
  group["success_rate"] = report.success.rate ? number_or_null(*report.success.rate) : Json(nullptr);
  group["success_ci95"] = Json::array({report.success.ci95.low, report.success.ci95.high});
  const analysis::TimeToFailure& time = report.time_to_failure;
  group["time_to_failure"] =
      Json{{"mean", number_or_null(time.mean)},
           {"median", time.median ? number_or_null(*time.median) : Json(nullptr)},
           {"horizon", number_or_null(time.survival.horizon)},
           {"survival", Json{{"times", number_array(time.survival.times)}, {"survival", number_array(time.survival.survival)}}}};
  Json clusters = Json::array();
  for (const analysis::SequenceCluster& cluster : report.clusters) {
    clusters.push_back(Json{{"signature", cluster.signature},
                            {"count", cluster.size()},
                            {"particles", cluster.particles},
                            {"representative", cluster.representative},
                            {"novel", cluster.novel}});
  }
  group["sequence_clusters"] = std::move(clusters);
  Json events = Json::array();
  for (const analysis::NovelEvent& event : report.novel_events) {
    events.push_back(Json{{"particle", event.particle},
                          {"time", number_or_null(event.time)},
                          {"pair", event.pair},
                          {"kind", to_string(event.kind)},
                          {"location", number_array({event.location.x(), event.location.y(), event.location.z()})},
                          {"rarity", event.rarity}});
  }
  group["novel_events"] = std::move(events);
  Json outliers = Json::array();
  for (const analysis::OutcomeOutlier& outlier : report.outliers) {
    outliers.push_back(Json{{"particle", outlier.particle},
                            {"cluster", outlier.cluster},
                            {"metric", outlier.metric},
                            {"value", number_or_null(outlier.value)},
                            {"score", number_or_null(outlier.score)}});
  }
  group["outliers"] = std::move(outliers);
  Json sensitivity = Json::array();
  for (const analysis::ParameterSensitivity& entry : report.sensitivity) {
    sensitivity.push_back(Json{{"parameter", entry.parameter},
                               {"auc", entry.auc},
                               {"rank_biserial", entry.rank_biserial},
                               {"direction", to_string(entry.direction)},
                               {"failures", entry.failures},
                               {"successes", entry.successes}});
  }
  group["sensitivity"] = std::move(sensitivity);
  return group;
}

PARTRACE_DECL Json trace_summary_json(const Trace& trace) {
  return Json{{"index", trace.index},
              {"group", trace.group},
              {"params", named_numbers(trace.parameters)},
              {"outcome", to_string(trace.outcome)},
              {"outcome_detail", trace.outcome_detail},
              {"end_time", number_or_null(trace.end_time)},
              {"event_count", trace.events.size()},
              {"metrics", named_numbers(trace.metrics)},
              {"wall_time", trace.wall_time}};
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL std::optional<std::size_t> expected_particles(const RunDescription& run) {
  const detail::Json& configuration = run.configuration;
  if (!configuration.is_object() || !configuration.contains("groups") || !configuration["groups"].is_array()) {
    return std::nullopt;
  }
  std::size_t total = 0;
  for (const detail::Json& group : configuration["groups"]) {
    if (!group.is_object() || !group.contains("particles") || !group["particles"].is_number_integer() ||
        group["particles"].get<long long>() < 0) {
      return std::nullopt;
    }
    total += group["particles"].get<std::size_t>();
  }
  std::size_t shard_index = 0;
  std::size_t shard_count = 1;
  if (configuration.contains("shard")) {
    const detail::Json& shard = configuration["shard"];
    if (!shard.is_object() || !shard.contains("index") || !shard.contains("count") || !shard["index"].is_number_integer() ||
        !shard["count"].is_number_integer() || shard["index"].get<long long>() < 0) {
      return std::nullopt;
    }
    shard_index = shard["index"].get<std::size_t>();
    shard_count = shard["count"].get<std::size_t>();
    if (shard_count == 0 || shard_index >= shard_count) return std::nullopt;
  }
  return total / shard_count + (shard_index < total % shard_count ? 1 : 0);
}

PARTRACE_DECL nlohmann::ordered_json summary_json(const RunDescription& run, const std::vector<Trace>& traces,
                                                  const std::vector<analysis::GroupReport>& reports) {
  detail::Json summary;
  summary["partrace_version"] = version_text();
  summary["experiment"] = run.experiment;
  summary["configuration"] = run.configuration;
  summary["seed"] = run.seed;
  if (const std::optional<std::size_t> expected = expected_particles(run)) {
    const std::size_t missing = *expected > traces.size() ? *expected - traces.size() : 0;
    summary["complete"] = missing == 0;
    summary["missing_particles"] = missing;
  }
  detail::Json groups = detail::Json::array();
  for (const analysis::GroupReport& report : reports) groups.push_back(detail::group_json(report));
  summary["groups"] = std::move(groups);
  detail::Json entries = detail::Json::array();
  for (const Trace& trace : traces) entries.push_back(detail::trace_summary_json(trace));
  summary["traces"] = std::move(entries);
  return summary;
}

PARTRACE_DECL std::filesystem::path write_summary(const std::filesystem::path& directory, const nlohmann::ordered_json& summary) {
  const std::filesystem::path path = directory / summary_file_name;
  detail::replace_file(
      path, [&](std::ostream& output) { output << summary.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n'; });
  return path;
}

}  // namespace partrace::io
