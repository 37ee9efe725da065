#pragma once
/// \file
/// How partrace's non-template functions are compiled.
///
/// By default partrace is header-only: every function is defined in its header (its body in
/// the layer's `impl/*.ipp`, which the header includes) and marked `inline`. A project that
/// defines `PARTRACE_SEPARATE_COMPILATION` in every translation unit gets the declarations only
/// and compiles the bodies once, in one source file that includes
/// `<partrace/separate_compilation.hpp>` (CMake: link `partrace::compiled`, which does both).
/// A translation unit then compiles only the templates it instantiates, which cuts its compile
/// time several-fold (see scripts/compile-times).

#ifdef PARTRACE_SEPARATE_COMPILATION
/// Marks a function whose body is compiled once, in the separately compiled library.
#define PARTRACE_DECL
#else
/// Marks a function whose body is in a header, included in every translation unit.
#define PARTRACE_DECL inline
#endif
