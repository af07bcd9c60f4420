// Tests of models/husky_ur5e.urdf: the UR5e's DH kinematics, limits, reach, the mount on the Husky, the gripper
// frames, the collision budget and a self-collision-free home configuration.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "model_geometry.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/scenes/catalogue.hpp"

using namespace vkc;

namespace {

const Model& robot() {
  static const Model m = loadUrdf(modelPath(huskyUr5eInfo().file));
  return m;
}

Eigen::VectorXd armConfiguration(const Model& m, const Eigen::Matrix<double, 6, 1>& theta) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  const RobotInfo info = huskyUr5eInfo();
  for (int i = 0; i < 6; ++i) q[m.qIndex(info.arm_joints[i])] = theta[i];
  return q;
}

Eigen::Isometry3d pose(const Model& m, const Eigen::VectorXd& q, const std::string& link) {
  Data d(m);
  forwardKinematics(m, d, q);
  return d.link_poses[m.linkIndex(link)];
}

}  // namespace

TEST_CASE("husky_ur5e loads with the documented links, joints and frames", "[models][robot]") {
  const Model& m = robot();
  const RobotInfo info = huskyUr5eInfo();
  CHECK(m.name() == info.name);
  CHECK(m.link(m.rootLink()).name == info.base_link);
  CHECK(m.nq() == 6);  // the arm only: the planner adds the virtual base, the gripper is rigid
  CHECK(m.qNames() == info.arm_joints);
  for (const std::string& l : {info.ee_link, info.tool_link, info.arm_base_link})
    CHECK(m.hasLink(l));
  for (const std::string& l : info.gripper_links) CHECK(m.hasLink(l));
  for (const auto& [a, b] : info.disabled_collision_pairs) {
    CAPTURE(a, b);
    CHECK(m.hasLink(a));
    CHECK(m.hasLink(b));
  }
}

TEST_CASE("husky_ur5e FK from the arm base to tool0 equals UR's DH product", "[models][robot][dh]") {
  const Model& m = robot();
  std::mt19937 rng(20210927);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<Eigen::Matrix<double, 6, 1>> configs;
  configs.push_back(Eigen::Matrix<double, 6, 1>::Zero());
  Eigen::Matrix<double, 6, 1> t;
  t << 0.3, -1.2, 1.9, -0.4, 0.8, 2.5;
  configs.push_back(t);
  t << M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0.0;
  configs.push_back(t);
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 6; ++i) t[i] = angle(rng);
    configs.push_back(t);
  }
  for (const auto& theta : configs) {
    CAPTURE(theta.transpose());
    const Eigen::VectorXd q = armConfiguration(m, theta);
    const Eigen::Isometry3d T_base_tool = pose(m, q, "ur_base_link").inverse() * pose(m, q, "tool0");
    const Eigen::Isometry3d dh = testing::ur5eDh(theta);
    CHECK((T_base_tool.matrix() - dh.matrix()).cwiseAbs().maxCoeff() < 1e-12);
  }
  // At zero the flange is at (a2 + a3, -d4, d1 - d5)... in UR's base frame: x = -(0.425 + 0.3922).
  const Eigen::Isometry3d T0 = testing::ur5eDh(Eigen::Matrix<double, 6, 1>::Zero());
  CHECK(T0.translation().x() == Approx(-0.8172).margin(1e-12));
  CHECK(T0.translation().y() == Approx(-0.1333 - 0.0996).margin(1e-12));
  CHECK(T0.translation().z() == Approx(0.1625 - 0.0997).margin(1e-12));
}

TEST_CASE("husky_ur5e arm limits follow the documented choice", "[models][robot][limits]") {
  const Model& m = robot();
  const RobotInfo info = huskyUr5eInfo();
  for (int i = 0; i < 6; ++i) {
    const int qi = m.qIndex(info.arm_joints[i]);
    CAPTURE(info.arm_joints[i]);
    const double range = i == 5 ? 2 * M_PI : M_PI;  // +-pi except wrist 3 (+-2 pi)
    CHECK(m.lowerLimits()[qi] == Approx(-range).margin(1e-12));
    CHECK(m.upperLimits()[qi] == Approx(range).margin(1e-12));
    CHECK(m.velocityLimits()[qi] == Approx(i < 3 ? 3.14 : 6.28));
    CHECK(m.joint(m.jointIndex(info.arm_joints[i])).limits.effort == Approx(i < 3 ? 150.0 : 28.0));
  }
}

