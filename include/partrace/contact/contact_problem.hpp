#pragma once
/// \file
/// The velocity-level contact problem of one (mini-)step: constraint rows, their Jacobian, the
/// Delassus operator J M^-1 J^T and the right-hand side, in buffers reserved up front.
///
/// Rows (the layout lives here alone; everything else asks `normal_row` and `tangent_row`):
/// joint limit l owns row l; contact c owns `rows_per_contact` rows from nl + rows_per_contact c,
/// the normal first and then the tangents t1, t2. The unknown is the impulse per row (N s, or
/// N m s for limits). After a solve, v+ = v* + M^-1 J^T impulse, where v* is the velocity the
/// step reaches without constraints.
///
/// With the tree-sparse factors M = L^T D L, the problem keeps S = J L^-1 D^-1/2 (column
/// operations along the tree, no dense solve) and forms G = S S^T as a symmetric rank update;
/// M^-1 J^T impulse is L^-1 D^-1/2 S^T impulse, so M^-1 J^T itself is never formed. J and S are
/// stored row by row, as every product with them runs along rows.
///
/// Friction model: Coulomb's cone |f_t| <= mu f_n, which the solvers approximate by a polyhedron
/// of ContactSettings::friction_edges edges in the (t1, t2) basis. To keep that approximation
/// isotropic, `set_free_velocity` turns each contact's tangents about its normal so that t1 points
/// along the contact's free sliding velocity: the polyhedron then has an edge exactly opposite the
/// slip, so a sliding contact feels mu f_n straight against its motion (and a contact about to
/// stick gets its full static limit there), whatever its heading.
///
/// Regularisation is local: each contact's rows get ContactSettings::regularization times a
/// measure of the smallest eigenvalue lambda_min of that contact's own 3 x 3 Delassus block (the
/// inverse of the point's largest effective mass, m/(N s)): the block's determinant over the sum
/// of its principal 2 x 2 minors, which lies between lambda_min / 3 and lambda_min and costs a
/// tenth of the eigenvalue. Each limit row gets regularization times its own diagonal entry. A light body
/// elsewhere in the scene softens nothing but its own contacts, and a body with a tiny inertia
/// about one axis does not soften its contacts along the directions where it is heavy. At rest
/// the regularisation costs a penetration of about regularization * lambda_min * impulse * h /
/// stabilization.
///
/// Warm starts: `remember_impulses` keeps each contact's impulse after an accepted solve (its
/// normal impulse and its friction impulse as a world vector) and `warm_start` writes, into
/// `impulse()`, for each contact of the next problem the remembered impulse of the nearest point
/// of the same candidate pair (within warm_start_radius), its friction projected onto the new
/// tangents; limits are matched by dof and side. An iterative solver starts there, so a resting
/// or slowly changing contact set converges in a few sweeps.
///
/// Contact islands: rows couple only through the dofs they share, and each kinematic tree (a body
/// hanging from the world, with its descendants) has dofs of its own, so the trees that contacts
/// and limits join together form islands whose rows do not couple at all: G is block diagonal
/// over them. `assemble` finds the islands (a contact between two trees joins them; the static
/// world joins nothing), and with more than one it forms G's blocks within islands only, over
/// each island's dofs, leaving the rest zero. `island_workspace`, `load_island` and
/// `store_island` let a solver take each island as a problem of its own (IslandContactSolver).
/// A row of such a model is nonzero in J and S only over the dofs of its one or two trees (its
/// *dof span*, from the first tree's first dof to the last one's end): `assemble` clears and
/// fills only those, and the products with J and S (`set_free_velocity`, `apply`,
/// `row_velocity`) run over them, so a scene of 22 humanoids (594 dofs, a few hundred rows of 27
/// dofs each) never touches the dense rows x nv buffers as a whole. G is likewise cleared only on
/// the diagonal blocks of the last assemble's islands, and the buffers start uninitialised, each
/// row zeroed when the contact count first reaches it: a large contact capacity costs address
/// space, not memory.
///
/// A large single island of several trees (a pile of boxes: at least `matrix_free_rows` rows,
/// each nonzero over one or two trees' dofs) is not given G at all: `assemble` keeps S and each
/// contact's own 3 x 3 block (each limit's diagonal entry), and the solvers take G's products
/// through S, G x = S (S^T x) + R x (`multiply_delassus`, `scaled_row_dot`, `add_scaled_row`),
/// which costs each row's span twice instead of all rows: on the 21-box pyramid (444 rows on
/// 126 dofs) a product is a fortieth of the dense one, and forming G, turning its rows with the
/// tangents and clearing it were half of every step. Anything that asks for G itself
/// (`delassus()`, `active_delassus()`: a dense active-set system, Lemke) gets it formed then,
/// from the same S (`delassus_formed()` says whether it has been).
///
/// Only the first `active_contact_count()` contacts take part in a solve (the solvers see the
/// leading block of rows); the others keep zero impulse. The stepper puts touching contacts first
/// and activates the speculative ones only when it needs them.

