// Tutorial 05: open a door and a drawer with ONE goal each on the Virtual Kinematic Chain.
// Paper: Sec. IV-C (Fig. 4e, 4m), with the planner of Sec. II-III (Eqs. (1)-(7)) and the A*-based
// initialization of Sec. IV-B. Baselines B1/B2 are not part of this tutorial.
#include <cstdio>
#include <filesystem>
#include <string>

#include "vkc/io/csv.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/viz/gltf.hpp"
#include "vkc/viz/svg.hpp"

namespace {

void printStage(const char* name, const vkc::PlanResult& r) {
  const vkc::PlanTiming& t = r.timing;
  std::printf("  %-6s %-10s SCO %-15s %3d iterations %3d QPs, %.3f s (IK %.3f, A* %.3f, kinematics %.3f, "
              "collision %.3f, QP %.3f, validation %.3f)\n",
              name, vkc::toString(r.status), vkc::toString(r.sco.status), r.sco.iterations, r.sco.qp_solves, t.total,
              t.ik, t.astar, t.kinematics, t.collision, t.qp, t.validation);
  std::printf("         worst violations: closed chain %.1e, velocity %.1e, acceleration %.1e, collision depth %.1e\n",
              r.worst_violation[static_cast<int>(vkc::ConstraintType::ClosedChain)],
              r.worst_violation[static_cast<int>(vkc::ConstraintType::Velocity)],
              r.worst_violation[static_cast<int>(vkc::ConstraintType::Acceleration)],
              r.worst_violation[static_cast<int>(vkc::ConstraintType::Collision)]);
}

// 5. The motion in 3D: a glTF 2.0 file (vkc::GltfScene; any glTF viewer plays its animation) with every link of the
// robot and the objects, the obstacles, the base path and the start region, and beside it an offline replay page
// (vkc::writeReplayHtml(): open it by double-click). The joined trajectory is in the scene model's joint names, so
// the scene model's forward kinematics gives every link's world pose in both stages; 0.2 s per waypoint.
void write3d(const vkc::TaskSetup& setup, const vkc::SceneTask& task, const std::string& task_name,
             const vkc::TaskPlanResult& r, const std::vector<Eigen::Vector2d>& base_path,
             const std::filesystem::path& out) {
  const Eigen::MatrixXd q = vkc::fullTrajectory(setup.state.model, setup.state.q, r.joint_names, r.trajectory);
  vkc::GltfScene scene3d(vkc::GltfScene::uniformTimes(static_cast<int>(q.rows()), 0.2));
  scene3d.setTitle(task_name);
  scene3d.addVkcState(setup.state, q);
  scene3d.addObstacles(setup.obstacles);
  std::vector<Eigen::Vector3d> path3d;
  for (const Eigen::Vector2d& p : base_path) path3d.emplace_back(p.x(), p.y(), 0.01);
  scene3d.addPath("base path", path3d);
  scene3d.addRegion("start region", task.start.min, task.start.max);
  scene3d.write((out / (task_name + ".glb")).string());
  try {
    const std::filesystem::path page = std::filesystem::absolute(out / (task_name + "_replay.html"));
    vkc::writeReplayHtml(page.string(), scene3d.glb(), task_name);
    std::printf("   wrote %s.glb and the 3D replay, open it in a browser: file://%s\n", task_name.c_str(),
                page.lexically_normal().string().c_str());
  } catch (const vkc::RuntimeError& e) {  // no template: the .glb is still there, any glTF viewer plays it
    std::printf("   wrote %s.glb; no replay page: %s\n", task_name.c_str(), e.what());
  }
}

bool runTask(const vkc::Scene& scene, const std::string& task_name, const std::filesystem::path& out) {
  const vkc::SceneTask& task = vkc::sceneTask(scene, task_name);
  const Eigen::Vector3d start = task.start.nominal;
  std::printf("\n== %s: %s\n", task_name.c_str(), task.description.c_str());
  std::printf("   start base (x, y, yaw) = (%.2f, %.2f, %.2f); the ONE goal:", start.x(), start.y(), start.z());
  for (const auto& kv : task.joint_goals) std::printf(" %s = %.2f", kv.first.c_str(), kv.second);
  std::printf("\n");

  // 1. The scene as one VkcState: robot on its virtual base (x, y, yaw) + the objects; obstacles; allowed pairs.
  const vkc::TaskSetup setup = vkc::setupTask(scene, task_name, start);
  if (!setup.ok) {
    std::printf("   setup failed: %s\n", setup.reason.c_str());
    return false;
  }
  // 2. Plan: reach the grasp (Cartesian goal), attach (the VKC), then the joint goal with the closed chain.
  vkc::PlannerOptions options;  // T = 30, A* initialization, the authors' weights and limits
  const vkc::TaskPlanResult r = vkc::planTask(setup, options);
  printStage("reach", r.reach);
  printStage("act", r.act);
  std::printf("   result: %s %s\n", vkc::toString(r.status), r.reason.c_str());

  // 3. Metrics of Sec. IV-C over the whole motion (both stages).
  const vkc::PlanMetrics m =
      vkc::computeMetrics(r.trajectory, r.roles, r.status == vkc::PlanStatus::Success, r.planning_time);
  std::printf("   success %s, base effort %.3f m, arm effort %.3f rad, planning time %.3f s\n",
              m.success ? "yes" : "no", m.base_effort, m.arm_effort, m.planning_time);

  // 4. Export: the trajectory in the robot's and the object's own joint names, and a top-down picture.
  vkc::writeTrajectoryCsv((out / (task_name + ".csv")).string(), r.joint_names, r.trajectory);
  vkc::TopDownSvg svg(80.0);
  svg.setTitle(task_name + ": one goal on the VKC, seen from above");
  svg.addObstacles(setup.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
  const vkc::PlanningProblem reach = vkc::stageProblem(setup, setup.state, setup.robot.ee_link);
  const std::vector<std::string> base_links{setup.robot.base_link};
  const vkc::VkcObject& object = setup.state.object(setup.object);
  svg.addLinkFootprints(reach.model, r.reach.initial_trajectory, object.links, 100, {"#000000", "#dddddd", 1.0, 1.0},
                        "object at the start");
  if (r.act.trajectory.rows() > 0) {
    const vkc::PlanningProblem act = vkc::stageProblem(setup, r.grasped, r.grasped.object(setup.object).root_link);
    svg.addLinkFootprints(act.model, r.act.trajectory, object.links, 3, {"#b8860b", "#f0d78c", 0.35, 1.0},
                          "object sweep (act)");
    svg.addLinkFootprints(act.model, r.act.trajectory, base_links, 6, {"#1f77b4", "none", 0.6, 1.0},
                          "base footprints (act)");
  }
  svg.addLinkFootprints(reach.model, r.reach.trajectory, base_links, 6, {"#2ca02c", "none", 0.6, 1.0},
                        "base footprints (reach)");
  std::vector<Eigen::Vector2d> base_path;
  for (int t = 0; t < r.trajectory.rows(); ++t) base_path.emplace_back(r.trajectory(t, 0), r.trajectory(t, 1));
  svg.addPath(r.reach.base_path, {"#d62728", "none", 0.8, 1.0}, "A* path (initialization)");
  svg.addPath(base_path, {"#000000", "none", 1.0, 2.0}, "planned base path");
  svg.addLabel(base_path.front(), "start");
  svg.cropToAction(0.5);
  svg.write((out / (task_name + ".svg")).string());
  std::printf("   wrote %s.csv (%d waypoints x %zu joints) and %s.svg\n", task_name.c_str(),
              static_cast<int>(r.trajectory.rows()), r.joint_names.size(), task_name.c_str());
  if (base_path.size() >= 2) write3d(setup, task, task_name, r, base_path, out);
  return m.success;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/05_door_drawer";
  std::filesystem::create_directories(out);
  const bool door = runTask(vkc::doorRoomScene(), "open_door", out);
  const bool drawer = runTask(vkc::drawerRoomScene(), "open_drawer", out);
  std::printf("\ndoor: %s, drawer: %s\n", door ? "success" : "failure", drawer ? "success" : "failure");
  return door && drawer ? 0 : 1;
}
