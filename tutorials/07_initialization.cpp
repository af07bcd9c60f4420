// Tutorial 07: how the initial trajectory decides success (Sec. IV-B, Fig. 3 of the paper).
// In the arena of Fig. 3 the robot drives to a stick, picks it up (the VKC changes: the stick joins the chain as a
// tool) and touches a red cube with the stick's tip, in three scenarios of increasing clutter. The task is two
// actions on one VKC (task_plan.hpp): pick the stick (its stages: reach the grasp, attach, lift it off its table)
// and use it (the tip to the cube). Every stage is one trajectory optimization initialized Stationary, Interpolated
// or A*-based; a run succeeds when every stage and the joined sequence pass the independent validation.
//
// Usage: tutorial_07_initialization [output folder] [starts per scenario, default 2]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vkc/planning/task_plan.hpp"
#include "vkc/viz/svg.hpp"

namespace {

// The task as its scene file states it (models/scenes/arena_scenario_<n>.json): pick the stick, then use it, the tip
// 3 cm in front of the cube's -y face and 3 cm above its centre, the stick level and pointing at the cube, its roll
// about its own axis free. One try per action: the study is about the initialization.
vkc::SequenceResult runStick(const vkc::Scene& scene, const Eigen::Vector3d& start,
                             const vkc::PlannerOptions& options) {
  return vkc::planSequence(vkc::setupSequence(scene, start), vkc::sceneTaskActions(scene, "stick_to_cube"), options,
                           1);
}

// The status of action k of a run ("-" if it was not planned).
const char* actionStatus(const vkc::SequenceResult& r, std::size_t k) {
  return k < r.actions.size() ? vkc::toString(r.actions[k].status) : "-";
}

void addBasePath(vkc::TopDownSvg& svg, const vkc::SequenceResult& r, const char* color) {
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
  csv << "scenario,start_x,start_y,start_yaw,init,success,pick_status,use_status,planning_time\n";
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
      std::printf("  start (%5.2f, %5.2f, %5.2f):", start.x(), start.y(), start.z());
      if (!drawn)
        svg.addObstacles(vkc::setupTask(scene, "stick_to_cube", start).obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
      std::vector<std::string> why;  // the first line of each failure's reason
      for (int k = 0; k < 3; ++k) {
        vkc::PlannerOptions options;
        options.init = methods[k];
        options.time_limit = 5.0;  // per stage; a failing initialization ends in limits, not a long search
        const vkc::SequenceResult r = runStick(scene, start, options);
        const bool ok = r.status == vkc::PlanStatus::Success;
        ++runs[sc - 1][k];
        success[sc - 1][k] += ok;
        std::printf("  %s %s (%.2f s)", vkc::toString(methods[k]), ok ? "ok  " : "FAIL", r.planning_time);
        csv << sc << "," << start.x() << "," << start.y() << "," << start.z() << "," << vkc::toString(methods[k])
            << "," << ok << "," << actionStatus(r, 0) << "," << actionStatus(r, 1) << "," << r.planning_time << "\n";
        if (!ok) why.push_back(std::string(vkc::toString(methods[k])) + " failed: " +
                               r.reason.substr(0, std::min<std::size_t>(r.reason.find('\n'), 160)));
        if (!drawn) addBasePath(svg, r, colors[k]);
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
