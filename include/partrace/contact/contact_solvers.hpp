#pragma once
/// \file
/// Contact solvers: policies that find the impulses of a ContactProblem.
///
/// - `LemkeContactSolver` (the reference): writes the Stewart-Trinkle / Anitescu-Potra linear
///   complementarity problem with a polyhedral friction cone of k edges and solves it exactly
///   with Lemke's method.
/// - `PgsContactSolver` (for speed, pgs_contact_solver.hpp): warm-started blocked projected
///   Gauss-Seidel on the same cone, one contact at a time (normal impulse, then the tangential
///   impulse that solves the contact's friction subproblem on the friction polygon exactly).
/// - `FallbackContactSolver<Primary, Secondary>`: tries Primary, checks it, and on failure runs
///   Secondary; fallbacks are counted.
///
/// Every result is accepted by its residual alone: an answer within tolerance is accepted
/// whatever way the solver ended, and one outside tolerance is never reported solved. The report
/// keeps each solver's own outcome, so a failure message can say what every solver did.

#include <partrace/compilation.hpp>
#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/contact_solve_report.hpp>
#include <partrace/contact/lemke.hpp>
#include <partrace/contact/pgs_contact_solver.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::contact {

/// The reference solver: Stewart-Trinkle LCP with k friction edges, solved by Lemke's method.
///
/// Unknowns z = [normal impulses (contacts, then limits); edge impulses beta (k per contact);
/// gamma (one per contact, the sliding-speed multiplier)]. Conditions: normal rows
/// J_n v+ - target >= 0; edge rows d_j . v_t+ + gamma >= 0; gamma rows mu lambda_n - sum beta >= 0;
/// each complementary to its unknown. Accepted when the relative residual (LcpResult, measured on
/// the equilibrated LCP, so independent of units and scale) is at most `tolerance`, whatever
/// Lemke's termination status; the report's residual is that relative residual.
class LemkeContactSolver {
 public:
  /// Reserves the LCP workspace for the problem's capacity, or for `max_contacts` (>= 1) contacts
  /// when that is fewer: a problem with more active contacts is then not attempted (its report
  /// says too_large). `tolerance` (finite, > 0) bounds the relative residual of an accepted answer.
  explicit LemkeContactSolver(const ContactProblem& problem, double tolerance = 1e-6, int max_contacts = std::numeric_limits<int>::max());

  /// Solves `problem` and writes its impulses (normal and tangential per contact).
  ContactSolveReport solve(ContactProblem& problem);

 private:
  static double checked_tolerance(double tolerance);
  static int checked_max_contacts(int max_contacts);
  static int lcp_size(int contacts, int limits, int edges) { return contacts * (edges + 2) + limits; }
  // Normal unknowns are the limits (rows 0 .. nl-1), then one per contact (its normal row).
  static int row_of_normal(const ContactProblem& problem, int i);

  void build(const ContactProblem& problem, int nc, int nl, int n);

  int edges_;
  double tolerance_;
  int max_contacts_;
  int capacity_;
  LemkeSolver lemke_;
  Eigen::MatrixXd matrix_;
  Eigen::VectorXd offset_;
  Eigen::VectorXd solution_;
  Eigen::VectorXd cosines_;
  Eigen::VectorXd sines_;
};


/// Tries `Primary`; if its answer fails the check, runs `Secondary` and reports `fell_back`.
template <typename Primary, typename Secondary>
class FallbackContactSolver {
 public:
  explicit FallbackContactSolver(const ContactProblem& problem) : primary_(problem), secondary_(problem) {}

  /// Solves with the primary solver, then the secondary if needed.
  ContactSolveReport solve(ContactProblem& problem) {
    const ContactSolveReport first = primary_.solve(problem);
    if (first.solved) return first;
    ContactSolveReport second = secondary_.solve(problem);
    ContactSolveReport combined = first;
    for (int k = 0; k < second.attempt_count; ++k) combined.add(second.attempts[k]);
    combined.solved = second.solved;
    combined.residual = second.residual;
    combined.iterations = second.iterations;
    combined.fell_back = true;
    return combined;
  }

 private:
  Primary primary_;
  Secondary secondary_;
};

/// Projected Gauss-Seidel that accepts a residual up to 1e-4 of the impulse scale (a velocity
/// error of 0.01 % of what the impulses stop): the last resort of FastContactSolver, for the few
/// problems (a box's redundant corners under a changing push) on which the sweeps stall just above
/// their own tolerance and Lemke's best answer just above its own. 500 sweeps from the warm start,
/// then up to 5000 from zero impulses: a box's four coplanar corners leave its Delassus operator
/// six directions that only the regularisation holds (condition numbers near 1e7), where the
/// sweeps from a stale warm start stall and from zero converge in hundreds to a few thousand
/// sweeps (the drops of seed 18's scene fuzz 2938, 2999 and 8716, whose Lemke paths end on a ray).
class TolerantPgsContactSolver : public PgsContactSolver {
 public:
  explicit TolerantPgsContactSolver(const ContactProblem& problem)
      : PgsContactSolver(problem, {.max_sweeps = 500, .tolerance = 1e-4, .cold_restart_sweeps = 5000}) {}
};

