#pragma once
/// \file
/// Bifurcation boundaries: where the behaviour of a family of particles switches (success to
/// fall, one contact sequence to another). Given labelled points (a particle's true parameters
/// and its outcome or cluster), `find_boundaries` pairs nearby points with different labels and
/// bisects the segment between them, evaluated with the first point's noise streams, until the
/// switch is bracketed within `tolerance`. At each boundary point it estimates the boundary's
/// normal from nearby boundary points: for each direction t of an orthonormal basis of the plane
/// orthogonal to the current normal guess n, it locates the boundary on the two lines through
/// p +- h t parallel to n (offsets s+, s-), and takes n - sum_t (s+ - s-) / (2 h) t, which is
/// orthogonal to the central differences of the boundary; the estimate is refined by repeating
/// with it as the guess (`normal_iterations`).
///
/// All lengths (tolerance, h) are in *scaled* coordinates x_i / scale_i, e.g. standard deviations
/// of each parameter, so that a tolerance means the same in every direction; normals are unit
/// vectors in those coordinates (component i: how much a change of one scale of parameter i
/// moves toward the other side). The pairs are searched in parallel; each writes its own result,
/// so the points found do not depend on the thread count.

#include <partrace/compilation.hpp>
#include <partrace/search/detail/parallel_map.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace partrace::search {

/// A problem whose points have labels: `label(x, index)` is the behaviour at point x evaluated with
/// the noise streams of `index` (deterministic; called concurrently).
template <class B>
concept BoundaryProblem = requires(const B& problem, std::span<const double> x, std::size_t index) {
  { problem.dimensions() } -> std::convertible_to<std::size_t>;
  { problem.label(x, index) } -> std::convertible_to<std::string>;
};

/// A point with a label, e.g. a traced particle: its true parameters, behaviour and index.
struct LabelledPoint {
  std::vector<double> x;  ///< the point (raw coordinates)
  std::string label;      ///< its behaviour
  std::size_t index = 0;  ///< whose noise streams it was evaluated with
};

/// How the boundary search runs.
struct BoundaryOptions {
  double tolerance = 0.02;          ///< bracket length at which bisection stops (scaled units)
  std::size_t max_pairs = 8;        ///< pairs to bisect, the nearest first, each point in one pair at most
  double normal_step = 0.1;         ///< h: offset of the nearby boundary points (scaled units); 0 for no normals
  int normal_iterations = 2;        ///< refinements of the normal
  int threads = 1;                  ///< worker threads (one pair each)

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// A point of a boundary.
struct BoundaryPoint {
  std::vector<double> point;    ///< the switch: middle of the final bracket (raw coordinates)
  std::vector<double> normal;   ///< unit normal in scaled coordinates, from `inside_label`'s side to `outside_label`'s (empty without normals)
  std::string inside_label;     ///< the behaviour on one side (the pair's first point)
  std::string outside_label;    ///< the behaviour on the other
  std::vector<double> inside;   ///< bracket end with inside_label (raw)
  std::vector<double> outside;  ///< bracket end with outside_label (raw)
  std::size_t index = 0;        ///< the noise streams used throughout
  std::size_t evaluations = 0;  ///< labels computed for this point
  std::vector<std::string> differing_events;  ///< what differs between the two sides (filled by a particle search)
};

namespace detail {

PARTRACE_DECL double dot_product(const std::vector<double>& a, const std::vector<double>& b);

PARTRACE_DECL bool normalise(std::vector<double>& v);

/// An orthonormal basis of the complement of unit vector `n`: Gram-Schmidt of the coordinate axes,
/// least aligned with n first.
PARTRACE_DECL std::vector<std::vector<double>> complement_basis(const std::vector<double>& n);

/// Bisection of the segment [a, b] (scaled) with labels la != lb at its ends.
template <BoundaryProblem B>
class Bisector {
 public:
  Bisector(const B& problem, const std::vector<double>& scales, std::size_t index, double tolerance)
      : problem_(problem), scales_(scales), index_(index), tolerance_(tolerance) {}

