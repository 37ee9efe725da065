// The MJCF loader against MuJoCo 2.2.2's own compiler (mj_loadXML), field by field, on MuJoCo's
// sample models that partrace supports and on the project's benchmark scenes: body masses and
// inertias, body and joint frames at qpos0 and at random configurations, joint and actuator
// properties, which geom pairs may collide, and the smooth dynamics (qacc with contact and limits
// off). Then every refused feature and malformed file of the bad-input table, each with its error.
// The MuJoCo cases skip with a message when MuJoCo is not installed (PARTRACE_WITH_MUJOCO unset).

#include "allocation_counter.hpp"
#include "fixtures/contact_scenes.hpp"

#include <partrace/mjcf.hpp>
#include <partrace/sampling/normal.hpp>
#include <partrace/sampling/runtime_fields.hpp>
#include <partrace/multibody/configuration.hpp>
#include <partrace/multibody/forward_dynamics.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/sim/time_stepper.hpp>

#include <doctest/doctest.h>

#ifdef PARTRACE_WITH_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <iterator>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace test_mjcf {

using namespace partrace;

namespace {

const std::string fixtures = PARTRACE_MJCF_FIXTURES;

std::vector<std::string> project_models() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(PARTRACE_BENCHMARK_MJCF)) {
    if (entry.path().extension() == ".xml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// Writes `text` to a scratch file and returns its path.
std::string scratch_file(const std::string& name, const std::string& text) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "partrace_test_mjcf";
  std::filesystem::create_directories(folder);
  const std::filesystem::path path = folder / name;
  std::ofstream(path) << text;
  return path.string();
}

struct BadInput {
  const char* what;      // the case
  const char* body;      // the model, wrapped in <mujoco> unless it starts with '<?' or has no <mujoco
  const char* expected;  // part of the error message
  int line;              // line the error must name (0: not checked)
};

}  // namespace

