#pragma once
/// \file
/// The geometry layer: shapes, bounding boxes, narrow-phase contacts and signed distance, the
/// collision model of a robot and its environment, the broad phase, and time of impact.

#include <partrace/geometry/aabb.hpp>
#include <partrace/geometry/broad_phase.hpp>
#include <partrace/geometry/collision_model.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/convex_hull.hpp>
#include <partrace/geometry/convex_pair.hpp>
#include <partrace/geometry/gjk_distance.hpp>
#include <partrace/geometry/narrow_phase.hpp>
#include <partrace/geometry/shapes.hpp>
#include <partrace/geometry/time_of_impact.hpp>
