#pragma once
/// \file
/// Contact solvers: policies that find the impulses of a ContactProblem.
///
/// - `LemkeContactSolver` (the reference): writes the Stewart-Trinkle / Anitescu-Potra linear
///   complementarity problem with a polyhedral friction cone of k edges and solves it exactly
///   with Lemke's method.
/// - `PgsContactSolver` (for speed): blocked projected Gauss-Seidel on the same cone, one
///   contact at a time (normal impulse, then the tangential impulse projected onto the friction
///   polygon).
/// - `FallbackContactSolver<Primary, Secondary>`: tries Primary, checks it, and on failure runs
///   Secondary; fallbacks are counted.
///
/// Every result is accepted by its residual alone: an answer within tolerance is accepted
/// whatever way the solver ended, and one outside tolerance is never reported solved. The report
/// keeps each solver's own outcome, so a failure message can say what every solver did.

#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/lemke.hpp>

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
  std::array<SolverAttempt, 2> attempts{};  ///< each solver tried, in order
  int attempt_count = 0;                    ///< entries of `attempts` in use

  /// Appends `attempt` (beyond two, the last entry is replaced).
  void add(const SolverAttempt& attempt) {
    if (attempt_count < static_cast<int>(attempts.size())) {
      attempts[attempt_count++] = attempt;
    } else {
      attempts.back() = attempt;
    }
  }

  /// Each solver's outcome, e.g. "lemke: ray_termination, residual 0.03 after 40 iterations,
  /// rejected; pgs: ...". Allocates: for failure messages, not the step loop.
  std::string describe() const {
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
};

