#pragma once
/// \file
/// Definitions of partrace/multibody/configuration.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/multibody/configuration.hpp>

namespace partrace {

PARTRACE_DECL Eigen::VectorXd neutral_configuration(const Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq);
  for (const Body& body : model.bodies) {
    if (body.joint_type == JointType::free) q(body.q_index + 3) = 1.0;
    if (body.joint_type == JointType::ball) q(body.q_index) = 1.0;
  }
  return q;
}

}  // namespace partrace
