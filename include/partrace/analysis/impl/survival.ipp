#pragma once
/// \file
/// Definitions of partrace/analysis/survival.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/survival.hpp>

namespace partrace::analysis {

PARTRACE_DECL double SurvivalCurve::at(double time) const {
  const auto after = std::upper_bound(times.begin(), times.end(), time);
  if (after == times.begin()) return 1.0;
  return survival[static_cast<std::size_t>(after - times.begin()) - 1];
}

PARTRACE_DECL SurvivalCurve kaplan_meier(std::vector<SurvivalObservation> observations) {
  for (const SurvivalObservation& observation : observations) {
    if (!(std::isfinite(observation.time) && observation.time >= 0.0)) {
      throw std::invalid_argument("kaplan_meier: times must be finite and at least 0");
    }
  }
  std::sort(observations.begin(), observations.end(),
            [](const SurvivalObservation& a, const SurvivalObservation& b) { return a.time < b.time; });
  SurvivalCurve curve;
  curve.times.push_back(0.0);
  curve.survival.push_back(1.0);
  double survival = 1.0;
  std::size_t at_risk = observations.size();
  for (std::size_t first = 0; first < observations.size();) {
    std::size_t last = first;
    std::size_t failures = 0;
    while (last < observations.size() && observations[last].time == observations[first].time) {
      if (observations[last].failed) ++failures;
      ++last;
    }
    if (failures > 0) {
      survival *= 1.0 - static_cast<double>(failures) / static_cast<double>(at_risk);
      if (observations[first].time == 0.0) {
        curve.survival.front() = survival;
      } else {
        curve.times.push_back(observations[first].time);
        curve.survival.push_back(survival);
      }
    }
    at_risk -= last - first;
    first = last;
  }
  curve.horizon = observations.empty() ? 0.0 : observations.back().time;
  return curve;
}

PARTRACE_DECL double restricted_mean(const SurvivalCurve& curve) {
  double area = 0.0;
  for (std::size_t i = 0; i < curve.times.size(); ++i) {
    const double until = i + 1 < curve.times.size() ? curve.times[i + 1] : curve.horizon;
    area += curve.survival[i] * std::max(0.0, until - curve.times[i]);
  }
  return area;
}

PARTRACE_DECL std::optional<double> median_survival(const SurvivalCurve& curve) {
  for (std::size_t i = 0; i < curve.times.size(); ++i) {
    if (curve.survival[i] <= 0.5) return curve.times[i];
  }
  return std::nullopt;
}

}  // namespace partrace::analysis
