#pragma once
/// \file
/// Reads a text file line by line, knowing each line's number and whether it was finished with a
/// line break (an unfinished last line is what an interrupted write leaves). Internal to io/.

#include <partrace/compilation.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace partrace::io::detail {

/// Sequential reader of one file's lines.
class LineReader {
 public:
  /// Opens `path`; throws std::runtime_error naming it when it is missing or unreadable.
  explicit LineReader(std::filesystem::path path);

  /// Reads the next line into `line` (without its line break); false at the end of the file.
  bool next(std::string& line);

  /// Whether the line last read ended with a line break (false: cut off by an interrupted write).
  bool finished() const { return finished_; }
  /// "path line N: ", the prefix of every message about the line last read.
  std::string where() const { return path_.string() + " line " + std::to_string(number_) + ": "; }

 private:
  std::filesystem::path path_;
  std::ifstream input_;
  std::size_t number_ = 0;
  bool finished_ = true;
};

}  // namespace partrace::io::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/detail/impl/line_reader.ipp>
#endif
