#pragma once
/// \file
/// Every definition of the sim layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/sim/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/sim/impl/free_body.ipp>
#include <partrace/sim/impl/state.ipp>
#include <partrace/sim/impl/world.ipp>
