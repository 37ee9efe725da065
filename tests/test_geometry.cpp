// Tests for the geometry layer (geometry.hpp): shapes, bounding boxes, the closed-form pair
// tests, GJK and MPR for general convex pairs, signed distance, the collision model and the
// broad phase. Expected values are worked out by hand from the geometry of each configuration;
// the closed-form tests are also checked against GJK on the same shapes.

#include "allocation_counter.hpp"

#include <doctest/doctest.h>

#include "partrace/geometry.hpp"
#include "partrace/math/quaternion.hpp"
#include "partrace/multibody/model_builder.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace test_geometry {

namespace {

using namespace partrace;
using namespace partrace::geometry;

constexpr double pi = 3.14159265358979323846;

Transform pose(const Vector3& translation, const Matrix3& rotation = Matrix3::Identity()) { return {rotation, translation}; }

ContactManifold contacts_of(const Shape& a, const Transform& X_WA, const Shape& b, const Transform& X_WB, double margin) {
  ContactManifold manifold;
  collide(a, X_WA, b, X_WB, margin, manifold);
  return manifold;
}

bool near(const Vector3& actual, const Vector3& expected, double tolerance = 1e-9) {
  return (actual - expected).norm() <= tolerance;
}

/// True when some point of `manifold` lies at `position`.
bool has_point_at(const ContactManifold& manifold, const Vector3& position, double tolerance = 1e-9) {
  for (const ContactPoint& point : manifold) {
    if (near(point.position, position, tolerance)) return true;
  }
  return false;
}

/// Uniform numbers from the raw output of std::mt19937_64, whose sequence the standard fixes.
class UniformDraw {
 public:
  explicit UniformDraw(std::uint64_t seed) : engine_(seed) {}
  double operator()(double low, double high) { return low + (high - low) * static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  Vector3 vector(double low, double high) { return {(*this)(low, high), (*this)(low, high), (*this)(low, high)}; }
  Matrix3 rotation() { return quaternion_exp(vector(-pi, pi)).toRotationMatrix(); }

 private:
  std::mt19937_64 engine_;
};

/// A sphere of `radius` described only by its support function.
Convex convex_ball(double radius) {
  return Convex::make([radius](const Vector3& d) -> Vector3 { return radius * d.normalized(); }, radius);
}

/// The general convex pair (GJK, MPR) on two bounded shapes, whatever closed form exists for them.
DistanceResult general_distance(const Shape& a, const Transform& X_WA, const Shape& b, const Transform& X_WB) {
  return std::visit(
      [&](const auto& shape_a, const auto& shape_b) -> DistanceResult {
        using A = std::decay_t<decltype(shape_a)>;
        using B = std::decay_t<decltype(shape_b)>;
        if constexpr (std::is_same_v<A, HalfSpace> || std::is_same_v<B, HalfSpace>) {
          throw std::logic_error("general_distance: a half-space has no support function");
        } else {
          return convex_signed_distance(shape_a, X_WA, shape_b, X_WB);
        }
      },
      a, b);
}

/// Checks one contact against its closed-form position, normal and distance.
void check_single(const ContactManifold& manifold, const Vector3& position, const Vector3& normal, double distance) {
  REQUIRE(manifold.count == 1);
  CHECK(manifold.points[0].distance == doctest::Approx(distance).epsilon(1e-12));
  CHECK(near(manifold.points[0].normal, normal));
  CHECK(near(manifold.points[0].position, position));
}

}  // namespace

TEST_CASE("shape factories validate and name the field and value") {
  CHECK_THROWS_WITH_AS(Box::from_size({-0.1, 1.0, 1.0}), "Box: size.x must be positive and finite, got -0.1", std::invalid_argument);
  CHECK_THROWS_WITH_AS(Box::make({1.0, 0.0, 1.0}), "Box: half_extents.y must be positive and finite, got 0", std::invalid_argument);
  CHECK_THROWS_WITH_AS(Sphere::make(std::nan("")), "Sphere: radius must be positive and finite, got nan", std::invalid_argument);
  CHECK_THROWS_WITH_AS(Cylinder::make(0.1, -2.0), "Cylinder: half_length must be positive and finite, got -2", std::invalid_argument);
  CHECK_THROWS_WITH_AS(Capsule::make(0.1, -1.0), "Capsule: half_length must be non-negative and finite, got -1", std::invalid_argument);
  CHECK_THROWS_WITH_AS(DiskEdge::make(0.0), "DiskEdge: radius must be positive and finite, got 0", std::invalid_argument);
  CHECK_THROWS_WITH_AS(Convex::make({}, 1.0), doctest::Contains("Convex: support"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Convex::make([](const Vector3& d) -> Vector3 { return 2.0 * d.normalized(); }, 1.0),
                       doctest::Contains("outside bounding_radius 1"), std::invalid_argument);
  CHECK_NOTHROW(Capsule::make(0.1, 0.0));
  CHECK(Box::from_size({1.0, 2.0, 3.0}).half_extents == Vector3(0.5, 1.0, 1.5));
}

TEST_CASE("support points, bounding radii and names") {
  CHECK(support(Box::make({1.0, 2.0, 3.0}), {-1.0, 0.5, 2.0}) == Vector3(-1.0, 2.0, 3.0));
  CHECK(near(support(Sphere::make(2.0), {0.0, 3.0, 4.0}), {0.0, 1.2, 1.6}));
  CHECK(near(support(Capsule::make(0.5, 1.0), {0.0, 0.0, -2.0}), {0.0, 0.0, -1.5}));
  CHECK(near(support(Cylinder::make(0.5, 1.0), {3.0, 4.0, 1.0}), {0.3, 0.4, 1.0}));
  CHECK(near(support(DiskEdge::make(2.0), {0.0, -1.0, 5.0}), {0.0, -2.0, 0.0}));
  CHECK_THROWS_AS(support(HalfSpace{}, Vector3::UnitZ()), std::invalid_argument);
  CHECK(bounding_radius(Box::make({1.0, 2.0, 2.0})) == doctest::Approx(3.0));
  CHECK(bounding_radius(Capsule::make(0.5, 1.0)) == doctest::Approx(1.5));
  CHECK(bounding_radius(Cylinder::make(3.0, 4.0)) == doctest::Approx(5.0));
  CHECK(std::isinf(bounding_radius(HalfSpace{})));
  CHECK(shape_name(HalfSpace{}) == "half-space");
  CHECK(shape_name(convex_ball(1.0)) == "convex");
}

TEST_CASE("world bounding boxes are tight") {
  UniformDraw draw(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Transform X = pose(draw.vector(-1.0, 1.0), draw.rotation());
    // Box: the corners attain the bound.
    const Box box = Box::make({0.3, 0.5, 0.7});
    Vector3 low = Vector3::Constant(1e9), high = Vector3::Constant(-1e9);
    for (int corner = 0; corner < 8; ++corner) {
      const Vector3 sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
      const Vector3 p = X.apply(sign.cwiseProduct(box.half_extents));
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    const Aabb box_bound = world_aabb(box, X);
    CHECK(near(box_bound.min, low));
    CHECK(near(box_bound.max, high));
    // Cylinder, capsule, disk: the bound along each axis is the support value along that axis.
    for (const Shape& shape : {Shape(Cylinder::make(0.4, 0.6)), Shape(Capsule::make(0.2, 0.5)), Shape(DiskEdge::make(0.8))}) {
      const Aabb bound = world_aabb(shape, X);
      for (int i = 0; i < 3; ++i) {
        const Vector3 axis = X.rotation.transpose() * Vector3::Unit(i);
        CHECK(bound.max(i) == doctest::Approx(X.apply(support(shape, axis))(i)));
        CHECK(bound.min(i) == doctest::Approx(X.apply(support(shape, -axis))(i)));
      }
    }
  }
  const Aabb ground = world_aabb(HalfSpace{}, pose({0.0, 0.0, -0.5}));
  CHECK(ground.max.z() == -0.5);
  CHECK(std::isinf(ground.min.z()));
  CHECK(std::isinf(ground.max.x()));
  const Aabb ramp = world_aabb(HalfSpace{}, pose(Vector3::Zero(), rotation_y(0.2)));
  CHECK(std::isinf(ramp.max.z()));
  const Aabb unit{Vector3::Zero(), Vector3::Ones()};
  CHECK(unit.overlaps({Vector3::Ones(), Vector3::Constant(2.0)}));
  CHECK_FALSE(unit.overlaps({Vector3::Constant(1.1), Vector3::Constant(2.0)}));
  CHECK(unit.inflated(0.05).overlaps(Aabb{Vector3::Constant(1.1), Vector3::Constant(2.0)}.inflated(0.05)));
}

TEST_CASE("a full manifold keeps the deepest points") {
  ContactManifold manifold;
  for (int i = 0; i < 12; ++i) manifold.add({Vector3::Zero(), Vector3::UnitZ(), static_cast<double>((i * 5) % 12)});
  REQUIRE(manifold.count == ContactManifold::capacity);
  for (const ContactPoint& point : manifold) CHECK(point.distance < 8.0);
  CHECK(manifold.deepest().distance == 0.0);
  manifold.clear();
  CHECK(manifold.empty());
}

TEST_CASE("sphere against half-space: the normal points from the sphere into the ground") {
  const Sphere sphere = Sphere::make(0.5);
  for (const double height : {0.7, 0.5, 0.4}) {  // separated, touching, penetrating
    const ContactManifold above = contacts_of(sphere, pose({1.0, 2.0, height}), HalfSpace{}, {}, 0.25);
    check_single(above, {1.0, 2.0, 0.5 * (height - 0.5)}, -Vector3::UnitZ(), height - 0.5);
    const ContactManifold swapped = contacts_of(HalfSpace{}, {}, sphere, pose({1.0, 2.0, height}), 0.25);
    check_single(swapped, {1.0, 2.0, 0.5 * (height - 0.5)}, Vector3::UnitZ(), height - 0.5);
  }
  CHECK(contacts_of(sphere, pose({0.0, 0.0, 0.8}), HalfSpace{}, {}, 0.25).empty());
  // A ramp tilted by 0.3 rad about y, its plane through (0, 0, 1).
  const Transform ramp = pose({0.0, 0.0, 1.0}, rotation_y(0.3));
  const Vector3 n = ramp.rotation.col(2);
  const Vector3 centre = ramp.translation + 0.45 * n + Vector3(0.0, 0.7, 0.0);
  check_single(contacts_of(sphere, pose(centre), HalfSpace{}, ramp, 0.0), centre - 0.475 * n, -n, -0.05);
}

TEST_CASE("sphere against sphere, capsule and box") {
  const Vector3 c(0.3, -0.2, 0.1);
  const Vector3 u = Vector3(2.0, 1.0, -2.0) / 3.0;
  for (const double gap : {0.1, 0.0, -0.05}) {
    const Vector3 other = c + (0.5 + 0.3 + gap) * u;
    check_single(contacts_of(Sphere::make(0.5), pose(c), Sphere::make(0.3), pose(other), 0.2), c + (0.5 + 0.5 * gap) * u, u, gap);
  }
  // Capsule along x through the origin; the sphere above its segment and beyond its end.
  const Capsule capsule = Capsule::make(0.2, 1.0);
  const Transform X_capsule = pose(Vector3::Zero(), rotation_y(pi / 2));
  check_single(contacts_of(Sphere::make(0.1), pose({0.4, 0.0, 0.35}), capsule, X_capsule, 0.1), {0.4, 0.0, 0.225},
               -Vector3::UnitZ(), 0.05);
  check_single(contacts_of(Sphere::make(0.1), pose({1.5, 0.0, 0.0}), capsule, X_capsule, 0.5), {1.3, 0.0, 0.0},
               -Vector3::UnitX(), 0.2);
  // Box with half extents (0.5, 0.4, 0.3) at a rotated pose: face, corner and inside cases.
  const Box box = Box::make({0.5, 0.4, 0.3});
  const Transform X_box = pose({0.1, 0.2, 0.3}, rotation_z(0.4) * rotation_x(0.3));
  const Vector3 x_axis = X_box.rotation.col(0);
  check_single(contacts_of(Sphere::make(0.1), pose(X_box.apply({0.7, 0.1, 0.0})), box, X_box, 0.2),
               X_box.apply({0.55, 0.1, 0.0}), -x_axis, 0.1);
  const Vector3 corner_offset(0.1, 0.1, 0.1);
  const Vector3 corner = X_box.apply(box.half_extents);
  const ContactManifold at_corner = contacts_of(Sphere::make(0.1), pose(X_box.apply(box.half_extents + corner_offset)), box, X_box, 0.2);
  REQUIRE(at_corner.count == 1);
  CHECK(at_corner.points[0].distance == doctest::Approx(std::sqrt(0.03) - 0.1));
  CHECK(near(at_corner.points[0].point_on_b(), corner));
  const ContactManifold inside = contacts_of(Sphere::make(0.1), pose(X_box.apply({0.45, 0.0, 0.0})), box, X_box, 0.0);
  check_single(inside, X_box.apply({0.45, 0.0, 0.0}) + 0.5 * (0.05 - 0.1) * x_axis, -x_axis, -0.15);
  CHECK(near(inside.points[0].point_on_b(), X_box.apply({0.5, 0.0, 0.0})));
}

TEST_CASE("sphere against cylinder and disk edge") {
  const Cylinder cylinder = Cylinder::make(0.3, 0.5);
  const Transform X = pose({0.2, 0.0, 0.1}, rotation_x(0.5));
  const Vector3 x = X.rotation.col(0), z = X.rotation.col(2);
  const Sphere ball = Sphere::make(0.1);
  check_single(contacts_of(ball, pose(X.apply({0.5, 0.0, 0.1})), cylinder, X, 0.2), X.apply({0.35, 0.0, 0.1}), -x, 0.1);
  check_single(contacts_of(ball, pose(X.apply({0.1, 0.0, 0.7})), cylinder, X, 0.2), X.apply({0.1, 0.0, 0.55}), -z, 0.1);
  const ContactManifold rim = contacts_of(ball, pose(X.apply({0.4, 0.0, 0.6})), cylinder, X, 0.2);
  REQUIRE(rim.count == 1);
  CHECK(rim.points[0].distance == doctest::Approx(std::sqrt(0.02) - 0.1));
  CHECK(near(rim.points[0].point_on_b(), X.apply({0.3, 0.0, 0.5})));
  check_single(contacts_of(ball, pose(X.apply({0.0, 0.0, 0.45})), cylinder, X, 0.0), X.apply({0.0, 0.0, 0.425}), -z, -0.15);

  const DiskEdge disk = DiskEdge::make(0.5);
  check_single(contacts_of(ball, pose(X.apply({0.2, 0.0, 0.3})), disk, X, 0.3), X.apply({0.2, 0.0, 0.1}), -z, 0.2);
  const ContactManifold beside = contacts_of(ball, pose(X.apply({0.8, 0.0, 0.4})), disk, X, 0.5);
  REQUIRE(beside.count == 1);
  CHECK(beside.points[0].distance == doctest::Approx(0.4));
  CHECK(near(beside.points[0].point_on_b(), X.apply({0.5, 0.0, 0.0})));
}

TEST_CASE("capsule against capsule: crossing, parallel and intersecting segments") {
  const Capsule capsule = Capsule::make(0.1, 1.0);
  const Transform along_x = pose(Vector3::Zero(), rotation_y(pi / 2));
  for (const double height : {0.25, 0.2, 0.15}) {
    const Transform along_y = pose({0.0, 0.0, height}, rotation_x(pi / 2));
    check_single(contacts_of(capsule, along_x, capsule, along_y, 0.1), {0.0, 0.0, 0.5 * height}, Vector3::UnitZ(), height - 0.2);
  }
  // Crossing segments that meet: pushed apart along their common perpendicular.
  const ContactManifold crossing = contacts_of(capsule, along_x, capsule, pose(Vector3::Zero(), rotation_x(pi / 2)), 0.0);
  REQUIRE(crossing.count == 1);
  CHECK(crossing.points[0].distance == doctest::Approx(-0.2));
  CHECK(std::abs(crossing.points[0].normal.z()) == doctest::Approx(1.0));
  // Parallel capsules overlapping on x in [-0.5, 1]: one point at each end of the overlap.
  const ContactManifold parallel = contacts_of(capsule, along_x, capsule, pose({0.5, 0.0, 0.19}, rotation_y(pi / 2)), 0.0);
  REQUIRE(parallel.count == 2);
  CHECK(has_point_at(parallel, {-0.5, 0.0, 0.095}));
  CHECK(has_point_at(parallel, {1.0, 0.0, 0.095}));
  for (const ContactPoint& point : parallel) CHECK(point.distance == doctest::Approx(-0.01));
}

TEST_CASE("capsule against half-space: both segment ends") {
  const Capsule capsule = Capsule::make(0.1, 0.5);
  const double tilt = 0.2;
  const ContactManifold manifold = contacts_of(capsule, pose({0.0, 0.0, 0.15}, rotation_y(pi / 2 + tilt)), HalfSpace{}, {}, 0.5);
  REQUIRE(manifold.count == 2);
  for (const double end : {-0.5, 0.5}) {
    const double end_height = 0.15 - end * std::sin(tilt);
    CHECK(has_point_at(manifold, {end * std::cos(tilt), 0.0, 0.5 * (end_height - 0.1)}));
  }
  CHECK(manifold.deepest().distance == doctest::Approx(0.15 - 0.5 * std::sin(tilt) - 0.1));
}

TEST_CASE("box on a plane gives four bottom corners and a tilted box the deepest corner") {
  const Box box = Box::make({0.5, 0.3, 0.2});
  const ContactManifold resting = contacts_of(box, pose({1.0, 0.0, 0.19}), HalfSpace{}, {}, 0.01);
  REQUIRE(resting.count == 4);
  for (const double x : {0.5, 1.5}) {
    for (const double y : {-0.3, 0.3}) CHECK(has_point_at(resting, {x, y, -0.005}));
  }
  for (const ContactPoint& point : resting) {
    CHECK(point.distance == doctest::Approx(-0.01));
    CHECK(near(point.normal, -Vector3::UnitZ()));
  }
  // Tilted by 0.3 rad about y: the corners (+0.5, +-0.3, -0.2) are lowest.
  const double tilt = 0.3;
  const Transform X = pose({0.0, 0.0, 0.35}, rotation_y(tilt));
  const ContactManifold tilted = contacts_of(box, X, HalfSpace{}, {}, 0.1);
  REQUIRE(tilted.count == 2);
  const double lowest = 0.35 - 0.5 * std::sin(tilt) - 0.2 * std::cos(tilt);
  CHECK(tilted.deepest().distance == doctest::Approx(lowest));
  CHECK(near(tilted.deepest().point_on_a(), X.apply({0.5, tilted.deepest().position.y() > 0 ? 0.3 : -0.3, -0.2})));
  CHECK(signed_distance(box, X, HalfSpace{}, {}).distance == doctest::Approx(lowest));
}

TEST_CASE("cylinder on a plane: two points on its side, at least three upright") {
  const Cylinder cylinder = Cylinder::make(0.3, 0.5);
  const ContactManifold side = contacts_of(cylinder, pose({0.0, 0.0, 0.299}, rotation_y(pi / 2)), HalfSpace{}, {}, 0.01);
  REQUIRE(side.count == 2);
  CHECK(has_point_at(side, {0.5, 0.0, -0.0005}));
  CHECK(has_point_at(side, {-0.5, 0.0, -0.0005}));
  const ContactManifold upright = contacts_of(cylinder, pose({0.0, 0.0, 0.499}), HalfSpace{}, {}, 0.01);
  CHECK(upright.count >= 3);
  for (const ContactPoint& point : upright) {
    CHECK(point.distance == doctest::Approx(-0.001));
    CHECK(std::hypot(point.position.x(), point.position.y()) == doctest::Approx(0.3));
  }
  // Tilted by 0.4 rad: the lowest rim point of the bottom face.
  const double tilt = 0.4;
  const Transform X = pose({0.0, 0.0, 1.0}, rotation_x(tilt));
  const double lowest = 1.0 - 0.5 * std::cos(tilt) - 0.3 * std::sin(tilt);
  const ContactManifold tilted = contacts_of(cylinder, X, HalfSpace{}, {}, 10.0);
  CHECK(tilted.deepest().distance == doctest::Approx(lowest));
  CHECK(near(tilted.deepest().point_on_a(), X.apply({0.0, -0.3, -0.5})));
}

TEST_CASE("disk edge on a tilted half-space touches at the analytically lowest rim point") {
  const DiskEdge disk = DiskEdge::make(0.4);
  const Transform ramp = pose({0.0, 0.0, 0.2}, rotation_y(0.25) * rotation_x(-0.1));
  const Vector3 n = ramp.rotation.col(2);
  const Transform X = pose({0.3, -0.2, 0.5}, rotation_x(1.3) * rotation_z(0.4));
  const Vector3 axis = X.rotation.col(2);
  const Vector3 downhill = -(n - n.dot(axis) * axis).normalized();
  const Vector3 lowest_point = X.translation + 0.4 * downhill;
  const double height = n.dot(X.translation - ramp.translation) - 0.4 * std::sqrt(1.0 - n.dot(axis) * n.dot(axis));
  const ContactManifold manifold = contacts_of(disk, X, HalfSpace{}, ramp, 1.0);
  REQUIRE(manifold.count == 1);
  CHECK(manifold.points[0].distance == doctest::Approx(height));
  CHECK(near(manifold.points[0].point_on_a(), lowest_point));
  CHECK(near(manifold.points[0].normal, -n));
  // Lying flat on the ground: at least three rim points.
  const ContactManifold flat = contacts_of(disk, pose({0.0, 0.0, 0.001}), HalfSpace{}, {}, 0.01);
  CHECK(flat.count >= 3);
  for (const ContactPoint& point : flat) CHECK(point.distance == doctest::Approx(0.001));
}

TEST_CASE("box on box: face clipping gives the contact patch") {
  // A small box on a large one, offset and rotated about z: its four bottom corners.
  const Box large = Box::make({1.0, 1.0, 0.5});
  const Box small = Box::make({0.3, 0.2, 0.25});
  const Transform X_small = pose({0.2, 0.1, 0.74}, rotation_z(0.7));
  const ContactManifold on_large = contacts_of(large, {}, small, X_small, 0.005);
  REQUIRE(on_large.count == 4);
  for (const double x : {-0.3, 0.3}) {
    for (const double y : {-0.2, 0.2}) {
      CHECK(has_point_at(on_large, X_small.apply({x, y, -0.25}) + Vector3(0.0, 0.0, 0.005)));
    }
  }
  for (const ContactPoint& point : on_large) {
    CHECK(point.distance == doctest::Approx(-0.01));
    CHECK(near(point.normal, Vector3::UnitZ()));
  }
  // Equal boxes offset in x and y: the corners of the overlap rectangle x in [-0.2, 0.5], y in [-0.3, 0.5].
  const Box cube = Box::make({0.5, 0.5, 0.5});
  const ContactManifold offset = contacts_of(cube, {}, cube, pose({0.3, 0.2, 0.99}), 0.0);
  REQUIRE(offset.count == 4);
  for (const double x : {-0.2, 0.5}) {
    for (const double y : {-0.3, 0.5}) CHECK(has_point_at(offset, {x, y, 0.495}));
  }
  // Swapping the boxes keeps the points and flips the normal.
  const ContactManifold swapped = contacts_of(cube, pose({0.3, 0.2, 0.99}), cube, {}, 0.0);
  REQUIRE(swapped.count == 4);
  for (const ContactPoint& point : swapped) CHECK(near(point.normal, -Vector3::UnitZ()));
  // A quarter turn about z stacks a square on a square: four points.
  CHECK(contacts_of(cube, {}, cube, pose({0.0, 0.0, 0.99}, rotation_z(pi / 2)), 0.0).count == 4);
  // Speculative: a 5 mm gap is reported within a 1 cm margin, not within 1 mm.
  CHECK(contacts_of(cube, {}, cube, pose({0.0, 0.0, 1.005}), 0.01).count == 4);
  CHECK(contacts_of(cube, {}, cube, pose({0.0, 0.0, 1.005}), 0.001).empty());
}

TEST_CASE("box on box: crossed edges give one point between them") {
  const Box cube = Box::make({0.5, 0.5, 0.5});
  const double reach = 0.5 * std::sqrt(2.0);  // half diagonal: the top edge of a cube turned 45 degrees
  for (const double gap : {0.02, -0.01}) {
    const Transform X_a = pose(Vector3::Zero(), rotation_y(pi / 4));
    const Transform X_b = pose({0.0, 0.0, 2.0 * reach + gap}, rotation_x(pi / 4));
    const ContactManifold manifold = contacts_of(cube, X_a, cube, X_b, 0.05);
    check_single(manifold, {0.0, 0.0, reach + 0.5 * gap}, Vector3::UnitZ(), gap);
    CHECK(signed_distance(cube, X_a, cube, X_b).distance == doctest::Approx(gap));
  }
}

TEST_CASE("GJK distance and MPR depth of convex spheres given by support functions") {
  UniformDraw draw(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector3 c1 = draw.vector(-1.0, 1.0);
    const Vector3 direction = draw.vector(-1.0, 1.0).normalized();
    const Transform X1 = pose(c1, draw.rotation());
    const Transform X2 = pose(c1 + 1.2 * direction, draw.rotation());
    const DistanceResult apart = signed_distance(convex_ball(0.3), X1, convex_ball(0.5), X2);
    CHECK(apart.distance == doctest::Approx(1.2 - 0.3 - 0.5).epsilon(1e-6));
    CHECK(near(apart.normal, direction, 1e-6));
    CHECK(near(apart.point_on_a, c1 + 0.3 * direction, 1e-6));
    CHECK(near(apart.point_on_b, c1 + 0.7 * direction, 1e-6));
    const Transform X3 = pose(c1 + 0.7 * direction, draw.rotation());
    const DistanceResult overlapping = signed_distance(convex_ball(0.5), X1, convex_ball(0.4), X3);
    CHECK(std::abs(overlapping.distance - (0.7 - 0.9)) < 1e-4);
    CHECK(near(overlapping.normal, direction, 1e-4));
    const ContactManifold contact = contacts_of(convex_ball(0.5), X1, convex_ball(0.4), X3, 0.0);
    REQUIRE(contact.count == 1);
    CHECK(near(contact.points[0].position, c1 + 0.4 * direction, 1e-4));
  }
}

TEST_CASE("overlapping general pairs report the least-penetration depth and normal") {
  // A convex ball has no closed form, but a Sphere of the same radius does. Overlaps off the
  // centre line (near edges and corners) are where MPR's own direction is furthest off.
  UniformDraw draw(31);
  const Shape ball = convex_ball(0.3);
  const std::vector<Shape> others = {Box::make({0.2, 0.3, 0.4}), Cylinder::make(0.25, 0.35), DiskEdge::make(0.35)};
  int overlaps = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Shape& other = others[trial % others.size()];
    const Transform X_ball = pose(draw.vector(-0.3, 0.3), draw.rotation());
    const Transform X_other = pose(X_ball.translation + draw(0.3, 0.8) * draw.vector(-1.0, 1.0).normalized(), draw.rotation());
    const DistanceResult exact = signed_distance(Sphere::make(0.3), X_ball, other, X_other);
    if (!(exact.distance < 0.0 && exact.distance > -0.05)) continue;
    ++overlaps;
    const DistanceResult general = signed_distance(ball, X_ball, other, X_other);
    INFO("ball / ", shape_name(other), ", trial ", trial);
    CHECK(general.distance == doctest::Approx(exact.distance).epsilon(1e-6));
    CHECK(near(general.normal, exact.normal, 1e-4));
    CHECK(near(general.point_on_a, exact.point_on_a, 1e-4));
  }
  CHECK(overlaps > 100);
}

TEST_CASE("cylinder against box by GJK and MPR") {
  const Cylinder cylinder = Cylinder::make(0.5, 1.0);
  const Box box = Box::make({0.5, 0.5, 0.5});
  // Side of an upright cylinder facing a box face: gap 0.2 along x, then 0.1 deep.
  const DistanceResult apart = signed_distance(cylinder, {}, box, pose({1.2, 0.0, 0.3}));
  CHECK(apart.distance == doctest::Approx(0.2).epsilon(1e-9));
  CHECK(near(apart.normal, Vector3::UnitX(), 1e-9));
  CHECK(apart.point_on_a.x() == doctest::Approx(0.5));
  const DistanceResult overlapping = signed_distance(cylinder, {}, box, pose({0.9, 0.0, 0.0}));
  CHECK(std::abs(overlapping.distance + 0.1) < 1e-4);
  CHECK(near(overlapping.normal, Vector3::UnitX(), 1e-4));
  // A cylinder lying along y on a box (the cylinder is A, so the normal points down).
  const Box slab = Box::make({1.0, 1.0, 0.5});
  const Transform lying = pose({0.1, 0.0, 0.85}, rotation_x(pi / 2));
  // Every point of the cylinder's lowest line is closest; any one of them will do.
  const ContactManifold resting = contacts_of(Cylinder::make(0.3, 0.6), lying, slab, {}, 0.1);
  REQUIRE(resting.count == 1);
  CHECK(resting.points[0].distance == doctest::Approx(0.05).epsilon(1e-9));
  CHECK(near(resting.points[0].normal, -Vector3::UnitZ(), 1e-9));
  CHECK(resting.points[0].position.x() == doctest::Approx(0.1));
  CHECK(resting.points[0].position.z() == doctest::Approx(0.525));
  CHECK(std::abs(resting.points[0].position.y()) <= 0.6 + 1e-9);
  const ContactManifold pressed = contacts_of(Cylinder::make(0.3, 0.6), pose({0.0, 0.0, 0.78}, rotation_x(pi / 2)), slab, {}, 0.0);
  REQUIRE(pressed.count == 1);
  CHECK(std::abs(pressed.points[0].distance + 0.02) < 1e-4);
  CHECK(near(pressed.points[0].normal, -Vector3::UnitZ(), 1e-4));
}

TEST_CASE("closed-form pair tests agree with GJK, and signed_distance with collide") {
  UniformDraw draw(23);
  const std::vector<Shape> shapes = {Sphere::make(0.3), Box::make({0.2, 0.3, 0.4}), Cylinder::make(0.25, 0.35),
                                     Capsule::make(0.15, 0.3), DiskEdge::make(0.35)};
  // A half-space is checked against a huge box whose top face is its boundary plane.
  const Box huge = Box::make(Vector3::Constant(100.0));
  for (int trial = 0; trial < 40; ++trial) {
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      for (std::size_t j = 0; j < shapes.size(); ++j) {
        const Transform X_a = pose(draw.vector(-0.5, 0.5), draw.rotation());
        const Transform X_b = pose(X_a.translation + draw(1.2, 1.6) * draw.vector(-1.0, 1.0).normalized(), draw.rotation());
        const DistanceResult exact = signed_distance(shapes[i], X_a, shapes[j], X_b);
        const DistanceResult by_gjk = general_distance(shapes[i], X_a, shapes[j], X_b);
        INFO("pair ", shape_name(shapes[i]), " / ", shape_name(shapes[j]), ", trial ", trial);
        REQUIRE(exact.distance > 0.0);
        CHECK(exact.distance == doctest::Approx(by_gjk.distance).epsilon(1e-7));
        CHECK(near(exact.point_on_b, exact.point_on_a + exact.distance * exact.normal, 1e-9));
        // Separated boxes are measured along the separating axis by collide (a bound), exactly by GJK.
        if (i == 1 && j == 1) continue;
        const ContactManifold manifold = contacts_of(shapes[i], X_a, shapes[j], X_b, 10.0);
        REQUIRE_FALSE(manifold.empty());
        CHECK(manifold.deepest().distance == doctest::Approx(exact.distance).epsilon(1e-9));
      }
      const Transform X_ground = pose(draw.vector(-0.5, 0.5), draw.rotation());
      const Transform X_shape = pose(X_ground.translation + draw(0.7, 1.0) * X_ground.rotation.col(2), draw.rotation());
      const DistanceResult above = signed_distance(shapes[i], X_shape, HalfSpace{}, X_ground);
      const DistanceResult to_box = general_distance(shapes[i], X_shape, huge, X_ground * pose({0.0, 0.0, -100.0}));
      INFO("half-space with ", shape_name(shapes[i]), ", trial ", trial);
      CHECK(above.distance == doctest::Approx(to_box.distance).epsilon(1e-7));
      CHECK(near(above.normal, -X_ground.rotation.col(2), 1e-9));
      CHECK(signed_distance(HalfSpace{}, X_ground, shapes[i], X_shape).distance == doctest::Approx(above.distance));
    }
  }
  CHECK_THROWS_AS(signed_distance(HalfSpace{}, {}, HalfSpace{}, {}), std::invalid_argument);
  CHECK(contacts_of(HalfSpace{}, {}, HalfSpace{}, pose({0.0, 0.0, 1.0}), 1.0).empty());
  CHECK_THROWS_WITH_AS(contacts_of(Sphere::make(1.0), {}, HalfSpace{}, {}, -0.1), "collide: margin must be non-negative, got -0.1",
                       std::invalid_argument);
}

namespace {

/// base (free) -> thigh (revolute) -> shin (revolute), and other (free).
Model leg_model() {
  const SpatialInertia inertia = solid_sphere(1000.0, 0.05);
  ModelBuilder builder;
  builder.add_body("base", "world", JointSpec::free("base_joint"), inertia);
  builder.add_body("thigh", "base", JointSpec::revolute("hip", Vector3::UnitY()), inertia);
  builder.add_body("shin", "thigh", JointSpec::revolute("knee", Vector3::UnitY()), inertia);
  builder.add_body("other", "world", JointSpec::free("other_joint"), inertia);
  return builder.build();
}

}  // namespace

TEST_CASE("collision model: candidate pairs obey bodies, joints, groups and exclusions") {
  const Model model = leg_model();
  CollisionModel collision(model);
  const int base = model.body_index("base"), thigh = model.body_index("thigh");
  const int shin = model.body_index("shin"), other = model.body_index("other");
  collision.add({.name = "ground", .body = world_index, .shape = HalfSpace{}, .group = 3});
  collision.add({.name = "wall", .body = world_index, .X_BG = pose({2.0, 0.0, 0.0}), .shape = Box::make({0.1, 1.0, 1.0})});
  collision.add({.name = "base_box", .body = base, .shape = Box::make({0.2, 0.2, 0.1})});
  collision.add({.name = "base_sphere", .body = base, .shape = Sphere::make(0.1)});
  collision.add({.name = "thigh_capsule", .body = thigh, .shape = Capsule::make(0.05, 0.2)});
  collision.add({.name = "shin_capsule", .body = shin, .shape = Capsule::make(0.05, 0.2)});
  collision.add({.name = "other_sphere", .body = other, .shape = Sphere::make(0.1), .group = 2, .mask = 2});
  collision.exclude_pair("shin_capsule", "base_box");
  CHECK_THROWS_AS(collision.candidate_pairs(), std::logic_error);
  collision.finalize();
  const std::vector<GeomPair> expected = {{0, 2}, {0, 3}, {0, 4}, {0, 5}, {0, 6}, {1, 2}, {1, 3}, {1, 4}, {1, 5}, {3, 5}};
  CHECK(collision.candidate_pairs() == expected);
  CHECK(collision.geom_index("shin_capsule") == 5);
  CHECK_THROWS_WITH_AS(collision.geom_index("knee"), "CollisionModel: no geom named 'knee'", std::invalid_argument);
  collision.exclude_pair("ground", "nothing");
  CHECK_THROWS_WITH_AS(collision.finalize(), doctest::Contains("'nothing'"), std::invalid_argument);
}

TEST_CASE("collision model: bad geoms are rejected with the geom and field named") {
  const Model model = leg_model();
  CollisionModel collision(model);
  collision.add({.name = "foot", .body = 2, .shape = DiskEdge::make(0.1)});
  CHECK_THROWS_WITH_AS(collision.add({.name = "foot", .shape = Sphere::make(0.1)}), "CollisionModel: geom 'foot' is defined twice",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "", .shape = Sphere::make(0.1)}), doctest::Contains("empty name"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "lost", .body = 4, .shape = Sphere::make(0.1)}), doctest::Contains("'lost': body index 4"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "thin", .shape = Sphere{-1.0}}),
                       "CollisionModel: geom 'thin': Sphere: radius must be positive and finite, got -1", std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "skew", .X_BG = pose(Vector3::Zero(), 2.0 * Matrix3::Identity()), .shape = Sphere::make(0.1)}),
                       doctest::Contains("'skew': X_BG.rotation is not a proper rotation"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "mirror", .X_BG = pose(Vector3::Zero(), -Matrix3::Identity()), .shape = Sphere::make(0.1)}),
                       doctest::Contains("'mirror': X_BG.rotation"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "far", .X_BG = pose({std::numeric_limits<double>::infinity(), 0.0, 0.0}), .shape = Sphere::make(0.1)}),
                       "CollisionModel: geom 'far': X_BG is not finite", std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "ice", .shape = Sphere::make(0.1), .material = {.friction = -0.5}}),
                       "CollisionModel: geom 'ice': material.friction must be non-negative and finite, got -0.5", std::invalid_argument);
  CHECK_THROWS_WITH_AS(collision.add({.name = "rubber", .shape = Sphere::make(0.1), .material = {.restitution = 1.5}}),
                       "CollisionModel: geom 'rubber': material.restitution must be in [0, 1], got 1.5", std::invalid_argument);
  CHECK(collision.geom_count() == 1);
}

