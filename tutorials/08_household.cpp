// Tutorial 08: the six household tasks of Sec. IV-D (Fig. 5 of the paper) on one VKC each.
// In one confined two-room home (vkc::householdScene()) the robot picks a cube off the coffee table and places it
// on the dining table, pushes open a narrow door and drives through it, opens a low drawer in a corner, pulls out
// a dishwasher rack beside the open dishwasher door, pulls a fridge open and pulls open a cabinet whose door swings
// toward a chair. Each task is written as the paper states it (vkc::sceneTaskActions()): operate to ONE joint
// value, or pick + place anywhere on the dining table; no intermediate base pose is given.
//
// Usage: tutorial_08_household [output folder] [seeded starts per task, default 1]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vkc/planning/task_plan.hpp"
#include "vkc/viz/svg.hpp"

namespace {

// The first line of a reason, at most 150 characters.
std::string firstLine(const std::string& s) { return s.substr(0, std::min<std::size_t>(s.find('\n'), 150)); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The scene's object links and obstacles, seen from above, at the start of a setup.
void drawScene(vkc::TopDownSvg& svg, const vkc::SequenceSetup& setup) {
  svg.addObstacles(setup.scene.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
  const vkc::VkcState& st = setup.scene.state;
  std::vector<std::string> links;
  for (const vkc::VkcObject& o : st.objects) links.insert(links.end(), o.links.begin(), o.links.end());
  svg.addLinkFootprints(st.model, st.q.transpose(), links, 1, {"#8c564b", "#e0c9b0", 0.8, 1.0});
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/08_household";
  const int count = argc > 2 ? std::max(0, std::atoi(argv[2])) : 1;
  std::filesystem::create_directories(out);
  const vkc::Scene scene = vkc::householdScene();
  vkc::PlannerOptions options;
  options.time_limit = 5.0;  // per stage: a failing task ends in its limit instead of a long search

  // What Sec. IV-D says of each task (Fig. 5b gives the rates as bars only: the VKC planner has the highest
  // success rate of the three methods, with the least base and arm effort).
  const std::vector<std::pair<std::string, std::string>> paper = {
      {"pick_place", "B2 as B1 (the object is fixed, no collision)"},
      {"open_narrow_door", "B1 can hardly find a path through the door"},
      {"open_low_drawer", "both baselines underperform (low height)"},
      {"pull_dishwasher_rack", "like task 2: baselines struggle to the side"},
      {"open_fridge", "baselines do well (room for the door)"},
      {"open_cabinet", "baselines do well (room for the door)"}};

  std::ofstream csv(out / "runs.csv");
  csv << "task,start_x,start_y,start_yaw,nominal,status,success,base_effort,arm_effort,planning_time,reason\n";
  vkc::TopDownSvg svg(60.0);
  drawScene(svg, vkc::setupSequence(scene, scene.tasks.front().start.nominal));
  const char* colors[6] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#17becf"};

  std::printf("Sec. IV-D: six household tasks, nominal start + %d seeded starts each (seed 14)\n\n", count);
  std::printf("  %-22s %-16s %8s %8s %8s   %-9s %9s   %s\n", "task", "nominal status", "base m", "arm rad", "time s",
              "success", "median s", "paper (Sec. IV-D)");
  for (std::size_t k = 0; k < scene.tasks.size(); ++k) {
    const vkc::SceneTask& task = scene.tasks[k];
    std::vector<Eigen::Vector3d> starts = {task.start.nominal};
    for (const Eigen::Vector3d& s : vkc::sampleStarts(scene, task.name, count, 14)) starts.push_back(s);
    const std::vector<vkc::Action> actions = vkc::sceneTaskActions(scene, task.name);
    int ok = 0;
    std::vector<double> times;
    vkc::SequenceResult nominal;
    std::vector<std::string> failures;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const Eigen::Vector3d& st = starts[i];
      const vkc::SequenceResult r = vkc::planSequence(vkc::setupSequence(scene, st), actions, options);
      const bool success = r.status == vkc::PlanStatus::Success;
      ok += success;
      times.push_back(r.planning_time);
      if (i == 0) nominal = r;
      if (!success) failures.push_back(firstLine(r.reason));
      csv << task.name << "," << st.x() << "," << st.y() << "," << st.z() << "," << (i == 0) << ","
          << vkc::toString(r.status) << "," << success << "," << r.metrics.base_effort << "," << r.metrics.arm_effort
          << "," << r.planning_time << ",\"" << firstLine(r.reason) << "\"\n";
    }
    std::printf("  %-22s %-16s %8.2f %8.2f %8.2f   %4d/%-4zu %9.2f   %s\n", task.name.c_str(),
                vkc::toString(nominal.status), nominal.metrics.base_effort, nominal.metrics.arm_effort,
                nominal.planning_time, ok, starts.size(), median(times), paper[k].second.c_str());
    for (const std::string& f : failures) std::printf("      failed: %s\n", f.c_str());
    std::vector<Eigen::Vector2d> path;
    for (int t = 0; t < nominal.trajectory.rows(); ++t) path.emplace_back(nominal.trajectory(t, 0), nominal.trajectory(t, 1));
    if (!path.empty()) svg.addPath(path, {colors[k], "none", 1.0, 2.0});
    svg.addLabel(task.start.nominal.head<2>(), std::to_string(k + 1));
  }
  svg.write((out / "household.svg").string());
  std::printf("\nbase m: base travel; arm rad: summed |dq| of the arm joints (Sec. IV-C metrics), nominal start.\n");
  std::printf("wrote %s and household.svg (the scene from above, each task's nominal base path, numbered starts)\n",
              (out / "runs.csv").string().c_str());
  return 0;
}
