#pragma once
/// \file
/// `PgsContactSolver`: warm-started blocked projected Gauss-Seidel on a ContactProblem, with its
/// exact active-set solve (see the class comment); the fast stage of contact_solvers.hpp's
/// FastContactSolver.

#include <partrace/compilation.hpp>
#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/contact_solve_report.hpp>
#include <partrace/contact/dense_factorizations.hpp>
#include <partrace/contact/friction_cone.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace partrace::contact {

/// Blocked projected Gauss-Seidel on the contact problem. Each sweep updates, contact by contact,
/// the normal impulse (projected onto >= 0) and then the tangential impulse, which solves its
/// contact's 2 x 2 friction subproblem exactly: the impulse in the friction polygon (radius
/// mu lambda_n) that minimises the tangent block's quadratic, so a fixed point is an exact
/// solution of the polyhedral model (maximal dissipation, as in the LCP) whatever the block's
/// anisotropy. Limit rows are scalar. It starts from the problem's warm start (the impulses of the
/// same contacts in the last accepted solve, ContactProblem::warm_start) unless told to start
/// from zero.
///
/// The residual is the natural-map residual in impulse units (N s) of the rigid model, whose row
/// velocities r = (G - R) x + b leave out the regularisation R the sweeps iterate with (it keeps
/// them stable, but its coupling of a box's redundant corners would take the sweeps thousands of
/// iterations to resolve, and it is no part of the physics): per normal or limit row
/// |x - max(0, x - r / G_ii)|, per contact's friction |f - proj(f - r_t / s)| with one scale s
/// for both tangent rows (their mean diagonal), which is zero exactly where the tangential
/// velocity r_t lies in the polygon's normal cone at f. It is accepted when at most `tolerance`
/// times the problem's impulse scale: the larger of |x|_inf and the largest impulse that would
/// stop a row's free approach, max(0, -r_i(0)) / G_ii, so the test means the same for a gram and
/// a tonne.
///
/// Resting and redundant contact (a box's four corners, a stack) converges slowly under
/// Gauss-Seidel, so the solver also tries an exact *active-set solve*: it reads each contact's mode
/// off the current guess (apart: zero impulse; sticking: zero velocity on its three rows; sliding
/// at a polygon vertex: friction mu lambda_n times that vertex; sliding along an edge: friction on
/// the edge's line and zero velocity along it; a loaded limit: zero velocity), solves that square
/// linear system (by Cholesky on the held rows when no contact slides, whose block of G is
/// symmetric positive definite, else by Gaussian elimination with partial pivoting on its
/// unknowns alone: no apart contact's, a sliding contact's friction tied to its normal impulse), and keeps the answer only if every
/// normal impulse is >= 0, every friction lies in its polygon and the natural-map residual passes.
/// It is tried on the warm start (so an unchanged contact set costs one factorisation) and after
/// sweeps 8, 16, 32, ...; when the modes read off the guess fail, the same solve with every loaded
/// contact sticking is tried too (the friction of redundant contacts, a box's corners, is spread
/// arbitrarily by the sweeps, some of it onto the polygon's edge, when the box as a whole sticks).
/// When that fails too on a large problem, or on the sweep budget's last try, the modes are
/// iterated: read off each failed answer made admissible and solved again (iterate_modes).
///
/// A problem that leaves G unformed (a large single island: ContactProblem::delassus_formed) is
/// solved without it: the sweeps, residuals and mode iterations take G's row products through
/// S (ContactProblem::multiply_delassus), and the active-set systems are solved in the dofs
/// (detail/pgs_dof_routes.hpp) when that costs less than forming and eliminating G's block.
class PgsContactSolver {
 public:
  /// Settings: sweeps and the acceptance tolerance (relative).
  struct Options {
    int max_sweeps = 500;       ///< sweep budget per solve
    double tolerance = 1e-5;    ///< residual accepted, relative to the impulse scale (a velocity error of 1e-5 of what the impulses stop)
    bool warm_start = true;     ///< start from the remembered impulses (else from zero)
    int cold_restart_sweeps = 0;  ///< when the warm-started sweeps fail, this many more from zero impulses (0: none)
  };