/// What the stepper needs from a contact solver: made from the problem's capacities, it writes
/// `problem.impulse()` and says whether the answer is accepted.
template <typename Solver>
concept ContactSolver = requires(Solver solver, ContactProblem& problem) {
  { Solver(problem) };
  { solver.solve(problem) } -> std::same_as<ContactSolveReport>;
};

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
  /// Reserves the LCP workspace for the problem's capacity; `tolerance` (finite, > 0) bounds the
  /// relative residual of an accepted answer.
  explicit LemkeContactSolver(const ContactProblem& problem, double tolerance = 1e-6)
      : edges_(problem.settings().friction_edges),
        tolerance_(checked_tolerance(tolerance)),
        capacity_(lcp_size(problem.contact_capacity(), problem.limit_capacity(), edges_)),
        lemke_(capacity_),
        matrix_(Eigen::MatrixXd::Zero(capacity_, capacity_)),
        offset_(Eigen::VectorXd::Zero(capacity_)),
        solution_(Eigen::VectorXd::Zero(capacity_)),
        cosines_(edges_),
        sines_(edges_) {
    for (int j = 0; j < edges_; ++j) {
      const Eigen::Vector2d edge = cone_edge(j, edges_);
      cosines_(j) = edge.x();
      sines_(j) = edge.y();
    }
  }

  /// Solves `problem` and writes its impulses (normal and tangential per contact).
  ContactSolveReport solve(ContactProblem& problem) {
    const int nc = problem.active_contact_count();
    const int nl = problem.limit_count();
    const int nn = nl + nc;
    const int n = lcp_size(nc, nl, edges_);
    auto impulse = problem.impulse();
    if (problem.active_row_count() == 0) return {true, 0.0, 0, false};
    build(problem, nc, nl, n);
    auto z = solution_.head(n);
    const LcpResult result = lemke_.solve(matrix_.topLeftCorner(n, n), offset_.head(n), z);
    const bool accepted = result.relative_residual <= tolerance_;
    for (int i = 0; i < nn; ++i) impulse(row_of_normal(problem, i)) = z(i);
    for (int c = 0; c < nc; ++c) {
      const auto beta = z.segment(nn + c * edges_, edges_);
      impulse(problem.tangent_row(c)) = beta.dot(cosines_);
      impulse(problem.tangent_row(c) + 1) = beta.dot(sines_);
    }
    ContactSolveReport report{accepted, result.relative_residual, result.iterations, false};
    report.add({"lemke", result.status, result.relative_residual, result.iterations, accepted});
    return report;
  }

 private:
  static double checked_tolerance(double tolerance) {
    if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
      throw std::invalid_argument("LemkeContactSolver: tolerance = " + detail::format_number(tolerance) + " is invalid; need a finite value > 0");
    }
    return tolerance;
  }
  static int lcp_size(int contacts, int limits, int edges) { return contacts * (edges + 2) + limits; }
  // Normal unknowns are the limits (rows 0 .. nl-1), then one per contact (its normal row).
  static int row_of_normal(const ContactProblem& problem, int i) {
    const int nl = problem.limit_count();
    return i < nl ? i : problem.normal_row(i - nl);
  }

  void build(const ContactProblem& problem, int nc, int nl, int n) {
    const int nn = nl + nc;
    const auto G = problem.active_delassus();
    const auto free_velocity = problem.free_row_velocity();
    const auto target = problem.target();
    auto A = matrix_.topLeftCorner(n, n);
    A.setZero();
    const int beta0 = nn;
    const int gamma0 = nn + nc * edges_;
    for (int i = 0; i < nn; ++i) {
      const int ri = row_of_normal(problem, i);
      for (int j = 0; j < nn; ++j) A(i, j) = G(ri, row_of_normal(problem, j));
      for (int c = 0; c < nc; ++c) {
        const int tangent = problem.tangent_row(c);
        for (int e = 0; e < edges_; ++e) {
          const double value = G(ri, tangent) * cosines_(e) + G(ri, tangent + 1) * sines_(e);
          A(i, beta0 + c * edges_ + e) = value;
          A(beta0 + c * edges_ + e, i) = value;
        }
      }
      offset_(i) = free_velocity(ri) - target(ri);
    }
    for (int c = 0; c < nc; ++c) {
      for (int d = 0; d < nc; ++d) {
        const Eigen::Matrix2d block = G.block<2, 2>(problem.tangent_row(c), problem.tangent_row(d));
        for (int e = 0; e < edges_; ++e) {
          const Eigen::RowVector2d left(cosines_(e), sines_(e));
          const Eigen::RowVector2d projected = left * block;
          for (int f = 0; f < edges_; ++f) {
            A(beta0 + c * edges_ + e, beta0 + d * edges_ + f) = projected.x() * cosines_(f) + projected.y() * sines_(f);
          }
        }
      }
      for (int e = 0; e < edges_; ++e) {
        const int row = beta0 + c * edges_ + e;
        A(row, gamma0 + c) = 1.0;
        A(gamma0 + c, row) = -1.0;
        offset_(row) = free_velocity(problem.tangent_row(c)) * cosines_(e) + free_velocity(problem.tangent_row(c) + 1) * sines_(e);
      }
      A(gamma0 + c, nl + c) = problem.contacts()[c].friction;
      offset_(gamma0 + c) = 0.0;
    }
  }

  int edges_;
  double tolerance_;
  int capacity_;
  LemkeSolver lemke_;
  Eigen::MatrixXd matrix_;
  Eigen::VectorXd offset_;
  Eigen::VectorXd solution_;
  Eigen::VectorXd cosines_;
  Eigen::VectorXd sines_;
};

/// Blocked projected Gauss-Seidel on the contact problem. Each sweep updates, contact by contact,
/// the normal impulse (projected onto >= 0) and then the tangential impulse (a 2 x 2 block solve
/// projected onto the friction polygon of radius mu lambda_n); limit rows are scalar. The
/// residual is the natural-map residual max |x - proj(x - r / G_ii)| in impulse units (N s),
/// accepted when below `tolerance` (1 + |x|_inf).
class PgsContactSolver {
 public:
  /// Settings: sweeps and the acceptance tolerance (relative).
  struct Options {
    int max_sweeps = 500;       ///< sweep budget per solve
    double tolerance = 1e-6;    ///< relative residual accepted
  };

  explicit PgsContactSolver(const ContactProblem& problem) : PgsContactSolver(problem, Options{}) {}
  PgsContactSolver(const ContactProblem& problem, Options options)
      : edges_(problem.settings().friction_edges), options_(options), offset_(Eigen::VectorXd::Zero(problem.row_capacity())) {
    if (options_.max_sweeps < 1) throw std::invalid_argument("PgsContactSolver: max_sweeps must be >= 1");
    if (!(options_.tolerance > 0.0)) throw std::invalid_argument("PgsContactSolver: tolerance must be > 0");
  }

