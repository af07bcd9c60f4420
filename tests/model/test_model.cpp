// Model construction: validation messages, accessors, topological order, cast, explicit instantiation.
#include <catch2/catch.hpp>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <random>

#include "../common/random_model.hpp"
#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"

using Catch::Contains;
using vkc::JointSpec;
using vkc::JointType;
using vkc::LinkSpec;
using vkc::Model;

// Every member of the class templates must compile for every scalar type.
using AD6 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
template class vkc::ModelTpl<double>;
template class vkc::ModelTpl<float>;
template class vkc::ModelTpl<AD6>;
template struct vkc::DataTpl<double>;
template struct vkc::DataTpl<float>;
template struct vkc::DataTpl<AD6>;

namespace {

JointSpec joint(const std::string& name, JointType type, const std::string& parent, const std::string& child) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.axis = Eigen::Vector3d(0, 0, 2);  // not unit: normalized by the constructor
  if (type == JointType::Revolute || type == JointType::Prismatic) {
    j.limits.lower = -1.0;
    j.limits.upper = 2.0;
    j.limits.velocity = 1.5;
  }
  return j;
}

std::vector<LinkSpec> links(std::initializer_list<const char*> names) {
  std::vector<LinkSpec> v;
  for (const char* n : names) v.push_back(LinkSpec{n, {}, {}});
  return v;
}

}  // namespace

TEST_CASE("Model: topological order, q order and accessors", "[model]") {
  // Given out of order: joints before parents, links shuffled. Tree: a -> b -> c, a -> d (fixed) -> e.
  std::vector<JointSpec> joints = {joint("j_bc", JointType::Prismatic, "b", "c"),
                                   joint("j_ab", JointType::Revolute, "a", "b"),
                                   joint("j_de", JointType::Continuous, "d", "e"),
                                   joint("j_ad", JointType::Fixed, "a", "d")};
  const Model m("tree", links({"e", "c", "b", "a", "d"}), joints);
  REQUIRE(m.name() == "tree");
  REQUIRE(m.nlinks() == 5);
  REQUIRE(m.njoints() == 4);
  REQUIRE(m.nq() == 3);
  REQUIRE(m.link(0).name == "a");
  REQUIRE(m.rootLink() == 0);
  // Every parent before its child; joint j is the parent joint of link j + 1.
  for (int i = 1; i < m.nlinks(); ++i) {
    REQUIRE(m.parentLink(i) < i);
    REQUIRE(m.parentJoint(i) == i - 1);
    REQUIRE(m.joint(i - 1).child == m.link(i).name);
    REQUIRE(m.link(m.parentLink(i)).name == m.joint(i - 1).parent);
  }
  // Depth-first preorder, children in the order their joints were given: a, b, c, e? no: j_ab given before j_ad.
  REQUIRE(m.link(1).name == "b");
  REQUIRE(m.link(2).name == "c");
  REQUIRE(m.link(3).name == "d");
  REQUIRE(m.link(4).name == "e");
  REQUIRE(m.qNames() == std::vector<std::string>{"j_ab", "j_bc", "j_de"});
  REQUIRE(m.qIndex("j_bc") == 1);
  REQUIRE(m.jointQIndex(m.jointIndex("j_ad")) == -1);
  REQUIRE(m.qJoint(2) == m.jointIndex("j_de"));
  REQUIRE(m.linkIndex("e") == 4);
  REQUIRE(m.hasLink("d"));
  REQUIRE_FALSE(m.hasLink("z"));
  REQUIRE(m.hasJoint("j_ab"));
  REQUIRE(m.childLinks(0) == std::vector<int>{1, 3});
  REQUIRE(m.isAncestor(0, 4));
  REQUIRE(m.isAncestor(3, 4));
  REQUIRE_FALSE(m.isAncestor(1, 4));
  REQUIRE(m.isAncestor(2, 2));
  // Axis normalized, limits in q order, continuous unlimited.
  REQUIRE(m.jointAxis(0).isApprox(Eigen::Vector3d::UnitZ(), 0.0));
  REQUIRE(m.joint(0).axis.norm() == Approx(1.0).epsilon(1e-15));
  REQUIRE(m.lowerLimits()[0] == -1.0);
  REQUIRE(m.upperLimits()[1] == 2.0);
  REQUIRE(std::isinf(m.lowerLimits()[2]));
  REQUIRE(std::isinf(m.upperLimits()[2]));
  REQUIRE(m.velocityLimits()[0] == 1.5);
  REQUIRE(m.neutralConfiguration() == Eigen::Vector3d::Zero());
  REQUIRE_FALSE(m.jointHasPost(0));

  REQUIRE_THROWS_WITH(m.linkIndex("nope"), Contains("no link named 'nope'"));
  REQUIRE_THROWS_WITH(m.jointIndex("nope"), Contains("no joint named 'nope'"));
  REQUIRE_THROWS_WITH(m.qIndex("j_ad"), Contains("joint 'j_ad' is fixed"));
  REQUIRE_THROWS_WITH(m.link(5), Contains("link index 5 out of range [0, 5)"));
  REQUIRE_THROWS_WITH(m.joint(-1), Contains("joint index -1 out of range"));
  REQUIRE_THROWS_WITH(m.qJoint(3), Contains("q index 3 out of range [0, 3)"));
  REQUIRE_THROWS_AS(m.checkConfiguration(Eigen::VectorXd::Zero(2)), vkc::InvalidArgument);
  REQUIRE_THROWS_WITH(m.checkConfiguration(Eigen::VectorXd::Zero(2), "start"), Contains("start has size 2"));
  Eigen::Vector3d bad(0, std::nan(""), 0);
  REQUIRE_THROWS_WITH(m.checkConfiguration(bad), Contains("(joint 'j_bc') is not finite"));
  REQUIRE_NOTHROW(m.checkConfiguration(Eigen::Vector3d(0.1, 0.2, 0.3)));
}

