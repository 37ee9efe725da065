#pragma once
/// \file
/// The arm, its ball and its table as a World, and what the pick is judged by (the ball held, its
/// centre). Units and frames as in arm_params.hpp; the particle model is in arm_particle.hpp.
///
/// The Model's bodies, in order: `base` (welded), `link1` .. `link7` (link 7 is the hand),
/// `left_proximal`, `left_distal`, `right_proximal`, `right_distal`, then `ball` on a free joint.
/// So q = [7 arm angles; 4 finger angles; ball centre (3); ball orientation w x y z (4)] (nq = 18)
/// and v = [7 arm rates; 4 finger rates; ball angular velocity, ball frame (3); ball centre
/// velocity, world (3)] (nv = 17). The left finger sits on the hand's +z side and turns about +y,
/// the right finger on the -z side about -y: on both, a negative angle opens, and the inner side
/// of a finger (the one facing the other) is -z of the left finger's frames and +z of the right's.
///
/// Geoms: `palm` (a plate on the hand), the four finger link boxes named after their bodies,
/// `left_tip` and `right_tip` (spheres at the ends of the distal links), `left_pad` and
/// `right_pad` (flat pads on the distal links' inner sides), `ball`, `table` and `ground`.

#include <partrace/geometry/collision_model.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/particle/kinematics.hpp>
#include <partrace/robots/arm/arm_params.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <algorithm>
#include <string>
#include <string_view>
#include <utility>

