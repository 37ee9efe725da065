#pragma once
/// \file
/// The numbers that tune the contact engine, validated when a World is made.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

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
    auto fail = [](std::string_view field, double value, std::string_view need) {
      std::ostringstream message;
      message << "ContactSettings: " << field << " = " << value << " is invalid; need " << need;
      throw std::invalid_argument(message.str());
    };
    auto non_negative = [&](std::string_view field, double value) {
      if (!(std::isfinite(value) && value >= 0.0)) fail(field, value, "a finite value >= 0");
    };
    auto positive = [&](std::string_view field, double value) {
      if (!(std::isfinite(value) && value > 0.0)) fail(field, value, "a finite value > 0");
    };
    auto at_most = [&](std::string_view field, double value, double bound, std::string_view need) {
      if (!(value <= bound)) fail(field, value, need);
    };
    if (friction_edges < 4) fail("friction_edges", friction_edges, "at least 4");
    at_most("friction_edges", friction_edges, 64, "at most 64");
    non_negative("margin", margin);
    at_most("margin", margin, 1.0, "at most 1 m (a speculative band, not a search radius)");
    positive("touch_distance", touch_distance);
    at_most("touch_distance", touch_distance, 1e-2, "at most 0.01 m (it is also the accepted penetration at a first contact)");
    if (!(stabilization >= 0.0 && stabilization <= 1.0)) fail("stabilization", stabilization, "a value in [0, 1]");
    non_negative("max_correction_speed", max_correction_speed);
    non_negative("restitution_threshold", restitution_threshold);
    positive("slip_speed", slip_speed);
    non_negative("impulse_threshold", impulse_threshold);
    if (max_contacts < 1) fail("max_contacts", max_contacts, "at least 1");
    at_most("max_contacts", max_contacts, 4096, "at most 4096 (the dense contact problem is reserved up front)");
    if (max_substeps < 1) fail("max_substeps", max_substeps, "at least 1");
    at_most("max_substeps", max_substeps, 1e6, "at most 1e6");
    positive("min_substep", min_substep);
    at_most("min_substep", min_substep, 1e-3, "at most 1e-3 s");
    non_negative("regularization", regularization);
    at_most("regularization", regularization, 1e-2, "at most 1e-2 (relative: more softens every contact visibly)");
    if (margin < touch_distance) fail("margin", margin, "margin >= touch_distance");
  }
};

}  // namespace partrace::contact