  /// Solves `problem`, starting from zero impulses.
  ContactSolveReport solve(ContactProblem& problem) {
    const int rows = problem.active_row_count();
    if (rows == 0) return {true, 0.0, 0, false};
    const int nl = problem.limit_count();
    const int nc = problem.active_contact_count();
    const auto G = problem.active_delassus();
    auto x = problem.impulse().head(rows);
    x.setZero();
    // b: the row velocities at zero impulse relative to the targets (normal and limit rows).
    auto b = offset_.head(rows);
    b = problem.free_row_velocity().head(rows);
    for (int l = 0; l < nl; ++l) b(l) -= problem.target()(l);
    for (int c = 0; c < nc; ++c) b(problem.normal_row(c)) -= problem.target()(problem.normal_row(c));
    int sweep = 0;
    double residual = 0.0;
    for (; sweep < options_.max_sweeps; ++sweep) {
      for (int row = 0; row < nl; ++row) {
        x(row) = std::max(0.0, x(row) - (G.row(row).dot(x) + b(row)) / G(row, row));
      }
      for (int c = 0; c < nc; ++c) {
        const int row = problem.normal_row(c);
        const int tangent = problem.tangent_row(c);
        const double normal_residual = G.row(row).dot(x) + b(row);
        x(row) = std::max(0.0, x(row) - normal_residual / G(row, row));
        const Eigen::Vector2d tangent_residual(G.row(tangent).dot(x) + b(tangent), G.row(tangent + 1).dot(x) + b(tangent + 1));
        const Eigen::Matrix2d block = G.block<2, 2>(tangent, tangent);
        const Eigen::Vector2d unprojected = x.segment<2>(tangent) - block.inverse() * tangent_residual;
        x.segment<2>(tangent) = project_onto_friction_polygon(unprojected, problem.contacts()[c].friction * x(row), edges_);
      }
      residual = natural_map_residual(problem, x, b);
      if (residual <= options_.tolerance * (1.0 + x.cwiseAbs().maxCoeff())) return report(true, residual, sweep + 1);
    }
    return report(false, residual, sweep);
  }

 private:
  static ContactSolveReport report(bool solved, double residual, int sweeps) {
    ContactSolveReport result{solved, residual, sweeps, false};
    result.add({"pgs", solved ? LcpStatus::solved : LcpStatus::max_iterations, residual, sweeps, solved});
    return result;
  }

  template <typename Impulse, typename Offset>
  double natural_map_residual(const ContactProblem& problem, const Impulse& x, const Offset& b) const {
    const auto G = problem.active_delassus();
    const int nl = problem.limit_count();
    const int nc = problem.active_contact_count();
    double worst = 0.0;
    for (int row = 0; row < nl; ++row) {
      worst = std::max(worst, std::abs(x(row) - std::max(0.0, x(row) - (G.row(row).dot(x) + b(row)) / G(row, row))));
    }
    for (int c = 0; c < nc; ++c) {
      const int row = problem.normal_row(c);
      const int tangent = problem.tangent_row(c);
      const double normal = x(row) - std::max(0.0, x(row) - (G.row(row).dot(x) + b(row)) / G(row, row));
      const Eigen::Vector2d r(G.row(tangent).dot(x) + b(tangent), G.row(tangent + 1).dot(x) + b(tangent + 1));
      const Eigen::Vector2d scaled(r.x() / G(tangent, tangent), r.y() / G(tangent + 1, tangent + 1));
      const Eigen::Vector2d f = x.template segment<2>(tangent);
      const Eigen::Vector2d friction = f - project_onto_friction_polygon(f - scaled, problem.contacts()[c].friction * x(row), edges_);
      worst = std::max({worst, std::abs(normal), friction.cwiseAbs().maxCoeff()});
    }
    return worst;
  }

  int edges_;
  Options options_;
  Eigen::VectorXd offset_;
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

/// The default: Lemke's method, with projected Gauss-Seidel when Lemke fails its check.
using DefaultContactSolver = FallbackContactSolver<LemkeContactSolver, PgsContactSolver>;
/// The fast choice: projected Gauss-Seidel, with Lemke's method when PGS does not converge.
using FastContactSolver = FallbackContactSolver<PgsContactSolver, LemkeContactSolver>;

}  // namespace partrace::contact
