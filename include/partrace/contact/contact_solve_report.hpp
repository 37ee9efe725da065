#pragma once
/// \file
/// What a contact solver reports about one solve (`ContactSolveReport`, each solver's
/// `SolverAttempt`) and what the stepper needs from a solver (the `ContactSolver` concept).

#include <partrace/compilation.hpp>
#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/lcp.hpp>

#include <array>
#include <concepts>
#include <string>
#include <string_view>

namespace partrace::contact {

/// What one solver did with a contact problem.
struct SolverAttempt {
  std::string_view solver;                        ///< "lemke" or "pgs"
  LcpStatus status = LcpStatus::invalid_input;    ///< how it ended (PGS: solved or max_iterations)
  double residual = 0.0;                          ///< its residual (see each solver)
  int iterations = 0;                             ///< pivots (Lemke) or sweeps (PGS)
  bool accepted = false;                          ///< the residual passed the solver's tolerance
};

/// What a contact solver reports about one solve.
struct ContactSolveReport {
  bool solved = false;     ///< the impulses passed the residual check
  double residual = 0.0;   ///< the accepted (or last) solver's residual (see each solver)
  int iterations = 0;      ///< pivots (Lemke) or sweeps (PGS)
  bool fell_back = false;  ///< a fallback solver produced the accepted answer
  std::array<SolverAttempt, 3> attempts{};  ///< each solver tried, in order
  int attempt_count = 0;                    ///< entries of `attempts` in use

  /// Appends `attempt` (beyond three, the last entry is replaced).
  void add(const SolverAttempt& attempt);

  /// Each solver's outcome, e.g. "lemke: ray_termination, residual 0.03 after 40 iterations,
  /// rejected; pgs: ...". Allocates: for failure messages, not the step loop.
  std::string describe() const;
};

/// What the stepper needs from a contact solver: made from the problem's capacities, it writes
/// `problem.impulse()` and says whether the answer is accepted.
template <typename Solver>
concept ContactSolver = requires(Solver solver, ContactProblem& problem) {
  { Solver(problem) };
  { solver.solve(problem) } -> std::same_as<ContactSolveReport>;
};

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/contact_solve_report.ipp>
#endif
