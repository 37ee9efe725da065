#pragma once
/// \file
/// Definitions of partrace/geometry/narrow_phase.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/narrow_phase.hpp>

namespace partrace::geometry {

PARTRACE_DECL void collide(const Shape& a, const Transform& X_WA, const Shape& b, const Transform& X_WB, double margin,
                           ContactManifold& out) {
  if (!(margin >= 0.0)) {
    std::ostringstream message;
    message << "collide: margin must be non-negative, got " << margin;
    throw std::invalid_argument(message.str());
  }
  out.clear();
  std::visit([&](const auto& shape_a, const auto& shape_b) { detail::collide_shapes(shape_a, X_WA, shape_b, X_WB, margin, out); }, a, b);
}

PARTRACE_DECL DistanceResult signed_distance(const Shape& a, const Transform& X_WA, const Shape& b, const Transform& X_WB) {
  return std::visit([&](const auto& shape_a, const auto& shape_b) { return detail::shape_signed_distance(shape_a, X_WA, shape_b, X_WB); },
                    a, b);
}

}  // namespace partrace::geometry
