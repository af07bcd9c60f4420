// Bad input to the graph operations (issue #16, D11): joint values that are not finite or outside the limits, a
// second virtual base, and attach() with virtual-joint axes of extreme magnitude.
#include <catch2/catch.hpp>

#include "graph_helpers.hpp"

#include <limits>

using namespace graph_test;
using vkc::VkcState;
using Catch::Contains;

namespace {

/// The UR5e-like arm on a virtual base, with the door resting in front of it.
VkcState armAndDoor() {
  VkcState s = vkc::makeVkcState(ur5eArm(), "base_link");
  return vkc::addObject(s, "door", doorModel(), xyzRpy(1.5, 0, 0, 0, 0, 0));
}

/// A model with a continuous joint (no position limits).
Model wheelModel() {
  std::vector<LinkSpec> links{{"chassis", {}, {}}, {"wheel", {}, {}}};
  std::vector<JointSpec> j{joint("wheel_joint", JointType::Continuous, "chassis", "wheel", xyzRpy(0, 0, 0, 0, 0, 0))};
  return Model("wheeled", links, j);
}

}  // namespace

TEST_CASE("withJointValue: NaN and infinite values are refused naming the joint", "[graph][errors]") {
  const VkcState s = armAndDoor();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(s.withJointValue("base_x", nan), vkc::InvalidArgument);
  CHECK_THROWS_WITH(s.withJointValue("base_x", nan), Contains("joint 'base_x'") && Contains("finite"));
  CHECK_THROWS_WITH(s.withJointValue("door_hinge", inf), Contains("joint 'door_hinge'") && Contains("inf"));
  CHECK_THROWS_WITH(s.withJointValue("no_joint", 0.0), Contains("no_joint"));
}

TEST_CASE("withJointValue: values outside the limits are refused naming joint, value and limits", "[graph][errors]") {
  const VkcState s = armAndDoor();
  CHECK_THROWS_AS(s.withJointValue("base_x", 11.0), vkc::InvalidArgument);
  CHECK_THROWS_WITH(s.withJointValue("base_x", 11.0),
                    Contains("joint 'base_x'") && Contains("value 11") && Contains("[-10, 10]"));
  CHECK_THROWS_WITH(s.withJointValue("door_hinge", -0.1),
                    Contains("joint 'door_hinge'") && Contains("value -0.1") && Contains("[0, 1.5708]"));
  // The limits themselves are allowed, and the value lands in q.
  const VkcState at = s.withJointValue("base_x", 10.0).withJointValue("door_hinge", M_PI / 2);
  CHECK(at.jointValue("base_x") == 10.0);
  CHECK(at.jointValue("door_hinge") == M_PI / 2);
  CHECK(s.jointValue("base_x") == 0.0);  // the input is untouched
  // A continuous joint has no position limits.
  const VkcState w = vkc::makeVkcState(wheelModel(), "chassis");
  CHECK(w.withJointValue("wheel_joint", 1e6).jointValue("wheel_joint") == 1e6);
}

