#pragma once
/// \file
/// Definitions of partrace/io/search_output.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/search_output.hpp>

#include <partrace/io/detail/atomic_file.hpp>
#include <partrace/io/detail/exact_numbers.hpp>
#include <partrace/io/folder_format.hpp>
#include <partrace/io/gnuplot.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace partrace::io {
namespace detail {

PARTRACE_DECL Json named_vector(const std::vector<std::string>& names, const std::vector<double>& values) {
  Json object = Json::object();
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) object[names[i]] = number_or_null(values[i]);
  return object;
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL nlohmann::ordered_json search_json(const GroupSearch& search) {
  detail::Json additions = detail::Json::object();
  if (search.failure_probability) {
    const search::FailureProbability& estimate = *search.failure_probability;
    detail::Json convergence = detail::Json::array();
    for (const search::ConvergencePoint& point : estimate.convergence) {
      convergence.push_back({{"simulations", point.simulations}, {"estimate", detail::number_or_null(point.estimate)}});
    }
    detail::Json failing = detail::Json::array();
    for (const FailingParticle& particle : search.failing) {
      failing.push_back({{"index", particle.index},
                         {"margin", detail::number_or_null(particle.margin)},
                         {"params", detail::named_numbers(particle.params)}});
    }
    additions["failure_probability"] = {{"method", estimate.method},
                                        {"estimate", detail::number_or_null(estimate.estimate)},
                                        {"cv", detail::number_or_null(estimate.cv)},
                                        {"ci95", detail::number_array({estimate.ci95.low, estimate.ci95.high})},
                                        {"simulations", estimate.simulations},
                                        {"numerical_failures", estimate.numerical_failures},
                                        {"thresholds", detail::number_array(estimate.thresholds)},
                                        {"convergence", std::move(convergence)},
                                        {"failing", std::move(failing)}};
  } else {
    additions["failure_probability"] = nullptr;
  }
  {
    detail::Json boundaries = detail::Json::array();
    for (const search::BoundaryPoint& boundary : search.boundaries) {
      boundaries.push_back({{"point", detail::named_vector(search.parameter_names, boundary.point)},
                            {"normal", detail::named_vector(search.parameter_names, boundary.normal)},
                            {"inside", boundary.inside_label},
                            {"outside", boundary.outside_label},
                            {"index", boundary.index},
                            {"evaluations", boundary.evaluations},
                            {"differing_events", boundary.differing_events}});
    }
    additions["boundaries"] = std::move(boundaries);
  }
  return additions;
}

PARTRACE_DECL void add_search_results(const std::filesystem::path& directory, const std::vector<GroupSearch>& searches) {
  const std::filesystem::path path = directory / summary_file_name;
  std::ifstream input(path);
  if (!input) throw std::runtime_error("cannot read " + path.string());
  detail::Json summary = detail::Json::parse(input);
  for (const GroupSearch& search : searches) {
    const detail::Json additions = search_json(search);
    for (detail::Json& group : summary["groups"]) {
      if (group["group"].get<int>() != search.group) continue;
      for (const auto& [key, value] : additions.items()) group[key] = value;
    }
  }
  write_summary(directory, summary);
}

PARTRACE_DECL std::vector<std::string> write_search_plots(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                                          const std::vector<GroupSearch>& searches, bool render) {
  std::vector<std::string> scripts;
  std::string data;
  std::string plot;
  std::size_t block = 0;
  for (const GroupSearch& search : searches) {
    if (!search.failure_probability || search.failure_probability->convergence.empty()) continue;
    data += "# group " + std::to_string(search.group) + ": simulations estimate\n";
    for (const search::ConvergencePoint& point : search.failure_probability->convergence) {
      if (point.estimate > 0.0) data += std::to_string(point.simulations) + " " + detail::exact_text(point.estimate) + "\n";
    }
    data += "\n\n";
    plot += std::string(block > 0 ? ", \\\n     " : "") + "'search_convergence.dat' index " + std::to_string(block) +
            " using 1:2 with linespoints lw 2 title " +
            gnuplot_quoted("group " + std::to_string(search.group) + " (" + search.failure_probability->method + ")");
    ++block;
  }
  if (block > 0) {
    std::string script =
        gnuplot_preamble("search_convergence", "failure probability estimate against simulations", "simulations", "P(margin < 0)");
    script += "set logscale y\n";
    detail::replace_file(directory / "search_convergence.dat", [&](std::ostream& output) { output << data; });
    detail::replace_file(directory / "search_convergence.gp", [&](std::ostream& output) { output << script << "plot " << plot << "\n"; });
    scripts.push_back("search_convergence");
  }
  // The boundary plot: the two coordinates with the largest mean |normal| component.
  for (const GroupSearch& search : searches) {
    if (search.boundaries.empty() || search.parameter_names.size() < 2) continue;
    std::vector<double> weight(search.parameter_names.size(), 0.0);
    for (const search::BoundaryPoint& boundary : search.boundaries) {
      for (std::size_t i = 0; i < boundary.normal.size(); ++i) weight[i] += std::abs(boundary.normal[i]);
    }
    std::vector<std::size_t> order(weight.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
    const std::size_t x = order[0];
    const std::size_t y = order[1];
    std::string points = "# traces of group " + std::to_string(search.group) + ": x y failed\n";
    for (const Trace& trace : traces) {
      if (trace.group != search.group || trace.parameters.size() != search.parameter_names.size()) continue;
      points += detail::exact_text(trace.parameters[x].value) + " " + detail::exact_text(trace.parameters[y].value) + " " +
                (trace.outcome == Outcome::success ? "0" : "1") + "\n";
    }
    points += "\n\n# boundary points: x y dx dy (normal, scaled to a tenth of the axis spans)\n";
    for (const search::BoundaryPoint& boundary : search.boundaries) {
      const double dx = boundary.normal.empty() ? 0.0 : boundary.normal[x];
      const double dy = boundary.normal.empty() ? 0.0 : boundary.normal[y];
      points += detail::exact_text(boundary.point[x]) + " " + detail::exact_text(boundary.point[y]) + " " + detail::exact_text(dx) + " " +
                detail::exact_text(dy) + "\n";
    }
    const std::string name = "boundaries_group_" + std::to_string(search.group);
    std::string script = gnuplot_preamble(name, "boundary points over the particles of group " + std::to_string(search.group),
                                          search.parameter_names[x], search.parameter_names[y]);
    script += "stats '" + name +
              ".dat' index 0 using 1:2 nooutput\nsx = (STATS_max_x - STATS_min_x) / 10.0\nsy = (STATS_max_y - STATS_min_y) / 10.0\n";
    script += "plot '" + name + ".dat' index 0 using 1:($3 == 0 ? $2 : 1/0) with points pt 7 ps 0.6 lc 2 title 'success', \\\n     '" +
              name + ".dat' index 0 using 1:($3 == 1 ? $2 : 1/0) with points pt 7 ps 0.6 lc 7 title 'failure', \\\n     '" + name +
              ".dat' index 1 using 1:2 with points pt 5 ps 1.5 lc 8 title 'boundary point', \\\n     '" + name +
              ".dat' index 1 using 1:2:($3 * sx):($4 * sy) with vectors lw 2 lc 8 title 'normal (toward outside)'\n";
    detail::replace_file(directory / (name + ".dat"), [&](std::ostream& output) { output << points; });
    detail::replace_file(directory / (name + ".gp"), [&](std::ostream& output) { output << script; });
    scripts.push_back(name);
  }
  if (render && !scripts.empty()) render_plots(directory, scripts);
  return scripts;
}

}  // namespace partrace::io