#include <partrace/compilation.hpp>
#include <partrace/contact/contact_settings.hpp>
#include <partrace/contact/friction_cone.hpp>
#include <partrace/multibody/jacobian.hpp>
#include <partrace/multibody/mass_matrix.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace::contact {

/// A measure of the smallest eigenvalue l1 of the symmetric positive semi-definite 3 x 3 matrix
/// `block`: its determinant over the sum of its principal 2 x 2 minors, l1 l2 l3 / (l1 l2 + l1 l3
/// + l2 l3) for eigenvalues l1 <= l2 <= l3, which lies between l1 / 3 and l1 (0 for a singular
/// block). A tenth of the cost of the eigenvalue; the contacts' regularisation scale.
inline double smallest_eigenvalue_measure(const Eigen::Matrix3d& block) {
  const double minors = block(0, 0) * block(1, 1) - block(0, 1) * block(1, 0) + block(0, 0) * block(2, 2) - block(0, 2) * block(2, 0) +
                        block(1, 1) * block(2, 2) - block(1, 2) * block(2, 1);
  return minors > 0.0 ? std::max(block.determinant() / minors, 0.0) : 0.0;
}

/// Rows each contact owns in a ContactProblem: the normal, then the tangents t1 and t2.
inline constexpr int rows_per_contact = 3;

/// Farthest (m) a contact point may have moved since the last accepted solve and still inherit
/// that point's impulse as a warm start (see ContactProblem::warm_start).
inline constexpr double warm_start_radius = 1e-2;

/// A dense matrix stored row by row (the constraint Jacobians).
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The dofs [first, end) of a model.
struct DofRange {
  int first = 0;
  int end = 0;
  int size() const { return end - first; }  ///< dofs in the range
};

/// One contact point between two bodies (either may be the world) as a constraint.
struct ContactConstraint {
  int pair = -1;                      ///< index of the collision model's candidate pair
  int body_a = world_index;           ///< body of shape A (world_index for the environment)
  int body_b = world_index;           ///< body of shape B
  Vector3 position = Vector3::Zero(); ///< world, m
  Vector3 normal = Vector3::UnitZ();  ///< world, unit, from A toward B
  Vector3 t1 = Vector3::UnitX();      ///< first tangent (world, unit)
  Vector3 t2 = Vector3::UnitY();      ///< second tangent (world, unit)
  double distance = 0.0;              ///< signed distance at the start of the step, m
  double friction = 1.0;              ///< Coulomb coefficient
  double restitution = 0.0;           ///< Newton coefficient of restitution in [0, 1]
};

/// A joint position limit as a unilateral constraint: sign * (q - bound) >= 0.
struct LimitConstraint {
  int dof = 0;            ///< limited dof
  double sign = 1.0;      ///< +1 for a lower limit, -1 for an upper limit
  double distance = 0.0;  ///< sign * (q - bound) at the start of the step (rad or m)
};