TEST_CASE("addVirtualBase: a model that already has a virtual base is refused, whatever the names", "[graph][base]") {
  const Model arm = ur5eArm();
  const Model once = vkc::addVirtualBase(arm, "base_link");
  REQUIRE(once.nq() == arm.nq() + 3);
  vkc::VirtualBaseOptions other;
  other.world_link = "map";
  other.x_joint = "vx";
  other.y_joint = "vy";
  other.yaw_joint = "vyaw";
  other.x_link = "vx_link";
  other.y_link = "vy_link";
  CHECK_THROWS_AS(vkc::addVirtualBase(once, "base_link", other), vkc::InvalidArgument);
  CHECK_THROWS_WITH(vkc::addVirtualBase(once, "base_link", other),
                    Contains("already has a virtual base") && Contains("'base_x', 'base_y', 'base_yaw'") &&
                        Contains("root link 'world'"));
  // The same through makeVkcState, and with the default names.
  CHECK_THROWS_WITH(vkc::makeVkcState(once, "base_link", other), Contains("already has a virtual base"));
  CHECK_THROWS_WITH(vkc::addVirtualBase(once, "base_link"), Contains("already has a virtual base"));
  // Renamed bases are recognized too.
  const Model renamed = vkc::addVirtualBase(arm, "base_link", other);
  CHECK_THROWS_WITH(vkc::addVirtualBase(renamed, "base_link"),
                    Contains("'vx', 'vy', 'vyaw'") && Contains("root link 'map'"));
  // No false alarm on a robot whose first joint is a prismatic x joint only.
  std::vector<LinkSpec> links{{"rail", {}, {}}, {"cart", {}, {}}, {"top", {}, {}}};
  std::vector<JointSpec> j{
      joint("slide", JointType::Prismatic, "rail", "cart", xyzRpy(0, 0, 0, 0, 0, 0), Eigen::Vector3d::UnitX(), -1, 1),
      joint("lift", JointType::Prismatic, "cart", "top", xyzRpy(0, 0, 0, 0, 0, 0), Eigen::Vector3d::UnitZ(), 0, 1)};
  const Model gantry("gantry", links, j);
  CHECK(vkc::addVirtualBase(gantry, "rail").nq() == 5);
}

TEST_CASE("attach: a virtual joint axis of extreme magnitude is normalized, not taken for zero", "[graph][attach]") {
  const VkcState s = armAndDoor();
  const VkcState ref = vkc::attach(s, "tool0", "door", "handle", std::nullopt,
                                   vkc::VirtualJoint::revolute(Eigen::Vector3d::UnitZ()));
  const VkcState huge = vkc::attach(s, "tool0", "door", "handle", std::nullopt,
                                    vkc::VirtualJoint::revolute(Eigen::Vector3d(0, 0, 1e200)));
  const Eigen::Vector3d axis = huge.model.joint(huge.model.jointIndex("door_attach")).axis;
  CHECK(axis == Eigen::Vector3d::UnitZ());
  CHECK(huge.model.joint(huge.model.jointIndex("door_attach")).axis ==
        ref.model.joint(ref.model.jointIndex("door_attach")).axis);
  // Same kinematics as the unit axis at a turned virtual joint.
  const VkcState a = ref.withJointValue("door_attach", 0.4), b = huge.withJointValue("door_attach", 0.4);
  CHECK(poseDiff(a.linkPose("door"), b.linkPose("door")) == 0.0);
  // Tiny and mixed-magnitude axes.
  const VkcState tiny = vkc::attach(s, "tool0", "door", "handle", std::nullopt,
                                    vkc::VirtualJoint::prismatic(Eigen::Vector3d(1e-200, 0, 0), -0.1, 0.1));
  CHECK(tiny.model.joint(tiny.model.jointIndex("door_attach")).axis == Eigen::Vector3d::UnitX());
  const VkcState mixed = vkc::attach(s, "tool0", "door", "handle", std::nullopt,
                                     vkc::VirtualJoint::revolute(Eigen::Vector3d(3e250, 4e250, 0)));
  const Eigen::Vector3d m = mixed.model.joint(mixed.model.jointIndex("door_attach")).axis;
  CHECK(m.x() == Approx(0.6).epsilon(1e-15));
  CHECK(m.y() == Approx(0.8).epsilon(1e-15));
  // Zero and non-finite axes are still refused, naming the axis.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(vkc::attach(s, "tool0", "door", "handle", std::nullopt,
                                vkc::VirtualJoint::revolute(Eigen::Vector3d::Zero())),
                    Contains("object 'door'") && Contains("axis"));
  CHECK_THROWS_WITH(vkc::attach(s, "tool0", "door", "handle", std::nullopt,
                                vkc::VirtualJoint::revolute(Eigen::Vector3d(nan, 0, 1))),
                    Contains("axis") && Contains("nan"));
  // A fixed joint ignores its axis.
  vkc::VirtualJoint fixed = vkc::VirtualJoint::fixed();
  fixed.axis = Eigen::Vector3d::Zero();
  CHECK_NOTHROW(vkc::attach(s, "tool0", "door", "handle", std::nullopt, fixed));
}
