// Kinematic inversion (Sec. III-A b): reroot keeps every relative link pose, names, values and limits; rerooting
// back gives the original joints; Jacobians of a rerooted model match finite differences.
#include <catch2/catch.hpp>

#include "graph_helpers.hpp"

using namespace graph_test;

TEST_CASE("reverseJoint gives the inverse joint transform for every joint type", "[graph][reroot]") {
  std::mt19937 rng(11);
  for (JointType type : {JointType::Fixed, JointType::Revolute, JointType::Continuous, JointType::Prismatic}) {
    for (int trial = 0; trial < 20; ++trial) {
      JointSpec js = joint("j", type, "p", "c", randomPose(rng), randomPose(rng).linear().col(0));
      js.post = randomPose(rng);
      const JointSpec r = vkc::reverseJoint(js);
      CHECK(r.parent == "c");
      CHECK(r.child == "p");
      CHECK(r.name == "j");
      CHECK(r.type == type);
      const double q = std::uniform_real_distribution<double>(-2, 2)(rng);
      const Eigen::Isometry3d T_pc = js.origin * vkc::jointMotion<double>(type, js.axis, q) * js.post;
      const Eigen::Isometry3d T_cp = r.origin * vkc::jointMotion<double>(type, r.axis, q) * r.post;
      CHECK(poseDiff(T_pc * T_cp, Eigen::Isometry3d::Identity()) < 1e-14);
    }
  }
}

TEST_CASE("reroot keeps every link pose relative to the new root, for random trees and q", "[graph][reroot]") {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 30; ++trial) {
    const Model m = randomModel(rng, 14, true);
    const int a = std::uniform_int_distribution<int>(0, m.nlinks() - 1)(rng);
    const Model r = vkc::reroot(m, a);
    CAPTURE(trial, m.link(a).name);
    REQUIRE(r.link(0).name == m.link(a).name);
    REQUIRE(r.nq() == m.nq());
    REQUIRE(r.nlinks() == m.nlinks());
    for (int k = 0; k < 3; ++k) {
      const Eigen::VectorXd q = randomQ(m, rng);
      const Eigen::VectorXd qr = vkc::transferConfiguration(m, q, r);
      // same values by name
      for (int i = 0; i < m.nq(); ++i) CHECK(qr[r.qIndex(m.joint(m.qJoint(i)).name)] == q[i]);
      const auto P = fkByName(m, q);
      const auto Pr = fkByName(r, qr);
      const Eigen::Isometry3d Ta_inv = P.at(m.link(a).name).inverse();
      double worst = 0.0;
      for (const auto& [name, T] : P) worst = std::max(worst, poseDiff(Ta_inv * T, Pr.at(name)));
      CHECK(worst < 1e-12);
    }
    // names, types and limits are kept; geometry is untouched
    for (const JointSpec& j : m.joints()) {
      const JointSpec& jr = r.joint(r.jointIndex(j.name));
      CHECK(jr.type == j.type);
      CHECK(jr.limits.lower == j.limits.lower);
      CHECK(jr.limits.upper == j.limits.upper);
      CHECK(jr.limits.velocity == j.limits.velocity);
      const bool on_path = m.isAncestor(m.linkIndex(j.child), a);
      if (on_path) {
        CHECK(jr.parent == j.child);
        CHECK(jr.child == j.parent);
      } else {  // side branches stay attached to their physical parent, with the very same numbers
        CHECK(jr.parent == j.parent);
        CHECK(jr.child == j.child);
        CHECK(jr.origin.matrix() == j.origin.matrix());
        CHECK(jr.post.matrix() == j.post.matrix());
        CHECK((jr.axis - j.axis).norm() < 1e-15);  // the Model constructor re-normalizes the axis
      }
    }
    for (const LinkSpec& l : m.links()) {
      const LinkSpec& lr = r.link(r.linkIndex(l.name));
      REQUIRE(lr.collision.size() == l.collision.size());
      for (std::size_t g = 0; g < l.collision.size(); ++g)
        CHECK(lr.collision[g].origin.matrix() == l.collision[g].origin.matrix());
    }
  }
}