namespace {

/// Three balls on free bodies over the ground.
struct BallScene {
  Model model = leg_model();
  CollisionModel collision{model};
  std::vector<Transform> body_poses;
  std::vector<Transform> geom_poses;

  BallScene() {
    collision.add({.name = "ground", .shape = HalfSpace{}});
    collision.add({.name = "ball_base", .body = 0, .shape = Sphere::make(0.1)});
    collision.add({.name = "ball_shin", .body = 2, .shape = Sphere::make(0.1)});
    collision.add({.name = "ball_other", .body = 3, .X_BG = pose({0.0, 0.0, 0.05}), .shape = convex_ball(0.1)});
    collision.finalize();
    body_poses = {pose({0.0, 0.0, 1.0}), pose({0.0, 0.0, 0.8}), pose({0.0, 0.0, 0.5}), pose({5.0, 0.0, 0.03})};
    geom_poses.resize(4);
    collision.geom_world_poses(body_poses, geom_poses);
  }
};

}  // namespace

TEST_CASE("broad phase keeps the candidate pairs whose boxes overlap") {
  BallScene scene;
  // Candidates: ground with each ball, base-shin and shin-other and base-other (no joint between them).
  CHECK(scene.collision.candidate_pairs().size() == 6);
  CHECK(near(scene.geom_poses[3].translation, {5.0, 0.0, 0.08}));  // resting 2 cm deep in the ground
  BroadPhase broad(scene.collision);
  scene.geom_poses[1].translation.z() = 0.75;  // base ball 5 cm above the shin ball
  const std::vector<GeomPair>& close = broad.update(scene.collision, scene.geom_poses, 0.1);
  CHECK(close == std::vector<GeomPair>{{0, 3}, {1, 2}});
  CHECK(broad.update(scene.collision, scene.geom_poses, 0.01) == std::vector<GeomPair>{{0, 3}});
  CHECK(broad.aabbs()[2].max.z() == doctest::Approx(0.605));
  CHECK_THROWS_AS(broad.update(scene.collision, std::span<const Transform>(scene.geom_poses).first(3), 0.1), std::invalid_argument);
}

