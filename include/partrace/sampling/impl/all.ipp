#pragma once
/// \file
/// Every definition of the sampling layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/sampling/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/sampling/detail/impl/deterministic_math.ipp>
#include <partrace/sampling/detail/impl/invalid_argument.ipp>
#include <partrace/sampling/impl/axis_error.ipp>
#include <partrace/sampling/impl/halton_design.ipp>
#include <partrace/sampling/impl/latin_hypercube.ipp>
#include <partrace/sampling/impl/normal.ipp>
#include <partrace/sampling/impl/random_stream.ipp>
#include <partrace/sampling/impl/runtime_fields.ipp>
#include <partrace/sampling/impl/uniform.ipp>
