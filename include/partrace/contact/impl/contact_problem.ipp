#pragma once
/// \file
/// Definitions of partrace/contact/contact_problem.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/contact/contact_problem.hpp>

namespace partrace::contact {

PARTRACE_DECL ContactProblem::ContactProblem(const Model& model, const ContactSettings& settings, int contact_capacity)
    : settings_(settings),
      nv_(model.nv),
      contact_capacity_(checked_contact_capacity(contact_capacity)),
      limit_capacity_(2 * limited_dof_count(model)) {
  contacts_.reserve(contact_capacity_);
  limits_.reserve(limit_capacity_);
  remembered_contacts_.reserve(contact_capacity_);
  remembered_limits_.reserve(limit_capacity_);
  const int rows = row_capacity();
  // Left uninitialised: each assemble zeroes what it uses (see zero_new_rows), so a large capacity
  // costs address space rather than memory and time.
  jacobian_.resize(rows, nv_);
  scaled_jacobian_.resize(rows, nv_);
  velocity_change_ = Eigen::VectorXd::Zero(nv_);
  small_delassus_dofs_.resize(static_cast<std::size_t>(nv_));
  delassus_.resize(rows, rows);
  free_row_velocity_ = Eigen::VectorXd::Zero(rows);
  target_ = Eigen::VectorXd::Zero(rows);
  impulse_ = Eigen::VectorXd::Zero(rows);
  regularization_ = Eigen::VectorXd::Zero(rows);
  velocity_before_ = Eigen::VectorXd::Zero(rows);
  index_trees(model);
  const std::size_t trees = tree_first_dof_.size();
  tree_parent_.resize(trees);
  tree_island_.resize(trees);
  contact_island_.resize(static_cast<std::size_t>(contact_capacity_));
  limit_island_.resize(static_cast<std::size_t>(limit_capacity_));
  island_contact_offsets_.reserve(trees + 2);
  island_contact_offsets_.push_back(0);
  island_limit_offsets_.reserve(trees + 2);
  island_limit_offsets_.push_back(0);
  island_contacts_.resize(static_cast<std::size_t>(contact_capacity_));
  island_limits_.resize(static_cast<std::size_t>(limit_capacity_));
  island_first_dof_.reserve(trees + 1);
  island_end_dof_.reserve(trees + 1);
  island_row_offsets_.reserve(trees + 2);
  island_row_offsets_.push_back(0);
  if (trees > 1) {
    island_rows_.resize(static_cast<std::size_t>(rows));
    tree_row_offsets_.resize(trees + 1);
    tree_rows_.resize(2 * static_cast<std::size_t>(rows));  // a contact's rows hang from at most two trees
    tree_scaled_rows_.resize(rows, nv_);  // written before it is read; tree_delassus
    row_first_dof_.resize(static_cast<std::size_t>(rows));
    row_end_dof_.resize(static_cast<std::size_t>(rows));
    row_tree_spans_.resize(2 * static_cast<std::size_t>(rows));
    own_blocks_.resize(static_cast<std::size_t>(contact_capacity_));
    limit_diagonal_ = Eigen::VectorXd::Zero(limit_capacity_);
    product_dofs_ = Eigen::VectorXd::Zero(nv_);
    product_rows_ = Eigen::VectorXd::Zero(rows);
  }
}

PARTRACE_DECL ContactProblem::ContactProblem(const ContactProblem& whole, IslandWorkspaceTag)
    : settings_(whole.settings_),
      nv_(0),
      contact_capacity_(whole.contact_capacity_),
      limit_capacity_(whole.limit_capacity_) {
  if (whole.tree_first_dof_.size() <= 1) return;  // one tree: a single island, never loaded
  contacts_.reserve(contact_capacity_);
  limits_.reserve(limit_capacity_);
  remembered_contacts_.reserve(contact_capacity_);
  remembered_limits_.reserve(limit_capacity_);
  const int rows = row_capacity();
  delassus_.resize(rows, rows);  // load_island writes each island's block before a solver reads it
  free_row_velocity_ = Eigen::VectorXd::Zero(rows);
  target_ = Eigen::VectorXd::Zero(rows);
  impulse_ = Eigen::VectorXd::Zero(rows);
  regularization_ = Eigen::VectorXd::Zero(rows);
  velocity_before_ = Eigen::VectorXd::Zero(rows);
  loaded_rows_.resize(static_cast<std::size_t>(rows));
}

PARTRACE_DECL ContactProblem ContactProblem::island_workspace(const ContactProblem& whole) { return {whole, IslandWorkspaceTag{}}; }

PARTRACE_DECL void ContactProblem::index_trees(const Model& model) {
  const int bodies = model.body_count();
  std::vector<int> root(static_cast<std::size_t>(bodies));
  std::vector<int> first(static_cast<std::size_t>(bodies), model.nv);
  std::vector<int> end(static_cast<std::size_t>(bodies), 0);
  for (int b = 0; b < bodies; ++b) {
    const Body& body = model.bodies[b];
    root[b] = body.parent == world_index ? b : root[body.parent];
    if (body.nv == 0) continue;
    first[root[b]] = std::min(first[root[b]], body.v_index);
    end[root[b]] = std::max(end[root[b]], body.v_index + body.nv);
  }
  std::vector<int> tree_of_root(static_cast<std::size_t>(bodies), -1);
  for (int b = 0; b < bodies; ++b) {
    if (model.bodies[b].parent != world_index || end[b] == 0) continue;
    tree_of_root[b] = static_cast<int>(tree_first_dof_.size());
    tree_first_dof_.push_back(first[b]);
    tree_end_dof_.push_back(end[b]);
  }
  body_tree_.resize(static_cast<std::size_t>(bodies));
  for (int b = 0; b < bodies; ++b) body_tree_[b] = tree_of_root[root[b]];
  dof_tree_.resize(static_cast<std::size_t>(model.nv));
  for (int dof = 0; dof < model.nv; ++dof) dof_tree_[dof] = body_tree_[model.dof_body[dof]];
}

PARTRACE_DECL void ContactProblem::find_islands() {
  const int trees = static_cast<int>(tree_first_dof_.size());
  if (trees <= 1) {
    // One tree (or none): every row in one island, the limits and contacts in their own order.
    // Written in place (resize within the reserved capacity, then the entries): this runs every
    // mini-step of every one-tree robot, where vector::assign's calls cost 2 % of a walker's step.
    const std::size_t islands = row_count() > 0 ? 1 : 0;
    std::fill_n(limit_island_.begin(), limit_count(), 0);
    std::fill_n(contact_island_.begin(), contact_count(), 0);
    std::iota(island_limits_.begin(), island_limits_.begin() + limit_count(), 0);
    std::iota(island_contacts_.begin(), island_contacts_.begin() + contact_count(), 0);
    island_limit_offsets_.resize(islands + 1);
    island_contact_offsets_.resize(islands + 1);
    island_row_offsets_.resize(islands + 1);
    island_first_dof_.resize(islands);
    island_end_dof_.resize(islands);
    island_limit_offsets_[0] = 0;
    island_contact_offsets_[0] = 0;
    island_row_offsets_[0] = 0;
    if (islands == 1) {
      island_limit_offsets_[1] = limit_count();
      island_contact_offsets_[1] = contact_count();
      island_row_offsets_[1] = 0;
      island_first_dof_[0] = trees == 1 ? tree_first_dof_[0] : nv_;
      island_end_dof_[0] = trees == 1 ? tree_end_dof_[0] : 0;
    }
    return;
  }
  for (int t = 0; t < trees; ++t) {
    tree_parent_[t] = t;
    tree_island_[t] = -1;
  }
  const auto find = [&](int t) {
    while (tree_parent_[t] != t) t = tree_parent_[t] = tree_parent_[tree_parent_[t]];
    return t;
  };
  const auto tree_of = [&](int body) { return body == world_index ? -1 : body_tree_[body]; };
  for (const ContactConstraint& contact : contacts_) {
    const int a = tree_of(contact.body_a);
    const int b = tree_of(contact.body_b);
    if (a < 0 || b < 0) continue;
    const int root_a = find(a);
    const int root_b = find(b);
    if (root_a != root_b) tree_parent_[std::max(root_a, root_b)] = std::min(root_a, root_b);
  }
  // Islands are numbered in the order their first row appears. A contact on no tree (between
  // bodies without dofs: its Jacobian row is zero) couples with nothing and joins island 0,
  // afterwards, so that it never makes an island of its own (a one-tree model keeps one island).
  int islands = 0;
  const auto island_of = [&](int tree) {
    int& island = tree_island_[find(tree)];
    if (island < 0) island = islands++;
    return island;
  };
  for (int l = 0; l < limit_count(); ++l) limit_island_[l] = island_of(dof_tree_[limits_[l].dof]);
  for (int c = 0; c < contact_count(); ++c) {
    const int a = tree_of(contacts_[c].body_a);
    const int tree = a >= 0 ? a : tree_of(contacts_[c].body_b);
    contact_island_[c] = tree >= 0 ? island_of(tree) : -1;
  }
  for (int c = 0; c < contact_count(); ++c) {
    if (contact_island_[c] >= 0) continue;
    contact_island_[c] = 0;
    islands = std::max(islands, 1);
  }
  // Counting sort of the limits and contacts by island, keeping their order within each.
  const auto sort_by_island = [islands](const std::vector<int>& island_of_item, int items, std::vector<int>& offsets, std::vector<int>& sorted) {
    offsets.assign(static_cast<std::size_t>(islands) + 1, 0);
    for (int i = 0; i < items; ++i) ++offsets[island_of_item[i] + 1];
    for (int k = 0; k < islands; ++k) offsets[k + 1] += offsets[k];
    for (int i = 0; i < items; ++i) sorted[offsets[island_of_item[i]]++] = i;
    for (int k = islands; k > 0; --k) offsets[k] = offsets[k - 1];
    offsets[0] = 0;
  };
  sort_by_island(limit_island_, limit_count(), island_limit_offsets_, island_limits_);
  sort_by_island(contact_island_, contact_count(), island_contact_offsets_, island_contacts_);
  // Each island's rows, ascending: its limits' rows, then its contacts' (limits come first).
  island_row_offsets_.assign(static_cast<std::size_t>(islands) + 1, 0);
  if (islands > 1) {
    int row = 0;
    for (int island = 0; island < islands; ++island) {
      for (int k = island_limit_offsets_[island]; k < island_limit_offsets_[island + 1]; ++k) island_rows_[row++] = island_limits_[k];
      for (int k = island_contact_offsets_[island]; k < island_contact_offsets_[island + 1]; ++k) {
        for (int r = 0; r < rows_per_contact; ++r) island_rows_[row++] = normal_row(island_contacts_[k]) + r;
      }
      island_row_offsets_[island + 1] = row;
    }
  }
  island_first_dof_.assign(static_cast<std::size_t>(islands), nv_);
  island_end_dof_.assign(static_cast<std::size_t>(islands), 0);
  for (int t = 0; t < trees; ++t) {
    const int island = tree_island_[find(t)];
    if (island < 0) continue;
    island_first_dof_[island] = std::min(island_first_dof_[island], tree_first_dof_[t]);
    island_end_dof_[island] = std::max(island_end_dof_[island], tree_end_dof_[t]);
  }
}

PARTRACE_DECL void ContactProblem::set_row_dof_spans() {
  for (int row = 0; row < spanned_rows_; ++row) {
    const int first = row_first_dof_[row];
    const int span = row_end_dof_[row] - first;
    jacobian_.row(row).segment(first, span).setZero();
    scaled_jacobian_.row(row).segment(first, span).setZero();
  }
  const auto tree_dofs = [&](int tree) { return tree < 0 ? DofRange{} : DofRange{tree_first_dof_[tree], tree_end_dof_[tree]}; };
  for (int l = 0; l < limit_count(); ++l) {
    const int tree = dof_tree_[limits_[l].dof];
    row_first_dof_[l] = tree_first_dof_[tree];
    row_end_dof_[l] = tree_end_dof_[tree];
    row_tree_spans_[2 * static_cast<std::size_t>(l)] = tree_dofs(tree);
    row_tree_spans_[2 * static_cast<std::size_t>(l) + 1] = DofRange{};
  }
  const auto tree_of = [&](int body) { return body == world_index ? -1 : body_tree_[body]; };
  for (int c = 0; c < contact_count(); ++c) {
    int first = nv_;
    int end = 0;
    int a = tree_of(contacts_[c].body_a);
    int b = tree_of(contacts_[c].body_b);
    for (const int tree : {a, b}) {
      if (tree < 0) continue;
      first = std::min(first, tree_first_dof_[tree]);
      end = std::max(end, tree_end_dof_[tree]);
    }
    if (end == 0) first = 0;  // on no tree: an empty span
    // The trees' spans ascending, the second empty when the contact hangs from one tree.
    if (a < 0 || a == b) std::swap(a, b);
    if (b == a) b = -1;
    if (b >= 0 && tree_first_dof_[b] < tree_first_dof_[a]) std::swap(a, b);
    for (int r = 0; r < rows_per_contact; ++r) {
      const int row = normal_row(c) + r;
      row_first_dof_[row] = first;
      row_end_dof_[row] = end;
      row_tree_spans_[2 * static_cast<std::size_t>(row)] = tree_dofs(a);
      row_tree_spans_[2 * static_cast<std::size_t>(row) + 1] = tree_dofs(b);
    }
  }
  spanned_rows_ = row_count();
  zero_new_rows(spanned_rows_);
}

PARTRACE_DECL void ContactProblem::zero_new_rows(int rows) {
  if (rows <= zeroed_rows_) return;
  const int added = rows - zeroed_rows_;
  jacobian_.middleRows(zeroed_rows_, added).setZero();
  scaled_jacobian_.middleRows(zeroed_rows_, added).setZero();
  delassus_.block(0, zeroed_rows_, rows, added).setZero();
  delassus_.block(zeroed_rows_, 0, added, zeroed_rows_).setZero();
  zeroed_rows_ = rows;
}

PARTRACE_DECL void ContactProblem::tree_delassus(const Model& model, const Data& data) {
  const int rows = row_count();
  const int trees = static_cast<int>(tree_first_dof_.size());
  auto G = delassus_.topLeftCorner(rows, rows);  // zero, but for the diagonal blocks of the last islands: clear_island_blocks
  const auto tree_of = [&](int body) { return body == world_index ? -1 : body_tree_[body]; };
  // Each tree's rows, ascending (a counting sort: limits' rows first, then contacts' in order).
  std::fill(tree_row_offsets_.begin(), tree_row_offsets_.end(), 0);
  const auto for_each_row_tree = [&](auto&& visit) {
    for (int l = 0; l < limit_count(); ++l) visit(l, dof_tree_[limits_[l].dof]);
    for (int c = 0; c < contact_count(); ++c) {
      const int a = tree_of(contacts_[c].body_a);
      const int b = tree_of(contacts_[c].body_b);
      for (int r = 0; r < rows_per_contact; ++r) {
        if (a >= 0) visit(normal_row(c) + r, a);
        if (b >= 0 && b != a) visit(normal_row(c) + r, b);
      }
    }
  };
  for_each_row_tree([&](int, int tree) { ++tree_row_offsets_[tree + 1]; });
  for (int t = 0; t < trees; ++t) tree_row_offsets_[t + 1] += tree_row_offsets_[t];
  for_each_row_tree([&](int row, int tree) { tree_rows_[tree_row_offsets_[tree]++] = row; });
  for (int t = trees; t > 0; --t) tree_row_offsets_[t] = tree_row_offsets_[t - 1];
  tree_row_offsets_[0] = 0;
  for (int t = 0; t < trees; ++t) {
    const int first_dof = tree_first_dof_[t];
    const int span = tree_end_dof_[t] - first_dof;
    const int* tree_rows = tree_rows_.data() + tree_row_offsets_[t];
    const int count = tree_row_offsets_[t + 1] - tree_row_offsets_[t];
    if (count == 0) continue;
    auto scaled = tree_scaled_rows_.topLeftCorner(count, span);
    for (int i = 0; i < count; ++i) scaled.row(i) = jacobian_.row(tree_rows[i]).segment(first_dof, span);
    scale_tree_by_inverse_mass_factor(model, data, first_dof, scaled);
    for (int i = 0; i < count; ++i) scaled_jacobian_.row(tree_rows[i]).segment(first_dof, span) = scaled.row(i);
    if (matrix_free_) continue;  // G left to products through S
    for (int i = 0; i < count; ++i) {
      for (int j = 0; j <= i; ++j) G(tree_rows[i], tree_rows[j]) += scaled.row(i).dot(scaled.row(j));
    }
  }
  if (matrix_free_) return;
  // The lower triangle is filled (each tree's rows ascend); mirror it, within islands when several.
  if (island_count() > 1) {
    for (int island = 0; island < island_count(); ++island) {
      const std::span<const int> rows_of_island = island_rows(island);
      for (std::size_t j = 0; j < rows_of_island.size(); ++j) {
        for (std::size_t i = j + 1; i < rows_of_island.size(); ++i) G(rows_of_island[j], rows_of_island[i]) = G(rows_of_island[i], rows_of_island[j]);
      }
    }
  } else {
    G.triangularView<Eigen::StrictlyUpper>() = G.transpose();
  }
  delassus_rows_ = rows;
}

PARTRACE_DECL void ContactProblem::form_delassus() const {
  if (delassus_formed_) return;
  const int rows = row_count();
  auto G = delassus_.topLeftCorner(rows, rows);  // zero: cleared as in tree_delassus
  const int trees = static_cast<int>(tree_first_dof_.size());
  for (int t = 0; t < trees; ++t) {
    const int first_dof = tree_first_dof_[t];
    const int span = tree_end_dof_[t] - first_dof;
    const int* tree_rows = tree_rows_.data() + tree_row_offsets_[t];
    const int count = tree_row_offsets_[t + 1] - tree_row_offsets_[t];
    for (int i = 0; i < count; ++i) {
      const auto row_i = scaled_jacobian_.row(tree_rows[i]).segment(first_dof, span);
      for (int j = 0; j <= i; ++j) G(tree_rows[i], tree_rows[j]) += row_i.dot(scaled_jacobian_.row(tree_rows[j]).segment(first_dof, span));
    }
  }
  G.triangularView<Eigen::StrictlyUpper>() = G.transpose();  // one island
  G.diagonal() += regularization_.head(rows);
  delassus_rows_ = rows;
  delassus_formed_ = true;
}

PARTRACE_DECL void ContactProblem::own_delassus_blocks() {
  const auto dot = [&](int i, int j) {
    double sum = 0.0;
    for (const DofRange& dofs : row_tree_dofs(i)) sum += scaled_jacobian_.row(i).segment(dofs.first, dofs.size()).dot(scaled_jacobian_.row(j).segment(dofs.first, dofs.size()));
    return sum;
  };
  for (int l = 0; l < limit_count(); ++l) limit_diagonal_(l) = dot(l, l);
  for (int c = 0; c < contact_count(); ++c) {
    Eigen::Matrix3d& block = own_blocks_[static_cast<std::size_t>(c)];
    const int first = normal_row(c);
    for (int i = 0; i < rows_per_contact; ++i) {
      for (int j = 0; j <= i; ++j) block(i, j) = block(j, i) = dot(first + i, first + j);
    }
  }
}

PARTRACE_DECL void ContactProblem::turn_own_block(int contact, double cosine, double sine) {
  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  turn.bottomRightCorner<2, 2>() << cosine, sine, -sine, cosine;
  Eigen::Matrix3d& block = own_blocks_[static_cast<std::size_t>(contact)];
  block = (turn * block * turn.transpose()).eval();
}

PARTRACE_DECL void ContactProblem::clear_island_blocks() {
  if (island_count() > 1) {
    for (int island = 0; island < island_count(); ++island) {
      for (const int j : island_rows(island)) {
        for (const int i : island_rows(island)) delassus_(i, j) = 0.0;
      }
    }
  } else {
    delassus_.topLeftCorner(delassus_rows_, delassus_rows_).setZero();
  }
  delassus_rows_ = 0;
}

PARTRACE_DECL void ContactProblem::small_delassus() {
  const int rows = row_count();
  const int dofs = nv_;
  const Eigen::Index stride = delassus_.outerStride();
  double* const g = delassus_.data();
  int* const nonzero = small_delassus_dofs_.data();
  for (int j = 0; j < rows; ++j) {
    const double* row_j = scaled_jacobian_.row(j).data();
    int count = 0;
    for (int k = 0; k < dofs; ++k) {
      if (row_j[k] != 0.0) nonzero[count++] = k;
    }
    const auto store = [&](int i, double entry) {  // G(i, j) and its mirror G(j, i)
      g[j * stride + i] = entry;
      g[i * stride + j] = entry;
    };
    // Four entries at a time, each summed in dof order on its own: independent sums the
    // processor overlaps, the same bits as one at a time.
    int i = j;
    for (; i + 4 <= rows; i += 4) {
      const double* row_0 = scaled_jacobian_.row(i).data();
      const double* row_1 = scaled_jacobian_.row(i + 1).data();
      const double* row_2 = scaled_jacobian_.row(i + 2).data();
      const double* row_3 = scaled_jacobian_.row(i + 3).data();
      double entry_0 = 0.0, entry_1 = 0.0, entry_2 = 0.0, entry_3 = 0.0;
      for (int n = 0; n < count; ++n) {
        const int k = nonzero[n];
        const double s = row_j[k];
        entry_0 += s * row_0[k];
        entry_1 += s * row_1[k];
        entry_2 += s * row_2[k];
        entry_3 += s * row_3[k];
      }
      store(i, entry_0);
      store(i + 1, entry_1);
      store(i + 2, entry_2);
      store(i + 3, entry_3);
    }
    for (; i < rows; ++i) {
      const double* row_i = scaled_jacobian_.row(i).data();
      double entry = 0.0;
      for (int n = 0; n < count; ++n) entry += row_j[nonzero[n]] * row_i[nonzero[n]];
      store(i, entry);
    }
  }
}

PARTRACE_DECL bool ContactProblem::load_island(const ContactProblem& whole, int island) {
  if (delassus_.rows() < row_capacity()) throw std::logic_error("ContactProblem::load_island: not an island workspace of a model with several trees");
  contacts_.clear();
  limits_.clear();
  int rows = 0;
  for (int k = whole.island_limit_offsets_[island]; k < whole.island_limit_offsets_[island + 1]; ++k) {
    const int l = whole.island_limits_[k];
    limits_.push_back(whole.limits_[l]);
    loaded_rows_[rows++] = l;
  }
  for (int k = whole.island_contact_offsets_[island]; k < whole.island_contact_offsets_[island + 1]; ++k) {
    const int c = whole.island_contacts_[k];
    if (c >= whole.active_contacts_) continue;
    contacts_.push_back(whole.contacts_[c]);
    for (int r = 0; r < rows_per_contact; ++r) loaded_rows_[rows++] = whole.normal_row(c) + r;
  }
  active_contacts_ = contact_count();
  source_ = &whole;
  island_dofs_ = {whole.island_first_dof_[island], whole.island_end_dof_[island]};
  if (rows == 0) return false;
  remembered_contacts_ = whole.remembered_contacts_;
  remembered_limits_ = whole.remembered_limits_;
  for (int j = 0; j < rows; ++j) {
    const int from = loaded_rows_[j];
    for (int i = 0; i < rows; ++i) delassus_(i, j) = whole.delassus_(loaded_rows_[i], from);
    regularization_(j) = whole.regularization_(from);
    free_row_velocity_(j) = whole.free_row_velocity_(from);
    target_(j) = whole.target_(from);
    velocity_before_(j) = whole.velocity_before_(from);
    impulse_(j) = whole.impulse_(from);
  }
  return true;
}

PARTRACE_DECL void ContactProblem::store_island(ContactProblem& whole) const {
  for (int j = 0; j < row_count(); ++j) whole.impulse_(loaded_rows_[j]) = impulse_(j);
}

PARTRACE_DECL void ContactProblem::clear() {
  contacts_.clear();
  limits_.clear();
  active_contacts_ = 0;
}

PARTRACE_DECL bool ContactProblem::add_contact(const ContactConstraint& contact) {
  if (static_cast<int>(contacts_.size()) >= contact_capacity_) return false;
  contacts_.push_back(contact);
  return true;
}

PARTRACE_DECL void ContactProblem::set_active_contacts(int count) {
  active_contacts_ = std::clamp(count, 0, contact_count());
  impulse_.segment(active_row_count(), row_count() - active_row_count()).setZero();
}

PARTRACE_DECL void ContactProblem::assemble(const Model& model, const Data& data) {
  const int rows = row_count();
  auto J = jacobian_.topRows(rows);
  if (has_row_dof_spans()) {
    set_row_dof_spans();
  } else {
    J.setZero();
  }
  for (int l = 0; l < limit_count(); ++l) J(l, limits_[l].dof) = limits_[l].sign;
  for (int c = 0; c < contact_count(); ++c) {
    const ContactConstraint& contact = contacts_[c];
    Eigen::Matrix3d directions;
    directions << contact.normal, contact.t1, contact.t2;
    auto contact_rows = J.middleRows<rows_per_contact>(normal_row(c));
    if (contact.body_b != world_index)
      add_directional_jacobians(model, data, contact.body_b, contact.position, directions, 1.0, contact_rows);
    if (contact.body_a != world_index)
      add_directional_jacobians(model, data, contact.body_a, contact.position, directions, -1.0, contact_rows);
  }
  auto S = scaled_jacobian_.topRows(rows);
  if (has_row_dof_spans()) clear_island_blocks();  // before find_islands forgets the last islands
  find_islands();
  matrix_free_ = has_row_dof_spans() && island_count() == 1 && rows >= matrix_free_rows;
  delassus_formed_ = !matrix_free_;
  auto G = delassus_.topLeftCorner(rows, rows);
  auto R = regularization_.head(rows);
  if (matrix_free_) {
    tree_delassus(model, data);  // S alone
    own_delassus_blocks();
    for (int l = 0; l < limit_count(); ++l) {
      R(l) = settings_.regularization * limit_diagonal_(l);
      limit_diagonal_(l) += R(l);
    }
    for (int c = 0; c < contact_count(); ++c) {
      Eigen::Matrix3d& block = own_blocks_[static_cast<std::size_t>(c)];
      const double regularization = settings_.regularization * smallest_eigenvalue_measure(block);
      R.segment<rows_per_contact>(normal_row(c)).setConstant(regularization);
      block.diagonal().array() += regularization;
    }
    multiply_jacobian(velocity_before_.head(rows), data.v);
    return;
  }
  if (has_row_dof_spans()) {
    tree_delassus(model, data);
  } else {
    S = J;
    scale_by_inverse_mass_factor(model, data, S);
    if (rows <= small_delassus_rows) {
      small_delassus();
    } else {
      G.setZero();
      G.selfadjointView<Eigen::Lower>().rankUpdate(S);
      G.triangularView<Eigen::StrictlyUpper>() = G.transpose();
    }
  }
  for (int l = 0; l < limit_count(); ++l) R(l) = settings_.regularization * G(l, l);
  for (int c = 0; c < contact_count(); ++c) {
    const int first = normal_row(c);
    const double own_scale = smallest_eigenvalue_measure(G.block<rows_per_contact, rows_per_contact>(first, first));
    R.segment<rows_per_contact>(first).setConstant(settings_.regularization * own_scale);
  }
  G.diagonal() += R;
  multiply_jacobian(velocity_before_.head(rows), data.v);
}

PARTRACE_DECL double ContactProblem::impulse_work() const {
  const int rows = active_row_count();
  double work = 0.0;
  if (!delassus_formed_) {
    multiply_delassus(impulse_.head(rows), product_rows_.head(rows), product_dofs_);
    for (int i = 0; i < rows; ++i) {
      if (impulse_(i) != 0.0) work += impulse_(i) * (free_row_velocity_(i) + 0.5 * product_rows_(i));
    }
    return work;
  }
  for (int i = 0; i < rows; ++i) {
    if (impulse_(i) == 0.0) continue;
    work += impulse_(i) * (free_row_velocity_(i) + 0.5 * delassus_.row(i).head(rows).dot(impulse_.head(rows)));
  }
  return work;
}

PARTRACE_DECL void ContactProblem::remember_impulses() {
  remembered_contacts_.clear();
  remembered_limits_.clear();
  for (int l = 0; l < limit_count(); ++l) remembered_limits_.push_back({limits_[l].dof, limits_[l].sign, impulse_(l)});
  for (int c = 0; c < active_contacts_; ++c) {
    const ContactConstraint& contact = contacts_[c];
    const int tangent = tangent_row(c);
    remembered_contacts_.push_back(
        {contact.pair, contact.position, impulse_(normal_row(c)), impulse_(tangent) * contact.t1 + impulse_(tangent + 1) * contact.t2});
  }
}

PARTRACE_DECL void ContactProblem::warm_start() {
  impulse_.head(active_row_count()).setZero();
  for (int l = 0; l < limit_count(); ++l) {
    for (const RememberedLimit& old : remembered_limits_) {
      if (old.dof == limits_[l].dof && old.sign == limits_[l].sign) impulse_(l) = old.impulse;
    }
  }
  for (int c = 0; c < active_contacts_; ++c) {
    const ContactConstraint& contact = contacts_[c];
    const RememberedContact* nearest = nullptr;
    double nearest_distance = warm_start_radius * warm_start_radius;
    for (const RememberedContact& old : remembered_contacts_) {
      if (old.pair != contact.pair) continue;
      const double distance = (old.position - contact.position).squaredNorm();
      if (distance <= nearest_distance) {
        nearest_distance = distance;
        nearest = &old;
      }
    }
    if (nearest == nullptr) continue;
    const int tangent = tangent_row(c);
    impulse_(normal_row(c)) = nearest->normal;
    impulse_(tangent) = nearest->friction.dot(contact.t1);
    impulse_(tangent + 1) = nearest->friction.dot(contact.t2);
  }
}

PARTRACE_DECL int ContactProblem::checked_contact_capacity(int capacity) {
  if (capacity < 1) throw std::invalid_argument("ContactProblem: contact_capacity must be at least 1, got " + std::to_string(capacity));
  return capacity;
}

PARTRACE_DECL int ContactProblem::limited_dof_count(const Model& model) {
  int count = 0;
  for (int k = 0; k < model.nv; ++k) {
    if (std::isfinite(model.lower_limit(k)) || std::isfinite(model.upper_limit(k))) ++count;
  }
  return count;
}

PARTRACE_DECL void ContactProblem::turn_delassus_rows_and_columns(int contact, double cosine, double sine) {
  const int first = tangent_row(contact);
  const int second = first + 1;
  double* const column_first = delassus_.col(first).data();
  double* const column_second = delassus_.col(second).data();
  double* const entries = delassus_.data();
  const Eigen::Index stride = delassus_.outerStride();
  // The two rows' own 2 x 2 block: turned as rows, then as columns.
  const double row_first_at_first = cosine * column_first[first] + sine * column_first[second];
  const double row_second_at_first = cosine * column_first[second] - sine * column_first[first];
  const double row_first_at_second = cosine * column_second[first] + sine * column_second[second];
  const double row_second_at_second = cosine * column_second[second] - sine * column_second[first];
  column_first[first] = cosine * row_first_at_first + sine * row_first_at_second;
  column_second[first] = cosine * row_first_at_second - sine * row_first_at_first;
  column_first[second] = cosine * row_second_at_first + sine * row_second_at_second;
  column_second[second] = cosine * row_second_at_second - sine * row_second_at_first;
  // Elsewhere G is symmetric (each turn keeps it so), so a turned row holds the turned column's
  // numbers: the columns are turned along their entries and copied into the rows.
  const auto turn = [&](int k) {
    if (k == first || k == second) return;
    const double a = column_first[k];
    const double b = column_second[k];
    column_first[k] = cosine * a + sine * b;
    column_second[k] = cosine * b - sine * a;
    entries[k * stride + first] = column_first[k];
    entries[k * stride + second] = column_second[k];
  };
  if (island_count() > 1) {
    // Outside its island's rows the contact's rows and columns of G are zero (see tree_delassus).
    for (const int k : island_rows(contact_island_[contact])) turn(k);
  } else {
    for (int k = 0; k < row_count(); ++k) turn(k);
  }
}

PARTRACE_DECL void ContactProblem::align_tangents_with_free_velocity() {
  for (int c = 0; c < contact_count(); ++c) {
    const int first = tangent_row(c);
    const int second = first + 1;
    // Velocities are far from where their squares overflow: std::hypot's care would cost more than it guards.
    const double speed = std::sqrt(free_row_velocity_(first) * free_row_velocity_(first) + free_row_velocity_(second) * free_row_velocity_(second));
    if (!(speed > 0.0)) continue;
    const double cosine = free_row_velocity_(first) / speed;
    const double sine = free_row_velocity_(second) / speed;
    auto rotate = [&](auto&& along_first, auto&& along_second) {
      for (Eigen::Index k = 0; k < along_first.size(); ++k) {
        const double a = along_first(k);
        const double b = along_second(k);
        along_first(k) = cosine * a + sine * b;
        along_second(k) = cosine * b - sine * a;
      }
    };
    // Outside its dof span the contact's rows of J and S are zero.
    const DofRange dofs = row_dofs(first);
    rotate(jacobian_.row(first).segment(dofs.first, dofs.size()), jacobian_.row(second).segment(dofs.first, dofs.size()));
    rotate(scaled_jacobian_.row(first).segment(dofs.first, dofs.size()), scaled_jacobian_.row(second).segment(dofs.first, dofs.size()));
    if (delassus_formed_) turn_delassus_rows_and_columns(c, cosine, sine);
    if (matrix_free_) turn_own_block(c, cosine, sine);
    rotate(free_row_velocity_.segment<1>(first), free_row_velocity_.segment<1>(second));
    rotate(velocity_before_.segment<1>(first), velocity_before_.segment<1>(second));
    ContactConstraint& contact = contacts_[c];
    const Vector3 t1 = cosine * contact.t1 + sine * contact.t2;
    contact.t2 = cosine * contact.t2 - sine * contact.t1;
    contact.t1 = t1;
  }
}

PARTRACE_DECL double ContactProblem::normal_target(double distance, double approach_velocity, double restitution, double h) {
  double target = distance >= 0.0 ? -distance / h : std::min(settings_.stabilization * (-distance) / h, settings_.max_correction_speed);
  const bool impact = distance <= settings_.touch_distance || distance + h * approach_velocity < 0.0;
  if (restitution > 0.0 && impact && approach_velocity < -settings_.restitution_threshold) {
    target = std::max(target, -restitution * approach_velocity);
    ++restitution_contacts_;
  }
  return target;
}

}  // namespace partrace::contact
