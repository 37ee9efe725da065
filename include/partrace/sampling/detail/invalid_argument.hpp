#pragma once
/// \file
/// Internal: the checks and error messages shared by the sampling layer. Each check is usable in a
/// constant expression; a failing check calls a function that is not `constexpr`, so a bad literal
/// stops the compilation there and a bad run-time value throws `std::invalid_argument`.

#include <partrace/compilation.hpp>
#include <charconv>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace partrace::sampling::detail {

/// True unless `value` is NaN or infinite (`std::isfinite` is not `constexpr` in C++20).
constexpr bool is_finite(double value) { return value - value == 0.0; }

/// `value` in its shortest round-trip decimal form ("-0.1", "inf", "nan").
PARTRACE_DECL std::string format_number(double value);

/// Throws `std::invalid_argument("<where>: <requirement>, got <value>")`. Reaching this call in a
/// constant expression is what makes an invalid literal fail to compile.
[[noreturn]] inline void invalid_argument(std::string_view where, std::string_view requirement, double got) {
  throw std::invalid_argument(std::string(where) + ": " + std::string(requirement) + ", got " + format_number(got));
}

/// Throws `std::invalid_argument(message)`; the message is complete as given.
[[noreturn]] inline void invalid_argument(const std::string& message) { throw std::invalid_argument(message); }

/// Requires `value` to be finite.
constexpr void require_finite(std::string_view where, std::string_view name, double value) {
  if (!is_finite(value)) invalid_argument(where, std::string(name) + " must be finite", value);
}

/// Requires `value >= 0` and finite (a standard deviation, a fraction, a half-width).
constexpr void require_non_negative(std::string_view where, std::string_view name, double value) {
  if (!(value >= 0.0 && is_finite(value))) {
    invalid_argument(where, std::string(name) + " must be >= 0 and finite", value);
  }
}

/// Requires `value > 0` (NaN fails; infinity passes), as for a truncation half-width in sigmas.
constexpr void require_positive(std::string_view where, std::string_view name, double value) {
  if (!(value > 0.0)) invalid_argument(where, std::string(name) + " must be > 0", value);
}

/// Requires a finite nominal value, for a distribution placed relative to it.
constexpr void require_finite_nominal(std::string_view where, double nominal) {
  if (!is_finite(nominal)) invalid_argument(where, "the nominal value must be finite", nominal);
}

/// Requires `unit` in [0, 1], the argument of a quantile.
constexpr void require_probability(std::string_view where, double unit) {
  if (!(unit >= 0.0 && unit <= 1.0)) invalid_argument(where, "the quantile's probability must be in [0, 1]", unit);
}

}  // namespace partrace::sampling::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/detail/impl/invalid_argument.ipp>
#endif