  /// The label at scaled point y.
  std::string label(const std::vector<double>& y) {
    ++evaluations;
    const std::vector<double> x = raw(y);
    return problem_.label(std::span<const double>(x), index_);
  }
  /// y * scales.
  std::vector<double> raw(const std::vector<double>& y) const {
    std::vector<double> x(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) x[i] = y[i] * scales_[i];
    return x;
  }

  /// Shrinks [a, b] around a switch from la (at a) to the label at b, updating b's label when the
  /// middle has a third one.
  void bisect(std::vector<double>& a, std::vector<double>& b, const std::string& la, std::string& lb) {
    std::vector<double> middle(a.size());
    for (;;) {
      double length_squared = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) length_squared += (b[i] - a[i]) * (b[i] - a[i]);
      if (std::sqrt(length_squared) <= tolerance_) return;
      for (std::size_t i = 0; i < a.size(); ++i) middle[i] = 0.5 * (a[i] + b[i]);
      std::string lm = label(middle);
      if (lm == la) {
        a = middle;
      } else {
        b = middle;
        lb = std::move(lm);
      }
    }
  }

  /// The offset s along unit `direction` from `origin` where the label switches from la to lb,
  /// searched in [-reach, reach] (doubling the reach up to three times); nothing when no bracket.
  std::optional<double> offset_of_switch(const std::vector<double>& origin, const std::vector<double>& direction, double reach,
                                         const std::string& la, const std::string& lb) {
    auto at = [&](double s) {
      std::vector<double> y = origin;
      for (std::size_t i = 0; i < y.size(); ++i) y[i] += s * direction[i];
      return y;
    };
    for (int attempt = 0; attempt < 4; ++attempt, reach *= 2.0) {
      std::vector<double> a = at(-reach);
      std::vector<double> b = at(reach);
      if (label(a) != la) continue;
      std::string l = label(b);
      if (l != lb) continue;
      bisect(a, b, la, l);
      if (l != lb) return std::nullopt;
      double s = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) s += (0.5 * (a[i] + b[i]) - origin[i]) * direction[i];
      return s;
    }
    return std::nullopt;
  }

  std::size_t evaluations = 0;  ///< labels computed

 private:
  const B& problem_;
  const std::vector<double>& scales_;
  std::size_t index_;
  double tolerance_;
};

/// The nearest pairs of points with different labels, each point in one pair at most.
PARTRACE_DECL std::vector<std::pair<std::size_t, std::size_t>> nearest_different_pairs(const std::vector<std::vector<double>>& scaled,
                                                                                         const std::vector<LabelledPoint>& points, std::size_t max_pairs);

}  // namespace detail

