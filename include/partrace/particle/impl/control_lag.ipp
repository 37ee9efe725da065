#pragma once
/// \file
/// Definitions of partrace/particle/control_lag.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/particle/control_lag.hpp>

namespace partrace {

PARTRACE_DECL void ControlLag::validate() const {
  auto check = [](const char* name, double value) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      std::ostringstream message;
      message << "ControlLag: " << name << " must be finite and >= 0, got " << value;
      throw std::invalid_argument(message.str());
    }
  };
  check("delay", delay);
  check("jitter", jitter);
}

PARTRACE_DECL void CommandPipeline::release(double now) {
  while (count_ > 0 && times_[head_] <= now) {
    active_ = commands_.col(head_);
    head_ = (head_ + 1) % static_cast<int>(times_.size());
    --count_;
  }
}

}  // namespace partrace
