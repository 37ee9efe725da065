#pragma once
/// \file
/// The passive walker as a World (two legs joined by a hip hinge, disk-edge feet, a ramp), the
/// reference's gait-state convention and its conversion to and from the engine State, and what
/// telemetry reads from a State. Units and frames as in walker_params.hpp.
///
/// The Model: body `left_leg` hangs from the world by a free joint whose origin is the left
/// foot-disk centre; body `right_leg` hangs from it by the revolute joint `hip` about the left
/// leg's y axis at (0, -w, l), so the right leg's *body* frame sits on the hinge axis and its
/// leg frame is that body frame moved by (0, 0, -l). The State is therefore
///
///     q = [left disk centre (3, l); left leg orientation, quaternion w x y z (4); hip angle (1, rad)]
///     v = [left leg angular velocity in its leg frame (3); left disk-centre velocity, world (3); hip rate (1)]
///
/// with R_right = R_left Ry(hip angle): a positive hip angle puts the right foot behind the left.

#include <partrace/geometry/collision_model.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/robots/walker/walker_params.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace partrace::robots::walker {

inline constexpr std::string_view left_leg_name = "left_leg";      ///< body: the left leg (free, the tree's root)
inline constexpr std::string_view right_leg_name = "right_leg";    ///< body: the right leg (on the hip hinge)
inline constexpr std::string_view hip_joint_name = "hip";          ///< joint: the hip hinge
inline constexpr std::string_view left_foot_name = "left_foot";    ///< geom: the left foot's disk edge
inline constexpr std::string_view right_foot_name = "right_foot";  ///< geom: the right foot's disk edge
inline constexpr std::string_view ramp_name = "ramp";              ///< geom: the ramp, a half-space

inline constexpr int state_q_size = 8;     ///< size of the walker's q
inline constexpr int state_v_size = 7;     ///< size of the walker's v
inline constexpr int hip_angle_index = 7;  ///< index of the hip angle in q (rad)
inline constexpr int hip_rate_index = 6;   ///< index of the hip rate in v (rad per sqrt(l / g))

/// One of the two legs.
enum class Leg { left, right };

/// The other leg.
constexpr Leg other(Leg leg) { return leg == Leg::left ? Leg::right : Leg::left; }

/// "left" or "right".
constexpr std::string_view to_string(Leg leg) { return leg == Leg::left ? "left" : "right"; }

/// The walker's state in the reference's convention (Coleman and Ruina), with one leg in stance.
///
/// The stance leg's orientation is R = Rz(yaw) Rx(roll) Ry(pitch); the swing leg's is
/// R Ry(swing), so swing > 0 puts the swing foot behind. The angular velocity of the stance leg is
/// yaw_rate ez + roll_rate Rz(yaw) ex + pitch_rate Rz(yaw) Rx(roll) ey, and its foot rolls
/// without slipping. With the right leg in stance the numbers describe the mirror image of the
/// walker (y -> -y), in which the right leg is the left: the gait's fixed point is then the same
/// numbers for either stance leg. Angles in rad, rates in rad per sqrt(l / g).
struct GaitState {
  double yaw = 0.0;         ///< heading of the hinge axis about the ramp normal (rad)
  double roll = 0.0;        ///< tilt of the hinge axis out of the ramp plane (rad)
  double pitch = 0.0;       ///< stance leg's lean about the hinge axis, > 0 forward (rad)
  double swing = 0.0;       ///< swing leg's angle from the stance leg about the hinge, > 0 behind (rad)
  double yaw_rate = 0.0;    ///< rad per sqrt(l / g)
  double roll_rate = 0.0;   ///< rad per sqrt(l / g)
  double pitch_rate = 0.0;  ///< rad per sqrt(l / g)
  double swing_rate = 0.0;  ///< rad per sqrt(l / g)