/// The assembled problem for one mini-step; sized for `contact_capacity` contacts (by default
/// ContactSettings::max_contacts) and every limited dof of the model when it is made, so
/// assembling and solving never allocate.
class ContactProblem {
 public:
  ContactProblem(const Model& model, const ContactSettings& settings) : ContactProblem(model, settings, settings.max_contacts) {}

  /// A problem holding at most `contact_capacity` (>= 1) contacts, e.g. the most a world's
  /// geometry can produce when that is fewer than max_contacts.
  ContactProblem(const Model& model, const ContactSettings& settings, int contact_capacity);

  /// Dofs of the model the problem was made for (0 for an island workspace).
  int dof_count() const { return nv_; }
  /// Most rows the problem can hold: rows_per_contact per contact plus two per limited dof.
  int row_capacity() const { return rows_per_contact * contact_capacity_ + limit_capacity_; }
  /// Most joint-limit rows the problem can hold.
  int limit_capacity() const { return limit_capacity_; }
  /// Most contacts the problem can hold.
  int contact_capacity() const { return contact_capacity_; }
  /// Removes every constraint.
  void clear();
  /// Adds a contact; returns false (and adds nothing) when the capacity is used up.
  bool add_contact(const ContactConstraint& contact);
  /// Adds a joint-limit constraint (capacity is two per limited dof, so it is never exceeded).
  void add_limit(const LimitConstraint& limit) {
    if (static_cast<int>(limits_.size()) < limit_capacity_) limits_.push_back(limit);
  }

  int contact_count() const { return static_cast<int>(contacts_.size()); }   ///< contacts in the problem
  int limit_count() const { return static_cast<int>(limits_.size()); }       ///< limits in the problem
  int row_count() const { return rows_per_contact * contact_count() + limit_count(); }  ///< rows in use
  int active_contact_count() const { return active_contacts_; }                          ///< contacts a solve sees
  int active_row_count() const { return limit_count() + rows_per_contact * active_contacts_; }  ///< rows a solve sees
  /// The normal row of contact c (its first row).
  int normal_row(int c) const { return limit_count() + rows_per_contact * c; }
  /// The first of the two tangent rows (t1, then t2) of contact c.
  int tangent_row(int c) const { return normal_row(c) + 1; }
  /// Lets the first `count` contacts take part in solves; the rest keep zero impulse.
  void set_active_contacts(int count);
  /// Swaps contacts i and j (to order them before a solve; call before assemble).
  void swap_contacts(int i, int j) { std::swap(contacts_[i], contacts_[j]); }
  const std::vector<ContactConstraint>& contacts() const { return contacts_; }  ///< the contacts
  const std::vector<LimitConstraint>& limits() const { return limits_; }        ///< the limits
  const ContactSettings& settings() const { return settings_; }                 ///< engine settings

