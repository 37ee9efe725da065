#pragma once
/// \file
/// The narrow phase: contact points and signed distance of any two placed shapes.
///
/// Pairs with a closed-form test (halfspace_pairs.hpp, pair_tests.hpp, box_box.hpp) use it, in
/// either argument order; every other pair of bounded shapes goes through the general convex
/// pair (convex_pair.hpp: GJK when apart, MPR when overlapping). Conventions are those of
/// contact_point.hpp: world frame, metres, normals from A toward B. Nothing here allocates.

#include <partrace/compilation.hpp>
#include <partrace/geometry/box_box.hpp>
#include <partrace/geometry/contact_point.hpp>
#include <partrace/geometry/convex_pair.hpp>
#include <partrace/geometry/halfspace_pairs.hpp>
#include <partrace/geometry/pair_tests.hpp>
#include <partrace/geometry/shapes.hpp>

#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

namespace partrace::geometry {

namespace detail {

/// True when a closed-form test exists for shape A (first) with shape B (second).
template <typename A, typename B>
concept has_pair_test = requires(const A& a, const B& b, const Transform& X, double margin, ContactManifold& out) {
  collide_pair(a, X, b, X, margin, out);
};

template <typename A, typename B>
inline constexpr bool both_half_spaces = std::is_same_v<A, HalfSpace> && std::is_same_v<B, HalfSpace>;

/// Adds the contacts of `a` with `b` to `out`, swapping to a (B, A) test when only that exists.
template <typename A, typename B>
void collide_shapes(const A& a, const Transform& X_WA, const B& b, const Transform& X_WB, double margin,
                    ContactManifold& out) {
  if constexpr (both_half_spaces<A, B>) {
    return;  // two unbounded solids: no meaningful contact
  } else if constexpr (has_pair_test<A, B>) {
    collide_pair(a, X_WA, b, X_WB, margin, out);
  } else if constexpr (has_pair_test<B, A>) {
    const int first_new = out.count;
    collide_pair(b, X_WB, a, X_WA, margin, out);
    // The (B, A) test reports normals from B toward A; positions and distances do not depend on the order.
    for (int i = first_new; i < out.count; ++i) out.points[i].normal = -out.points[i].normal;
  } else {
    collide_convex(a, X_WA, b, X_WB, margin, out);
  }
}

template <typename A, typename B>
DistanceResult shape_signed_distance(const A& a, const Transform& X_WA, const B& b, const Transform& X_WB) {
  if constexpr (both_half_spaces<A, B>) {
    throw std::invalid_argument("signed_distance: both shapes are half-spaces, whose distance is undefined");
  } else if constexpr (std::is_same_v<A, Box> && std::is_same_v<B, Box>) {
    return box_box_signed_distance(a, X_WA, b, X_WB);
  } else if constexpr (has_pair_test<A, B> || has_pair_test<B, A>) {
    // Closed-form tests report exact distances; with an unbounded margin the deepest point is the answer.
    ContactManifold contacts;
    collide_shapes(a, X_WA, b, X_WB, std::numeric_limits<double>::infinity(), contacts);
    return DistanceResult::of(contacts.deepest());
  } else {
    return convex_signed_distance(a, X_WA, b, X_WB);
  }
}

}  // namespace detail

/// Replaces the contents of `out` with every contact point of shape `a` at pose `X_WA` and shape
/// `b` at `X_WB` whose signed distance is below `margin` (m, >= 0; points with 0 <= distance <
/// margin are speculative contacts for a velocity-level solver). Two half-spaces give nothing.
/// Throws std::invalid_argument if `margin` is negative or not a number.
PARTRACE_DECL void collide(const Shape& a, const Transform& X_WA, const Shape& b, const Transform& X_WB, double margin,
                           ContactManifold& out);

/// The signed distance of shape `a` at `X_WA` and shape `b` at `X_WB`, with witness points and
/// the normal from A toward B (world, m): exact for the closed-form pairs and for separated
/// shapes (GJK), MPR's estimate for overlapping general convex pairs; for penetrating boxes, the
/// deepest point of the clipped contact patch. Throws std::invalid_argument when both are half-spaces.
PARTRACE_DECL DistanceResult signed_distance(const Shape& a, const Transform& X_WA, const Shape& b, const Transform& X_WB);

}  // namespace partrace::geometry

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/geometry/impl/narrow_phase.ipp>
#endif
