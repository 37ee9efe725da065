#pragma once
/// \file
/// Definitions of partrace/io/plots.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/plots.hpp>

namespace partrace::io {
namespace detail {

PARTRACE_DECL void write_script(const std::filesystem::path& directory, const std::string& name, const std::string& script) {
  replace_file(directory / (name + ".gp"), [&](std::ostream& output) { output << script; });
}

PARTRACE_DECL bool write_telemetry_fan(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                       const std::vector<analysis::GroupReport>& reports, const std::string& channel) {
  std::string lines;
  std::vector<std::string> plot_elements;
  std::string failures;
  std::string numerical_failures;
  std::size_t blocks = 0;
  for (const analysis::GroupReport& report : reports) {
    std::string block;
    for (const Trace& trace : traces) {
      if (trace.group != report.group) continue;
      const std::optional<std::size_t> column = trace.telemetry.channel(channel);
      if (!column || trace.telemetry.sample_count() == 0) continue;
      for (std::size_t sample = 0; sample < trace.telemetry.sample_count(); ++sample) {
        block += exact_text(trace.telemetry.times[sample]) + " " + exact_text(trace.telemetry.at(sample, *column)) + " " +
                 std::to_string(trace.index) + "\n";
      }
      block += "\n";
      const std::size_t last = trace.telemetry.sample_count() - 1;
      const std::string end_point = exact_text(trace.telemetry.times[last]) + " " + exact_text(trace.telemetry.at(last, *column)) + " " +
                                    std::to_string(trace.index) + "\n";
      if (trace.outcome == Outcome::failure) failures += end_point;
      if (trace.outcome == Outcome::numerical_failure) numerical_failures += end_point;
    }
    if (block.empty()) continue;
    lines += "# group " + std::to_string(report.group) + " " + report.name + ": time " + channel + " particle\n" + block + "\n";
    plot_elements.push_back("'telemetry_fan.dat' index " + std::to_string(blocks) + " using 1:2 with lines lc " +
                            std::to_string(blocks + 1) + " title " +
                            gnuplot_quoted(report.name.empty() ? "group " + std::to_string(report.group) : report.name));
    ++blocks;
  }
  if (blocks == 0) return false;
  std::string ends;
  std::size_t end_blocks = 0;
  for (const auto& [points, style] : {std::pair{&failures, "pt 6 ps 2 lc rgb 'black' title 'failure'"},
                                      std::pair{&numerical_failures, "pt 2 ps 2 lc rgb 'red' title 'numerical failure'"}}) {
    if (points->empty()) continue;
    ends += "# time " + channel + " particle\n" + *points + "\n\n";
    plot_elements.push_back("'telemetry_fan_ends.dat' index " + std::to_string(end_blocks++) + " using 1:2 with points " + style);
  }
  replace_file(directory / "telemetry_fan.dat", [&](std::ostream& output) { output << lines; });
  replace_file(directory / "telemetry_fan_ends.dat", [&](std::ostream& output) { output << ends; });
  std::string script = gnuplot_preamble("telemetry_fan", channel + " of every particle", "time (s)", channel);
  script += "plot ";
  for (std::size_t i = 0; i < plot_elements.size(); ++i) script += (i > 0 ? ", \\\n     " : "") + plot_elements[i];
  write_script(directory, "telemetry_fan", script + "\n");
  return true;
}

PARTRACE_DECL void write_survival(const std::filesystem::path& directory, const std::vector<analysis::GroupReport>& reports) {
  std::string data;
  std::string script = gnuplot_preamble("survival", "time to failure (Kaplan-Meier)", "time (s)", "fraction not failed");
  script += "set yrange [0:1.05]\nplot ";
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const analysis::SurvivalCurve& curve = reports[i].time_to_failure.survival;
    data += "# group " + std::to_string(reports[i].group) + " " + reports[i].name + ": time survival\n";
    for (std::size_t k = 0; k < curve.times.size(); ++k) data += exact_text(curve.times[k]) + " " + exact_text(curve.survival[k]) + "\n";
    data += exact_text(std::max(curve.horizon, curve.times.back())) + " " + exact_text(curve.survival.back()) + "\n\n\n";
    const std::string title = reports[i].name.empty() ? "group " + std::to_string(reports[i].group) : reports[i].name;
    script += std::string(i > 0 ? ", \\\n     " : "") + "'survival.dat' index " + std::to_string(i) + " using 1:2 with steps lw 2 lc " +
              std::to_string(i + 1) + " title " + gnuplot_quoted(title);
  }
  replace_file(directory / "survival.dat", [&](std::ostream& output) { output << data; });
  write_script(directory, "survival", script + "\n");
}

PARTRACE_DECL bool write_failure_times(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                       const std::vector<analysis::GroupReport>& reports, int bins) {
  double horizon = 0.0;
  bool any_failure = false;
  for (const Trace& trace : traces) {
    horizon = std::max(horizon, trace.end_time);
    any_failure = any_failure || trace.outcome == Outcome::failure;
  }
  if (!any_failure || !(horizon > 0.0)) return false;
  const double width = horizon / bins;
  std::map<int, std::vector<int>> counts;  // group -> failures per bin
  for (const analysis::GroupReport& report : reports) counts[report.group].assign(static_cast<std::size_t>(bins), 0);
  for (const Trace& trace : traces) {
    if (trace.outcome != Outcome::failure) continue;
    std::vector<int>& group = counts[trace.group];
    if (group.empty()) group.assign(static_cast<std::size_t>(bins), 0);
    const int bin = std::min(bins - 1, static_cast<int>(trace.end_time / width));
    ++group[static_cast<std::size_t>(bin)];
  }
  std::string data;
  std::string script = gnuplot_preamble("failure_times", "times of task failures", "time (s)", "failures per bin");
  const double bar = 0.8 * width / static_cast<double>(counts.size());
  script += "set style fill solid 0.8\nset boxwidth " + exact_text(bar) + " absolute\nset yrange [0:*]\nplot ";
  std::size_t block = 0;
  for (const auto& [group, per_bin] : counts) {
    std::string name = "group " + std::to_string(group);
    for (const analysis::GroupReport& report : reports)
      if (report.group == group && !report.name.empty()) name = report.name;
    data += "# " + name + ": bin centre, failures\n";
    const double shift = (static_cast<double>(block) - 0.5 * static_cast<double>(counts.size() - 1)) * bar;
    for (int k = 0; k < bins; ++k)
      data += exact_text((k + 0.5) * width + shift) + " " + std::to_string(per_bin[static_cast<std::size_t>(k)]) + "\n";
    data += "\n\n";
    script += std::string(block > 0 ? ", \\\n     " : "") + "'failure_times.dat' index " + std::to_string(block) +
              " using 1:2 with boxes lc " + std::to_string(block + 1) + " title " + gnuplot_quoted(name);
    ++block;
  }
  replace_file(directory / "failure_times.dat", [&](std::ostream& output) { output << data; });
  write_script(directory, "failure_times", script + "\n");
  return true;
}

PARTRACE_DECL bool write_event_raster(const std::filesystem::path& directory, const std::vector<Trace>& traces) {
  std::vector<const Trace*> rows;
  for (const Trace& trace : traces) rows.push_back(&trace);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Trace* a, const Trace* b) { return a->group != b->group ? a->group < b->group : a->index < b->index; });
  std::map<std::string, std::string> by_pair;
  for (std::size_t row = 0; row < rows.size(); ++row) {
    for (const TraceEvent& event : rows[row]->events) {
      if (event.kind != contact::ContactEventKind::begin) continue;
      by_pair[event.pair()] += exact_text(event.time) + " " + std::to_string(row) + " " + std::to_string(rows[row]->index) + " " +
                               std::to_string(rows[row]->group) + "\n";
    }
  }
  if (by_pair.empty()) return false;
  std::string data;
  std::string script = gnuplot_preamble("event_raster", "contacts beginning", "time (s)", "trace (by group, then particle)");
  script += "plot ";
  std::size_t block = 0;
  for (const auto& [pair, points] : by_pair) {
    data += "# " + pair + ": time row particle group\n" + points + "\n\n";
    script += std::string(block > 0 ? ", \\\n     " : "") + "'event_raster.dat' index " + std::to_string(block) +
              " using 1:2 with points pt 7 ps 0.6 lc " + std::to_string(block + 1) + " title " + gnuplot_quoted(pair);
    ++block;
  }
  replace_file(directory / "event_raster.dat", [&](std::ostream& output) { output << data; });
  write_script(directory, "event_raster", script + "\n");
  return true;
}

