// Tutorial 08: the six household tasks of Sec. IV-D (Fig. 5 of the paper) on one VKC each.
// In one confined two-room home (vkc::householdScene()) the robot picks a cube off the coffee table and places it
// on the dining table, pushes open a narrow door and drives through it, opens a low drawer in a corner, pulls out
// a dishwasher rack beside the open dishwasher door, pulls a fridge open and pulls open a cabinet whose door swings
// toward a chair. Each task is written as the paper states it (vkc::sceneTaskActions()): operate to ONE joint
// value, or pick + place anywhere on the dining table; no intermediate base pose is given.
//
// "VKC" is the planner with the one goal only; B1 and B2 plan the same action sequences with every stage planned as
// the baselines of tutorial 06 plan theirs (vkc::baselineStagePlanner(): an operate's act stage by B1's / B2's
// per-waypoint arm IK on an A* base path, every other stage by A*-initialized trajectory optimization to an
// intermediate base pose from whole-chain IK, as in the authors' code). "VKC+pull" adds the library's default soft
// pull of each stage's last waypoint toward its IK goal configuration (PlannerOptions::goal_attraction_weight = 5). The trials run through
// vkc/io/trials.hpp (as in tutorials 06 and 07): start 0 is the task's nominal start, starts 1..N are seeded;
// ivd.csv, ivd_summary.csv (95 % Wilson intervals) and ivd.md; scripts/figures.py draws Fig. 5b from them.
//
// Usage: tutorial_08_household [OUTPUT] [--starts N seeded starts per task (0: the nominal start only)]
//          [--shard i/N] [--merge] [--fresh] [--quiet] [--methods VKC,VKC+pull,B1,B2] (also VKC-DD: a
//          differential-drive base) [--tasks pick_place,open_narrow_door,... (default: all six)]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/io/trials.hpp"
#include "vkc/planning/baselines.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/task_plan.hpp"
#include "vkc/viz/svg.hpp"

namespace {

// A reason on one line (line breaks as " | "), at most 240 characters.
std::string firstLine(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 240)) out += c == '\n' ? std::string(" | ") : std::string(1, c);
  while (out.size() >= 3 && out.compare(out.size() - 3, 3, " | ") == 0) out.resize(out.size() - 3);
  return out;
}

std::filesystem::path nominalCsv(const std::filesystem::path& out, const std::string& task) {
  return out / (task + "_nominal.csv");
}

// The scene's object links and obstacles, seen from above, at the start of a setup.
void drawScene(vkc::TopDownSvg& svg, const vkc::SequenceSetup& setup) {
  svg.addObstacles(setup.scene.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
  const vkc::VkcState& st = setup.scene.state;
  std::vector<std::string> links;
  for (const vkc::VkcObject& o : st.objects) links.insert(links.end(), o.links.begin(), o.links.end());
  svg.addLinkFootprints(st.model, st.q.transpose(), links, 1, {"#8c564b", "#e0c9b0", 0.8, 1.0}, "furniture (objects)");
}

}  // namespace

