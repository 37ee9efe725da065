#pragma once
/// \file
/// Internal: penetration of two overlapping convex sets by libccd's Minkowski Portal Refinement
/// (MPR). MPR works on the stack (libccd's GJK+EPA allocates its polytope, so partrace does not
/// use it). libccd must be built in double precision.

#include <partrace/math/frames.hpp>

#include <ccd/ccd.h>

#include <type_traits>

namespace partrace::geometry::detail {

static_assert(std::is_same_v<ccd_real_t, double>, "partrace needs libccd built with CCD_DOUBLE (double precision).");

/// A convex set as libccd sees it: a world support function and a point inside the set.
template <typename Support>
struct CcdConvex {
  const Support& support;  ///< callable Vector3(const Vector3& direction), world frame, m
  Vector3 interior_point;  ///< world, m
};

template <typename Support>
void ccd_support(const void* object, const ccd_vec3_t* direction, ccd_vec3_t* point) {
  const auto& convex = *static_cast<const CcdConvex<Support>*>(object);
  const Vector3 p = convex.support(Vector3(direction->v[0], direction->v[1], direction->v[2]));
  point->v[0] = p.x();
  point->v[1] = p.y();
  point->v[2] = p.z();
}

template <typename Support>
void ccd_interior_point(const void* object, ccd_vec3_t* point) {
  const auto& convex = *static_cast<const CcdConvex<Support>*>(object);
  point->v[0] = convex.interior_point.x();
  point->v[1] = convex.interior_point.y();
  point->v[2] = convex.interior_point.z();
}

/// How deep two convex sets A and B overlap (world frame).
struct Penetration {
  bool overlapping = false;           ///< false when MPR found the sets apart (other fields unset)
  double depth = 0.0;                 ///< m, >= 0: translating B by depth * direction separates them
  Vector3 direction = Vector3::Zero();  ///< unit from A toward B, or zero when depth is 0
  Vector3 position = Vector3::Zero();   ///< m: midway between the deepest points of A and B
};

/// Accuracy and budget of the MPR search.
inline constexpr double mpr_tolerance = 1e-9;             ///< m, on the portal's distance to the origin
inline constexpr unsigned long mpr_max_iterations = 200;  ///< portal refinements

/// Penetration of A into B by MPR; each set is a world support function plus an interior point.
template <typename SupportA, typename SupportB>
Penetration mpr_penetration(const SupportA& support_a, const Vector3& interior_of_a, const SupportB& support_b,
                            const Vector3& interior_of_b) {
  const CcdConvex<SupportA> a{support_a, interior_of_a};
  const CcdConvex<SupportB> b{support_b, interior_of_b};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = &ccd_support<SupportA>;
  ccd.support2 = &ccd_support<SupportB>;
  ccd.center1 = &ccd_interior_point<SupportA>;
  ccd.center2 = &ccd_interior_point<SupportB>;
  ccd.mpr_tolerance = mpr_tolerance;
  ccd.max_iterations = mpr_max_iterations;
  ccd_real_t depth = 0.0;
  ccd_vec3_t direction;
  ccd_vec3_t position;
  Penetration result;
  if (ccdMPRPenetration(&a, &b, &ccd, &depth, &direction, &position) != 0) return result;
  result.overlapping = true;
  result.depth = depth;
  result.direction = Vector3(direction.v[0], direction.v[1], direction.v[2]);
  result.position = Vector3(position.v[0], position.v[1], position.v[2]);
  return result;
}

}  // namespace partrace::geometry::detail