  /// (rows x nv) constraint Jacobian; filled by assemble.
  auto jacobian() const { return jacobian_.topRows(row_count()); }
  /// (rows x nv) S = J L^-1 D^-1/2, with G = S S^T (see the file comment); filled by assemble.
  auto scaled_jacobian() const { return scaled_jacobian_.topRows(row_count()); }
  /// The dofs in which the active rows of S can be nonzero: a workspace's loaded island's, a
  /// whole problem's one island's, else the model's. Needs assemble (or load_island).
  DofRange solver_dofs() const {
    if (source_ != nullptr) return island_dofs_;
    if (island_count() == 1) return {island_first_dof_[0], island_end_dof_[0]};
    return {0, nv_};
  }
  /// The dofs outside which row `row` of S is zero (within solver_dofs()).
  DofRange row_dofs(int row) const {
    if (source_ != nullptr) return source_->row_dofs(loaded_rows_[row]);
    if (!has_row_dof_spans()) return {0, nv_};
    return {row_first_dof_[row], row_end_dof_[row]};
  }
  /// The dofs of row `row`'s one or two trees, ascending (the second empty for one tree), outside
  /// which its row of S is zero; for a one-tree model, all dofs.
  std::array<DofRange, 2> row_tree_dofs(int row) const {
    if (source_ != nullptr) return source_->row_tree_dofs(loaded_rows_[row]);
    if (!has_row_dof_spans()) return {DofRange{0, nv_}, DofRange{}};
    return {row_tree_spans_[2 * static_cast<std::size_t>(row)], row_tree_spans_[2 * static_cast<std::size_t>(row) + 1]};
  }
  /// Entry (row, dof) of S = J L^-1 D^-1/2; a workspace reads it from the problem its island was
  /// loaded from, which must still be there.
  double scaled_entry(int row, int dof) const {
    return source_ != nullptr ? source_->scaled_jacobian_(loaded_rows_[row], dof) : scaled_jacobian_(row, dof);
  }
  /// S.row(row) w over the row's trees' dofs (w: one entry per dof).
  template <typename Dofs>
  double scaled_row_dot(int row, const Dofs& w) const {
    const double* entries = scaled_row_data(row);
    double sum = 0.0;
    for (const DofRange& dofs : row_tree_dofs(row)) {
      for (int dof = dofs.first; dof < dofs.end; ++dof) sum += entries[dof] * w(dof);
    }
    return sum;
  }
  /// w += factor S.row(row)^T over the row's trees' dofs.
  template <typename Dofs>
  void add_scaled_row(int row, double factor, Dofs& w) const {
    const double* entries = scaled_row_data(row);
    for (const DofRange& dofs : row_tree_dofs(row)) {
      for (int dof = dofs.first; dof < dofs.end; ++dof) w(dof) += factor * entries[dof];
    }
  }
  /// out = G x over the first x.size() rows, through S: S (S^T x) + R x, with `dofs` (nv) as
  /// scratch. Needs the rows past x.size() out of the product (inactive, or of other islands).
  template <typename Impulse, typename Out, typename Dofs>
  void multiply_delassus(const Impulse& x, Out&& out, Dofs&& dofs) const {
    dofs.setZero();
    for (int row = 0; row < x.size(); ++row) {
      if (x(row) != 0.0) add_scaled_row(row, x(row), dofs);
    }
    for (int row = 0; row < x.size(); ++row) out(row) = scaled_row_dot(row, dofs) + regularization_(row) * x(row);
  }
  /// False when the last assemble left G unformed (see the file comment) and nothing has asked
  /// for it since: solvers then take its products through S (multiply_delassus).
  bool delassus_formed() const { return delassus_formed_; }
  /// G(row, row), regularised, formed or not.
  double delassus_diagonal(int row) const {
    if (delassus_formed_) return delassus_(row, row);
    if (row < limit_count()) return limit_diagonal_(row);
    return own_blocks_[static_cast<std::size_t>((row - limit_count()) / rows_per_contact)].diagonal()((row - limit_count()) % rows_per_contact);
  }
  /// The 2 x 2 block of G on contact c's tangent rows, regularised, formed or not.
  Eigen::Matrix2d tangent_block(int c) const {
    if (delassus_formed_) return delassus_.block<2, 2>(tangent_row(c), tangent_row(c));
    return own_blocks_[static_cast<std::size_t>(c)].bottomRightCorner<2, 2>();
  }
  /// (rows x rows) Delassus operator J M^-1 J^T, regularised; filled by assemble (or formed here
  /// when assemble left it to products through S).
  auto delassus() const {
    form_delassus();
    return delassus_.topLeftCorner(row_count(), row_count());
  }
  /// (rows) the regularisation added to each row's diagonal entry of the Delassus operator (see
  /// the file comment); G minus this diagonal is the rigid model's J M^-1 J^T.
  auto regularization() const { return regularization_.head(row_count()); }
  /// The active rows' block of the Delassus operator, what solvers work on (formed here when
  /// assemble left it to products through S).
  auto active_delassus() const {
    form_delassus();
    return delassus_.topLeftCorner(active_row_count(), active_row_count());
  }
  /// (rows) J v*: the row velocities without constraint impulses; filled by set_free_velocity.
  auto free_row_velocity() const { return free_row_velocity_.head(row_count()); }
  /// (rows) for normal and limit rows the least admissible velocity after the step (m/s or
  /// rad/s); zero for tangent rows; filled by set_free_velocity.
  auto target() const { return target_.head(row_count()); }
  /// (rows) J v: the row velocities at the start of the step; filled by assemble.
  auto velocity_before() const { return velocity_before_.head(row_count()); }
  /// (rows) the impulse per row: written by a contact solver, read by apply.
  auto impulse() { return impulse_.head(row_count()); }
  /// (rows) the impulse per row.
  auto impulse() const { return impulse_.head(row_count()); }

