#pragma once
/// \file
/// `load_model(path)`: reads an MJCF file (and what it includes) into a `ModelDescription`,
/// compiling it as MuJoCo's compiler does: compiler settings, default classes with nesting and
/// childclass, body frames in all of MJCF's orientation forms, inertias from `inertial` or from
/// the geoms, joints, geoms with fromto, sites, actuators, contact exclusions and pairs, keyframes.
/// Physics partrace does not model is refused with a LoadError naming file, line and element.

#include <partrace/mjcf/detail/attributes.hpp>
#include <partrace/mjcf/detail/mesh_asset.hpp>
#include <partrace/mjcf/geom_inertia.hpp>
#include <partrace/mjcf/model_description.hpp>
#include <partrace/mjcf/orientation.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace partrace::mjcf {

namespace detail {

/// The <compiler> settings the loader uses (MuJoCo 2.2.2's defaults).
struct CompilerSettings {
  bool degrees = true;                 ///< angle="degree"
  std::string euler_sequence = "xyz";  ///< eulerseq
  bool autolimits = false;             ///< autolimits
  std::string inertia_from_geom = "auto";  ///< inertiafromgeom: auto, true, false
  int inertia_group_low = 0;           ///< inertiagrouprange
  int inertia_group_high = 5;
  double bound_mass = 0.0;             ///< boundmass (kg)
  double bound_inertia = 0.0;          ///< boundinertia (kg m^2)
  bool balance_inertia = false;        ///< balanceinertia
  std::string mesh_directory;          ///< meshdir (or assetdir), relative to the model file's folder unless absolute
  bool exact_mesh_inertia = false;     ///< exactmeshinertia: signed pyramid volumes for a mesh's mass properties
};

/// Reads one file into a ModelDescription; used once per load.
class Loader {
 public:
  ModelDescription load(const std::string& path) {
    model_.file = path;
    const Element& root = source_.open_main(path);
    if (const char* name = root.Attribute("model")) model_.model_name = name;
    const std::vector<const Element*> sections = source_.children(root);
    auto each = [&](std::string_view tag, auto&& read) {
      for (const Element* section : sections) {
        if (tag == section->Name()) read(*section);
      }
    };
    static const std::set<std::string_view> known{"compiler", "option", "size", "visual", "statistic", "default", "custom",
                                                  "asset", "worldbody", "contact", "equality", "tendon", "actuator",
                                                  "sensor", "keyframe", "extension", "deformable"};
    for (const Element* section : sections) {
      if (known.count(section->Name()) == 0) fail(*section, "is not an MJCF section partrace knows");
    }
    each("compiler", [&](const Element& e) { read_compiler(e); });
    each("option", [&](const Element& e) { read_option(e); });
    for (std::string_view ignored : {"size", "visual", "statistic", "custom", "sensor"}) {
      each(ignored, [&](const Element& e) { model_.report.ignored_elements[e.Name()] += 1; });
    }
    classes_["main"] = DefaultClass{};
    each("default", [&](const Element& e) { read_default(e, "main", true); });
    each("asset", [&](const Element& e) { read_asset(e); });
    for (std::string_view refused : {"equality", "tendon", "extension", "deformable"}) {
      each(refused, [&](const Element& e) {
        if (e.FirstChildElement() != nullptr) {
          fail(*e.FirstChildElement(), std::string("(") + e.Name() +
                                           ") is physics partrace does not simulate; supported: trees of free, hinge and slide "
                                           "joints with rigid contact");
        }
      });
    }
    BodyDescription world;
    world.name = "world";
    model_.bodies.push_back(world);
    each("worldbody", [&](const Element& e) { read_body_contents(e, 0, "main"); });
    // MuJoCo lists geoms and sites body by body; a second worldbody section adds world geoms
    // after other bodies' ones in reading order.
    std::stable_sort(model_.geoms.begin(), model_.geoms.end(), [](const GeomDescription& a, const GeomDescription& b) { return a.body < b.body; });
    std::stable_sort(model_.sites.begin(), model_.sites.end(), [](const SiteDescription& a, const SiteDescription& b) { return a.body < b.body; });
    each("contact", [&](const Element& e) { read_contact(e); });
    each("actuator", [&](const Element& e) { read_actuators(e); });
    each("keyframe", [&](const Element& e) { read_keyframes(e); });
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const Element& element, const std::string& problem) const {
    throw LoadError(source_.where(element), describe(element), problem);
  }

  Attributes attributes(const Element& element, const std::string& class_name) {
    return Attributes(element, source_, &classes_.at(class_name), model_.report);
  }

  // The class an element takes: its own `class`, else the inherited childclass.
  std::string class_of(const Element& element, const std::string& inherited) const {
    const char* own = element.Attribute("class");
    if (own == nullptr) return inherited;
    if (classes_.count(own) == 0) fail(element, std::string("names the default class '") + own + "', which is not defined");
    return own;
  }

