#pragma once
/// \file
/// Definitions of partrace/search/stopping_rule.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/search/stopping_rule.hpp>

namespace partrace::search {

PARTRACE_DECL void StoppingRule::validate() const {
  if (!(interval_width > 0.0 && interval_width < 1.0)) {
    throw std::invalid_argument("until-ci: the interval width must be in (0, 1), got " + std::to_string(interval_width));
  }
}

PARTRACE_DECL double success_interval_width(std::size_t successes, std::size_t failures) {
  if (successes + failures == 0) return 1.0;
  const analysis::ProportionInterval interval = analysis::wilson_interval(successes, successes + failures);
  return interval.high - interval.low;
}

}  // namespace partrace::search
