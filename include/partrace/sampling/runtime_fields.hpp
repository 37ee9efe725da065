#pragma once
/// \file
/// `RuntimeFields`: distributions bound to parameters by name at run time, for models whose
/// parameters are only known once a file is read (an imported MJCF model's `mjcf::Params`).
///
/// ```cpp
/// partrace::RuntimeFields uncertainty;
/// uncertainty.bind("torso.mass", partrace::normal_relative(0.1))
///            .bind("floor.friction", partrace::parse_distribution("uniform(0.6, 1.0)"));
/// uncertainty.validate(nominal);   // unknown names throw here, listing the nearest ones
/// using P = Particle<MjcfModel, RuntimeFields, HoldKeyframe>;
/// ```
///
/// The parameters type must be `RuntimeNamedParams`: `names()`, `value(i)`, `set(i, value)` and
/// `index_of(name)` (which throws for an unknown name). A bound name that is not a parameter
/// binds every parameter called `name[k]` ("torso.com" binds torso.com[0..2]), each drawn on its
/// own from the same distribution. Draws happen in binding order, each group in index order, so a
/// stream keyed (seed, index, StreamId::parameters) always gives the same parameters.

#include <partrace/compilation.hpp>
#include <partrace/sampling/concepts.hpp>
#include <partrace/sampling/named_value.hpp>
#include <partrace/sampling/normal.hpp>
#include <partrace/sampling/random_stream.hpp>
#include <partrace/sampling/uniform.hpp>

#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::sampling {

/// Parameters addressed by name at run time (see the file comment).
template <class P>
concept RuntimeNamedParams = std::copy_constructible<P> && requires(P& params, const P& constant, std::size_t index, double value,
                                                                     std::string_view name) {
  { constant.names() } -> std::convertible_to<const std::vector<std::string>&>;
  { constant.value(index) } -> std::convertible_to<double>;
  { constant.index_of(name) } -> std::convertible_to<std::size_t>;
  params.set(index, value);
};

/// A scalar distribution of any type, kept with the text that describes it.
class RuntimeDistribution {
 public:
  /// Wraps `distribution` (anything with `double sample(RandomStream&, double nominal) const`);
  /// `text` names it in messages. Implicit, so a distribution binds as it is.
  template <class D>
    requires Distribution<D, double>
  RuntimeDistribution(const D& distribution, std::string text = "bound distribution")
      : sample_([distribution](RandomStream& stream, double nominal) { return distribution.sample(stream, nominal); }),
        text_(std::move(text)) {}

  /// A draw given the parameter's nominal value.
  double sample(RandomStream& stream, double nominal) const { return sample_(stream, nominal); }
  /// How it was written, e.g. "normal_relative(0.05)".
  const std::string& text() const { return text_; }

 private:
  std::function<double(RandomStream&, double)> sample_;
  std::string text_;
};

/// Reads a distribution written as in C++: `normal(mean, sigma)`, `truncated_normal(mean, sigma[,
/// k])`, `normal_relative(fraction[, k])`, `offset_normal(sigma)`, `log_normal(mu, sigma)`,
/// `uniform(low, high)`, `uniform_relative(fraction)`, `offset_uniform(half_width)`,
/// `constant(value)`. Throws std::invalid_argument naming the text and what is accepted.
PARTRACE_DECL RuntimeDistribution parse_distribution(std::string_view text);

/// Distributions bound to parameter names at run time; models `ParameterDistributions` for any
/// `RuntimeNamedParams` (see the file comment).
class RuntimeFields {
 public:
  /// Binds `distribution` to the parameter `name` (or to the group `name[k]`). Names are checked
  /// against a model by `validate` and `sample`.
  RuntimeFields& bind(std::string name, RuntimeDistribution distribution);

  /// Number of bound names.
  std::size_t size() const { return bindings_.size(); }

  /// Throws std::invalid_argument, listing the nearest names, if a bound name is not in `params`.
  template <RuntimeNamedParams P>
  void validate(const P& params) const {
    for (const Binding& binding : bindings_) indices(params, binding.name);
  }

  /// The true parameters of a particle: `nominal` with every bound parameter drawn.
  template <RuntimeNamedParams P>
  P sample(RandomStream& stream, const P& nominal) const {
    P params = nominal;
    for (const Binding& binding : bindings_) {
      for (const std::size_t index : indices(nominal, binding.name)) {
        try {
          params.set(index, binding.distribution.sample(stream, nominal.value(index)));
        } catch (const std::invalid_argument& error) {
          throw std::invalid_argument("parameter '" + nominal.names()[index] + "' (" + binding.distribution.text() + "): " + error.what());
        }
      }
    }
    return params;
  }

  /// The bound parameters' values in `params`, named, in binding order.
  template <RuntimeNamedParams P>
  std::vector<NamedValue> values(const P& params) const {
    std::vector<NamedValue> named;
    for (const Binding& binding : bindings_) {
      for (const std::size_t index : indices(params, binding.name)) named.push_back({params.names()[index], params.value(index)});
    }
    return named;
  }

 private:
  struct Binding {
    std::string name;
    RuntimeDistribution distribution;
  };

  template <RuntimeNamedParams P>
  static std::vector<std::size_t> indices(const P& params, const std::string& name) {
    const std::vector<std::string>& names = params.names();
    std::vector<std::size_t> found;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return {i};
      if (names[i].size() > name.size() && names[i].compare(0, name.size(), name) == 0 && names[i][name.size()] == '[') found.push_back(i);
    }
    if (found.empty()) params.index_of(name);  // throws, naming the nearest parameters
    return found;
  }

  std::vector<Binding> bindings_;
};

}  // namespace partrace::sampling

namespace partrace {
using sampling::parse_distribution;
using sampling::RuntimeDistribution;
using sampling::RuntimeFields;
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/sampling/impl/runtime_fields.ipp>
#endif
