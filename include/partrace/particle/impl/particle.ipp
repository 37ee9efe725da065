#pragma once
/// \file
/// Definitions of partrace/particle/particle.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/particle.hpp>

namespace partrace {

PARTRACE_DECL void ParticleOptions::validate() const {
  auto positive = [](const char* name, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      std::ostringstream message;
      message << "ParticleOptions: " << name << " must be positive and finite, got " << value;
      throw std::invalid_argument(message.str());
    }
  };
  auto within = [](const char* name, double value, double low, double high, const char* why) {
    if (!(value >= low && value <= high)) {
      std::ostringstream message;
      message << "ParticleOptions: " << name << " = " << value << " is outside [" << low << ", " << high << "]: " << why;
      throw std::invalid_argument(message.str());
    }
  };
  positive("duration", duration);
  positive("time_step", time_step);
  positive("telemetry_period", telemetry_period);
  positive("pose_period", pose_period);
  within("duration", duration, 0.0, max_duration, "the loop's time resolution is 1e-12 of the duration");
  within("time_step", time_step, min_time_step, max_time_step, "rigid contact needs steps of at most 20 ms");
  within("telemetry samples (duration / telemetry_period)", duration / telemetry_period, 0.0, max_telemetry_samples,
         "raise telemetry_period");
  sensor_noise.validate();
  control_lag.validate();
  if (command_capacity < 1 || command_capacity > 1'000'000) {
    throw std::invalid_argument("ParticleOptions: command_capacity must be in [1, 1e6], got " + std::to_string(command_capacity));
  }
  if (event_capacity < 0 || event_capacity > 100'000'000) {
    throw std::invalid_argument("ParticleOptions: event_capacity must be in [0, 1e8], got " + std::to_string(event_capacity));
  }
}

}  // namespace partrace
