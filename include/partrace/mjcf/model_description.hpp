#pragma once
/// \file
/// `ModelDescription`: an MJCF model as the loader compiled it, in MuJoCo's units and order (bodies
/// in the file's depth-first order with the world as body 0, joints and geoms by body). It is also
/// what a particle perturbs: `build_world` turns any description into a partrace World.

#include <partrace/geometry/convex_hull.hpp>
#include <partrace/math/inertia.hpp>
#include <partrace/mjcf/load_error.hpp>
#include <partrace/mjcf/mesh_properties.hpp>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace partrace::mjcf {

/// MJCF joint kinds partrace simulates.
enum class JointKind { free, hinge, slide, ball };

/// A joint as compiled (MuJoCo's jnt_* and dof_* fields). Angles in radians.
struct JointDescription {
  std::string name;                   ///< the file's name, or "<body>_joint<k>" when it has none
  JointKind kind = JointKind::hinge;  ///< free, hinge, slide or ball
  int body = 0;                       ///< index of the body it moves
  Vector3 position = Vector3::Zero(); ///< anchor in the body frame (m); zero for free joints
  Vector3 axis = Vector3::UnitZ();    ///< unit axis in the body frame (unused by free and ball joints)
  bool limited = false;               ///< whether [lower, upper] is enforced
  double lower = 0.0;                 ///< lower limit (rad or m)
  double upper = 0.0;                 ///< upper limit (rad or m)
  double damping = 0.0;               ///< viscous damping (N m s/rad or N s/m)
  double stiffness = 0.0;             ///< spring stiffness (N m/rad or N/m)
  double spring_reference = 0.0;      ///< spring rest position (rad or m)
  double armature = 0.0;              ///< rotor inertia (kg m^2 or kg)
  int qpos_index = 0;                 ///< first qpos coordinate (partrace's q index too)
  int dof_index = 0;                  ///< first dof (partrace's v index too, except inside a free joint)
  SourceLocation where;               ///< where it was defined
};

/// MJCF geom kinds partrace collides (a mesh as its convex hull).
enum class GeomKind { plane, sphere, capsule, cylinder, box, ellipsoid, mesh };

/// A mesh asset as compiled: MuJoCo's mesh frame (centroid, principal axes) and the hull that collides.
struct MeshDescription {
  std::string name;                                        ///< the file's name, or the file name without extension
  std::string file;                                        ///< the mesh file read (empty for inline vertex/face data)
  std::shared_ptr<const MeshProperties> properties;        ///< vertices in the mesh frame, volume, inertia box
  std::shared_ptr<const geometry::ConvexHull> hull;        ///< convex hull of the vertices, in the mesh frame
  SourceLocation where;                                    ///< where the asset was defined
};

/// A geom as compiled (MuJoCo's geom_* fields).
struct GeomDescription {
  std::string name;                  ///< the file's name, or "<body>_geom<k>" when it has none
  GeomKind kind = GeomKind::sphere;  ///< shape kind
  int body = 0;                      ///< index of the body it is fixed to (0: the world)
  Vector3 size = Vector3::Zero();    ///< MuJoCo's size: radius, half-length, half-extents (m)
  Transform pose;                    ///< X_BG: geom frame in the body frame
  double mass = 0.0;                 ///< kg, from `mass` or density times volume (0 for world geoms)
  std::array<double, 3> friction{1.0, 0.005, 0.0001};  ///< sliding, torsional, rolling coefficients
  int condim = 3;                    ///< contact dimensionality (1: frictionless, 3: friction)
  int contype = 1;                   ///< collision type bits
  int conaffinity = 1;               ///< collision affinity bits
  int group = 0;                     ///< MuJoCo's visual/inertia group
  int mesh = -1;                     ///< for a mesh geom, its index in ModelDescription::meshes
  Vector3 inertia_box = Vector3::Zero();  ///< for a mesh geom, half sizes (m) of the box whose inertia MuJoCo gives it
  SourceLocation where;              ///< where it was defined
};

/// A site: a named frame on a body.
struct SiteDescription {
  std::string name;  ///< site name
  int body = 0;      ///< index of its body
  Transform pose;    ///< X_BS: site frame in the body frame
};

/// A body as compiled. Its frame is MuJoCo's body frame (not the inertial frame).
struct BodyDescription {
  std::string name;         ///< the file's name ("world" for body 0), or "body<k>"
  int parent = -1;          ///< parent body index (-1 for the world)
  Transform pose;           ///< X_PB: body frame in the parent's body frame at qpos0
  SpatialInertia inertia;   ///< about the body frame origin, in the body frame
  SourceLocation where;     ///< where it was defined
};

/// MJCF actuator shortcuts partrace applies, all on joints (MuJoCo's gainprm/biasprm forms).
enum class ActuatorKind { motor, position, velocity };