  explicit PgsContactSolver(const ContactProblem& problem) : PgsContactSolver(problem, Options{}) {}
  PgsContactSolver(const ContactProblem& problem, Options options);

  /// Solves `problem` from its warm start (or from zero impulses).
  ContactSolveReport solve(ContactProblem& problem);

 private:
  static ContactSolveReport report(bool solved, double residual, int sweeps);

  // Up to `budget` sweeps from the current impulses, with the active-set solve tried after sweeps
  // 8, 16, 32, ...; true when the answer passed, with `residual` its residual. `sweeps` says how
  // many ran.
  template <typename Offset>
  bool run_sweeps(ContactProblem& problem, const Offset& b, double stopping_impulse, int budget, int& sweeps, double& residual) {
    if (problem.delassus_formed()) {
      const auto G = problem.active_delassus();
      // G is symmetric, so a row's product with x is read down its (contiguous) column.
      const auto x = problem.impulse().head(problem.active_row_count());
      return sweep(problem, b, stopping_impulse, budget, sweeps, residual, [&](int row) { return G.col(row).dot(x); }, [](int, double) {});
    }
    // Through S: w = S^T x kept up to date as x changes, so a row's product is S_i w + R_i x_i.
    const auto x = problem.impulse().head(problem.active_row_count());
    const auto R = problem.regularization();
    auto w = sweep_dofs_.head(problem.dof_count());
    w.setZero();
    for (int row = 0; row < x.size(); ++row) {
      if (x(row) != 0.0) problem.add_scaled_row(row, x(row), w);
    }
    return sweep(
        problem, b, stopping_impulse, budget, sweeps, residual, [&](int row) { return problem.scaled_row_dot(row, w) + R(row) * x(row); },
        [&](int row, double change) { problem.add_scaled_row(row, change, w); });
  }

  // run_sweeps with G's row products from `product` (row -> G.row(row) x) and `moved` told of
  // every change of an impulse (row, new minus old).
  template <typename Offset, typename Product, typename Moved>
  bool sweep(ContactProblem& problem, const Offset& b, double stopping_impulse, int budget, int& sweeps, double& residual,
             const Product& product, const Moved& moved) {
    const int nl = problem.limit_count();
    const int nc = problem.active_contact_count();
    auto x = problem.impulse().head(problem.active_row_count());
    const auto row_velocity = [&](int row) { return product(row) + b(row); };
    const auto accepted = [&] { return options_.tolerance * std::max(stopping_impulse, x.cwiseAbs().maxCoeff()); };
    residual = std::numeric_limits<double>::infinity();
    for (sweeps = 0; sweeps < budget;) {
      double largest_change = 0.0;
      for (int row = 0; row < nl; ++row) {
        const double updated = std::max(0.0, x(row) - row_velocity(row) / problem.delassus_diagonal(row));
        largest_change = std::max(largest_change, std::abs(updated - x(row)));
        moved(row, updated - x(row));
        x(row) = updated;
      }
      for (int c = 0; c < nc; ++c) {
        const int row = problem.normal_row(c);
        const int tangent = problem.tangent_row(c);
        const double normal = std::max(0.0, x(row) - row_velocity(row) / problem.delassus_diagonal(row));
        largest_change = std::max(largest_change, std::abs(normal - x(row)));
        moved(row, normal - x(row));
        x(row) = normal;
        const Eigen::Vector2d tangent_velocity(row_velocity(tangent), row_velocity(tangent + 1));
        const Eigen::Vector2d unconstrained = x.segment<2>(tangent) - inverse_blocks_[c] * tangent_velocity;
        const Eigen::Vector2d friction = friction_subproblem(problem.tangent_block(c), unconstrained, problem.contacts()[c].friction * normal);
        largest_change = std::max(largest_change, (friction - x.segment<2>(tangent)).cwiseAbs().maxCoeff());
        moved(tangent, friction(0) - x(tangent));
        moved(tangent + 1, friction(1) - x(tangent + 1));
        x.segment<2>(tangent) = friction;
      }
      ++sweeps;
      if (sweeps >= 8 && (sweeps & (sweeps - 1)) == 0 && active_set_solves(problem, b, stopping_impulse, residual, sweeps == budget)) {
        return true;
      }
      if (largest_change > accepted()) continue;
      residual = natural_map_residual(problem, x, b);
      if (residual <= accepted()) return true;
    }
    if (!std::isfinite(residual)) residual = natural_map_residual(problem, x, b);
    return false;
  }