TEST_CASE("husky_ur5e reach from the shoulder is about 0.85 m (by FK)", "[models][robot][reach]") {
  const Model& m = robot();
  // Stretched arm (q = 0): shoulder (on the pan and lift axes) to the flange centre.
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq());
  const Eigen::Vector3d shoulder = pose(m, q0, "shoulder_link").translation();
  const double stretched = (pose(m, q0, "tool0").translation() - shoulder).norm();
  // sqrt((a2 + a3)^2 + (d4 + d6)^2 + d5^2): 0.8172 along the arm, 0.2329 sideways, 0.0997 down.
  CHECK(stretched == Approx(std::sqrt(0.8172 * 0.8172 + 0.2329 * 0.2329 + 0.0997 * 0.0997)).margin(1e-9));
  // Over all configurations (the distance depends on theta3..theta5 only), in frame F2 the flange is at
  //   xy = (a2, 0) + R(th3) [(a3, 0) + R(th4) (-d6 sin th5, -d5)],  z = d4 + d6 cos th5,
  // so its largest distance is max over th5 of sqrt((|a2| + |a3| + sqrt(d6^2 sin^2 + d5^2))^2 + (d4 + d6 cos)^2).
  double bound = 0.0;
  for (int k = 0; k <= 100000; ++k) {
    const double th5 = M_PI * k / 100000.0;
    const double planar = 0.425 + 0.3922 + std::hypot(0.0996 * std::sin(th5), 0.0997);
    bound = std::max(bound, std::hypot(planar, 0.1333 + 0.0996 * std::cos(th5)));
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double best = 0.0;
  for (int k = 0; k < 4000; ++k) {
    Eigen::Matrix<double, 6, 1> t;
    for (int i = 0; i < 6; ++i) t[i] = angle(rng);
    const Eigen::VectorXd q = armConfiguration(m, t);
    best = std::max(best, (pose(m, q, "tool0").translation() - pose(m, q, "shoulder_link").translation()).norm());
  }
  CHECK(best <= bound + 1e-9);
  CHECK(best > bound - 0.01);
  CHECK(stretched == Approx(0.85).margin(0.01));  // UR's datasheet: 850 mm reach
  // The grasp point is 0.12 m further along the tool axis.
  const Eigen::Isometry3d tool_ee = pose(m, q0, "tool0").inverse() * pose(m, q0, "ee_link");
  CHECK((tool_ee.translation() - Eigen::Vector3d(0, 0, 0.12)).norm() < 1e-12);
  CHECK(tool_ee.linear().isIdentity(1e-12));
}

TEST_CASE("husky_ur5e arm base sits on the Husky's top plate, facing forward", "[models][robot][mount]") {
  const Model& m = robot();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq());
  const Eigen::Isometry3d mount = pose(m, q0, "ur_base_link");
  CHECK((mount.translation() - Eigen::Vector3d(0, 0, 0.245)).norm() < 1e-12);
  // The top of base_link's chassis box is the plate: its upper face must be the arm base's z.
  const auto geoms = testing::placedGeometry(m, q0, Eigen::Isometry3d::Identity(), "robot");
  double chassis_top = -1.0, arm_bottom = 10.0;
  for (const auto& g : geoms) {
    if (g.link == "base_link") chassis_top = std::max(chassis_top, g.box.max().z());
    if (g.link == "ur_base_link") arm_bottom = std::min(arm_bottom, g.box.min().z());
  }
  CHECK(chassis_top == Approx(0.245).margin(1e-12));
  CHECK(arm_bottom == Approx(0.245).margin(1e-12));
  // At q = 0 the UR5e stretches along +x of base_link (mount yawed by pi).
  const Eigen::Vector3d wrist = pose(m, q0, "wrist_1_link").translation();
  CHECK(wrist.x() == Approx(0.8172).margin(1e-12));
  // Wheel boxes reach the floor: base_link is base_height above it.
  double lowest = 10.0;
  for (const auto& g : geoms) lowest = std::min(lowest, g.box.min().z());
  CHECK(lowest == Approx(-huskyUr5eInfo().base_height).margin(1e-4));
}

