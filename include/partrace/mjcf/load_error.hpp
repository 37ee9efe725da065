#pragma once
/// \file
/// What an MJCF load says when it fails (`LoadError`, with file and line) and what it leaves out
/// while succeeding (`LoadReport`).

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace partrace::mjcf {

/// Where an element was read: the file and its line (1-based; 0 when unknown).
struct SourceLocation {
  std::string file;  ///< path of the MJCF file (the included file for included elements)
  int line = 0;      ///< line of the element's start tag

  /// "file:line".
  std::string to_string() const { return file + ":" + std::to_string(line); }
};

/// A file the loader cannot turn into a partrace World: malformed XML, a bad value, or physics
/// partrace does not model. The message names the file and line, the element and its name.
class LoadError : public std::runtime_error {
 public:
  /// An error at `where` about `element` (e.g. "joint 'knee'"): `problem`.
  LoadError(const SourceLocation& where, const std::string& element, const std::string& problem)
      : std::runtime_error(where.to_string() + ": " + element + ": " + problem), where_(where) {}

  /// Where the offending element is.
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

/// What a successful load ignored: visual-only elements and MuJoCo's soft-constraint and other
/// attributes that have no meaning for partrace's rigid contact. Each entry counts occurrences.
struct LoadReport {
  std::map<std::string, int> ignored_elements;    ///< element tag (e.g. "light") -> times seen
  std::map<std::string, int> ignored_attributes;  ///< "element.attribute" (e.g. "geom.solref") -> times seen
  std::map<std::string, int> approximations;      ///< what partrace models differently -> times seen

  /// One line per entry, for a log.
  std::string to_string() const {
    std::string text;
    auto list = [&](const char* heading, const std::map<std::string, int>& entries) {
      for (const auto& [what, count] : entries) text += std::string(heading) + what + " (" + std::to_string(count) + ")\n";
    };
    list("ignored element: ", ignored_elements);
    list("ignored attribute: ", ignored_attributes);
    list("approximated: ", approximations);
    return text;
  }
};

}  // namespace partrace::mjcf
