// Tests of models/objects/*.urdf against the catalogue: every object loads, its root, joints, limits and key
// dimensions are the documented ones, and the robot's gripper placed at each grasp clears the object.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "model_geometry.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/scenes/catalogue.hpp"

using namespace vkc;

namespace {

Model load(const ObjectInfo& info) { return loadUrdf(modelPath(info.file)); }

/// Collision geometry of the robot's gripper (palm and fingers), placed so that ee_link is at T_world_ee.
std::vector<testing::PlacedGeometry> gripperAt(const Eigen::Isometry3d& T_world_ee) {
  static const Model robot = loadUrdf(modelPath(huskyUr5eInfo().file));
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq());
  Data d(robot);
  forwardKinematics(robot, d, q);
  const Eigen::Isometry3d T_world_robot = T_world_ee * d.link_poses[robot.linkIndex("ee_link")].inverse();
  std::vector<testing::PlacedGeometry> out;
  for (const auto& g : testing::placedGeometry(robot, q, T_world_robot, "robot")) {
    for (const std::string& l : huskyUr5eInfo().gripper_links)
      if (g.link == l) out.push_back(g);
  }
  return out;
}

Eigen::Isometry3d linkPose(const Model& m, const Eigen::VectorXd& q, const std::string& link) {
  Data d(m);
  forwardKinematics(m, d, q);
  return d.link_poses[m.linkIndex(link)];
}

using testing::config;

/// Bounding box of a link's collision geometry at q.
Eigen::AlignedBox3d linkBox(const Model& m, const Eigen::VectorXd& q, const std::string& link) {
  Eigen::AlignedBox3d b;
  for (const auto& g : testing::placedGeometry(m, q, Eigen::Isometry3d::Identity(), m.name()))
    if (g.link == link) b.extend(g.box);
  return b;
}

}  // namespace

TEST_CASE("every catalogue object loads with its documented root, joints and grasp link", "[models][objects]") {
  const std::vector<ObjectInfo> all = objectCatalogue();
  CHECK(all.size() == 13);
  std::set<std::string> names, links;
  for (const ObjectInfo& info : all) {
    CAPTURE(info.name);
    CHECK(names.insert(info.name).second);
    CHECK(objectInfo(info.name).file == info.file);
    const Model m = load(info);
    CHECK(m.link(m.rootLink()).name == info.root_link);
    CHECK(m.nq() == static_cast<int>(info.joints.size()));
    CHECK(m.qNames() == info.joints);
    for (const JointSpec& j : m.joints()) {
      if (j.type == JointType::Fixed) continue;
      CAPTURE(j.name);
      CHECK(j.type != JointType::Continuous);
      CHECK(j.limits.lower == Approx(j.type == JointType::Revolute && j.name.find("handle") != std::string::npos
                                         ? -M_PI / 2
                                         : 0.0)
                                  .margin(1e-12));  // closed at 0 (handles turn both ways)
      CHECK(j.limits.upper > 0.0);                   // ... and open toward positive values
      CHECK(std::isfinite(j.limits.velocity));
    }
    // Link names are unique across all shipped models (and never the robot's).
    const Model robot = loadUrdf(modelPath(huskyUr5eInfo().file));
    for (const LinkSpec& l : m.links()) {
      CAPTURE(l.name);
      CHECK(links.insert(l.name).second);
      CHECK_FALSE(robot.hasLink(l.name));
    }
    if (info.grasp) {
      REQUIRE(m.hasLink(info.grasp->link));
      const Eigen::Matrix3d R = info.grasp->T_grasp_ee.linear();
      CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
      CHECK(R.determinant() == Approx(1.0).margin(1e-12));
      CHECK_FALSE(info.grasp->description.empty());
      CHECK((info.grasp->T_ee_grasp() * info.grasp->T_grasp_ee).matrix().isIdentity(1e-12));
    }
    if (!info.tip_link.empty()) CHECK(m.hasLink(info.tip_link));
    CHECK_THROWS_AS(objectInfo("no_such_object"), InvalidArgument);
  }
}

