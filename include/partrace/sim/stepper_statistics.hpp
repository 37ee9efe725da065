#pragma once
/// \file
/// `StepperStatistics`: the counters a TimeStepper keeps over its life (steps, mini-steps, cuts,
/// solves and their fallbacks, events).

namespace partrace {

/// Counters a stepper keeps over its life.
struct StepperStatistics {
  long steps = 0;                ///< calls of step / do_step that succeeded
  long substeps = 0;             ///< mini-steps taken
  long time_of_impact_cuts = 0;  ///< mini-steps cut at a time of impact
  long contact_solves = 0;       ///< contact problems solved (with at least one row)
  long solver_fallbacks = 0;     ///< solves answered by the fallback solver
  long solver_failures = 0;      ///< solves that no solver answered
  long solver_iterations = 0;    ///< pivots and sweeps of every solver tried, summed
  long inelastic_resolves = 0;   ///< impacts solved again without restitution, whose bounce would have added energy
  long elastic_kept = 0;         ///< of those, the ones no solver answered, where the elastic answer stood
  long midpoint_sweeps = 0;      ///< fixed-point sweeps of the mid-velocity bias forces
  long midpoint_split = 0;       ///< free velocities whose mid-velocity iteration needed sub-intervals (fast spin)
  long midpoint_unconverged = 0; ///< free velocities whose mid-velocity iteration did not converge (explicit bias used)
  long predicted_contacts = 0;   ///< contact points added where a touching pair turned into itself (TimeStepper::add_predicted_contacts)
  long events = 0;               ///< contact events emitted
  int most_contacts = 0;         ///< largest number of contact points in one mini-step
};

}  // namespace partrace
