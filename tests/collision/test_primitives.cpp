// Signed distances, normals and witness points against analytic answers for primitive pairs.
#include <catch2/catch.hpp>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

namespace {

struct Single {
  Model model;
  Data data;
  CollisionScene scene;
  explicit Single(const Shape& moving) : model(floatingShape(moving)), data(model), scene(model) {}
  Contact at(const Eigen::VectorXd& q) {
    forwardKinematics(model, data, q);
    scene.update(model, data);
    auto cs = scene.contacts(10.0);
    REQUIRE(cs.size() == 1);
    return cs.front();
  }
};

void checkContact(const Contact& c, double d, const Eigen::Vector3d& n, const Eigen::Vector3d& pa,
                  const Eigen::Vector3d& pb, double tol = 1e-6) {
  CAPTURE(c.distance, c.normal.transpose(), c.point_a.transpose(), c.point_b.transpose());
  CHECK(c.distance == Approx(d).margin(tol));
  CHECK((c.normal - n).norm() < 1e-4);
  CHECK(c.normal.norm() == Approx(1.0).margin(1e-12));
  CHECK((c.point_a - pa).norm() < 1e-4);
  CHECK((c.point_b - pb).norm() < 1e-4);
  // invariant p_b - p_a = d n
  CHECK((c.point_b - c.point_a - c.distance * c.normal).norm() < 1e-5);
}

}  // namespace

TEST_CASE("sphere-sphere: separated and penetrating", "[collision][analytic]") {
  Single s(Shape::sphere(0.3));
  s.scene.addObstacle("ball", Shape::sphere(0.2), pose(1.0, 0.2, -0.1));
  const Eigen::Vector3d cb(1.0, 0.2, -0.1);
  for (double x : {0.2, 0.5, 0.6, 0.7}) {
    const Eigen::Vector3d ca(x, 0.05, 0.0);
    const Eigen::Vector3d u = (cb - ca).normalized();
    const double d = (cb - ca).norm() - 0.5;
    CAPTURE(x, d);
    const Contact c = s.at(poseQ(ca.x(), ca.y(), ca.z()));
    CHECK(c.name_a == "body");
    CHECK(c.name_b == "ball");
    CHECK(c.obstacle == 0);
    CHECK(c.link_b == -1);
    checkContact(c, d, u, ca + 0.3 * u, cb - 0.2 * u);
  }
}

TEST_CASE("sphere-box: face, edge and penetration", "[collision][analytic]") {
  Single s(Shape::sphere(0.2));
  s.scene.addObstacle("box", Shape::box(1.0, 1.0, 1.0), Eigen::Isometry3d::Identity());
  // face region, separated and penetrating: normal from the sphere (A) to the box (B) is -x
  for (double x : {0.9, 0.75, 0.65, 0.6}) {
    CAPTURE(x);
    const Contact c = s.at(poseQ(x, 0.1, -0.2));
    const double d = x - 0.5 - 0.2;
    checkContact(c, d, -Eigen::Vector3d::UnitX(), Eigen::Vector3d(x - 0.2, 0.1, -0.2),
                 Eigen::Vector3d(0.5, 0.1, -0.2));
    CHECK((c.distance < 0) == (x < 0.7));
  }
  // edge region: closest box point is the edge point (0.5, 0.5, z)
  {
    const Contact c = s.at(poseQ(0.8, 0.7, 0.1));
    const Eigen::Vector3d e(0.5, 0.5, 0.1), ca(0.8, 0.7, 0.1);
    const Eigen::Vector3d u = (e - ca).normalized();
    checkContact(c, (e - ca).norm() - 0.2, u, ca + 0.2 * u, e);
  }
  // top face, penetrating from above
  {
    const Contact c = s.at(poseQ(0.1, -0.2, 0.65));
    checkContact(c, -0.05, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.1, -0.2, 0.45),
                 Eigen::Vector3d(0.1, -0.2, 0.5));
  }
}