TEST_CASE("mjcf: every refused feature and malformed file gets an error naming file, line and element") {
  const BadInput table[] = {
      {"malformed XML", "<mujoco>\n<worldbody>\n<body>\n</worldbody>\n</mujoco>", "malformed", 3},
      {"root is not mujoco", "<robot/>", "the root element must be <mujoco>", 1},
      {"unknown section", "<mujoco>\n<robot/>\n</mujoco>", "robot: is not an MJCF section", 2},
      {"tendon", "<mujoco>\n<tendon>\n<fixed name='t'/>\n</tendon>\n</mujoco>", "fixed 't': (tendon) is physics partrace does not simulate", 3},
      {"equality", "<mujoco>\n<equality>\n<weld name='w' body1='a'/>\n</equality>\n</mujoco>", "(equality) is physics partrace does not simulate", 3},
      {"flex", "<mujoco>\n<deformable>\n<flex name='f'/>\n</deformable>\n</mujoco>", "(deformable) is physics", 3},
      {"composite", "<mujoco><worldbody>\n<body>\n<composite type='grid' count='2 2 1'/>\n</body></worldbody></mujoco>", "composite: is not supported", 3},
      {"ball joint range", "<mujoco><worldbody><body>\n<joint name='hip' type='ball' range='0 30' limited='true'/><geom size='1'/></body></worldbody></mujoco>", "joint 'hip': a ball joint's range is a cone limit", 2},
      {"ball joint spring", "<mujoco><worldbody><body><joint name='hip' type='ball' stiffness='3'/><geom size='1'/></body></worldbody></mujoco>", "a ball joint's spring is not supported", 1},
      {"frictionloss", "<mujoco><worldbody><body><joint name='k' frictionloss='0.1'/><geom size='1'/></body></worldbody></mujoco>", "joint 'k': attribute frictionloss=\"0.1\" is not supported: partrace does not model dry (Coulomb) joint friction", 1},
      {"frictionloss from a class", "<mujoco><default><default class='geared'><joint frictionloss='2'/></default></default>\n<worldbody><body>\n<joint name='k' class='geared'/><geom size='1'/></body></worldbody></mujoco>", "joint 'k': attribute frictionloss=\"2\" is not supported: partrace does not model dry", 3},
      {"joint ref", "<mujoco><worldbody><body><joint name='k' ref='5'/><geom size='1'/></body></worldbody></mujoco>", "ref=\"5\" is not supported", 1},
      {"missing mesh file", "<mujoco>\n<asset>\n<mesh name='m' file='absent.stl'/>\n</asset></mujoco>", "mesh 'm': ", 3},
      {"mesh file type", "<mujoco><asset><mesh name='m' file='m.ply'/></asset></mujoco>", "partrace reads OBJ and STL meshes only", 1},
      {"OBJ index out of range", "<mujoco><asset><mesh name='m' file='bad_index.obj'/></asset></mujoco>", "bad_index.obj:3: vertex index 9 is out of range", 1},
      {"OBJ bad vertex", "<mujoco><asset><mesh name='m' file='bad_vertex.obj'/></asset></mujoco>", "bad_vertex.obj:2: a vertex needs three finite numbers", 1},
      {"OBJ pentagon", "<mujoco><asset><mesh name='m' file='pentagon.obj'/></asset></mujoco>", "pentagon.obj:6: a face has more than four corners", 1},
      {"OBJ orientation", "<mujoco><asset><mesh name='m' file='flipped.obj'/></asset></mujoco>", "faces have inconsistent orientation", 1},
      {"binary STL size", "<mujoco><asset><mesh name='m' file='short.stl'/></asset></mujoco>", "short.stl at byte 80: a binary STL of 90 bytes", 1},
      {"ASCII STL keyword", "<mujoco><asset><mesh name='m' file='bad_ascii.stl'/></asset></mujoco>", "bad_ascii.stl:3: 'vertec' is not an ASCII STL keyword", 1},
      {"flat mesh", "<mujoco><asset><mesh name='m' vertex='0 0 0 1 0 0 0 1 0 1 1 0' face='0 1 2 1 3 2'/></asset></mujoco>", "mesh volume is too small", 1},
      {"mesh geom without mesh", "<mujoco><worldbody><body><geom name='g' type='mesh'/></body></worldbody></mujoco>", "a mesh geom needs a mesh attribute", 1},
      {"unknown mesh", "<mujoco><worldbody><body><geom name='g' type='mesh' mesh='m'/></body></worldbody></mujoco>", "has no mesh named 'm'", 1},
      {"primitive fitted to a mesh", "<mujoco><asset><mesh name='m' vertex='0 0 0 1 0 0 0 1 0 0 0 1' face='0 2 1 0 1 3 0 3 2 1 2 3'/></asset>\n<worldbody><body><geom name='g' type='box' mesh='m'/></body></worldbody></mujoco>", "a box fitted to mesh 'm' is not supported", 2},
      {"unknown attribute", "<mujoco><worldbody><body><geom name='g' size='1' wobble='2'/></body></worldbody></mujoco>", "geom 'g': attribute wobble is not supported", 1},
      {"bad number", "<mujoco><worldbody><body><geom name='g' size='one'/></body></worldbody></mujoco>", "size=\"one\" must be 1 to 3 finite numbers", 1},
      {"range without limited", "<mujoco><worldbody><body><joint name='k' range='0 1'/><geom size='1'/></body></worldbody></mujoco>", "has range but not limited", 1},
      {"ctrlrange without ctrllimited", "<mujoco><worldbody><body><joint name='k'/><geom size='1'/></body></worldbody>\n<actuator><motor joint='k' ctrlrange='-1 1'/></actuator></mujoco>", "has ctrlrange but not ctrllimited", 2},
      {"undefined class", "<mujoco><worldbody><body><geom class='nope' size='1'/></body></worldbody></mujoco>", "the default class 'nope', which is not defined", 1},
      {"fromto on a sphere", "<mujoco><worldbody><body><geom fromto='0 0 0 1 0 0' size='1'/></body></worldbody></mujoco>", "fromto needs a capsule", 1},
      {"pos and fromto", "<mujoco><worldbody><body><geom type='capsule' pos='1 0 0' fromto='0 0 0 1 0 0' size='1'/></body></worldbody></mujoco>", "has both pos and fromto", 1},
      {"two orientations", "<mujoco><worldbody>\n<body name='b' quat='1 0 0 0' euler='0 0 1'><geom size='1'/></body></worldbody></mujoco>", "body 'b': has more than one of quat", 2},
      {"zero size", "<mujoco><worldbody><body><geom name='g' type='box' size='1 0 1'/></body></worldbody></mujoco>", "size[1] must be positive for a box", 1},
      {"plane on a body", "<mujoco><worldbody><body><geom type='plane' size='1 1 1'/></body></worldbody></mujoco>", "a plane must be in the world body", 1},
      {"fluid forces", "<mujoco><option density='1.2'/></mujoco>", "fluid forces are not modelled", 1},
      {"joint in the world", "<mujoco><worldbody><joint name='j'/></worldbody></mujoco>", "the world body cannot have joints", 1},
      {"nested free joint", "<mujoco><worldbody><body><geom size='1'/><body><freejoint/><geom size='1'/></body></body></worldbody></mujoco>", "a free joint is supported only on a child of the world body", 1},
      {"global coordinates", "<mujoco><compiler coordinate='global'/></mujoco>", "coordinate=\"global\" is not supported", 1},
      {"unknown body child", "<mujoco><worldbody><body><wheel/></body></worldbody></mujoco>", "wheel: is not a body child partrace knows", 1},
      {"exclude of a missing body", "<mujoco><contact><exclude body1='a' body2='b'/></contact></mujoco>", "has no body named 'a'", 1},
      {"tendon actuator", "<mujoco><actuator><motor tendon='t'/></actuator></mujoco>", "transmission 'tendon' is not supported", 1},
      {"general actuator", "<mujoco><actuator><general joint='j'/></actuator></mujoco>", "partrace applies motor, position and velocity actuators", 1},
      {"keyframe of the wrong size", "<mujoco><worldbody><body><joint name='k'/><geom size='1'/></body></worldbody>\n<keyframe><key qpos='1 2'/></keyframe></mujoco>", "qpos has 2 numbers, the model needs 1", 2},
      {"missing include", "<mujoco>\n<include file='missing_part.xml'/>\n</mujoco>", "missing_part.xml': cannot be read", 2},
      {"bad eulerseq", "<mujoco><compiler eulerseq='xyw'/></mujoco>", "eulerseq may contain only x, y, z", 1},
      {"negative mass", "<mujoco><worldbody><body><geom size='1' mass='-1'/></body></worldbody></mujoco>", "mass and density must not be negative", 1},
  };
  // The malformed mesh files the table's models name, next to them.
  scratch_file("bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  scratch_file("bad_vertex.obj", "v 0 0 0\nv 1 zero 0\n");
  scratch_file("pentagon.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 2 0\nf 1 2 3 4 5\n");
  scratch_file("flipped.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 4 3\n");
  scratch_file("short.stl", std::string(90, 'x'));
  scratch_file("bad_ascii.stl", "solid s\nfacet normal 0 0 1\nvertec 0 0 0\n");
  int refused = 0;
  for (const BadInput& bad : table) {
    INFO("case: " << std::string(bad.what));
    const std::string path = scratch_file("bad_input.xml", bad.body);
    std::string message;
    int line = -1;
    try {
      mjcf::load_model(path);
    } catch (const mjcf::LoadError& error) {
      message = error.what();
      line = error.where().line;
    }
    CHECK_MESSAGE(message.find(bad.expected) != std::string::npos, "got: " << message);
    CHECK_MESSAGE(message.find(path + ":") == 0, "got: " << message);
    if (bad.line > 0) CHECK_MESSAGE(line == bad.line, "got: " << message);
    refused += message.find(bad.expected) != std::string::npos ? 1 : 0;
  }
  CHECK(refused == static_cast<int>(std::size(table)));
  MESSAGE(refused << " bad inputs refused, each with its own error");
  CHECK_THROWS_WITH_AS(mjcf::load_model("/nonexistent/robot.xml"), doctest::Contains("/nonexistent/robot.xml': cannot be read"), mjcf::LoadError);
}

TEST_CASE("mjcf: names resolve, keyframes fill MuJoCo's defaults, and a massless moving body is refused by the builder") {
  const mjcf::ModelDescription description = mjcf::load_model(fixtures + "/frames_and_defaults.xml");
  CHECK(description.joints[description.joint_index("shoulder_x")].stiffness == 5.0);  // class heavy over limb
  CHECK(description.actuators[description.actuator_index("actuator3")].gear == 50.0);  // class strong, from the included file
  const mjcf::KeyframeDescription& key = description.keyframes[description.keyframe_index("bent")];
  CHECK(key.qvel.size() == description.nv());
  CHECK(key.qvel.isZero());
  CHECK_THROWS_WITH(description.joint_index("elbow"), doctest::Contains("no joint named 'elbow' (it has: root, shoulder_y"));
  const std::string massless = scratch_file("massless.xml", "<mujoco><worldbody><body name='ghost'><joint name='j'/></body></worldbody></mujoco>");
  CHECK_THROWS_WITH(mjcf::build_world(mjcf::load_model(massless)), doctest::Contains("body 'ghost' is massless, has a moving joint"));
}

TEST_CASE("mjcf: named parameters reach the built World, unknown names list the nearest, inertias stay physical") {
  const mjcf::ModelDescription description = mjcf::load_model(fixtures + "/frames_and_defaults.xml");
  mjcf::Params params(description);
  CHECK(params.value("arm.mass") == doctest::Approx(description.bodies[description.body_index("arm")].inertia.mass()).epsilon(1e-15));
  params.set(params.index_of("arm.mass"), 2.5);
  params.set(params.index_of("shoulder_y.damping"), 0.7);
  params.set(params.index_of("palm.friction"), 0.25);
  params.set(params.index_of("shoulder_y.gear"), 9.0);
  params.set(params.index_of("gravity[2]"), -3.0);
  const mjcf::ImportedWorld imported = mjcf::build_world(params.description());
  const Model& model = imported.world.model();
  CHECK(model.bodies[imported.bodies[description.body_index("arm")].body].inertia.mass() == doctest::Approx(2.5).epsilon(1e-15));
  CHECK(model.damping(description.joints[description.joint_index("shoulder_y")].dof_index) == 0.7);
  CHECK(imported.world.collision().geoms()[imported.geoms[description.geom_index("palm")]].material.friction == 0.25);
  CHECK(model.gravity.z() == -3.0);
  CHECK(params.description().actuators[0].gear == 9.0);
  CHECK_THROWS_WITH(params.index_of("arm.mas"), doctest::Contains("no parameter named 'arm.mas'; nearest: arm.mass"));
  CHECK_THROWS_WITH(params.set(params.index_of("arm.mass"), -1.0), doctest::Contains("arm.mass must be >= 0"));
  // Principal moments that break the triangle inequality: the smallest is raised until it holds.
  params.set(params.index_of("arm.inertia[0]"), 1.0);
  params.set(params.index_of("arm.inertia[1]"), 0.1);
  params.set(params.index_of("arm.inertia[2]"), 0.1);
  const SpatialInertia& arm = params.description().bodies[description.body_index("arm")].inertia;
  CHECK_NOTHROW(validate_rotational_inertia(arm.inertia_about_com(), "arm"));

  // Bound by name, a distribution reaches the particle's true Params; the nominal ones keep the file's values.
  RuntimeFields uncertainty;
  uncertainty.bind("arm.com", parse_distribution("offset_uniform(0.01)")).bind("pendulum.mass", normal_relative(0.1));
  const mjcf::Params nominal(description);
  uncertainty.validate(nominal);
  sampling::RandomStream stream(7, 3, sampling::StreamId::parameters);
  const mjcf::Params truth = uncertainty.sample(stream, nominal);
  const std::vector<NamedValue> drawn = uncertainty.values(truth);
  REQUIRE(drawn.size() == 4);
  CHECK(drawn[0].name == "arm.com[0]");
  CHECK(drawn[3].name == "pendulum.mass");
  const int pendulum = description.body_index("pendulum");
  CHECK(truth.description().bodies[pendulum].inertia.mass() == drawn[3].value);
  CHECK(drawn[3].value != nominal.description().bodies[pendulum].inertia.mass());
  CHECK(nominal.value("pendulum.mass") == 1.5);
  RuntimeFields misspelt;
  misspelt.bind("pendulum.masss", normal_relative(0.1));
  CHECK_THROWS_WITH(misspelt.validate(nominal), doctest::Contains("nearest: pendulum.mass"));
  CHECK_THROWS_WITH(parse_distribution("gaussian(1, 2)"), doctest::Contains("is unknown; write one of normal(mean, sigma)"));
}

TEST_CASE("mjcf: the controller's nominal actuators and the particle's true ones differ only where perturbed") {
  const mjcf::ModelDescription description = mjcf::load_model(fixtures + "/frames_and_defaults.xml");
  mjcf::MjcfModel::Params nominal(description);
  mjcf::MjcfModel::Params truth = nominal;
  truth.set(truth.index_of("shoulder_y.gear"), 6.0);  // the file says 3
  const World world = mjcf::MjcfModel::build_world(truth);
  const State state = mjcf::MjcfModel::initial_state(truth, world);
  Eigen::VectorXd command = Eigen::VectorXd::Zero(description.nv());
  command(0) = 0.5;  // shoulder_y's motor
  Eigen::VectorXd true_tau(description.nv()), nominal_tau(description.nv());
  mjcf::MjcfModel::apply_command(truth, world, state, command, true_tau);
  mjcf::MjcfModel::apply_command(nominal, world, state, command, nominal_tau);
  const int dof = description.joints[description.joint_index("shoulder_y")].dof_index;
  CHECK(true_tau(dof) == doctest::Approx(3.0).epsilon(1e-15));
  CHECK(nominal_tau(dof) == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(nominal.description().actuators[0].gear == 3.0);
  // The report lists soft-constraint attributes a default class gives (humanoid-style solimp).
  const std::string soft = scratch_file("soft.xml", "<mujoco><default><geom solimp='0.9 0.95 0.001'/></default>"
                                                    "<worldbody><body><geom size='0.1'/></body></worldbody></mujoco>");
  CHECK(mjcf::load_model(soft).report.ignored_attributes.at("geom.solimp") == 1);
}

TEST_CASE("mjcf: MJCF orientations become MuJoCo's quaternions") {
  // euler 90 degrees about x then moving y: R = Rx(90) Ry(90); extrinsic XYZ = Rz Ry Rx.
  const Quaternion intrinsic = mjcf::quaternion_from_euler({M_PI / 2, M_PI / 2, 0.0}, "xyz");
  const Matrix3 expected_intrinsic = rotation_x(M_PI / 2) * rotation_y(M_PI / 2);
  CHECK((intrinsic.toRotationMatrix() - expected_intrinsic).cwiseAbs().maxCoeff() < 1e-15);
  const Quaternion extrinsic = mjcf::quaternion_from_euler({0.3, -0.2, 1.1}, "XYZ");
  const Matrix3 expected_extrinsic = rotation_z(1.1) * rotation_y(-0.2) * rotation_x(0.3);
  CHECK((extrinsic.toRotationMatrix() - expected_extrinsic).cwiseAbs().maxCoeff() < 1e-15);
  // zaxis along -z is a half turn about x; xyaxes (0 1 0, -1 0 0) is a quarter turn about z.
  CHECK((mjcf::quaternion_from_z_axis({0, 0, -2}).toRotationMatrix() - rotation_x(M_PI)).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((mjcf::quaternion_from_xy_axes({0, 1, 0}, {-1, 0, 0}).toRotationMatrix() - rotation_z(M_PI / 2)).cwiseAbs().maxCoeff() < 1e-15);
  CHECK_THROWS_WITH(mjcf::quaternion_from_euler({0, 0, 0}, "xyw"), doctest::Contains("eulerseq"));
}

TEST_CASE("mjcf: a capsule's inertia is MuJoCo's cylinder plus shifted hemispheres, a box's the closed form") {
  // Box of half sizes (a, b, c), mass m: I_x = m (b^2 + c^2) / 3.
  const Vector3 box = mjcf::geom_principal_inertia(mjcf::GeomKind::box, {0.1, 0.2, 0.3}, 2.0);
  CHECK(box.x() == doctest::Approx(2.0 * (0.04 + 0.09) / 3.0).epsilon(1e-14));
  CHECK(mjcf::geom_volume(mjcf::GeomKind::box, {0.1, 0.2, 0.3}) == doctest::Approx(0.048).epsilon(1e-14));
  // A capsule of zero half-length is a sphere.
  const Vector3 ball = mjcf::geom_principal_inertia(mjcf::GeomKind::capsule, {0.2, 1e-12, 0.0}, 3.0);
  CHECK(ball.x() == doctest::Approx(0.4 * 3.0 * 0.04).epsilon(1e-9));
  CHECK(ball.z() == doctest::Approx(0.4 * 3.0 * 0.04).epsilon(1e-9));
}

TEST_CASE("mjcf: a convex hull keeps the extreme points, supports as the point set does, and collides as the box it encloses") {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // A box's eight corners and 300 points strictly inside: the hull is the box, 8 vertices and 12 triangles.
  const Vector3 half(0.3, 0.2, 0.1);
  std::vector<Vector3> points;
  for (int i = 0; i < 300; ++i) points.push_back(0.99 * half.cwiseProduct(Vector3(unit(random), unit(random), unit(random))));
  for (int corner = 0; corner < 8; ++corner) {
    points.insert(points.begin() + 37 * corner, Vector3(corner & 1 ? half.x() : -half.x(), corner & 2 ? half.y() : -half.y(), corner & 4 ? half.z() : -half.z()));
  }
  const geometry::ConvexHull box_hull = geometry::ConvexHull::of_points(points);
  CHECK(box_hull.vertices().size() == 8);
  CHECK(box_hull.faces().size() == 12);
  // Seen from outside each face turns counter-clockwise: its normal points away from the centre.
  for (const auto& face : box_hull.faces()) {
    const auto& v = box_hull.vertices();
    CHECK((v[face[1]] - v[face[0]]).cross(v[face[2]] - v[face[0]]).dot(v[face[0]]) > 0.0);
  }
  // A cloud on and in a sphere: the hull's support is the cloud's farthest point along every direction.
  std::vector<Vector3> cloud;
  for (int i = 0; i < 2000; ++i) {
    const Vector3 p(unit(random), unit(random), unit(random));
    cloud.push_back(i % 2 == 0 ? Vector3(p.normalized()) : Vector3(0.9 * p / std::sqrt(3.0)));
  }
  const geometry::ConvexHull cloud_hull = geometry::ConvexHull::of_points(cloud);
  double worst_support = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3 direction(unit(random), unit(random), unit(random));
    double farthest = -1e300;
    for (const Vector3& p : cloud) farthest = std::max(farthest, p.dot(direction));
    worst_support = std::max(worst_support, farthest - cloud_hull.support(direction).dot(direction));
  }
  CHECK(worst_support <= 1e-9);
  CHECK(cloud_hull.vertices().size() > 900);   // the 1000 points on the sphere, less any within 1e-9 of the hull's extent
  CHECK(cloud_hull.vertices().size() <= 1000);  // none of the points inside
  // The box's hull as a shape: distances to a floor and a ball as the closed-form box tests give them.
  const std::shared_ptr<const geometry::ConvexHull> shared = std::make_shared<const geometry::ConvexHull>(box_hull);
  const geometry::Shape hull_shape = geometry::convex_shape(shared);
  const geometry::Shape box_shape = geometry::Box::make(half);
  const geometry::Shape ball = geometry::Sphere::make(0.15);
  double worst_distance = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector4d q(unit(random), unit(random), unit(random), unit(random));
    const Transform pose{Quaternion(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix(), Vector3(unit(random), unit(random), 0.3 * unit(random))};
    const Transform ball_pose = Transform::from_translation(0.6 * Vector3(unit(random), unit(random), unit(random)));
    for (const auto& [other, other_pose] : {std::pair{geometry::Shape(geometry::HalfSpace{}), Transform{}}, std::pair{ball, ball_pose}}) {
      const double hull_distance = geometry::signed_distance(hull_shape, pose, other, other_pose).distance;
      const double box_distance = geometry::signed_distance(box_shape, pose, other, other_pose).distance;
      if (box_distance > 0.0 || std::holds_alternative<geometry::HalfSpace>(other)) worst_distance = std::max(worst_distance, std::abs(hull_distance - box_distance));
    }
  }
  CHECK(worst_distance < 1e-9);
  // Points that span no volume have no hull.
  CHECK_THROWS_WITH_AS(geometry::ConvexHull::of_points({Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 1, 0), Vector3(0.5, 0.5, 0)}),
                       doctest::Contains("span no volume"), std::invalid_argument);
}

TEST_CASE("mjcf: a mesh's volume, centroid and inertia are the closed forms, from OBJ quads, binary or ASCII STL alike") {
  // The fixture's frustum (cm, scaled to m): a prismatoid of base 0.2 x 0.3, top 0.1 x 0.12, height
  // 0.25, so V = h (A_base + A_top + 4 A_middle) / 6 with the middle section 0.15 x 0.21.
  const std::string folder = fixtures + "/meshes/";
  mjcf::MeshTransform centimetres;
  centimetres.scale = Vector3::Constant(0.01);
  const mjcf::MeshProperties frustum = mjcf::compile_mesh(mjcf::read_obj(folder + "frustum.obj"), centimetres, 1000.0, true);
  CHECK(frustum.volume == doctest::Approx(0.25 * (0.06 + 0.012 + 4.0 * 0.0315) / 6.0).epsilon(1e-6));
  // Its centroid height: the integral of z A(z) over the volume, with A(z) the rectangle at height z.
  const double height = 0.25;
  double moment = 0.0, volume = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double z = (k + 0.5) * height / 100000;
    const double area = (0.2 - 0.1 * z / height) * (0.3 - 0.18 * z / height) * height / 100000;
    moment += z * area;
    volume += area;
  }
  CHECK(std::abs(frustum.position.z() - moment / volume) < 1e-6);
  // A unit cube turned by refquat and moved by refpos: centred at the origin, its inertia box the cube.
  const std::string cube = scratch_file("cube.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                                     "f 4 3 2 1\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  mjcf::MeshTransform moved;
  moved.reference_position = Vector3(0.5, 0.5, 0.5);
  moved.reference_quaternion = Eigen::Vector4d(std::cos(0.3), 0.0, 0.0, std::sin(0.3));
  const mjcf::MeshProperties unit_cube = mjcf::compile_mesh(mjcf::read_obj(cube), moved, 1000.0, false);
  CHECK((unit_cube.inertia_box - Vector3::Constant(0.5)).cwiseAbs().maxCoeff() < 1e-6);
  CHECK((Quaternion(Matrix3(unit_cube.orientation.toRotationMatrix())).toRotationMatrix().transpose() * unit_cube.position).norm() < 1e-6);
  CHECK(unit_cube.volume == doctest::Approx(1.0).epsilon(1e-6));
  // The same octahedron as binary and as ASCII STL compiles to the same bits.
  const mjcf::MeshProperties binary = mjcf::compile_mesh(mjcf::read_stl(folder + "gem.stl"), {}, 1000.0, false);
  const mjcf::MeshProperties ascii = mjcf::compile_mesh(mjcf::read_stl(folder + "gem_ascii.stl"), {}, 1000.0, false);
  CHECK(binary.volume == ascii.volume);
  CHECK(binary.position == ascii.position);
  CHECK(binary.inertia_box == ascii.inertia_box);
  CHECK(binary.vertices == ascii.vertices);
}

#ifdef PARTRACE_WITH_MUJOCO

namespace {

// MuJoCo's sample humanoid.xml, when libmujoco-samples is installed.
std::optional<std::string> installed_humanoid() {
  const std::string path = std::string(PARTRACE_MUJOCO_MODEL_DIR) + "/humanoid/humanoid.xml";
  if (std::string(PARTRACE_MUJOCO_MODEL_DIR).empty() || !std::filesystem::exists(path)) return std::nullopt;
  return path;
}

// Every .xml under MuJoCo's sample folder (found through the libmujoco-samples package), or none.
std::vector<std::string> sample_models() {
  std::vector<std::string> paths;
  const std::filesystem::path folder = PARTRACE_MUJOCO_MODEL_DIR;
  if (folder.empty() || !std::filesystem::is_directory(folder)) return paths;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.path().extension() == ".xml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

struct MujocoModel {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  explicit MujocoModel(const std::string& path) {
    char error[1000] = "";
    model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    if (model == nullptr) FAIL("MuJoCo cannot load " << path << ": " << error);
    data = mj_makeData(model);
  }
  ~MujocoModel() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;
};

Vector3 vector_at(const mjtNum* values) { return {values[0], values[1], values[2]}; }
Matrix3 matrix_at(const mjtNum* values) { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values); }
Matrix3 rotation_of_quaternion(const mjtNum* q) { return Quaternion(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix(); }

double relative_error(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300}); }

// MuJoCo's broad-phase filters, read from the compiled mjModel alone.
std::set<std::pair<int, int>> mujoco_collidable_pairs(const mjModel* m) {
  std::set<std::pair<int, int>> pairs;
  std::set<std::pair<int, int>> excluded;
  for (int e = 0; e < m->nexclude; ++e) {
    const int signature = m->exclude_signature[e];
    excluded.insert({(signature >> 16) - 1, (signature & 0xFFFF) - 1});  // body ids + 1, as mj_collision writes them
  }
  for (int a = 0; a < m->ngeom; ++a) {
    for (int b = a + 1; b < m->ngeom; ++b) {
      const int body_a = m->geom_bodyid[a];
      const int body_b = m->geom_bodyid[b];
      const int weld_a = m->body_weldid[body_a];
      const int weld_b = m->body_weldid[body_b];
      if (weld_a == weld_b) continue;
      const int weld_parent_a = m->body_weldid[m->body_parentid[weld_a]];
      const int weld_parent_b = m->body_weldid[m->body_parentid[weld_b]];
      if (weld_a != 0 && weld_b != 0 && (weld_a == weld_parent_b || weld_b == weld_parent_a)) continue;
      if (m->geom_type[a] == mjGEOM_PLANE && m->geom_type[b] == mjGEOM_PLANE) continue;
      const std::pair<int, int> bodies{std::min(body_a, body_b), std::max(body_a, body_b)};
      if (excluded.count(bodies) > 0) continue;
      if ((m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a])) pairs.insert({a, b});
    }
  }
  for (int p = 0; p < m->npair; ++p) {
    pairs.insert({std::min(m->pair_geom1[p], m->pair_geom2[p]), std::max(m->pair_geom1[p], m->pair_geom2[p])});
  }
  return pairs;
}

