#pragma once
/// \file
/// gnuplot scripts: the common preamble of partrace's plots, quoting, finding `gnuplot` on the
/// PATH and rendering a script to PNG. Rendering never throws: a machine without gnuplot, or a
/// script gnuplot rejects or a picture it leaves incomplete, is reported (and the shipped
/// binaries exit non-zero for the latter), and the script and its data stay for later.

#include <partrace/compilation.hpp>
#include <partrace/io/folder_format.hpp>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace partrace::io {

/// `text` as a gnuplot single-quoted string (single quotes doubled).
PARTRACE_DECL std::string gnuplot_quoted(std::string_view text);

/// `text` as a double-quoted string field of a gnuplot data file (which cannot escape a double
/// quote, so those become single quotes).
PARTRACE_DECL std::string gnuplot_data_string(std::string_view text);

/// The first lines of every script: a PNG terminal (pngcairo when this gnuplot has it, else png;
/// no enhanced text, so `RF_foot` is not a subscript), the output `name`.png, title and axis labels.
PARTRACE_DECL std::string gnuplot_preamble(std::string_view name, std::string_view title, std::string_view x_label,
                                           std::string_view y_label);

/// The `gnuplot` executable on the PATH, if there is one.
PARTRACE_DECL std::optional<std::filesystem::path> find_gnuplot();

/// What rendering the plots did.
struct RenderReport {
  bool gnuplot_found = false;         ///< whether `gnuplot` was on the PATH
  std::vector<std::string> rendered;  ///< PNG files written
  std::vector<std::string> failures;  ///< one message per script that did not render
};

namespace detail {

/// `text` quoted for the POSIX shell.
PARTRACE_DECL std::string shell_quoted(std::string_view text);

/// Whether `path` holds a whole PNG: the signature at the start and the IEND chunk at the end
/// (gnuplot exiting 0 is no proof: a full disk leaves a truncated file).
PARTRACE_DECL bool is_complete_png(const std::filesystem::path& path);

}  // namespace detail

/// Runs gnuplot on each script (names without `.gp`) in `directory`, which is where the scripts
/// find their data; gnuplot's messages go to `directory`/gnuplot.log. Never throws.
PARTRACE_DECL RenderReport render_plots(const std::filesystem::path& directory, const std::vector<std::string>& scripts);

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/gnuplot.ipp>
#endif