TEST_CASE("Model: neutral configuration is clamped into the limits", "[model]") {
  JointSpec j = joint("j", JointType::Prismatic, "a", "b");
  j.limits.lower = 0.5;
  j.limits.upper = 1.0;
  const Model m("m", links({"a", "b"}), {j});
  REQUIRE(m.neutralConfiguration()[0] == 0.5);
}

TEST_CASE("Model: the default model is a single world link", "[model]") {
  const Model m;
  REQUIRE(m.nlinks() == 1);
  REQUIRE(m.nq() == 0);
  REQUIRE(m.link(0).name == "world");
}

TEST_CASE("Model: every bad input is refused with a message naming the item", "[model]") {
  using vkc::InvalidArgument;
  auto ab = [] { return joint("j", JointType::Revolute, "a", "b"); };
  REQUIRE_THROWS_AS(Model("m", {}, {}), InvalidArgument);
  REQUIRE_THROWS_WITH(Model("m", {}, {}), Contains("expected at least one link"));
  REQUIRE_THROWS_WITH(Model("m", links({"a", ""}), {}), Contains("link 1 has an empty name"));
  REQUIRE_THROWS_WITH(Model("m", links({"a", "a"}), {}), Contains("duplicate link name 'a'"));
  {
    JointSpec j = ab();
    j.name = "";
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 0 has an empty name"));
  }
  REQUIRE_THROWS_WITH(Model("m", links({"a", "b", "c"}), {ab(), joint("j", JointType::Fixed, "b", "c")}),
                      Contains("duplicate joint name 'j'"));
  REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {joint("j", JointType::Fixed, "x", "b")}),
                      Contains("joint 'j': unknown parent link 'x'"));
  REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {joint("j", JointType::Fixed, "a", "y")}),
                      Contains("joint 'j': unknown child link 'y'"));
  REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {joint("j", JointType::Fixed, "a", "a")}),
                      Contains("parent and child are the same link 'a'"));
  REQUIRE_THROWS_WITH(
      Model("m", links({"a", "b", "c"}), {joint("j1", JointType::Fixed, "a", "c"), joint("j2", JointType::Fixed, "b", "c")}),
      Contains("link 'c' has two parent joints: 'j1' and 'j2'"));
  REQUIRE_THROWS_WITH(Model("m", links({"a", "b", "c"}), {ab()}), Contains("several root links ('a' and 'c')"));
  REQUIRE_THROWS_WITH(
      Model("m", links({"a", "b"}), {joint("j1", JointType::Fixed, "a", "b"), joint("j2", JointType::Fixed, "b", "a")}),
      Contains("no root link"));
  // A root plus a separate cycle: b <-> c.
  REQUIRE_THROWS_WITH(Model("m", links({"a", "b", "c"}),
                            {joint("j1", JointType::Fixed, "b", "c"), joint("j2", JointType::Fixed, "c", "b")}),
                      Contains("2 link(s) are not connected to the root 'a'"));
  {
    JointSpec j = ab();
    j.origin.translation().x() = std::numeric_limits<double>::infinity();
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': origin is not finite"));
  }
  {
    JointSpec j = ab();
    j.post.linear()(0, 0) = std::nan("");
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': post-transform is not finite"));
  }
  {
    JointSpec j = ab();
    j.limits.upper = std::nan("");
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': limits contain NaN"));
  }
  for (JointType t : {JointType::Revolute, JointType::Continuous, JointType::Prismatic}) {
    JointSpec j = joint("j", t, "a", "b");
    j.axis = Eigen::Vector3d::Zero();
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': axis has zero length"));
    j.axis = Eigen::Vector3d(1, std::nan(""), 0);
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': axis has zero length or is not finite"));
  }
  {
    JointSpec j = joint("j", JointType::Fixed, "a", "b");
    j.axis = Eigen::Vector3d::Zero();  // fixed joints may carry any axis
    REQUIRE_NOTHROW(Model("m", links({"a", "b"}), {j}));
  }
  {
    JointSpec j = ab();
    j.limits.lower = 1.0;
    j.limits.upper = 0.5;
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': lower limit 1 is above upper limit 0.5"));
    j.type = JointType::Continuous;  // position limits of a continuous joint are ignored
    REQUIRE_NOTHROW(Model("m", links({"a", "b"}), {j}));
  }
  {
    JointSpec j = ab();
    j.limits.velocity = 0.0;
    REQUIRE_THROWS_WITH(Model("m", links({"a", "b"}), {j}), Contains("joint 'j': velocity limit must be > 0, got 0"));
  }
}

