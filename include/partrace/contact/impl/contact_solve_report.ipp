#pragma once
/// \file
/// Definitions of partrace/contact/contact_solve_report.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/contact_solve_report.hpp>

namespace partrace::contact {

PARTRACE_DECL void ContactSolveReport::add(const SolverAttempt& attempt) {
  if (attempt_count < static_cast<int>(attempts.size())) {
    attempts[attempt_count++] = attempt;
  } else {
    attempts.back() = attempt;
  }
}

PARTRACE_DECL std::string ContactSolveReport::describe() const {
  std::string text;
  for (int k = 0; k < attempt_count; ++k) {
    const SolverAttempt& attempt = attempts[k];
    if (!text.empty()) text += "; ";
    text += std::string(attempt.solver) + ": " + std::string(to_string(attempt.status)) + ", residual " +
            detail::format_number(attempt.residual) + " after " + std::to_string(attempt.iterations) + " iterations, " +
            (attempt.accepted ? "accepted" : "rejected");
  }
  return text.empty() ? "residual " + detail::format_number(residual) + " after " + std::to_string(iterations) + " iterations" : text;
}

}  // namespace partrace::contact
