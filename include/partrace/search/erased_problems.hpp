#pragma once
/// \file
/// One type for every limit state and one for every tracing boundary problem, so that the
/// estimators and the boundary search are compiled once for all models (with
/// PARTRACE_SEPARATE_COMPILATION, in the separately compiled library) instead of once per
/// particle type in every translation unit. A wrapped problem gives the same answers, bit for
/// bit: the wrapper only forwards each call (one indirect call per evaluation, which traces a
/// whole particle).
///
/// ```cpp
/// const search::AnyLimitState limit_state{search::ParticleLimitState<P>(particle, seed)};
/// const search::FailureProbability p = search::subset_simulation(limit_state, options);
/// ```

#include <partrace/compilation.hpp>
#include <partrace/search/cross_entropy.hpp>
#include <partrace/search/limit_state.hpp>
#include <partrace/search/particle_boundaries.hpp>
#include <partrace/search/subset_simulation.hpp>

#include <concepts>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace partrace::search {

/// Any LimitState behind one interface (see the file comment); holds a copy of the wrapped one.
class AnyLimitState {
 public:
  template <LimitState L>
    requires(!std::same_as<std::remove_cvref_t<L>, AnyLimitState>)
  explicit AnyLimitState(L limit_state) : dimensions_(limit_state.dimensions()), inner_(std::make_shared<Holder<L>>(std::move(limit_state))) {}

  std::size_t dimensions() const { return dimensions_; }  ///< coordinates of z
  /// The wrapped limit state's margin at z for evaluation `index`.
  double margin(std::span<const double> z, std::size_t index) const { return inner_->margin(z, index); }

 private:
  struct Interface {
    virtual ~Interface() = default;
    virtual double margin(std::span<const double> z, std::size_t index) const = 0;
  };
  template <class L>
  struct Holder final : Interface {
    explicit Holder(L wrapped) : limit_state(std::move(wrapped)) {}
    double margin(std::span<const double> z, std::size_t index) const override { return limit_state.margin(z, index); }
    L limit_state;
  };

  std::size_t dimensions_;
  std::shared_ptr<const Interface> inner_;
};

/// Any TracingBoundaryProblem behind one interface (see the file comment); holds a copy of the
/// wrapped one.
class AnyTracingBoundaryProblem {
 public:
  template <TracingBoundaryProblem B>
    requires(!std::same_as<std::remove_cvref_t<B>, AnyTracingBoundaryProblem>)
  explicit AnyTracingBoundaryProblem(B problem) : dimensions_(problem.dimensions()), inner_(std::make_shared<Holder<B>>(std::move(problem))) {}

  std::size_t dimensions() const { return dimensions_; }  ///< coordinates of a point
  /// The label at point x with the noise streams of `index`.
  std::string label(std::span<const double> x, std::size_t index) const { return inner_->label(x, index); }
  /// The label of a finished trace.
  std::string label(const Trace& trace) const { return inner_->label(trace); }
  /// The trace at point x with the noise streams of `index`.
  Trace trace(std::span<const double> x, std::size_t index) const { return inner_->trace(x, index); }

 private:
  struct Interface {
    virtual ~Interface() = default;
    virtual std::string label(std::span<const double> x, std::size_t index) const = 0;
    virtual std::string label(const Trace& trace) const = 0;
    virtual Trace trace(std::span<const double> x, std::size_t index) const = 0;
  };
  template <class B>
  struct Holder final : Interface {
    explicit Holder(B wrapped) : problem(std::move(wrapped)) {}
    std::string label(std::span<const double> x, std::size_t index) const override { return problem.label(x, index); }
    std::string label(const Trace& trace) const override { return problem.label(trace); }
    Trace trace(std::span<const double> x, std::size_t index) const override { return problem.trace(x, index); }
    B problem;
  };

  std::size_t dimensions_;
  std::shared_ptr<const Interface> inner_;
};

#ifdef PARTRACE_SEPARATE_COMPILATION
// Instantiated once, in the separately compiled library (impl/erased_problems.ipp).
extern template FailureProbability subset_simulation<AnyLimitState>(const AnyLimitState&, const SubsetSimulationOptions&);
extern template FailureProbability cross_entropy<AnyLimitState>(const AnyLimitState&, const CrossEntropyOptions&);
extern template std::vector<BoundaryPoint> trace_boundaries<AnyTracingBoundaryProblem>(const AnyTracingBoundaryProblem&,
                                                                                      const std::vector<Trace>&, const BoundaryOptions&);
#endif

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/erased_problems.ipp>
#endif
