#pragma once
/// \file
/// Definitions of partrace/sampling/latin_hypercube.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/latin_hypercube.hpp>

namespace partrace::sampling {

PARTRACE_DECL LatinHypercube::LatinHypercube(std::size_t points, std::size_t dimensions, RandomStream& stream)
    : points_(points), dimensions_(dimensions) {
  if (points == 0) detail::invalid_argument("latin_hypercube: points must be >= 1, got 0");
  if (dimensions == 0) detail::invalid_argument("latin_hypercube: dimensions must be >= 1, got 0");
  strata_.resize(points * dimensions);
  coordinates_.resize(points * dimensions);
  std::vector<std::size_t> permutation(points);
  for (std::size_t k = 0; k < dimensions; ++k) {
    for (std::size_t i = 0; i < points; ++i) permutation[i] = i;
    for (std::size_t last = points - 1; last > 0; --last) {
      std::swap(permutation[last], permutation[stream.uniform_index(last + 1)]);
    }
    for (std::size_t i = 0; i < points; ++i) {
      const double jittered = (static_cast<double>(permutation[i]) + stream.uniform01()) / static_cast<double>(points);
      strata_[i * dimensions + k] = permutation[i];
      coordinates_[i * dimensions + k] = std::min(jittered, largest_below_one);  // rounding may reach 1
    }
  }
}

PARTRACE_DECL std::vector<double> LatinHypercube::point(std::size_t index) const {
  const std::size_t first = offset(index, 0);
  return {coordinates_.begin() + static_cast<std::ptrdiff_t>(first),
          coordinates_.begin() + static_cast<std::ptrdiff_t>(first + dimensions_)};
}

PARTRACE_DECL std::size_t LatinHypercube::offset(std::size_t index, std::size_t dimension) const {
  if (index >= points_ || dimension >= dimensions_) {
    detail::invalid_argument("latin_hypercube: point " + std::to_string(index) + ", dimension " + std::to_string(dimension) +
                             " is outside the " + std::to_string(points_) + " x " + std::to_string(dimensions_) + " design");
  }
  return index * dimensions_ + dimension;
}

}  // namespace partrace::sampling
