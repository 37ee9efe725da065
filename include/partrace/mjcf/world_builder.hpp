#pragma once
/// \file
/// `build_world(description)`: a partrace World from a compiled MJCF model, and the map between
/// MuJoCo's bodies, joints and geoms and partrace's.
///
/// partrace hangs each body from one joint; an MJCF body with n joints becomes n partrace bodies:
/// n - 1 massless links named "body/joint" and the body itself, whose partrace frame is the last
/// joint's frame (MuJoCo's body frame moved to that joint's anchor). Joint k of a body with
/// anchors p_k sits at T(-p_{k-1}) T(p_k) in the previous link, which composes MuJoCo's
/// kinematics: body = parent * X_PB * prod_k [T(p_k) R_k(q_k) T(-p_k)]. q and the hinge and slide
/// dofs keep MuJoCo's order; only a free joint's six velocities are ordered differently (see
/// `partrace_velocity`). Geoms collide as MuJoCo filters them: contype/conaffinity, bodies welded
/// together or to their parent, contact/exclude; contact/pair adds pairs.

#include <partrace/mjcf/model_description.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/sim/world.hpp>

#include <algorithm>

namespace partrace::mjcf {

/// Where a MuJoCo body is in partrace: the partrace body carrying it and its frame there.
struct BodyLink {
  int body = world_index;  ///< partrace body index (world_index for MuJoCo's world body)
  Transform X_link_body;   ///< MuJoCo's body frame in the partrace body frame
};

/// A World made from an MJCF description, with the maps from MuJoCo's indices to partrace's.
struct ImportedWorld {
  World world;                     ///< what is simulated
  std::vector<BodyLink> bodies;    ///< per MuJoCo body (0: the world)
  std::vector<int> joint_bodies;   ///< per MuJoCo joint: the partrace body it moves
  std::vector<int> geoms;          ///< per MuJoCo geom: its partrace geom index

