#pragma once
/// \file
/// `Model`: the constant description of a kinematic tree, shared read-only by every particle.

#include <partrace/compilation.hpp>
#include <partrace/math/inertia.hpp>
#include <partrace/multibody/joint.hpp>

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace partrace {

/// Parent index of a body attached to the world.
inline constexpr int world_index = -1;

/// One body of the tree and the joint it hangs from. Filled by ModelBuilder::build.
struct Body {
  std::string name;            ///< unique body name
  int parent = world_index;    ///< parent body index (world_index for the world); parent < own index
  SpatialInertia inertia;      ///< inertia in the body frame; zero for a massless link between joints
  std::string joint_name;      ///< name of the joint to the parent
  JointType joint_type = JointType::fixed;
  Vector3 joint_axis = Vector3::UnitZ();  ///< unit axis in the joint (= body) frame
  Transform joint_placement;   ///< X_PJ: joint frame in the parent body frame
  int q_index = 0;             ///< first configuration coordinate of the joint
  int v_index = 0;             ///< first velocity coordinate of the joint
  int nq = 0;                  ///< configuration coordinates of the joint
  int nv = 0;                  ///< velocity coordinates (dofs) of the joint
};

/// A kinematic tree with its joints, inertias and per-dof properties. Made by ModelBuilder;
/// never changes afterwards. Bodies are ordered so that a parent precedes its children.
class Model {
 public:
  std::vector<Body> bodies;                ///< bodies, parents first
  int nq = 0;                              ///< size of the configuration vector q
  int nv = 0;                              ///< size of the velocity vector v (degrees of freedom)
  Vector3 gravity{0.0, 0.0, -standard_gravity};  ///< gravitational acceleration in the world, m/s^2
  std::vector<int> dof_parent;             ///< per dof: the previous dof on the path to the root, or -1
  /// Every dof's ancestors (dof_parent followed to the root), nearest first, dof k's at
  /// [dof_ancestor_offsets[k], dof_ancestor_offsets[k + 1]): the tree-sparse loops of the mass
  /// matrix read their indices from here, independently, instead of following dof_parent one
  /// dependent load at a time.
  std::vector<int> dof_ancestors;
  std::vector<int> dof_ancestor_offsets;   ///< (nv + 1) where each dof's list starts in dof_ancestors
  std::vector<int> dof_body;               ///< per dof: the body whose joint owns it
  Eigen::VectorXd lower_limit;             ///< per dof position limit (rad or m; -inf if none; free joints: -inf)
  Eigen::VectorXd upper_limit;             ///< per dof position limit (rad or m; +inf if none)
  Eigen::VectorXd damping;                 ///< per dof viscous damping
  Eigen::VectorXd armature;                ///< per dof rotor inertia added to the mass matrix
  Eigen::VectorXd stiffness;               ///< per dof joint spring stiffness (N m/rad or N/m; 0 for free joints)
  Eigen::VectorXd spring_reference;        ///< per dof spring rest position (rad or m)
  std::vector<int> dof_q_index;            ///< per dof: its configuration coordinate (revolute, prismatic) or -1 (free)

  /// The ancestor dofs of dof `k`, nearest first (see dof_ancestors).
  std::span<const int> ancestors_of_dof(int k) const {
    return {dof_ancestors.data() + dof_ancestor_offsets[k], dof_ancestors.data() + dof_ancestor_offsets[k + 1]};
  }

  /// Number of bodies (the world not counted).
  int body_count() const { return static_cast<int>(bodies.size()); }

  /// Index of the body called `name`; throws std::out_of_range naming it if there is none.
  int body_index(std::string_view name) const;

  /// Index of the body whose joint is called `name`; throws std::out_of_range if there is none.
  int joint_body_index(std::string_view name) const;

  /// True when body `ancestor` lies on the path from body `body` to the root (a body is its own ancestor).
  bool is_ancestor(int ancestor, int body) const;

  /// The deepest body that is an ancestor of both `a` and `b` (either may be world_index), or
  /// world_index when they lie on different trees.
  int common_ancestor(int a, int b) const;

  /// Total mass in kg.
  double total_mass() const;
};

namespace detail {

/// Throws std::invalid_argument unless `vector` has `expected` entries, naming the argument.
template <typename Vector>
void check_size(const Vector& vector, Eigen::Index expected, std::string_view argument, std::string_view function) {
  if (vector.size() != expected) {
    throw std::invalid_argument(std::string(function) + ": " + std::string(argument) + " has size " +
                                std::to_string(vector.size()) + ", the model expects " + std::to_string(expected));
  }
}

/// Throws std::out_of_range unless `body` is a body index of `model`.
PARTRACE_DECL void check_body(const Model& model, int body, std::string_view function);

}  // namespace detail
}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/multibody/impl/model.ipp>
#endif
