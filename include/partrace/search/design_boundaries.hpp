#pragma once
/// \file
/// Boundaries along *design* parameters: fields of a model's Params that its distributions do not
/// sample, such as a policy's step height or a gain, which an experiment varies from group to group.
/// For each given particle, its sampled truth and its noise streams are kept and only the design
/// values change, along the segment from `DesignSegment::from` to `to`; where the two ends behave
/// differently the segment is bisected (find_boundaries on those two points) until the switch is
/// bracketed. So each particle gets its own switching design value: over a sample of particles,
/// their distribution is the distribution of the switch, and the fraction of particles whose switch
/// lies beyond a design value d is what plain Monte Carlo at d estimates (when each particle switches
/// once along the segment). Each point also lists the contact pairs that appear or disappear across
/// the switch.
///
/// The labels are any function of a trace: `outcome_label`, or a contact-sequence label such as
/// `touch_label("obstacle")` (search/particle_boundaries.hpp).

#include <partrace/compilation.hpp>
#include <partrace/search/boundary_search.hpp>
#include <partrace/search/detail/parallel_map.hpp>
#include <partrace/search/particle_boundaries.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace partrace::search {

/// A straight segment of design values (raw units, one entry per design coordinate).
struct DesignSegment {
  std::vector<double> from;  ///< one end
  std::vector<double> to;    ///< the other end

  /// Throws std::invalid_argument unless both ends have the same, non-zero size and finite values.
  void validate() const;
};

/// One particle with its design values as the coordinates: `label(design, index)` is the label of
/// the particle's truth with `set_design(truth, design)` applied (and its nominal, so that a
/// controller made from the nominal follows the design), traced with the noise streams of `index`
/// of an ensemble seeded with `seed`. Holds a reference to the particle: keep it alive.
template <class P, class SetDesign, class Labeller>
class DesignBoundaryProblem {
 public:
  using params_type = typename P::params_type;

  DesignBoundaryProblem(const P& particle, std::uint64_t seed, params_type truth, std::size_t dimensions, SetDesign set_design, Labeller labeller)
      : particle_(&particle), seed_(seed), truth_(std::move(truth)), dimensions_(dimensions), set_design_(std::move(set_design)),
        labeller_(std::move(labeller)) {}

  std::size_t dimensions() const { return dimensions_; }  ///< design coordinates
  /// The trace with design values `design` and the noise streams of `index`: the design is set in
  /// the truth (which the physics sees) and in the nominal (from which the controller is made).
  Trace trace(std::span<const double> design, std::size_t index) const {
    params_type nominal = particle_->nominal();
    set_design_(nominal, design);
    params_type truth = truth_;
    set_design_(truth, design);
    return P(particle_->distributions(), nominal, particle_->options()).run(truth, seed_, index);
  }
  /// Its label.
  std::string label(std::span<const double> design, std::size_t index) const { return labeller_(trace(design, index)); }

 private:
  const P* particle_;
  std::uint64_t seed_;
  params_type truth_;
  std::size_t dimensions_;
  SetDesign set_design_;
  Labeller labeller_;
};

/// A particle whose two ends of a design segment share a label.
struct UnswitchedParticle {
  std::size_t index = 0;  ///< the particle
  std::string label;      ///< its label at both ends
};

/// The switches of every particle along a design segment.
struct DesignBoundaries {
  std::vector<BoundaryPoint> points;                  ///< one per particle whose two ends differ, in the order of the traces given
  std::vector<UnswitchedParticle> same_at_both_ends;  ///< the particles whose ends share a label (no switch searched)
  std::size_t simulations = 0;                        ///< traces computed, the two ends included
};

/// For each of `traces` (particles of `particle`, seeded with `seed`): its truth
/// (`particle.true_parameters(seed, index)`), traced at both ends of `segment` with
/// `set_design(Params&, std::span<const double>)` applied and labelled by `labeller(const Trace&)
/// -> std::string`; where the labels differ, the switch bisected to `options.tolerance` (in units
/// of the segment's extent in each coordinate, so 0.02 is 2 % of it), with the contact pairs that
/// appear or disappear across it. The particles are searched on `options.threads` threads; the
/// result does not depend on their number. Throws std::invalid_argument for a bad segment or options.
template <class P, class SetDesign, class Labeller>
DesignBoundaries design_boundaries(const P& particle, std::uint64_t seed, const std::vector<Trace>& traces, const DesignSegment& segment,
                                   const SetDesign& set_design, const Labeller& labeller, const BoundaryOptions& options) {
  segment.validate();
  options.validate();
  const std::size_t d = segment.from.size();
  std::vector<double> scales(d, 1.0);
  for (std::size_t i = 0; i < d; ++i) {
    if (segment.to[i] != segment.from[i]) scales[i] = std::abs(segment.to[i] - segment.from[i]);
  }
  BoundaryOptions one_pair = options;
  one_pair.max_pairs = 1;
  one_pair.threads = 1;
  struct Found {
    std::optional<BoundaryPoint> point;
    std::string shared_label;
    std::size_t simulations = 0;
  };
  std::vector<Found> found(traces.size());
  detail::parallel_for(traces.size(), options.threads, [&](std::size_t k) {
    const std::size_t index = traces[k].index;
    const DesignBoundaryProblem<P, std::decay_t<SetDesign>, std::decay_t<Labeller>> problem(particle, seed, particle.true_parameters(seed, index), d, set_design, labeller);
    const std::string from_label = problem.label(std::span<const double>(segment.from), index);
    const std::string to_label = problem.label(std::span<const double>(segment.to), index);
    found[k].simulations = 2;
    found[k].shared_label = from_label;
    if (from_label == to_label) return;
    const std::vector<LabelledPoint> ends{{segment.from, from_label, index}, {segment.to, to_label, index}};
    std::vector<BoundaryPoint> boundary = find_boundaries(problem, ends, scales, one_pair);
    if (boundary.empty()) return;
    BoundaryPoint& point = boundary.front();
    point.differing_events = differing_contacts(problem.trace(std::span<const double>(point.inside), index),
                                                problem.trace(std::span<const double>(point.outside), index));
    found[k].simulations += point.evaluations + 2;
    found[k].point = std::move(point);
  });
  DesignBoundaries result;
  for (std::size_t k = 0; k < traces.size(); ++k) {
    result.simulations += found[k].simulations;
    if (found[k].point) {
      result.points.push_back(std::move(*found[k].point));
    } else {
      result.same_at_both_ends.push_back({traces[k].index, std::move(found[k].shared_label)});
    }
  }
  return result;
}

}  // namespace partrace::search

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/search/impl/design_boundaries.ipp>
#endif
