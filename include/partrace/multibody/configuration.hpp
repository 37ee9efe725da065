#pragma once
/// \file
/// Configuration-space operations: the neutral configuration and integration that keeps
/// quaternions unit.

#include <partrace/compilation.hpp>
#include <partrace/math/quaternion.hpp>
#include <partrace/multibody/model.hpp>

namespace partrace {

/// The neutral configuration: zero joint positions, identity orientations, origin positions.
PARTRACE_DECL Eigen::VectorXd neutral_configuration(const Model& model);

/// Writes into `q_out` the coordinates of `body`'s joint after moving from `q` with velocity `v`
/// for `dt` seconds, as integrate_configuration does for every joint (the others are left as
/// they are). `q_out` may alias `q`.
template <typename ConfigIn, typename Velocity, typename ConfigOut>
void integrate_joint(const Body& body, const Eigen::MatrixBase<ConfigIn>& q, const Eigen::MatrixBase<Velocity>& v, double dt,
                     Eigen::MatrixBase<ConfigOut>& q_out) {
  switch (body.joint_type) {
    case JointType::fixed: break;
    case JointType::revolute:
    case JointType::prismatic: q_out(body.q_index) = q(body.q_index) + dt * v(body.v_index); break;
    case JointType::free: {
      const int iq = body.q_index;
      const Quaternion orientation = Quaternion(q(iq + 3), q(iq + 4), q(iq + 5), q(iq + 6)).normalized();
      const Vector3 omega = v.template segment<3>(body.v_index);
      const Vector3 linear_velocity = v.template segment<3>(body.v_index + 3);
      const Vector3 position = Vector3(q(iq), q(iq + 1), q(iq + 2)) + linear_velocity * dt;
      Quaternion next = orientation * quaternion_exp(omega * dt);
      next.normalize();
      q_out.template segment<3>(iq) = position;
      q_out(iq + 3) = next.w();
      q_out(iq + 4) = next.x();
      q_out(iq + 5) = next.y();
      q_out(iq + 6) = next.z();
      break;
    }
    case JointType::ball: {
      const int iq = body.q_index;
      Quaternion next = Quaternion(q(iq), q(iq + 1), q(iq + 2), q(iq + 3)).normalized() * quaternion_exp(v.template segment<3>(body.v_index) * dt);
      next.normalize();
      q_out(iq) = next.w();
      q_out(iq + 1) = next.x();
      q_out(iq + 2) = next.y();
      q_out(iq + 3) = next.z();
      break;
    }
  }
}

/// Writes into `q_out` the configuration reached from `q` by moving with velocity `v` for `dt`
/// seconds. A free joint's origin moves along the straight line of its velocity, `p + v dt`,
/// while it turns by `exp(omega_body dt)`; its quaternion is renormalised. A ball joint turns the
/// same way. Moving the origin
/// straight (rather than along the screw of the whole twist) keeps a rolling body's centre at its
/// height, as MuJoCo's semi-implicit Euler does. `q_out` may alias `q`.
template <typename ConfigIn, typename Velocity, typename ConfigOut>
void integrate_configuration(const Model& model, const Eigen::MatrixBase<ConfigIn>& q, const Eigen::MatrixBase<Velocity>& v,
                             double dt, const Eigen::MatrixBase<ConfigOut>& q_out_expression) {
  auto& q_out = const_cast<Eigen::MatrixBase<ConfigOut>&>(q_out_expression);
  detail::check_size(q, model.nq, "q", "integrate_configuration");
  detail::check_size(v, model.nv, "v", "integrate_configuration");
  detail::check_size(q_out, model.nq, "q_out", "integrate_configuration");
  for (const Body& body : model.bodies) integrate_joint(body, q, v, dt, q_out);
}

/// Writes into `q_rate` the time derivative of the configuration for velocity `v`: joint rates
/// for revolute and prismatic joints; for a free joint the position rate (its linear velocity,
/// m/s) and the quaternion rate q * (0, omega) / 2. This lets Boost.Odeint integrate (q, v) of contact-free
/// systems as a plain first-order system.
template <typename Config, typename Velocity, typename Rate>
void configuration_rate(const Model& model, const Eigen::MatrixBase<Config>& q, const Eigen::MatrixBase<Velocity>& v,
                        const Eigen::MatrixBase<Rate>& q_rate_expression) {
  auto& q_rate = const_cast<Eigen::MatrixBase<Rate>&>(q_rate_expression);
  detail::check_size(q, model.nq, "q", "configuration_rate");
  detail::check_size(v, model.nv, "v", "configuration_rate");
  detail::check_size(q_rate, model.nq, "q_rate", "configuration_rate");
  for (const Body& body : model.bodies) {
    switch (body.joint_type) {
      case JointType::fixed: break;
      case JointType::revolute:
      case JointType::prismatic: q_rate(body.q_index) = v(body.v_index); break;
      case JointType::free: {
        const int iq = body.q_index;
        const Quaternion orientation(q(iq + 3), q(iq + 4), q(iq + 5), q(iq + 6));
        const Vector3 omega = v.template segment<3>(body.v_index);
        const Vector3 linear_velocity = v.template segment<3>(body.v_index + 3);
        q_rate.template segment<3>(iq) = linear_velocity;
        const Quaternion rate = orientation * Quaternion(0.0, omega.x(), omega.y(), omega.z());
        q_rate(iq + 3) = 0.5 * rate.w();
        q_rate(iq + 4) = 0.5 * rate.x();
        q_rate(iq + 5) = 0.5 * rate.y();
        q_rate(iq + 6) = 0.5 * rate.z();
        break;
      }
      case JointType::ball: {
        const int iq = body.q_index;
        const Vector3 omega = v.template segment<3>(body.v_index);
        const Quaternion rate = Quaternion(q(iq), q(iq + 1), q(iq + 2), q(iq + 3)) * Quaternion(0.0, omega.x(), omega.y(), omega.z());
        q_rate(iq) = 0.5 * rate.w();
        q_rate(iq + 1) = 0.5 * rate.x();
        q_rate(iq + 2) = 0.5 * rate.y();
        q_rate(iq + 3) = 0.5 * rate.z();
        break;
      }
    }
  }
}

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/multibody/impl/configuration.ipp>
#endif
