#pragma once
/// \file
/// Definitions of partrace/contact/lcp.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/lcp.hpp>

namespace partrace::contact {
namespace detail {

PARTRACE_DECL std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

PARTRACE_DECL void check_lcp_sizes(std::string_view caller, const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index q_size,
                                   Eigen::Index z_size) {
  const auto shape_of_M = [&] { return std::to_string(M.rows()) + " x " + std::to_string(M.cols()); };
  if (M.rows() != M.cols()) {
    throw std::invalid_argument(std::string(caller) + ": M is " + shape_of_M() + ", expected a square matrix");
  }
  if (q_size != M.rows()) {
    throw std::invalid_argument(std::string(caller) + ": q has size " + std::to_string(q_size) + ", M is " + shape_of_M());
  }
  if (z_size != M.rows()) {
    throw std::invalid_argument(std::string(caller) + ": z has size " + std::to_string(z_size) + ", M is " + shape_of_M());
  }
}

}  // namespace detail
}  // namespace partrace::contact