TEST_CASE("box-box: axis-aligned and rotated, separated and penetrating", "[collision][analytic]") {
  Single s(Shape::box(0.4, 0.6, 0.8));
  s.scene.addObstacle("box", Shape::box(1.0, 1.0, 1.0), Eigen::Isometry3d::Identity());
  // A centred at x: its -x face at x - 0.2 faces the obstacle's +x face at 0.5.
  for (double x : {0.8, 0.71, 0.69, 0.65, 0.55}) {
    CAPTURE(x);
    forwardKinematics(s.model, s.data, poseQ(x, 0.1, 0.05));
    s.scene.update(s.model, s.data);
    const auto cs = s.scene.contacts(10.0);
    REQUIRE(cs.size() == 1);
    const Contact& c = cs[0];
    const double d = x - 0.2 - 0.5;
    CHECK(c.distance == Approx(d).margin(1e-7));
    CHECK((c.normal + Eigen::Vector3d::UnitX()).norm() < 1e-6);
    CHECK(c.point_a.x() == Approx(x - 0.2).margin(1e-7));
    CHECK(c.point_b.x() == Approx(0.5).margin(1e-7));
    // the witness points lie in the overlap of the two faces
    for (const Eigen::Vector3d& p : {c.point_a, c.point_b}) {
      CHECK(std::abs(p.y() - 0.1) <= 0.3 + 1e-7);
      CHECK(std::abs(p.y()) <= 0.5 + 1e-7);
      CHECK(std::abs(p.z()) <= 0.4 + 1e-7);
    }
  }
  // obstacle rotated 45 deg about z: its vertex edge at x = sqrt(2)/2 pokes towards A's -x face
  CollisionScene diamond(s.model);
  diamond.addObstacle("diamond", Shape::box(1.0, 1.0, 1.0), pose(0, 0, 0, M_PI / 4));
  const double v = std::sqrt(0.5);
  for (double gap : {0.05, 0.01, -0.01, -0.04}) {
    CAPTURE(gap);
    const double x = v + 0.2 + gap;
    forwardKinematics(s.model, s.data, poseQ(x, 0.0, 0.0));
    diamond.update(s.model, s.data);
    const auto cs = diamond.contacts(10.0);
    REQUIRE(cs.size() == 1);
    const Contact& c = cs[0];
    CHECK(c.distance == Approx(gap).margin(1e-7));
    CHECK((c.normal + Eigen::Vector3d::UnitX()).norm() < 1e-6);
    CHECK(c.point_b.x() == Approx(v).margin(1e-7));   // on the obstacle's vertical edge
    CHECK(std::abs(c.point_b.y()) < 1e-6);
    CHECK(c.point_a.x() == Approx(x - 0.2).margin(1e-7));
  }
}

TEST_CASE("cylinder-box: top and side, separated and penetrating", "[collision][analytic]") {
  Single s(Shape::cylinder(0.2, 1.0));
  s.scene.addObstacle("box", Shape::box(1.0, 1.0, 1.0), Eigen::Isometry3d::Identity());
  // standing on the top face (cylinder bottom at z - 0.5, box top at 0.5)
  for (double z : {1.1, 1.02, 0.98, 0.95}) {
    CAPTURE(z);
    const Contact c = s.at(poseQ(0.1, -0.1, z));
    CHECK(c.distance == Approx(z - 1.0).margin(1e-6));
    CHECK((c.normal + Eigen::Vector3d::UnitZ()).norm() < 1e-5);
    CHECK(c.point_a.z() == Approx(z - 0.5).margin(1e-6));
    CHECK(c.point_b.z() == Approx(0.5).margin(1e-6));
    CHECK(std::hypot(c.point_a.x() - 0.1, c.point_a.y() + 0.1) <= 0.2 + 1e-6);  // on the bottom disc
    CHECK((c.point_b - c.point_a - c.distance * c.normal).norm() < 1e-5);
  }
  // beside the +x face (cylinder side at x - 0.2, overlapping in z)
  for (double x : {0.8, 0.72, 0.68, 0.65}) {
    CAPTURE(x);
    const Contact c = s.at(poseQ(x, 0.05, 0.3));
    checkContact(c, x - 0.7, -Eigen::Vector3d::UnitX(), Eigen::Vector3d(x - 0.2, 0.05, c.point_a.z()),
                 Eigen::Vector3d(0.5, 0.05, c.point_b.z()), 1e-6);
    CHECK(c.point_a.z() >= -0.2 - 1e-6);  // within the z-overlap [-0.2, 0.5]
    CHECK(c.point_a.z() <= 0.5 + 1e-6);
  }
  // lying along y (roll 90 deg), its curved side above the top face
  for (double z : {0.8, 0.72, 0.69, 0.66}) {
    CAPTURE(z);
    const Contact c = s.at(poseQ(0.0, 0.0, z, 0.0, 0.0, M_PI / 2));
    CHECK(c.distance == Approx(z - 0.2 - 0.5).margin(1e-5));
    CHECK((c.normal + Eigen::Vector3d::UnitZ()).norm() < 1e-3);
    CHECK((c.point_b - c.point_a - c.distance * c.normal).norm() < 1e-5);
  }
}