  /// Fills the Jacobian, M^-1 J^T and the Delassus operator, and finds the islands. Needs the
  /// poses, velocities and the mass-matrix factorisation in `data`.
  void assemble(const Model& model, const Data& data);

  /// Islands found by the last assemble (0 without rows; see the file comment).
  int island_count() const { return static_cast<int>(island_contact_offsets_.size()) - 1; }

  /// A problem with `whole`'s settings and capacities that holds one island of it at a time, for
  /// a solver: it has the solvers' data (Delassus operator, regularisation, row velocities,
  /// targets, impulses, contacts, limits, remembered impulses) but no Jacobian, and it cannot be
  /// assembled. Its buffers are sized when it is made (not at all when `whole`'s model has one
  /// tree, whose problems are a single island).
  static ContactProblem island_workspace(const ContactProblem& whole);

  /// Makes this workspace island `island` of `whole`: its limits and active contacts, in their
  /// order in `whole`, all active, with their blocks of every row quantity and `whole`'s
  /// remembered impulses (so `warm_start` finds the same ones), and S read from `whole`
  /// (scaled_entry), which must outlive the solve. False when the island has no active row.
  /// Never allocates.
  bool load_island(const ContactProblem& whole, int island);

  /// Writes this workspace's impulses into the rows of `whole` that the last load_island took.
  void store_island(ContactProblem& whole) const;

  /// Sets the right-hand side for a mini-step of `h` seconds whose unconstrained velocity is
  /// `free_velocity` (v*): J v* and the targets from gap closing, penetration removal and, unless
  /// `with_restitution` is false, restitution; then turns each contact's tangents toward its free
  /// sliding velocity (see the file comment). Needs assemble.
  template <typename Vector>
  void set_free_velocity(const Eigen::MatrixBase<Vector>& free_velocity, double h, bool with_restitution = true) {
    multiply_jacobian(free_row_velocity_.head(row_count()), free_velocity);
    restitution_contacts_ = 0;
    for (int l = 0; l < limit_count(); ++l) target_(l) = normal_target(limits_[l].distance, velocity_before_(l), 0.0, h);
    for (int c = 0; c < contact_count(); ++c) {
      const ContactConstraint& contact = contacts_[c];
      const int row = normal_row(c);
      target_(row) = normal_target(contact.distance, velocity_before_(row), with_restitution ? contact.restitution : 0.0, h);
      target_.segment<2>(tangent_row(c)).setZero();
    }
    align_tangents_with_free_velocity();
  }

  /// Contacts whose target the last set_free_velocity raised to a restitution bounce.
  int restitution_contacts() const { return restitution_contacts_; }

  /// Kinetic energy the impulses add (J, negative when they dissipate): with v+ = v* + M^-1 J^T
  /// impulse, KE(v+) - KE(v*) = impulse . (J v* + G impulse / 2). Newton restitution at several
  /// simultaneous contacts can make this positive, which no collision with restitution below 1
  /// may do. Needs a solve.
  double impulse_work() const;

  /// Keeps the impulses of the active rows (call after an accepted solve) for `warm_start`.
  void remember_impulses();

  /// Writes into the active rows of `impulse()` the remembered impulses of the same contacts and
  /// limits (zero where none matches): a starting guess for an iterative solver.
  void warm_start();

