#pragma once
/// \file
/// `mjcf::Params`: an imported model's physical quantities, each addressable by a stable name, so
/// that distributions can bind to them at run time (sampling/runtime_fields.hpp).
///
/// Names (units as in the file, angles in radians):
/// - `gravity[0..2]` (m/s^2);
/// - per body with mass: `<body>.mass` (kg), `<body>.com[0..2]` (m, body frame; the rotational
///   inertia about the centre of mass moves with it), `<body>.inertia[0..2]` (kg m^2, the
///   principal moments about the file's principal axes; a triple that breaks the triangle
///   inequality has its smallest moment raised until it holds, so the body stays physical);
/// - per hinge or slide joint: `<joint>.damping`, `.stiffness`, `.armature`, `.springref`, and
///   `.range[0..1]` when limited;
/// - per geom: `<geom>.friction` (sliding) and `<geom>.size[k]` for the sizes its shape uses
///   (collision only: the body inertias stay those of the file);
/// - per actuator: `<actuator>.gear`, and `.kp` (position) or `.kv` (velocity).
/// Kinds never share a suffix, so a body and its geom may have the same name ("torso.mass",
/// "torso.friction").

#include <partrace/mjcf/geom_inertia.hpp>
#include <partrace/mjcf/model_description.hpp>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::mjcf {

/// Where a named value lives in a ModelDescription.
struct ParameterSlot {
  /// The quantity a slot addresses.
  enum class Kind { gravity, body_mass, body_com, body_inertia, joint_damping, joint_stiffness, joint_armature,
                    joint_springref, joint_range, geom_friction, geom_size, actuator_gear, actuator_kp, actuator_kv };
  std::string name;      ///< e.g. "torso.mass"
  Kind kind;             ///< what it is
  int item = 0;          ///< index of the body, joint, geom or actuator
  int component = 0;     ///< vector component, or 0
};

/// An imported model as a particle's parameters: the description (always with every named value
/// written into it, ready for `build_world`) and the named values themselves.
class Params {
 public:
  /// The parameters of `description` at their nominal (file) values.
  explicit Params(ModelDescription description) : description_(std::move(description)) {
    auto slots = std::make_shared<std::vector<ParameterSlot>>();
    auto axes = std::make_shared<std::vector<Matrix3>>(description_.bodies.size(), Matrix3::Identity());
    using Kind = ParameterSlot::Kind;
    auto add = [&](std::string name, Kind kind, int item, int component, double value) {
      slots->push_back({std::move(name), kind, item, component});
      values_.push_back(value);
    };
    for (int k = 0; k < 3; ++k) add("gravity[" + std::to_string(k) + "]", Kind::gravity, 0, k, description_.gravity(k));
    for (int b = 1; b < static_cast<int>(description_.bodies.size()); ++b) {
      const BodyDescription& body = description_.bodies[b];
      if (!(body.inertia.mass() > 0.0)) continue;
      const PrincipalInertia principal = mujoco_principal_inertia(body.inertia.inertia_about_com());
      (*axes)[b] = principal.axes;
      add(body.name + ".mass", Kind::body_mass, b, 0, body.inertia.mass());
      for (int k = 0; k < 3; ++k) add(body.name + ".com[" + std::to_string(k) + "]", Kind::body_com, b, k, body.inertia.com()(k));
      for (int k = 0; k < 3; ++k) add(body.name + ".inertia[" + std::to_string(k) + "]", Kind::body_inertia, b, k, principal.moments(k));
    }
    for (int j = 0; j < static_cast<int>(description_.joints.size()); ++j) {
      const JointDescription& joint = description_.joints[j];
      if (joint.kind == JointKind::free) continue;
      const bool spring = joint.kind != JointKind::ball;  // a ball joint has no spring (and no range)
      add(joint.name + ".damping", Kind::joint_damping, j, 0, joint.damping);
      if (spring) add(joint.name + ".stiffness", Kind::joint_stiffness, j, 0, joint.stiffness);
      add(joint.name + ".armature", Kind::joint_armature, j, 0, joint.armature);
      if (spring) add(joint.name + ".springref", Kind::joint_springref, j, 0, joint.spring_reference);
      if (joint.limited) {
        add(joint.name + ".range[0]", Kind::joint_range, j, 0, joint.lower);
        add(joint.name + ".range[1]", Kind::joint_range, j, 1, joint.upper);
      }
    }
    for (int g = 0; g < static_cast<int>(description_.geoms.size()); ++g) {
      const GeomDescription& geom = description_.geoms[g];
      add(geom.name + ".friction", Kind::geom_friction, g, 0, geom.friction[0]);
      const int sizes = geom.kind == GeomKind::plane || geom.kind == GeomKind::mesh ? 0 : geom.kind == GeomKind::sphere ? 1
                      : geom.kind == GeomKind::capsule || geom.kind == GeomKind::cylinder ? 2 : 3;
      for (int k = 0; k < sizes; ++k) add(geom.name + ".size[" + std::to_string(k) + "]", Kind::geom_size, g, k, geom.size(k));
    }
    for (int a = 0; a < static_cast<int>(description_.actuators.size()); ++a) {
      const ActuatorDescription& actuator = description_.actuators[a];
      add(actuator.name + ".gear", Kind::actuator_gear, a, 0, actuator.gear);
      if (actuator.kind == ActuatorKind::position) add(actuator.name + ".kp", Kind::actuator_kp, a, 0, actuator.kp);
      if (actuator.kind == ActuatorKind::velocity) add(actuator.name + ".kv", Kind::actuator_kv, a, 0, actuator.kv);
    }
    slots_ = std::move(slots);
    principal_axes_ = std::move(axes);
    names_ = std::make_shared<std::vector<std::string>>();
    for (const ParameterSlot& slot : *slots_) names_->push_back(slot.name);
  }