TEST_CASE("husky_ur5e footprint and collision budget", "[models][robot][geometry]") {
  const Model& m = robot();
  const RobotInfo info = huskyUr5eInfo();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq());
  const auto geoms = testing::placedGeometry(m, q0, Eigen::Isometry3d::Identity(), "robot");
  Eigen::AlignedBox3d base;
  for (const auto& g : geoms)
    if (g.link == "base_link") base.extend(g.box);
  CHECK(base.sizes().x() == Approx(info.length).margin(1e-12));
  CHECK(base.sizes().y() == Approx(info.width).margin(1e-12));
  CHECK(info.footprint_radius == Approx(std::hypot(info.length / 2, info.width / 2)).margin(1e-4));
  // 10-15 primitives, no meshes.
  CHECK(geoms.size() >= 10);
  CHECK(geoms.size() <= 15);
  for (const auto& g : geoms) CHECK(g.shape.type != ShapeType::Mesh);
}

TEST_CASE("husky_ur5e home configuration is compact and free of self-collision", "[models][robot][home]") {
  const Model& m = robot();
  const RobotInfo info = huskyUr5eInfo();
  REQUIRE(info.home.size() == 6);
  Eigen::Matrix<double, 6, 1> theta = info.home;
  const Eigen::VectorXd q = armConfiguration(m, theta);
  for (int i = 0; i < m.nq(); ++i) {
    CHECK(q[i] >= m.lowerLimits()[i]);
    CHECK(q[i] <= m.upperLimits()[i]);
  }
  // Tool pointing straight down, hand above the plate and within the base's length.
  const Eigen::Isometry3d ee = pose(m, q, "ee_link");
  CHECK(ee.linear().col(2).z() == Approx(-1.0).margin(1e-9));
  const auto geoms = testing::placedGeometry(m, q, Eigen::Isometry3d::Identity(), "robot");
  std::set<std::pair<std::string, std::string>> disabled;
  for (const auto& [a, b] : info.disabled_collision_pairs) {
    disabled.insert({a, b});
    disabled.insert({b, a});
  }
  double min_distance = 1e9;
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    if (geoms[i].link != "base_link" && geoms[i].link != "ur_base_link") {
      CHECK(geoms[i].box.min().z() > 0.245 + 0.05);  // the moving arm clears the plate
      CHECK(std::abs(geoms[i].box.max().x()) < info.length / 2);  // and stays within the bumpers
      CHECK(std::abs(geoms[i].box.min().x()) < info.length / 2);
    }
    for (std::size_t j = i + 1; j < geoms.size(); ++j) {
      if (geoms[i].link == geoms[j].link || disabled.count({geoms[i].link, geoms[j].link})) continue;
      CAPTURE(geoms[i].link, geoms[j].link);
      const double d = testing::fclDistance(geoms[i], geoms[j]);
      CHECK(d > 0.01);
      min_distance = std::min(min_distance, d);
    }
  }
  CHECK(min_distance < 1e9);
}

TEST_CASE("husky_ur5e disabled pairs are exactly the touching or never-meeting ones", "[models][robot][acm]") {
  const Model& m = robot();
  const RobotInfo info = huskyUr5eInfo();
  // Every parent/child pair of links with geometry is disabled (they touch by construction).
  std::set<std::pair<std::string, std::string>> disabled;
  for (const auto& [a, b] : info.disabled_collision_pairs) {
    disabled.insert({a, b});
    disabled.insert({b, a});
  }
  for (int i = 1; i < m.nlinks(); ++i) {
    const int p = m.parentLink(i);
    if (m.link(i).collision.empty() || m.link(p).collision.empty()) continue;
    CAPTURE(m.link(p).name, m.link(i).name);
    CHECK(disabled.count({m.link(p).name, m.link(i).name}) == 1);
  }
  // The "never meeting" pairs keep a positive distance over seeded random arm configurations.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double d_base_shoulder = 1e9, d_arm_base_upper = 1e9;
  for (int k = 0; k < 300; ++k) {
    Eigen::Matrix<double, 6, 1> t;
    for (int i = 0; i < 6; ++i) t[i] = angle(rng);
    const auto geoms = testing::placedGeometry(m, armConfiguration(m, t), Eigen::Isometry3d::Identity(), "robot");
    for (const auto& a : geoms)
      for (const auto& b : geoms) {
        if (a.link == "base_link" && b.link == "shoulder_link")
          d_base_shoulder = std::min(d_base_shoulder, testing::fclDistance(a, b));
        if (a.link == "ur_base_link" && b.link == "upper_arm_link")
          d_arm_base_upper = std::min(d_arm_base_upper, testing::fclDistance(a, b));
      }
  }
  CHECK(d_base_shoulder > 0.05);
  CHECK(d_arm_base_upper > 0.0);
}
