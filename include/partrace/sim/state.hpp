#pragma once
/// \file
/// The state a stepper advances: configuration and velocity.

#include <partrace/multibody/configuration.hpp>

namespace partrace {

/// The mechanical state of a Model: q (nq) and v (nv), see joint.hpp for their layout.
struct State {
  Eigen::VectorXd q;  ///< configuration
  Eigen::VectorXd v;  ///< velocity

  /// The neutral configuration at rest.
  static State neutral(const Model& model) { return {neutral_configuration(model), Eigen::VectorXd::Zero(model.nv)}; }
};

/// A system with no actuation: every generalised force is zero. The simplest `Actuation`.
struct Unactuated {
  /// Writes zero generalised forces.
  void operator()(const State&, double, Eigen::Ref<Eigen::VectorXd> tau) const { tau.setZero(); }
};

}  // namespace partrace