TEST_CASE("capsule and link-link pairs: sphere-capsule analytic", "[collision][analytic]") {
  // Two moving links in one model: a capsule fixed in world and a floating sphere.
  Model free = floatingShape(Shape::sphere(0.1), "ball");
  std::vector<LinkSpec> links = free.links();
  std::vector<JointSpec> joints = free.joints();
  links.push_back(LinkSpec{"rod", {Geometry{Shape::capsule(0.05, 1.0), Eigen::Isometry3d::Identity(), ""}}, {}});
  joints.push_back(joint("rod_mount", JointType::Fixed, "world", "rod", pose(0, 0, 0), Eigen::Vector3d::UnitZ()));
  const Model model("ball_rod", links, joints);
  Data data(model);
  CollisionScene scene(model);
  for (double x : {0.3, 0.16, 0.14, 0.1}) {
    for (double z : {0.2, 0.7}) {  // beside the cylinder part, and beyond the cap at 0.5
      CAPTURE(x, z);
      forwardKinematics(model, data, poseQ(x, 0.0, z));
      scene.update(model, data);
      const auto cs = scene.contacts(10.0);
      REQUIRE(cs.size() == 1);
      const Contact& c = cs[0];
      // link order: ball (index 6) < rod (index 7)
      CHECK(c.name_a == "ball");
      CHECK(c.name_b == "rod");
      CHECK(c.isSelfCollision());
      const Eigen::Vector3d center(x, 0, z);
      const Eigen::Vector3d axis_pt(0, 0, std::min(z, 0.5));
      const Eigen::Vector3d u = (axis_pt - center).normalized();
      const double d = (axis_pt - center).norm() - 0.15;
      checkContact(c, d, u, center + 0.1 * u, axis_pt - 0.05 * u, 1e-6);
    }
  }
}

TEST_CASE("signed distance is continuous through contact", "[collision][analytic]") {
  // Sweep a cylinder and a box through the surface of a box obstacle in 1 mm steps: no jumps, monotone.
  for (const Shape& shape : {Shape::cylinder(0.1, 0.3), Shape::box(0.2, 0.3, 0.25), Shape::capsule(0.08, 0.2)}) {
    Single s(shape);
    s.scene.addObstacle("box", Shape::box(1.0, 1.0, 1.0), pose(0, 0, 0, 0.3, 0.1, 0.05));
    double prev = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k <= 80; ++k) {
      const double z = 0.95 - 0.001 * k * 5.0 / 5.0 - 0.3;  // from z = 0.65 down to 0.57
      const Contact c = s.at(poseQ(0.05, 0.02, z + 0.3 - 0.3 + 0.0, 0.4, 0.2, 0.1));
      if (k > 0) {
        CAPTURE(toString(shape.type), k, prev, c.distance);
        CHECK(c.distance < prev + 1e-7);
        CHECK(prev - c.distance < 0.0015);
      }
      prev = c.distance;
    }
    CHECK(prev < 0.0);
  }
}

TEST_CASE("bad input throws clear exceptions", "[collision][errors]") {
  CHECK_THROWS_AS(Shape::box(0.0, 1.0, 1.0), InvalidArgument);
  CHECK_THROWS_AS(Shape::sphere(-0.1), InvalidArgument);
  CHECK_THROWS_AS(Shape::cylinder(0.1, 0.0), InvalidArgument);
  // A Shape edited by hand to a bad size is caught when the scene is built, naming the link.
  Shape bad = Shape::box(1, 1, 1);
  bad.size.y() = -2.0;
  std::vector<LinkSpec> links{{"root", {Geometry{bad, Eigen::Isometry3d::Identity(), ""}}, {}}};
  const Model model("bad", links, {});
  CHECK_THROWS_WITH(CollisionScene(model), Catch::Contains("link 'root'") && Catch::Contains("box"));
  CollisionScene scene(testArm());
  CHECK_THROWS_WITH(scene.addObstacle("o", bad, Eigen::Isometry3d::Identity()), Catch::Contains("obstacle 'o'"));
  scene.addObstacle("table", Shape::box(1, 1, 0.1), Eigen::Isometry3d::Identity());
  CHECK_THROWS_WITH(scene.addObstacle("table", Shape::sphere(1), Eigen::Isometry3d::Identity()),
                    Catch::Contains("'table'") && Catch::Contains("already used"));
  CHECK_THROWS_WITH(scene.addObstacle("forearm", Shape::sphere(1), Eigen::Isometry3d::Identity()),
                    Catch::Contains("'forearm'"));
  CHECK_THROWS_WITH(scene.obstacleIndex("nope"), Catch::Contains("'nope'"));
  const Model other = floatingShape(Shape::sphere(0.1));
  Data od(other);
  CHECK_THROWS_WITH(scene.update(other, od), Catch::Contains("links"));
}
