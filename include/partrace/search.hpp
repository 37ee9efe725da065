#pragma once
/// \file
/// The search layer: adaptive studies built on particles — rare-event estimators of failure
/// probability (subset simulation, cross-entropy importance sampling) in the standard-normal
/// space of a model's distributions, bifurcation-boundary search by bisection with the same noise
/// streams, and the stopping rule on interval width.

#include <partrace/search/boundary_search.hpp>
#include <partrace/search/cross_entropy.hpp>
#include <partrace/search/design_boundaries.hpp>
#include <partrace/search/failure_probability.hpp>
#include <partrace/search/limit_state.hpp>
#include <partrace/search/particle_boundaries.hpp>
#include <partrace/search/standard_normal_space.hpp>
#include <partrace/search/stopping_rule.hpp>
#include <partrace/search/subset_simulation.hpp>