  double angle(double value) const { return compiler_.degrees ? value * M_PI / 180.0 : value; }

  void read_compiler(const Element& element) {
    Attributes a(element, source_, nullptr, model_.report);
    compiler_.degrees = a.keyword("angle", {"degree", "radian"}, compiler_.degrees ? "degree" : "radian") == "degree";
    if (const auto sequence = a.text("eulerseq")) {
      try {
        quaternion_from_euler(Vector3::Zero(), *sequence);
      } catch (const std::invalid_argument& error) {
        a.fail(error.what());
      }
      compiler_.euler_sequence = *sequence;
    }
    compiler_.autolimits = a.keyword("autolimits", {"true", "false"}, compiler_.autolimits ? "true" : "false") == "true";
    compiler_.inertia_from_geom = a.keyword("inertiafromgeom", {"auto", "true", "false"}, compiler_.inertia_from_geom);
    if (const auto range = a.numbers("inertiagrouprange", 2, 2)) {
      compiler_.inertia_group_low = static_cast<int>((*range)[0]);
      compiler_.inertia_group_high = static_cast<int>((*range)[1]);
    }
    compiler_.bound_mass = a.number("boundmass", compiler_.bound_mass);
    compiler_.bound_inertia = a.number("boundinertia", compiler_.bound_inertia);
    compiler_.balance_inertia = a.keyword("balanceinertia", {"true", "false"}, "false") == "true";
    if (a.keyword("coordinate", {"local", "global"}, "local") == "global") {
      a.fail("coordinate=\"global\" is not supported (MuJoCo 2.3 removed it too); write local coordinates");
    }
    if (a.number("settotalmass", -1.0) > 0.0) a.fail("settotalmass is not supported; give the masses themselves");
    compiler_.mesh_directory = a.text("meshdir").value_or(a.text("assetdir").value_or(compiler_.mesh_directory));
    compiler_.exact_mesh_inertia = a.keyword("exactmeshinertia", {"true", "false"}, compiler_.exact_mesh_inertia ? "true" : "false") == "true";
    if (a.keyword("strippath", {"true", "false"}, "false") == "true") a.fail("strippath=\"true\" is not supported; give the mesh files' paths");
    if (a.keyword("fitaabb", {"true", "false"}, "false") == "true") a.fail("fitaabb=\"true\" is not supported: geoms fitted to meshes are not supported");
    a.finish({"texturedir", "discardvisual", "convexhull", "usethread", "lengthrange"});
  }

  void read_option(const Element& element) {
    Attributes a(element, source_, nullptr, model_.report);
    model_.timestep = a.number("timestep", model_.timestep);
    if (!(model_.timestep > 0.0)) a.fail("timestep must be positive, got " + std::to_string(model_.timestep));
    model_.gravity = a.vector3("gravity", model_.gravity);
    a.require_value("density", 0.0, "fluid forces are not modelled");
    a.require_value("viscosity", 0.0, "fluid forces are not modelled");
    a.finish({"integrator", "collision", "cone", "jacobian", "solver", "iterations", "tolerance", "noslip_iterations",
              "mpr_iterations", "noslip_tolerance", "mpr_tolerance", "impratio", "wind", "magnetic", "o_margin", "o_solref",
              "o_solimp", "apirate"});
    for (const Element* child : source_.children(element)) {
      if (std::string_view(child->Name()) != "flag") fail(*child, "is not an option child partrace knows");
      Attributes flags(*child, source_, nullptr, model_.report);
      if (flags.keyword("filterparent", {"enable", "disable"}, "enable") == "disable") {
        flags.fail("filterparent=\"disable\" is not supported: partrace never collides a body with its parent");
      }
      model_.report.ignored_elements["option/flag"] += 1;
      for (const tinyxml2::XMLAttribute* flag = child->FirstAttribute(); flag != nullptr; flag = flag->Next()) {
        if (std::string_view(flag->Name()) != "filterparent") model_.report.ignored_attributes[std::string("flag.") + flag->Name()] += 1;
      }
    }
  }

  void read_default(const Element& element, const std::string& parent, bool top_level) {
    std::string name = parent;
    if (const char* own = element.Attribute("class")) {
      name = own;
    } else if (!top_level) {
      fail(element, "a nested default needs a class attribute");
    }
    if (name != parent) {
      if (classes_.count(name) > 0) fail(element, "defines the class '" + name + "' twice");
      classes_[name] = classes_.at(parent);
    }
    for (const Element* child : source_.children(element)) {
      if (std::string_view(child->Name()) == "default") {
        read_default(*child, name, false);
        continue;
      }
      auto& values = classes_[name].values[default_kind(child->Name())];
      for (const tinyxml2::XMLAttribute* attribute = child->FirstAttribute(); attribute != nullptr; attribute = attribute->Next()) {
        if (std::string_view(attribute->Name()) == "class" || std::string_view(attribute->Name()) == "name") {
          fail(*child, std::string("a default may not set ") + attribute->Name());
        }
        values[attribute->Name()] = attribute->Value();
      }
    }
  }

