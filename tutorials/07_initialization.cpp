// Tutorial 07: how the initial trajectory decides success (Sec. IV-B, Fig. 3 of the paper).
// In the arena of Fig. 3 the robot drives to a stick, picks it up (the VKC changes: the stick joins the chain as a
// tool) and touches a red cube with the stick's tip, in three scenarios of increasing clutter. Each stage is one
// trajectory optimization initialized Stationary, Interpolated or A*-based; a run succeeds when both planned stages
// pass the independent validation.
//
// Usage: tutorial_07_initialization [output folder] [starts per scenario, default 2]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vkc/planning/tasks.hpp"
#include "vkc/viz/svg.hpp"

namespace {

struct StickRun {
  vkc::PlanStatus status = vkc::PlanStatus::InvalidProblem;
  std::string reason;
  vkc::PlanResult reach, tool;  // stage 1: to the stick; stage 3: the stick's tip to the cube
  double time = 0.0;
};

// Stage 1 reach the stick, stage 2 pick it up (attach: the stick becomes part of the VKC, its tip the chain's
// tip), stage 3 touch the cube with the tip: the tip 3 cm in front of the cube's -y face (toward the start region)
// and 3 cm above its centre (the 0.1 m stick then clears the pedestal the cube stands on),
// the stick level and pointing at the cube, its roll free.
StickRun runStick(const vkc::Scene& scene, const vkc::TaskSetup& setup, const vkc::PlannerOptions& options) {
  StickRun run;
  run.reach = vkc::plan(vkc::reachProblem(setup), options);
  run.time = run.reach.timing.total;
  if (run.reach.status != vkc::PlanStatus::Success) {
    run.status = run.reach.status;
    run.reason = "reach the stick: " + run.reach.reason;
    return run;
  }
  const vkc::VkcState grasped = vkc::graspedState(
      setup, run.reach.model_trajectory.row(run.reach.model_trajectory.rows() - 1).transpose());
  const vkc::SceneTask& task = vkc::sceneTask(scene, "stick_to_cube");
  std::string tip_link;  // the stick's functional point, from the scene description
  for (const vkc::SceneObject& o : scene.objects)
    if (o.name == task.object) tip_link = o.tip_link;
  const std::string tip = grasped.object(task.object).linkName(tip_link);
  vkc::PlanningProblem tool = vkc::stageProblem(setup, grasped, tip);
  vkc::PoseGoalSpec g;
  g.link = tip;
  const Eigen::Vector3d cube = grasped.linkPose(grasped.object(task.target).root_link).translation();
  g.pose = Eigen::Isometry3d(Eigen::Translation3d(cube + Eigen::Vector3d(0.0, -0.08, 0.03)));
  // the stick's long axis (its y) level and pointing at the cube (world +y); its roll about that axis is free
  g.weights << 1, 1, 1, 1, 0, 1;
  g.tolerance = 1e-2;
  tool.pose_goals.push_back(g);
  run.tool = vkc::plan(tool, options);
  run.time += run.tool.timing.total;
  run.status = run.tool.status;
  run.reason = run.tool.status == vkc::PlanStatus::Success ? "" : "touch the cube: " + run.tool.reason;
  return run;
}

void addBasePath(vkc::TopDownSvg& svg, const vkc::PlanResult& r, const char* color) {
  std::vector<Eigen::Vector2d> p;
  for (int t = 0; t < r.trajectory.rows(); ++t) p.emplace_back(r.trajectory(t, 0), r.trajectory(t, 1));
  svg.addPath(p, {color, "none", 1.0, 1.5});
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/07_initialization";
  const int count = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  std::filesystem::create_directories(out);
  std::ofstream csv(out / "runs.csv");
  csv << "scenario,start_x,start_y,start_yaw,init,success,reach_status,tool_status,planning_time\n";
  const vkc::InitMethod methods[3] = {vkc::InitMethod::Stationary, vkc::InitMethod::Interpolated,
                                      vkc::InitMethod::AStar};
  const char* colors[3] = {"#d62728", "#2ca02c", "#1f77b4"};
  const char* paper[3] = {"fine in scenario 1, fails in 2 and 3", "high in 1 and 2, about 30 % in 3",
                          "almost always, in all three"};
  int success[3][3] = {}, runs[3][3] = {};
  std::printf("Initialization study of Sec. IV-B: stick to cube, %d seeded starts per scenario\n", count);
  for (int sc = 1; sc <= 3; ++sc) {
    const vkc::Scene scene = vkc::arenaScene(sc);
    std::printf("\n== scenario %d: %s\n", sc, scene.description.c_str());
    vkc::TopDownSvg svg(40.0);
    bool drawn = false;
    for (const Eigen::Vector3d& start : vkc::sampleStarts(scene, "stick_to_cube", count, 3)) {
      const vkc::TaskSetup setup = vkc::setupTask(scene, "stick_to_cube", start);
      std::printf("  start (%5.2f, %5.2f, %5.2f):", start.x(), start.y(), start.z());
      if (!drawn) svg.addObstacles(setup.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
      std::vector<std::string> why;  // the first line of each failure's reason
      for (int k = 0; k < 3; ++k) {
        vkc::PlannerOptions options;
        options.init = methods[k];
        options.time_limit = 5.0;  // per stage; a failing initialization ends in limits, not a long search
        const StickRun r = runStick(scene, setup, options);
        const bool ok = r.status == vkc::PlanStatus::Success;
        ++runs[sc - 1][k];
        success[sc - 1][k] += ok;
        std::printf("  %s %s (%.2f s)", vkc::toString(methods[k]), ok ? "ok  " : "FAIL", r.time);
        csv << sc << "," << start.x() << "," << start.y() << "," << start.z() << "," << vkc::toString(methods[k])
            << "," << ok << "," << vkc::toString(r.reach.status) << "," << vkc::toString(r.tool.status) << ","
            << r.time << "\n";
        if (!ok) why.push_back(std::string(vkc::toString(methods[k])) + " failed: " +
                               r.reason.substr(0, std::min<std::size_t>(r.reason.find('\n'), 160)));
        if (!drawn) {
          addBasePath(svg, r.reach, colors[k]);
          addBasePath(svg, r.tool, colors[k]);
        }
      }
      std::printf("\n");
      for (const auto& w : why) std::printf("      %s\n", w.c_str());
      if (!drawn) svg.addLabel(Eigen::Vector2d(start.x(), start.y()), "start");
      drawn = true;
    }
    svg.write((out / ("scenario_" + std::to_string(sc) + ".svg")).string());
  }
  std::printf("\n  success rate      scenario 1  scenario 2  scenario 3   paper (Fig. 3d)\n");
  for (int k = 0; k < 3; ++k) {
    std::printf("  %-14s", vkc::toString(methods[k]));
    for (int sc = 0; sc < 3; ++sc) std::printf("  %4d/%-5d", success[sc][k], runs[sc][k]);
    std::printf("   %s\n", paper[k]);
  }
  std::printf("\nwrote %s and scenario_{1,2,3}.svg (base paths of the first start: red stationary, green "
              "interpolated, blue A*)\n",
              (out / "runs.csv").string().c_str());
  return 0;
}