  /// v+ = v* + M^-1 J^T impulse, written into `velocity` (which holds v* on entry); `data` is
  /// what assemble was given.
  template <typename Vector>
  void apply(const Model& model, const Data& data, Eigen::MatrixBase<Vector>& velocity) {
    // S^T impulse, row by row over each row's dof span (a row of zero impulse adds nothing).
    velocity_change_.setZero();
    for (int row = 0; row < row_count(); ++row) {
      if (impulse_(row) == 0.0) continue;
      const DofRange dofs = row_dofs(row);
      velocity_change_.segment(dofs.first, dofs.size()) += impulse_(row) * scaled_jacobian_.row(row).segment(dofs.first, dofs.size()).transpose();
    }
    unscale_by_inverse_mass_factor(model, data, velocity_change_);
    velocity += velocity_change_;
  }

  /// The velocity of row `row` (m/s, or rad/s for a limit) at the generalized velocity `v`:
  /// J.row(row) v, over the row's dof span. Needs assemble.
  template <typename Vector>
  double row_velocity(int row, const Eigen::MatrixBase<Vector>& v) const {
    // A sum in dof order, as the products of Eigen's column-major kernels take it (so a model's
    // results do not depend on how J is stored).
    const DofRange dofs = row_dofs(row);
    const double* entries = jacobian_.row(row).data();
    double velocity = 0.0;
    for (int dof = dofs.first; dof < dofs.end; ++dof) velocity += entries[dof] * v(dof);
    return velocity;
  }

  /// Row velocities after the impulses: J v* + G impulse (m/s), for residual checks and events.
  template <typename Vector>
  void row_velocity_after(Eigen::MatrixBase<Vector>& out) const {
    const int rows = row_count();
    if (!delassus_formed_) {
      multiply_delassus(impulse_.head(rows), out, product_dofs_);
      out += free_row_velocity_.head(rows);
      return;
    }
    if (island_count() > 1) {
      // G is block diagonal over the islands.
      for (int island = 0; island < island_count(); ++island) {
        for (const int i : island_rows(island)) {
          double velocity = free_row_velocity_(i);
          for (const int j : island_rows(island)) velocity += delassus_(i, j) * impulse_(j);
          out(i) = velocity;
        }
      }
      return;
    }
    multiply(out, delassus_.topLeftCorner(rows, rows), impulse_.head(rows));
    out += free_row_velocity_.head(rows);
  }

 private:
  struct IslandWorkspaceTag {};
  ContactProblem(const ContactProblem& whole, IslandWorkspaceTag);

  static int checked_contact_capacity(int capacity);

  // Numbers each kinematic tree (a root body with its descendants) that has dofs, and records
  // the dof span of each; bodies of dofless trees get -1.
  void index_trees(const Model& model);

  // Fills the island lists from the contacts and limits (see the file comment).
  void find_islands();

  // S and G = S S^T for a model of several trees, tree by tree: each tree's rows (those whose
  // bodies hang from it) are scaled by its factor over its dofs alone, and take the products
  // of their S entries there. Two rows that share no tree are uncoupled (zero), so this costs
  // the sum over trees of each tree's rows times its dofs (times its rows, for G), not all rows
  // times nv. Needs S zero outside the rows' trees.
  void tree_delassus(const Model& model, const Data& data);

  // G = S S^T for a one-tree problem of few rows: each entry of the lower triangle the dot
  // product of two rows of S (contiguous, S being row-major) over the dofs where the first is not
  // zero (a row's bodies hang from some of the tree's dofs only), mirrored to the upper.
  void small_delassus();

  // Rows up to which small_delassus is used rather than Eigen's blocked rank update, and the
  // products with G are taken coefficient by coefficient (multiply).
  static constexpr int small_delassus_rows = 24;

  // Rows from which a single island of several trees leaves G unformed (see the file comment):
  // below them forming it costs little (the four-box stack's 48 rows) and its dense products
  // are quick.
  static constexpr int matrix_free_rows = 96;

  // Forms G from S when assemble left it unformed: the tree_delassus sums over each tree's rows
  // of the (turned) S, plus the regularisation.
  void form_delassus() const;

  // Contact c's own 3 x 3 block and each limit's diagonal entry of G from S, unregularised, tree
  // by tree (for a problem whose G assemble leaves unformed).
  void own_delassus_blocks();