  /// The eight numbers in the order of the members.
  Eigen::Matrix<double, 8, 1> vector() const {
    Eigen::Matrix<double, 8, 1> values;
    values << yaw, roll, pitch, swing, yaw_rate, roll_rate, pitch_rate, swing_rate;
    return values;
  }
  /// The state whose `vector()` is `values`.
  static GaitState from_vector(const Eigen::Matrix<double, 8, 1>& values) {
    return {values(0), values(1), values(2), values(3), values(4), values(5), values(6), values(7)};
  }
};

/// The fixed point of the stride map found by reference/robots.md's Newton search (just after a
/// heel strike, both feet on the ramp). The start of this library's own search.
inline constexpr GaitState reference_fixed_point{0.102692, -0.009630, -0.144884, 0.263440,
                                                 -0.133403, -0.019344, 0.449978,  -0.340731};

namespace detail {

/// The walker's World; with `contact_free_foot` set, that foot's contact with the ramp is left
/// out (the fixed-point search coasts a swing foot down to the ramp this way).
inline World assemble_world(const Params& params, std::optional<Leg> contact_free_foot) {
  params.validate();
  const Vector3 leg_frame_in_hip_frame(0.0, 0.0, -params.l);
  ModelBuilder builder;
  builder.set_gravity(Vector3(std::sin(params.alpha), 0.0, -std::cos(params.alpha)));
  builder.add_body(std::string(left_leg_name), std::string(ModelBuilder::world), JointSpec::free("left_leg_free"),
                   SpatialInertia(params.m1, left_leg_com(params), left_leg_inertia(params)));
  builder.add_body(std::string(right_leg_name), std::string(left_leg_name),
                   JointSpec::revolute(std::string(hip_joint_name), Vector3::UnitY(),
                                       Transform::from_translation(Vector3(0.0, -params.w, params.l))),
                   SpatialInertia(params.m2, right_leg_com(params) + leg_frame_in_hip_frame, right_leg_inertia(params)));
  Model model = builder.build();
  geometry::CollisionModel collision(model);
  const geometry::Material material{params.friction, params.restitution};
  // The disk edge's axis (its shape z) along the leg's y axis, so the disk lies in the leg's x-z plane.
  const Matrix3 disk_in_leg = rotation_x(-0.5 * std::numbers::pi);
  collision.add({std::string(left_foot_name), model.body_index(left_leg_name), Transform{disk_in_leg, Vector3::Zero()},
                 geometry::DiskEdge{params.r}, material});
  collision.add({std::string(right_foot_name), model.body_index(right_leg_name), Transform{disk_in_leg, leg_frame_in_hip_frame},
                 geometry::DiskEdge{params.r}, material});
  collision.add({std::string(ramp_name), world_index, Transform{}, geometry::HalfSpace{}, material});
  if (contact_free_foot) {
    collision.exclude_pair(*contact_free_foot == Leg::left ? left_foot_name : right_foot_name, ramp_name);
  }
  return World(std::move(model), std::move(collision), params.contact);
}

}  // namespace detail

/// Builds the walker of `params` (validated first; throws std::invalid_argument naming a bad
/// field): the two legs, their disk-edge feet of radius r, and the ramp as the half-space below
/// the world's x-y plane, with gravity (sin alpha, 0, -cos alpha) and params.contact.
inline World build_world(const Params& params) { return detail::assemble_world(params, std::nullopt); }