TEST_CASE("Model: cast to float and AutoDiff keeps structure and numbers", "[model]") {
  std::mt19937 rng(3);
  const Model m = vkc::testing::randomTree(rng, 12, true).model;
  const vkc::ModelTpl<float> mf = m.cast<float>();
  const vkc::ModelTpl<AD6> ma = m.cast<AD6>();
  REQUIRE(mf.nq() == m.nq());
  REQUIRE(ma.nlinks() == m.nlinks());
  for (int j = 0; j < m.njoints(); ++j) {
    REQUIRE(mf.joint(j).name == m.joint(j).name);
    REQUIRE(mf.jointOrigin(j).matrix().cast<double>().isApprox(m.jointOrigin(j).matrix(), 1e-6));
    REQUIRE(ma.jointOrigin(j).translation()(0).value() == m.jointOrigin(j).translation()(0));
    REQUIRE(ma.jointAxis(j)(1).value() == m.jointAxis(j)(1));
  }
  for (int i = 0; i < m.nq(); ++i) REQUIRE(ma.lowerLimits()[i].value() == m.lowerLimits()[i]);
  const vkc::DataTpl<float> df(mf);
  REQUIRE(static_cast<int>(df.link_poses.size()) == m.nlinks());
  REQUIRE(df.q.size() == m.nq());
}

TEST_CASE("random_model: the generator is deterministic and covers all joint types", "[model][random]") {
  std::mt19937 a(11), b(11);
  const auto ta = vkc::testing::randomTree(a, 30, true), tb = vkc::testing::randomTree(b, 30, true);
  REQUIRE(ta.urdf == tb.urdf);
  REQUIRE(ta.model.nlinks() == 31);
  int count[4] = {0, 0, 0, 0};
  for (const auto& j : ta.model.joints()) ++count[static_cast<int>(j.type)];
  for (int c : count) REQUIRE(c > 0);
  std::mt19937 c(5);
  const auto chain = vkc::testing::randomTree(c, 10, false);
  for (int i = 1; i < chain.model.nlinks(); ++i) REQUIRE(chain.model.parentLink(i) == i - 1);
  std::mt19937 d(5);
  REQUIRE(vkc::testing::randomTree(d, 0, true).model.nlinks() == 1);
}
