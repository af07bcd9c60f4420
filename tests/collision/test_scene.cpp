// CollisionScene queries: broad phase vs brute force, isColliding, minimum distance, named pairs, static models.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <random>

#include "collision_helpers.hpp"
#include "vkc/io/urdf.hpp"

using namespace vkc;
using namespace vkc::testing;

TEST_CASE("broad phase returns exactly the brute-force contacts", "[collision][scene]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  std::mt19937 rng(3);
  int total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i)
      q[i] = std::uniform_real_distribution<double>(model.lowerLimits()[i], model.upperLimits()[i])(rng);
    forwardKinematics(model, data, q);
    scene.update(model, data);
    for (double threshold : {-0.01, 0.0, 0.05}) {
      const auto a = scene.contacts(threshold);
      const auto b = scene.contactsBruteForce(threshold);
      REQUIRE(a.size() == b.size());
      for (size_t k = 0; k < a.size(); ++k) {
        CHECK(keyOf(a[k]) == keyOf(b[k]));
        CHECK(a[k].distance == Approx(b[k].distance).margin(1e-12));
        CHECK(a[k].distance < threshold);
      }
      total += static_cast<int>(a.size());
      // isColliding and minimumDistance agree with the list
      if (threshold == 0.0) CHECK(scene.isColliding() == !a.empty());
    }
    const auto all = scene.contactsBruteForce(1e9);
    const auto m = scene.minimumDistance();
    REQUIRE(m.has_value());
    double best = 1e9;
    for (const auto& c : all) best = std::min(best, c.distance);
    CHECK(m->distance == Approx(best).margin(1e-12));
  }
  CHECK(total > 100);
}

TEST_CASE("home pose has no self-collision; forearm through the table is reported by name", "[collision][scene]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nq()));
  scene.update(model, data);
  CHECK_FALSE(scene.isColliding());
  for (const Contact& c : scene.contacts(0.0)) FAIL("unexpected contact " << c.name_a << " - " << c.name_b);
  const auto m = scene.minimumDistance();
  REQUIRE(m.has_value());
  CHECK(m->distance > 0.0);

  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.qIndex("j_shoulder")] = 0.9;
  q[model.qIndex("j_elbow")] = 1.2;
  forwardKinematics(model, data, q);
  scene.update(model, data);
  CHECK(scene.isColliding());
  bool found = false;
  for (const Contact& c : scene.contacts(0.0)) {
    if (c.name_a == "forearm" && c.name_b == "table") {
      found = true;
      CHECK(c.link_a == model.linkIndex("forearm"));
      CHECK(c.obstacle == scene.obstacleIndex("table"));
      CHECK(c.distance < -0.01);
      CHECK(std::abs(c.normal.z()) > 0.9);  // the table is thin: pushed out vertically
    }
  }
  CHECK(found);
  CHECK(scene.minimumDistance()->distance < 0.0);
  // allowing the pair removes it from the queries
  scene.allowedCollisions().allow("forearm", "table");
  for (const Contact& c : scene.contacts(0.0)) CHECK_FALSE((c.name_a == "forearm" && c.name_b == "table"));
}

TEST_CASE("copies are independent workspaces; static models become named obstacles", "[collision][scene]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  // the arm itself, frozen and moved 3 m away, as furniture
  const auto ids = scene.addStaticModel(model, Eigen::VectorXd::Zero(model.nq()),
                                        pose(0.9, 0.0, 0.0, M_PI), "statue/");
  CHECK(ids.size() == 7);
  CHECK(scene.obstacle(ids[0]).name == "statue/base");
  CHECK(scene.obstacleIndex("statue/hand") == ids.back());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.qIndex("j_shoulder")] = 1.3;  // lean towards the statue
  forwardKinematics(model, data, q);
  scene.update(model, data);
  CollisionScene copy = scene;
  const auto a = scene.contacts(0.05);
  const auto b = copy.contacts(0.05);
  REQUIRE(a.size() == b.size());
  REQUIRE_FALSE(a.empty());
  for (size_t k = 0; k < a.size(); ++k) CHECK(a[k].distance == b[k].distance);
  // moving the copy does not move the original
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nq()));
  copy.update(model, data);
  CHECK(scene.contacts(0.05).size() == a.size());
  CHECK(copy.contacts(0.05).size() != a.size());
}

TEST_CASE("Husky + UR5e at its home pose has no self-collision", "[collision][scene][husky]") {
  const std::string path = std::string(VKC_MODELS_DIR) + "/husky_ur5e.urdf";
  if (!std::filesystem::exists(path)) {
    WARN("models/husky_ur5e.urdf not present yet; skipped");
    return;
  }
  const Model model = loadUrdf(path);
  Data data(model);
  CollisionScene scene(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  scene.update(model, data);
  for (const Contact& c : scene.contacts(0.0))
    FAIL_CHECK("home pose self-contact " << c.name_a << " - " << c.name_b << " d = " << c.distance);
  CHECK_FALSE(scene.isColliding());
}

TEST_CASE("contacts with exact_below: exact pairs unchanged, the others bounded below", "[collision][scene]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  std::mt19937 rng(11);
  int bounded = 0, exact = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i)
      q[i] = std::uniform_real_distribution<double>(model.lowerLimits()[i], model.upperLimits()[i])(rng);
    forwardKinematics(model, data, q);
    scene.update(model, data);
    const double threshold = 0.3, exact_below = 0.05;
    const auto ref = scene.contactsBruteForce(threshold);  // exact narrow phase on every pair
    std::vector<Contact> got;
    scene.contacts(threshold, got, exact_below);
    std::map<PairKey, const Contact*> by_key;
    for (const Contact& c : got) by_key[keyOf(c)] = &c;
    // every pair closer than the threshold is there; exact ones carry the exact distance
    for (const Contact& r : ref) {
      CAPTURE(trial, r.name_a, r.name_b, r.distance);
      REQUIRE(by_key.count(keyOf(r)) == 1);
      const Contact& c = *by_key[keyOf(r)];
      if (c.exact) {
        CHECK(c.distance == r.distance);
        CHECK(c.point_a == r.point_a);
        ++exact;
      } else {
        CHECK(c.distance >= exact_below);
        CHECK(c.distance <= r.distance + 1e-12);
        ++bounded;
      }
    }
    // bound-only pairs may be farther than the threshold in truth; they still never claim more than the truth
    for (const Contact& c : got) {
      if (c.exact) continue;
      const Contact e = scene.pairContact(data, c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b);
      CHECK(c.distance <= e.distance + 1e-12);
      const Contact b = scene.pairContact(data, c.link_a, c.geom_a, c.link_b, c.obstacle, c.geom_b, exact_below);
      CHECK_FALSE(b.exact);
      CHECK(b.distance == c.distance);
    }
  }
  CHECK(bounded > 100);
  CHECK(exact > 100);
}