  // The active-set solve with the modes read off the current impulses, then, if some contact
  // slid in those modes, with every loaded contact sticking (see the class comment); when none
  // slid the two are the same system. Over 800 steps of MuJoCo's humanoid, 59 of 1105 first
  // solves failed with every contact sticking already. A problem of more than
  // iterated_mode_rows rows, or any problem on its `last_attempt` (the try at the end of the
  // sweep budget), then iterates on the modes (iterate_modes).
  template <typename Offset>
  bool active_set_solves(ContactProblem& problem, const Offset& b, double stopping_impulse, double& residual, bool last_attempt = false) {
    bool some_slid = false;
    if (active_set_solve(problem, b, stopping_impulse, residual, false, some_slid)) return true;
    const int rows = problem.active_row_count();
    const bool iterate = rows > iterated_mode_rows || last_attempt;
    if (iterate) mode_answer_.head(rows) = mode_rhs_.head(rows);
    if (some_slid && active_set_solve(problem, b, stopping_impulse, residual, true, some_slid)) return true;
    return iterate && iterate_modes(problem, b, stopping_impulse, residual);
  }

  // Up to mode_iterations active-set solves, each with the modes read off the last one's answer
  // (in mode_answer_) made admissible: a negative normal impulse is zero (the contact apart),
  // unless its row is approaching, when it is held (loaded by a token impulse); a friction outside
  // its polygon is projected onto it (the contact slides at that vertex or edge). On the 21-box
  // pyramid, whose ~450 rows the sweeps had to settle on every step, this answered every solve of
  // its first 30 steps with the exact complementarity answer, none by sweeps. On failure the
  // impulses are left as they were.
  template <typename Offset>
  bool iterate_modes(ContactProblem& problem, const Offset& b, double stopping_impulse, double& residual) {
    const int rows = problem.active_row_count();
    auto x = problem.impulse().head(rows);
    auto before = before_iteration_.head(rows);
    before = x;
    auto answer = mode_answer_.head(rows);
    const auto R = problem.regularization();
    auto w = product_dofs_.head(problem.dof_count());  // S^T answer, when G is unformed
    // G.row(row) answer, as answer changes row by row.
    const auto product = [&](int row) {
      return problem.delassus_formed() ? problem.active_delassus().col(row).dot(answer) : problem.scaled_row_dot(row, w) + R(row) * answer(row);
    };
    const auto set = [&](int row, double value) {
      if (!problem.delassus_formed()) problem.add_scaled_row(row, value - answer(row), w);
      answer(row) = value;
    };
    bool some_slid = false;
    for (int iteration = 0; iteration < mode_iterations && answer.allFinite(); ++iteration) {
      if (!problem.delassus_formed()) {
        w.setZero();
        for (int row = 0; row < rows; ++row) {
          if (answer(row) != 0.0) problem.add_scaled_row(row, answer(row), w);
        }
      }
      for (int l = 0; l < problem.limit_count(); ++l) {
        if (answer(l) <= 0.0) set(l, product(l) + b(l) < 0.0 ? token_impulse * stopping_impulse : 0.0);
      }
      for (int c = 0; c < problem.active_contact_count(); ++c) {
        const int row = problem.normal_row(c);
        const int tangent = problem.tangent_row(c);
        if (answer(row) <= 0.0) {
          set(row, product(row) + b(row) < 0.0 ? token_impulse * stopping_impulse : 0.0);
          set(tangent, 0.0);
          set(tangent + 1, 0.0);
        } else {
          const Eigen::Vector2d projected = polygon_.project(answer.segment<2>(tangent), problem.contacts()[c].friction * answer(row));
          set(tangent, projected(0));
          set(tangent + 1, projected(1));
        }
      }
      x = answer;
      if (active_set_solve(problem, b, stopping_impulse, residual, false, some_slid)) return true;
      answer = mode_rhs_.head(rows);  // the inadmissible answer, for the next modes
    }
    x = before;
    return false;
  }

