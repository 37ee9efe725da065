#pragma once
/// \file
/// The sampling layer: reproducible random streams, the distributions of uncertain parameters
/// and noise, their binding to the fields of a model's `Params` at compile time, and the grid,
/// quasi-random and Latin-hypercube designs for stability maps and sensitivity studies.
///
/// Everything lives in `partrace::sampling`; the names a user writes (`RandomStream`,
/// `StreamId`, `normal`, `truncated_normal`, `normal_relative`, `offset_normal`, `log_normal`,
/// `uniform`, `uniform_relative`, `offset_uniform`, `constant`, `conical_axis_error`, `field`,
/// `distributions`, `grid_design`, `halton_design`, `latin_hypercube`, `design_fields`, the
/// concepts `Distribution`, `QuantileDistribution` and `ParameterDistributions`, ...) are also
/// declared in `partrace` itself, so `using namespace partrace;` is enough. The distribution
/// classes themselves (`Normal`, `Uniform`, ...) are spelled with `sampling::`.

#include <partrace/sampling/axis_error.hpp>
#include <partrace/sampling/concepts.hpp>
#include <partrace/sampling/design_fields.hpp>
#include <partrace/sampling/distribution_set.hpp>
#include <partrace/sampling/field.hpp>
#include <partrace/sampling/grid_design.hpp>
#include <partrace/sampling/halton_design.hpp>
#include <partrace/sampling/latin_hypercube.hpp>
#include <partrace/sampling/normal.hpp>
#include <partrace/sampling/random_stream.hpp>
#include <partrace/sampling/uniform.hpp>
