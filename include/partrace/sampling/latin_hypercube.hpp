#pragma once
/// \file
/// `latin_hypercube`: n points in [0, 1)^d such that, in every dimension, each of the n equal
/// intervals ("strata") holds exactly one point: even coverage of each parameter on its own,
/// with the pairing between dimensions random.

#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace partrace::sampling {

/// A Latin hypercube sample of `size()` points in `dimensions()` dimensions, drawn once when
/// made. For each dimension in turn it draws a uniformly random permutation of the strata
/// (Fisher-Yates, n - 1 bounded integers, last position first) and then one uniform jitter per
/// point (point 0 first); coordinate = (stratum + jitter) / n. The same stream key gives the
/// same design on every platform.
class LatinHypercube {
 public:
  /// Draws the design from `stream`; throws unless points >= 1 and dimensions >= 1.
  LatinHypercube(std::size_t points, std::size_t dimensions, RandomStream& stream)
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
        const double jittered =
            (static_cast<double>(permutation[i]) + stream.uniform01()) / static_cast<double>(points);
        strata_[i * dimensions + k] = permutation[i];
        coordinates_[i * dimensions + k] = std::min(jittered, largest_below_one);  // rounding may reach 1
      }
    }
  }

  /// Number of points.
  std::size_t size() const { return points_; }
  /// Number of dimensions.
  std::size_t dimensions() const { return dimensions_; }

  /// The stratum (0 to size() - 1) of point `index` in dimension `dimension`: the interval
  /// [stratum / n, (stratum + 1) / n) its coordinate lies in. Throws on an index out of range.
  std::size_t stratum(std::size_t index, std::size_t dimension) const { return strata_[offset(index, dimension)]; }

  /// Coordinate `dimension` of point `index`, in [0, 1); throws on an index out of range.
  double coordinate(std::size_t index, std::size_t dimension) const { return coordinates_[offset(index, dimension)]; }

  /// Point `index`, in [0, 1)^dimensions(); throws on an index out of range.
  std::vector<double> point(std::size_t index) const {
    const std::size_t first = offset(index, 0);
    return {coordinates_.begin() + static_cast<std::ptrdiff_t>(first),
            coordinates_.begin() + static_cast<std::ptrdiff_t>(first + dimensions_)};
  }

 private:
  static constexpr double largest_below_one = 1.0 - 0x1.0p-53;

  std::size_t offset(std::size_t index, std::size_t dimension) const {
    if (index >= points_ || dimension >= dimensions_) {
      detail::invalid_argument("latin_hypercube: point " + std::to_string(index) + ", dimension " +
                               std::to_string(dimension) + " is outside the " + std::to_string(points_) + " x " +
                               std::to_string(dimensions_) + " design");
    }
    return index * dimensions_ + dimension;
  }

  std::size_t points_;
  std::size_t dimensions_;
  std::vector<std::size_t> strata_;   // (points x dimensions), row-major
  std::vector<double> coordinates_;   // (points x dimensions), row-major
};

/// A Latin hypercube of `points` points in `dimensions` dimensions drawn from `stream` (see
/// `LatinHypercube`).
inline LatinHypercube latin_hypercube(std::size_t points, std::size_t dimensions, RandomStream& stream) {
  return LatinHypercube(points, dimensions, stream);
}

}  // namespace partrace::sampling

namespace partrace {
using sampling::latin_hypercube;
using sampling::LatinHypercube;
}  // namespace partrace
