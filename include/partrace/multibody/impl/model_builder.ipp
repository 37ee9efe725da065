#pragma once
/// \file
/// Definitions of partrace/multibody/model_builder.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/multibody/model_builder.hpp>

namespace partrace {

PARTRACE_DECL ModelBuilder& ModelBuilder::add_body(std::string name, std::string parent, JointSpec joint, const SpatialInertia& inertia) {
  pending_.push_back({std::move(name), std::move(parent), std::move(joint), inertia});
  return *this;
}

PARTRACE_DECL ModelBuilder& ModelBuilder::set_gravity(const Vector3& gravity) {
  if (!gravity.allFinite()) throw std::invalid_argument("ModelBuilder: gravity is not finite");
  gravity_ = gravity;
  return *this;
}

PARTRACE_DECL Model ModelBuilder::build() const {
  std::map<std::string, int, std::less<>> index_of_name;
  std::map<std::string, int, std::less<>> joint_names;
  for (int i = 0; i < static_cast<int>(pending_.size()); ++i) {
    const Pending& p = pending_[i];
    if (p.name.empty() || p.name == world) fail("body " + std::to_string(i), "has the invalid name '" + p.name + "'");
    if (!index_of_name.emplace(p.name, i).second) fail("body '" + p.name + "'", "is defined twice");
    if (p.joint.name.empty()) fail("body '" + p.name + "'", "has a joint with an empty name");
    if (!joint_names.emplace(p.joint.name, i).second) fail("joint '" + p.joint.name + "'", "is defined twice");
  }
  std::vector<int> parent_of(pending_.size(), world_index);
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const Pending& p = pending_[i];
    if (p.parent == world) continue;
    const auto found = index_of_name.find(p.parent);
    if (found == index_of_name.end()) fail("body '" + p.name + "'", "names the parent '" + p.parent + "', which does not exist");
    parent_of[i] = found->second;
  }
  const std::vector<int> order = topological_order(parent_of);

  Model model;
  model.gravity = gravity_;
  std::vector<int> new_index(pending_.size(), world_index);
  for (int position = 0; position < static_cast<int>(order.size()); ++position) new_index[order[position]] = position;
  for (const int old_index : order) {
    const Pending& p = pending_[old_index];
    Body body;
    body.name = p.name;
    body.parent = parent_of[old_index] == world_index ? world_index : new_index[parent_of[old_index]];
    body.inertia = validated_inertia(p);
    body.joint_name = p.joint.name;
    body.joint_type = p.joint.type;
    body.joint_axis = validated_axis(p.joint);
    body.joint_placement = validated_placement(p.joint);
    validate_joint_numbers(p.joint);
    body.nq = configuration_size(p.joint.type);
    body.nv = velocity_size(p.joint.type);
    body.q_index = model.nq;
    body.v_index = model.nv;
    model.nq += body.nq;
    model.nv += body.nv;
    model.bodies.push_back(std::move(body));
  }
  fill_dof_tables(model, order);
  validate_massless_links(model);
  return model;
}

PARTRACE_DECL std::vector<int> ModelBuilder::topological_order(const std::vector<int>& parent_of) const {
  const int n = static_cast<int>(parent_of.size());
  std::vector<int> order;
  std::vector<char> placed(n, 0);
  while (static_cast<int>(order.size()) < n) {
    bool progress = false;
    for (int i = 0; i < n; ++i) {
      if (!placed[i] && (parent_of[i] == world_index || placed[parent_of[i]])) {
        placed[i] = 1;
        order.push_back(i);
        progress = true;
      }
    }
    if (!progress) {
      for (int i = 0; i < n; ++i) {
        if (!placed[i]) fail("body '" + pending_[i].name + "'", "is part of a cycle of parents (it never reaches the world)");
      }
    }
  }
  return order;
}

PARTRACE_DECL SpatialInertia ModelBuilder::validated_inertia(const Pending& p) {
  const std::string who = "ModelBuilder: body '" + p.name + "'";
  if (is_massless(p.inertia)) return p.inertia;
  const double mass = p.inertia.mass();
  if (!(std::isfinite(mass) && mass > 0.0)) {
    std::ostringstream message;
    message << who << ": mass must be positive and finite, got " << mass;
    throw std::invalid_argument(message.str());
  }
  return SpatialInertia::validated(mass, p.inertia.com(), p.inertia.inertia_about_com(), who);
}

PARTRACE_DECL Vector3 ModelBuilder::validated_axis(const JointSpec& joint) {
  if (joint.type != JointType::revolute && joint.type != JointType::prismatic) return joint.axis;
  const double norm = joint.axis.norm();
  if (!(std::isfinite(norm) && norm > 1e-12)) {
    std::ostringstream message;
    message << "has a zero or non-finite axis (" << joint.axis.transpose() << ")";
    fail("joint '" + joint.name + "'", message.str());
  }
  return joint.axis / norm;
}