  // One active-set solve from the current impulses (every loaded contact taken as sticking when
  // `all_stick`); on success they hold its answer and `residual` its residual, else they are left
  // as they were. `some_slid` says whether a contact slid in the modes solved for.
  template <typename Offset>
  bool active_set_solve(ContactProblem& problem, const Offset& b, double stopping_impulse, double& residual, bool all_stick,
                        bool& some_slid) {
    const int rows = problem.active_row_count();
    const int nl = problem.limit_count();
    const int nc = problem.active_contact_count();
    auto x = problem.impulse().head(rows);
    auto y = mode_rhs_.head(rows);
    int held = 0;          // rows held still, listed in held_rows_ (ascending)
    int unknowns = 0;      // unknowns of the system when a contact slides, in mode_unknowns_
    bool sliding = false;  // some contact slides (a vertex or edge mode)
    // Reads the modes off x: the held rows (with y = -b on them) and, with `list_unknowns` (only
    // needed when a contact slides: otherwise solve_held_rows takes G's block directly), the
    // unknowns of the system solve_sliding_modes solves.
    const auto read_modes = [&](bool list_unknowns) {
      held = 0;
      unknowns = 0;
      sliding = false;
      y.setZero();
      const auto hold_still = [&](int row) {  // zero velocity on `row`: G x = -b there
        y(row) = -b(row);
        held_rows_[held++] = row;
        if (list_unknowns) mode_unknowns_[unknowns++] = ModeUnknown::held(row);
      };
      for (int l = 0; l < nl; ++l) {
        if (x(l) > 0.0) hold_still(l);
      }
      for (int c = 0; c < nc; ++c) {
        const int row = problem.normal_row(c);
        const int tangent = problem.tangent_row(c);
        const double friction = problem.contacts()[c].friction;
        if (!(x(row) > 0.0)) continue;  // apart: all three impulses zero
        if (friction == 0.0) {
          hold_still(row);
          continue;
        }
        const FrictionPolygon::Place place =
            all_stick ? FrictionPolygon::Place{} : polygon_.place(x.segment<2>(tangent), friction * x(row), mode_slack);
        if (place.kind == FrictionPolygon::Place::inside) {
          hold_still(row);
          hold_still(tangent);
          hold_still(tangent + 1);
          continue;
        }
        sliding = true;
        y(row) = -b(row);
        held_rows_[held++] = row;
        if (!list_unknowns) continue;
        if (place.kind == FrictionPolygon::Place::vertex) {
          // The friction is mu lambda_n at the vertex: the normal impulse carries it along.
          const Eigen::Vector2d at = friction * polygon_.vertex(place.index);
          mode_unknowns_[unknowns++] = {{row, tangent, tangent + 1}, {1.0, at.x(), at.y()}, 3, {row, 0}, {1.0, 0.0}, 1};
        } else {
          // On the edge: mu lambda_n times the apothem along its outward normal, plus one unknown
          // along the edge, whose condition is zero velocity along it.
          const Eigen::Vector2d& outward = polygon_.outward_normal(place.index);
          const Eigen::Vector2d along(-outward.y(), outward.x());
          const Eigen::Vector2d at = friction * polygon_.apothem() * outward;
          mode_unknowns_[unknowns++] = {{row, tangent, tangent + 1}, {1.0, at.x(), at.y()}, 3, {row, 0}, {1.0, 0.0}, 1};
          mode_unknowns_[unknowns++] = {{tangent, tangent + 1, 0}, {along.x(), along.y(), 0.0}, 2, {tangent, tangent + 1}, {along.x(), along.y()}, 2};
        }
      }
    };
    read_modes(false);
    some_slid = sliding;
    if (sliding) read_modes(true);
    if (!(sliding ? solve_sliding_modes(problem, b, unknowns, y) : solve_held_rows(problem, held, y))) return false;
    auto guess = guess_.head(rows);
    guess = x;
    x = y;
    bool admissible = x.allFinite();
    for (int l = 0; l < nl && admissible; ++l) admissible = x(l) >= 0.0;
    for (int c = 0; c < nc && admissible; ++c) {
      const int row = problem.normal_row(c);
      admissible = x(row) >= 0.0 && polygon_.contains(x.segment<2>(problem.tangent_row(c)), (1.0 + mode_slack) * problem.contacts()[c].friction * x(row));
    }
    const double mode_residual = admissible ? natural_map_residual(problem, x, b) : std::numeric_limits<double>::infinity();
    if (mode_residual <= options_.tolerance * std::max(stopping_impulse, x.cwiseAbs().maxCoeff())) {
      residual = mode_residual;
      return true;
    }
    x = guess;
    return false;
  }