  void read_asset(const Element& element) {
    for (const Element* child : source_.children(element)) {
      const std::string_view tag = child->Name();
      if (tag == "texture" || tag == "material") {
        model_.report.ignored_elements[std::string(tag)] += 1;
      } else if (tag == "mesh") {
        read_mesh(*child);
      } else if (tag == "hfield" || tag == "skin") {
        fail(*child, "is not supported: partrace's MJCF loader collides primitive geoms (plane, sphere, capsule, cylinder, "
                     "box, ellipsoid) and meshes as their convex hulls");
      } else {
        fail(*child, "is not an asset partrace knows");
      }
    }
  }

  // An asset/mesh, compiled as MuJoCo does (detail/mesh_asset.hpp); names are unique.
  void read_mesh(const Element& element) {
    const std::string class_name = class_of(element, "main");
    Attributes a = attributes(element, class_name);
    MeshAssetSettings settings{source_.directory(), compiler_.mesh_directory, 1000.0, compiler_.exact_mesh_inertia};
    // MuJoCo compiles a mesh with the geom density of the mesh's own default class.
    const auto& values = classes_.at(class_name).values;
    if (const auto geom = values.find("geom"); geom != values.end()) {
      if (const auto density = geom->second.find("density"); density != geom->second.end()) {
        const auto parsed = parse_numbers(density->second);
        if (!parsed || parsed->size() != 1) a.fail("the class '" + class_name + "' has a geom density that is not one number: '" + density->second + "'");
        settings.density = (*parsed)[0];
      }
    }
    MeshDescription mesh = read_mesh_asset(a, settings);
    if (std::any_of(model_.meshes.begin(), model_.meshes.end(), [&](const MeshDescription& m) { return m.name == mesh.name; })) {
      a.fail("a mesh named '" + mesh.name + "' is already defined");
    }
    model_.meshes.push_back(std::move(mesh));
  }