  /// MuJoCo body `body`'s pose in the world (X_WB) for the body poses in `data` (Data::X_world).
  Transform body_pose(int body, const std::vector<Transform>& body_poses) const {
    const BodyLink& link = bodies[body];
    return link.body == world_index ? link.X_link_body : body_poses[link.body] * link.X_link_body;
  }
};

namespace detail {

inline geometry::Shape geom_shape(const ModelDescription& description, const GeomDescription& geom) {
  const Vector3& s = geom.size;
  switch (geom.kind) {
    case GeomKind::mesh: return geometry::convex_shape(description.meshes[geom.mesh].hull);
    case GeomKind::plane: return geometry::HalfSpace{};
    case GeomKind::sphere: return geometry::Sphere::make(s(0));
    case GeomKind::capsule: return geometry::Capsule::make(s(0), s(1));
    case GeomKind::cylinder: return geometry::Cylinder::make(s(0), s(1));
    case GeomKind::box: return geometry::Box::make(s);
    case GeomKind::ellipsoid: {
      // The point of the ellipsoid diag(s) farthest along d: A^2 d / |A d|, A = diag(s).
      const Vector3 semi_axes = s;
      return geometry::Convex::make(
          [semi_axes](const Vector3& direction) {
            const Vector3 scaled = semi_axes.cwiseProduct(direction);
            return Vector3(semi_axes.cwiseProduct(scaled) / scaled.norm());
          },
          s.maxCoeff());
    }
  }
  return geometry::Sphere::make(s(0));
}

// MuJoCo's weld body of each body: the nearest ancestor-or-self with joints (0 for the world).
inline std::vector<int> weld_bodies(const ModelDescription& description) {
  std::vector<int> has_joint(description.bodies.size(), 0);
  for (const JointDescription& joint : description.joints) has_joint[joint.body] = 1;
  std::vector<int> weld(description.bodies.size(), 0);
  for (std::size_t b = 1; b < description.bodies.size(); ++b) weld[b] = has_joint[b] ? static_cast<int>(b) : weld[description.bodies[b].parent];
  return weld;
}

}  // namespace detail

/// Whether MuJoCo 2.2.2 collides geoms `a` and `b` of `description` (mj_contactFilter and the
/// exclusions: same weld body; one weld body the weld of the other's weld parent, unless one is
/// the world; contact/exclude; contype/conaffinity; plane-plane has no test; contact/pair always
/// collides). `weld` is each body's weld body.
inline bool mujoco_collides(const ModelDescription& description, const std::vector<int>& weld, int a, int b) {
  for (const ContactPairDescription& pair : description.contact_pairs) {
    if ((pair.geom_a == a && pair.geom_b == b) || (pair.geom_a == b && pair.geom_b == a)) return true;
  }
  const GeomDescription& ga = description.geoms[a];
  const GeomDescription& gb = description.geoms[b];
  if (ga.kind == GeomKind::plane && gb.kind == GeomKind::plane) return false;
  const int weld_a = weld[ga.body];
  const int weld_b = weld[gb.body];
  if (weld_a == weld_b) return false;
  const int weld_parent_a = weld_a == 0 ? 0 : weld[description.bodies[weld_a].parent];
  const int weld_parent_b = weld_b == 0 ? 0 : weld[description.bodies[weld_b].parent];
  if (weld_a != 0 && weld_b != 0 && (weld_a == weld_parent_b || weld_b == weld_parent_a)) return false;
  for (const auto& [body1, body2] : description.excluded_bodies) {
    if ((body1 == ga.body && body2 == gb.body) || (body1 == gb.body && body2 == ga.body)) return false;
  }
  return (ga.contype & gb.conaffinity) || (gb.contype & ga.conaffinity);
}

/// Builds the partrace World of `description` with contact `settings`. Throws
/// std::invalid_argument if the description is not physical (e.g. a moving body without mass).
inline ImportedWorld build_world(const ModelDescription& description, const contact::ContactSettings& settings = {}) {
  const int body_count = static_cast<int>(description.bodies.size());
  std::vector<std::vector<int>> joints_of(body_count);
  for (int j = 0; j < static_cast<int>(description.joints.size()); ++j) joints_of[description.joints[j].body].push_back(j);

  ModelBuilder builder;
  builder.set_gravity(description.gravity);
  std::vector<std::string> link_names(body_count, std::string(ModelBuilder::world));
  std::vector<BodyLink> links(body_count);
  std::vector<int> joint_link(description.joints.size());
  std::vector<std::string> joint_link_names(description.joints.size());
  for (int b = 1; b < body_count; ++b) {
    const BodyDescription& body = description.bodies[b];
    const BodyLink& parent = links[body.parent];
    Transform placement = parent.X_link_body * body.pose;  // this body's file frame in the parent link
    std::string parent_name = link_names[body.parent];
    const std::vector<int>& joints = joints_of[b];
    // MuJoCo's body frame seen from the last link: shifted by the last joint's anchor.
    const Vector3 last_anchor = joints.empty() ? Vector3::Zero() : description.joints[joints.back()].position;
    links[b].X_link_body = Transform::from_translation(-last_anchor);
    const SpatialInertia inertia = body.inertia.expressed_in(links[b].X_link_body);
    Vector3 anchor = Vector3::Zero();
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const JointDescription& joint = description.joints[joints[k]];
      const bool last = k + 1 == joints.size();
      const std::string name = last ? body.name : body.name + "/" + joint.name;
      JointSpec spec;
      if (joint.kind == JointKind::free) {
        spec = JointSpec::free(joint.name);
      } else {
        const Transform at_anchor = placement * Transform::from_translation(joint.position - anchor);
        spec = joint.kind == JointKind::hinge ? JointSpec::revolute(joint.name, joint.axis, at_anchor)
             : joint.kind == JointKind::ball  ? JointSpec::ball(joint.name, at_anchor)
                                              : JointSpec::prismatic(joint.name, joint.axis, at_anchor);
        if (joint.limited) spec = spec.with_limits(joint.lower, joint.upper);
        spec = spec.with_damping(joint.damping, joint.armature).with_spring(joint.stiffness, joint.spring_reference);
        anchor = joint.position;
      }
      builder.add_body(name, parent_name, spec, last ? inertia : SpatialInertia{});
      joint_link_names[joints[k]] = name;
      parent_name = name;
      placement = Transform{};
    }
    if (joints.empty()) builder.add_body(body.name, parent_name, JointSpec::fixed(body.name + "/weld", placement), inertia);
    link_names[b] = body.name;
  }
  Model model = builder.build();
  for (int b = 1; b < body_count; ++b) links[b].body = model.body_index(description.bodies[b].name);
  for (std::size_t j = 0; j < description.joints.size(); ++j) joint_link[j] = model.body_index(joint_link_names[j]);