  // One unknown of the active-set system when some contact slides: the impulses it moves (up to
  // three rows, with their coefficients) and the velocity condition it answers (a row, or a
  // combination of two).
  struct ModeUnknown {
    std::array<int, 3> rows{};
    std::array<double, 3> weights{};
    int row_count = 0;
    std::array<int, 2> condition_rows{};
    std::array<double, 2> condition_weights{};
    int condition_count = 0;
    bool held_row = false;  // made by held(): one row, weight 1, its own condition

    // A held row's impulse, answering that row's zero velocity.
    static ModeUnknown held(int row) { return {{row, 0, 0}, {1.0, 0.0, 0.0}, 1, {row, 0}, {1.0, 0.0}, 1, true}; }
  };

  // The active-set system when some contact slides, over its `unknowns` unknowns alone (in
  // mode_unknowns_): an apart contact's impulses are zero, a contact sliding at a vertex has its
  // friction tied to its normal impulse, one sliding along an edge keeps one unknown along it. Row
  // e, column u of the m x m system is the condition of unknown e applied to G times the impulses
  // of unknown u; it is solved by Gaussian elimination with partial pivoting (solve_in_place) and
  // the impulses written into `y` (every row). False when that system is singular.
  template <typename Offset, typename Vector>
  bool solve_sliding_modes(const ContactProblem& problem, const Offset& b, int unknowns, Vector& y) {
    if (!problem.delassus_formed() && sliding_dofs_cost_less(problem, unknowns) && solve_sliding_modes_in_dofs(problem, b, unknowns, y)) return true;
    const auto G = problem.active_delassus();
    auto A = mode_matrix_.topLeftCorner(unknowns, unknowns);
    auto z = held_rhs_.head(unknowns);
    for (int u = 0; u < unknowns; ++u) {
      const ModeUnknown& column = mode_unknowns_[u];
      const auto G_column = G.col(column.rows[0]);
      for (int e = 0; e < unknowns; ++e) {
        const ModeUnknown& condition = mode_unknowns_[e];
        if (condition.held_row && column.held_row) {  // most entries: G's own
          A(e, u) = G_column(condition.condition_rows[0]);
          continue;
        }
        double entry = 0.0;
        for (int p = 0; p < condition.condition_count; ++p) {
          double moved = 0.0;
          for (int q = 0; q < column.row_count; ++q) moved += G(condition.condition_rows[p], column.rows[q]) * column.weights[q];
          entry += condition.condition_weights[p] * moved;
        }
        A(e, u) = entry;
      }
    }
    for (int e = 0; e < unknowns; ++e) {
      const ModeUnknown& condition = mode_unknowns_[e];
      double offset = 0.0;
      for (int p = 0; p < condition.condition_count; ++p) offset += condition.condition_weights[p] * b(condition.condition_rows[p]);
      z(e) = -offset;
    }
    if (!solve_in_place(A, z)) return false;
    y.setZero();
    for (int u = 0; u < unknowns; ++u) {
      const ModeUnknown& column = mode_unknowns_[u];
      for (int q = 0; q < column.row_count; ++q) y(column.rows[q]) += column.weights[q] * z(u);
    }
    return true;
  }

