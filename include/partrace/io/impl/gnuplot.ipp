#pragma once
/// \file
/// Definitions of partrace/io/gnuplot.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/gnuplot.hpp>

namespace partrace::io {

PARTRACE_DECL std::string gnuplot_quoted(std::string_view text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') quoted += '\'';
    quoted += c;
  }
  quoted += '\'';
  return quoted;
}

PARTRACE_DECL std::string gnuplot_data_string(std::string_view text) {
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? '\'' : c;
  quoted += '"';
  return quoted;
}

PARTRACE_DECL std::string gnuplot_preamble(std::string_view name, std::string_view title, std::string_view x_label,
                                           std::string_view y_label) {
  std::string script = "# Written by partrace " + version_text() + ". Render with `gnuplot " + std::string(name) + ".gp` in this folder.\n";
  script +=
      "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 1200,800 noenhanced } "
      "else { set terminal png size 1200,800 noenhanced }\n";
  script += "set output " + gnuplot_quoted(std::string(name) + ".png") + "\n";
  script += "set title " + gnuplot_quoted(title) + "\n";
  script += "set xlabel " + gnuplot_quoted(x_label) + "\n";
  script += "set ylabel " + gnuplot_quoted(y_label) + "\n";
  script += "set grid\nset key outside right top\n";
  return script;
}

PARTRACE_DECL std::optional<std::filesystem::path> find_gnuplot() {
  const char* path_variable = std::getenv("PATH");
  if (path_variable == nullptr) return std::nullopt;
  const std::string_view path_list(path_variable);
  for (std::size_t start = 0; start <= path_list.size();) {
    const std::size_t colon = std::min(path_list.find(':', start), path_list.size());
    const std::string_view folder = path_list.substr(start, colon - start);
    const std::filesystem::path candidate = std::filesystem::path(folder.empty() ? "." : folder) / "gnuplot";
    std::error_code error;
    const auto status = std::filesystem::status(candidate, error);
    const auto executable = std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec | std::filesystem::perms::others_exec;
    if (!error && std::filesystem::is_regular_file(status) && (status.permissions() & executable) != std::filesystem::perms::none) {
      return candidate;
    }
    start = colon + 1;
  }
  return std::nullopt;
}

}  // namespace partrace::io

namespace partrace::io {
namespace detail {

PARTRACE_DECL std::string shell_quoted(std::string_view text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  quoted += '\'';
  return quoted;
}

PARTRACE_DECL bool is_complete_png(const std::filesystem::path& path) {
  constexpr unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  constexpr unsigned char end_chunk[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  std::ifstream file(path, std::ios::binary);
  unsigned char head[8] = {};
  unsigned char tail[12] = {};
  if (!file.read(reinterpret_cast<char*>(head), sizeof head)) return false;
  file.seekg(-static_cast<std::streamoff>(sizeof tail), std::ios::end);
  if (!file.read(reinterpret_cast<char*>(tail), sizeof tail)) return false;
  return std::equal(std::begin(head), std::end(head), signature) && std::equal(std::begin(tail), std::end(tail), end_chunk);
}

}  // namespace detail
}  // namespace partrace::io

namespace partrace::io {

PARTRACE_DECL RenderReport render_plots(const std::filesystem::path& directory, const std::vector<std::string>& scripts) {
  RenderReport report;
  try {
    const std::optional<std::filesystem::path> gnuplot = find_gnuplot();
    report.gnuplot_found = gnuplot.has_value();
    if (!gnuplot) {
      if (!scripts.empty()) report.failures.push_back("gnuplot is not on the PATH; the .gp scripts are ready to render later");
      return report;
    }
    for (const std::string& name : scripts) {
      const std::filesystem::path image = directory / (name + ".png");
      std::error_code ignored;
      std::filesystem::remove(image, ignored);
      const std::string command = "cd " + detail::shell_quoted(directory.string()) + " && " + detail::shell_quoted(gnuplot->string()) +
                                  " " + detail::shell_quoted(name + ".gp") + " >> gnuplot.log 2>&1";
      const int status = std::system(command.c_str());
      if (status == 0 && detail::is_complete_png(image)) {
        report.rendered.push_back(image.string());
      } else {
        report.failures.push_back("gnuplot could not render " + name + ".png" + (status == 0 ? " whole" : "") + " (see " +
                                  (directory / "gnuplot.log").string() + ")");
      }
    }
  } catch (const std::exception& error) {
    report.failures.push_back(std::string("rendering stopped: ") + error.what());
  }
  return report;
}

}  // namespace partrace::io
