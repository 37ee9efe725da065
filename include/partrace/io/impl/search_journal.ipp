#pragma once
/// \file
/// Definitions of partrace/io/search_journal.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/search_journal.hpp>

namespace partrace::io {

PARTRACE_DECL SearchJournal::SearchJournal(std::filesystem::path path, bool resume) : path_(std::move(path)) {
  if (resume) {
    std::ifstream input(path_);
    std::string line;
    while (std::getline(input, line)) {
      if (input.eof()) break;  // the last line has no newline: cut short
      const std::size_t tab = line.find('\t');
      if (tab != std::string::npos) results_[line.substr(0, tab)] = line.substr(tab + 1);
    }
  }
  output_.open(path_, resume ? std::ios::app : std::ios::trunc);
  if (!output_) throw std::runtime_error("cannot write " + path_.string());
}

PARTRACE_DECL std::string SearchJournal::key(std::size_t index, std::span<const double> point) {
  std::string text = std::to_string(index);
  char bits[24];
  for (double value : point) {
    std::snprintf(bits, sizeof bits, " %016llx", static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(value)));
    text += bits;
  }
  return text;
}

PARTRACE_DECL std::optional<std::string> SearchJournal::find(const std::string& key) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto found = results_.find(key);
  if (found == results_.end()) return std::nullopt;
  return found->second;
}

PARTRACE_DECL void SearchJournal::record(const std::string& key, const std::string& result) {
  const std::lock_guard<std::mutex> lock(mutex_);
  results_[key] = result;
  output_ << key << '\t' << result << '\n' << std::flush;
  if (!output_) throw std::runtime_error("cannot write " + path_.string());
}

PARTRACE_DECL std::size_t SearchJournal::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return results_.size();
}

}  // namespace partrace::io