namespace detail {

/// `points` in the scaled coordinates x_i / scales_i; throws std::invalid_argument (naming
/// `caller`) for scales or points that do not fit a problem of `dimensions` coordinates.
PARTRACE_DECL std::vector<std::vector<double>> scaled_points(const std::vector<LabelledPoint>& points, const std::vector<double>& scales,
                                                             std::size_t dimensions, const std::string& caller);

/// Bisects each of `pairs` of `points` (scaled: `scaled`) in parallel, as find_boundaries does;
/// the result k is pair k's point, nothing when its ends differ by noise alone.
template <BoundaryProblem B>
std::vector<std::optional<BoundaryPoint>> bisect_pairs(const B& problem, const std::vector<LabelledPoint>& points, const std::vector<std::vector<double>>& scaled,
                                        const std::vector<std::pair<std::size_t, std::size_t>>& pairs, const std::vector<double>& scales,
                                        const BoundaryOptions& options) {
  const std::size_t d = problem.dimensions();
  std::vector<std::optional<BoundaryPoint>> found(pairs.size());
  detail::parallel_for(pairs.size(), options.threads, [&](std::size_t k) {
    const auto [first, second] = pairs[k];
    const std::size_t index = points[first].index;
    detail::Bisector<B> bisector(problem, scales, index, options.tolerance);
    std::vector<double> a = scaled[first];
    std::vector<double> b = scaled[second];
    const std::string la = points[first].label;
    std::string lb = bisector.label(b);
    if (lb == la) return;
    bisector.bisect(a, b, la, lb);
    BoundaryPoint boundary;
    std::vector<double> middle(d);
    for (std::size_t i = 0; i < d; ++i) middle[i] = 0.5 * (a[i] + b[i]);
    if (options.normal_step > 0.0) {
      std::vector<double> normal(d);
      for (std::size_t i = 0; i < d; ++i) normal[i] = b[i] - a[i];
      if (detail::normalise(normal)) {
        for (int iteration = 0; iteration < options.normal_iterations; ++iteration) {
          std::vector<double> refined = normal;
          for (const std::vector<double>& tangent : detail::complement_basis(normal)) {
            std::optional<double> offsets[2];
            for (int side = 0; side < 2; ++side) {
              std::vector<double> origin = middle;
              const double step = side == 0 ? options.normal_step : -options.normal_step;
              for (std::size_t i = 0; i < d; ++i) origin[i] += step * tangent[i];
              offsets[side] = bisector.offset_of_switch(origin, normal, 2.0 * options.normal_step, la, lb);
            }
            if (!offsets[0] || !offsets[1]) continue;
            const double slope = (*offsets[0] - *offsets[1]) / (2.0 * options.normal_step);
            for (std::size_t i = 0; i < d; ++i) refined[i] -= slope * tangent[i];
          }
          if (!detail::normalise(refined)) break;
          normal = std::move(refined);
        }
        boundary.normal = std::move(normal);
      }
    }
    boundary.point = bisector.raw(middle);
    boundary.inside = bisector.raw(a);
    boundary.outside = bisector.raw(b);
    boundary.inside_label = la;
    boundary.outside_label = lb;
    boundary.index = index;
    boundary.evaluations = bisector.evaluations;
    found[k] = std::move(boundary);
  });
  return found;
}

}  // namespace detail

/// The boundary points between differently labelled `points` of `problem` (see the file
/// comment). `scales` (one positive length per coordinate) define the scaled coordinates. A pair
/// whose second point takes the first one's label under the first one's noise streams differs
/// by noise alone and is skipped. Throws std::invalid_argument for bad options, scales or points.
template <BoundaryProblem B>
std::vector<BoundaryPoint> find_boundaries(const B& problem, const std::vector<LabelledPoint>& points, const std::vector<double>& scales,
                                           const BoundaryOptions& options) {
  options.validate();
  const std::vector<std::vector<double>> scaled = detail::scaled_points(points, scales, problem.dimensions(), "find_boundaries");
  std::vector<BoundaryPoint> boundaries;
  for (std::optional<BoundaryPoint>& boundary :
       detail::bisect_pairs(problem, points, scaled, detail::nearest_different_pairs(scaled, points, options.max_pairs), scales, options)) {
    if (boundary) boundaries.push_back(std::move(*boundary));
  }
  return boundaries;
}

/// The boundary points between the given `pairs` (indices into `points`, first and second) rather
/// than the nearest ones, each bisected and given a normal as find_boundaries does (`max_pairs`
/// is not used): for a search along chosen segments, such as the columns of a grid. Result k
/// belongs to pair k: nothing when the pair's second point takes the first one's label under the
/// first one's noise streams. Throws std::invalid_argument for bad options, scales, points or a
/// pair index out of range.
template <BoundaryProblem B>
std::vector<std::optional<BoundaryPoint>> boundaries_between(const B& problem, const std::vector<LabelledPoint>& points,
                                              const std::vector<std::pair<std::size_t, std::size_t>>& pairs, const std::vector<double>& scales,
                                              const BoundaryOptions& options) {
  options.validate();
  const std::vector<std::vector<double>> scaled = detail::scaled_points(points, scales, problem.dimensions(), "boundaries_between");
  for (const auto& [first, second] : pairs) {
    if (first >= points.size() || second >= points.size()) {
      throw std::invalid_argument("boundaries_between: pair (" + std::to_string(first) + ", " + std::to_string(second) + ") is out of range of " +
                                  std::to_string(points.size()) + " points");
    }
  }
  return detail::bisect_pairs(problem, points, scaled, pairs, scales, options);
}

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/boundary_search.ipp>
#endif
