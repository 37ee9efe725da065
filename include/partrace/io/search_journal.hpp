#pragma once
/// \file
/// `SearchJournal`: the evaluations of a `--search`, written to `search_journal.tsv` in the output
/// folder as they finish, so that a search interrupted with Ctrl-C resumes. Every evaluation of a
/// search is deterministic in (index, point), so the journal maps that key (the index and the
/// point's doubles, bit for bit in hex) to the result (a margin's bits, or a label); a resumed
/// search reads a result from the journal instead of simulating it again and so takes the same
/// path, to the same bits, as an uninterrupted search. `JournaledLimitState` and
/// `JournaledBoundaryProblem` put the journal in front of a limit state or a boundary problem; they
/// stop the search (throwing SearchInterrupted) at the first new evaluation after the cancel flag is
/// raised.
///
/// The file has one line per evaluation, "key<TAB>result"; a last line cut short by the
/// interruption is ignored. It is kept only for a run of the same configuration: the output folder
/// refuses a --resume with other options (the search's included).

#include <partrace/compilation.hpp>
#include <partrace/particle/trace.hpp>

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace partrace::io {

/// Thrown by a journaled evaluation once the search has been asked to stop.
class SearchInterrupted : public std::runtime_error {
 public:
  SearchInterrupted() : std::runtime_error("the search was interrupted") {}
};

/// The journal of a search's evaluations (see the file comment).
class SearchJournal {
 public:
  /// The journal at `path`: emptied, or with `resume` read back (missing is empty). Throws
  /// std::runtime_error when the file cannot be opened for writing.
  SearchJournal(std::filesystem::path path, bool resume);

  /// The key of evaluation `index` at `point`.
  static std::string key(std::size_t index, std::span<const double> point);
  /// A double as the text of its bits, and back.
  static std::string bits_of(double value) { return key(0, std::span<const double>(&value, 1)).substr(2); }
  static double from_bits(const std::string& text) { return std::bit_cast<double>(static_cast<std::uint64_t>(std::stoull(text, nullptr, 16))); }

  /// The recorded result of `key`, if any (thread-safe).
  std::optional<std::string> find(const std::string& key) const;
  /// Records `result` for `key` and flushes it to the file (thread-safe). Throws
  /// std::runtime_error when the write fails.
  void record(const std::string& key, const std::string& result);
  /// Results read back or recorded.
  std::size_t size() const;

 private:
  std::filesystem::path path_;
  std::unordered_map<std::string, std::string> results_;
  std::ofstream output_;
  mutable std::mutex mutex_;
};

/// A limit state whose margins go through a journal (see the file comment).
template <class L>
class JournaledLimitState {
 public:
  /// Holds references to all three: keep them alive. `cancel` may be null (never stops).
  JournaledLimitState(const L& inner, SearchJournal& journal, const std::atomic<bool>* cancel) : inner_(&inner), journal_(&journal), cancel_(cancel) {}
  std::size_t dimensions() const { return inner_->dimensions(); }  ///< as the inner limit state
  /// The journal's margin, or the inner one (recorded) unless the search was asked to stop.
  double margin(std::span<const double> z, std::size_t index) const {
    const std::string key = SearchJournal::key(index, z);
    if (const std::optional<std::string> recorded = journal_->find(key)) return SearchJournal::from_bits(*recorded);
    if (cancel_ && cancel_->load()) throw SearchInterrupted();
    const double margin = inner_->margin(z, index);
    journal_->record(key, SearchJournal::bits_of(margin));
    return margin;
  }

 private:
  const L* inner_;
  SearchJournal* journal_;
  const std::atomic<bool>* cancel_;
};

/// A boundary problem of particles (search::TracingBoundaryProblem) whose labels go through a
/// journal; its traces (for the differing events) are computed again on resume.
template <class B>
class JournaledBoundaryProblem {
 public:
  /// Holds references to all three: keep them alive. `cancel` may be null (never stops).
  JournaledBoundaryProblem(const B& inner, SearchJournal& journal, const std::atomic<bool>* cancel) : inner_(&inner), journal_(&journal), cancel_(cancel) {}
  std::size_t dimensions() const { return inner_->dimensions(); }  ///< as the inner problem
  /// The journal's label, or the inner one (recorded) unless the search was asked to stop.
  std::string label(std::span<const double> x, std::size_t index) const {
    const std::string key = SearchJournal::key(index, x);
    if (std::optional<std::string> recorded = journal_->find(key)) return std::move(*recorded);
    if (cancel_ && cancel_->load()) throw SearchInterrupted();
    std::string label = inner_->label(x, index);
    journal_->record(key, label);
    return label;
  }
  /// The label of a finished trace.
  std::string label(const Trace& trace) const { return inner_->label(trace); }
  /// The inner trace, unless the search was asked to stop.
  Trace trace(std::span<const double> x, std::size_t index) const {
    if (cancel_ && cancel_->load()) throw SearchInterrupted();
    return inner_->trace(x, index);
  }

 private:
  const B* inner_;
  SearchJournal* journal_;
  const std::atomic<bool>* cancel_;
};

}  // namespace partrace::io

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/impl/search_journal.ipp>
#endif
