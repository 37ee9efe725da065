#pragma once
/// \file
/// Definitions of partrace/io/detail/line_reader.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/detail/line_reader.hpp>

namespace partrace::io::detail {

PARTRACE_DECL LineReader::LineReader(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path_, error)) throw std::runtime_error("missing file " + path_.string());
  input_.open(path_, std::ios::binary);
  if (!input_) throw std::runtime_error("cannot read " + path_.string());
}

PARTRACE_DECL bool LineReader::next(std::string& line) {
  if (!std::getline(input_, line)) return false;
  ++number_;
  finished_ = !input_.eof();
  if (finished_ && !line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

}  // namespace partrace::io::detail