TEST_CASE("broad phase: sweep and prune over many free bodies lists exactly the overlapping candidates, in candidate order") {
  // 40 free bodies with a box and a capsule each (80 geoms, some 3,200 candidate pairs, past the
  // sweep threshold) and a ground plane, scattered in a 2 m cube, moved by up to 5 cm per update
  // and halfway stretched along y: the sweep's list must equal the one from testing every
  // candidate pair.
  ModelBuilder builder;
  const SpatialInertia inertia = solid_sphere(1000.0, 0.05);
  const int bodies = 40;
  for (int b = 0; b < bodies; ++b) builder.add_body("body" + std::to_string(b), "world", JointSpec::free("joint" + std::to_string(b)), inertia);
  const Model model = builder.build();
  CollisionModel collision(model);
  collision.add({.name = "ground", .shape = HalfSpace{}});
  for (int b = 0; b < bodies; ++b) {
    collision.add({.name = "box" + std::to_string(b), .body = b, .shape = Box::make({0.1, 0.05, 0.08})});
    collision.add({.name = "rod" + std::to_string(b), .body = b, .X_BG = pose({0.0, 0.0, 0.1}), .shape = Capsule::make(0.03, 0.15)});
  }
  collision.finalize();
  BroadPhase broad(collision);
  REQUIRE(broad.sweeps());
  REQUIRE(collision.candidate_pairs().size() > BroadPhase::sweep_pairs_per_geom * collision.geoms().size());
  UniformDraw draw(7);
  std::vector<Transform> body_poses(bodies);
  for (Transform& X : body_poses) X = pose(draw.vector(-1.0, 1.0), draw.rotation());
  std::vector<Transform> geom_poses(collision.geoms().size());
  std::size_t overlaps_seen = 0;  // between bodies' geoms
  for (int update = 0; update < 30; ++update) {
    for (Transform& X : body_poses) X = pose(X.translation + draw.vector(-0.05, 0.05), draw.rotation());
    if (update == 15) {
      for (Transform& X : body_poses) X.translation.y() *= 4.0;  // now spread most along y: the sweep turns to it
    }
    collision.geom_world_poses(body_poses, geom_poses);
    const double margin = update % 2 == 0 ? 0.0 : 0.2;
    const std::vector<GeomPair> swept = broad.update(collision, geom_poses, margin);
    std::vector<GeomPair> every;
    for (const GeomPair& pair : collision.candidate_pairs()) {
      if (broad.aabbs()[pair.a].overlaps(broad.aabbs()[pair.b])) every.push_back(pair);
    }
    INFO("update " << update);
    CHECK(swept == every);
    for (const GeomPair& pair : every) overlaps_seen += pair.a == 0 ? 0 : 1;  // geom 0, the ground, overlaps every box
  }
  MESSAGE("broad phase sweep: " << overlaps_seen << " overlaps between bodies' geoms over 30 updates");
  CHECK(overlaps_seen > 1000);  // the sweep had work to do
}

