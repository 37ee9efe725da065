#pragma once
/// \file
/// Every definition of the geometry layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/geometry/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/geometry/detail/impl/simplex.ipp>
#include <partrace/geometry/impl/aabb.ipp>
#include <partrace/geometry/impl/box_box.ipp>
#include <partrace/geometry/impl/broad_phase.ipp>
#include <partrace/geometry/impl/collision_model.ipp>
#include <partrace/geometry/impl/contact_point.ipp>
#include <partrace/geometry/impl/convex_hull.ipp>
#include <partrace/geometry/impl/convex_pair.ipp>
#include <partrace/geometry/impl/halfspace_pairs.ipp>
#include <partrace/geometry/impl/narrow_phase.ipp>
#include <partrace/geometry/impl/pair_tests.ipp>
#include <partrace/geometry/impl/shapes.ipp>
