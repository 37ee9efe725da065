#pragma once
/// \file
/// Internal: how a distribution reaches the parts of a `Params` field. A field's value is a
/// `double`, a fixed-size Eigen vector of doubles (`Vector3`), or a `std::array` of any of these.
/// A distribution applies to the whole value if it can (a `conical_axis_error` to a `Vector3`),
/// otherwise element by element (a `normal` to each entry of an array or vector); a `std::array`
/// of distributions with one per element applies element-wise at the outermost level.

#include <partrace/sampling/named_value.hpp>
#include <partrace/sampling/concepts.hpp>

#include <Eigen/Core>

#include <array>
#include <concepts>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace partrace::sampling::detail {

template <class T>
inline constexpr bool is_std_array = false;
template <class E, std::size_t N>
inline constexpr bool is_std_array<std::array<E, N>> = true;

/// A fixed-size Eigen column vector of doubles (Vector3, Vector6, ...).
template <class T>
concept FixedEigenVector = requires {
  typename T::Scalar;
  T::RowsAtCompileTime;
  T::ColsAtCompileTime;
} && std::is_base_of_v<Eigen::MatrixBase<T>, T> && std::same_as<typename T::Scalar, double> &&
                           T::ColsAtCompileTime == 1 && (T::RowsAtCompileTime > 0);

/// A value made of elements: a `std::array` or a fixed-size Eigen vector.
template <class T>
concept Composite = is_std_array<T> || FixedEigenVector<T>;

template <class T>
struct composite_traits;
template <class E, std::size_t N>
struct composite_traits<std::array<E, N>> {
  using element = E;
  static constexpr std::size_t size = N;
};
template <FixedEigenVector T>
struct composite_traits<T> {
  using element = double;
  static constexpr std::size_t size = static_cast<std::size_t>(T::RowsAtCompileTime);
};

/// Element `i` of a composite value, as a reference.
template <class T>
constexpr decltype(auto) element(T& value, std::size_t i) {
  if constexpr (is_std_array<std::remove_const_t<T>>) {
    return (value[i]);
  } else {
    return (value[static_cast<Eigen::Index>(i)]);
  }
}

/// Number of doubles in a value of type T (0 if T is not a field type).
template <class T>
consteval std::size_t scalar_count() {
  if constexpr (std::same_as<T, double>) {
    return 1;
  } else if constexpr (Composite<T>) {
    return composite_traits<T>::size * scalar_count<typename composite_traits<T>::element>();
  } else {
    return 0;
  }
}

/// A std::array of distributions with one per element of T.
template <class D, class T>
concept PerElement = Composite<T> && is_std_array<D> && std::tuple_size_v<D> == composite_traits<T>::size;

/// Leaf rule for sampling: the distribution samples the part whole.
struct SampleLeaf {
  template <class D, class T>
  static constexpr bool accepts = Distribution<D, T>;
};

/// Leaf rule for designs: the part is a double and the distribution has a quantile.
struct QuantileLeaf {
  template <class D, class T>
  static constexpr bool accepts = std::same_as<T, double> && QuantileDistribution<D>;
};

/// Whether `Leaf` reaches every part of a T with distribution D.
template <class Leaf, class D, class T>
consteval bool binds() {
  if constexpr (Leaf::template accepts<D, T>) {
    return true;
  } else if constexpr (PerElement<D, T>) {
    return binds<Leaf, typename D::value_type, typename composite_traits<T>::element>();
  } else if constexpr (Composite<T>) {
    return binds<Leaf, D, typename composite_traits<T>::element>();
  } else {
    return false;
  }
}

/// Calls `visit(leaf_distribution, nominal_part, value_part)` on every leaf part in order
/// (element 0 first, depth first). Expects `binds<Leaf, D, T>()`.
template <class Leaf, class D, class T, class Visit>
void for_each_part(const D& distribution, const T& nominal, T& value, Visit& visit) {
  if constexpr (Leaf::template accepts<D, T>) {
    visit(distribution, nominal, value);
  } else {
    using Element = typename composite_traits<T>::element;
    for (std::size_t i = 0; i < composite_traits<T>::size; ++i) {
      const Element& nominal_element = element(nominal, i);
      Element& value_element = element(value, i);
      if constexpr (PerElement<D, T>) {
        for_each_part<Leaf>(distribution[i], nominal_element, value_element, visit);
      } else {
        for_each_part<Leaf>(distribution, nominal_element, value_element, visit);
      }
    }
  }
}

/// Appends `value` flattened to doubles, named `name`, `name[i]`, `name[i][j]`, ...
template <class T>
void append_named_values(const std::string& name, const T& value, std::vector<NamedValue>& values) {
  if constexpr (std::same_as<T, double>) {
    values.push_back({name, value});
  } else {
    for (std::size_t i = 0; i < composite_traits<T>::size; ++i) {
      append_named_values(name + "[" + std::to_string(i) + "]", element(value, i), values);
    }
  }
}

}  // namespace partrace::sampling::detail
