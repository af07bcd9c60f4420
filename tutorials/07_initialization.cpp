// Tutorial 07: how the initial trajectory decides success (Sec. IV-B, Fig. 3 of the paper).
// In the arena of Fig. 3 the robot drives to a stick, picks it up (the VKC changes: the stick joins the chain as a
// tool) and touches a red cube with the stick's tip, in three scenarios of increasing clutter. The task is two
// actions on one VKC (task_plan.hpp): pick the stick (its stages: reach the grasp, attach, lift it off its table)
// and use it (the tip to the cube). Every stage is one trajectory optimization initialized Stationary, Interpolated
// or A*-based; a run succeeds when every stage and the joined sequence pass the independent validation.
//
// The trials run through vkc/io/trials.hpp (as in tutorial 06): 3 scenarios x 3 initializations x N starts, sharded
// (--shard i/N, then --merge), resumable, one CSV row per trial (ivb.csv), a summary with 95 % Wilson intervals
// (ivb_summary.csv) and a Markdown table beside the paper's Fig. 3d (ivb.md). Every (start, initialization) is
// deterministic (fixed seeds), so each is run once. scripts/figures.py draws Fig. 3d from the summary.
//
// The planner runs as the paper states it: one goal per stage, nothing pulling the last waypoint toward the IK goal
// configuration (--pull on: the library's default pull, PlannerOptions::goal_attraction_weight = 5). The paper runs
// each of its 50 starts 10 times, the authors' code drawing the base's velocity weight anew (30-49) on each run;
// --runs K does so here (run 0: the default weight 40 and IK seed; run k > 0: a weight drawn from 30-49 and another
// IK seed, both seeded by start and run).
//
// The paper draws the start "uniformly within the blue region" and gives no yaw; the scenes draw it from the full
// circle. --start-yaw MAX draws it from [-MAX, MAX] instead (0: facing the stick's side, +x, as the authors'
// sampleInitBasePose() of Sec. IV-C leaves the yaw at 0); use another OUTPUT folder (or --fresh) for it, since the
// runner resumes from the rows already there. The summary also prints success by the abs(yaw) of the start.
//
// Usage: tutorial_07_initialization [OUTPUT] [--starts N (2)] [--shard i/N] [--merge] [--fresh] [--quiet]
//          [--time-limit SECONDS per stage (5)] [--pull off|on] [--runs K (1)] [--scenarios 1,2,3]
//          [--inits stationary,interpolated,astar] [--start-yaw MAX (the scene's: pi)]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "vkc/io/csv.hpp"
#include "vkc/io/trials.hpp"
#include "vkc/planning/metrics.hpp"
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

// The base path of the first start of a scenario, kept per initialization for the picture.
std::filesystem::path firstStartCsv(const std::filesystem::path& out, int scenario, const std::string& init) {
  return out / ("scenario_" + std::to_string(scenario) + "_" + init + "_start0.csv");
}

}  // namespace