  // Reads the orientation of an element written in any one of MJCF's forms (identity if none).
  Quaternion orientation(Attributes& a) {
    int given = 0;
    for (const char* form : {"quat", "axisangle", "euler", "xyaxes", "zaxis"}) given += a.has(form) ? 1 : 0;
    if (given > 1) a.fail("has more than one of quat, axisangle, euler, xyaxes, zaxis");
    try {
      if (const auto q = a.numbers("quat", 4, 4)) {
        const Quaternion quaternion((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
        if (!(quaternion.norm() > 1e-14)) a.fail("quat is zero");
        return quaternion.normalized();
      }
      if (const auto v = a.numbers("axisangle", 4, 4)) return quaternion_from_axis_angle({(*v)[0], (*v)[1], (*v)[2]}, angle((*v)[3]));
      if (const auto v = a.numbers("euler", 3, 3)) {
        return quaternion_from_euler(Vector3(angle((*v)[0]), angle((*v)[1]), angle((*v)[2])), compiler_.euler_sequence);
      }
      if (const auto v = a.numbers("xyaxes", 6, 6)) return quaternion_from_xy_axes({(*v)[0], (*v)[1], (*v)[2]}, {(*v)[3], (*v)[4], (*v)[5]});
      if (const auto v = a.numbers("zaxis", 3, 3)) return quaternion_from_z_axis({(*v)[0], (*v)[1], (*v)[2]});
    } catch (const std::invalid_argument& error) {
      a.fail(error.what());
    }
    return Quaternion::Identity();
  }

  Transform frame(Attributes& a) {
    const Vector3 position = a.vector3("pos", Vector3::Zero());
    return {orientation(a).toRotationMatrix(), position};
  }

  std::string unique_name(std::string name, const std::string& fallback, std::set<std::string>& taken) {
    if (name.empty()) name = fallback;
    const std::string base = name;
    for (int k = 2; !taken.insert(name).second; ++k) name = base + "_" + std::to_string(k);
    return name;
  }

  void read_body_contents(const Element& element, int body, const std::string& child_class) {
    std::vector<const Element*> children = source_.children(element);
    bool explicit_inertial = false;
    SpatialInertia inertial;
    std::vector<int> own_geoms;
    for (const Element* child : children) {
      const std::string_view tag = child->Name();
      if (tag == "inertial") {
        if (body == 0) fail(*child, "the world body cannot have an inertial");
        if (explicit_inertial) fail(*child, "is the body's second inertial");
        explicit_inertial = true;
        inertial = read_inertial(*child);
      } else if (tag == "joint" || tag == "freejoint") {
        if (body == 0) fail(*child, "the world body cannot have joints");
        read_joint(*child, body, child_class);
      } else if (tag == "geom") {
        own_geoms.push_back(read_geom(*child, body, child_class));
      } else if (tag == "site") {
        read_site(*child, body, child_class);
      } else if (tag == "camera" || tag == "light") {
        model_.report.ignored_elements[std::string(tag)] += 1;
      } else if (tag == "body") {
        continue;
      } else if (tag == "composite" || tag == "flexcomp" || tag == "replicate" || tag == "frame" || tag == "attach") {
        fail(*child, "is not supported: partrace simulates rigid trees (bodies, joints, primitive geoms)");
      } else {
        fail(*child, "is not a body child partrace knows");
      }
    }
    if (body > 0) set_body_inertia(element, body, explicit_inertial, inertial, own_geoms);
    for (const Element* child : children) {
      if (std::string_view(child->Name()) == "body") read_body(*child, body, child_class);
    }
  }

  void read_body(const Element& element, int parent, const std::string& inherited_class) {
    std::string child_class = inherited_class;
    if (const char* own = element.Attribute("childclass")) {
      if (classes_.count(own) == 0) fail(element, std::string("names the childclass '") + own + "', which is not defined");
      child_class = own;
    }
    Attributes a(element, source_, nullptr, model_.report);
    BodyDescription body;
    body.parent = parent;
    body.where = a.where();
    body.name = unique_name(a.text("name").value_or(""), "body" + std::to_string(model_.bodies.size()), body_names_);
    body.pose = frame(a);
    if (a.keyword("mocap", {"true", "false"}, "false") == "true") a.fail("mocap bodies are not supported");
    a.finish();
    const int index = static_cast<int>(model_.bodies.size());
    model_.bodies.push_back(std::move(body));
    read_body_contents(element, index, child_class);
  }

  SpatialInertia read_inertial(const Element& element) {
    Attributes a(element, source_, nullptr, model_.report);
    const Transform pose = frame(a);
    const auto mass = a.numbers("mass", 1, 1);
    if (!mass) a.fail("needs a mass");
    Matrix3 inertia;
    if (const auto full = a.numbers("fullinertia", 6, 6)) {
      if (a.has("diaginertia")) a.fail("has both diaginertia and fullinertia");
      const auto& f = *full;
      inertia << f[0], f[3], f[4], f[3], f[1], f[5], f[4], f[5], f[2];
      inertia = mujoco_principal_inertia(inertia).matrix();
    } else if (const auto diagonal = a.numbers("diaginertia", 3, 3)) {
      inertia = pose.rotation * Vector3((*diagonal)[0], (*diagonal)[1], (*diagonal)[2]).asDiagonal() * pose.rotation.transpose();
    } else {
      a.fail("needs diaginertia or fullinertia");
    }
    a.finish();
    if ((*mass)[0] < 0.0) a.fail("mass must not be negative, got " + std::to_string((*mass)[0]));
    if ((*mass)[0] == 0.0) return {};
    return {(*mass)[0], pose.translation, inertia};
  }

  void set_body_inertia(const Element& element, int body, bool explicit_inertial, const SpatialInertia& inertial,
                        const std::vector<int>& own_geoms) {
    const bool from_geoms = compiler_.inertia_from_geom == "true" || (compiler_.inertia_from_geom == "auto" && !explicit_inertial);
    SpatialInertia inertia = inertial;
    if (from_geoms) {
      inertia = SpatialInertia{};
      int counted = 0;
      for (const int g : own_geoms) {
        const GeomDescription& geom = model_.geoms[g];
        if (geom.group >= compiler_.inertia_group_low && geom.group <= compiler_.inertia_group_high) {
          inertia += geom_inertia_in_body(geom);
          ++counted;
        }
      }
      // One geom's frame is its inertial frame; several are diagonalized, as MuJoCo does.
      if (counted > 1 && inertia.mass() > 0.0) {
        inertia = SpatialInertia(inertia.mass(), inertia.com(), mujoco_principal_inertia(inertia.inertia_about_com()).matrix());
      }
    } else if (compiler_.inertia_from_geom == "false" && !explicit_inertial) {
      inertia = SpatialInertia{};
    }
    model_.bodies[body].inertia = bounded(element, inertia);
  }

  // Applies boundmass, boundinertia and balanceinertia to the principal moments, as MuJoCo does.
  SpatialInertia bounded(const Element& element, const SpatialInertia& inertia) const {
    const bool bounds = compiler_.bound_mass > 0.0 || compiler_.bound_inertia > 0.0;
    if (inertia.mass() == 0.0 && !bounds) return inertia;
    const double mass = std::max(inertia.mass(), compiler_.bound_mass);
    const Vector3 com = inertia.mass() > 0.0 ? inertia.com() : Vector3::Zero();
    const Matrix3 about_com = inertia.mass() > 0.0 ? inertia.inertia_about_com() : Matrix3::Zero();
    PrincipalInertia principal = mujoco_principal_inertia(about_com);
    Vector3& moments = principal.moments;
    moments = moments.cwiseMax(compiler_.bound_inertia);
    const bool triangle = moments(0) + moments(1) >= moments(2) && moments(0) + moments(2) >= moments(1) && moments(1) + moments(2) >= moments(0);
    if (!triangle) {
      if (!compiler_.balance_inertia) fail(element, "inertia must satisfy A + B >= C; use balanceinertia to fix");
      moments.setConstant(moments.sum() / 3.0);
    }
    if (!bounds && triangle) return inertia;
    return {mass, com, principal.matrix()};
  }

  void read_joint(const Element& element, int body, const std::string& child_class) {
    const bool free_shortcut = std::string_view(element.Name()) == "freejoint";
    Attributes a = free_shortcut ? Attributes(element, source_, nullptr, model_.report) : attributes(element, class_of(element, child_class));
    JointDescription joint;
    joint.body = body;
    joint.where = a.where();
    joint.qpos_index = model_.nq();
    joint.dof_index = model_.nv();
    const std::string type = free_shortcut ? "free" : a.keyword("type", {"free", "ball", "slide", "hinge"}, "hinge");
    joint.kind = type == "free" ? JointKind::free : type == "ball" ? JointKind::ball : type == "slide" ? JointKind::slide : JointKind::hinge;
    const int joint_number = static_cast<int>(std::count_if(model_.joints.begin(), model_.joints.end(), [&](const JointDescription& j) { return j.body == body; }));
    joint.name = unique_name(a.text("name").value_or(""), model_.bodies[body].name + "_joint" + std::to_string(joint_number), joint_names_);
    if (joint.kind == JointKind::free) {
      if (joint_number > 0) a.fail("a free joint must be its body's only joint");
      if (model_.bodies[body].parent != 0) a.fail("a free joint is supported only on a child of the world body");
      a.finish({"group"});
      model_.joints.push_back(std::move(joint));
      return;
    }
    if (joint_number > 0 && model_.joints.back().kind == JointKind::free) a.fail("a free joint must be its body's only joint");
    joint.position = a.vector3("pos", Vector3::Zero());
    const Vector3 axis = a.vector3("axis", Vector3::UnitZ());
    if (!(axis.norm() >= 1e-14)) a.fail("axis is zero");
    joint.axis = axis.normalized();
    const bool hinge = joint.kind == JointKind::hinge;
    const auto range = a.numbers("range", 2, 2);
    const bool has_range = range && !((*range)[0] == 0.0 && (*range)[1] == 0.0);
    const int limited = a.tristate("limited", 2);
    if (limited == 2 && has_range && !compiler_.autolimits) {
      a.fail("has range but not limited; set compiler autolimits=\"true\", give limited, or remove range");
    }
    joint.limited = limited == 2 ? has_range : limited == 1;
    if (joint.limited && joint.kind == JointKind::ball) {
      a.fail("a ball joint's range is a cone limit on its rotation angle, which partrace does not model; remove range and limited");
    }
    if (joint.limited) {
      const double lower = range ? (*range)[0] : 0.0;
      const double upper = range ? (*range)[1] : 0.0;
      if (!(lower < upper)) a.fail("range[0] must be smaller than range[1]");
      joint.lower = hinge ? angle(lower) : lower;
      joint.upper = hinge ? angle(upper) : upper;
    }
    joint.damping = a.number("damping", 0.0);
    joint.stiffness = a.number("stiffness", 0.0);
    joint.armature = a.number("armature", 0.0);
    const double reference = a.number("springref", 0.0);
    joint.spring_reference = hinge ? angle(reference) : reference;
    if (joint.damping < 0.0 || joint.stiffness < 0.0 || joint.armature < 0.0) a.fail("damping, stiffness and armature must not be negative");
    if (joint.kind == JointKind::ball && joint.stiffness != 0.0) a.fail("a ball joint's spring is not supported; give damping and armature only");
    a.require_value("frictionloss", 0.0, "partrace does not model dry (Coulomb) joint friction; its joints have viscous damping only (give damping, or frictionloss=\"0\")");
    a.require_value("ref", 0.0, "partrace measures joints from the body's file pose");
    a.require_value("springdamper", 0.0, "give stiffness and damping instead");
    a.finish();
    model_.joints.push_back(std::move(joint));
  }

  int read_geom(const Element& element, int body, const std::string& child_class) {
    Attributes a = attributes(element, class_of(element, child_class));
    GeomDescription geom;
    geom.body = body;
    geom.where = a.where();
    const std::string type = a.keyword("type", {"plane", "hfield", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh", "sdf"}, "sphere");
    if (type == "hfield" || type == "sdf") {
      a.fail("type=\"" + type + "\" is not supported: use plane, sphere, capsule, cylinder, box, ellipsoid or mesh");
    }
    geom.kind = type == "plane" ? GeomKind::plane : type == "capsule" ? GeomKind::capsule : type == "cylinder" ? GeomKind::cylinder
              : type == "box" ? GeomKind::box : type == "ellipsoid" ? GeomKind::ellipsoid : type == "mesh" ? GeomKind::mesh : GeomKind::sphere;
    const auto mesh_name = a.text("mesh");
    if (mesh_name && geom.kind != GeomKind::mesh) a.fail("a " + type + " fitted to mesh '" + *mesh_name + "' is not supported; use type=\"mesh\"");
    if (geom.kind == GeomKind::mesh) {
      if (!mesh_name) a.fail("a mesh geom needs a mesh attribute");
      geom.mesh = index_or_fail(a, [&] { return model_.mesh_index(*mesh_name); });
      if (a.has("fromto")) a.fail("fromto cannot be used with a mesh geom");
      if (a.keyword("shellinertia", {"true", "false"}, "false") == "true") a.fail("shellinertia=\"true\" is not supported");
    }
    const int geom_number = static_cast<int>(std::count_if(model_.geoms.begin(), model_.geoms.end(), [&](const GeomDescription& g) { return g.body == body; }));
    geom.name = unique_name(a.text("name").value_or(""), model_.bodies[body].name + "_geom" + std::to_string(geom_number), geom_names_);
    if (geom.kind == GeomKind::plane && body != 0) a.fail("a plane must be in the world body");
    const auto size = a.numbers("size", 1, 3);
    Vector3 sizes = Vector3::Zero();
    // MuJoCo reads a geom's own size over its class's: components it does not give keep the class's.
    const auto& class_values = classes_.at(class_of(element, child_class)).values;
    if (const auto geom_defaults = class_values.find("geom"); geom_defaults != class_values.end() && element.Attribute("size") != nullptr) {
      if (const auto class_size = geom_defaults->second.find("size"); class_size != geom_defaults->second.end()) {
        if (const auto numbers = parse_numbers(class_size->second)) {
          for (std::size_t i = 0; i < std::min<std::size_t>(numbers->size(), 3); ++i) sizes(static_cast<int>(i)) = (*numbers)[i];
        }
      }
    }
    if (size) {
      for (std::size_t i = 0; i < size->size(); ++i) sizes(static_cast<int>(i)) = (*size)[i];
    }
    if (const auto fromto = a.numbers("fromto", 6, 6)) {
      if (geom.kind == GeomKind::sphere || geom.kind == GeomKind::plane) a.fail("fromto needs a capsule, cylinder, box or ellipsoid");
      if (a.has("pos")) a.fail("has both pos and fromto");
      const Vector3 from((*fromto)[0], (*fromto)[1], (*fromto)[2]);
      const Vector3 to((*fromto)[3], (*fromto)[4], (*fromto)[5]);
      const Vector3 direction = from - to;
      const double half_length = direction.norm() / 2.0;
      if (half_length < 1e-14) a.fail("fromto points are too close");
      if (geom.kind == GeomKind::box || geom.kind == GeomKind::ellipsoid) {
        sizes(2) = half_length;
        sizes(1) = sizes(0);
      } else {
        sizes(1) = half_length;
      }
      geom.pose = {quaternion_from_z_axis(direction).toRotationMatrix(), (from + to) / 2.0};
      for (const char* form : {"quat", "axisangle", "euler", "xyaxes", "zaxis"}) {
        if (element.Attribute(form) != nullptr) a.fail(std::string("has both fromto and ") + form);
      }
    } else {
      geom.pose = frame(a);
    }
    if (geom.kind == GeomKind::mesh) {
      // MuJoCo places the mesh frame (centroid, principal axes) in the geom's frame; the geom is that frame.
      const MeshProperties& mesh = *model_.meshes[geom.mesh].properties;
      geom.pose = geom.pose * Transform{mesh.orientation.toRotationMatrix(), mesh.position};
      sizes = mesh.half_extents;
      geom.inertia_box = mesh.inertia_box;
    }
    geom.size = sizes;
    const int needed = geom.kind == GeomKind::sphere ? 1 : geom.kind == GeomKind::capsule || geom.kind == GeomKind::cylinder ? 2
                     : geom.kind == GeomKind::plane || geom.kind == GeomKind::mesh ? 0 : 3;
    for (int i = 0; i < needed; ++i) {
      if (!(sizes(i) > 0.0)) a.fail("size[" + std::to_string(i) + "] must be positive for a " + type + ", got " + std::to_string(sizes(i)));
    }
    const auto friction = a.numbers("friction", 1, 3);
    if (friction) {
      for (std::size_t i = 0; i < friction->size(); ++i) geom.friction[i] = (*friction)[i];
    }
    if (geom.friction[0] < 0.0) a.fail("friction must not be negative");
    geom.condim = a.integer("condim", 3);
    if (geom.condim != 1 && geom.condim != 3 && geom.condim != 4 && geom.condim != 6) a.fail("condim must be 1, 3, 4 or 6");
    if (geom.condim > 3) model_.report.approximations["geom condim " + std::to_string(geom.condim) + " as 3 (no torsional or rolling friction)"] += 1;
    geom.contype = a.integer("contype", 1);
    geom.conaffinity = a.integer("conaffinity", 1);
    geom.group = a.integer("group", 0);
    const double density = a.number("density", 1000.0);
    const auto mass = a.numbers("mass", 1, 1);
    if (density < 0.0 || (mass && (*mass)[0] < 0.0)) a.fail("mass and density must not be negative");
    if (body != 0) geom.mass = mass ? (*mass)[0] : density * volume_of(geom);
    a.require_value("priority", 0.0, "pair properties follow MuJoCo's rule for equal priorities");
    a.require_value("fluidshape", 0.0, "fluid forces are not modelled");
    a.finish({"fitscale", "shellinertia"});
    model_.geoms.push_back(std::move(geom));
    return static_cast<int>(model_.geoms.size()) - 1;
  }

  // A geom's volume as MuJoCo's compiler takes it (for a mesh: its inertia box's, unless exactmeshinertia).
  double volume_of(const GeomDescription& geom) const {
    if (geom.kind != GeomKind::mesh) return geom_volume(geom.kind, geom.size);
    if (compiler_.exact_mesh_inertia) return model_.meshes[geom.mesh].properties->volume;
    return geom.inertia_box(0) * geom.inertia_box(1) * geom.inertia_box(2) * 8;
  }

  void read_site(const Element& element, int body, const std::string& child_class) {
    Attributes a = attributes(element, class_of(element, child_class));
    SiteDescription site;
    site.body = body;
    site.name = unique_name(a.text("name").value_or(""), model_.bodies[body].name + "_site" + std::to_string(model_.sites.size()), site_names_);
    if (a.has("fromto")) a.fail("fromto sites are not supported; give pos and an orientation");
    site.pose = frame(a);
    a.finish({"type", "size"});
    model_.sites.push_back(std::move(site));
  }

  void read_contact(const Element& element) {
    for (const Element* child : source_.children(element)) {
      const std::string_view tag = child->Name();
      if (tag == "exclude") {
        Attributes a(*child, source_, nullptr, model_.report);
        const auto body1 = a.text("body1");
        const auto body2 = a.text("body2");
        if (!body1 || !body2) a.fail("needs body1 and body2");
        model_.excluded_bodies.push_back({index_or_fail(a, [&] { return model_.body_index(*body1); }),
                                          index_or_fail(a, [&] { return model_.body_index(*body2); })});
        a.finish();
      } else if (tag == "pair") {
        Attributes a = attributes(*child, class_of(*child, "main"));
        const auto geom1 = a.text("geom1");
        const auto geom2 = a.text("geom2");
        if (!geom1 || !geom2) a.fail("needs geom1 and geom2");
        ContactPairDescription pair;
        pair.geom_a = index_or_fail(a, [&] { return model_.geom_index(*geom1); });
        pair.geom_b = index_or_fail(a, [&] { return model_.geom_index(*geom2); });
        const GeomDescription& ga = model_.geoms[pair.geom_a];
        const GeomDescription& gb = model_.geoms[pair.geom_b];
        pair.condim = a.integer("condim", std::max(ga.condim, gb.condim));
        const auto friction = a.numbers("friction", 1, 5);
        pair.friction = friction ? (*friction)[0] : std::max(ga.friction[0], gb.friction[0]);
        a.finish();
        model_.contact_pairs.push_back(pair);
      } else {
        fail(*child, "is not a contact child partrace knows");
      }
    }
  }

  template <typename Lookup>
  static int index_or_fail(Attributes& a, Lookup lookup) {
    try {
      return lookup();
    } catch (const std::invalid_argument& error) {
      a.fail(error.what());
    }
  }

  void read_actuators(const Element& element) {
    for (const Element* child : source_.children(element)) {
      const std::string tag = child->Name();
      if (tag != "motor" && tag != "position" && tag != "velocity") {
        fail(*child, "is not supported: partrace applies motor, position and velocity actuators on joints");
      }
      Attributes a = attributes(*child, class_of(*child, "main"));
      ActuatorDescription actuator;
      actuator.where = a.where();
      actuator.kind = tag == "motor" ? ActuatorKind::motor : tag == "position" ? ActuatorKind::position : ActuatorKind::velocity;
      const auto joint = a.text("joint");
      for (const char* other : {"tendon", "site", "body", "jointinparent", "cranksite", "refsite"}) {
        if (a.has(other)) a.fail(std::string("transmission '") + other + "' is not supported; act on a joint");
      }
      if (!joint) a.fail("needs a joint");
      actuator.joint = index_or_fail(a, [&] { return model_.joint_index(*joint); });
      if (model_.joints[actuator.joint].kind == JointKind::free || model_.joints[actuator.joint].kind == JointKind::ball) {
        a.fail("actuators on free and ball joints are not supported");
      }
      actuator.name = unique_name(a.text("name").value_or(""), "actuator" + std::to_string(model_.actuators.size()), actuator_names_);
      const auto gear = a.numbers("gear", 1, 6);
      if (gear) {
        actuator.gear = (*gear)[0];
        for (std::size_t i = 1; i < gear->size(); ++i) {
          if ((*gear)[i] != 0.0) a.fail("gear beyond its first component has no meaning for a hinge or slide joint");
        }
      }
      read_range(a, "ctrl", actuator.ctrl_limited, actuator.ctrl_lower, actuator.ctrl_upper);
      read_range(a, "force", actuator.force_limited, actuator.force_lower, actuator.force_upper);
      if (actuator.kind == ActuatorKind::position) actuator.kp = a.number("kp", 1.0);
      if (actuator.kind == ActuatorKind::velocity) actuator.kv = a.number("kv", 1.0);
      if (a.has("dyntype") || a.has("gaintype") || a.has("biastype")) a.fail("general actuator dynamics are not supported");
      a.finish({"kp", "kv", "ctrlrange", "forcerange", "ctrllimited", "forcelimited", "group", "actlimited", "actrange", "lengthrange",
                "dynprm", "gainprm", "biasprm", "actearly"});
      model_.actuators.push_back(std::move(actuator));
    }
  }

  void read_range(Attributes& a, const std::string& prefix, bool& limited, double& lower, double& upper) {
    const auto range = a.numbers(prefix + "range", 2, 2);
    const bool has_range = range && !((*range)[0] == 0.0 && (*range)[1] == 0.0);
    const int flag = a.tristate(prefix + "limited", 2);
    if (flag == 2 && has_range && !compiler_.autolimits) {
      a.fail("has " + prefix + "range but not " + prefix + "limited; set compiler autolimits=\"true\", give " + prefix +
             "limited, or remove " + prefix + "range");
    }
    limited = flag == 2 ? has_range : flag == 1;
    if (limited) {
      lower = range ? (*range)[0] : 0.0;
      upper = range ? (*range)[1] : 0.0;
      if (!(lower < upper)) a.fail(prefix + "range[0] must be smaller than " + prefix + "range[1]");
    }
  }

  void read_keyframes(const Element& element) {
    for (const Element* child : source_.children(element)) {
      if (std::string_view(child->Name()) != "key") fail(*child, "is not a keyframe child partrace knows");
      Attributes a(*child, source_, nullptr, model_.report);
      KeyframeDescription key;
      key.name = a.text("name").value_or("key" + std::to_string(model_.keyframes.size()));
      key.time = a.number("time", 0.0);
      auto vector = [&](const char* attribute, int size, const Eigen::VectorXd& fallback) -> Eigen::VectorXd {
        const auto values = a.numbers(attribute, 0, 100000);
        if (!values) return fallback;
        if (static_cast<int>(values->size()) != size) {
          a.fail(std::string(attribute) + " has " + std::to_string(values->size()) + " numbers, the model needs " + std::to_string(size));
        }
        return Eigen::Map<const Eigen::VectorXd>(values->data(), size);
      };
      key.qpos = vector("qpos", model_.nq(), model_.default_qpos());
      key.qvel = vector("qvel", model_.nv(), Eigen::VectorXd::Zero(model_.nv()));
      key.ctrl = vector("ctrl", model_.nu(), Eigen::VectorXd::Zero(model_.nu()));
      if (a.has("act") || a.has("mpos") || a.has("mquat")) a.fail("act, mpos and mquat have nothing to set in partrace");
      a.finish();
      model_.keyframes.push_back(std::move(key));
    }
  }

  XmlSource source_;
  ModelDescription model_;
  CompilerSettings compiler_;
  std::map<std::string, DefaultClass> classes_;
  std::set<std::string> body_names_{"world"}, joint_names_, geom_names_, site_names_, actuator_names_;
};

}  // namespace detail

/// Loads the MJCF file at `path` (and the files it includes). Throws LoadError naming file, line
/// and element for malformed XML, invalid values and unsupported physics. Needs tinyxml2.
inline ModelDescription load_model(const std::string& path) { return detail::Loader{}.load(path); }

}  // namespace partrace::mjcf