// A random configuration in MuJoCo's layout: hinges and slides within their limits (or +-1),
// free joints displaced and turned at random.
Eigen::VectorXd random_qpos(const mjcf::ModelDescription& description, std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd qpos = description.default_qpos();
  for (const mjcf::JointDescription& joint : description.joints) {
    if (joint.kind == mjcf::JointKind::free) {
      qpos.segment<3>(joint.qpos_index) += Vector3(unit(random), unit(random), unit(random));
      const Eigen::Vector4d quaternion(unit(random), unit(random), unit(random), unit(random));
      qpos.segment<4>(joint.qpos_index + 3) = quaternion.normalized();
    } else if (joint.kind == mjcf::JointKind::ball) {
      const Eigen::Vector4d quaternion(unit(random), unit(random), unit(random), unit(random));
      qpos.segment<4>(joint.qpos_index) = quaternion.normalized();
    } else if (joint.limited) {
      qpos(joint.qpos_index) = joint.lower + (joint.upper - joint.lower) * 0.5 * (1.0 + unit(random));
    } else {
      qpos(joint.qpos_index) = unit(random);
    }
  }
  return qpos;
}

// Every body and joint frame of partrace's World agrees with MuJoCo's kinematics at `qpos`.
void check_frames(const mjcf::ModelDescription& description, const mjcf::ImportedWorld& imported, MujocoModel& mujoco,
                  const Eigen::VectorXd& qpos, Data& data) {
  const mjModel* m = mujoco.model;
  mjData* d = mujoco.data;
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos(i);
  mj_kinematics(m, d);
  const Model& model = imported.world.model();
  forward_kinematics(model, data, qpos, Eigen::VectorXd::Zero(model.nv));
  double worst = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    const Transform pose = imported.body_pose(b, data.X_world);
    worst = std::max(worst, (pose.translation - vector_at(d->xpos + 3 * b)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (pose.rotation - matrix_at(d->xmat + 9 * b)).cwiseAbs().maxCoeff());
  }
  for (int j = 0; j < m->njnt; ++j) {
    const mjcf::JointDescription& joint = description.joints[j];
    if (joint.kind == mjcf::JointKind::free) continue;
    const Transform& frame = data.X_world[imported.joint_bodies[j]];
    const Vector3 axis = frame.rotation * model.bodies[imported.joint_bodies[j]].joint_axis;
    Vector3 anchor = frame.translation;
    if (joint.kind == mjcf::JointKind::slide) anchor -= axis * qpos(joint.qpos_index);
    worst = std::max(worst, (anchor - vector_at(d->xanchor + 3 * j)).cwiseAbs().maxCoeff());
    if (joint.kind != mjcf::JointKind::ball) worst = std::max(worst, (axis - vector_at(d->xaxis + 3 * j)).cwiseAbs().maxCoeff());
  }
  CHECK_MESSAGE(worst < 1e-9, "largest frame difference " << worst << " m or rad");
}

