#pragma once
/// \file
/// Definitions of partrace/search/boundary_search.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/boundary_search.hpp>

namespace partrace::search {

PARTRACE_DECL void BoundaryOptions::validate() const {
  if (!(std::isfinite(tolerance) && tolerance > 0.0))
    throw std::invalid_argument("find_boundaries: tolerance must be positive, got " + std::to_string(tolerance));
  if (max_pairs < 1) throw std::invalid_argument("find_boundaries: max_pairs must be >= 1, got 0");
  if (!(std::isfinite(normal_step) && normal_step >= 0.0))
    throw std::invalid_argument("find_boundaries: normal_step must be >= 0, got " + std::to_string(normal_step));
  if (normal_iterations < 1)
    throw std::invalid_argument("find_boundaries: normal_iterations must be >= 1, got " + std::to_string(normal_iterations));
  if (threads < 1) throw std::invalid_argument("find_boundaries: threads must be >= 1, got " + std::to_string(threads));
}

}  // namespace partrace::search

namespace partrace::search {
namespace detail {

PARTRACE_DECL double dot_product(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

PARTRACE_DECL bool normalise(std::vector<double>& v) {
  const double length = std::sqrt(dot_product(v, v));
  if (!(length > 0.0)) return false;
  for (double& value : v) value /= length;
  return true;
}

PARTRACE_DECL std::vector<std::vector<double>> complement_basis(const std::vector<double>& n) {
  const std::size_t d = n.size();
  std::vector<std::size_t> axes(d);
  for (std::size_t i = 0; i < d; ++i) axes[i] = i;
  std::stable_sort(axes.begin(), axes.end(), [&](std::size_t a, std::size_t b) { return std::abs(n[a]) < std::abs(n[b]); });
  std::vector<std::vector<double>> basis{n};
  for (std::size_t axis : axes) {
    if (basis.size() == d) break;
    std::vector<double> v(d, 0.0);
    v[axis] = 1.0;
    for (const std::vector<double>& u : basis) {
      const double projection = dot_product(v, u);
      for (std::size_t i = 0; i < d; ++i) v[i] -= projection * u[i];
    }
    if (std::sqrt(dot_product(v, v)) > 1e-3 && normalise(v)) basis.push_back(std::move(v));
  }
  basis.erase(basis.begin());
  return basis;
}

PARTRACE_DECL std::vector<std::vector<double>> scaled_points(const std::vector<LabelledPoint>& points, const std::vector<double>& scales,
                                                             std::size_t dimensions, const std::string& caller) {
  if (scales.size() != dimensions) {
    throw std::invalid_argument(caller + ": scales has size " + std::to_string(scales.size()) + ", the problem has " + std::to_string(dimensions) +
                                " coordinates");
  }
  for (std::size_t i = 0; i < dimensions; ++i) {
    if (!(std::isfinite(scales[i]) && scales[i] > 0.0)) {
      throw std::invalid_argument(caller + ": scales[" + std::to_string(i) + "] must be positive, got " + std::to_string(scales[i]));
    }
  }
  std::vector<std::vector<double>> scaled;
  for (const LabelledPoint& point : points) {
    if (point.x.size() != dimensions) {
      throw std::invalid_argument(caller + ": a point has " + std::to_string(point.x.size()) + " coordinates, the problem " + std::to_string(dimensions));
    }
    std::vector<double> y(dimensions);
    for (std::size_t i = 0; i < dimensions; ++i) y[i] = point.x[i] / scales[i];
    scaled.push_back(std::move(y));
  }
  return scaled;
}

PARTRACE_DECL std::vector<std::pair<std::size_t, std::size_t>> nearest_different_pairs(const std::vector<std::vector<double>>& scaled,
                                                                                       const std::vector<LabelledPoint>& points,
                                                                                       std::size_t max_pairs) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      if (points[i].label == points[j].label) continue;
      double distance = 0.0;
      for (std::size_t k = 0; k < scaled[i].size(); ++k) distance += (scaled[i][k] - scaled[j][k]) * (scaled[i][k] - scaled[j][k]);
      candidates.emplace_back(distance, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> used(points.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& [distance, i, j] : candidates) {
    if (pairs.size() >= max_pairs) break;
    if (used[i] || used[j]) continue;
    used[i] = used[j] = 1;
    pairs.emplace_back(i, j);
  }
  return pairs;
}

}  // namespace detail
}  // namespace partrace::search