/// An actuator on a joint: force = gear * (gain * ctrl + bias), with MuJoCo's gains per kind.
struct ActuatorDescription {
  std::string name;                          ///< actuator name
  ActuatorKind kind = ActuatorKind::motor;   ///< motor, position (kp) or velocity (kv)
  int joint = 0;                             ///< index into ModelDescription::joints
  double gear = 1.0;                         ///< transmission ratio (first gear component)
  bool ctrl_limited = false;                 ///< whether ctrl is clamped to the range
  double ctrl_lower = 0.0;                   ///< ctrl range
  double ctrl_upper = 0.0;
  bool force_limited = false;                ///< whether the actuator force is clamped
  double force_lower = 0.0;                  ///< force range (N m or N)
  double force_upper = 0.0;
  double kp = 0.0;                           ///< position gain (position actuators), N m/rad
  double kv = 0.0;                           ///< velocity gain (velocity actuators), N m s/rad
  SourceLocation where;                      ///< where it was defined
};

/// A named state: MuJoCo's qpos, qvel and ctrl layouts (a free joint's qvel is [linear; angular]).
struct KeyframeDescription {
  std::string name;      ///< keyframe name
  double time = 0.0;     ///< s
  Eigen::VectorXd qpos;  ///< (nq) configuration
  Eigen::VectorXd qvel;  ///< (nv) velocity, MuJoCo's layout
  Eigen::VectorXd ctrl;  ///< (nu) controls
};

/// An explicit contact pair (`contact/pair`): two geoms that collide with the pair's friction.
struct ContactPairDescription {
  int geom_a = 0;                 ///< geom indices
  int geom_b = 0;
  double friction = 1.0;          ///< sliding friction of the pair
  int condim = 3;                 ///< contact dimensionality
};

/// A whole MJCF model.
struct ModelDescription {
  std::string model_name;                         ///< the <mujoco model="..."> attribute
  std::string file;                               ///< the file it was loaded from
  double timestep = 0.002;                        ///< option/timestep (s)
  Vector3 gravity{0.0, 0.0, -9.81};               ///< option/gravity (m/s^2)
  std::vector<BodyDescription> bodies;            ///< body 0 is the world
  std::vector<JointDescription> joints;           ///< in MuJoCo's order
  std::vector<GeomDescription> geoms;             ///< in MuJoCo's order
  std::vector<MeshDescription> meshes;            ///< mesh assets, in MuJoCo's order
  std::vector<SiteDescription> sites;             ///< in MuJoCo's order
  std::vector<ActuatorDescription> actuators;     ///< in MuJoCo's order
  std::vector<KeyframeDescription> keyframes;     ///< in the file's order
  std::vector<std::array<int, 2>> excluded_bodies;  ///< contact/exclude body pairs
  std::vector<ContactPairDescription> contact_pairs;  ///< contact/pair
  LoadReport report;                              ///< what the load ignored or approximated

  /// MuJoCo's nq, nv and nu.
  int nq() const {
    int n = 0;
    for (const JointDescription& joint : joints) n += joint.kind == JointKind::free ? 7 : joint.kind == JointKind::ball ? 4 : 1;
    return n;
  }
  int nv() const {
    int n = 0;
    for (const JointDescription& joint : joints) n += joint.kind == JointKind::free ? 6 : joint.kind == JointKind::ball ? 3 : 1;
    return n;
  }
  int nu() const { return static_cast<int>(actuators.size()); }

  /// MuJoCo's qpos0: every body at its file pose (free joints at their body's pose, ball joints
  /// at the identity quaternion, others at 0).
  Eigen::VectorXd default_qpos() const {
    Eigen::VectorXd qpos(nq());
    int index = 0;
    for (const JointDescription& joint : joints) {
      if (joint.kind == JointKind::free) {
        const Transform& pose = bodies[joint.body].pose;
        const Quaternion orientation(pose.rotation);
        qpos.segment<3>(index) = pose.translation;
        qpos.segment<4>(index + 3) << orientation.w(), orientation.x(), orientation.y(), orientation.z();
        index += 7;
      } else if (joint.kind == JointKind::ball) {
        qpos.segment<4>(index) << 1.0, 0.0, 0.0, 0.0;
        index += 4;
      } else {
        qpos(index++) = 0.0;
      }
    }
    return qpos;
  }

  /// Index of the keyframe, body, joint, geom or actuator called `name`; throws
  /// std::invalid_argument listing what there is if none.
  int keyframe_index(const std::string& name) const { return find(keyframes, name, "keyframe"); }
  int body_index(const std::string& name) const { return find(bodies, name, "body"); }
  int joint_index(const std::string& name) const { return find(joints, name, "joint"); }
  int geom_index(const std::string& name) const { return find(geoms, name, "geom"); }
  int actuator_index(const std::string& name) const { return find(actuators, name, "actuator"); }
  int mesh_index(const std::string& name) const { return find(meshes, name, "mesh"); }

 private:
  template <typename Items>
  int find(const Items& items, const std::string& name, const char* what) const {
    std::string known;
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].name == name) return static_cast<int>(i);
      known += (i == 0 ? "" : ", ") + items[i].name;
    }
    throw std::invalid_argument("mjcf: " + file + " has no " + what + " named '" + name + "' (it has: " + (known.empty() ? "none" : known) + ")");
  }
};

}  // namespace partrace::mjcf