// The compiled model, field by field; then frames and smooth dynamics at random states.
void compare_with_mujoco(const std::string& path) {
  INFO("model: " << path);
  const mjcf::ModelDescription description = mjcf::load_model(path);
  const mjcf::ImportedWorld imported = mjcf::build_world(description);
  MujocoModel mujoco(path);
  mjModel* m = mujoco.model;
  mjData* d = mujoco.data;
  REQUIRE(m->nbody == static_cast<int>(description.bodies.size()));
  REQUIRE(m->njnt == static_cast<int>(description.joints.size()));
  REQUIRE(m->ngeom == static_cast<int>(description.geoms.size()));
  REQUIRE(m->nu == description.nu());
  REQUIRE(m->nq == imported.world.model().nq);
  REQUIRE(m->nv == imported.world.model().nv);
  CHECK((vector_at(m->opt.gravity) - description.gravity).norm() == 0.0);
  CHECK(m->opt.timestep == description.timestep);
  // The load report lists each visual-only element MuJoCo compiled.
  auto reported = [&](const char* tag) {
    const auto found = description.report.ignored_elements.find(tag);
    return found == description.report.ignored_elements.end() ? 0 : found->second;
  };
  CHECK(reported("light") == m->nlight);
  CHECK(reported("camera") == m->ncam);
  CHECK(reported("material") == m->nmat);

  // Masses and inertias (about the body frame) to 1e-9 relative.
  double worst_mass = 0.0, worst_inertia = 0.0, worst_com = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    const SpatialInertia& inertia = description.bodies[b].inertia;
    worst_mass = std::max(worst_mass, relative_error(inertia.mass(), m->body_mass[b]));
    if (m->body_mass[b] == 0.0) continue;
    const Matrix3 rotation = rotation_of_quaternion(m->body_iquat + 4 * b);
    const Matrix3 mujoco_inertia = rotation * vector_at(m->body_inertia + 3 * b).asDiagonal() * rotation.transpose();
    worst_com = std::max(worst_com, (inertia.com() - vector_at(m->body_ipos + 3 * b)).cwiseAbs().maxCoeff());
    worst_inertia = std::max(worst_inertia, (inertia.inertia_about_com() - mujoco_inertia).cwiseAbs().maxCoeff() / mujoco_inertia.norm());
    const Transform mujoco_pose{rotation_of_quaternion(m->body_quat + 4 * b), vector_at(m->body_pos + 3 * b)};
    CHECK((description.bodies[b].pose.rotation - mujoco_pose.rotation).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((description.bodies[b].pose.translation - mujoco_pose.translation).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(description.bodies[b].parent == m->body_parentid[b]);
  }
  CHECK_MESSAGE(worst_mass < 1e-9, "mass relative error " << worst_mass);
  CHECK_MESSAGE(worst_inertia < 1e-9, "inertia relative error " << worst_inertia);
  CHECK_MESSAGE(worst_com < 1e-9, "centre of mass error " << worst_com << " m");

  // Joints: type, axis, anchor, limits, damping, armature, stiffness, spring reference.
  for (int j = 0; j < m->njnt; ++j) {
    const mjcf::JointDescription& joint = description.joints[j];
    INFO("joint " << joint.name);
    const int expected_type = joint.kind == mjcf::JointKind::free ? mjJNT_FREE : joint.kind == mjcf::JointKind::hinge ? mjJNT_HINGE
                            : joint.kind == mjcf::JointKind::ball ? mjJNT_BALL : mjJNT_SLIDE;
    CHECK(m->jnt_type[j] == expected_type);
    CHECK(m->jnt_bodyid[j] == joint.body);
    CHECK(m->jnt_qposadr[j] == joint.qpos_index);
    CHECK(m->jnt_dofadr[j] == joint.dof_index);
    if (joint.kind == mjcf::JointKind::free) continue;
    CHECK((vector_at(m->jnt_axis + 3 * j) - joint.axis).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((vector_at(m->jnt_pos + 3 * j) - joint.position).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(static_cast<bool>(m->jnt_limited[j]) == joint.limited);
    if (joint.limited) {
      CHECK(std::abs(m->jnt_range[2 * j] - joint.lower) < 1e-12);
      CHECK(std::abs(m->jnt_range[2 * j + 1] - joint.upper) < 1e-12);
    }
    const int dof = joint.dof_index;
    CHECK(m->dof_damping[dof] == doctest::Approx(joint.damping).epsilon(1e-12));
    CHECK(m->dof_armature[dof] == doctest::Approx(joint.armature).epsilon(1e-12));
    CHECK(m->jnt_stiffness[j] == doctest::Approx(joint.stiffness).epsilon(1e-12));
    if (joint.kind != mjcf::JointKind::ball) CHECK(m->qpos_spring[joint.qpos_index] == doctest::Approx(joint.spring_reference).epsilon(1e-12));
    const Model& model = imported.world.model();
    CHECK(model.damping(dof) == joint.damping);
    CHECK(model.armature(dof) == joint.armature);
    CHECK(model.stiffness(dof) == joint.stiffness);
    CHECK(model.lower_limit(dof) == (joint.limited ? joint.lower : -std::numeric_limits<double>::infinity()));
  }

  // Actuators: joint, gear, ranges, gains.
  for (int u = 0; u < m->nu; ++u) {
    const mjcf::ActuatorDescription& actuator = description.actuators[u];
    INFO("actuator " << actuator.name);
    CHECK(m->actuator_trnid[2 * u] == actuator.joint);
    CHECK(m->actuator_gear[6 * u] == actuator.gear);
    CHECK(static_cast<bool>(m->actuator_ctrllimited[u]) == actuator.ctrl_limited);
    if (actuator.ctrl_limited) {
      CHECK(m->actuator_ctrlrange[2 * u] == actuator.ctrl_lower);
      CHECK(m->actuator_ctrlrange[2 * u + 1] == actuator.ctrl_upper);
    }
    CHECK(static_cast<bool>(m->actuator_forcelimited[u]) == actuator.force_limited);
    const double gain = actuator.kind == mjcf::ActuatorKind::motor ? 1.0 : actuator.kind == mjcf::ActuatorKind::position ? actuator.kp : actuator.kv;
    CHECK(m->actuator_gainprm[mjNGAIN * u] == gain);
  }

  // Geoms (kind, body, size, pose, friction, filters) and sites (body, pose).
  REQUIRE(m->nsite == static_cast<int>(description.sites.size()));
  double worst_geom = 0.0;
  for (int g = 0; g < m->ngeom; ++g) {
    const mjcf::GeomDescription& geom = description.geoms[g];
    INFO("geom " << geom.name);
    static constexpr int mujoco_type[] = {mjGEOM_PLANE, mjGEOM_SPHERE, mjGEOM_CAPSULE, mjGEOM_CYLINDER, mjGEOM_BOX, mjGEOM_ELLIPSOID, mjGEOM_MESH};
    CHECK(m->geom_type[g] == mujoco_type[static_cast<int>(geom.kind)]);
    CHECK(m->geom_bodyid[g] == geom.body);
    CHECK(m->geom_condim[g] == geom.condim);
    CHECK(m->geom_contype[g] == geom.contype);
    CHECK(m->geom_conaffinity[g] == geom.conaffinity);
    CHECK(m->geom_friction[3 * g] == geom.friction[0]);
    if (geom.kind != mjcf::GeomKind::plane) worst_geom = std::max(worst_geom, (vector_at(m->geom_size + 3 * g) - geom.size).cwiseAbs().maxCoeff());
    worst_geom = std::max(worst_geom, (vector_at(m->geom_pos + 3 * g) - geom.pose.translation).cwiseAbs().maxCoeff());
    worst_geom = std::max(worst_geom, (rotation_of_quaternion(m->geom_quat + 4 * g) - geom.pose.rotation).cwiseAbs().maxCoeff());
  }
  for (int site = 0; site < m->nsite; ++site) {
    CHECK(m->site_bodyid[site] == description.sites[site].body);
    worst_geom = std::max(worst_geom, (vector_at(m->site_pos + 3 * site) - description.sites[site].pose.translation).cwiseAbs().maxCoeff());
    worst_geom = std::max(worst_geom, (rotation_of_quaternion(m->site_quat + 4 * site) - description.sites[site].pose.rotation).cwiseAbs().maxCoeff());
  }
  CHECK_MESSAGE(worst_geom < 1e-9, "largest geom or site size or pose difference " << worst_geom);

  // Which geom pairs may collide.
  std::set<std::pair<int, int>> partrace_pairs;
  std::vector<int> mujoco_of_partrace(imported.geoms.size());
  for (std::size_t g = 0; g < imported.geoms.size(); ++g) mujoco_of_partrace[imported.geoms[g]] = static_cast<int>(g);
  for (const geometry::GeomPair& pair : imported.world.collision().candidate_pairs()) {
    const int a = mujoco_of_partrace[pair.a];
    const int b = mujoco_of_partrace[pair.b];
    partrace_pairs.insert({std::min(a, b), std::max(a, b)});
  }
  const std::set<std::pair<int, int>> mujoco_pairs = mujoco_collidable_pairs(m);
  CHECK(partrace_pairs == mujoco_pairs);
  for (const auto& pr : partrace_pairs) if (!mujoco_pairs.count(pr)) MESSAGE("partrace only " << description.geoms[pr.first].name << " " << description.geoms[pr.second].name);
  for (const auto& pr : mujoco_pairs) if (!partrace_pairs.count(pr)) MESSAGE("mujoco only " << description.geoms[pr.first].name << " " << description.geoms[pr.second].name);
  MESSAGE(path << ": " << m->nbody - 1 << " bodies, " << m->nv << " dofs, " << mujoco_pairs.size() << " collidable geom pairs agree");

  // Frames at qpos0 and at random configurations; qacc at random states, contact and limits off.
  std::mt19937_64 random(13);
  const Model& model = imported.world.model();
  Data data(model);
  check_frames(description, imported, mujoco, description.default_qpos(), data);
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_qacc = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd qpos = random_qpos(description, random);
    check_frames(description, imported, mujoco, qpos, data);
    Eigen::VectorXd qvel(m->nv), ctrl(m->nu);
    for (int i = 0; i < m->nv; ++i) qvel(i) = 2.0 * unit(random);
    for (int u = 0; u < m->nu; ++u) ctrl(u) = 1.2 * unit(random);
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos(i);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = qvel(i);
    for (int u = 0; u < m->nu; ++u) d->ctrl[u] = ctrl(u);
    mj_forward(m, d);
    const Eigen::VectorXd v = mjcf::partrace_velocity(description, qvel);
    Eigen::VectorXd tau(model.nv);
    mjcf::actuator_forces(description, qpos, v, ctrl, tau);
    const Eigen::VectorXd mujoco_actuation = mjcf::partrace_velocity(description, Eigen::Map<const Eigen::VectorXd>(d->qfrc_actuator, m->nv));
    CHECK((tau - mujoco_actuation).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, mujoco_actuation.cwiseAbs().maxCoeff()));
    const Eigen::VectorXd qacc = forward_dynamics(model, data, qpos, v, tau);
    const Eigen::VectorXd mujoco_qacc = mjcf::partrace_velocity(description, Eigen::Map<const Eigen::VectorXd>(d->qacc, m->nv));
    worst_qacc = std::max(worst_qacc, (qacc - mujoco_qacc).cwiseAbs().maxCoeff() / std::max(1.0, mujoco_qacc.cwiseAbs().maxCoeff()));
  }
  CHECK_MESSAGE(worst_qacc < 1e-6, "qacc relative difference " << worst_qacc);
  MESSAGE(path << ": qacc agrees with MuJoCo's to " << worst_qacc << " relative");
}

// A zero controller that records, per MuJoCo body, the time of its first "begin" contact event
// with the floor geom (s, -1 while none).
struct FloorContactRecorder {
  FloorContactRecorder(const mjcf::ImportedWorld& imported_world, int floor_geom)
      : imported(imported_world), first_touch(imported_world.bodies.size(), -1.0), floor(imported_world.geoms[floor_geom]) {}
  const mjcf::ImportedWorld& imported;
  std::vector<double> first_touch;
  int floor;  // partrace geom index
  void operator()(const State&, double, Eigen::Ref<Eigen::VectorXd> tau) const { tau.setZero(); }
  void on_contact_event(const contact::ContactEvent& event) {
    if (event.kind != contact::ContactEventKind::begin || (event.geom_a != floor && event.geom_b != floor)) return;
    const int other = event.geom_a == floor ? event.geom_b : event.geom_a;
    for (std::size_t b = 1; b < imported.bodies.size(); ++b) {
      if (imported.bodies[b].body == imported.world.collision().geoms()[other].body && first_touch[b] < 0.0) first_touch[b] = event.time;
    }
  }
};

// One mj_step; each body with a floor contact after it, first seen, gets the step's start time
// (MuJoCo finds contacts at the start of a step, so the touch began within the step before).
void mujoco_step_recording_floor_contacts(MujocoModel& mujoco, int floor, std::vector<double>& first_touch) {
  const double time = mujoco.data->time;
  mj_step(mujoco.model, mujoco.data);
  for (int c = 0; c < mujoco.data->ncon; ++c) {
    const mjContact& contact = mujoco.data->contact[c];
    if (contact.geom1 != floor && contact.geom2 != floor) continue;
    const int body = mujoco.model->geom_bodyid[contact.geom1 == floor ? contact.geom2 : contact.geom1];
    if (first_touch[body] < 0.0) first_touch[body] = time;
  }
}

// The time each body first touches the floor geom `floor_name` when the model at `path` is
// dropped from its file pose with zero control: partrace's first "begin" event, and the start of
// MuJoCo's first step after which the body has a floor contact (-1: never within `duration` s).
struct FirstFloorContacts {
  mjcf::ModelDescription description;
  std::vector<double> partrace;  // per MuJoCo body, s
  std::vector<double> mujoco;    // per MuJoCo body, s
};

FirstFloorContacts first_floor_contacts(const std::string& path, const std::string& floor_name, double dt, double duration) {
  const mjcf::ModelDescription description = mjcf::load_model(path);
  const mjcf::ImportedWorld imported = mjcf::build_world(description);
  const int floor = description.geom_index(floor_name);
  FloorContactRecorder recorder(imported, floor);
  TimeStepper<> stepper(imported.world);
  State x{description.default_qpos(), Eigen::VectorXd::Zero(description.nv())};
  for (int step = 0; step * dt < duration; ++step) REQUIRE(stepper.step(recorder, x, step * dt, dt) == StepStatus::ok);
  MujocoModel mujoco(path);
  mujoco.model->opt.timestep = dt;
  std::vector<double> mujoco_touch(description.bodies.size(), -1.0);
  for (int step = 0; step * dt < duration; ++step) mujoco_step_recording_floor_contacts(mujoco, floor, mujoco_touch);
  return {description, recorder.first_touch, mujoco_touch};
}

// Checks that every body that touches the floor in either engine touches it in both, within two
// steps of `dt` (s); returns how many bodies were compared.
int compare_first_contacts(const FirstFloorContacts& touch, double dt) {
  int compared = 0;
  for (std::size_t b = 1; b < touch.description.bodies.size(); ++b) {
    if (touch.mujoco[b] < 0.0 && touch.partrace[b] < 0.0) continue;
    const std::string& name = touch.description.bodies[b].name;
    INFO("body " << name << ": partrace " << touch.partrace[b] << " s, MuJoCo " << touch.mujoco[b] << " s");
    CHECK(touch.partrace[b] >= 0.0);
    CHECK(touch.mujoco[b] >= 0.0);
    CHECK(std::abs(touch.partrace[b] - touch.mujoco[b]) <= 2.0 * dt);
    MESSAGE("first floor contact of " << name << ": partrace " << touch.partrace[b] << " s, MuJoCo " << touch.mujoco[b] << " s");
    ++compared;
  }
  return compared;
}

// From qpos0 (or a random configuration) and random joint velocities, 0.5 s of contact-free
// motion (contact and limits disabled) integrated as MuJoCo's RK4 does, against MuJoCo's own.
void compare_rk4_trajectory(const std::string& path, bool random_start) {
  INFO("model: " << path);
  const mjcf::ModelDescription description = mjcf::load_model(path);
  const mjcf::ImportedWorld imported = mjcf::build_world(description);
  const Model& model = imported.world.model();
  Data data(model);
  MujocoModel mujoco(path);
  mjModel* m = mujoco.model;
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;
  m->opt.integrator = mjINT_RK4;
  const double dt = m->opt.timestep;  // the file's 5 ms
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd qvel(m->nv);
  for (int i = 0; i < m->nv; ++i) qvel(i) = unit(random);
  Eigen::VectorXd q = random_start ? random_qpos(description, random) : description.default_qpos();
  Eigen::VectorXd v = mjcf::partrace_velocity(description, qvel);
  for (int i = 0; i < m->nq; ++i) mujoco.data->qpos[i] = q(i);
  for (int i = 0; i < m->nv; ++i) mujoco.data->qvel[i] = qvel(i);
  const Eigen::VectorXd zero_tau = Eigen::VectorXd::Zero(model.nv);
  // MuJoCo's RK4 (mj_RungeKutta): stages moved from the start along the weighted velocities
  // (configurations by integrate_configuration, as mj_integratePos), then one combined step.
  auto acceleration = [&](const Eigen::VectorXd& stage_q, const Eigen::VectorXd& stage_v) {
    return Eigen::VectorXd(forward_dynamics(model, data, stage_q, stage_v, zero_tau));
  };
  const int steps = static_cast<int>(std::lround(0.5 / dt));
  for (int step = 0; step < steps; ++step) {
    const Eigen::VectorXd k1v = v, k1a = acceleration(q, v);
    Eigen::VectorXd stage_q(model.nq);
    integrate_configuration(model, q, k1v, 0.5 * dt, stage_q);
    const Eigen::VectorXd k2v = v + 0.5 * dt * k1a, k2a = acceleration(stage_q, k2v);
    integrate_configuration(model, q, k2v, 0.5 * dt, stage_q);
    const Eigen::VectorXd k3v = v + 0.5 * dt * k2a, k3a = acceleration(stage_q, k3v);
    integrate_configuration(model, q, k3v, dt, stage_q);
    const Eigen::VectorXd k4v = v + dt * k3a, k4a = acceleration(stage_q, k4v);
    integrate_configuration(model, q, Eigen::VectorXd((k1v + 2.0 * k2v + 2.0 * k3v + k4v) / 6.0), dt, q);
    v += dt * (k1a + 2.0 * k2a + 2.0 * k3a + k4a) / 6.0;
    mj_step(m, mujoco.data);
  }
  const Eigen::VectorXd mujoco_q = Eigen::Map<const Eigen::VectorXd>(mujoco.data->qpos, m->nq);
  const Eigen::VectorXd mujoco_v = mjcf::partrace_velocity(description, Eigen::Map<const Eigen::VectorXd>(mujoco.data->qvel, m->nv));
  const double position_difference = (q - mujoco_q).cwiseAbs().maxCoeff();
  const double velocity_difference = (v - mujoco_v).cwiseAbs().maxCoeff();
  MESSAGE(path << ": after 0.5 s (" << steps << " RK4 steps of " << dt << " s): largest q difference " << position_difference
                          << " (m or rad, quaternion parts), largest v difference " << velocity_difference);
  CHECK(position_difference < 1e-12);
  CHECK(velocity_difference < 1e-10);
}

}  // namespace