int main(int argc, char** argv) try {
  const vkc::TrialOptions opt =
      vkc::parseTrialArguments(argc, argv, "vkc_output/08_household", 0,
                               {{"methods", "VKC,VKC+pull,B1,B2"},
                                {"tasks", "pick_place,open_narrow_door,open_low_drawer,pull_dishwasher_rack,"
                                          "open_fridge,open_cabinet"}});
  // VKC-DD: the one-goal planner with a differential-drive base (issue #19; tutorial 09 plans the door and the drawer
  // with it); not in the default list, since the paper's robot is planned as holonomic.
  const std::vector<std::string> methods =
      vkc::trialSettingList(opt, "methods", {"VKC", "VKC+pull", "VKC-DD", "B1", "B2"});
  const vkc::Scene scene = vkc::householdScene();
  std::vector<std::string> task_names;
  for (const vkc::SceneTask& task : scene.tasks) task_names.push_back(task.name);
  const std::vector<std::string> tasks = vkc::trialSettingList(opt, "tasks", task_names);  // --tasks: a subset

  // What Sec. IV-D says of each task (Fig. 5b gives the rates as bars only: the VKC planner has the highest
  // success rate of the three methods, with the least base and arm effort).
  const std::map<std::string, std::string> paper = {
      {"pick_place", "highest of 3 methods; B2 as B1"},
      {"open_narrow_door", "highest; B1 can hardly pass the door"},
      {"open_low_drawer", "highest; baselines underperform (low height)"},
      {"pull_dishwasher_rack", "highest; baselines struggle to the side"},
      {"open_fridge", "highest; baselines do well"},
      {"open_cabinet", "highest; baselines do well"}};

  std::map<std::string, std::vector<Eigen::Vector3d>> starts;
  std::vector<vkc::TrialKey> trials;
  for (const vkc::SceneTask& task : scene.tasks) {
    if (std::find(tasks.begin(), tasks.end(), task.name) == tasks.end()) continue;
    std::vector<Eigen::Vector3d>& st = starts[task.name];
    st = {task.start.nominal};
    for (const Eigen::Vector3d& s : vkc::sampleStarts(scene, task.name, opt.starts, 14)) st.push_back(s);
    for (int i = 0; i < static_cast<int>(st.size()); ++i)
      for (const auto& m : methods) trials.push_back({task.name, m, i});
  }
  std::printf("Sec. IV-D: six household tasks, nominal start (start 0) + %d seeded starts each (seed 14), 5 s per "
              "stage; shard %d/%d\n",
              opt.starts, opt.shard_index + 1, opt.shard_count);
  const std::vector<std::string> columns = {"start_x", "start_y", "start_yaw", "success", "status", "base_effort",
                                            "arm_effort", "planning_time", "reason"};
  vkc::runTrials(opt, "ivd", columns, trials, [&](const vkc::TrialKey& key) {
    const Eigen::Vector3d& st = starts.at(key.condition).at(static_cast<std::size_t>(key.start));
    vkc::PlannerOptions options;
    options.time_limit = 5.0;  // per stage: a failing task ends in its limit instead of a long search
    options.goal_attraction_weight = key.method == "VKC+pull" ? 5.0 : 0.0;
    if (key.method == "VKC-DD") options.base.model = vkc::BaseModel::DifferentialDrive;  // plan() faces the targets
    // The narrow doorway leaves the 0.685 m base 0.02 m in all (0.705 m between the south jamb and the panel open
    // at 1.5 rad): a safety distance of 0.01 m per side (the default d_safe) closes it, and the goal IK, which keeps
    // that clearance, then finds the operate's goal only with the base through the doorway while the door still
    // swings. 0.005 m leaves 0.005 m per side; the other tasks keep the default.
    if (key.condition == "open_narrow_door") options.safety_distance = 0.005;
    vkc::SequenceSetup setup = vkc::setupSequence(scene, st);
    if (key.method == "B1" || key.method == "B2")  // every stage planned as the baseline plans it
      setup.stage_planner =
          vkc::baselineStagePlanner(key.method == "B1" ? vkc::BaselineMethod::B1 : vkc::BaselineMethod::B2, {});
    // the actions as the scene file states them (the narrow door's pass-through turns toward its region first and
    // folds the arm on the way: its keys stow_arm and turn_first)
    const vkc::SequenceResult r = vkc::planSequence(setup, vkc::sceneTaskActions(scene, key.condition), options);
    const bool ok = r.status == vkc::PlanStatus::Success;
    if (key.start == 0 && key.method == methods.front()) {  // an empty trajectory (an early failure) leaves no file
      const auto path = nominalCsv(opt.output, key.condition);
      std::filesystem::remove(path);
      if (r.trajectory.cols() == static_cast<Eigen::Index>(r.joint_names.size()))
        vkc::writeTrajectoryCsv(path.string(), r.joint_names, r.trajectory);
    }
    if (!ok && !opt.quiet) std::printf("    %s failed: %s\n", key.method.c_str(), firstLine(r.reason).c_str());
    const auto f = vkc::trialField;
    return std::vector<std::string>{f(st.x()), f(st.y()), f(st.z()), ok ? "1" : "0", vkc::toString(r.status),
                                    f(r.metrics.base_effort), f(r.metrics.arm_effort), f(r.planning_time),
                                    firstLine(r.reason)};
  });
  if (vkc::shardRunDone(opt)) return 0;

  const vkc::TrialTable table = vkc::readTrials(opt.output, "ivd", columns);
  const std::vector<vkc::TrialSummary> sum =
      vkc::summarizeTrials(table, "success", {"base_effort", "arm_effort"}, {"planning_time"});
  std::map<std::pair<std::string, std::string>, std::string> paper_cells;
  for (const auto& [task, text] : paper) paper_cells[{task, "VKC"}] = text;
  const std::string md = vkc::trialsMarkdown(
      sum, {{"base effort (m)", "base_effort"}, {"arm effort (rad)", "arm_effort"}, {"time (s)", "planning_time"}},
      paper_cells);
  std::printf("\n%s\n(paper: Sec. IV-D and Fig. 5b, whose rates are bars without numbers; efforts: mean ± sd over "
              "the successes; time: over all trials; %zu trials)\n",
              md.c_str(), table.rows.size());
  std::ofstream(opt.output / "ivd.md") << md;
  vkc::writeTrialSummaryCsv(opt.output / "ivd_summary.csv", sum, {"base_effort", "arm_effort", "planning_time"});

  // the scene from above with each task's nominal base path, numbered at its start
  vkc::TopDownSvg svg(60.0);
  svg.setTitle("Sec. IV-D: the household scene and each task's nominal base path (" + methods.front() + ")");
  drawScene(svg, vkc::setupSequence(scene, scene.tasks.front().start.nominal));
  const char* colors[6] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#17becf"};
  for (std::size_t k = 0; k < scene.tasks.size(); ++k) {
    const vkc::SceneTask& task = scene.tasks[k];
    const auto path = nominalCsv(opt.output, task.name);
    if (std::filesystem::exists(path)) {
      const vkc::TrajectoryCsv t = vkc::readTrajectoryCsv(path.string());
      std::vector<Eigen::Vector2d> p;
      for (int r = 0; r < t.trajectory.rows(); ++r) p.emplace_back(t.trajectory(r, 0), t.trajectory(r, 1));
      if (!p.empty()) svg.addPath(p, {colors[k % 6], "none", 1.0, 2.0}, std::to_string(k + 1) + " " + task.name);
    }
    svg.addLabel(task.start.nominal.head<2>(), std::to_string(k + 1));
  }
  svg.write((opt.output / "household.svg").string());
  std::printf("wrote %s: ivd.csv, ivd_summary.csv, ivd.md and household.svg (the scene, each task's nominal base "
              "path, numbered starts)\n",
              opt.output.string().c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "tutorial_08: %s\n", e.what());
  return 2;
}