PARTRACE_DECL Transform ModelBuilder::validated_placement(const JointSpec& joint) {
  const Transform& x = joint.placement;
  const bool orthonormal =
      (x.rotation.transpose() * x.rotation - Matrix3::Identity()).cwiseAbs().maxCoeff() < 1e-9 && x.rotation.determinant() > 0.0;
  if (!x.rotation.allFinite() || !x.translation.allFinite() || !orthonormal) {
    fail("joint '" + joint.name + "'", "has a placement that is not a finite proper rotation and translation");
  }
  return x;
}

PARTRACE_DECL void ModelBuilder::validate_joint_numbers(const JointSpec& joint) {
  auto describe = [](double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  };
  if (std::isnan(joint.lower) || std::isnan(joint.upper) || joint.lower > joint.upper) {
    fail("joint '" + joint.name + "'", "has limits [" + describe(joint.lower) + ", " + describe(joint.upper) + "]; need lower <= upper");
  }
  if (!(std::isfinite(joint.damping) && joint.damping >= 0.0)) {
    fail("joint '" + joint.name + "'", "has damping " + describe(joint.damping) + "; need a finite value >= 0");
  }
  if (!(std::isfinite(joint.armature) && joint.armature >= 0.0)) {
    fail("joint '" + joint.name + "'", "has armature " + describe(joint.armature) + "; need a finite value >= 0");
  }
  if (!(std::isfinite(joint.stiffness) && joint.stiffness >= 0.0) || !std::isfinite(joint.spring_reference)) {
    fail("joint '" + joint.name + "'", "has stiffness " + describe(joint.stiffness) + " and spring reference " +
                                           describe(joint.spring_reference) + "; need finite values, stiffness >= 0");
  }
  if (joint.stiffness != 0.0 && joint.type != JointType::revolute && joint.type != JointType::prismatic) {
    fail("joint '" + joint.name + "'",
         "is " + std::string(to_string(joint.type)) + " and cannot have a spring (stiffness " + describe(joint.stiffness) + ")");
  }
  if ((joint.type == JointType::free || joint.type == JointType::ball) && (std::isfinite(joint.lower) || std::isfinite(joint.upper))) {
    fail("joint '" + joint.name + "'", "is " + std::string(to_string(joint.type)) + " and cannot have position limits");
  }
}

PARTRACE_DECL void ModelBuilder::fill_dof_tables(Model& model, const std::vector<int>& order) const {
  model.dof_parent.assign(model.nv, -1);
  model.dof_body.assign(model.nv, world_index);
  model.lower_limit.resize(model.nv);
  model.upper_limit.resize(model.nv);
  model.damping.resize(model.nv);
  model.armature.resize(model.nv);
  model.stiffness.resize(model.nv);
  model.spring_reference.resize(model.nv);
  model.dof_q_index.assign(model.nv, -1);
  for (int b = 0; b < model.body_count(); ++b) {
    const Body& body = model.bodies[b];
    const JointSpec& joint = pending_[order[b]].joint;
    // The last dof on the way to the root: the nearest ancestor joint that has dofs.
    int previous = -1;
    for (int a = body.parent; a != world_index; a = model.bodies[a].parent) {
      if (model.bodies[a].nv > 0) {
        previous = model.bodies[a].v_index + model.bodies[a].nv - 1;
        break;
      }
    }
    for (int k = 0; k < body.nv; ++k) {
      const int dof = body.v_index + k;
      model.dof_parent[dof] = previous;
      model.dof_body[dof] = b;
      model.lower_limit(dof) = joint.lower;
      model.upper_limit(dof) = joint.upper;
      model.damping(dof) = joint.damping;
      model.armature(dof) = joint.armature;
      model.stiffness(dof) = joint.stiffness;
      model.spring_reference(dof) = joint.spring_reference;
      if (body.joint_type == JointType::revolute || body.joint_type == JointType::prismatic) model.dof_q_index[dof] = body.q_index;
      previous = dof;
    }
  }
  model.dof_ancestors.clear();
  model.dof_ancestor_offsets.assign(1, 0);
  for (int dof = 0; dof < model.nv; ++dof) {
    for (int a = model.dof_parent[dof]; a != -1; a = model.dof_parent[a]) model.dof_ancestors.push_back(a);
    model.dof_ancestor_offsets.push_back(static_cast<int>(model.dof_ancestors.size()));
  }
}

PARTRACE_DECL void ModelBuilder::validate_massless_links(const Model& model) {
  std::vector<char> carries_mass(model.bodies.size(), 0);
  for (int b = model.body_count() - 1; b >= 0; --b) {
    if (model.bodies[b].inertia.mass() > 0.0) carries_mass[b] = 1;
    if (carries_mass[b] && model.bodies[b].parent != world_index) carries_mass[model.bodies[b].parent] = 1;
  }
  for (int b = 0; b < model.body_count(); ++b) {
    if (!carries_mass[b] && model.bodies[b].nv > 0) {
      fail("body '" + model.bodies[b].name + "'", "is massless, has a moving joint and no descendant with mass");
    }
  }
}

}  // namespace partrace
