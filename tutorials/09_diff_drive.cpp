// Tutorial 09: a base that cannot move sideways. The paper's virtual base (x, y, yaw) is holonomic; its Husky is
// skid-steered. With PlannerOptions::base.model = DifferentialDrive every step of the base must be an arc along its
// heading (no side slip, -sin(mid yaw) dx + cos(mid yaw) dy = 0), in the reach stage and in the act stage on the
// VKC alike, and the A* path is initialized as a drive (turn in place, drive straight, turn at corners).
// This program plans the door and the drawer of Sec. IV-C with both base models from the same seeded starts and
// prints success, efforts, lateral slip and planning time side by side; it draws the two base paths of the first
// start (door_paths.svg, drawer_paths.svg). A differential-drive task whose first try fails (or whose first try
// planTask() skips, when the act from the plain reach would pass the door frame) is tried again by planTask() with
// the reach's goal placement and arm branch chosen by the act that follows (chooseReachByAct() of reach_choice.hpp);
// its time counts every try.
//
// Usage: tutorial_09_diff_drive [OUTPUT] [STARTS (1)] [door|drawer|both] [--verbose] [--dd-only]   (the page's
// numbers: STARTS = 50). --dd-only plans the differential-drive base alone (for a profile). Besides the median
// (wall-clock) planning time it prints the median CPU time of the process per start, which a loaded machine
// disturbs less. --verbose prints one line per start and base model (each stage's status, SCO iterations, QP
// solves and time; the reach goal's base yaw against the bearing of the hand's target) and a checksum of every
// trajectory per base model (to check that a change leaves the plans bit-identical).
// Exit code 0 when the holonomic plans succeed from some start and every validated differential-drive plan keeps
// every step's lateral slip within 1 mm.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <chrono>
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
  std::vector<double> cpu_times;                // CPU time of the process for every start (s)
  double base_effort = 0.0, arm_effort = 0.0;   // sums over the successes
  double max_slip = 0.0;                        // largest lateral slip of a step over the successes (m)
  double sum_slip = 0.0;                        // total lateral slip, summed over the successes (m)
  int second_tries = 0;                         // starts planned with the reach chosen by the act
  std::uint64_t checksum = 1469598103934665603ull;  // FNV-1a over the bytes of every trajectory
};

bool verbose = false;
bool dd_only = false;  // --dd-only: the differential-drive base alone

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void hashInto(std::uint64_t& h, const Eigen::MatrixXd& m) {
  const auto* p = reinterpret_cast<const unsigned char*>(m.data());
  for (std::size_t i = 0; i < sizeof(double) * static_cast<std::size_t>(m.size()); ++i) h = (h ^ p[i]) * 1099511628211ull;
}