PARTRACE_DECL void write_cluster_sizes(const std::filesystem::path& directory, const std::vector<analysis::GroupReport>& reports) {
  std::string data = "# position count novel label signature\n";
  std::size_t position = 0;
  bool any_novel = false;
  bool any_common = false;
  for (const analysis::GroupReport& report : reports) {
    for (std::size_t k = 0; k < report.clusters.size(); ++k) {
      const analysis::SequenceCluster& cluster = report.clusters[k];
      std::string label;  // built by appending: GCC 12 warns falsely (-Wrestrict) on "g" + std::string
      if (reports.size() > 1) label.append("g").append(std::to_string(report.group)).append(":");
      label.append("c").append(std::to_string(k));
      data += std::to_string(position++) + " " + std::to_string(cluster.size()) + " " + (cluster.novel ? "1 " : "0 ") +
              gnuplot_data_string(label) + " " + gnuplot_data_string(cluster.signature) + "\n";
      (cluster.novel ? any_novel : any_common) = true;
    }
  }
  std::string script =
      gnuplot_preamble("sequence_clusters", "contact-sequence clusters (signatures in sequence_clusters.dat)", "cluster", "traces");
  script +=
      "set style fill solid 0.8\nset boxwidth 0.8\nset xtics rotate by -45\nset yrange [0:*]\n"
      "set offsets 0.5, 0.5, graph 0.05, 0\nplot ";
  std::vector<std::string> elements;
  if (any_common) elements.push_back("'sequence_clusters.dat' using 1:($3 == 0 ? $2 : 1/0):xtic(4) with boxes lc 1 title 'common'");
  if (any_novel) elements.push_back("'sequence_clusters.dat' using 1:($3 == 1 ? $2 : 1/0):xtic(4) with boxes lc 7 title 'novel'");
  for (std::size_t i = 0; i < elements.size(); ++i) script += (i > 0 ? ", \\\n     " : "") + elements[i];
  replace_file(directory / "sequence_clusters.dat", [&](std::ostream& output) { output << data; });
  write_script(directory, "sequence_clusters", script + "\n");
}