TEST_CASE("mjcf: the project's MJCF scenes and the test fixtures load as MuJoCo compiles them") {
  for (const std::string& path : project_models()) compare_with_mujoco(path);
  for (const char* fixture : {"frames_and_defaults.xml", "meshes.xml"}) compare_with_mujoco(fixtures + "/" + fixture);
}

TEST_CASE("mjcf: mesh geoms compile as MuJoCo compiles them with exactmeshinertia too, and land on the floor when MuJoCo's do") {
  // The fixture with MuJoCo's signed-volume mesh inertia, its mesh folder made absolute.
  std::ifstream fixture(fixtures + "/meshes.xml");
  std::string text((std::istreambuf_iterator<char>(fixture)), std::istreambuf_iterator<char>());
  const std::string compiler = "<compiler angle=\"radian\" meshdir=\"meshes/\"/>";
  REQUIRE(text.find(compiler) != std::string::npos);
  text.replace(text.find(compiler), compiler.size(), "<compiler angle=\"radian\" meshdir=\"" + fixtures + "/meshes/\" exactmeshinertia=\"true\"/>");
  compare_with_mujoco(scratch_file("meshes_exact.xml", text));
  // Dropped from 0.5 m, the crate's hulls and the swinging arm's first reach the floor as MuJoCo's meshes do.
  const double dt = 1e-3;
  CHECK(compare_first_contacts(first_floor_contacts(fixtures + "/meshes.xml", "floor", dt, 0.5), dt) >= 1);
}