namespace detail {

/// A leg frame and its motion, in the world.
struct LegMotion {
  Matrix3 rotation = Matrix3::Identity();          ///< R_WL: the leg frame's axes in the world
  Vector3 disk_centre = Vector3::Zero();           ///< the leg frame's origin (l)
  Vector3 angular_velocity = Vector3::Zero();      ///< world (rad per sqrt(l / g))
  Vector3 disk_centre_velocity = Vector3::Zero();  ///< world (sqrt(g l))
};

/// Both legs' frames and motions, in the world.
struct WalkerMotion {
  LegMotion left;
  LegMotion right;
  const LegMotion& leg(Leg which) const { return which == Leg::left ? left : right; }
};

/// The reflection y -> -y that maps the walker onto its mirror image.
inline Matrix3 mirror() { return Vector3(1.0, -1.0, 1.0).asDiagonal(); }

/// `motion` seen in the mirror: frames reflect (R -> M R M), points and velocities reflect, and
/// angular velocities, being axial, become -M omega.
inline LegMotion mirrored(const LegMotion& motion) {
  const Matrix3 m = mirror();
  return {m * motion.rotation * m, m * motion.disk_centre, -(m * motion.angular_velocity), m * motion.disk_centre_velocity};
}

/// The unit direction (world) from a disk's centre to its lowest rim point, for a leg whose frame
/// has the axes `rotation` (the disk lies in the leg's x-z plane); down the leg if the disk is flat.
inline Vector3 lowest_rim_direction(const Matrix3& rotation) {
  const Vector3 disk_axis = rotation.col(1);
  const Vector3 down = -Vector3::UnitZ() + disk_axis.z() * disk_axis;
  const double length = down.norm();
  return length > 1e-12 ? Vector3(down / length) : Vector3(-rotation.col(2));
}

/// The leg on the other end of the hinge from `leg`: its hip point lies `hip_offset` (l) along
/// the hinge axis (the leg's y axis) from `leg`'s, and it is turned by `hinge_angle` (rad) about
/// that axis, turning at `hinge_rate` relative to `leg`.
inline LegMotion hung_leg(const LegMotion& leg, double leg_length, double hip_offset, double hinge_angle, double hinge_rate) {
  const Vector3 axis = leg.rotation.col(1);
  const Vector3 hip = leg.disk_centre + leg_length * leg.rotation.col(2);
  const Vector3 other_hip = hip + hip_offset * axis;
  const Vector3 other_hip_velocity = leg.disk_centre_velocity + leg.angular_velocity.cross(other_hip - leg.disk_centre);
  LegMotion other;
  other.rotation = leg.rotation * rotation_y(hinge_angle);
  other.angular_velocity = leg.angular_velocity + hinge_rate * axis;
  other.disk_centre = other_hip - leg_length * other.rotation.col(2);
  other.disk_centre_velocity = other_hip_velocity + other.angular_velocity.cross(other.disk_centre - other_hip);
  return other;
}

/// The columns are the world axes about which the yaw, roll and pitch rates turn a leg whose
/// orientation is Rz(yaw) Rx(roll) Ry(pitch).
inline Matrix3 rate_axes(double yaw, double roll) {
  Matrix3 axes;
  axes.col(0) = Vector3::UnitZ();
  axes.col(1) = rotation_z(yaw) * Vector3::UnitX();
  axes.col(2) = rotation_z(yaw) * rotation_x(roll) * Vector3::UnitY();
  return axes;
}

/// Yaw, roll and pitch (rad) of R = Rz(yaw) Rx(roll) Ry(pitch), roll in [-pi/2, pi/2].
inline Vector3 yaw_roll_pitch(const Matrix3& rotation) {
  return {std::atan2(-rotation(0, 1), rotation(1, 1)), std::asin(std::clamp(rotation(2, 1), -1.0, 1.0)),
          std::atan2(-rotation(2, 0), rotation(2, 2))};
}

/// Both legs' frames and motions in the world for the engine state `state`.
inline WalkerMotion leg_motions(const Params& params, const State& state) {
  WalkerMotion motion;
  const Eigen::VectorXd& q = state.q;
  motion.left.rotation = Quaternion(q(3), q(4), q(5), q(6)).normalized().toRotationMatrix();
  motion.left.disk_centre = q.head<3>();
  motion.left.angular_velocity = motion.left.rotation * state.v.head<3>();
  motion.left.disk_centre_velocity = state.v.segment<3>(3);
  motion.right = hung_leg(motion.left, params.l, -params.w, q(hip_angle_index), state.v(hip_rate_index));
  return motion;
}

}  // namespace detail

