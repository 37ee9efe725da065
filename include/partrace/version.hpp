#pragma once
/// \file
/// partrace's version. CMake reads the three numbers below, so this header is the one place they live.

#define PARTRACE_VERSION_MAJOR 0
#define PARTRACE_VERSION_MINOR 1
#define PARTRACE_VERSION_PATCH 0

namespace partrace {

/// The library version as numbers, for run-time reports (e.g. `summary.json`).
struct Version {
  int major;
  int minor;
  int patch;
};

/// The version of the headers this translation unit was compiled against.
inline constexpr Version version{PARTRACE_VERSION_MAJOR, PARTRACE_VERSION_MINOR, PARTRACE_VERSION_PATCH};

}  // namespace partrace
