#pragma once
/// \file
/// Boundary search on particles: the points are particles' true parameters (flattened as
/// `DistributionSet::values` names them), the label of a point is a function of the trace of
/// `particle.run(truth, seed, index)` (its outcome by default, or a contact-sequence label such as
/// `touch_label("obstacle")`), so both ends of a bisection share one particle's sensor noise and
/// lag jitter, and each boundary point reports the contact pairs whose `begin` events appear or
/// disappear between its two sides ("RF/obstacle appears").

#include <partrace/compilation.hpp>
#include <partrace/particle/particle.hpp>
#include <partrace/sampling/detail/field_parts.hpp>
#include <partrace/search/boundary_search.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace partrace::search {

/// `nominal` with the bound fields of `set` set to `values`, flattened in binding order as
/// `set.values(params)` lists them; throws std::invalid_argument for a wrong count.
template <class Set, class Params>
Params params_from_values(const Set& set, const Params& nominal, std::span<const double> values) {
  if (values.size() != Set::value_count()) {
    throw std::invalid_argument("params_from_values: got " + std::to_string(values.size()) + " values, the distributions bind " +
                                std::to_string(Set::value_count()));
  }
  Params params = nominal;
  std::size_t next = 0;
  auto assign = [&](const auto&, const auto&, auto& part) {
    using Part = std::remove_cvref_t<decltype(part)>;
    if constexpr (std::same_as<Part, double>) {
      part = values[next++];
    } else {
      for (Eigen::Index i = 0; i < part.size(); ++i) part[i] = values[next++];
    }
  };
  [&]<std::size_t... Index>(std::index_sequence<Index...>) {
    (([&] {
       const auto& field = set.template binding<Index>();
       using Field = std::remove_cvref_t<decltype(field)>;
       sampling::detail::for_each_part<sampling::detail::SampleLeaf>(field.distribution(), nominal.*Field::member, params.*Field::member, assign);
     }()),
     ...);
  }(std::make_index_sequence<Set::size()>{});
  return params;
}

/// The label of a trace for boundary search: its outcome ("success", "failure",
/// "numerical_failure").
inline std::string outcome_label(const Trace& trace) { return std::string(to_string(trace.outcome)); }

/// A label of a trace for boundary search (called concurrently: keep it free of shared state).
using TraceLabeller = std::function<std::string(const Trace&)>;

/// A contact-sequence label: "touches SHAPE" when a contact of any shape with `shape` begins in the
/// trace, "never touches SHAPE" otherwise; the boundary between the two is where striking the
/// shape turns into clearing it.
PARTRACE_DECL TraceLabeller touch_label(std::string shape);

/// The shape pairs whose contacts begin in `outside` but never in `inside` ("X/Y appears") and the
/// reverse ("X/Y disappears"), in name order.
PARTRACE_DECL std::vector<std::string> differing_contacts(const Trace& inside, const Trace& outside);

/// A particle type as a BoundaryProblem over its flattened true parameters.
template <class P>
class ParticleBoundaryProblem {
 public:
  /// Particles of `particle` with the noise streams of an ensemble seeded with `seed`, labelled by
  /// `labeller`. Holds a reference: keep the particle alive.
  ParticleBoundaryProblem(const P& particle, std::uint64_t seed, TraceLabeller labeller = outcome_label)
      : particle_(&particle), seed_(seed), labeller_(std::move(labeller)) {}

  /// Number of flattened parameter values.
  std::size_t dimensions() const { return std::remove_cvref_t<decltype(particle_->distributions())>::value_count(); }
  /// The trace at parameter values x with the noise streams of `index`.
  Trace trace(std::span<const double> x, std::size_t index) const {
    return particle_->run(params_from_values(particle_->distributions(), particle_->nominal(), x), seed_, index);
  }
  /// The label at x.
  std::string label(std::span<const double> x, std::size_t index) const { return labeller_(trace(x, index)); }
  /// The label of a finished trace.
  std::string label(const Trace& trace) const { return labeller_(trace); }

 private:
  const P* particle_;
  std::uint64_t seed_;
  TraceLabeller labeller_;
};

/// A boundary problem over particles' flattened true parameters that can also trace a point
/// (ParticleBoundaryProblem, or a wrapper of it that records its labels).
template <class B>
concept TracingBoundaryProblem = BoundaryProblem<B> && requires(const B& problem, std::span<const double> x, std::size_t index, const Trace& trace) {
  { problem.trace(x, index) } -> std::convertible_to<Trace>;
  { problem.label(trace) } -> std::convertible_to<std::string>;
};

/// The boundaries between the labels of `traces` under `problem` (see particle_boundaries).
template <TracingBoundaryProblem B>
std::vector<BoundaryPoint> trace_boundaries(const B& problem, const std::vector<Trace>& traces, const BoundaryOptions& options) {
  const std::size_t d = problem.dimensions();
  std::vector<LabelledPoint> points;
  for (const Trace& trace : traces) {
    if (trace.parameters.size() != d) continue;
    LabelledPoint point{std::vector<double>(d), problem.label(trace), trace.index};
    for (std::size_t i = 0; i < d; ++i) point.x[i] = trace.parameters[i].value;
    points.push_back(std::move(point));
  }
  std::vector<double> scales(d, 1.0);
  if (points.size() >= 2) {
    for (std::size_t i = 0; i < d; ++i) {
      double mean = 0.0;
      for (const LabelledPoint& point : points) mean += point.x[i];
      mean /= static_cast<double>(points.size());
      double variance = 0.0;
      for (const LabelledPoint& point : points) variance += (point.x[i] - mean) * (point.x[i] - mean);
      const double deviation = std::sqrt(variance / static_cast<double>(points.size() - 1));
      if (deviation > 1e-12 * std::max(1.0, std::abs(mean))) scales[i] = deviation;
    }
  }
  std::vector<BoundaryPoint> boundaries = find_boundaries(problem, points, scales, options);
  detail::parallel_for(boundaries.size(), options.threads, [&](std::size_t k) {
    BoundaryPoint& boundary = boundaries[k];
    boundary.differing_events = differing_contacts(problem.trace(std::span<const double>(boundary.inside), boundary.index),
                                                   problem.trace(std::span<const double>(boundary.outside), boundary.index));
  });
  return boundaries;
}

/// The boundaries between the labels of `traces` (particles of `particle` seeded with `seed`; by
/// default their outcomes), with the contact differences between each boundary's sides; scales are
/// each parameter's standard deviation over the traces (1 where it does not vary).
template <class P>
std::vector<BoundaryPoint> particle_boundaries(const P& particle, std::uint64_t seed, const std::vector<Trace>& traces,
                                               const BoundaryOptions& options, TraceLabeller labeller = outcome_label) {
  return trace_boundaries(ParticleBoundaryProblem<P>(particle, seed, std::move(labeller)), traces, options);
}

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/particle_boundaries.ipp>
#endif
