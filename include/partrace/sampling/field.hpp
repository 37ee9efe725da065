#pragma once
/// \file
/// `field<&Params::member>("name", distribution)`: binds a distribution to one member of a
/// model's `Params` struct, at compile time.
///
/// The member may be a `double`, a fixed-size Eigen vector of doubles (`Vector3`), or a
/// `std::array` of these. The distribution applies to the whole member when it can sample that
/// type (`conical_axis_error` for a `Vector3` axis), otherwise to each element in index order
/// (`normal_relative(0.05)` on a `std::array<double, 4>`, or on each component of a `Vector3`).
/// A `std::array` holding one distribution per element binds element-wise instead. Values are
/// named `name`, `name[i]`, `name[i][j]`, ... in traces. `PARTRACE_FIELD(Params, member, dist)`
/// writes the member's own name as the field's name.

#include <partrace/sampling/named_value.hpp>
#include <partrace/sampling/concepts.hpp>
#include <partrace/sampling/detail/field_parts.hpp>
#include <partrace/sampling/detail/invalid_argument.hpp>
#include <partrace/sampling/random_stream.hpp>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace partrace::sampling {

namespace detail {

/// The class and value type of a pointer to data member `Value Class::*`.
template <class MemberPointer>
struct member_traits;
template <class Class, class Value>
struct member_traits<Value Class::*> {
  using class_type = Class;
  using value_type = Value;
};

/// A field's name, stored in the binding itself (so it cannot dangle and the binding stays a
/// literal type): 1 to 63 characters.
class FieldName {
 public:
  /// Longest name accepted, in characters.
  static constexpr std::size_t capacity = 63;

  /// Throws if `name` is empty or longer than `capacity`.
  constexpr FieldName(std::string_view name) : size_(name.size()) {  // implicit: made from string literals
    if (name.empty()) invalid_argument("field: the name of a field must not be empty");
    if (name.size() > capacity) {
      invalid_argument("field: the name '" + std::string(name) + "' is longer than " + std::to_string(capacity) +
                       " characters");
    }
    for (std::size_t i = 0; i < name.size(); ++i) characters_[i] = name[i];
  }
  /// The name.
  constexpr std::string_view view() const { return {characters_.data(), size_}; }

 private:
  std::array<char, capacity + 1> characters_{};
  std::size_t size_;
};

}  // namespace detail

/// A distribution `D` bound to the member `Member` (a `&Params::member`) under a name.
template <auto Member, class D>
class FieldBinding {
  static_assert(std::is_member_object_pointer_v<decltype(Member)>,
                "field<&Params::member>: the template argument must be a pointer to a data member of the model's "
                "Params struct, e.g. field<&Walker::Params::leg_length>(\"leg_length\", normal_relative(0.05))");

 public:
  /// The struct the member belongs to.
  using params_type = typename detail::member_traits<decltype(Member)>::class_type;
  /// The member's type.
  using value_type = typename detail::member_traits<decltype(Member)>::value_type;
  /// The distribution's type.
  using distribution_type = D;
  /// The bound member, `&Params::member`.
  static constexpr auto member = Member;

  static_assert(!std::is_member_object_pointer_v<decltype(Member)> ||
                    detail::binds<detail::SampleLeaf, D, value_type>(),
                "field<&Params::member>(name, distribution): the distribution cannot sample this member. A field's "
                "distribution must provide sample(RandomStream&, const T& nominal) for the member's type T (double, or "
                "Vector3 for conical_axis_error), or for its elements when T is a std::array or an Eigen vector; or be "
                "a std::array with one such distribution per element");

  /// Binds `distribution` under `name`; throws if the name is empty or over 63 characters.
  constexpr FieldBinding(std::string_view name, const D& distribution) : name_(name), distribution_(distribution) {}

  /// The field's name, as values are named in traces.
  constexpr std::string_view name() const { return name_.view(); }
  /// The bound distribution.
  constexpr const D& distribution() const { return distribution_; }
  /// Number of doubles in the member (1 for a double, 3 for a Vector3, ...).
  static constexpr std::size_t value_count() { return detail::scalar_count<value_type>(); }

  /// Sets `params.*member` to a draw given `nominal.*member`, parts in index order. An invalid
  /// nominal makes the distribution throw; the message is then prefixed with the field's name.
  void sample_into(RandomStream& stream, const params_type& nominal, params_type& params) const {
    auto draw = [&stream](const auto& distribution, const auto& nominal_part, auto& part) {
      part = distribution.sample(stream, nominal_part);
    };
    try {
      detail::for_each_part<detail::SampleLeaf>(distribution_, nominal.*Member, params.*Member, draw);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("field '" + std::string(name()) + "': " + error.what());
    }
  }

  /// Appends the member's value in `params`, flattened and named.
  void append_values(const params_type& params, std::vector<NamedValue>& values) const {
    detail::append_named_values(std::string(name()), params.*Member, values);
  }

 private:
  detail::FieldName name_;
  D distribution_;
};

/// Binds `distribution` to the member `Member` of a model's Params, named `name` in traces:
/// `field<&Walker::Params::leg_length>("leg_length", normal_relative(0.05))`.
template <auto Member, class D>
constexpr FieldBinding<Member, D> field(std::string_view name, const D& distribution) {
  return FieldBinding<Member, D>(name, distribution);
}

}  // namespace partrace::sampling

namespace partrace {
using sampling::field;
using sampling::FieldBinding;
}  // namespace partrace

/// `field<&Params::member>("member", distribution)`, with the member's own name as the field's.
#define PARTRACE_FIELD(Params, member, ...) ::partrace::sampling::field<&Params::member>(#member, __VA_ARGS__)