namespace partrace::robots::arm {

inline constexpr std::string_view hand_name = "link7";        ///< body: the hand (link 7)
inline constexpr std::string_view ball_name = "ball";         ///< body and geom: the ball
inline constexpr std::string_view palm_name = "palm";         ///< geom: the hand's palm plate
inline constexpr std::string_view left_tip_name = "left_tip";    ///< geom: the left fingertip sphere
inline constexpr std::string_view right_tip_name = "right_tip";  ///< geom: the right fingertip sphere
inline constexpr std::string_view left_pad_name = "left_pad";    ///< geom: the flat pad on the left distal link's inner side
inline constexpr std::string_view right_pad_name = "right_pad";  ///< geom: the flat pad on the right distal link's inner side
inline constexpr std::string_view table_name = "table";       ///< geom: the table, a box
inline constexpr std::string_view ground_name = "ground";     ///< geom: the ground, the half-space below z = 0

inline constexpr int ball_q_index = robot_dof;  ///< index of the ball's centre x in q (then y, z, w, x, y, z)
inline constexpr int ball_v_index = robot_dof;  ///< index of the ball's angular velocity in v (then its linear velocity at + 3)

/// How close (m) both fingertips must be to the ball's surface for the ball to count as held.
inline constexpr double held_contact_slack = 2e-3;
/// How far (m) the ball must be above its resting height to count as held off the table.
inline constexpr double held_clearance = 0.01;
/// Success tolerance (m): a pick succeeds when, from the end of the plan on, the ball is held within
/// this of its planned position.
inline constexpr double success_tolerance = 0.02;

namespace detail {

/// Body names of the four finger links in model order.
inline constexpr std::array<std::string_view, finger_joint_count> finger_links{"left_proximal", "left_distal", "right_proximal",
                                                                                "right_distal"};

/// A revolute joint about `axis` whose zero is turned by `zero_offset` (rad) and that sits at
/// `placement` in its parent, with the armature and damping of `params`.
inline JointSpec offset_revolute(std::string name, const Vector3& axis, const Transform& placement, double zero_offset, double armature,
                                 double damping) {
  const Vector3 unit_axis = axis.normalized();
  const Transform turned = placement * Transform::from_rotation(rotation_about(unit_axis, zero_offset));
  return JointSpec::revolute(std::move(name), unit_axis, turned).with_damping(damping, armature);
}

/// Adds the robot (base, seven links, four finger links) of `params` to `builder`.
inline void add_robot(const Params& params, ModelBuilder& builder) {
  const double base_density = params.base_mass / std::pow(params.base_size, 3);
  builder.add_body("base", std::string(ModelBuilder::world), JointSpec::fixed("base_weld", Transform::from_translation(params.base_position)),
                   solid_box(base_density, Vector3::Constant(params.base_size)));
  std::string parent = "base";
  Vector3 joint_position(0.5 * params.base_size, 0.0, 0.0);
  for (int j = 0; j < arm_joint_count; ++j) {
    const double length = params.link_length[j];
    const std::string name = "link" + std::to_string(j + 1);
    const SpatialInertia link = solid_box(params.link_density, Vector3(length, params.link_width, params.link_width))
                                    .expressed_in(Transform::from_translation(Vector3(0.5 * length, 0.0, 0.0)));
    builder.add_body(name, parent,
                     offset_revolute("joint" + std::to_string(j + 1), params.joint_axis[j], Transform::from_translation(joint_position),
                                     params.joint_zero_offset[j], params.arm_armature, params.joint_damping),
                     link);
    parent = name;
    joint_position = Vector3(length, 0.0, 0.0);
  }
  auto finger_link = [&](double length) {
    const double density = params.finger_link_mass / (length * params.finger_width * params.finger_width);
    return solid_box(density, Vector3(length, params.finger_width, params.finger_width))
        .expressed_in(Transform::from_translation(Vector3(0.5 * length, 0.0, 0.0)));
  };
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const int proximal = arm_joint_count + 2 * side;
    const std::string proximal_name(finger_links[2 * side]);
    const std::string distal_name(finger_links[2 * side + 1]);
    const Vector3 axis = sign * Vector3::UnitY();
    builder.add_body(proximal_name, parent,
                     offset_revolute(proximal_name + "_joint", axis,
                                     Transform::from_translation(Vector3(params.link_length[arm_joint_count - 1], 0.0, sign * params.finger_base_offset)),
                                     params.joint_zero_offset[proximal], params.finger_armature, params.joint_damping),
                     finger_link(params.proximal_length));
    builder.add_body(distal_name, proximal_name,
                     offset_revolute(distal_name + "_joint", axis, Transform::from_translation(Vector3(params.proximal_length, 0.0, 0.0)),
                                     params.joint_zero_offset[proximal + 1], params.finger_armature, params.joint_damping),
                     finger_link(params.distal_length));
  }
}

/// The radius (m) of the sphere geom called `name`.
inline double sphere_radius(const World& world, std::string_view name) {
  const geometry::Geom& geom = world.collision().geoms()[world.collision().geom_index(name)];
  return std::get<geometry::Sphere>(geom.shape).radius;
}

/// Height (m) of the table's top face.
inline double table_top(const World& world) {
  const geometry::Geom& table = world.collision().geoms()[world.collision().geom_index(table_name)];
  return table.X_BG.translation.z() + std::get<geometry::Box>(table.shape).half_extents.z();
}

/// The pose of body `body` in its ancestor `ancestor` for configuration q, walking the revolute
/// and fixed joints in between (no Data needed, nothing allocated).
inline Transform pose_in_ancestor(const Model& model, const Eigen::VectorXd& q, int body, int ancestor) {
  Transform pose;
  for (int b = body; b != ancestor; b = model.bodies[b].parent) {
    const Body& link = model.bodies[b];
    const Matrix3 turn = link.joint_type == JointType::revolute ? rotation_about(link.joint_axis, q(link.q_index)) : Matrix3::Identity();
    pose = link.joint_placement * Transform::from_rotation(turn) * pose;
  }
  return pose;
}

/// Where the pad of the finger on the hand's `side` (+1 left, -1 right) sits on its distal link,
/// whose inner side is -`side` z: its face flush with the tip sphere's innermost point, its far
/// end at the sphere's centre.
inline Transform pad_placement(const Params& params, double side) {
  return Transform::from_translation(
      Vector3(params.distal_length - 0.5 * params.pad_size.x(), 0.0, -side * (params.tip_radius - 0.5 * params.pad_size.z())));
}

/// Distance (m) from the world point `point` to the sphere or box geom called `name` (0 inside it)
/// at the poses of `x`.
inline double distance_to_geom(const Kinematics& x, std::string_view name, const Vector3& point) {
  const geometry::Geom& geom = x.world().collision().geoms()[x.world().collision().geom_index(name)];
  const Vector3 local = x.geom_pose(x.world().collision().geom_index(name)).apply_inverse(point);
  if (const auto* sphere = std::get_if<geometry::Sphere>(&geom.shape)) return std::max(0.0, local.norm() - sphere->radius);
  const Vector3& half = std::get<geometry::Box>(geom.shape).half_extents;
  return (local.cwiseAbs() - half).cwiseMax(0.0).norm();
}

}  // namespace detail

/// The robot alone, without ball or environment: the model the controller computes with.
inline Model robot_model(const Params& params) {
  params.validate();
  ModelBuilder builder;
  detail::add_robot(params, builder);
  return builder.build();
}

