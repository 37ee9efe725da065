#pragma once
/// \file
/// Replacing a file all at once: write a temporary beside it, then rename it over the old one, so
/// a failure part-way never leaves a half-written file where a good one was. Internal to io/.

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace partrace::io::detail {

/// Writes `path` through `write(std::ostream&)` into `path` + ".partial", then renames it over
/// `path`. Throws std::runtime_error naming the file when it cannot be written (and passes on
/// what `write` throws); the old file is then untouched and the partial one removed.
template <typename Write>
void replace_file(const std::filesystem::path& path, Write&& write) {
  std::filesystem::path partial = path;
  partial += ".partial";
  auto discard_partial = [&] {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
  };
  {
    std::ofstream output(partial, std::ios::binary | std::ios::trunc);
    if (!output) throw std::runtime_error("cannot write " + partial.string());
    try {
      write(output);
      output.flush();
    } catch (...) {
      output.close();
      discard_partial();
      throw;
    }
    if (!output) {
      output.close();
      discard_partial();
      throw std::runtime_error("failed while writing " + partial.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    discard_partial();
    throw std::runtime_error("cannot replace " + path.string() + ": " + error.message());
  }
}

}  // namespace partrace::io::detail
