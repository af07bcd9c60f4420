// Feasibility of the scenes for the robot: for every task, at the start (object closed) and at the goal (object
// open), some base pose near the grasp lets the arm put ee_link exactly on the grasp (numerical IK) with the whole
// robot free of collision with the scene and with itself. This does not plan anything; it checks that the models
// and scenes do not make a task impossible (a handle out of reach, a grasp inside a wall).
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <set>

#include "model_geometry.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/scenes/scene_file.hpp"

using namespace vkc;

namespace {

using testing::config;

/// Scene geometry with one object's joints overridden; also returns that object's grasp pose in the world.
std::vector<testing::PlacedGeometry> sceneAt(const Scene& s, const std::string& object,
                                             const std::map<std::string, double>& joints, Eigen::Isometry3d& grasp) {
  std::vector<testing::PlacedGeometry> out;
  for (const SceneObject& o : s.objects) {
    const Model m = loadUrdf(o.urdf);
    std::map<std::string, double> values = o.initial_joint_values;
    if (o.name == object)
      for (const auto& [j, v] : joints) values[j] = v;
    const Eigen::VectorXd q = config(m, values);
    for (auto& g : testing::placedGeometry(m, q, o.pose, o.name)) out.push_back(g);
    if (o.name == object) {
      Data d(m);
      forwardKinematics(m, d, q);
      grasp = o.pose * d.link_poses[m.linkIndex(o.grasp->link)] * o.grasp->T_grasp_ee;
    }
  }
  for (const SceneObstacle& ob : s.obstacles)
    out.push_back({ob.name, "", ob.shape, ob.pose, testing::worldAabb(ob.shape, ob.pose)});
  return out;
}

struct Reach {
  bool found = false;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // x, y, yaw
  double min_distance = 0.0;
  int candidates = 0;
};

/// Search base poses around the grasp for an IK solution free of collision.
Reach findReach(const Model& robot, const std::vector<testing::PlacedGeometry>& scene, const Eigen::Isometry3d& grasp,
                const Scene& s) {
  const RobotInfo info = huskyUr5eInfo();
  std::set<std::pair<std::string, std::string>> disabled;
  for (const auto& [a, b] : info.disabled_collision_pairs) {
    disabled.insert({a, b});
    disabled.insert({b, a});
  }
  const Eigen::Vector2d half(info.length / 2, info.width / 2);
  Data data(robot);
  IkOptions opt;
  opt.max_restarts = 8;
  opt.tolerance = 1e-6;
  const int ee = robot.linkIndex(info.ee_link);
  Reach best;
  const Eigen::Vector2d g = grasp.translation().head<2>();
  // Base positions on rings around the grasp point (nearest first), yaw in steps of 45 deg relative to the
  // direction toward the grasp.
  for (double d : {0.45, 0.55, 0.65, 0.75, 0.85, 0.95}) {
    for (int k = 0; k < 32; ++k) {
      const double phi = 2 * M_PI * k / 32;
      const Eigen::Vector2d b = g + d * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      for (int o = 0; o < 8; ++o) {
        const double offset = (o % 2 == 0 ? 1 : -1) * (M_PI / 4) * ((o + 1) / 2);  // 0, -45, 45, -90, ...
        const double yaw = phi + M_PI + offset;
        if (b.x() < s.bounds_min.x() || b.y() < s.bounds_min.y() || b.x() > s.bounds_max.x() ||
            b.y() > s.bounds_max.y())
          continue;
        bool footprint_free = true;
        for (const auto& p : scene)
          if (p.box.min().z() < 0.4 &&
              testing::rectangleOverlapsBox(b, half, yaw, p.box.min().head<2>(), p.box.max().head<2>()))
            footprint_free = false;
        if (!footprint_free) continue;
        ++best.candidates;
        const Eigen::Isometry3d T_world_base = detail::planarPose(b.x(), b.y(), info.base_height, yaw);
        Eigen::VectorXd seed = Eigen::VectorXd::Zero(robot.nq());
        for (int i = 0; i < 6; ++i) seed[robot.qIndex(info.arm_joints[i])] = info.home[i];
        const IkResult ik = solveIk(robot, data, ee, T_world_base.inverse() * grasp, seed, opt);
        if (ik.status != IkStatus::Converged) continue;
        const auto parts = testing::placedGeometry(robot, ik.q, T_world_base, "robot");
        double closest = 1e9;
        bool free = true;
        for (const auto& r : parts) {
          for (const auto& p : scene) {
            if (testing::overlapDepth(r.box, p.box) < -0.05) continue;  // far apart
            const double dist = testing::fclDistance(r, p);
            closest = std::min(closest, dist);
            if (dist <= 0.0) free = false;
          }
          for (const auto& r2 : parts) {
            if (&r2 <= &r || r2.link == r.link || disabled.count({r.link, r2.link})) continue;
            if (testing::fclDistance(r, r2) <= 0.0) free = false;
          }
          if (!free) break;
        }
        if (free) {
          best.found = true;
          best.base = Eigen::Vector3d(b.x(), b.y(), yaw);
          best.min_distance = closest;
          return best;
        }
      }
    }
  }
  return best;
}

}  // namespace

TEST_CASE("every task's grasp is reachable without collision at its start and at its goal", "[models][reach]") {
  const Model robot = loadUrdf(modelPath(huskyUr5eInfo().file));
  for (const Scene& s : {arenaScene(3), doorRoomScene(), drawerRoomScene(), householdScene()}) {
    for (const SceneTask& t : s.tasks) {
      std::vector<std::pair<std::string, std::map<std::string, double>>> states = {{"start", {}}};
      if (!t.joint_goals.empty()) states.push_back({"goal", t.joint_goals});
      for (const auto& [when, joints] : states) {
        CAPTURE(s.name, t.name, when);
        Eigen::Isometry3d grasp;
        const auto scene = sceneAt(s, t.object, joints, grasp);
        const Reach r = findReach(robot, scene, grasp, s);
        std::cout << "reach: " << s.name << " / " << t.name << " (" << when << "): "
                  << (r.found ? "base at (" : "NOT FOUND") << (r.found ? std::to_string(r.base.x()) : "") << ", "
                  << (r.found ? std::to_string(r.base.y()) : "") << ", yaw " << (r.found ? std::to_string(r.base.z()) : "")
                  << "), clearance " << r.min_distance << " m, " << r.candidates << " base candidates tried\n";
        CHECK(r.found);
      }
    }
  }
}
