#pragma once
/// \file
/// The bodies of partrace's non-template functions, for the one source file of a project that
/// compiles them (every translation unit of the project defines PARTRACE_SEPARATE_COMPILATION;
/// see compilation.hpp). CMake projects inside partrace's tree link `partrace::compiled` instead.
///
/// ```cpp
/// // partrace.cpp, compiled with -DPARTRACE_SEPARATE_COMPILATION like the rest of the project
/// #include <partrace/separate_compilation.hpp>
/// ```

#include <partrace/analysis/impl/all.ipp>
#include <partrace/contact/impl/all.ipp>
#include <partrace/geometry/impl/all.ipp>
#include <partrace/io/impl/all.ipp>
#include <partrace/multibody/impl/all.ipp>
#include <partrace/particle/impl/all.ipp>
#include <partrace/sampling/impl/all.ipp>
#include <partrace/search/impl/all.ipp>
#include <partrace/sim/impl/all.ipp>