/// The engine State of the walker in `gait` with `stance` in stance, its stance foot rolling
/// without slip and touching the ramp at `contact_point` (world, l; its z is ignored: the foot
/// touches the ramp plane).
inline State make_state(const Params& params, const GaitState& gait, Leg stance = Leg::left,
                        const Vector3& contact_point = Vector3::Zero()) {
  // Built in the picture where the stance leg is the left leg, then mirrored if it is not.
  detail::LegMotion stance_leg;
  stance_leg.rotation = rotation_z(gait.yaw) * rotation_x(gait.roll) * rotation_y(gait.pitch);
  const Vector3 centre_from_contact = -params.r * detail::lowest_rim_direction(stance_leg.rotation);
  stance_leg.disk_centre = centre_from_contact;
  stance_leg.angular_velocity = detail::rate_axes(gait.yaw, gait.roll) * Vector3(gait.yaw_rate, gait.roll_rate, gait.pitch_rate);
  stance_leg.disk_centre_velocity = stance_leg.angular_velocity.cross(centre_from_contact);
  detail::LegMotion left = stance_leg;
  double hip_angle = gait.swing;
  double hip_rate = gait.swing_rate;
  if (stance == Leg::right) {
    left = detail::mirrored(detail::hung_leg(stance_leg, params.l, -params.w, gait.swing, gait.swing_rate));
    hip_angle = -gait.swing;
    hip_rate = -gait.swing_rate;
  }
  State state{Eigen::VectorXd::Zero(state_q_size), Eigen::VectorXd::Zero(state_v_size)};
  const Quaternion orientation(left.rotation);
  state.q.head<3>() = left.disk_centre + Vector3(contact_point.x(), contact_point.y(), 0.0);
  state.q(3) = orientation.w();
  state.q.segment<3>(4) = orientation.vec();
  state.q(hip_angle_index) = hip_angle;
  state.v.head<3>() = left.rotation.transpose() * left.angular_velocity;
  state.v.segment<3>(3) = left.disk_centre_velocity;
  state.v(hip_rate_index) = hip_rate;
  return state;
}

/// The gait state of the engine state `state` with `stance` in stance (the inverse of
/// make_state, which forgets where the walker is on the ramp and any slip of the stance foot).
inline GaitState gait_state(const Params& params, const State& state, Leg stance) {
  const detail::WalkerMotion motion = detail::leg_motions(params, state);
  const detail::LegMotion stance_leg = stance == Leg::left ? motion.left : detail::mirrored(motion.right);
  const Vector3 angles = detail::yaw_roll_pitch(stance_leg.rotation);
  const Vector3 rates = detail::rate_axes(angles(0), angles(1)).lu().solve(stance_leg.angular_velocity);
  const double sign = stance == Leg::left ? 1.0 : -1.0;
  return {angles(0), angles(1), angles(2), sign * state.q(hip_angle_index),
          rates(0),  rates(1),  rates(2),  sign * state.v(hip_rate_index)};
}

/// What telemetry reads from a State, in the world (not mirrored).
struct Posture {
  double yaw = 0.0;          ///< heading of the hinge axis about the ramp normal (rad); 0 walking straight downhill
  double roll = 0.0;         ///< tilt of the hinge axis out of the ramp plane (rad), > 0 left hip higher
  double left_pitch = 0.0;   ///< left leg's lean about the hinge axis from the ramp normal, > 0 forward (rad)
  double right_pitch = 0.0;  ///< right leg's lean, likewise (rad)
  double hip_height = 0.0;   ///< height of the hinge's midpoint above the ramp (l)
  Vector3 left_foot = Vector3::Zero();   ///< lowest point of the left foot's rim (world, l)
  Vector3 right_foot = Vector3::Zero();  ///< lowest point of the right foot's rim (world, l)