PARTRACE_DECL bool write_sensitivity(const std::filesystem::path& directory, const std::vector<analysis::GroupReport>& reports) {
  std::string data;
  std::string script = gnuplot_preamble("sensitivity", "parameter sensitivity (+1: failures have larger values)", "parameter",
                                        "rank-biserial correlation with failure");
  script +=
      "set style fill solid 0.8\nset boxwidth 0.8\nset xtics rotate by -45\nset yrange [-1:1]\n"
      "set offsets 0.5, 0.5, 0, 0\nplot ";
  std::size_t position = 0;
  std::size_t block = 0;
  for (const analysis::GroupReport& report : reports) {
    if (report.sensitivity.empty()) continue;
    data += "# group " + std::to_string(report.group) + " " + report.name + ": position rank_biserial auc label\n";
    for (const analysis::ParameterSensitivity& entry : report.sensitivity) {
      data += std::to_string(position++) + " " + exact_text(entry.rank_biserial) + " " + exact_text(entry.auc) + " " +
              gnuplot_data_string(entry.parameter) + "\n";
    }
    data += "\n\n";
    const std::string title = report.name.empty() ? "group " + std::to_string(report.group) : report.name;
    script += std::string(block > 0 ? ", \\\n     " : "") + "'sensitivity.dat' index " + std::to_string(block) +
              " using 1:2:xtic(4) with boxes lc " + std::to_string(block + 1) + " title " + gnuplot_quoted(title);
    ++block;
  }
  if (block == 0) return false;
  replace_file(directory / "sensitivity.dat", [&](std::ostream& output) { output << data; });
  write_script(directory, "sensitivity", script + "\n");
  return true;
}