// One line per start and base model: the stages' statuses, SCO iterations / QP solves / seconds (IK and QP
// shares), attempts, and the reach goal's base pose.
void printStages(std::size_t k, const vkc::TaskPlanResult& r, vkc::BaseModel model) {
  auto stage = [](const vkc::PlanResult& p) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s it %d qp %d %.2fs (ik %.2f qp %.2f) att %d", vkc::toString(p.status),
                  p.sco.iterations, p.sco.qp_solves, p.timing.total, p.timing.ik, p.timing.qp, p.attempts);
    return std::string(buf);
  };
  auto base = [](const Eigen::VectorXd& g) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", g.size() >= 3 ? g[0] : 0.0, g.size() >= 3 ? g[1] : 0.0,
                  g.size() >= 3 ? g[2] : 0.0);
    return std::string(buf);
  };
  auto initSlip = [](const vkc::PlanResult& p) {  // the base columns of a chain are its first three
    const Eigen::MatrixXd& q = p.initial_trajectory;
    return q.rows() > 1 && q.cols() >= 3 ? vkc::lateralSlips(q, 0, 1, 2).cwiseAbs().maxCoeff() : 0.0;
  };
  auto steps = [](const Eigen::MatrixXd& q) {  // largest step and second difference of an initialization, column
    char buf[96];
    double v = 0.0, a = 0.0;
    int cv = -1, ca = -1;
    for (int t = 0; t + 1 < q.rows(); ++t)
      for (int j = 0; j < q.cols(); ++j) {
        if (std::abs(q(t + 1, j) - q(t, j)) > v) v = std::abs(q(t + 1, j) - q(t, j)), cv = j;
        if (t > 0 && std::abs(q(t + 1, j) - 2 * q(t, j) + q(t - 1, j)) > a)
          a = std::abs(q(t + 1, j) - 2 * q(t, j) + q(t - 1, j)), ca = j;
      }
    std::snprintf(buf, sizeof buf, "vel %.2f (col %d) acc %.2f (col %d)", v, cv, a, ca);
    return std::string(buf);
  };
  std::printf("   [%zu %s] reach %s | act %s | goal base: reach %s act %s | init slip: reach %.3f act %.3f m, "
              "act path %zu points, act init %s\n",
              k, vkc::toString(model), stage(r.reach).c_str(), stage(r.act).c_str(),
              base(r.reach.goal_configuration).c_str(), base(r.act.goal_configuration).c_str(), initSlip(r.reach),
              initSlip(r.act), r.act.base_path.size(), steps(r.act.initial_trajectory).c_str());
}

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
    for (int b = dd_only ? 1 : 0; b < 2; ++b) {
      vkc::PlannerOptions options;        // the defaults of tutorial 05 ...
      options.base.model = models[b];     // ... with the base model
      // a differential-drive base reaches the handle facing it, so that the act drives along its heading
      options.ik.face_target = models[b] == vkc::BaseModel::DifferentialDrive;
      // a differential-drive task whose first try fails is tried once more by planTask() with its reach chosen by
      // the act that follows (chooseReachByAct(); the drawer rarely needs it; the door's arm branch and base
      // placement decide whether the arm clears the frame and the base the jamb); its time counts both tries
      const double cpu0 = processCpuSeconds();
      const vkc::TaskPlanResult r = vkc::planTask(setup, options);
      tally[b].cpu_times.push_back(processCpuSeconds() - cpu0);
      if (r.reach_chosen_by_act) ++tally[b].second_tries;
      const bool ok = r.status == vkc::PlanStatus::Success;
      vkc::PlanMetrics m;  // no rows when the time ran out before the reach
      if (r.trajectory.rows() > 0) m = vkc::computeMetrics(r.trajectory, r.roles, ok, r.planning_time);
      m.planning_time = r.planning_time;
      Tally& t = tally[b];
      ++t.starts;
      t.times.push_back(m.planning_time);
      hashInto(t.checksum, r.trajectory);
      if (verbose) printStages(k, r, models[b]);
      if (verbose && ok && r.reach_chosen_by_act)  // which ranked candidate planned
        std::printf("   %s", r.reason.substr(r.reason.rfind("the reach chosen")).c_str());
      if (ok) {
        ++t.success;
        t.base_effort += m.base_effort;
        t.arm_effort += m.arm_effort;
        t.max_slip = std::max(t.max_slip, m.max_lateral_slip);
        t.sum_slip += m.lateral_slip;
      } else {  // the first line of the reason
        std::printf("   start %zu (%.2f, %.2f, %.2f) %s: %s %.*s\n", k, starts[k].x(), starts[k].y(), starts[k].z(),
                    vkc::toString(models[b]), vkc::toString(r.status), verbose ? 100000 : 160, (verbose ? r.reason : r.reason.substr(0, r.reason.find('\n'))).c_str());
      }
      if (k == 0 && r.trajectory.rows() > 0)
        drawBase(svg, r.trajectory, b == 0 ? "#1f77b4" : "#d62728",
                 std::string(vkc::toString(models[b])) + (ok ? "" : " (failed)"));
    }
    if (k == 0) svg.addLabel(Eigen::Vector2d(starts[k].x(), starts[k].y()), "start");
  }
  std::printf("   %-18s %9s %12s %12s %14s %12s %12s %10s\n", "base model", "success", "base effort", "arm effort",
              "max slip/step", "total slip", "median time", "CPU time");
  for (int b = dd_only ? 1 : 0; b < 2; ++b) {
    const Tally& t = tally[b];
    const double s = std::max(1, t.success);
    std::printf("   %-18s %4d/%-4d %10.3f m %8.3f rad %12.2e m %10.2e m %10.3f s %8.3f s\n", vkc::toString(models[b]),
                t.success, t.starts, t.base_effort / s, t.arm_effort / s, t.max_slip, t.sum_slip / s, median(t.times),
                median(t.cpu_times));
  }
  std::printf("   (efforts and total slip: means over the successes; median time and median CPU time of the process over "
              "every start, both tries)\n");
  std::printf("   differential drive: %d of %d starts planned with the reach chosen by the act (after a failed or "
              "skipped plain try)\n",
              tally[1].second_tries, tally[1].starts);
  if (verbose)
    for (int b = dd_only ? 1 : 0; b < 2; ++b)
      std::printf("   checksum of the %s trajectories: %016llx\n", vkc::toString(models[b]),
                  static_cast<unsigned long long>(tally[b].checksum));
  svg.setTitle(task_name + ", start 0: base paths");
  svg.cropToAction();
  svg.write((out / (task_name + "_paths.svg")).string());
  std::printf("   wrote %s_paths.svg (blue: holonomic, red: differential drive; ticks: the base heading)\n",
              task_name.c_str());
  return (dd_only || tally[0].success > 0) && tally[1].max_slip <= 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "vkc_output/09_diff_drive";
  const int n = argc > 2 ? std::atoi(argv[2]) : 1;
  if (n < 1) {
    std::fprintf(stderr, "STARTS: expected a count >= 1, got '%s'\n", argv[2]);
    return 2;
  }
  std::string which = "both";
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--verbose") == 0) verbose = true;
    else if (std::strcmp(argv[i], "--dd-only") == 0) dd_only = true;
    else if (!std::strcmp(argv[i], "door") || !std::strcmp(argv[i], "drawer") || !std::strcmp(argv[i], "both")) which = argv[i];
    else {
      std::fprintf(stderr, "expected door, drawer, both, --verbose or --dd-only, got '%s'\n", argv[i]);
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  const bool door = which == "drawer" || runTask(vkc::doorRoomScene(), "open_door", n, out);
  const bool drawer = which == "door" || runTask(vkc::drawerRoomScene(), "open_drawer", n, out);
  return door && drawer ? 0 : 1;
}