TEST_CASE("the gripper at each grasp surrounds the grasp point without touching the object", "[models][grasp]") {
  for (const ObjectInfo& info : objectCatalogue()) {
    if (!info.grasp) continue;
    CAPTURE(info.name);
    const Model m = load(info);
    const Eigen::VectorXd q0 = config(m, info.initial_joint_values);  // e.g. the dishwasher's door open
    const Eigen::Isometry3d T_world_ee = linkPose(m, q0, info.grasp->link) * info.grasp->T_grasp_ee;
    // The grasp point lies on the held geometry (inside a collision primitive of the grasp link).
    bool inside = false;
    for (const auto& g : testing::placedGeometry(m, q0, Eigen::Isometry3d::Identity(), info.name))
      if (g.link == info.grasp->link && g.box.contains(T_world_ee.translation())) inside = true;
    CHECK(inside);
    // The open gripper clears every part of the object (including the held part: 0.01 m pad clearance).
    double closest = 1e9;
    for (const auto& hand : gripperAt(T_world_ee))
      for (const auto& part : testing::placedGeometry(m, q0, Eigen::Isometry3d::Identity(), info.name)) {
        CAPTURE(hand.link, part.link);
        const double d = testing::fclDistance(hand, part);
        CHECK(d > 0.0);
        closest = std::min(closest, d);
      }
    CHECK(closest < 0.05);  // ... and is actually at the object
  }
}

TEST_CASE("door: 1.1 m opening, handle at 0.95 m, hinge and handle ranges, panel clears the frame",
          "[models][objects][door]") {
  for (const ObjectInfo& info : {doorInfo(), narrowDoorInfo()}) {
    CAPTURE(info.name);
    const Model m = load(info);
    const bool narrow = info.name == "narrow_door";
    const std::string frame = info.root_link, hinge = info.joints[0], handle_joint = info.joints[1];
    const std::string panel = narrow ? "narrow_door_panel" : "door_panel";
    const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq());
    // Clear opening between the jambs.
    double inner_left = 1e9, inner_right = -1e9;
    for (const auto& g : testing::placedGeometry(m, q0, Eigen::Isometry3d::Identity(), info.name)) {
      if (g.link != frame || g.box.sizes().z() < 2.0) continue;  // the jambs (the header is 0.1 high)
      if (g.box.center().y() > 0) inner_left = std::min(inner_left, g.box.min().y());
      if (g.box.center().y() < 0) inner_right = std::max(inner_right, g.box.max().y());
    }
    const double opening = inner_left - inner_right;
    CHECK(opening == Approx(narrow ? 1.1 * huskyUr5eInfo().width : 1.1).margin(1e-3));
    // Joint ranges.
    const JointSpec& h = m.joint(m.jointIndex(hinge));
    CHECK(h.limits.lower == 0.0);
    CHECK(h.limits.upper == Approx(M_PI / 2).margin(1e-12));
    CHECK(h.axis.isApprox(Eigen::Vector3d::UnitZ()));
    const JointSpec& k = m.joint(m.jointIndex(handle_joint));
    CHECK(k.limits.lower == Approx(-M_PI / 2).margin(1e-12));
    CHECK(k.limits.upper == Approx(M_PI / 2).margin(1e-12));
    CHECK(std::abs(k.axis.x()) == Approx(1.0));  // about the door normal
    // Handle spindle at 0.95 m on the robot (-x) side.
    const Eigen::Vector3d spindle = linkPose(m, q0, info.grasp->link).translation();
    CHECK(spindle.z() == Approx(0.95).margin(1e-12));
    CHECK(spindle.x() < 0.0);
    // Opening swings the free edge to +x; pressing the lever (positive) moves its tip down.
    const Eigen::VectorXd open = config(m, {{hinge, 1.0}});
    CHECK(linkPose(m, open, info.grasp->link).translation().x() > 0.3);
    const Eigen::VectorXd pressed = config(m, {{handle_joint, 0.5}});
    const Eigen::Vector3d grip0 = (linkPose(m, q0, info.grasp->link) * info.grasp->T_grasp_ee).translation();
    const Eigen::Vector3d grip1 = (linkPose(m, pressed, info.grasp->link) * info.grasp->T_grasp_ee).translation();
    CHECK(grip1.z() < grip0.z() - 0.02);
    // The panel never touches the frame over its whole range.
    for (int i = 0; i <= 16; ++i) {
      const double a = (M_PI / 2) * i / 16.0;
      CAPTURE(a);
      const auto parts = testing::placedGeometry(m, config(m, {{hinge, a}}), Eigen::Isometry3d::Identity(), "d");
      for (const auto& p : parts)
        for (const auto& f : parts)
          if (p.link == panel && f.link == frame) CHECK(testing::fclDistance(p, f) > 0.0);
    }
  }
}

