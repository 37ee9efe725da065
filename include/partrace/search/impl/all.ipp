#pragma once
/// \file
/// Every definition of the search layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/search/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/search/impl/boundary_search.ipp>
#include <partrace/search/impl/cross_entropy.ipp>
#include <partrace/search/impl/design_boundaries.ipp>
#include <partrace/search/impl/erased_problems.ipp>
#include <partrace/search/impl/failure_probability.ipp>
#include <partrace/search/impl/particle_boundaries.ipp>
#include <partrace/search/impl/standard_normal_space.ipp>
#include <partrace/search/impl/stopping_rule.ipp>
#include <partrace/search/impl/subset_simulation.ipp>
