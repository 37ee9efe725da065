#pragma once
/// \file
/// Definitions of partrace/search/design_boundaries.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/design_boundaries.hpp>

namespace partrace::search {

PARTRACE_DECL void DesignSegment::validate() const {
  if (from.empty() || from.size() != to.size()) {
    throw std::invalid_argument("DesignSegment: from and to must have the same non-zero size, got " + std::to_string(from.size()) +
                                " and " + std::to_string(to.size()));
  }
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (!std::isfinite(from[i])) throw std::invalid_argument("DesignSegment: from[" + std::to_string(i) + "] is not finite");
    if (!std::isfinite(to[i])) throw std::invalid_argument("DesignSegment: to[" + std::to_string(i) + "] is not finite");
  }
  bool degenerate = true;
  for (std::size_t i = 0; i < from.size(); ++i) degenerate = degenerate && from[i] == to[i];
  if (degenerate) throw std::invalid_argument("DesignSegment: from and to are the same point");
}

}  // namespace partrace::search
