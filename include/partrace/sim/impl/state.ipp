#pragma once
/// \file
/// Definitions of partrace/sim/state.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/sim/state.hpp>

namespace partrace {

PARTRACE_DECL void State::set_free_body(const Model& model, int body, const Vector3& position, const Quaternion& orientation,
                                        const Vector3& angular_velocity, const Vector3& linear_velocity) {
  detail::check_body(model, body, "State::set_free_body");
  const Body& b = model.bodies[body];
  const std::string who = "State::set_free_body(body '" + b.name + "')";
  if (b.joint_type != JointType::free)
    throw std::invalid_argument(who + ": the body hangs from a " + std::string(to_string(b.joint_type)) + " joint, not a free one");
  if (!position.allFinite()) throw std::invalid_argument(who + ": position is not finite");
  if (!angular_velocity.allFinite()) throw std::invalid_argument(who + ": angular_velocity is not finite");
  if (!linear_velocity.allFinite()) throw std::invalid_argument(who + ": linear_velocity is not finite");
  const double norm = orientation.coeffs().norm();
  if (!(std::abs(norm - 1.0) <= quaternion_norm_tolerance)) {
    std::ostringstream message;
    message << who << ": orientation has norm " << norm << "; need a unit quaternion (norm 1 within " << quaternion_norm_tolerance << ")";
    throw std::invalid_argument(message.str());
  }
  const Quaternion unit = orientation.normalized();
  q.segment<3>(b.q_index) = position;
  q(b.q_index + 3) = unit.w();
  q.segment<3>(b.q_index + 4) = unit.vec();
  v.segment<3>(b.v_index) = angular_velocity;
  v.segment<3>(b.v_index + 3) = linear_velocity;
}

PARTRACE_DECL bool has_unit_quaternions(const Model& model, const Eigen::VectorXd& q) {
  for (const Body& body : model.bodies) {
    if (body.joint_type == JointType::free && !(std::abs(q.segment<4>(body.q_index + 3).norm() - 1.0) <= quaternion_norm_tolerance)) {
      return false;
    }
  }
  return true;
}

PARTRACE_DECL bool is_valid_state(const Model& model, const State& x) {
  if (x.q.size() != model.nq || x.v.size() != model.nv || !x.q.allFinite() || !x.v.allFinite()) return false;
  return has_unit_quaternions(model, x.q);
}

PARTRACE_DECL std::string state_problem(const Model& model, const State& x) {
  std::ostringstream message;
  if (x.q.size() != model.nq || x.v.size() != model.nv) {
    message << "q has size " << x.q.size() << " and v " << x.v.size() << ", the model expects " << model.nq << " and " << model.nv;
    return message.str();
  }
  for (Eigen::Index i = 0; i < x.q.size(); ++i) {
    if (!std::isfinite(x.q(i))) {
      message << "q(" << i << ") = " << x.q(i) << " is not finite";
      return message.str();
    }
  }
  for (Eigen::Index i = 0; i < x.v.size(); ++i) {
    if (!std::isfinite(x.v(i))) {
      message << "v(" << i << ") = " << x.v(i) << " is not finite";
      return message.str();
    }
  }
  for (const Body& body : model.bodies) {
    if (body.joint_type != JointType::free) continue;
    const double norm = x.q.segment<4>(body.q_index + 3).norm();
    if (!(std::abs(norm - 1.0) <= quaternion_norm_tolerance)) {
      message << "the quaternion of free joint '" << body.joint_name << "' (q(" << body.q_index + 3 << ".." << body.q_index + 6
              << ")) has norm " << norm << "; need a unit quaternion (norm 1 within " << quaternion_norm_tolerance << ")";
      return message.str();
    }
  }
  return {};
}

PARTRACE_DECL void validate_state(const Model& model, const State& x, std::string_view who) {
  if (is_valid_state(model, x)) return;
  if (std::string problem = state_problem(model, x); !problem.empty()) throw std::invalid_argument(std::string(who) + ": " + problem);
}

}  // namespace partrace
