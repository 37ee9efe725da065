#pragma once
/// \file
/// The numbers that tune the contact engine, validated when a World is made.

#include <partrace/compilation.hpp>
#include <partrace/math/field_check.hpp>

namespace partrace::contact {

/// Contact-engine settings. Lengths in metres, speeds in m/s, times in seconds.
struct ContactSettings {
  int friction_edges = 4;                 ///< edges of the polyhedral Coulomb cone (>= 4)
  double margin = 2e-3;                   ///< pairs closer than this enter the contact problem as speculative constraints
  double touch_distance = 1e-5;           ///< a contact point this close (or carrying impulse) touches; also the time-of-impact tolerance
  double stabilization = 0.2;             ///< fraction of a penetration removed per step (velocity-level Baumgarte)
  double max_correction_speed = 0.5;      ///< cap on the separation speed used to remove penetration
  double restitution_threshold = 1e-2;    ///< impacts slower than this are plastic whatever the restitution
  double slip_speed = 1e-4;               ///< tangential speed above which a touching contact slides
  double impulse_threshold = 1e-12;       ///< normal impulses (N s) above this count as carrying load
  int max_contacts = 64;                  ///< contact points the problem can hold (capacity, reserved up front)
  int max_substeps = 64;                  ///< time-of-impact cuts allowed in one step before the rest is taken whole
  double min_substep = 1e-7;              ///< shortest mini-step a time-of-impact cut may take
  double regularization = 1e-6;           ///< diagonal regularisation of each contact, relative to its own inverse effective mass (see ContactProblem)
  bool continuous_collision = true;       ///< cut steps at times of impact (conservative advancement)

  /// Throws std::invalid_argument naming the first setting out of range.
  void validate() const;
};

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/contact_settings.ipp>
#endif
