// AllowedCollisionMatrix: adjacency (also across fixed joints), user pairs, sampling pass, save/load, errors.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

namespace {
// testArm + an "elbow_cover" ball always overlapping the upper arm and an "antenna" far out of reach.
Model armWithExtras() {
  const Model arm = testArm();
  auto links = arm.links();
  auto joints = arm.joints();
  links.push_back(LinkSpec{"elbow_cover", {Geometry{Shape::sphere(0.05), Eigen::Isometry3d::Identity(), ""}}, {}});
  joints.push_back(joint("j_cover", JointType::Revolute, "forearm", "elbow_cover", Eigen::Isometry3d::Identity(),
                         Eigen::Vector3d::UnitZ(), -3, 3));
  links.push_back(LinkSpec{"antenna", {Geometry{Shape::sphere(0.05), Eigen::Isometry3d::Identity(), ""}}, {}});
  joints.push_back(joint("antenna_mount", JointType::Fixed, "shoulder", "antenna", pose(1.5, 0, 3.0),
                         Eigen::Vector3d::UnitZ()));
  return Model("arm_extras", links, joints);
}
}  // namespace

TEST_CASE("adjacent links are allowed automatically, also across fixed joints", "[collision][acm]") {
  const Model model = testArm();
  const AllowedCollisionMatrix acm(model);
  auto allowed = [&](const char* a, const char* b) { return acm.isAllowed(a, b); };
  CHECK(allowed("world", "base"));          // fixed
  CHECK(allowed("base", "shoulder"));       // one joint
  CHECK(allowed("shoulder", "upper_arm"));
  CHECK(allowed("forearm", "camera"));      // fixed
  CHECK(allowed("upper_arm", "camera"));    // elbow joint, then fixed
  CHECK(allowed("camera", "wrist"));        // fixed, then wrist joint
  CHECK(allowed("wrist", "hand"));
  CHECK(allowed("hand", "wrist"));          // symmetric
  CHECK(acm.reason("forearm", "camera") == AllowedReason::Adjacent);
  CHECK_FALSE(allowed("base", "upper_arm"));
  CHECK_FALSE(allowed("upper_arm", "wrist"));
  CHECK_FALSE(allowed("camera", "hand"));
  CHECK_FALSE(allowed("base", "hand"));
}

TEST_CASE("user link-link and link-obstacle pairs; unknown names throw", "[collision][acm]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  AllowedCollisionMatrix& acm = scene.allowedCollisions();
  acm.allow("hand", "ball");
  acm.allow("hand", "base");
  CHECK(acm.isAllowed("ball", "hand"));
  CHECK(acm.reason("hand", "base") == AllowedReason::User);
  CHECK(acm.linkObstacleAllowed(model.linkIndex("hand"), scene.obstacleIndex("ball")));
  CHECK_FALSE(acm.linkObstacleAllowed(model.linkIndex("hand"), scene.obstacleIndex("table")));
  acm.disallow("hand", "base");
  CHECK_FALSE(acm.isAllowed("hand", "base"));
  CHECK_THROWS_WITH(acm.allow("hand", "nope"), Catch::Contains("unknown name 'nope'"));
  CHECK_THROWS_WITH(acm.allow("gripper", "table"), Catch::Contains("'gripper'"));
  CHECK_THROWS_WITH(acm.allow("table", "post"), Catch::Contains("two obstacles"));
  CHECK_THROWS_WITH(acm.allow("hand", "hand"), Catch::Contains("same item"));
  CHECK_THROWS_WITH(acm.isAllowed("hand", "nope"), Catch::Contains("'nope'"));

  // an allowed link-obstacle pair disappears from the queries: the hand pushed into the ball
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  forwardKinematics(model, data, q);
  scene.update(model, data);
  CollisionScene fresh(model);
  addArmObstacles(fresh);
  // place the ball on the hand
  CollisionScene with_ball(model);
  with_ball.addObstacle("ball", Shape::sphere(0.1), data.link_poses[model.linkIndex("hand")]);
  with_ball.update(model, data);
  auto cs = with_ball.contacts(0.0);
  REQUIRE(cs.size() >= 1);
  for (const auto& c : cs) CHECK(c.name_b == "ball");
  with_ball.allowedCollisions().allow("hand", "ball");
  with_ball.allowedCollisions().allow("wrist", "ball");
  CHECK(with_ball.contacts(0.0).empty());
  CHECK_FALSE(with_ball.isColliding());
}

