#pragma once
// Force-included into every test translation unit (see tests/CMakeLists.txt) before Eigen.
// It makes Eigen report heap allocations even in Release builds: with EIGEN_RUNTIME_NO_MALLOC,
// Eigen checks every allocation with eigen_assert, which NDEBUG would otherwise compile away.
// The handler counts forbidden allocations (allocation_counter.hpp reads the count) and aborts
// on any other failed Eigen assertion, so index and size errors in tests are caught too.

#define EIGEN_RUNTIME_NO_MALLOC

#include <cstddef>

namespace partrace::test {
void eigen_assertion_failed(const char* condition, const char* file, int line);
}  // namespace partrace::test

#define eigen_assert(condition)                                                  \
  do {                                                                           \
    if (!static_cast<bool>(condition)) {                                         \
      ::partrace::test::eigen_assertion_failed(#condition, __FILE__, __LINE__);  \
    }                                                                            \
  } while (false)
