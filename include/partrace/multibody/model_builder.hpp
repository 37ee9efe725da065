#pragma once
/// \file
/// `ModelBuilder`: assembles and validates a kinematic tree, then freezes it into a Model.

#include <partrace/compilation.hpp>
#include <partrace/multibody/model.hpp>

#include <cmath>
#include <map>
#include <sstream>

namespace partrace {

/// Collects bodies in any order (a parent may be added after its child) and builds a Model,
/// validating everything a user can get wrong: names, parents, cycles, masses, inertias, axes,
/// limits. Each error names the body or joint and the offending value.
class ModelBuilder {
 public:
  /// Name that stands for the world as a parent.
  static constexpr std::string_view world = "world";

  /// Adds body `name` hanging from `parent` (a body name or `world`) by `joint`, with `inertia`
  /// about the body frame (which coincides with the joint frame after the joint's motion). The
  /// zero inertia `SpatialInertia{}` makes a massless link, which chains several joints into one
  /// rigid body (as an MJCF body with several joints); one with a moving joint needs a descendant
  /// with mass.
  ModelBuilder& add_body(std::string name, std::string parent, JointSpec joint, const SpatialInertia& inertia);

  /// Sets gravity (m/s^2, world frame); the default is -9.80665 along z.
  ModelBuilder& set_gravity(const Vector3& gravity);

  /// Validates and builds the model. Throws std::invalid_argument on the first problem found.
  Model build() const;

 private:
  struct Pending {
    std::string name;
    std::string parent;
    JointSpec joint;
    SpatialInertia inertia;
  };

  [[noreturn]] static void fail(const std::string& who, const std::string& problem) {
    throw std::invalid_argument("ModelBuilder: " + who + " " + problem);
  }

  // Parents before children, otherwise keeping the order of insertion; detects cycles.
  std::vector<int> topological_order(const std::vector<int>& parent_of) const;

  static bool is_massless(const SpatialInertia& inertia) {
    return inertia.mass() == 0.0 && inertia.first_moment().isZero(0.0) && inertia.inertia_about_origin().isZero(0.0);
  }

  static SpatialInertia validated_inertia(const Pending& p);

  static Vector3 validated_axis(const JointSpec& joint);

  static Transform validated_placement(const JointSpec& joint);

  static void validate_joint_numbers(const JointSpec& joint);

  void fill_dof_tables(Model& model, const std::vector<int>& order) const;

  // A massless body with a moving joint must carry a body with mass below it, or that joint would
  // have no inertia; a massless welded body (a frame) is harmless.
  static void validate_massless_links(const Model& model);

  std::vector<Pending> pending_;
  Vector3 gravity_{0.0, 0.0, -standard_gravity};
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/multibody/impl/model_builder.ipp>
#endif
