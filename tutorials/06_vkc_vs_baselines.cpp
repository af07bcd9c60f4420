// Tutorial 06: the VKC planner against the paper's two baselines on the door and the drawer (Sec. IV-C, Fig. 4).
// B1 plans the base alone (A*) and finds the arm by IK to the handle at every waypoint; B2 also refines the object
// increment and the arm pose at each step to avoid collisions. Both need two intermediate goals (where the base
// stands to reach the handle and when the object is open), found by whole-chain IK; the VKC planner needs only the
// one task goal. All three are judged by the same independent validation (collision, limits, Eq. (5), closed chain,
// goal).
//
// The baselines' arm comes from the closed-form UR IK (the solution nearest the previous waypoint's arm), and the
// door's lever is turned past its unlatch value before the hinge moves. `numerical` runs them as they were before:
// per-waypoint numerical IK from perturbed seeds and the lever left closed.
//
// The baselines' two intermediate base poses are drawn from the scene's hand-given regions (the task's "reach" and
// "final" regions: the pink and green areas of Fig. 4e/4m), a new draw sequence per start; `ik` takes them from
// whole-chain IK instead, as before.
//
// Usage: tutorial_06_vkc_vs_baselines [output folder] [starts per task, default 4] [analytic|numerical] [regions|ik]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vkc/planning/baselines.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/viz/svg.hpp"

namespace {

struct Tally {
  int runs = 0, success = 0;
  double base = 0.0, arm = 0.0, time = 0.0;  // sums over the successful runs (efforts) and all runs (time)
  void add(const vkc::PlanMetrics& m) {
    ++runs;
    time += m.planning_time;
    if (!m.success) return;
    ++success;
    base += m.base_effort;
    arm += m.arm_effort;
  }
};

std::vector<Eigen::Vector2d> basePath(const Eigen::MatrixXd& traj) {
  std::vector<Eigen::Vector2d> p;
  for (int t = 0; t < traj.rows(); ++t) p.emplace_back(traj(t, 0), traj(t, 1));
  return p;
}

constexpr unsigned int kSeed = 2021;  // seed of the starts (vkc::sampleStarts)

// A region's outline (a closed polyline) and its name, in the picture.
void drawRegion(vkc::TopDownSvg& svg, const vkc::BaseRegion& r, const std::string& colour, const std::string& name) {
  std::vector<Eigen::Vector2d> corners;
  const Eigen::Rotation2Dd R(r.yaw);
  for (const Eigen::Vector2d& s : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                                  Eigen::Vector2d(-1, 1), Eigen::Vector2d(-1, -1)})
    corners.push_back(r.center + R * s.cwiseProduct(r.half_extent));
  svg.addPath(corners, {colour, "none", 1.0, 2.0});
  svg.addLabel(r.center + R * Eigen::Vector2d(0.0, r.half_extent.y() + 0.1), name);
}

