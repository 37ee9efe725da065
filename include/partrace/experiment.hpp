#pragma once
/// \file
/// What an experiment binary needs, and no more: building a model (math, multibody, geometry,
/// sim), particles with their distributions, and `io::run_experiment`. It leaves out the
/// analysis, file and report internals, the searches' own headers, the contact solvers' and the
/// MJCF loader's public API; `<partrace/partrace.hpp>` has everything. Together with
/// PARTRACE_SEPARATE_COMPILATION (compilation.hpp) it is the quick-to-compile way to write one.

#include <partrace/version.hpp>

#include <partrace/geometry.hpp>
#include <partrace/io/experiment.hpp>
#include <partrace/math.hpp>
#include <partrace/multibody.hpp>
#include <partrace/particle.hpp>
#include <partrace/sampling.hpp>
#include <partrace/sim.hpp>