/// Projected Gauss-Seidel with 64 sweeps (its active-set solve tried after 8, 16, 32 and 64):
/// the first stage of FastContactSolver, past which Lemke's method is the cheaper way to an answer
/// (a walker's foot sliding into an impact can take PGS hundreds of sweeps).
class QuickPgsContactSolver : public PgsContactSolver {
 public:
  explicit QuickPgsContactSolver(const ContactProblem& problem) : PgsContactSolver(problem, {.max_sweeps = 64}) {}
};

/// Solves each contact island of a problem (ContactProblem::island_count: the kinematic trees that
/// contacts join, whose rows do not couple) on its own with `Inner`, in an island workspace;
/// a problem of one island goes to `Inner` as it is. Each island's answer is accepted by Inner's
/// own check, relative to that island's impulse scale. The report is solved when every island
/// was; its residual is the largest, its iterations and each attempt's iterations are summed over
/// the islands, and the attempts' statuses are those of the first island that failed (else of
/// the island that needed most attempts).
template <ContactSolver Inner>
class IslandContactSolver {
 public:
  explicit IslandContactSolver(const ContactProblem& problem) : island_(ContactProblem::island_workspace(problem)), inner_(problem) {}

  /// Solves `problem` island by island.
  ContactSolveReport solve(ContactProblem& problem) {
    if (problem.island_count() <= 1) return inner_.solve(problem);
    ContactSolveReport combined{true, 0.0, 0, false};
    std::array<int, 3> iterations{};
    bool failure_kept = false;
    for (int island = 0; island < problem.island_count(); ++island) {
      if (!island_.load_island(problem, island)) continue;
      const ContactSolveReport report = inner_.solve(island_);
      island_.store_island(problem);
      combined.residual = std::max(combined.residual, report.residual);
      combined.iterations += report.iterations;
      combined.fell_back = combined.fell_back || report.fell_back;
      for (int k = 0; k < report.attempt_count; ++k) iterations[k] += report.attempts[k].iterations;
      if (!failure_kept && (!report.solved || report.attempt_count > combined.attempt_count)) {
        combined.attempts = report.attempts;
        combined.attempt_count = report.attempt_count;
        failure_kept = !report.solved;
      }
      combined.solved = combined.solved && report.solved;
    }
    for (int k = 0; k < combined.attempt_count; ++k) combined.attempts[k].iterations = iterations[k];
    return combined;
  }

 private:
  ContactProblem island_;
  Inner inner_;
};

/// Lemke's method on problems of up to twelve contacts (an LCP of 72 unknowns with four friction
/// edges, plus the limits): the second stage of FastContactSolver. Its workspace grows as the
/// square of the LCP (a walker's 16-contact capacity would take 220 kB per stepper, most of a
/// particle's memory) and its pivoting as the cube. The problems that reach it past the sweeps
/// are a few contacts turning over at an impact, or a humanoid's limbs landing (10 contacts and 6
/// limits, which the tolerant sweeps do not settle); a larger problem goes on to
/// TolerantPgsContactSolver.
class SmallLemkeContactSolver : public LemkeContactSolver {
 public:
  /// Contacts a problem may have for this stage to try it.
  static constexpr int most_contacts = 12;
  explicit SmallLemkeContactSolver(const ContactProblem& problem) : LemkeContactSolver(problem, 1e-6, most_contacts) {}
};

/// The reference: Lemke's method, with projected Gauss-Seidel when Lemke fails its check.
using ReferenceContactSolver = FallbackContactSolver<LemkeContactSolver, PgsContactSolver>;
/// The fast choice: warm-started projected Gauss-Seidel with its active-set solve (64 sweeps); Lemke's method
/// when that does not converge (on up to twelve contacts, SmallLemkeContactSolver); and, when
/// neither meets its tolerance, TolerantPgsContactSolver.
using FastContactSolver = FallbackContactSolver<QuickPgsContactSolver, FallbackContactSolver<SmallLemkeContactSolver, TolerantPgsContactSolver>>;
/// What a TimeStepper and a Particle use unless told otherwise: FastContactSolver, island by island.
using DefaultContactSolver = IslandContactSolver<FastContactSolver>;

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/contact_solvers.ipp>
#endif
