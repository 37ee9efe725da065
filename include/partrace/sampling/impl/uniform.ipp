#pragma once
/// \file
/// Definitions of partrace/sampling/uniform.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/uniform.hpp>

namespace partrace::sampling {

PARTRACE_DECL double Uniform::quantile(double unit, double /*nominal*/) const {
  detail::require_probability("uniform", unit);
  return std::fma(high_ - low_, unit, low_);
}

PARTRACE_DECL double UniformRelative::quantile(double unit, double nominal) const {
  detail::require_probability("uniform_relative", unit);
  detail::require_finite_nominal("uniform_relative", nominal);
  return std::fma(fraction_ * std::abs(nominal), 2.0 * unit - 1.0, nominal);
}

PARTRACE_DECL double OffsetUniform::quantile(double unit, double nominal) const {
  detail::require_probability("offset_uniform", unit);
  detail::require_finite_nominal("offset_uniform", nominal);
  return std::fma(half_width_, 2.0 * unit - 1.0, nominal);
}

}  // namespace partrace::sampling
