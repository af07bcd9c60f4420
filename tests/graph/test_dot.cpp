// Pictures of trees: toDot() lists every link as a node and every joint as a labelled edge, highlights exactly the
// chain's path; toTreeString() prints one line per link. Also: a VKC model casts to float like any model.
#include <catch2/catch.hpp>
#include <regex>

#include "graph_helpers.hpp"

using namespace graph_test;

TEST_CASE("toDot: nodes, labelled edges, highlighted chain", "[graph][dot]") {
  std::mt19937 rng(60);
  const Model robot = randomModel(rng, 9, true, "robot \"x\"");
  vkc::VkcState s = vkc::makeVkcState(robot, robot.link(0).name);
  s = vkc::addObject(s, "door", doorModel(), randomPose(rng, 2.0));
  s = vkc::attach(s, robot.link(robot.nlinks() - 1).name, "door", "handle");
  const vkc::Chain c = vkc::extractChain(s, "frame");
  const std::string dot = vkc::toDot(s.model, c);
  CHECK(dot.rfind("digraph \"robot \\\"x\\\"\" {", 0) == 0);  // quotes escaped
  CHECK(dot.back() == '\n');
  for (int i = 0; i < s.model.nlinks(); ++i) CHECK(dot.find("\"" + s.model.link(i).name + "\"") != std::string::npos);
  int highlighted = 0;
  for (const JointSpec& j : s.model.joints()) {
    const std::string edge = "\"" + j.parent + "\" -> \"" + j.child + "\" [label=\"" + j.name + "\\n(" +
                             vkc::toString(j.type) + ")\"";
    const auto pos = dot.find(edge);
    REQUIRE(pos != std::string::npos);
    const std::string line = dot.substr(pos, dot.find('\n', pos) - pos);
    const bool hl = line.find("red3") != std::string::npos;
    highlighted += hl;
    bool on_path = false;
    for (int pj : c.path_joints) on_path = on_path || s.model.joint(pj).name == j.name;
    CHECK(hl == on_path);
    CHECK((line.find("dashed") != std::string::npos) == (j.type == JointType::Fixed));
  }
  CHECK(highlighted == static_cast<int>(c.path_joints.size()));
  const std::string plain = vkc::toDot(s.model);
  CHECK(plain.find("red3") == std::string::npos);
  CHECK(std::count(plain.begin(), plain.end(), '>') == s.model.njoints());  // one "->" per joint
  // a chain of another model is refused
  const vkc::Chain other = vkc::extractChain(robot, robot.link(1).name, robot.neutralConfiguration());
  CHECK_THROWS_AS(vkc::toDot(s.model, other), vkc::InvalidArgument);
}

TEST_CASE("toTreeString: one line per link, indented by depth", "[graph][dot]") {
  const Model door = doorModel();
  CHECK(vkc::toTreeString(door) ==
        "frame\n  door  <- door_hinge (revolute)\n    handle  <- handle_joint (fixed)\n");
  CHECK(vkc::toTreeString(vkc::reroot(door, "handle")) ==
        "handle\n  door  <- handle_joint (fixed)\n    frame  <- door_hinge (revolute)\n");
}

TEST_CASE("a VKC model casts to float and keeps its FK", "[graph][scalar]") {
  std::mt19937 rng(61);
  const Model robot = randomModel(rng, 6, true, "robot");
  vkc::VkcState s = vkc::makeVkcState(robot, robot.link(1).name);
  s = vkc::addObject(s, "door", doorModel(), randomPose(rng, 1.0));
  s = vkc::attach(s, robot.link(3).name, "door", "door", std::nullopt, vkc::VirtualJoint::revolute(Eigen::Vector3d::UnitX()));
  s = s.withConfiguration(randomQ(s.model, rng));
  const vkc::ModelTpl<float> mf = s.model.cast<float>();
  vkc::DataTpl<float> df(mf);
  vkc::forwardKinematics(mf, df, s.q.cast<float>());
  vkc::Data d(s.model);
  vkc::forwardKinematics(s.model, d, s.q);
  for (int i = 0; i < s.model.nlinks(); ++i)
    CHECK((df.link_poses[i].matrix().cast<double>() - d.link_poses[i].matrix()).cwiseAbs().maxCoeff() < 1e-4);
}