  // solve_sliding_modes for a problem that leaves G unformed (a large island, see ContactProblem),
  // in the dofs: with P the unknowns' conditions applied to S (row e: sum_p c_p S_row(p)), Q
  // their impulse combinations (row u: sum_q w_q S_row(q)) and D = C R W, which is diagonal (a
  // contact's unknowns share rows only where their weights are orthogonal: an edge's direction
  // against its apothem), the system is A = D + P Q^T, so by Woodbury's identity
  // A^-1 c = D^-1 (c - P s) with (I + Q^T D^-1 P) s = Q^T D^-1 c, a system of the island's dofs
  // (LU with partial pivoting: it is not symmetric), followed by one step of iterative
  // refinement against A through S, as in solve_held_rows_in_dofs. On the pyramid's ~450
  // unknowns on 126 dofs this replaces a dense elimination of 450^3 / 3 multiply-adds. False
  // (and the caller forms G) when some D_e is not positive or the dofs' system is singular.
  template <typename Offset, typename Vector>
  bool solve_sliding_modes_in_dofs(const ContactProblem& problem, const Offset& b, int unknowns, Vector& y);

  // True when the sliding modes' system solved in the dofs takes fewer than an eighth
  // (dofs_cost_share) of the multiply-adds of the dense elimination over its unknowns
  // (unknowns^3 / 3): the LU of the dofs' system (dofs^3 / 3) and each unknown's outer product
  // over its contact's trees' dofs. So on the settled pyramid's ~450 unknowns, not on its first
  // steps, whose ~70 touching rows are eliminated densely at less cost.
  bool sliding_dofs_cost_less(const ContactProblem& problem, int unknowns) const;

  // The active-set system when no contact slides: the unknowns not held still are zero, and the
  // held rows' block of G (G_HH x_H = -b_H) is symmetric positive definite, G being regularised,
  // so it is solved by Cholesky (cholesky_in_place: a sixth of the work of the LU of the
  // whole system), or in the dofs when that costs less (solve_held_rows_in_dofs). On entry `y`
  // holds -b on the `held` rows listed in held_rows_ and zero elsewhere; on return, the whole
  // answer. False when the factorisation fails.
  template <typename Vector>
  bool solve_held_rows(const ContactProblem& problem, int held, Vector& y) {
    if (dofs_cost_less(problem, held)) return solve_held_rows_in_dofs(problem, held, y);
    const auto G = problem.active_delassus();
    auto block = mode_matrix_.topLeftCorner(held, held);
    for (int j = 0; j < held; ++j) {
      for (int i = j; i < held; ++i) block(i, j) = G(held_rows_[i], held_rows_[j]);  // the lower triangle, all the factorisation reads
    }
    for (int i = 0; i < held; ++i) y(i) = y(held_rows_[i]);  // held_rows_[i] >= i: nothing read is overwritten
    if (!detail::cholesky_in_place(block)) return false;
    auto solution = y.head(held);
    detail::cholesky_solve_in_place(block, solution);
    // Back to the rows, from the last: row held_rows_[i] >= i, and the rows between are zero.
    int row = static_cast<int>(y.size()) - 1;
    for (int i = held - 1; i >= 0; --i) {
      const double value = y(i);
      for (; row > held_rows_[i]; --row) y(row) = 0.0;
      y(row--) = value;
    }
    for (; row >= 0; --row) y(row) = 0.0;
    return true;
  }

