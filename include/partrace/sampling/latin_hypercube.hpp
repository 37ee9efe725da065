#pragma once
/// \file
/// `latin_hypercube`: n points in [0, 1)^d such that, in every dimension, each of the n equal
/// intervals ("strata") holds exactly one point: even coverage of each parameter on its own,
/// with the pairing between dimensions random.

#include <partrace/compilation.hpp>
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
  LatinHypercube(std::size_t points, std::size_t dimensions, RandomStream& stream);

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
  std::vector<double> point(std::size_t index) const;

 private:
  static constexpr double largest_below_one = 1.0 - 0x1.0p-53;

  std::size_t offset(std::size_t index, std::size_t dimension) const;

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

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/latin_hypercube.ipp>
#endif
