#pragma once
/// \file
/// The standard plots of a run, each as a gnuplot script (`NAME.gp`) beside its data
/// (`NAME.dat`) in the output folder, rendered to `NAME.png` when gnuplot is available:
///
/// - `telemetry_fan`: one chosen channel over time, one line per particle, a colour per group,
///   failures circled (and numerical failures crossed) at their last sample;
/// - `survival`: the Kaplan-Meier time-to-failure curve of each group;
/// - `failure_times`: a histogram of the times of task failures (falls...), one bar set per group;
/// - `event_raster`: every `begin` event, time against trace, a colour per shape pair;
/// - `sequence_clusters`: the size of each contact-sequence cluster, novel ones highlighted;
/// - `sensitivity`: the rank-biserial correlation of each parameter with failure;
/// - `heat_map` (grid designs, when asked for): a value per cell of two parameters;
/// - `time_to_failure_sweep` (groups that sweep a setting, when asked for): each group's restricted
///   mean time to failure against its setting, with every failure's time.

#include <partrace/compilation.hpp>
#include <partrace/analysis/group_report.hpp>
#include <partrace/io/detail/atomic_file.hpp>
#include <partrace/io/detail/exact_numbers.hpp>
#include <partrace/io/gnuplot.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace partrace::io {

/// A heat map over two sampled parameters, e.g. the paper's upright time over (x_cm, m1).
struct HeatMapPlot {
  std::string x_parameter;                   ///< Trace::parameters name on the x axis
  std::string y_parameter;                   ///< Trace::parameters name on the y axis
  std::string value_label = "end time (s)";  ///< what the colour shows, with its unit
  /// The value of a trace; empty means Trace::end_time (s). Traces sharing a cell are averaged.
  std::function<double(const Trace&)> value;
};

/// Groups that sweep one setting, e.g. the paper's mean time to fall against the gait period.
struct GroupSweepPlot {
  std::string setting;         ///< the swept setting with its unit, e.g. "gait period (s)"
  std::vector<double> values;  ///< its value in each group, in group order (Trace::group 0, 1, ...)
};

/// Which plots to draw and how.
struct PlotOptions {
  std::string telemetry_channel = {};                  ///< channel of the telemetry fan; empty: the first channel
  std::optional<HeatMapPlot> heat_map = std::nullopt;  ///< drawn only when given
  std::optional<GroupSweepPlot> group_sweep = std::nullopt;  ///< drawn only when given
  bool render = true;                                  ///< run gnuplot (when on the PATH) after writing the scripts
};

/// What write_plots wrote and render_plots made of it.
struct PlotReport {
  std::vector<std::string> scripts;  ///< plot names written (NAME.gp and its data)
  std::vector<std::string> skipped;  ///< one message per plot left out for want of data
  RenderReport rendering;            ///< empty when PlotOptions::render is false
};

namespace detail {

/// Writes `NAME.gp` with `script`.
PARTRACE_DECL void write_script(const std::filesystem::path& directory, const std::string& name, const std::string& script);

/// The telemetry fan of `channel`; false (nothing written) when no trace has samples of it.
PARTRACE_DECL bool write_telemetry_fan(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                       const std::vector<analysis::GroupReport>& reports, const std::string& channel);

/// The survival curves of every group.
PARTRACE_DECL void write_survival(const std::filesystem::path& directory, const std::vector<analysis::GroupReport>& reports);

/// The histogram of the end times of failed traces, `bins` equal bins from 0 to the latest
/// end time of any trace, a bar set per group; false when no trace failed its task.
PARTRACE_DECL bool write_failure_times(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                       const std::vector<analysis::GroupReport>& reports, int bins = 30);

/// The raster of `begin` events; false when there are none.
PARTRACE_DECL bool write_event_raster(const std::filesystem::path& directory, const std::vector<Trace>& traces);

/// Bars: one per cluster (label `c<k>`, prefixed by the group when there are several).
PARTRACE_DECL void write_cluster_sizes(const std::filesystem::path& directory,
                                       const std::vector<analysis::GroupReport>& reports);

/// Bars of rank-biserial correlation per parameter, a colour per group; false when no group has any.
PARTRACE_DECL bool write_sensitivity(const std::filesystem::path& directory,
                                     const std::vector<analysis::GroupReport>& reports);

/// Half the distance to the neighbouring values of each of `sorted` (distinct, ascending); the
/// ends mirror their one neighbour, a lone value gets 1/2.
PARTRACE_DECL std::map<double, double> half_widths(const std::vector<double>& sorted);

/// The heat map: a filled rectangle per cell of the (x, y) grid, coloured by the mean value of the
/// traces in it; false when no trace carries both parameters.
PARTRACE_DECL bool write_heat_map(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                  const HeatMapPlot& heat_map);

/// The time-to-failure sweep: per group with a value in `sweep`, the restricted mean time to
/// failure and, beside it, the time of each of its failures; false when no group has a value.
PARTRACE_DECL bool write_group_sweep(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                     const std::vector<analysis::GroupReport>& reports, const GroupSweepPlot& sweep);

}  // namespace detail

/// Writes the standard plots' scripts and data into `directory` and, when `options.render`,
/// renders them. Throws std::runtime_error naming a file it cannot write; rendering problems are
/// reported, never thrown.
PARTRACE_DECL PlotReport write_plots(const std::filesystem::path& directory, const std::vector<Trace>& traces,
                                     const std::vector<analysis::GroupReport>& reports, const PlotOptions& options = {});

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/plots.ipp>
#endif