PARTRACE_DECL std::map<double, double> half_widths(const std::vector<double>& sorted) {
  std::map<double, double> widths;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double below = i > 0 ? sorted[i] - sorted[i - 1] : 0.0;
    const double above = i + 1 < sorted.size() ? sorted[i + 1] - sorted[i] : 0.0;
    const double gap = below > 0.0 && above > 0.0 ? std::min(below, above) : std::max(below, above);
    widths[sorted[i]] = gap > 0.0 ? 0.5 * gap : 0.5;
  }
  return widths;
}

PARTRACE_DECL bool write_heat_map(const std::filesystem::path& directory, const std::vector<Trace>& traces, const HeatMapPlot& heat_map) {
  std::map<std::pair<double, double>, std::pair<double, std::size_t>> cells;  // (x, y) -> (sum, count)
  for (const Trace& trace : traces) {
    const std::optional<double> x = trace.parameter(heat_map.x_parameter);
    const std::optional<double> y = trace.parameter(heat_map.y_parameter);
    const double value = heat_map.value ? heat_map.value(trace) : trace.end_time;
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y) || !std::isfinite(value)) continue;
    auto& cell = cells[{*x, *y}];
    cell.first += value;
    ++cell.second;
  }
  if (cells.empty()) return false;
  std::set<double> xs;
  std::set<double> ys;
  for (const auto& [where, sum] : cells) {
    xs.insert(where.first);
    ys.insert(where.second);
  }
  const auto x_widths = half_widths({xs.begin(), xs.end()});
  const auto y_widths = half_widths({ys.begin(), ys.end()});
  std::string data = "# " + heat_map.x_parameter + " " + heat_map.y_parameter + " half_width_x half_width_y mean_value traces\n";
  for (const auto& [where, sum] : cells) {
    data += exact_text(where.first) + " " + exact_text(where.second) + " " + exact_text(x_widths.at(where.first)) + " " +
            exact_text(y_widths.at(where.second)) + " " + exact_text(sum.first / static_cast<double>(sum.second)) + " " +
            std::to_string(sum.second) + "\n";
  }
  std::string script = gnuplot_preamble("heat_map", heat_map.value_label + " over " + heat_map.x_parameter + " and " + heat_map.y_parameter,
                                        heat_map.x_parameter, heat_map.y_parameter);
  script += "set cblabel " + gnuplot_quoted(heat_map.value_label) + "\nset palette rgbformulae 33,13,10\nunset key\n";
  script += "plot 'heat_map.dat' using 1:2:3:4:5 with boxxyerror fill solid 1.0 noborder lc palette\n";
  replace_file(directory / "heat_map.dat", [&](std::ostream& output) { output << data; });
  write_script(directory, "heat_map", script);
  return true;
}

