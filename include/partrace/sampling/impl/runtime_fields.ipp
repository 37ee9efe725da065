#pragma once
/// \file
/// Definitions of partrace/sampling/runtime_fields.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sampling/runtime_fields.hpp>

namespace partrace::sampling {

PARTRACE_DECL RuntimeDistribution parse_distribution(std::string_view text) {
  const std::string written(text);
  const std::string accepted =
      "; write one of normal(mean, sigma), truncated_normal(mean, sigma[, k]), normal_relative(fraction[, k]), "
      "offset_normal(sigma), log_normal(mu, sigma), uniform(low, high), uniform_relative(fraction), "
      "offset_uniform(half_width), constant(value)";
  const std::size_t open = written.find('(');
  if (open == std::string::npos || written.back() != ')')
    throw std::invalid_argument("distribution '" + written + "' is not name(arguments)" + accepted);
  const std::string name = written.substr(0, open);
  std::vector<double> arguments;
  const std::string inside = written.substr(open + 1, written.size() - open - 2);
  const char* cursor = inside.c_str();
  while (*cursor != '\0') {
    char* end = nullptr;
    const double value = std::strtod(cursor, &end);
    if (end == cursor) throw std::invalid_argument("distribution '" + written + "' has an argument that is not a number" + accepted);
    arguments.push_back(value);
    cursor = end;
    while (*cursor == ' ') ++cursor;
    if (*cursor == ',') ++cursor;
  }
  auto need = [&](std::size_t low, std::size_t high) {
    if (arguments.size() < low || arguments.size() > high) {
      throw std::invalid_argument("distribution '" + written + "' has " + std::to_string(arguments.size()) + " arguments" + accepted);
    }
  };
  const auto& a = arguments;
  if (name == "normal") return need(2, 2), RuntimeDistribution(normal(a[0], a[1]), written);
  if (name == "truncated_normal") return need(2, 3), RuntimeDistribution(truncated_normal(a[0], a[1], a.size() > 2 ? a[2] : 3.0), written);
  if (name == "normal_relative") return need(1, 2), RuntimeDistribution(normal_relative(a[0], a.size() > 1 ? a[1] : 3.0), written);
  if (name == "offset_normal") return need(1, 1), RuntimeDistribution(offset_normal(a[0]), written);
  if (name == "log_normal") return need(2, 2), RuntimeDistribution(log_normal(a[0], a[1]), written);
  if (name == "uniform") return need(2, 2), RuntimeDistribution(uniform(a[0], a[1]), written);
  if (name == "uniform_relative") return need(1, 1), RuntimeDistribution(uniform_relative(a[0]), written);
  if (name == "offset_uniform") return need(1, 1), RuntimeDistribution(offset_uniform(a[0]), written);
  if (name == "constant") return need(1, 1), RuntimeDistribution(constant(a[0]), written);
  throw std::invalid_argument("distribution '" + written + "' is unknown" + accepted);
}

PARTRACE_DECL RuntimeFields& RuntimeFields::bind(std::string name, RuntimeDistribution distribution) {
  for (const Binding& binding : bindings_) {
    if (binding.name == name) throw std::invalid_argument("RuntimeFields: '" + name + "' is bound twice");
  }
  bindings_.push_back({std::move(name), std::move(distribution)});
  return *this;
}

}  // namespace partrace::sampling
