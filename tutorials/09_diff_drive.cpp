// Tutorial 09: a base that cannot move sideways. The paper's virtual base (x, y, yaw) is holonomic; its Husky is
// skid-steered. With PlannerOptions::base.model = DifferentialDrive every step of the base must be an arc along its
// heading (no side slip, -sin(mid yaw) dx + cos(mid yaw) dy = 0), in the reach stage and in the act stage on the
// VKC alike, and the A* path is initialized as a drive (turn in place, drive straight, turn at corners).
// This program plans the door and the drawer of Sec. IV-C with both base models from the same seeded starts and
// prints success, efforts, lateral slip and planning time side by side; it draws the two base paths of the first
// start (door_paths.svg, drawer_paths.svg).
//
// Usage: tutorial_09_diff_drive [OUTPUT] [STARTS (1)]   (the page's numbers: STARTS = 50)
// Exit code 0 when the holonomic plans succeed from some start and every validated differential-drive plan keeps
// every step's lateral slip within 1 mm; the differential-drive door is not expected to succeed yet (the page).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "vkc/planning/base_model.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/viz/svg.hpp"

namespace {

constexpr unsigned int kSeed = 2021;  // seed of the starts (vkc::sampleStarts)

// What one base model did on one task over all starts.
struct Tally {
  int success = 0, starts = 0;
  std::vector<double> times;                    // planning time of every start (s)
  double base_effort = 0.0, arm_effort = 0.0;   // sums over the successes
  double max_slip = 0.0;                        // largest lateral slip of a step over the successes (m)
  double sum_slip = 0.0;                        // total lateral slip, summed over the successes (m)
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// The base path of a task's joined trajectory (base x, y are its first two columns) and short heading ticks.
void drawBase(vkc::TopDownSvg& svg, const Eigen::MatrixXd& traj, const char* colour, const std::string& legend) {
  std::vector<Eigen::Vector2d> path;
  for (int t = 0; t < traj.rows(); ++t) path.emplace_back(traj(t, 0), traj(t, 1));
  svg.addPath(path, {colour, "none", 1.0, 2.0}, legend);
  for (int t = 0; t < traj.rows(); t += 3) {  // the heading (base x axis), 0.15 m long
    const Eigen::Vector2d p(traj(t, 0), traj(t, 1)), h(std::cos(traj(t, 2)), std::sin(traj(t, 2)));
    svg.addPath({p, p + 0.15 * h}, {colour, "none", 0.8, 1.0});
  }
}

bool runTask(const vkc::Scene& scene, const std::string& task_name, int n, const std::filesystem::path& out) {
  const std::vector<Eigen::Vector3d> starts = vkc::sampleStarts(scene, task_name, n, kSeed);
  std::printf("\n== %s, %zu seeded starts (seed %u)\n", task_name.c_str(), starts.size(), kSeed);
  const vkc::BaseModel models[2] = {vkc::BaseModel::Holonomic, vkc::BaseModel::DifferentialDrive};
  Tally tally[2];
  vkc::TopDownSvg svg(150.0);
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const vkc::TaskSetup setup = vkc::setupTask(scene, task_name, starts[k]);
    if (k == 0) svg.addObstacles(setup.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
    for (int b = 0; b < 2; ++b) {
      vkc::PlannerOptions options;        // the defaults of tutorial 05 ...
      options.base.model = models[b];     // ... with the base model: the only difference
      const vkc::TaskPlanResult r = vkc::planTask(setup, options);
      const bool ok = r.status == vkc::PlanStatus::Success;
      const vkc::PlanMetrics m = vkc::computeMetrics(r.trajectory, r.roles, ok, r.planning_time);
      Tally& t = tally[b];
      ++t.starts;
      t.times.push_back(m.planning_time);
      if (ok) {
        ++t.success;
        t.base_effort += m.base_effort;
        t.arm_effort += m.arm_effort;
        t.max_slip = std::max(t.max_slip, m.max_lateral_slip);
        t.sum_slip += m.lateral_slip;
      } else {  // the first line of the reason
        std::printf("   start %zu (%.2f, %.2f, %.2f) %s: %s %.160s\n", k, starts[k].x(), starts[k].y(), starts[k].z(),
                    vkc::toString(models[b]), vkc::toString(r.status), r.reason.substr(0, r.reason.find('\n')).c_str());
      }
      if (k == 0 && r.trajectory.rows() > 0)
        drawBase(svg, r.trajectory, b == 0 ? "#1f77b4" : "#d62728",
                 std::string(vkc::toString(models[b])) + (ok ? "" : " (failed)"));
    }
    if (k == 0) svg.addLabel(Eigen::Vector2d(starts[k].x(), starts[k].y()), "start");
  }
  std::printf("   %-18s %9s %12s %12s %14s %12s %12s\n", "base model", "success", "base effort", "arm effort",
              "max slip/step", "total slip", "median time");
  for (int b = 0; b < 2; ++b) {
    const Tally& t = tally[b];
    const double s = std::max(1, t.success);
    std::printf("   %-18s %4d/%-4d %10.3f m %8.3f rad %12.2e m %10.2e m %10.3f s\n", vkc::toString(models[b]), t.success,
                t.starts, t.base_effort / s, t.arm_effort / s, t.max_slip, t.sum_slip / s, median(t.times));
  }
  std::printf("   (efforts and total slip: means over the successes; median time over every start)\n");
  svg.setTitle(task_name + ", start 0: base paths");
  svg.cropToAction();
  svg.write((out / (task_name + "_paths.svg")).string());
  std::printf("   wrote %s_paths.svg (blue: holonomic, red: differential drive; ticks: the base heading)\n",
              task_name.c_str());
  return tally[0].success > 0 && tally[1].max_slip <= 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/09_diff_drive";
  const int n = argc > 2 ? std::atoi(argv[2]) : 1;
  if (n < 1) {
    std::fprintf(stderr, "STARTS: expected a count >= 1, got '%s'\n", argv[2]);
    return 2;
  }
  std::filesystem::create_directories(out);
  const bool door = runTask(vkc::doorRoomScene(), "open_door", n, out);
  const bool drawer = runTask(vkc::drawerRoomScene(), "open_drawer", n, out);
  return door && drawer ? 0 : 1;
}