PARTRACE_DECL bool write_group_sweep(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                     const std::vector<analysis::GroupReport>& reports, const GroupSweepPlot& sweep) {
  std::string means = "# " + sweep.setting + ", restricted mean time to failure (s), horizon (s), failures, traces, group\n";
  std::string failures = "# " + sweep.setting + ", time of failure (s), particle\n";
  bool any = false;
  for (const analysis::GroupReport& report : reports) {
    if (report.group < 0 || static_cast<std::size_t>(report.group) >= sweep.values.size()) continue;
    const double value = sweep.values[static_cast<std::size_t>(report.group)];
    means += exact_text(value) + " " + exact_text(report.time_to_failure.mean) + " " + exact_text(report.time_to_failure.survival.horizon) +
             " " + std::to_string(report.outcomes.failure) + " " + std::to_string(report.particles) + " " +
             gnuplot_data_string(report.name) + "\n";
    for (const Trace& trace : traces) {
      if (trace.group == report.group && trace.outcome == Outcome::failure)
        failures += exact_text(value) + " " + exact_text(trace.end_time) + " " + std::to_string(trace.index) + "\n";
    }
    any = true;
  }
  if (!any) return false;
  replace_file(directory / "time_to_failure_sweep.dat", [&](std::ostream& output) { output << means << "\n\n" << failures; });
  std::string script = gnuplot_preamble("time_to_failure_sweep", "time to failure against " + sweep.setting, sweep.setting, "time (s)");
  script += "set offsets graph 0.05, graph 0.05, graph 0.05, 0\nset yrange [0:*]\n";
  script +=
      "plot 'time_to_failure_sweep.dat' index 0 using 1:2 with linespoints lw 2 pt 7 ps 1.5 lc 1 "
      "title 'restricted mean time to failure', \\\n"
      "     '' index 0 using 1:3 with lines dt 2 lc rgb 'gray' title 'trace length', \\\n"
      "     '' index 1 using 1:2 with points pt 6 ps 1 lc rgb 'black' title 'a failure'\n";
  write_script(directory, "time_to_failure_sweep", script);
  return true;
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL PlotReport write_plots(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                     const std::vector<analysis::GroupReport>& reports, const PlotOptions& options) {
  PlotReport report;
  std::string channel = options.telemetry_channel;
  if (channel.empty()) {
    for (const Trace& trace : traces) {
      if (!trace.telemetry.channel_names.empty()) {
        channel = trace.telemetry.channel_names.front();
        break;
      }
    }
  }
  if (!channel.empty() && detail::write_telemetry_fan(directory, traces, reports, channel)) {
    report.scripts.push_back("telemetry_fan");
  } else {
    report.skipped.push_back("telemetry_fan: no trace has samples of channel \"" + channel + "\"");
  }
  if (!reports.empty()) {
    detail::write_survival(directory, reports);
    report.scripts.push_back("survival");
    detail::write_cluster_sizes(directory, reports);
    report.scripts.push_back("sequence_clusters");
  }
  if (detail::write_failure_times(directory, traces, reports)) {
    report.scripts.push_back("failure_times");
  } else {
    report.skipped.push_back("failure_times: no trace failed its task");
  }
  if (detail::write_event_raster(directory, traces)) {
    report.scripts.push_back("event_raster");
  } else {
    report.skipped.push_back("event_raster: no contact began");
  }
  if (detail::write_sensitivity(directory, reports)) {
    report.scripts.push_back("sensitivity");
  } else {
    report.skipped.push_back("sensitivity: no group has both successes and failures with a varying parameter");
  }
  if (options.heat_map) {
    if (detail::write_heat_map(directory, traces, *options.heat_map)) {
      report.scripts.push_back("heat_map");
    } else {
      report.skipped.push_back("heat_map: no trace has both " + options.heat_map->x_parameter + " and " + options.heat_map->y_parameter);
    }
  }
  if (options.group_sweep) {
    if (detail::write_group_sweep(directory, traces, reports, *options.group_sweep)) {
      report.scripts.push_back("time_to_failure_sweep");
    } else {
      report.skipped.push_back("time_to_failure_sweep: no group has a value of " + options.group_sweep->setting);
    }
  }
  if (options.render) report.rendering = render_plots(directory, report.scripts);
  return report;
}

}  // namespace partrace::io