TEST_CASE("mjcf: MuJoCo's sample models that partrace supports load as MuJoCo compiles them, the others are refused clearly") {
  const std::vector<std::string> samples = sample_models();
  if (samples.empty()) {
    MESSAGE("skipped: MuJoCo's sample models (libmujoco-samples) are not installed");
    return;
  }
  int supported = 0;
  for (const std::string& path : samples) {
    std::string refusal;
    try {
      mjcf::load_model(path);
    } catch (const mjcf::LoadError& error) {
      refusal = error.what();
    }
    if (!refusal.empty()) {
      MESSAGE("refused: " << refusal);
      CHECK(refusal.find(".xml:") != std::string::npos);
      continue;
    }
    ++supported;
    compare_with_mujoco(path);
  }
  CHECK(supported >= 4);  // humanoid.xml, 22_humanoids.xml, humanoid100.xml, mug.xml (a mesh)
}

TEST_CASE("mjcf: MuJoCo's humanoid dropped from its file pose first touches the floor with each foot when MuJoCo's does") {
  const std::optional<std::string> path = installed_humanoid();
  if (!path) {
    MESSAGE("skipped: MuJoCo's humanoid.xml (libmujoco-samples) is not installed");
    return;
  }
  const double dt = 1e-3;  // both engines
  CHECK(compare_first_contacts(first_floor_contacts(*path, "floor", dt, 0.4), dt) >= 2);  // both feet, at about 0.2 s
}

