#pragma once
/// \file
/// Checks of a parameter struct's fields, for the `validate()` a model's Params provides. Each
/// check throws std::invalid_argument naming the struct, the field and its value, e.g.
/// "walker::Params: m1 = -1 is invalid; need a finite value > 0"; array and vector fields are
/// checked element by element and named with their index, "hip_length[2]".
///
///     const FieldCheck check("arm::Params");
///     check.positive("ball_mass", ball_mass);
///     check.non_negative("joint_damping", joint_damping);
///     check.require(r < l, "r", r, "a foot radius smaller than the leg length l");
///     check.nested("contact", contact);  // runs contact.validate(), prefixing its message

#include <partrace/math/frames.hpp>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace partrace {

class FieldCheck {
 public:
  /// `owner` names the checked struct in every message ("walker::Params").
  explicit FieldCheck(std::string owner) : owner_(std::move(owner)) {}

  /// Throws "owner: field = value is invalid; need <need>".
  [[noreturn]] void fail(std::string_view field, double value, std::string_view need) const {
    std::ostringstream message;
    message << owner_ << ": " << field << " = " << value << " is invalid; need " << need;
    throw std::invalid_argument(message.str());
  }

  /// Throws unless `condition` holds; `need` says what a valid value is.
  void require(bool condition, std::string_view field, double value, std::string_view need) const {
    if (!condition) fail(field, value, need);
  }

  /// A finite value (each element, for an array or Vector3).
  template <typename Value>
  void finite(std::string_view field, const Value& value) const {
    each(field, value, [&](std::string_view name, double x) { require(std::isfinite(x), name, x, "a finite value"); });
  }

  /// A finite value > 0 (each element).
  template <typename Value>
  void positive(std::string_view field, const Value& value) const {
    each(field, value, [&](std::string_view name, double x) { require(std::isfinite(x) && x > 0.0, name, x, "a finite value > 0"); });
  }

  /// A finite value >= 0 (each element).
  template <typename Value>
  void non_negative(std::string_view field, const Value& value) const {
    each(field, value, [&](std::string_view name, double x) { require(std::isfinite(x) && x >= 0.0, name, x, "a finite value >= 0"); });
  }

  /// A value in the closed interval [low, high] (each element).
  template <typename Value>
  void within(std::string_view field, const Value& value, double low, double high) const {
    each(field, value, [&](std::string_view name, double x) {
      if (!(x >= low && x <= high)) {
        std::ostringstream need;
        need << "a value in [" << low << ", " << high << "]";
        fail(name, x, need.str());
      }
    });
  }

  /// Runs `settings.validate()` and rethrows its std::invalid_argument as "owner: field: <its message>".
  template <typename Settings>
  void nested(std::string_view field, const Settings& settings) const {
    try {
      settings.validate();
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(owner_ + ": " + std::string(field) + ": " + error.what());
    }
  }

 private:
  // Calls check(name, x) for a scalar, or for each element of a Vector3 or a range of scalars
  // with the element's index in its name.
  template <typename Value, typename Check>
  static void each(std::string_view field, const Value& value, Check&& check) {
    if constexpr (std::is_arithmetic_v<Value>) {
      check(field, static_cast<double>(value));
    } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<Value>, Value>) {
      for (Eigen::Index i = 0; i < value.size(); ++i) check(indexed(field, static_cast<std::size_t>(i)), value(i));
    } else {
      std::size_t i = 0;
      for (const auto& element : value) check(indexed(field, i++), static_cast<double>(element));
    }
  }

  static std::string indexed(std::string_view field, std::size_t i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

  std::string owner_;
};

}  // namespace partrace
