#pragma once
/// \file
/// The numbers that tune the contact engine, validated when a World is made.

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
  void validate() const {
    const FieldCheck check("ContactSettings");
    check.within("friction_edges", friction_edges, 4, 64);
    check.non_negative("margin", margin);
    check.require(margin <= 1.0, "margin", margin, "at most 1 m (a speculative band, not a search radius)");
    check.positive("touch_distance", touch_distance);
    check.require(touch_distance <= 1e-2, "touch_distance", touch_distance,
                  "at most 0.01 m (it is also the accepted penetration at a first contact)");
    check.within("stabilization", stabilization, 0.0, 1.0);
    check.non_negative("max_correction_speed", max_correction_speed);
    check.non_negative("restitution_threshold", restitution_threshold);
    check.positive("slip_speed", slip_speed);
    check.non_negative("impulse_threshold", impulse_threshold);
    check.require(max_contacts >= 1 && max_contacts <= 4096, "max_contacts", max_contacts,
                  "a value in [1, 4096] (the dense contact problem is reserved up front)");
    check.within("max_substeps", max_substeps, 1, 1e6);
    check.positive("min_substep", min_substep);
    check.require(min_substep <= 1e-3, "min_substep", min_substep, "at most 1e-3 s");
    check.non_negative("regularization", regularization);
    check.require(regularization <= 1e-2, "regularization", regularization, "at most 1e-2 (relative: more softens every contact visibly)");
    check.require(margin >= touch_distance, "margin", margin, "margin >= touch_distance");
  }
};

}  // namespace partrace::contact
