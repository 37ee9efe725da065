#pragma once
/// \file
/// How a step ended, and the exception that carries a failure through Boost.Odeint.

#include <stdexcept>
#include <string>
#include <string_view>

namespace partrace {

/// The outcome of one step.
enum class StepStatus {
  ok,                          ///< the state advanced
  non_finite_state,            ///< q or v (or the dynamics) became non-finite; the state was not advanced
  contact_solver_failure,      ///< no contact solver produced a checked answer; the state was not advanced
  contact_capacity_exceeded,   ///< more contact points than ContactSettings::max_contacts; the state was not advanced
  invalid_time_step,           ///< dt was not positive and finite
  invalid_state,               ///< the state is no configuration of the model (a free joint's quaternion not unit); not advanced
};

/// The name of a status, as written in reports.
constexpr std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::ok: return "ok";
    case StepStatus::non_finite_state: return "non_finite_state";
    case StepStatus::contact_solver_failure: return "contact_solver_failure";
    case StepStatus::contact_capacity_exceeded: return "contact_capacity_exceeded";
    case StepStatus::invalid_time_step: return "invalid_time_step";
    case StepStatus::invalid_state: return "invalid_state";
  }
  return "unknown";
}

/// Thrown by `do_step` (the Boost.Odeint entry point, which cannot return a status) when a step
/// fails; `step` returns the status instead.
class StepFailure : public std::runtime_error {
 public:
  StepFailure(StepStatus status, double time, const std::string& detail)
      : std::runtime_error(std::string("step at t = ") + std::to_string(time) + " s failed: " + std::string(to_string(status)) +
                           (detail.empty() ? "" : " (" + detail + ")")),
        status_(status),
        time_(time) {}
  /// Why the step failed.
  StepStatus status() const { return status_; }
  /// Simulated time at the start of the failed step, s.
  double time() const { return time_; }

 private:
  StepStatus status_;
  double time_;
};

}  // namespace partrace