TEST_CASE("mjcf: MuJoCo's humanoid dropped at its own 5 ms step lands, falls and lies still on the floor, at MuJoCo's torso height, each body touching when MuJoCo's does") {
  const std::optional<std::string> path = installed_humanoid();
  if (!path) {
    MESSAGE("skipped: MuJoCo's humanoid.xml (libmujoco-samples) is not installed");
    return;
  }
  const mjcf::ModelDescription description = mjcf::load_model(*path);
  const mjcf::ImportedWorld imported = mjcf::build_world(description);
  const double dt = description.timestep;
  REQUIRE(dt == 0.005);
  // The feet land at about 0.2 s and the torso reaches the floor at about 1.5 s; from there it
  // lies for 2 s.
  const double duration = 3.5;
  TimeStepper<> stepper(imported.world);
  State x{description.default_qpos(), Eigen::VectorXd::Zero(description.nv())};
  const int floor = description.geom_index("floor");
  FloorContactRecorder passive(imported, floor);
  double deepest = 0.0;  // m
  const long steps = std::lround(duration / dt);
  for (long step = 0; step < steps; ++step) {
    INFO("t = " << step * dt << " s: " << stepper.failure_detail());
    REQUIRE(stepper.step(passive, x, step * dt, dt) == StepStatus::ok);
    for (const contact::ContactConstraint& contact : stepper.contact_problem().contacts()) deepest = std::max(deepest, -contact.distance);
  }
  CHECK(stepper.statistics().solver_failures == 0);
  // Landing and lying, points of the limbs rest 10 to 30 um above the floor, beyond the touch
  // distance: a pair that touched in the last mini-step brings them into the first solve
  // (TimeStepper::lands_on_speculative_points) instead of a second solve whenever the first would
  // close them. Measured 695 contact solves in 713 mini-steps (912 when they waited for a second
  // solve); 10 % above one solve per mini-step fails.
  const StepperStatistics& counts = stepper.statistics();
  MESSAGE("humanoid over 3.5 s: " << counts.contact_solves << " contact solves in " << counts.substeps << " mini-steps");
  CHECK(counts.contact_solves <= counts.substeps + counts.substeps / 10);
  // The quick solver's last try at the end of its sweeps iterates on the modes
  // (PgsContactSolver::active_set_solves) before it hands a solve to Lemke: measured 5 of the 695
  // solves handed on (23 when that try did not iterate).
  MESSAGE("humanoid over 3.5 s: " << counts.solver_fallbacks << " solves answered by the fallback solvers");
  CHECK(counts.solver_fallbacks <= 10);
  // Rigid contact: measured 3.4e-5 m deepest (MuJoCo's soft contact sinks 7e-4 m).
  CHECK(deepest < 1e-3);
  // At rest: measured 5e-6 in |v| (rad/s and m/s mixed, every dof).
  CHECK(x.v.norm() < 1e-3);
  // The root free joint's height is the torso's (qpos[2] in both engines). MuJoCo's soft contact
  // still creeps (0.28 m, lowering 0.2 mm per 0.1 s at 3.5 s, |qvel| 0.26); partrace lies 2.9 mm
  // higher: 1 cm allows for the creep and the soft contact's sink.
  MujocoModel mujoco(*path);
  std::vector<double> mujoco_touch(description.bodies.size(), -1.0);
  for (long step = 0; step < steps; ++step) mujoco_step_recording_floor_contacts(mujoco, floor, mujoco_touch);
  // The same bodies touch the floor: the feet (measured 0.2069 s in partrace, MuJoCo's 0.210 s
  // step), the hands (1.2268 s, 1.240 s) and the head (1.4817 s, 1.500 s). partrace's time of
  // impact lies inside a step, MuJoCo's contact is seen at the next step's start: one step apart
  // at the first landing. From there the two fall along slightly different paths (rigid contact
  // against MuJoCo's soft contact, which lets bodies sink about 0.7 mm), so the hands land 2.7
  // steps apart and the head 3.7. The allowance grows the same way: 1, 3 and 4 steps. MuJoCo's own
  // hands time at 5 ms is 2.7 steps from its rigid limit (1.2265 s, below), against which
  // partrace's lies 0.05 steps off: the rigid limit is the converged oracle, this one bounds the
  // two engines' difference at the file's step.
  const std::map<std::string, double> allowed_steps{{"right_foot", 1.0}, {"left_foot", 1.0}, {"right_hand", 3.0}, {"left_hand", 3.0}, {"head", 4.0}};
  for (std::size_t b = 1; b < description.bodies.size(); ++b) {
    const std::string& name = description.bodies[b].name;
    INFO("body " << name << ": first floor contact partrace " << passive.first_touch[b] << " s, MuJoCo " << mujoco_touch[b] << " s");
    const auto allowed = allowed_steps.find(name);
    if (allowed == allowed_steps.end()) {
      CHECK(passive.first_touch[b] < 0.0);
      CHECK(mujoco_touch[b] < 0.0);
      continue;
    }
    CHECK(passive.first_touch[b] >= 0.0);
    CHECK(std::abs(passive.first_touch[b] - mujoco_touch[b]) <= allowed->second * dt + 1e-12);
    MESSAGE("humanoid at 5 ms, first floor contact of " << name << ": partrace " << passive.first_touch[b] << " s, MuJoCo " << mujoco_touch[b] << " s");
  }
  // Why the head lands 3.7 steps earlier: MuJoCo's own step and its soft contact. MuJoCo's head
  // time is not converged at 5 ms: with the file's contact it is 1.5000 s at 5 ms, 1.4950 at
  // 2.5 ms, 1.4920 at 1 ms, 1.4915 at 0.5 ms; partrace's is 1.4817 at 5 ms and 1.4819 at 2.5 ms.
  // MuJoCo's rigid limit: its contacts and joint limits at their stiffest (solref time constant of
  // two steps, the least MuJoCo accepts; solimp 0.99 0.99 0.001) at a 0.5 ms step, where its head
  // time has settled (1.4880 s at 1 ms, 1.4850 at 0.5 ms, 1.4833 and 1.4861 at 0.25 and 0.1 ms). Against
  // it every body's first floor contact lies within two of partrace's 5 ms steps: measured feet
  // 0.5 steps, hands 0.05, head 0.7.
  MujocoModel rigid(*path);
  const double fine_step = 5e-4;  // s
  rigid.model->opt.timestep = fine_step;
  for (int g = 0; g < rigid.model->ngeom; ++g) {
    rigid.model->geom_solref[mjNREF * g] = 2.0 * fine_step;
    for (int k = 0; k < 3; ++k) rigid.model->geom_solimp[mjNIMP * g + k] = k < 2 ? 0.99 : 0.001;
  }
  for (int j = 0; j < rigid.model->njnt; ++j) {
    rigid.model->jnt_solref[mjNREF * j] = 2.0 * fine_step;
    for (int k = 0; k < 2; ++k) rigid.model->jnt_solimp[mjNIMP * j + k] = 0.99;
  }
  std::vector<double> rigid_touch(description.bodies.size(), -1.0);
  for (long step = 0; step < std::lround(duration / fine_step); ++step) mujoco_step_recording_floor_contacts(rigid, floor, rigid_touch);
  for (std::size_t b = 1; b < description.bodies.size(); ++b) {
    const std::string& name = description.bodies[b].name;
    INFO("body " << name << ": first floor contact partrace " << passive.first_touch[b] << " s, MuJoCo's rigid limit " << rigid_touch[b] << " s");
    CHECK((passive.first_touch[b] < 0.0) == (rigid_touch[b] < 0.0));
    if (passive.first_touch[b] < 0.0) continue;
    CHECK(std::abs(passive.first_touch[b] - rigid_touch[b]) <= 2.0 * dt);
    MESSAGE("humanoid, first floor contact of " << name << ": partrace at 5 ms " << passive.first_touch[b] << " s, MuJoCo's rigid limit "
                                                 << rigid_touch[b] << " s (" << (passive.first_touch[b] - rigid_touch[b]) / dt << " steps)");
  }
  MESSAGE("humanoid torso height after " << duration << " s: partrace " << x.q(2) << " m, MuJoCo " << mujoco.data->qpos[2] << " m; deepest penetration "
                                          << deepest << " m; " << stepper.statistics().solver_fallbacks << " fallbacks");
  CHECK(x.q(2) < 0.4);  // lying, not standing (it starts at 1.5 m)
  CHECK(std::abs(x.q(2) - mujoco.data->qpos[2]) < 0.01);
}

TEST_CASE("mjcf: a contact-free 0.5 s humanoid trajectory integrated as MuJoCo's RK4 does agrees with MuJoCo's") {
  const std::optional<std::string> path = installed_humanoid();
  if (!path) {
    MESSAGE("skipped: MuJoCo's humanoid.xml (libmujoco-samples) is not installed");
    return;
  }
  compare_rk4_trajectory(*path, false);
}

TEST_CASE("mjcf: a chain of ball joints loads, accelerates and moves for 0.5 s as MuJoCo's does") {
  compare_with_mujoco(fixtures + "/ball_chain.xml");
  compare_rk4_trajectory(fixtures + "/ball_chain.xml", true);
}

#else

TEST_CASE("mjcf: comparisons with MuJoCo") { MESSAGE("skipped: MuJoCo is not installed (libmujoco-dev), so there is no oracle"); }

#endif

}  // namespace test_mjcf

