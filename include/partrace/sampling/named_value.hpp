#pragma once
/// \file
/// `NamedValue`: a named number, as sampled parameters and task metrics are recorded.

#include <string>

namespace partrace {

/// A named number: a sampled parameter (`leg_length`, `link_length[3]`) or a task metric.
struct NamedValue {
  std::string name;   ///< identifier, with `[i]` for array elements
  double value = 0.0; ///< in the unit the model documents for that field
};

}  // namespace partrace