  // True when the held rows' system solved in the dofs takes fewer than an eighth of the
  // multiply-adds (the rows' outer products, a factorisation of the dofs) of the Cholesky factor
  // of their block of G (held^3 / 6), and every held row is regularised (its weight 1 / R_ii
  // there). The eighth pays for the dof route's strided reads of S, its two passes and its
  // refinement: at a third (the four-box stack, 48 rows on 24 dofs) it made the step 10 % slower.
  // That is so when the held rows far outnumber the dofs they move: a pyramid of boxes resting on
  // redundant corners (21 boxes: 430 rows on 126 dofs, an eighteenth), not a robot's few feet on
  // its tree.
  bool dofs_cost_less(const ContactProblem& problem, int held) const;

  // The held rows' system solved in the dofs: with S = J L^-1 D^-1/2, so that G = S S^T + R (R
  // the diagonal regularisation), Woodbury's identity gives G_HH^-1 c = R_H^-1 (c - S_H u) with
  // (I + S_H^T R_H^-1 S_H) u = S_H^T R_H^-1 c, a symmetric positive definite system in the
  // solver's dofs. The identity subtracts nearly equal velocities (R is 1e-6 of G), which costs
  // it about six digits (measured on the pyramid: 2e-9 relative), and a redundant corner's normal
  // impulse near zero could come out negative, so one step of iterative refinement against G
  // itself follows, with the same factors. y as in solve_held_rows; false when the factorisation
  // fails.
  template <typename Vector>
  bool solve_held_rows_in_dofs(const ContactProblem& problem, int held, Vector& y);

  // Solves A z = y in place (y becomes z) by Gaussian elimination with partial pivoting; false
  // when a pivot is below 1e-13 of A's largest entry (a singular mode system).
  template <typename Matrix, typename Vector>
  bool solve_in_place(Matrix& A, Vector& y) {
    if (!detail::lu_in_place(A, mode_pivots_)) return false;
    detail::lu_solve(A, mode_pivots_, y);
    return true;
  }

  // The friction impulse in the polygon of radius `limit` nearest, in the metric of the tangent
  // block B, to the unconstrained minimiser u: min (f - u)^T B (f - u). Inside, u itself; else
  // the best point over the edges (a 1-D quadratic on each, clamped to the edge).
  Eigen::Vector2d friction_subproblem(const Eigen::Matrix2d& B, const Eigen::Vector2d& u, double limit) const;

  template <typename Impulse, typename Offset>
  double natural_map_residual(const ContactProblem& problem, const Impulse& x, const Offset& b) const {
    if (problem.delassus_formed()) {
      const auto G = problem.active_delassus();
      const auto R = problem.regularization();
      return rigid_natural_map_residual(problem, x, [&](int row) { return G.col(row).dot(x) - R(row) * x(row) + b(row); });
    }
    // Through S: (G - R) x = S (S^T x).
    auto w = product_dofs_.head(problem.dof_count());
    w.setZero();
    for (int row = 0; row < x.size(); ++row) {
      if (x(row) != 0.0) problem.add_scaled_row(row, x(row), w);
    }
    return rigid_natural_map_residual(problem, x, [&](int row) { return problem.scaled_row_dot(row, w) + b(row); });
  }

  // natural_map_residual with the rigid model's row velocities from `rigid_velocity` (row -> r_row).
  template <typename Impulse, typename RigidVelocity>
  double rigid_natural_map_residual(const ContactProblem& problem, const Impulse& x, const RigidVelocity& rigid_velocity) const {
    const int nl = problem.limit_count();
    const int nc = problem.active_contact_count();
    double worst = 0.0;
    for (int row = 0; row < nl; ++row) {
      worst = std::max(worst, std::abs(x(row) - std::max(0.0, x(row) - rigid_velocity(row) / problem.delassus_diagonal(row))));
    }
    for (int c = 0; c < nc; ++c) {
      const int row = problem.normal_row(c);
      const int tangent = problem.tangent_row(c);
      const double normal = x(row) - std::max(0.0, x(row) - rigid_velocity(row) / problem.delassus_diagonal(row));
      const Eigen::Vector2d r(rigid_velocity(tangent), rigid_velocity(tangent + 1));
      const double scale = 0.5 * (problem.delassus_diagonal(tangent) + problem.delassus_diagonal(tangent + 1));
      const Eigen::Vector2d f = x.template segment<2>(tangent);
      const Eigen::Vector2d friction = f - polygon_.project(f - r / scale, problem.contacts()[c].friction * x(row));
      worst = std::max({worst, std::abs(normal), friction.cwiseAbs().maxCoeff()});
    }
    return worst;
  }

