#pragma once
/// \file
/// Definitions of partrace/contact/contact_settings.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/contact_settings.hpp>

namespace partrace::contact {

PARTRACE_DECL void ContactSettings::validate() const {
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

}  // namespace partrace::contact
