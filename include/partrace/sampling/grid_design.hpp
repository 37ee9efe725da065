#pragma once
/// \file
/// `grid_design`: a full factorial grid over one to three parameters, for stability maps (the
/// passive walker's map over centre-of-mass offset and leg mass).

#include <partrace/sampling/detail/invalid_argument.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace partrace::sampling {

/// One axis of a grid: `count` values evenly spaced from `low` to `high` inclusive (in the
/// parameter's unit); a single value (count 1) sits at the midpoint.
struct GridAxis {
  double low = 0.0;       ///< first value
  double high = 0.0;      ///< last value, >= low
  std::size_t count = 1;  ///< number of values, >= 1
};

namespace detail {

/// Throws the message for the first thing wrong with axis `k`.
[[noreturn]] inline void invalid_grid_axis(std::size_t k, const GridAxis& axis) {
  const std::string where = "grid_design: axis " + std::to_string(k);
  require_finite(where, "low", axis.low);
  require_finite(where, "high", axis.high);
  if (axis.count == 0) invalid_argument(where + ": count must be >= 1, got 0");
  invalid_argument(where + ": low must be <= high, got low = " + format_number(axis.low) +
                   ", high = " + format_number(axis.high));
}

}  // namespace detail

/// A grid of `size()` points over `Dimensions` axes, indexed row-major: the last axis varies
/// fastest, so point i of a 3 x 4 grid is (axis 0 value i / 4, axis 1 value i % 4).
template <std::size_t Dimensions>
class GridDesign {
  static_assert(Dimensions >= 1 && Dimensions <= 3, "grid_design: a grid spans one to three parameters; use "
                                                    "halton_design or latin_hypercube for more");

 public:
  /// Throws unless every axis has finite low <= high and count >= 1, and the grid's size fits.
  constexpr explicit GridDesign(const std::array<GridAxis, Dimensions>& axes) : axes_(axes) {
    for (std::size_t k = 0; k < Dimensions; ++k) {
      const GridAxis& axis = axes[k];
      if (!(detail::is_finite(axis.low) && detail::is_finite(axis.high) && axis.low <= axis.high && axis.count >= 1)) {
        detail::invalid_grid_axis(k, axis);
      }
      if (size_ > std::numeric_limits<std::size_t>::max() / axis.count) {
        detail::invalid_argument("grid_design: the grid has more points than std::size_t can count");
      }
      size_ *= axis.count;
    }
  }

  /// Number of axes.
  static constexpr std::size_t dimensions() { return Dimensions; }
  /// Number of points, the product of the axes' counts.
  constexpr std::size_t size() const { return size_; }
  /// Axis `k`.
  constexpr const GridAxis& axis(std::size_t k) const { return axes_[k]; }

  /// The per-axis value indices of point `index` (row-major); throws unless index < size().
  constexpr std::array<std::size_t, Dimensions> indices(std::size_t index) const {
    if (index >= size_) {
      detail::invalid_argument("grid_design: point index must be < " + std::to_string(size_) + ", got " +
                               std::to_string(index));
    }
    std::array<std::size_t, Dimensions> per_axis{};
    for (std::size_t k = Dimensions; k-- > 0;) {
      per_axis[k] = index % axes_[k].count;
      index /= axes_[k].count;
    }
    return per_axis;
  }

  /// Point `index` in the axes' units; throws unless index < size(). The first and last values of
  /// an axis are exactly its low and high.
  std::array<double, Dimensions> point(std::size_t index) const {
    const std::array<std::size_t, Dimensions> per_axis = indices(index);
    std::array<double, Dimensions> values{};
    for (std::size_t k = 0; k < Dimensions; ++k) {
      const GridAxis& axis = axes_[k];
      values[k] = per_axis[k] + 1 == axis.count && axis.count > 1
                      ? axis.high
                      : std::fma(axis.high - axis.low, unit_value(per_axis[k], axis.count), axis.low);
    }
    return values;
  }

  /// Point `index` as fractions of each axis in [0, 1] (0 at low, 1 at high, 0.5 for a single
  /// value), for driving `DesignFields`; throws unless index < size().
  constexpr std::array<double, Dimensions> unit_point(std::size_t index) const {
    const std::array<std::size_t, Dimensions> per_axis = indices(index);
    std::array<double, Dimensions> fractions{};
    for (std::size_t k = 0; k < Dimensions; ++k) fractions[k] = unit_value(per_axis[k], axes_[k].count);
    return fractions;
  }

 private:
  static constexpr double unit_value(std::size_t value_index, std::size_t count) {
    return count == 1 ? 0.5 : static_cast<double>(value_index) / static_cast<double>(count - 1);
  }

  std::array<GridAxis, Dimensions> axes_;
  std::size_t size_ = 1;
};

/// A grid over one parameter (see `GridDesign`).
constexpr GridDesign<1> grid_design(const GridAxis& axis) { return GridDesign<1>({axis}); }
/// A grid over two parameters; the second varies fastest.
constexpr GridDesign<2> grid_design(const GridAxis& first, const GridAxis& second) {
  return GridDesign<2>({first, second});
}
/// A grid over three parameters; the third varies fastest.
constexpr GridDesign<3> grid_design(const GridAxis& first, const GridAxis& second, const GridAxis& third) {
  return GridDesign<3>({first, second, third});
}

}  // namespace partrace::sampling

namespace partrace {
using sampling::grid_design;
using sampling::GridAxis;
using sampling::GridDesign;
}  // namespace partrace
