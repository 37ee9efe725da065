#pragma once
/// \file
/// Definitions of partrace/search/erased_problems.hpp: the estimators and the boundary search
/// instantiated once for the erased problems, in the separately compiled library. Header-only,
/// each translation unit instantiates what it uses, so there is nothing to define here.

#include <partrace/search/erased_problems.hpp>

#ifdef PARTRACE_SEPARATE_COMPILATION
namespace partrace::search {

template FailureProbability subset_simulation<AnyLimitState>(const AnyLimitState&, const SubsetSimulationOptions&);
template FailureProbability cross_entropy<AnyLimitState>(const AnyLimitState&, const CrossEntropyOptions&);
template std::vector<BoundaryPoint> trace_boundaries<AnyTracingBoundaryProblem>(const AnyTracingBoundaryProblem&, const std::vector<Trace>&,
                                                                               const BoundaryOptions&);

}  // namespace partrace::search
#endif
