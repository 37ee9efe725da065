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
  jacobian_ = Eigen::MatrixXd::Zero(rows, nv_);
  scaled_jacobian_ = Eigen::MatrixXd::Zero(rows, nv_);
  velocity_change_ = Eigen::VectorXd::Zero(nv_);
  delassus_ = Eigen::MatrixXd::Zero(rows, rows);
  free_row_velocity_ = Eigen::VectorXd::Zero(rows);
  target_ = Eigen::VectorXd::Zero(rows);
  impulse_ = Eigen::VectorXd::Zero(rows);
  regularization_ = Eigen::VectorXd::Zero(rows);
  velocity_before_ = Eigen::VectorXd::Zero(rows);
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
  J.setZero();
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
  S = J;
  scale_by_inverse_mass_factor(model, data, S);
  auto G = delassus_.topLeftCorner(rows, rows);
  G.setZero();
  G.selfadjointView<Eigen::Lower>().rankUpdate(S);
  G.triangularView<Eigen::StrictlyUpper>() = G.transpose();
  auto R = regularization_.head(rows);
  for (int l = 0; l < limit_count(); ++l) R(l) = settings_.regularization * G(l, l);
  for (int c = 0; c < contact_count(); ++c) {
    const int first = normal_row(c);
    const Eigen::Matrix3d own_block = G.block<rows_per_contact, rows_per_contact>(first, first);
    const double own_scale =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>().computeDirect(own_block, Eigen::EigenvaluesOnly).eigenvalues()(0);
    R.segment<rows_per_contact>(first).setConstant(settings_.regularization * std::max(own_scale, 0.0));
  }
  G.diagonal() += R;
  velocity_before_.head(rows).noalias() = J * data.v;
}

PARTRACE_DECL double ContactProblem::impulse_work() const {
  const int rows = active_row_count();
  double work = 0.0;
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

PARTRACE_DECL void ContactProblem::align_tangents_with_free_velocity() {
  const int rows = row_count();
  for (int c = 0; c < contact_count(); ++c) {
    const int first = tangent_row(c);
    const int second = first + 1;
    const double speed = std::hypot(free_row_velocity_(first), free_row_velocity_(second));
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
    rotate(jacobian_.row(first), jacobian_.row(second));
    rotate(scaled_jacobian_.row(first), scaled_jacobian_.row(second));
    rotate(delassus_.row(first).head(rows), delassus_.row(second).head(rows));
    rotate(delassus_.col(first).head(rows), delassus_.col(second).head(rows));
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
