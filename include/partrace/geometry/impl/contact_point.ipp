#pragma once
/// \file
/// Definitions of partrace/geometry/contact_point.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/geometry/contact_point.hpp>

namespace partrace::geometry {

PARTRACE_DECL void ContactManifold::add(const ContactPoint& point) {
  if (count < capacity) {
    points[count++] = point;
    return;
  }
  int shallowest = 0;
  for (int i = 1; i < capacity; ++i) {
    if (points[i].distance > points[shallowest].distance) shallowest = i;
  }
  if (point.distance < points[shallowest].distance) points[shallowest] = point;
}

PARTRACE_DECL const ContactPoint& ContactManifold::deepest() const {
  int best = 0;
  for (int i = 1; i < count; ++i) {
    if (points[i].distance < points[best].distance) best = i;
  }
  return points[best];
}

}  // namespace partrace::geometry