int main(int argc, char** argv) try {
  const vkc::TrialOptions opt = vkc::parseTrialArguments(
      argc, argv, "vkc_output/07_initialization", 2,
      {{"time-limit", "5"}, {"pull", "off"}, {"runs", "1"}, {"scenarios", "1,2,3"},
       {"inits", "stationary,interpolated,astar"}, {"start-yaw", ""}});
  const double time_limit = vkc::trialSetting(opt, "time-limit", 1e-3, 3600.0);
  if (opt.settings.at("pull") != "off" && opt.settings.at("pull") != "on")
    throw vkc::InvalidArgument("argument --pull: '" + opt.settings.at("pull") + "', expected off or on");
  const bool pull = opt.settings.at("pull") == "on";
  const double runs_setting = vkc::trialSetting(opt, "runs", 1, 100);
  if (runs_setting != std::floor(runs_setting))
    throw vkc::InvalidArgument("argument --runs: " + opt.settings.at("runs") + ", expected a whole number of runs");
  const int runs = static_cast<int>(runs_setting);
  const bool yaw_set = !opt.settings.at("start-yaw").empty();
  const double start_yaw = yaw_set ? vkc::trialSetting(opt, "start-yaw", 0.0, M_PI) : M_PI;
  const std::vector<std::string> scenario_list = vkc::trialSettingList(opt, "scenarios", {"1", "2", "3"});
  const std::vector<std::string> init_list =
      vkc::trialSettingList(opt, "inits", {"stationary", "interpolated", "astar"});
  auto wanted = [](const std::vector<std::string>& list, const std::string& x) {
    return std::find(list.begin(), list.end(), x) != list.end();
  };
  const vkc::InitMethod methods[3] = {vkc::InitMethod::Stationary, vkc::InitMethod::Interpolated,
                                      vkc::InitMethod::AStar};
  const char* colors[3] = {"#d62728", "#2ca02c", "#1f77b4"};
  std::vector<vkc::Scene> scenes;
  std::vector<std::vector<Eigen::Vector3d>> starts;
  std::vector<vkc::TrialKey> trials;
  for (int sc = 1; sc <= 3; ++sc) {
    scenes.push_back(vkc::arenaScene(sc));
    if (yaw_set)
      for (vkc::SceneTask& t : scenes.back().tasks)
        if (t.name == "stick_to_cube") t.start.yaw_min = -start_yaw, t.start.yaw_max = start_yaw;
    starts.push_back(vkc::sampleStarts(scenes.back(), "stick_to_cube", opt.starts, 3));
    if (!wanted(scenario_list, std::to_string(sc))) continue;
    // trial k is start k / runs, run k % runs
    for (int k = 0; k < static_cast<int>(starts.back().size()) * runs; ++k)
      for (const auto m : methods)
        if (wanted(init_list, vkc::toString(m)))
          trials.push_back({"scenario_" + std::to_string(sc), vkc::toString(m), k});
  }
  std::printf("Initialization study of Sec. IV-B: stick to cube, %zu scenarios x %zu initializations x %d seeded "
              "starts (seed 3, yaw in [-%.3g, %.3g] rad) x %d run%s, %.3g s per stage, pull toward the IK goal "
              "configuration %s; shard %d/%d\n",
              scenario_list.size(), init_list.size(), opt.starts, start_yaw, start_yaw, runs, runs == 1 ? "" : "s",
              time_limit, pull ? "on" : "off (the paper's)", opt.shard_index + 1, opt.shard_count);
  const std::vector<std::string> columns = {"start_x", "start_y", "start_yaw", "run", "base_velocity_weight",
                                            "success", "pick_status", "use_status", "base_effort", "arm_effort",
                                            "planning_time", "reason"};
  vkc::runTrials(opt, "ivb", columns, trials, [&](const vkc::TrialKey& key) {
    const int sc = key.condition.back() - '0';
    const int run = key.start % runs;
    const Eigen::Vector3d& start = starts[sc - 1].at(static_cast<std::size_t>(key.start / runs));
    vkc::PlannerOptions options;
    for (const auto m : methods)
      if (key.method == vkc::toString(m)) options.init = m;
    options.time_limit = time_limit;  // per stage; a failing initialization ends in limits, not a long search
    options.goal_attraction_weight = pull ? 5.0 : 0.0;
    if (run > 0) {  // the authors' per-run draw of the base's velocity weight, and another IK seed
      std::mt19937 rng(1000u * static_cast<unsigned>(key.start / runs) + static_cast<unsigned>(run));
      options.base_velocity_weight = 30.0 + static_cast<double>(rng() % 20);
      options.ik.seed = 7u + 1000u * static_cast<unsigned>(run);
    }
    const vkc::SequenceResult r = runStick(scenes[sc - 1], start, options);
    const bool ok = r.status == vkc::PlanStatus::Success;
    if (key.start == 0) {  // an empty trajectory (an early failure) leaves no file
      const auto path = firstStartCsv(opt.output, sc, key.method);
      std::filesystem::remove(path);
      if (r.trajectory.cols() == static_cast<Eigen::Index>(r.joint_names.size()))
        vkc::writeTrajectoryCsv(path.string(), r.joint_names, r.trajectory);
    }
    // a run that failed before any stage produced a trajectory has no efforts (and no columns to measure them on)
    const bool measurable =
        r.trajectory.rows() > 0 && r.trajectory.cols() == static_cast<Eigen::Index>(r.roles.size());
    const vkc::PlanMetrics m =
        measurable ? vkc::computeMetrics(r.trajectory, r.roles, ok, r.planning_time) : vkc::PlanMetrics{};
    const std::string why = r.reason.substr(0, std::min<std::size_t>(r.reason.find('\n'), 200));
    if (!ok && !opt.quiet) std::printf("    %s failed: %s\n", key.method.c_str(), why.c_str());
    const auto f = vkc::trialField;
    return std::vector<std::string>{f(start.x()),   f(start.y()),        f(start.z()),
                                    std::to_string(run), f(options.base_velocity_weight), ok ? "1" : "0",
                                    actionStatus(r, 0), actionStatus(r, 1), f(m.base_effort),
                                    f(m.arm_effort),    f(r.planning_time), why};
  });
  if (vkc::shardRunDone(opt)) return 0;

  const vkc::TrialTable table = vkc::readTrials(opt.output, "ivb", columns);
  const std::vector<vkc::TrialSummary> sum =
      vkc::summarizeTrials(table, "success", {"base_effort", "arm_effort"}, {"planning_time"});
  std::map<std::pair<std::string, std::string>, std::string> paper;
  for (int sc = 1; sc <= 3; ++sc) {
    const std::string c = "scenario_" + std::to_string(sc);
    paper[{c, vkc::toString(vkc::InitMethod::Stationary)}] = sc == 1 ? "succeeds" : "fails";
    paper[{c, vkc::toString(vkc::InitMethod::Interpolated)}] = sc == 3 ? "about 30 %" : "high";
    paper[{c, vkc::toString(vkc::InitMethod::AStar)}] = "almost always";
  }
  const std::string md = vkc::trialsMarkdown(
      sum, {{"base effort (m)", "base_effort"}, {"arm effort (rad)", "arm_effort"}, {"time (s)", "planning_time"}},
      paper);
  std::printf("\n%s\n(paper: Fig. 3d, read off its bars; efforts: mean ± sd over the successes; time: over all "
              "trials; %zu trials)\n",
              md.c_str(), table.rows.size());
  // success by how far the start faces away from the stick (+x): the Stationary initialization's failures gather
  // where the base must turn about
  const char* bins[4] = {"< pi/4", "pi/4 - pi/2", "pi/2 - 3pi/4", ">= 3pi/4"};
  std::map<std::pair<std::string, std::string>, std::array<std::array<int, 2>, 4>> by_yaw;
  const std::size_t yaw_col = table.column("start_yaw"), ok_col = table.column("success");
  for (const auto& row : table.rows) {
    const double a = std::abs(std::stod(row.values[yaw_col]));
    const int b = std::min(3, static_cast<int>(a / (M_PI / 4)));
    auto& cell = by_yaw[{row.key.condition, row.key.method}][static_cast<std::size_t>(b)];
    cell[0] += row.values[ok_col] == "1";
    ++cell[1];
  }
  std::string yaw_md = "| condition | method |";
  for (const char* b : bins) yaw_md += std::string(" abs(yaw) ") + b + " |";
  yaw_md += "\n|---|---|---|---|---|---|\n";
  for (const auto& [key, cells] : by_yaw) {
    yaw_md += "| " + key.first + " | " + key.second + " |";
    for (const auto& c : cells) yaw_md += " " + std::to_string(c[0]) + "/" + std::to_string(c[1]) + " |";
    yaw_md += "\n";
  }
  std::printf("\nsuccess by the abs(yaw) of the start (0: facing +x, the stick's side of the arena):\n%s",
              yaw_md.c_str());
  std::ofstream(opt.output / "ivb.md") << md << "\nSuccess by the abs(yaw) of the start (0: facing +x):\n\n" << yaw_md;
  vkc::writeTrialSummaryCsv(opt.output / "ivb_summary.csv", sum, {"base_effort", "arm_effort", "planning_time"});
  // one picture per scenario: the obstacles and the three base paths of the first start
  const std::size_t success = table.column("success");
  for (int sc = 1; sc <= 3; ++sc) {
    if (starts[sc - 1].empty() || !wanted(scenario_list, std::to_string(sc))) continue;
    vkc::TopDownSvg svg(40.0);
    svg.setTitle("Fig. 3, scenario " + std::to_string(sc) + ": base paths of the first start by initialization");
    svg.addObstacles(vkc::setupTask(scenes[sc - 1], "stick_to_cube", starts[sc - 1][0]).obstacles,
                     {"#555555", "#bbbbbb", 1.0, 1.0});
    for (int k = 0; k < 3; ++k) {
      const std::string init = vkc::toString(methods[k]);
      const auto path = firstStartCsv(opt.output, sc, init);
      if (!std::filesystem::exists(path)) continue;
      const vkc::TrajectoryCsv t = vkc::readTrajectoryCsv(path.string());
      std::vector<Eigen::Vector2d> p;
      for (int r = 0; r < t.trajectory.rows(); ++r) p.emplace_back(t.trajectory(r, 0), t.trajectory(r, 1));
      bool ok = false;
      for (const auto& row : table.rows)
        if (row.key.condition == "scenario_" + std::to_string(sc) && row.key.method == init && row.key.start == 0)
          ok = row.values[success] == "1";
      if (p.empty()) continue;
      svg.addPath(p, {colors[k], "none", 1.0, 1.5, ok ? "" : "6,4"}, init + (ok ? "" : " (failed)"));
      if (!ok) svg.addMarker(p.back(), colors[k], "x");
    }
    svg.addLabel(Eigen::Vector2d(starts[sc - 1][0].x(), starts[sc - 1][0].y()), "start");
    svg.write((opt.output / ("scenario_" + std::to_string(sc) + ".svg")).string());
  }
  std::printf("wrote %s: ivb.csv, ivb_summary.csv, ivb.md and scenario_{1,2,3}.svg (base paths of the first start)\n",
              opt.output.string().c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "tutorial_07: %s\n", e.what());
  return 2;
}