void runTask(const vkc::Scene& scene, const std::string& task, int count, const char* paper,
             vkc::BaselineOptions baseline, bool regions, const std::filesystem::path& out, std::ofstream& csv) {
  const vkc::SceneTask& st = vkc::sceneTask(scene, task);
  std::printf("\n== %s: %s\n", task.c_str(), st.description.c_str());
  if (regions) baseline = vkc::withTaskRegions(baseline, st);
  for (const char* k : {"reach", "final"})
    if (auto it = st.regions.find(k); regions && it != st.regions.end())
      std::printf("  baseline %s region: centre (%.2f, %.2f), half sizes (%.2f, %.2f), yaw %.2f%s\n", k,
                  it->second.center.x(), it->second.center.y(), it->second.half_extent.x(),
                  it->second.half_extent.y(), it->second.yaw, it->second.free_yaw ? " (free)" : "");
  const char* names[3] = {"VKC", "B1", "B2"};
  Tally tally[3];
  bool drawn = false;
  int index = 0;
  for (const Eigen::Vector3d& start : vkc::sampleStarts(scene, task, count, kSeed)) {
    const vkc::TaskSetup setup = vkc::setupTask(scene, task, start);
    baseline.region_seed = kSeed + static_cast<unsigned int>(index++);  // new region draws per start
    const vkc::TaskPlanResult vkc_r = vkc::planTask(setup);
    const vkc::BaselineTaskResult b1 = vkc::planTaskBaseline(setup, vkc::BaselineMethod::B1, baseline);
    const vkc::BaselineTaskResult b2 = vkc::planTaskBaseline(setup, vkc::BaselineMethod::B2, baseline);
    const vkc::PlanMetrics m[3] = {
        vkc::computeMetrics(vkc_r.trajectory, vkc_r.roles, vkc_r.status == vkc::PlanStatus::Success,
                            vkc_r.planning_time),
        vkc::computeMetrics(b1.trajectory, b1.roles, b1.status == vkc::PlanStatus::Success, b1.planning_time),
        vkc::computeMetrics(b2.trajectory, b2.roles, b2.status == vkc::PlanStatus::Success, b2.planning_time)};
    const std::string why[3] = {vkc_r.reason, b1.reason, b2.reason};
    std::printf("  start (%5.2f, %5.2f, %5.2f):", start.x(), start.y(), start.z());
    for (int k = 0; k < 3; ++k) {
      tally[k].add(m[k]);
      std::printf("  %s %-4s", names[k], m[k].success ? "ok" : "FAIL");
      csv << task << "," << start.x() << "," << start.y() << "," << start.z() << "," << names[k] << ","
          << m[k].success << "," << m[k].base_effort << "," << m[k].arm_effort << "," << m[k].planning_time << "\n";
    }
    std::printf("\n");
    for (int k = 1; k < 3; ++k)
      if (!m[k].success) {
        std::string first = why[k];  // the reason on one line
        for (char& c : first)
          if (c == '\n') c = ' ';
        std::printf("      %s failed: %.200s\n", names[k], first.c_str());
      }
    if (!drawn) {  // a top-down picture of the first start: the three base paths
      drawn = true;
      vkc::TopDownSvg svg(50.0);
      svg.addObstacles(setup.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
      const vkc::PlanningProblem reach = vkc::reachProblem(setup);
      const vkc::VkcObject& object = setup.state.object(setup.object);
      svg.addLinkFootprints(reach.model, vkc::stationaryInitialization(reach.start, 2), object.links, 100,
                            {"#000000", "#dddddd", 1.0, 1.0});
      svg.addPath(basePath(vkc_r.trajectory), {"#1f77b4", "none", 1.0, 2.0});
      svg.addPath(basePath(b1.trajectory), {"#d62728", "none", 1.0, 1.5});
      svg.addPath(basePath(b2.trajectory), {"#2ca02c", "none", 1.0, 1.0});
      if (baseline.reach_region) drawRegion(svg, *baseline.reach_region, "#e377c2", "reach region (B1, B2)");
      if (baseline.final_region) drawRegion(svg, *baseline.final_region, "#17becf", "final region (B1, B2)");
      svg.addLabel(Eigen::Vector2d(start.x(), start.y()), "start (blue VKC, red B1, green B2)");
      svg.write((out / (task + "_paths.svg")).string());
    }
  }
  std::printf("\n  %-4s %9s %15s %15s %15s\n", "", "success", "base effort (m)", "arm effort (rad)", "time (s)");
  for (int k = 0; k < 3; ++k) {
    const Tally& t = tally[k];
    const double s = t.success > 0 ? t.success : 1.0;
    std::printf("  %-4s %4d/%-4d %15.2f %15.2f %15.3f\n", names[k], t.success, t.runs, t.base / s, t.arm / s,
                t.runs > 0 ? t.time / t.runs : 0.0);
  }
  std::printf("  (efforts: mean over the successful runs; time: mean over all runs)\n");
  std::printf("  paper (Fig. 4): %s\n", paper);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/06_vkc_vs_baselines";
  const int count = argc > 2 ? std::max(1, std::atoi(argv[2])) : 4;
  vkc::BaselineOptions baseline;
  if (argc > 3 && std::string(argv[3]) == "numerical") {  // the baselines before the analytic IK and the lever
    baseline.arm_solver = vkc::BaselineArmSolver::Numerical;
    baseline.schedule_latches = false;
  }
  const bool regions = !(argc > 4 && std::string(argv[4]) == "ik");  // the scene's regions, or whole-chain IK
  std::filesystem::create_directories(out);
  std::ofstream csv(out / "runs.csv");
  csv << "task,start_x,start_y,start_yaw,method,success,base_effort,arm_effort,planning_time\n";
  std::printf("VKC planner vs baselines B1, B2 (Sec. IV-C), %d seeded starts per task (seed %u); baseline arm IK: %s, "
              "latch keys %s; intermediate base poses: %s\n",
              count, kSeed, vkc::toString(baseline.arm_solver), baseline.schedule_latches ? "turned first" : "left closed",
              regions ? "drawn from the scene's reach and final regions" : "whole-chain IK");
  runTask(vkc::doorRoomScene(), "open_door", count,
          "B1 48 % success; B2 higher than B1; VKC significantly higher, with lower base and arm effort and a "
          "longer planning time",
          baseline, regions, out, csv);
  runTask(vkc::drawerRoomScene(), "open_drawer", count,
          "B1 74 % success; B2 higher than B1; VKC significantly higher, with lower base and arm effort and a "
          "longer planning time",
          baseline, regions, out, csv);
  std::printf("\nwrote %s (one row per start and method) and the *_paths.svg pictures\n",
              (out / "runs.csv").string().c_str());
  return 0;
}