TEST_CASE("a link pair allowed or disallowed after a query changes the next queries", "[collision][acm]") {
  // the scene keeps its own list of the link pairs to check: every change of the matrix must reach it
  const Model model = armWithExtras();
  Data data(model);
  CollisionScene scene(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nq()));
  scene.update(model, data);
  const int upper = model.linkIndex("upper_arm"), cover = model.linkIndex("elbow_cover");
  auto reportsCover = [&]() {
    int n = 0;
    for (const Contact& c : scene.contacts(0.0)) n += c.link_a == upper && c.link_b == cover;
    return n;
  };
  REQUIRE(reportsCover() == 1);  // the ball overlaps the upper arm
  CHECK(scene.isColliding());
  AllowedCollisionMatrix& acm = scene.allowedCollisions();
  const auto r0 = acm.revision();
  acm.allow("upper_arm", "elbow_cover");
  CHECK(acm.revision() > r0);
  CHECK(reportsCover() == 0);
  CHECK(scene.contacts(0.0).empty());
  CHECK_FALSE(scene.isColliding());
  const auto r1 = acm.revision();
  acm.disallow("elbow_cover", "upper_arm");
  CHECK(acm.revision() > r1);
  CHECK(reportsCover() == 1);
  CHECK(scene.isColliding());
  // a copy rebuilds its own list from the copied matrix
  acm.allow("upper_arm", "elbow_cover");
  CollisionScene copy(scene);
  CHECK(copy.contacts(0.0).empty());
  CHECK(acm.revision() == copy.allowedCollisions().revision());
}

TEST_CASE("sampling pass marks always / never pairs, saves and reloads", "[collision][acm]") {
  const Model model = armWithExtras();
  CollisionScene scene(model);
  AcmGenerationOptions opt;
  opt.samples = 300;
  opt.seed = 11;
  const AcmGenerationReport rep = generateAllowedCollisions(model, scene, opt);
  CHECK(rep.samples == 300);
  const AllowedCollisionMatrix& acm = scene.allowedCollisions();
  CHECK(acm.reason("upper_arm", "elbow_cover") == AllowedReason::Always);
  CHECK(acm.reason("antenna", "hand") == AllowedReason::Never);
  CHECK(acm.reason("antenna", "forearm") == AllowedReason::Never);
  CHECK(acm.reason("base", "shoulder") == AllowedReason::Adjacent);  // untouched
  CHECK_FALSE(acm.isAllowed("base", "hand"));                        // the folded arm can hit its base
  // same seed, same result
  CollisionScene again(model);
  const AcmGenerationReport rep2 = generateAllowedCollisions(model, again, opt);
  REQUIRE(rep2.added.size() == rep.added.size());
  for (size_t k = 0; k < rep.added.size(); ++k) CHECK(rep2.added[k].a == rep.added[k].a);

  const std::string path = (std::filesystem::temp_directory_path() / "vkc_test_acm.txt").string();
  scene.allowedCollisions().allow("hand", "base");  // a user entry
  scene.allowedCollisions().save(path);
  CollisionScene loaded(model);
  loaded.allowedCollisions().load(path);
  const auto e1 = scene.allowedCollisions().entries();
  const auto e2 = loaded.allowedCollisions().entries();
  REQUIRE(e1.size() == e2.size());
  for (size_t k = 0; k < e1.size(); ++k) {
    CHECK(e1[k].a == e2[k].a);
    CHECK(e1[k].b == e2[k].b);
    CHECK(e1[k].reason == e2[k].reason);
  }
  std::remove(path.c_str());

  // a file naming an obstacle that was not added, or a bad line, fails with the line number
  std::istringstream bad1("# comment\nhand table user\n");
  CHECK_THROWS_WITH(loaded.allowedCollisions().read(bad1, "acm.txt"),
                    Catch::Contains("acm.txt:2") && Catch::Contains("'table'"));
  std::istringstream bad2("hand base\n");
  CHECK_THROWS_WITH(loaded.allowedCollisions().read(bad2, "acm.txt"), Catch::Contains("acm.txt:1"));
  std::istringstream bad3("hand base sometimes\n");
  CHECK_THROWS_WITH(loaded.allowedCollisions().read(bad3, "acm.txt"), Catch::Contains("sometimes"));
  CHECK_THROWS_AS(loaded.allowedCollisions().load("/nonexistent/dir/acm.txt"), RuntimeError);
  opt.samples = 0;
  CHECK_THROWS_AS(generateAllowedCollisions(model, loaded, opt), InvalidArgument);
}
