#pragma once
/// \file
/// Definitions of partrace/sampling/halton_design.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/halton_design.hpp>

namespace partrace::sampling {

PARTRACE_DECL std::vector<double> HaltonDesign::point(std::uint64_t index) const {
  std::vector<double> coordinates(dimensions_);
  for (std::size_t k = 0; k < dimensions_; ++k) coordinates[k] = coordinate(index, k);
  return coordinates;
}

}  // namespace partrace::sampling