/// Builds the World of `params` (validated first; throws std::invalid_argument naming a bad
/// field): the robot, the ball resting on the table at `ball_position`, the table as a box
/// standing on the ground, and the ground as the half-space z < 0.
inline World build_world(const Params& params) {
  params.validate();
  ModelBuilder builder;
  detail::add_robot(params, builder);
  builder.add_body(std::string(ball_name), std::string(ModelBuilder::world), JointSpec::free("ball_free"),
                   solid_sphere(params.ball_mass / (4.0 / 3.0 * M_PI * std::pow(params.ball_radius, 3)), params.ball_radius));
  Model model = builder.build();
  geometry::CollisionModel collision(model);
  const geometry::Material finger{params.finger_friction, 0.0};
  const int hand = model.body_index(hand_name);
  const double palm_thickness = 0.02;
  const double hand_length = params.link_length[arm_joint_count - 1];
  collision.add({std::string(palm_name), hand, Transform::from_translation(Vector3(hand_length - 0.5 * palm_thickness, 0.0, 0.0)),
                 geometry::Box::from_size(Vector3(palm_thickness, 0.03, 2.0 * params.finger_base_offset + params.finger_width)), finger});
  for (int link = 0; link < finger_joint_count; ++link) {
    const std::string name(detail::finger_links[link]);
    const double length = link % 2 == 0 ? params.proximal_length : params.distal_length;
    collision.add({name, model.body_index(name), Transform::from_translation(Vector3(0.5 * length, 0.0, 0.0)),
                   geometry::Box::from_size(Vector3(length, params.finger_width, params.finger_width)), finger});
  }
  collision.add({std::string(left_tip_name), model.body_index("left_distal"), Transform::from_translation(Vector3(params.distal_length, 0.0, 0.0)),
                 geometry::Sphere{params.tip_radius}, finger});
  collision.add({std::string(right_tip_name), model.body_index("right_distal"), Transform::from_translation(Vector3(params.distal_length, 0.0, 0.0)),
                 geometry::Sphere{params.tip_radius}, finger});
  collision.add({std::string(left_pad_name), model.body_index("left_distal"), detail::pad_placement(params, 1.0),
                 geometry::Box::from_size(params.pad_size), finger});
  collision.add({std::string(right_pad_name), model.body_index("right_distal"), detail::pad_placement(params, -1.0),
                 geometry::Box::from_size(params.pad_size), finger});
  collision.add({std::string(ball_name), model.body_index(ball_name), Transform{}, geometry::Sphere{params.ball_radius},
                 geometry::Material{params.ball_friction, 0.0}});
  const Vector3 table_size(params.table_extent[0], params.table_extent[1], params.table_top_height);
  const geometry::Material table{params.table_friction, 0.0};
  collision.add({std::string(table_name), world_index,
                 Transform::from_translation(Vector3(params.table_centre[0], params.table_centre[1], 0.5 * params.table_top_height)),
                 geometry::Box::from_size(table_size), table});
  collision.add({std::string(ground_name), world_index, Transform{}, geometry::HalfSpace{}, table});
  // The distal links pass close to the palm without ever touching it.
  collision.exclude_pair(palm_name, "left_distal");
  collision.exclude_pair(palm_name, "right_distal");
  return World(std::move(model), std::move(collision), params.contact);
}

/// The ball's centre (world, m) in state `x`.
inline Vector3 ball_centre(const State& x) { return x.q.segment<3>(ball_q_index); }

/// The gap (m) between the two fingertip spheres' surfaces at the poses of `x`.
inline double gripper_opening(const Kinematics& x) {
  const Vector3 left = x.geom_pose(left_tip_name).translation;
  const Vector3 right = x.geom_pose(right_tip_name).translation;
  return (left - right).norm() - detail::sphere_radius(x.world(), left_tip_name) - detail::sphere_radius(x.world(), right_tip_name);
}

/// True when the ball is held at the poses of `x`: each finger (its pad or its tip sphere) within
/// `held_contact_slack` of the ball's surface and the ball at least `held_clearance` above its
/// resting height on the table.
inline bool ball_held(const Kinematics& x) {
  const Vector3 ball = ball_centre(x.state());
  const double ball_radius = detail::sphere_radius(x.world(), ball_name);
  for (const auto& [tip, pad] : {std::pair{left_tip_name, left_pad_name}, std::pair{right_tip_name, right_pad_name}}) {
    const double gap = std::min(detail::distance_to_geom(x, tip, ball), detail::distance_to_geom(x, pad, ball)) - ball_radius;
    if (gap > held_contact_slack) return false;
  }
  return ball.z() > detail::table_top(x.world()) + ball_radius + held_clearance;
}

}  // namespace partrace::robots::arm