  /// Lowest point of `leg`'s foot rim (world, l); its z is the foot's height above the ramp.
  const Vector3& foot(Leg leg) const { return leg == Leg::left ? left_foot : right_foot; }
};

namespace detail {

/// Height of the hinge's midpoint above the ramp (l) for the legs' `motion`.
inline double hip_height(const Params& params, const WalkerMotion& motion) {
  const double left_hip = motion.left.disk_centre.z() + params.l * motion.left.rotation(2, 2);
  const double right_hip = motion.right.disk_centre.z() + params.l * motion.right.rotation(2, 2);
  return 0.5 * (left_hip + right_hip);
}

/// Roll of the hinge axis (rad) for the legs' `motion`, as yaw_roll_pitch gives it.
inline double roll(const WalkerMotion& motion) { return std::asin(std::clamp(motion.left.rotation(2, 1), -1.0, 1.0)); }

}  // namespace detail

/// The posture of the walker in `state`.
inline Posture posture(const Params& params, const State& state) {
  const detail::WalkerMotion motion = detail::leg_motions(params, state);
  const Vector3 left_angles = detail::yaw_roll_pitch(motion.left.rotation);
  Posture out;
  out.yaw = left_angles(0);
  out.roll = left_angles(1);
  out.left_pitch = left_angles(2);
  out.right_pitch = detail::yaw_roll_pitch(motion.right.rotation)(2);
  out.hip_height = detail::hip_height(params, motion);
  out.left_foot = motion.left.disk_centre + params.r * detail::lowest_rim_direction(motion.left.rotation);
  out.right_foot = motion.right.disk_centre + params.r * detail::lowest_rim_direction(motion.right.rotation);
  return out;
}

/// What a fall check reads, Posture's roll and hip height, without its other angles and the feet:
/// the check that runs after every step.
struct Balance {
  double roll = 0.0;        ///< as Posture::roll (rad)
  double hip_height = 0.0;  ///< as Posture::hip_height (l)
};

/// The balance of the walker in `state`: the same numbers as posture(params, state) gives.
inline Balance balance(const Params& params, const State& state) {
  const detail::WalkerMotion motion = detail::leg_motions(params, state);
  return {detail::roll(motion), detail::hip_height(params, motion)};
}

/// Height above the ramp (l) of the lowest point of `leg`'s foot rim in `state`: posture's
/// foot(leg).z() alone.
inline double foot_height(const Params& params, const State& state, Leg leg) {
  const detail::WalkerMotion motion = detail::leg_motions(params, state);
  const detail::LegMotion& foot = motion.leg(leg);
  return foot.disk_centre.z() + params.r * detail::lowest_rim_direction(foot.rotation).z();
}

/// When the walker counts as fallen. Roll is the tilt of the hinge axis, within [-pi/2, pi/2], so
/// the default roll bound only catches a walker whose hinge axis stands vertical; every fall seen
/// in practice brings the hip below the height bound first. A smaller roll bound flags a sideways
/// topple earlier (walking keeps |roll| below about 0.022).
struct FallCriteria {
  double max_roll = 0.5 * std::numbers::pi;  ///< |roll| beyond this (rad) is a fall
  /// A hip lower than this above the ramp (l) is a fall. Walking keeps it near l + r (about 1.11
  /// for the nominal walker); a walker that has collapsed onto the ramp has it below r + l/2.
  double min_hip_height = 0.8;
};

/// True when `balance` is a fall by `criteria`.
inline bool has_fallen(const Balance& balance, const FallCriteria& criteria = {}) {
  return std::abs(balance.roll) > criteria.max_roll || balance.hip_height < criteria.min_hip_height;
}

/// True when `posture` is a fall by `criteria`.
inline bool has_fallen(const Posture& posture, const FallCriteria& criteria = {}) {
  return has_fallen(Balance{posture.roll, posture.hip_height}, criteria);
}

}  // namespace partrace::robots::walker