TEST_CASE("collide, signed distance and the broad phase allocate nothing") {
  BallScene scene;
  scene.body_poses[2].translation.z() = 0.09;  // the shin ball 1 cm into the ground
  BroadPhase broad(scene.collision);
  const Box cube = Box::make({0.5, 0.5, 0.5});
  const Shape cylinder = Cylinder::make(0.3, 0.5), capsule = Capsule::make(0.1, 0.4), ball = convex_ball(0.2);
  ContactManifold manifold;
  int scene_points = 0, stacked_points = 0, pressed_points = 0, near_points = 0;
  double distance = 0.0;
  auto step = [&] {
    scene.collision.geom_world_poses(scene.body_poses, scene.geom_poses);
    for (const GeomPair& pair : broad.update(scene.collision, scene.geom_poses, 0.05)) {
      collide(scene.collision.geoms()[pair.a].shape, scene.geom_poses[pair.a], scene.collision.geoms()[pair.b].shape,
              scene.geom_poses[pair.b], 0.05, manifold);
      scene_points += manifold.count;
    }
    collide(cube, {}, cube, pose({0.1, 0.0, 0.99}, rotation_z(0.3)), 0.01, manifold);
    stacked_points = manifold.count;
    collide(cylinder, {}, cube, pose({0.7, 0.0, 0.0}), 0.01, manifold);  // MPR, then refinement by GJK
    pressed_points = manifold.count;
    collide(capsule, {}, ball, pose({0.0, 0.5, 0.0}), 0.5, manifold);  // GJK
    near_points = manifold.count;
    distance = signed_distance(cylinder, {}, capsule, pose({1.0, 0.0, 0.0})).distance;
  };
  std::size_t allocations = 0;
  {
    const test::AllocationCounter counter;
    step();
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(scene_points == 2);
  CHECK(stacked_points >= 4);
  CHECK(pressed_points == 1);
  CHECK(near_points == 1);
  CHECK(distance == doctest::Approx(0.6));
}


TEST_CASE("speed bounds: no point of a geom on a turning chain outruns geom_motion_speed_bound over the step") {
  // Independent check: the box's corners (a rigid body's fastest points lie at the corners of a
  // convex shape, speed being convex in the point) followed along the constant-velocity motion
  // by integrate_configuration and update_poses, their speeds by differences over h / 2000.
  // Measured: at most 0.81 of the bound.
  ModelBuilder builder;
  builder.add_body("torso", "world", JointSpec::free("root"), solid_box(500.0, Vector3(0.3, 0.2, 0.4)));
  builder.add_body("upper", "torso", JointSpec::revolute("shoulder", Vector3(0.0, 1.0, 0.3), Transform::from_translation(Vector3(0.2, 0.0, 0.0))),
                   solid_box(500.0, Vector3(0.05, 0.05, 0.4)));
  builder.add_body("lower", "upper", JointSpec::revolute("elbow", Vector3::UnitY(), Transform::from_translation(Vector3(0.0, 0.0, -0.4))),
                   solid_box(500.0, Vector3(0.05, 0.05, 0.3)));
  builder.add_body("hand", "lower", JointSpec::revolute("wrist", Vector3::UnitX(), Transform::from_translation(Vector3(0.0, 0.0, -0.3))),
                   solid_box(500.0, Vector3(0.1, 0.06, 0.2)));
  const Model model = builder.build();
  Geom geom;
  geom.name = "palm";
  geom.body = model.body_index("hand");
  geom.X_BG = Transform(Eigen::AngleAxisd(0.4, Vector3(1.0, 1.0, 0.0).normalized()).toRotationMatrix(), Vector3(0.02, 0.0, -0.1));
  const Vector3 half = Vector3(0.05, 0.03, 0.1);
  geom.shape = Box::make(half);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Data data(model);
  Data later(model);
  Eigen::VectorXd q_t(model.nq);
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = neutral_configuration(model);
    q.segment<3>(0) = Vector3(uniform(random), uniform(random), uniform(random));
    q.segment<4>(3) = Eigen::Vector4d(uniform(random), uniform(random), uniform(random), uniform(random)).normalized();
    for (int j = 7; j < model.nq; ++j) q(j) = 3.0 * uniform(random);
    Eigen::VectorXd v(model.nv);
    for (int j = 0; j < model.nv; ++j) v(j) = 10.0 * uniform(random);
    const double horizon = trial < 10 ? 0.02 : 0.002;  // s: h Omega up to about 1, and about 0.1
    forward_kinematics(model, data, q, v);
    const Transform X_WG = data.X_world[geom.body] * geom.X_BG;
    const GeomPathSpeeds path = geom_path_speeds(model, data, geom, X_WG, v);
    const double bound = geom_motion_speed_bound(geom, data.velocity[geom.body], path, horizon);
    const int samples = 2000;
    const double delta = horizon / samples;
    double fastest = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Vector3 point((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(), (corner & 4 ? 1 : -1) * half.z());
      auto position = [&](double t) {
        integrate_configuration(model, q, v, t, q_t);
        update_poses(model, later, q_t);
        return (later.X_world[geom.body] * geom.X_BG).apply(point);
      };
      Vector3 previous = position(0.0);
      for (int k = 1; k <= samples; ++k) {
        const Vector3 next = position(k * delta);
        fastest = std::max(fastest, (next - previous).norm() / delta);
        previous = next;
      }
    }
    CAPTURE(trial);
    CHECK(fastest <= bound);
    worst_ratio = std::max(worst_ratio, fastest / bound);
  }
  MESSAGE("fastest corner speed over geom_motion_speed_bound, worst of 20 motions: " << worst_ratio);

  // Shoulder and elbow turning at opposite rates about parallel axes through one point leave
  // the hand still: the first-order bound sums both rates' lever arms, the motion bound is left
  // with its second-order term alone.
  ModelBuilder cancelling;
  cancelling.add_body("upper", "world", JointSpec::revolute("shoulder", Vector3::UnitY()), solid_box(500.0, Vector3(0.05, 0.05, 0.4)));
  cancelling.add_body("lower", "upper", JointSpec::revolute("elbow", Vector3::UnitY()), solid_box(500.0, Vector3(0.05, 0.05, 0.3)));
  const Model still = cancelling.build();
  Geom tip;
  tip.name = "tip";
  tip.body = still.body_index("lower");
  tip.X_BG = Transform::from_translation(Vector3(0.0, 0.0, -0.6));
  tip.shape = Sphere::make(0.05);
  Data still_data(still);
  const Eigen::Vector2d rates(5.0, -5.0);
  forward_kinematics(still, still_data, Eigen::Vector2d(0.3, 0.2), rates);
  const GeomPathSpeeds path = geom_path_speeds(still, still_data, tip, still_data.X_world[tip.body] * tip.X_BG, rates);
  const double first_order = path.speed;
  const double motion = geom_motion_speed_bound(tip, still_data.velocity[tip.body], path, 1e-3);
  CHECK(first_order == doctest::Approx(2.0 * 5.0 * 0.65));      // two joints, each 5 rad/s at 0.6 m + the 0.05 m radius
  CHECK(motion == doctest::Approx(3.0 * 10.0 * first_order * 1e-3 * (1.0 + 10.0 * 1e-3)));  // no speed now: the second-order term, Omega = 10 rad/s
}

}  // namespace test_geometry