  // Turns contact c's own block (rows and columns of its tangents) as its tangents turn.
  void turn_own_block(int contact, double cosine, double sine);

  // The first entry of row `row` of S (a workspace's from its source), dof k at [k].
  const double* scaled_row_data(int row) const {
    return source_ != nullptr ? source_->scaled_jacobian_.row(loaded_rows_[row]).data() : scaled_jacobian_.row(row).data();
  }

  // out = matrix * vector: for a problem of few rows by coefficients, which costs less than
  // setting up Eigen's blocked matrix-vector kernel; else by that kernel.
  template <typename Out, typename Matrix, typename Vector>
  void multiply(Out&& out, const Matrix& matrix, const Vector& vector) const {
    if (row_count() <= small_delassus_rows) {
      out.noalias() = matrix.lazyProduct(vector);
    } else {
      out.noalias() = matrix * vector;
    }
  }

  static int limited_dof_count(const Model& model);

  // True for a model of several trees, whose rows keep dof spans (see the file comment).
  bool has_row_dof_spans() const { return !row_first_dof_.empty(); }

  // The rows of island `island`, ascending (find_islands fills them when there are several).
  std::span<const int> island_rows(int island) const {
    const int first = island_row_offsets_[island];
    return {island_rows_.data() + first, static_cast<std::size_t>(island_row_offsets_[island + 1] - first)};
  }

  // out = J v, each row over its dof span (row_dofs).
  template <typename Out, typename Vector>
  void multiply_jacobian(Out&& out, const Vector& v) const {
    for (int row = 0; row < row_count(); ++row) out(row) = row_velocity(row, v);
  }

  // Turns the rows and columns of G of contact `contact`'s tangents by the angle of (cosine,
  // sine), as its tangents t1, t2 turn, within its island's rows.
  void turn_delassus_rows_and_columns(int contact, double cosine, double sine);

  // Clears J and S over the dof spans of the rows the last assemble filled, and sets each row's
  // span from its trees for the rows in use.
  void set_row_dof_spans();

  // For a many-tree problem, whose J, S and G are cleared only where they were written: zeroes
  // the rows of J and S and the rows and columns of G from the highest row used before up to
  // `rows` (the buffers start uninitialised).
  void zero_new_rows(int rows);

  // Zeroes G where the last assemble of a many-tree problem wrote it: the diagonal blocks of its
  // islands (the whole block of its rows when it had one island). Call before find_islands.
  void clear_island_blocks();

  // Turns the tangent pair of every contact about its normal so that t1 points along the
  // contact's free tangential velocity (J v*). The basis change is a rotation R of the two
  // tangent rows: J, S and the row velocities get R from the left, the
  // Delassus operator R G R^T; the regularisation is the same on both tangent rows, so R keeps it.
  void align_tangents_with_free_velocity();

  // The least normal velocity after the step: close a gap no faster than it can be closed in
  // h, push out a fraction of a penetration, and bounce with restitution when an impact happens.
  double normal_target(double distance, double approach_velocity, double restitution, double h);

  // What remember_impulses keeps of a contact: its pair, point (world, m), normal impulse (N s)
  // and friction impulse (world, N s).
  struct RememberedContact {
    int pair;
    Vector3 position;
    double normal;
    Vector3 friction;
  };
  // What remember_impulses keeps of a limit: its dof, side and impulse (N s or N m s).
  struct RememberedLimit {
    int dof;
    double sign;
    double impulse;
  };