TEST_CASE("drawers: documented height, travel and clearance in their cabinets", "[models][objects][drawer]") {
  struct Case {
    ObjectInfo info;
    std::string drawer;
    double height, travel;
  };
  for (const Case& c : {Case{drawerCabinetInfo(), "drawer", 0.9, 0.8}, Case{lowDrawerCabinetInfo(), "low_drawer", 0.45, 0.35}}) {
    CAPTURE(c.info.name);
    const Model m = load(c.info);
    const JointSpec& j = m.joint(m.jointIndex(c.info.joints[0]));
    CHECK(j.type == JointType::Prismatic);
    CHECK(j.axis.isApprox(Eigen::Vector3d::UnitX()));
    CHECK(j.limits.lower == 0.0);
    CHECK(j.limits.upper == Approx(c.travel));
    const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq());
    CHECK(linkPose(m, q0, c.info.grasp->link).translation().z() == Approx(c.height).margin(1e-12));
    // Closed: the drawer front is flush with the cabinet front (x = 0); pulled fully: still in the cabinet.
    for (double s : {0.0, c.travel / 2, c.travel}) {
      CAPTURE(s);
      const Eigen::VectorXd q = config(m, {{c.info.joints[0], s}});
      const Eigen::AlignedBox3d drawer = linkBox(m, q, c.drawer);
      CHECK(drawer.max().x() == Approx(s).margin(1e-12));
      CHECK(drawer.min().x() < -0.05);
      for (const auto& p : testing::placedGeometry(m, q, Eigen::Isometry3d::Identity(), "c"))
        for (const auto& f : testing::placedGeometry(m, q, Eigen::Isometry3d::Identity(), "c"))
          if (p.link == c.drawer && f.link == c.info.root_link) CHECK(testing::fclDistance(p, f) > 0.0);
    }
  }
  // The Sec. IV-C drawer is the authors' 1.0 x 0.6 x 0.3.
  const Model m = load(drawerCabinetInfo());
  const Eigen::AlignedBox3d d = linkBox(m, Eigen::VectorXd::Zero(m.nq()), "drawer");
  CHECK(d.sizes().x() == Approx(1.0));
  CHECK(d.sizes().y() == Approx(0.6));
  CHECK(d.sizes().z() == Approx(0.3));
}