namespace test_mjcf {

// benchmarks/mujoco/box_pyramid.xml loaded with room for its contact points (at most 8 per
// touching pair), for the pyramid tests below.
contact::ContactSettings pyramid_settings() {
  contact::ContactSettings settings;
  settings.max_contacts = 384;
  return settings;
}

// The pyramid loaded so, stepped passively from its file's pose at rest: the three tests' common
// start.
struct SteppedPyramid {
  mjcf::ModelDescription description = mjcf::load_model(std::string(PARTRACE_BENCHMARK_MJCF) + "/box_pyramid.xml");
  contact::ContactSettings settings = pyramid_settings();
  mjcf::ImportedWorld imported = mjcf::build_world(description, settings);
  TimeStepper<> stepper{imported.world};
  State x{description.default_qpos(), Eigen::VectorXd::Zero(description.nv())};
  Unactuated passive;

  // Step k (from time k dt, dt the file's timestep).
  StepStatus step(long k) { return stepper.step(passive, x, static_cast<double>(k) * description.timestep, description.timestep); }
};

// The 21-box pyramid of benchmarks/mujoco/box_pyramid.xml: one island of ~450 rows, statically
// indeterminate, whose steps the sweeps could not settle (each fell back to the tolerant sweeps).
// With the active-set solve iterating on its modes (PgsContactSolver::iterate_modes) every solve
// is answered without a fallback, the boxes stay put, and the ground carries the pyramid's
// weight: over a step the normal impulse on the ground is m g dt, to 1 %.
TEST_CASE("mjcf: a 21-box pyramid rests on exact active-set answers, its weight on the ground") {
  SteppedPyramid pyramid;
  const mjcf::ModelDescription& description = pyramid.description;
  const World& world = pyramid.imported.world;
  const TimeStepper<>& stepper = pyramid.stepper;
  const State& x = pyramid.x;
  const Eigen::VectorXd start = description.default_qpos();
  const double dt = description.timestep;
  const int ground = world.collision().geom_index("ground");
  std::vector<double> impulse(static_cast<std::size_t>(world.collision().geom_count()));
  double mass = 0.0;
  for (const Body& body : world.model().bodies) mass += body.inertia.mass();
  const long steps = 150;
  for (long k = 0; k < steps; ++k) REQUIRE(pyramid.step(k) == StepStatus::ok);
  stepper.normal_impulse_per_geom(impulse);
  const double weight_impulse = mass * world.model().gravity.norm() * dt;
  INFO("fallbacks " << stepper.statistics().solver_fallbacks << " of " << stepper.statistics().contact_solves << " solves; ground impulse "
                    << impulse[static_cast<std::size_t>(ground)] << " N s against m g dt " << weight_impulse);
  CHECK(stepper.statistics().solver_fallbacks == 0);
  CHECK(std::abs(impulse[static_cast<std::size_t>(ground)] - weight_impulse) <= 0.01 * weight_impulse);
  for (const Body& body : world.model().bodies) {
    const Eigen::Vector3d moved = x.q.segment<3>(body.q_index) - start.segment<3>(body.q_index);
    CHECK(moved.norm() < 1e-3);
  }
  // With three and more held rows per dof the active-set solve works in the dofs (Woodbury's
  // identity, PgsContactSolver::solve_held_rows_in_dofs), which alone leaves 2e-9 of the scale of
  // the cancelling terms on the held rows; its refinement step brings that to rounding.
  double worst = 0.0;
  int fewest_held = stepper.contact_problem().row_capacity();
  int checked = 0;
  for (long k = 0; k < 20; ++k) {
    REQUIRE(pyramid.step(steps + k) == StepStatus::ok);
    const test::HeldRowsError error = test::held_rows_error(stepper.contact_problem());
    if (error.sliding) continue;
    ++checked;
    worst = std::max(worst, error.worst);
    fewest_held = std::min(fewest_held, error.held);
  }
  CHECK(checked >= 10);
  CHECK(fewest_held >= 3 * description.nv());
  CHECK(worst <= 1e-13);
}

// The pyramid's one island of ~450 rows on 126 dofs is solved without forming G: the solvers
// take its products through S (ContactProblem::multiply_delassus) and its diagonal blocks from
// each contact's own block. Both are checked against J M^-1 J^T from a dense factorisation of
// the mass matrix (independently of the tree-sparse S), plus the regularisation; G formed on
// demand afterwards is the same operator; and the steps that never form it allocate nothing.
TEST_CASE("mjcf: the pyramid's island is solved through S without forming G, and S's products are J M^-1 J^T's") {
  SteppedPyramid pyramid;
  for (long k = 0; k < 30; ++k) REQUIRE(pyramid.step(k) == StepStatus::ok);
  {
    const test::AllocationCounter allocations;
    for (long k = 30; k < 40; ++k) REQUIRE(pyramid.step(k) == StepStatus::ok);
    CHECK(allocations.count() == 0);
  }
  const TimeStepper<>& stepper = pyramid.stepper;
  const contact::ContactProblem& problem = stepper.contact_problem();
  REQUIRE(problem.island_count() == 1);
  REQUIRE(problem.row_count() >= 400);
  CHECK_FALSE(problem.delassus_formed());
  const Eigen::MatrixXd J = problem.jacobian();
  Eigen::MatrixXd dense = J * stepper.data().mass_matrix.ldlt().solve(J.transpose());
  dense.diagonal() += problem.regularization();
  const double scale = dense.cwiseAbs().maxCoeff();
  const int rows = problem.row_count();
  Eigen::VectorXd impulse = problem.impulse();
  REQUIRE(impulse.cwiseAbs().maxCoeff() > 0.0);
  Eigen::VectorXd through_s(rows);
  Eigen::VectorXd dofs(problem.dof_count());
  problem.multiply_delassus(impulse, through_s, dofs);
  const Eigen::VectorXd expected = dense * impulse;
  CHECK((through_s - expected).cwiseAbs().maxCoeff() <= 1e-12 * scale * impulse.cwiseAbs().sum());
  double worst_diagonal = 0.0;
  for (int row = 0; row < rows; ++row) worst_diagonal = std::max(worst_diagonal, std::abs(problem.delassus_diagonal(row) - dense(row, row)));
  double worst_block = 0.0;
  for (int c = 0; c < problem.contact_count(); ++c) {
    const int tangent = problem.tangent_row(c);
    worst_block = std::max(worst_block, (problem.tangent_block(c) - dense.block<2, 2>(tangent, tangent)).cwiseAbs().maxCoeff());
  }
  CHECK(worst_diagonal <= 1e-12 * scale);
  CHECK(worst_block <= 1e-12 * scale);
  const Eigen::MatrixXd formed = problem.delassus();
  CHECK(problem.delassus_formed());
  CHECK((formed - dense).cwiseAbs().maxCoeff() <= 1e-12 * scale);
}

// While the pyramid settles some of its contacts slide, and the active-set system of those modes
// is solved in the dofs (PgsContactSolver::solve_sliding_modes_in_dofs, Woodbury's identity on
// the non-symmetric system) instead of by a dense elimination over its ~450 unknowns. A copy of
// such a step's problem is solved again from its warm start both ways: left unformed, through
// the dofs (G stays unformed), and with G formed, by the dense elimination; the two answers agree.
TEST_CASE("mjcf: the pyramid's sliding modes solved in the dofs agree with the dense elimination") {
  SteppedPyramid pyramid;
  const TimeStepper<>& stepper = pyramid.stepper;
  // The first step after which a loaded contact's friction lies on its polygon's boundary (the
  // solver's own test of a sliding mode).
  const contact::FrictionPolygon polygon(pyramid.settings.friction_edges);
  const auto slides = [&](const contact::ContactProblem& problem) {
    for (int c = 0; c < problem.active_contact_count(); ++c) {
      const double normal = problem.impulse()(problem.normal_row(c));
      const Eigen::Vector2d friction = problem.impulse().segment<2>(problem.tangent_row(c));
      if (normal > 0.0 && polygon.place(friction, problem.contacts()[c].friction * normal, 1e-9).kind != contact::FrictionPolygon::Place::inside) {
        return true;
      }
    }
    return false;
  };
  // A step whose G stayed unformed (its first steps' ~70 touching rows are eliminated densely,
  // which forms G: see PgsContactSolver::sliding_dofs_cost_less).
  const auto wanted = [&](const contact::ContactProblem& problem) { return slides(problem) && !problem.delassus_formed(); };
  long k = 0;
  for (; k < 300 && !wanted(stepper.contact_problem()); ++k) REQUIRE(pyramid.step(k) == StepStatus::ok);
  REQUIRE(wanted(stepper.contact_problem()));
  contact::ContactProblem through_dofs = stepper.contact_problem();
  contact::ContactProblem dense = stepper.contact_problem();
  (void)dense.delassus();  // formed: the dense elimination
  contact::PgsContactSolver dofs_solver(through_dofs);
  contact::PgsContactSolver dense_solver(dense);
  const contact::ContactSolveReport by_dofs = dofs_solver.solve(through_dofs);
  const contact::ContactSolveReport by_elimination = dense_solver.solve(dense);
  INFO("step " << k << ": " << through_dofs.active_row_count() << " rows");
  REQUIRE(by_dofs.solved);
  REQUIRE(by_elimination.solved);
  CHECK_FALSE(through_dofs.delassus_formed());
  // Both are eliminations of a system that the redundant corners, held apart only by the 1e-6
  // regularisation, make ill-conditioned (about 1e8): measured 7e-9 of the largest impulse apart
  // at step 7, against the solvers' acceptance of 1e-5.
  const Eigen::VectorXd difference = through_dofs.impulse() - dense.impulse();
  CHECK(difference.cwiseAbs().maxCoeff() <= 1e-7 * dense.impulse().cwiseAbs().maxCoeff());
}

}  // namespace test_mjcf