  FrictionPolygon polygon_;
  Options options_;
  Eigen::VectorXd offset_;
  std::vector<Eigen::Matrix2d> inverse_blocks_;  // (contacts) inverse of each tangent block, per solve
  // Relative tolerance of reading a contact's mode off a guess, and of the polygon test of an
  // active-set answer (whose sliding friction lies on the polygon up to rounding).
  static constexpr double mode_slack = 1e-9;
  // Rows above which every failed active-set solve iterates on its modes (iterate_modes), and its
  // iterations; smaller problems iterate only on the sweep budget's last try, which on MuJoCo's
  // humanoid saves as much as iterating on every try does, at less cost (see the README).
  static constexpr int iterated_mode_rows = 96;
  static constexpr int mode_iterations = 6;
  // How many times fewer multiply-adds the dof route must take than the dense Cholesky (dofs_cost_less).
  static constexpr double dofs_cost_share = 8.0;
  // Normal impulse, relative to the problem's stopping impulse, that marks an approaching contact
  // as held when the modes are read off an answer.
  static constexpr double token_impulse = 1e-9;

  Eigen::MatrixXd mode_matrix_;                  // (rows x rows) the active-set system, factorised in place
  Eigen::VectorXd mode_rhs_;                     // (rows) its right-hand side, then its solution
  Eigen::VectorXd guess_;                        // (rows) the impulses before an active-set solve
  Eigen::VectorXd mode_answer_;                  // (rows) the last inadmissible active-set answer; iterate_modes
  Eigen::VectorXd before_iteration_;             // (rows) the impulses before iterate_modes
  std::vector<int> held_rows_;                   // (rows) the rows an active-set solve holds still, ascending
  std::vector<ModeUnknown> mode_unknowns_;       // (rows) the unknowns of a sliding mode's system; solve_sliding_modes
  Eigen::MatrixXd dof_matrix_;                   // (nv x nv) I + S_H^T R_H^-1 S_H, factorised in place; solve_held_rows_in_dofs
  Eigen::VectorXd dof_vector_;                   // (nv) its right-hand side, then its solution
  Eigen::VectorXd held_rhs_;                     // (rows) the dof route's right-hand side, then its residual; a sliding system's right-hand side
  Eigen::VectorXd held_correction_;              // (rows) the refinement's correction
  std::vector<int> row_entry_dofs_;              // (nv) the dofs of one row's nonzero entries of S
  Eigen::VectorXd row_entries_;                  // (nv) those entries
  // Scratch of G's products through S when the problem leaves G unformed (ContactProblem::multiply_delassus).
  mutable Eigen::VectorXd product_dofs_;         // (nv) S^T x
  Eigen::VectorXd sweep_dofs_;                   // (nv) S^T x of the sweeps' impulses, kept up to date by each row's update
  // The sliding modes' system in the dofs (solve_sliding_modes_in_dofs).
  Eigen::VectorXd mode_diagonal_;                // (rows) D = C R W, one entry per unknown
  Eigen::VectorXd mode_solution_;                // (rows) the unknowns' values
  std::vector<int> condition_entry_dofs_;        // (nv) the dofs of one unknown's condition applied to S
  Eigen::VectorXd condition_entries_;            // (nv) its entries
  std::vector<int> dof_pivots_;                  // (nv) the row swaps of the dofs' LU factors
  std::vector<int> mode_pivots_;                 // (rows) the row swaps of solve_in_place's LU factors
  Eigen::VectorXd product_;                      // (rows) G y of the dof route's refinement
};

}  // namespace partrace::contact

// The dof routes' member templates, defined apart (always included: templates).
#include <partrace/contact/detail/pgs_dof_routes.hpp>

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/pgs_contact_solver.ipp>
#endif