  ContactSettings settings_;
  int nv_;
  std::vector<int> body_tree_;            // (bodies) tree index, -1 for a body of a dofless tree
  std::vector<int> dof_tree_;             // (dofs) tree index
  std::vector<int> tree_first_dof_;       // (trees) first dof of the tree's span
  std::vector<int> tree_end_dof_;         // (trees) one past its last dof
  std::vector<int> tree_parent_;          // (trees) union-find parent; find_islands
  std::vector<int> tree_island_;          // (trees) island index of a union-find root, or -1; find_islands
  std::vector<int> contact_island_;       // (contacts) island of each contact; find_islands
  std::vector<int> limit_island_;         // (limits) island of each limit; find_islands
  std::vector<int> island_contact_offsets_;  // (islands + 1) into island_contacts_
  std::vector<int> island_contacts_;      // (contacts) contact indices, island by island
  std::vector<int> island_limit_offsets_;    // (islands + 1) into island_limits_
  std::vector<int> island_limits_;        // (limits) limit indices, island by island
  std::vector<int> island_first_dof_;     // (islands) dof span of each island
  std::vector<int> island_end_dof_;
  std::vector<int> island_row_offsets_;   // (islands + 1) into island_rows_
  std::vector<int> island_rows_;          // (rows) the rows of each island, island by island; find_islands
  std::vector<int> loaded_rows_;          // (rows) in an island workspace: the rows of `whole` it holds; load_island
  const ContactProblem* source_ = nullptr;  // in an island workspace: the `whole` of the last load_island
  DofRange island_dofs_;                  // in an island workspace: the dofs of that island
  std::vector<int> tree_row_offsets_;     // (trees + 1) into tree_rows_; tree_delassus
  std::vector<int> tree_rows_;            // (<= 2 rows) the rows of each tree, ascending, tree by tree; tree_delassus
  std::vector<int> row_first_dof_;        // (rows; several trees only) first dof of each row's span; set_row_dof_spans
  std::vector<int> row_end_dof_;          // (rows) one past its last dof
  std::vector<int> small_delassus_dofs_;  // (nv) the dofs where a row of S is not zero; small_delassus
  std::vector<DofRange> row_tree_spans_;  // (2 rows) each row's trees' dofs, ascending (the second empty for one tree); set_row_dof_spans
  int spanned_rows_ = 0;                  // rows whose spans J and S hold; set_row_dof_spans
  mutable int delassus_rows_ = 0;         // rows of G that tree_delassus or form_delassus filled last; clear_island_blocks
  bool matrix_free_ = false;              // the last assemble left G to products through S (see the file comment)
  mutable bool delassus_formed_ = true;   // G holds the last assemble's operator (false while matrix_free_ and not asked for)
  std::vector<Eigen::Matrix3d> own_blocks_;  // (contacts; several trees only) each contact's own block of G, while matrix_free_
  Eigen::VectorXd limit_diagonal_;        // (limits; several trees only) each limit's diagonal entry of G, while matrix_free_
  mutable Eigen::VectorXd product_dofs_;  // (nv; several trees only) S^T x of multiply_delassus in row_velocity_after and impulse_work
  mutable Eigen::VectorXd product_rows_;  // (rows; several trees only) G x of impulse_work
  int zeroed_rows_ = 0;                   // rows of J and S, and of G's leading block, zeroed so far; zero_new_rows
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> tree_scaled_rows_;  // (rows x nv) one tree's rows of J, then of S; tree_delassus
  int active_contacts_ = 0;
  int restitution_contacts_ = 0;
  int contact_capacity_;
  int limit_capacity_;
  std::vector<ContactConstraint> contacts_;
  std::vector<LimitConstraint> limits_;
  std::vector<RememberedContact> remembered_contacts_;
  std::vector<RememberedLimit> remembered_limits_;
  // J and S row by row: every product with them (J v, S^T impulse, the rows' turns, a tree's
  // gathered rows, the solvers' reads of S) runs along rows, which stored by columns of the
  // rows' whole capacity were a cache line apart per entry.
  RowMajorMatrix jacobian_;
  RowMajorMatrix scaled_jacobian_;
  Eigen::VectorXd velocity_change_;
  mutable Eigen::MatrixXd delassus_;  // mutable: formed on first access when assemble left it unformed
  Eigen::VectorXd free_row_velocity_;
  Eigen::VectorXd target_;
  Eigen::VectorXd impulse_;
  Eigen::VectorXd regularization_;
  Eigen::VectorXd velocity_before_;
};

}  // namespace partrace::contact

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/contact/impl/contact_problem.ipp>
#endif