  /// Every name, in a fixed order (gravity, bodies, joints, geoms, actuators).
  const std::vector<std::string>& names() const { return *names_; }
  /// Number of named values.
  std::size_t size() const { return values_.size(); }
  /// The value of name `index`.
  double value(std::size_t index) const { return values_.at(index); }
  /// The value called `name`; throws std::invalid_argument listing the nearest names if none.
  double value(std::string_view name) const { return values_[index_of(name)]; }
  /// Index of `name`; throws std::invalid_argument listing the nearest names if none.
  std::size_t index_of(std::string_view name) const {
    const auto found = std::find(names_->begin(), names_->end(), name);
    if (found == names_->end()) throw std::invalid_argument(unknown_name_message(name, *names_));
    return static_cast<std::size_t>(found - names_->begin());
  }

  /// Sets value `index` and writes it into the description. Throws std::invalid_argument naming
  /// it if the value is not finite or is out of its physical range (negative mass, damping...).
  void set(std::size_t index, double value) {
    const ParameterSlot& slot = slots_->at(index);
    if (!std::isfinite(value)) throw std::invalid_argument("mjcf::Params: " + slot.name + " must be finite, got " + std::to_string(value));
    using Kind = ParameterSlot::Kind;
    const bool non_negative = slot.kind != Kind::gravity && slot.kind != Kind::body_com && slot.kind != Kind::joint_springref &&
                              slot.kind != Kind::joint_range && slot.kind != Kind::actuator_gear;
    if (non_negative && value < 0.0) throw std::invalid_argument("mjcf::Params: " + slot.name + " must be >= 0, got " + std::to_string(value));
    values_[index] = value;
    switch (slot.kind) {
      case Kind::gravity: description_.gravity(slot.component) = value; break;
      case Kind::body_mass:
      case Kind::body_com:
      case Kind::body_inertia: rebuild_body_inertia(slot.item, index); break;
      case Kind::joint_damping: description_.joints[slot.item].damping = value; break;
      case Kind::joint_stiffness: description_.joints[slot.item].stiffness = value; break;
      case Kind::joint_armature: description_.joints[slot.item].armature = value; break;
      case Kind::joint_springref: description_.joints[slot.item].spring_reference = value; break;
      case Kind::joint_range: (slot.component == 0 ? description_.joints[slot.item].lower : description_.joints[slot.item].upper) = value; break;
      case Kind::geom_friction: description_.geoms[slot.item].friction[0] = value; break;
      case Kind::geom_size: description_.geoms[slot.item].size(slot.component) = value; break;
      case Kind::actuator_gear: description_.actuators[slot.item].gear = value; break;
      case Kind::actuator_kp: description_.actuators[slot.item].kp = value; break;
      case Kind::actuator_kv: description_.actuators[slot.item].kv = value; break;
    }
  }

  /// The model with every named value written in: what `build_world` builds.
  const ModelDescription& description() const { return description_; }

 private:
  // The body's mass, com and principal moments are three, one and three consecutive values that
  // start at its mass; the moments are made physical (the walker's rule: keep the axes, raise the
  // smallest moment until the triangle inequality holds, none below 1e-12 kg m^2).
  void rebuild_body_inertia(int body, std::size_t changed) {
    std::size_t first = changed;
    while ((*slots_)[first].kind != ParameterSlot::Kind::body_mass) --first;
    const double mass = values_[first];
    const Vector3 com(values_[first + 1], values_[first + 2], values_[first + 3]);
    Vector3 moments(values_[first + 4], values_[first + 5], values_[first + 6]);
    moments = moments.cwiseMax(1e-12);
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return moments(a) < moments(b); });
    const double slack = 1e-9 * moments.sum();
    if (moments(order[0]) + moments(order[1]) < moments(order[2]) + slack) moments(order[0]) = moments(order[2]) - moments(order[1]) + 2.0 * slack;
    const Matrix3& axes = (*principal_axes_)[body];
    description_.bodies[body].inertia = mass > 0.0 ? SpatialInertia(mass, com, axes * moments.asDiagonal() * axes.transpose()) : SpatialInertia{};
  }

  static std::string unknown_name_message(std::string_view name, const std::vector<std::string>& names) {
    // Edit distance to every name; the five nearest are listed.
    auto distance = [](std::string_view a, std::string_view b) {
      std::vector<std::size_t> row(b.size() + 1);
      for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
      for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
          const std::size_t above = row[j];
          row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
          diagonal = above;
        }
      }
      return row[b.size()];
    };
    std::vector<std::pair<std::size_t, std::string>> ranked;
    for (const std::string& candidate : names) ranked.emplace_back(distance(name, candidate), candidate);
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string message = "mjcf::Params: no parameter named '" + std::string(name) + "'; nearest:";
    for (std::size_t i = 0; i < std::min<std::size_t>(5, ranked.size()); ++i) message += (i == 0 ? " " : ", ") + ranked[i].second;
    return message;
  }

  ModelDescription description_;
  std::vector<double> values_;
  std::shared_ptr<const std::vector<ParameterSlot>> slots_;
  std::shared_ptr<const std::vector<Matrix3>> principal_axes_;
  std::shared_ptr<std::vector<std::string>> names_;
};

}  // namespace partrace::mjcf