TEST_CASE("hinged furniture doors swing out without entering their bodies", "[models][objects][hinged]") {
  struct Case {
    ObjectInfo info;
    std::string door;
    double upper;
  };
  for (const Case& c : {Case{cabinetInfo(), "cabinet_door", M_PI / 2}, Case{fridgeInfo(), "fridge_door", M_PI},
                        Case{dishwasherInfo(), "dishwasher_door", M_PI / 2}}) {
    CAPTURE(c.info.name);
    const Model m = load(c.info);
    const JointSpec& j = m.joint(m.jointIndex(c.info.joints[0]));
    CHECK(j.limits.lower == 0.0);
    CHECK(j.limits.upper == Approx(c.upper).margin(1e-12));
    for (int i = 0; i <= 12; ++i) {
      const double a = c.upper * i / 12.0;
      CAPTURE(a);
      const Eigen::VectorXd q = config(m, {{c.info.joints[0], a}});
      const Eigen::AlignedBox3d door = linkBox(m, q, c.door);
      CHECK(door.max().x() > 0.0);  // in front of the body
      for (const auto& p : testing::placedGeometry(m, q, Eigen::Isometry3d::Identity(), "c"))
        for (const auto& f : testing::placedGeometry(m, q, Eigen::Isometry3d::Identity(), "c"))
          if (p.link == c.door && f.link == c.info.root_link) CHECK(testing::fclDistance(p, f) > -1e-6);
    }
  }
  // Handle heights and the fridge's authors' size (h 1.0, w 0.6, d 0.8).
  const Model fridge = load(fridgeInfo());
  const Eigen::VectorXd f0 = Eigen::VectorXd::Zero(fridge.nq());
  Eigen::AlignedBox3d all;
  for (const auto& g : testing::placedGeometry(fridge, f0, Eigen::Isometry3d::Identity(), "f"))
    if (g.link != "fridge_handle") all.extend(g.box);
  CHECK(all.sizes().x() == Approx(0.8));
  CHECK(all.sizes().y() == Approx(0.6));
  CHECK(all.sizes().z() == Approx(1.0));
  CHECK(linkPose(fridge, f0, "fridge_handle").translation().z() == Approx(0.75));
  const Model cabinet = load(cabinetInfo());
  CHECK(linkPose(cabinet, Eigen::VectorXd::Zero(cabinet.nq()), "cabinet_handle").translation().z() == Approx(1.0));
  CHECK(linkBox(cabinet, Eigen::VectorXd::Zero(cabinet.nq()), "cabinet_body").sizes().z() == Approx(1.9));
  // Dishwasher: the open door lies flat, the pulled rack stays above it and inside the tub's side walls.
  const Model dw = load(dishwasherInfo());
  const Eigen::VectorXd open = config(dw, {{"dishwasher_door_joint", M_PI / 2}, {"dishwasher_rack_joint", 0.45}});
  const Eigen::AlignedBox3d door = linkBox(dw, open, "dishwasher_door");
  CHECK(door.max().z() == Approx(0.12).margin(1e-9));
  CHECK(door.max().x() == Approx(0.72).margin(1e-9));
  const Eigen::AlignedBox3d rack = linkBox(dw, open, "dishwasher_rack");
  CHECK(rack.min().z() > door.max().z() + 0.3);
  CHECK(rack.max().x() == Approx(0.41).margin(1e-9));
  CHECK(rack.min().x() < 0.0);
  for (const auto& p : testing::placedGeometry(dw, open, Eigen::Isometry3d::Identity(), "d"))
    for (const auto& f : testing::placedGeometry(dw, open, Eigen::Isometry3d::Identity(), "d"))
      if (p.link == "dishwasher_rack" && f.link != "dishwasher_rack" && f.link != "dishwasher_rack_handle")
        CHECK(testing::fclDistance(p, f) > 0.0);
}

TEST_CASE("stick, cube, tables and chair have the documented sizes", "[models][objects][rigid]") {
  const Model stick = load(stickInfo());
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(0);
  const Eigen::AlignedBox3d s = linkBox(stick, none, "stick");
  CHECK(s.sizes().isApprox(Eigen::Vector3d(0.1, 0.8, 0.1)));
  CHECK(linkPose(stick, none, "stick_tip").translation().isApprox(Eigen::Vector3d(0, 0.4, 0)));
  // Held 0.7 m behind the tip.
  CHECK((stickInfo().grasp->T_grasp_ee.translation().head<2>() - Eigen::Vector2d(0, 0.4)).norm() ==
        Approx(0.7).margin(1e-12));
  const Model cube = load(targetCubeInfo());
  CHECK(linkBox(cube, none, "target_cube").sizes().isApprox(Eigen::Vector3d::Constant(0.1)));
  struct Table {
    ObjectInfo info;
    double height;
  };
  for (const Table& t : {Table{coffeeTableInfo(), 0.45}, Table{diningTableInfo(), 0.75}, Table{smallTableInfo(), 0.6},
                         Table{chairInfo(), 0.95}}) {
    CAPTURE(t.info.name);
    const Model m = load(t.info);
    const Eigen::AlignedBox3d b = linkBox(m, none, t.info.root_link);
    CHECK(b.min().z() == Approx(0.0).margin(1e-12));
    CHECK(b.max().z() == Approx(t.height).margin(1e-12));
    CHECK(b.center().head<2>().norm() < 1e-12);
  }
}