TEST_CASE("reroot(reroot(m, a), old_root) gives back m", "[graph][reroot]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const Model m = randomModel(rng, 12, true);
    const int a = std::uniform_int_distribution<int>(0, m.nlinks() - 1)(rng);
    const Model back = vkc::reroot(vkc::reroot(m, a), m.link(0).name);
    CAPTURE(trial);
    REQUIRE(back.link(0).name == m.link(0).name);
    for (const JointSpec& j : m.joints()) {
      const JointSpec& jb = back.joint(back.jointIndex(j.name));
      CHECK(jb.parent == j.parent);
      CHECK(jb.child == j.child);
      CHECK(jb.type == j.type);
      CHECK(poseDiff(jb.origin, j.origin) < 1e-12);
      CHECK(poseDiff(jb.post, j.post) < 1e-12);
      CHECK((jb.axis - j.axis).norm() < 1e-15);
      CHECK(jb.limits.lower == j.limits.lower);
      CHECK(jb.limits.upper == j.limits.upper);
      CHECK(jb.limits.velocity == j.limits.velocity);
      CHECK(jb.limits.effort == j.limits.effort);
    }
    const Eigen::VectorXd q = randomQ(m, rng);
    const auto P = fkByName(m, q);
    const auto Pb = fkByName(back, vkc::transferConfiguration(m, q, back));
    for (const auto& [name, T] : P) CHECK(poseDiff(T, Pb.at(name)) < 1e-12);
  }
}

TEST_CASE("reroot at the root and the q permutation", "[graph][reroot]") {
  std::mt19937 rng(3);
  const Model m = randomModel(rng, 10, true);
  const Model same = vkc::reroot(m, 0);
  for (int j = 0; j < m.njoints(); ++j) {
    CHECK(same.joint(j).name == m.joint(j).name);
    CHECK(same.joint(j).origin.matrix() == m.joint(j).origin.matrix());
  }
  const Model r = vkc::reroot(m, m.nlinks() - 1);
  const std::vector<int> map = vkc::qMap(m, r);
  REQUIRE(static_cast<int>(map.size()) == r.nq());
  for (int i = 0; i < r.nq(); ++i) CHECK(m.joint(m.qJoint(map[i])).name == r.joint(r.qJoint(i)).name);
  // a joint the source model lacks takes the default
  const Model base = vkc::addVirtualBase(m, m.link(0).name);
  Eigen::VectorXd def = Eigen::VectorXd::Constant(base.nq(), 0.25);
  const Eigen::VectorXd qb = vkc::transferConfiguration(m, m.neutralConfiguration(), base, def);
  CHECK(qb[base.qIndex("base_x")] == 0.25);
}

TEST_CASE("Jacobians of a rerooted model match central finite differences", "[graph][reroot][jacobian]") {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 10; ++trial) {
    const Model m = randomModel(rng, 10, true);
    const Model r = vkc::reroot(m, std::uniform_int_distribution<int>(1, m.nlinks() - 1)(rng));
    const Eigen::VectorXd q = randomQ(r, rng);
    vkc::Data d(r);
    vkc::forwardKinematics(r, d, q);
    for (int link = 0; link < r.nlinks(); ++link) {
      const Eigen::MatrixXd J = vkc::linkJacobian(r, d, link);
      CHECK((J - fdJacobian(r, q, link)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("reroot refuses unknown links with a message naming them", "[graph][reroot][errors]") {
  std::mt19937 rng(5);
  const Model m = randomModel(rng, 4, false, "tree5");
  CHECK_THROWS_AS(vkc::reroot(m, "no_such_link"), vkc::InvalidArgument);
  CHECK_THROWS_WITH(vkc::reroot(m, "no_such_link"), Catch::Contains("no_such_link") && Catch::Contains("tree5"));
  CHECK_THROWS_WITH(vkc::reroot(m, 17), Catch::Contains("17"));
  CHECK_THROWS_AS(vkc::reroot(m, -1), vkc::InvalidArgument);
}