  geometry::CollisionModel collision(model);
  const bool symmetric_filters = std::all_of(description.geoms.begin(), description.geoms.end(),
                                             [](const GeomDescription& g) { return g.contype == g.conaffinity; });
  std::vector<int> geoms;
  for (const GeomDescription& geom : description.geoms) {
    geometry::Geom g;
    g.name = geom.name;
    g.body = links[geom.body].body;
    g.X_BG = links[geom.body].X_link_body * geom.pose;
    g.shape = detail::geom_shape(description, geom);
    g.material.friction = geom.friction[0];
    // With contype == conaffinity everywhere MuJoCo's "either way" test equals partrace's "both
    // ways" test on the same bits; otherwise every pair is decided below by exclusion.
    const std::uint32_t bits = symmetric_filters ? static_cast<std::uint32_t>(geom.contype) : (geom.contype || geom.conaffinity ? 0xffffffffu : 0u);
    g.group = bits;
    g.mask = bits;
    geoms.push_back(collision.add(std::move(g)));
  }
  const std::vector<int> weld = detail::weld_bodies(description);
  const int geom_count = static_cast<int>(description.geoms.size());
  auto partrace_filter_passes = [&](int a, int b) {
    const geometry::Geom& ga = collision.geoms()[a];
    const geometry::Geom& gb = collision.geoms()[b];
    if (ga.body == gb.body) return false;
    auto joined = [&](const geometry::Geom& child, const geometry::Geom& parent) {
      return child.body != world_index && parent.body != world_index && model.bodies[child.body].parent == parent.body;
    };
    if (joined(ga, gb) || joined(gb, ga)) return false;
    if (!((ga.group & gb.mask) && (gb.group & ga.mask))) return false;
    return !(std::holds_alternative<geometry::HalfSpace>(ga.shape) && std::holds_alternative<geometry::HalfSpace>(gb.shape));
  };
  for (int a = 0; a < geom_count; ++a) {
    for (int b = a + 1; b < geom_count; ++b) {
      const bool mujoco = mujoco_collides(description, weld, a, b);
      const bool partrace = partrace_filter_passes(a, b);
      if (partrace && !mujoco) collision.exclude_pair(description.geoms[a].name, description.geoms[b].name);
      if (mujoco && !partrace) {
        throw std::invalid_argument("mjcf: geoms '" + description.geoms[a].name + "' and '" + description.geoms[b].name +
                                    "' collide in MuJoCo but are on one partrace body or a body and its parent, which partrace never collides");
      }
    }
  }
  World world(std::move(model), std::move(collision), settings);
  // MuJoCo's pair friction: the larger of the two (World's rule), none when both are frictionless
  // (condim 1); an explicit pair's own friction.
  const auto& candidates = world.collision().candidate_pairs();
  for (std::size_t index = 0; index < candidates.size(); ++index) {
    const GeomDescription& ga = description.geoms[candidates[index].a];
    const GeomDescription& gb = description.geoms[candidates[index].b];
    if (std::max(ga.condim, gb.condim) == 1) world.set_pair_material(static_cast<int>(index), {0.0, 0.0});
  }
  for (const ContactPairDescription& pair : description.contact_pairs) {
    world.set_pair_material(description.geoms[pair.geom_a].name, description.geoms[pair.geom_b].name,
                            {pair.condim == 1 ? 0.0 : pair.friction, 0.0});
  }
  return {std::move(world), std::move(links), std::move(joint_link), std::move(geoms)};
}

namespace detail {

// `to` is `from` with each free joint's two velocity halves swapped: MuJoCo's [linear, world;
// angular, body] against partrace's [angular, body; linear, world]; hinge, slide and ball
// velocities (a ball's: angular, body) are the same in both. Both sized nv; they may not alias.
inline void swap_free_joint_halves(const ModelDescription& description, const Eigen::Ref<const Eigen::VectorXd>& from, Eigen::Ref<Eigen::VectorXd> to) {
  to = from;
  int index = 0;
  for (const JointDescription& joint : description.joints) {
    if (joint.kind == JointKind::free) {
      to.segment<3>(index) = from.segment<3>(index + 3);
      to.segment<3>(index + 3) = from.segment<3>(index);
      index += 6;
    } else {
      index += joint.kind == JointKind::ball ? 3 : 1;
    }
  }
}

}  // namespace detail

/// partrace's v from MuJoCo's qvel (see detail::swap_free_joint_halves).
inline Eigen::VectorXd partrace_velocity(const ModelDescription& description, const Eigen::VectorXd& qvel) {
  Eigen::VectorXd v(qvel.size());
  detail::swap_free_joint_halves(description, qvel, v);
  return v;
}

/// MuJoCo's qvel (or qacc, qfrc) from partrace's v: the inverse of `partrace_velocity`.
inline Eigen::VectorXd mujoco_velocity(const ModelDescription& description, const Eigen::VectorXd& v) {
  return partrace_velocity(description, v);  // swapping the halves is its own inverse
}

/// MuJoCo's qvel from partrace's v, written into `qvel` (sized nv) without allocating, as in a
/// step loop.
inline void mujoco_velocity(const ModelDescription& description, const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> qvel) {
  detail::swap_free_joint_halves(description, v, qvel);
}

}  // namespace partrace::mjcf
