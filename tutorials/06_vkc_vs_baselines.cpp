// Tutorial 06: the VKC planner against the paper's two baselines on the door and the drawer (Sec. IV-C, Fig. 4).
// B1 plans the base alone (A*) and finds the arm by IK to the handle at every waypoint; B2 also refines the object
// increment and the arm pose at each step to avoid collisions. Both need two intermediate goals (where the base
// stands to reach the handle and when the object is open), drawn from the scene's hand-given regions; the VKC
// planner needs only the one task goal. All are judged by the same independent validation (collision, limits,
// Eq. (5), closed chain, goal), get the same starts, the same number of tries and the same time limit.
//
// "VKC" is the planner as the paper states it: one goal, nothing pulls it toward an IK configuration. "VKC+pull" is
// the library's default, which adds a soft pull of the last waypoint toward the IK goal configuration
// (PlannerOptions::goal_attraction_weight = 5); both are reported because they differ.
//
// The trials run through vkc/io/trials.hpp: sharded (--shard i/N, then --merge), resumable (rerun the same command),
// one CSV row per trial (ivc.csv), a summary CSV with 95 % Wilson intervals (ivc_summary.csv) and a Markdown table
// beside the paper's numbers (ivc.md). scripts/figures.py draws Fig. 4a-d, 4i-l and 6 from them.
//
// Usage: tutorial_06_vkc_vs_baselines [OUTPUT] [--starts N (4)] [--shard i/N] [--merge] [--fresh] [--quiet]
//          [--tries K (1)] [--methods VKC,VKC+pull,B1,B2] [--arm analytic|numerical] [--poses regions|ik]
//          [--b2 both|authors|shrink] [--act-base optimized|astar|astar-ignore] [--base-lag P (1)]
//          [--reach-region CX,CY,HX,HY] [--final-region CX,CY,HX,HY] [--door-scene FILE] [--drawer-scene FILE]
//          [--arm-free any|nearest] [--tasks open_door,open_drawer] [--region-yaw RAD]
// --act-base: the act's base motion planned as the authors' (optimized: the base alone, the object held at its goal,
// by trajectory optimization), or the A* path around the object at its goal (astar) or ignoring it (astar-ignore);
// --base-lag P: the act's base at fraction (k / m)^P of its path
// (1: uniform, the authors'); --reach-region / --final-region: replace the scene's regions (centre and half sizes,
// m; yaw as the scene's, or --region-yaw's) to measure where they should lie; --door-scene / --drawer-scene: another
// room with the task (models/scenes/door_room_authors.json and drawer_room_authors.json: the authors' benchmark
// rooms); --arm-free nearest: the act's arm is the nearest analytic IK solution only, not the nearest collision-free
// one; --tasks: run only these tasks. The column "checks" of ivc.csv names the validation checks a baseline's act
// breaks (failedChecks()).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/io/csv.hpp"
#include "vkc/io/trials.hpp"
#include "vkc/planning/baselines.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/viz/svg.hpp"

namespace {

constexpr unsigned int kSeed = 2021;  // seed of the starts (vkc::sampleStarts) and of the per-trial draws

struct Task {
  const char* name;
  vkc::Scene scene;
  std::vector<Eigen::Vector3d> starts;
};

// One method's outcome in the scene's own joint names, whatever the method.
struct Outcome {
  vkc::PlanStatus status = vkc::PlanStatus::InvalidProblem;
  std::string reason;
  Eigen::MatrixXd trajectory;
  std::vector<std::string> joint_names;
  std::vector<vkc::JointRole> roles;
  double planning_time = 0.0;
  bool authors = false;  // the authors' own success test (see authorsSuccess())
  std::string checks;    // a baseline's failed validation checks (failedChecks())
  Eigen::Index reach_rows = 0;  // the reach stage's waypoints: rows [0, reach_rows) of `trajectory`, the act the rest
};

template <class R>
Outcome outcome(const R& r) {
  return {r.status, r.reason, r.trajectory, r.joint_names, r.roles, r.planning_time, false, "",
          r.reach.trajectory.rows()};
}

// The goal joint within 0.1 of its goal at the end of the trajectory.
bool goalWithin(const Outcome& o, const vkc::TaskSetup& setup, double tolerance) {
  if (o.trajectory.rows() == 0 || setup.goals.empty()) return false;
  for (std::size_t c = 0; c < o.joint_names.size(); ++c)
    if (o.joint_names[c] == setup.goals[0].joint)
      return std::abs(o.trajectory(o.trajectory.rows() - 1, static_cast<Eigen::Index>(c)) - setup.goals[0].value) <
             tolerance;
  return false;
}

// The authors' own success test of a baseline (run_baseline1/2 in their benchmark_env_node.cpp): the base motion
// planned, an arm IK solution at every waypoint whose state is collision-free (checked at the waypoints only), the
// goal joint within 0.1 of its goal. The velocity and acceleration limits of Eq. (5) and the motion between
// waypoints are not checked; our validation checks both.
bool authorsSuccess(const vkc::BaselineTaskResult& r, const Outcome& o, const vkc::TaskSetup& setup) {
  return r.reach.status == vkc::PlanStatus::Success && r.act.steps_feasible && r.act.colliding_waypoints == 0 &&
         goalWithin(o, setup, 0.1);
}

// Which checks of the validation a baseline's act stage breaks, for the page's counts (empty when it validated or
// ended before it was judged): the checks over their tolerances; for the velocity limit the largest per-step change
// of an arm joint and the act steps where the arm passes the limit (a branch switch of the analytic IK: the authors'
// sampleArmPose1/2 keep the nearest collision-free solution, which switches branch where the nearer ones collide);
// for a collision the pair and its segment, marked "at a switch" when the arm switches branch in that segment (the
// chain's tip, the door frame, then sweeps with the arm's straight-line interpolation between the waypoints).
std::string failedChecks(const vkc::BaselineTaskResult& r, const vkc::BaselineOptions& b) {
  const vkc::BaselineResult& a = r.act;
  if (!a.steps_feasible || a.validation.valid) return "";
  const vkc::ValidationReport& v = a.validation;
  const vkc::ValidationOptions& o = b.validation;
  auto over = [&](vkc::ConstraintType t, double tol) { return !(v.worst[static_cast<int>(t)] <= tol); };
  const Eigen::Index rows = a.trajectory.rows(), first = r.trajectory.rows() - rows;
  std::vector<int> switches;  // act steps k (from waypoint k to k + 1) where an arm joint moves past the limit
  double arm_step = 0.0;
  for (Eigen::Index t = first; t + 1 < r.trajectory.rows(); ++t) {
    double m = 0.0;
    for (std::size_t c = 0; c < r.roles.size(); ++c)
      if (r.roles[c] == vkc::JointRole::Arm)
        m = std::max(m, std::abs(r.trajectory(t + 1, static_cast<Eigen::Index>(c)) -
                                 r.trajectory(t, static_cast<Eigen::Index>(c))));
    arm_step = std::max(arm_step, m);
    if (m > b.velocity_limit + o.motion_tolerance) switches.push_back(static_cast<int>(t - first));
  }
  std::ostringstream s;
  s.precision(3);
  if (over(vkc::ConstraintType::Velocity, o.motion_tolerance)) {
    s << "velocity(arm " << arm_step << " rad/step; " << switches.size() << " switch"
      << (switches.size() == 1 ? "" : "es");
    if (!switches.empty()) s << " at step " << switches.front();
    s << ") ";
  }
  if (over(vkc::ConstraintType::Acceleration, o.motion_tolerance)) s << "acceleration ";
  if (over(vkc::ConstraintType::JointLimit, o.limit_tolerance)) s << "joint_limit ";
  if (over(vkc::ConstraintType::ClosedChain, o.closed_chain_tolerance)) s << "closed_chain ";
  if (over(vkc::ConstraintType::JointGoal, o.goal_tolerance_slack)) s << "joint_goal ";
  if (over(vkc::ConstraintType::Latch, o.latch_tolerance)) s << "latch ";
  if (v.collision_step >= 0) {
    const bool at_switch = std::find(switches.begin(), switches.end(), v.collision_step) != switches.end();
    s << "collision(" << v.collision_pair << ", segment " << v.collision_step << (at_switch ? ", at a switch" : "")
      << ") ";
  }
  std::string out = s.str();
  if (!out.empty()) out.pop_back();
  return out;
}

// One try of a method on a start; `attempt` varies the draws of a retry (IK seeds, region draws).
Outcome planOnce(const vkc::TaskSetup& setup, const std::string& method, const vkc::BaselineOptions& baseline,
                 unsigned int draw_seed) {
  if (method == "VKC" || method == "VKC+pull") {
    vkc::PlannerOptions o;
    o.goal_attraction_weight = method == "VKC" ? 0.0 : 5.0;
    o.attempts = 1;  // one try is one plan of each stage; the runner gives every method the same tries
    o.ik.seed = draw_seed;
    Outcome out = outcome(vkc::planTask(setup, o, 1));
    out.authors = out.status == vkc::PlanStatus::Success;  // converged with every constraint met, as theirs
    return out;
  }
  vkc::BaselineOptions b = baseline;
  b.region_seed = draw_seed;
  b.ik.seed = draw_seed;
  const vkc::BaselineTaskResult r =
      vkc::planTaskBaseline(setup, method == "B1" ? vkc::BaselineMethod::B1 : vkc::BaselineMethod::B2, b);
  Outcome out = outcome(r);
  out.authors = authorsSuccess(r, out, setup);
  out.checks = failedChecks(r, b);
  return out;
}

// A region of the scene replaced by "CX,CY,HX,HY" (m), its yaw and free_yaw kept.
void overrideRegion(std::optional<vkc::BaseRegion>& region, const std::string& arg, const char* name) {
  double v[4];
  char tail = 0;
  if (std::sscanf(arg.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4 || v[2] < 0 || v[3] < 0)
    throw vkc::InvalidArgument(std::string("argument --") + name + ": '" + arg +
                               "', expected CX,CY,HX,HY (centre and half sizes >= 0, m)");
  vkc::BaseRegion r = region ? *region : vkc::BaseRegion{};
  r.center = Eigen::Vector2d(v[0], v[1]);
  r.half_extent = Eigen::Vector2d(v[2], v[3]);
  region = r;
}

// A reason on one line (line breaks as " | "), at most 240 characters.
std::string firstLine(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 240)) out += c == '\n' ? std::string(" | ") : std::string(1, c);
  while (out.size() >= 3 && out.compare(out.size() - 3, 3, " | ") == 0) out.resize(out.size() - 3);
  return out;
}

// The trajectories of the first start are kept (Fig. 4e/4m and Fig. 6): <task>_<method>_start0.csv.
std::filesystem::path firstStartCsv(const std::filesystem::path& out, const std::string& task,
                                    const std::string& method) {
  std::string m = method;
  for (char& c : m)
    if (c == '+') c = '_';
  return out / (task + "_" + m + "_start0.csv");
}

// A region of base poses (a rectangle turned by its yaw) as a closed outline.
std::vector<Eigen::Vector2d> regionOutline(const vkc::BaseRegion& r) {
  std::vector<Eigen::Vector2d> corners;
  const Eigen::Rotation2Dd R(r.yaw);
  for (const Eigen::Vector2d& s : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                                  Eigen::Vector2d(-1, 1)})
    corners.push_back(r.center + R * s.cwiseProduct(r.half_extent));
  return corners;
}

std::vector<Eigen::Vector2d> basePath(const vkc::TrajectoryCsv& t) {
  std::vector<Eigen::Vector2d> p;
  for (int r = 0; r < t.trajectory.rows(); ++r) p.emplace_back(t.trajectory(r, 0), t.trajectory(r, 1));
  return p;
}

// Fig. 4e / 4m: the scene, the start region, the baselines' intermediate-goal regions and every method's base path
// of the first start, a failed one dashed and marked at its end.
void drawFirstStart(const Task& task, const vkc::BaselineOptions& baseline, const std::vector<std::string>& methods,
                    const vkc::TrialTable& table, const std::filesystem::path& out) {
  const vkc::TaskSetup setup = vkc::setupTask(task.scene, task.name, task.starts.at(0));
  vkc::TopDownSvg svg(120.0);
  svg.setTitle(std::string("Fig. 4") + (std::string(task.name) == "open_door" ? "e" : "m") + ": " + task.name +
               ", first start, base paths");
  svg.addObstacles(setup.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
  const vkc::StartRegion& sr = vkc::sceneTask(task.scene, task.name).start;
  svg.setContext(true);  // the start region is large: the picture is cropped to the paths and regions
  svg.addRectangle(sr.min, sr.max, {"#ff7f0e", "#ffe0c0", 0.6, 1.0}, "start region");
  svg.setContext(false);
  const vkc::PlanningProblem reach = vkc::reachProblem(setup);
  const vkc::VkcObject& object = setup.state.object(setup.object);
  svg.addLinkFootprints(reach.model, vkc::stationaryInitialization(reach.start, 2), object.links, 100,
                        {"#000000", "#dddddd", 1.0, 1.0}, "object (closed)");
  if (baseline.reach_region)
    svg.addPolygon(regionOutline(*baseline.reach_region), {"#e377c2", "#f7c6e5", 0.7, 1.5}, "reach region (B1, B2)");
  if (baseline.final_region)
    svg.addPolygon(regionOutline(*baseline.final_region), {"#17becf", "#bdeef3", 0.7, 1.5}, "final region (B1, B2)");
  const std::map<std::string, std::string> colour = {
      {"VKC", "#1f77b4"}, {"VKC+pull", "#9467bd"}, {"B1", "#d62728"}, {"B2", "#2ca02c"}};
  const std::size_t success = table.column("success");
  for (const std::string& m : methods) {
    const auto path = firstStartCsv(out, task.name, m);
    if (!std::filesystem::exists(path)) continue;
    bool ok = false;
    for (const auto& r : table.rows)
      if (r.key.condition == task.name && r.key.method == m && r.key.start == 0) ok = r.values[success] == "1";
    const std::vector<Eigen::Vector2d> p = basePath(vkc::readTrajectoryCsv(path.string()));
    if (p.empty()) continue;
    vkc::SvgStyle style{colour.at(m), "none", 1.0, 2.0};
    if (!ok) style.dash = "6,4";
    svg.addPath(p, style, m + (ok ? "" : " (failed)"));
    if (!ok) svg.addMarker(p.back(), colour.at(m), "x");
  }
  svg.addLabel(Eigen::Vector2d(task.starts[0].x(), task.starts[0].y()), "start");
  svg.cropToAction(0.8);
  svg.write((out / (std::string(task.name) + "_paths.svg")).string());
}

}  // namespace

int main(int argc, char** argv) try {
  const vkc::TrialOptions opt = vkc::parseTrialArguments(
      argc, argv, "vkc_output/06_vkc_vs_baselines", 4,
      {{"tries", "1"}, {"methods", "VKC,VKC+pull,B1,B2"}, {"arm", "analytic"}, {"poses", "regions"}, {"b2", "both"},
       {"act-base", "optimized"}, {"base-lag", "1"}, {"reach-region", ""}, {"final-region", ""}, {"door-scene", ""},
       {"drawer-scene", ""}, {"arm-free", "any"}, {"tasks", "open_door,open_drawer"},
       {"region-yaw", ""}});
  const double tries_setting = vkc::trialSetting(opt, "tries", 1, 100);
  if (tries_setting != std::floor(tries_setting))
    throw vkc::InvalidArgument("argument --tries: " + opt.settings.at("tries") + ", expected a whole number of tries");
  const int tries = static_cast<int>(tries_setting);
  const std::vector<std::string> methods = vkc::trialSettingList(opt, "methods", {"VKC", "VKC+pull", "B1", "B2"});
  vkc::BaselineOptions baseline;
  if (opt.settings.at("arm") == "numerical") {  // the baselines before the analytic IK and the lever
    baseline.arm_solver = vkc::BaselineArmSolver::Numerical;
    baseline.schedule_latches = false;
  } else if (opt.settings.at("arm") != "analytic") {
    throw vkc::InvalidArgument("argument --arm: '" + opt.settings.at("arm") + "', expected analytic or numerical");
  }
  if (opt.settings.at("b2") == "shrink") {  // B2's refinement before 0.4
    baseline.b2_refinement = vkc::B2Refinement::Shrink;
  } else if (opt.settings.at("b2") == "authors") {  // the authors' sampleArmPose2
    baseline.b2_refinement = vkc::B2Refinement::Authors;
  } else if (opt.settings.at("b2") != "both") {
    throw vkc::InvalidArgument("argument --b2: '" + opt.settings.at("b2") + "', expected both, authors or shrink");
  }
  // --arm-free nearest: the act's arm is the nearest analytic solution only (B2 refines the object's step while it
  // collides) instead of the nearest collision-free one of all eight (BaselineOptions::arm_any_free_solution)
  if (opt.settings.at("arm-free") != "any" && opt.settings.at("arm-free") != "nearest")
    throw vkc::InvalidArgument("argument --arm-free: '" + opt.settings.at("arm-free") + "', expected any or nearest");
  baseline.arm_any_free_solution = opt.settings.at("arm-free") == "any";
  const std::string act_base = opt.settings.at("act-base");
  if (act_base != "optimized" && act_base != "astar" && act_base != "astar-ignore")
    throw vkc::InvalidArgument("argument --act-base: '" + act_base + "', expected optimized, astar or astar-ignore");
  baseline.optimize_act_base = act_base == "optimized";
  baseline.act_path_avoids_open_object = act_base != "astar-ignore";
  baseline.act_base_lag = vkc::trialSetting(opt, "base-lag", 0.25, 8.0);
  const bool regions = opt.settings.at("poses") == "regions";
  if (!regions && opt.settings.at("poses") != "ik")
    throw vkc::InvalidArgument("argument --poses: '" + opt.settings.at("poses") + "', expected regions or ik");

  // the baselines' options for a task: the scene's regions (or whole-chain IK), then the regions given as arguments
  auto taskBaseline = [&](const Task& t) {
    vkc::BaselineOptions b = regions ? vkc::withTaskRegions(baseline, vkc::sceneTask(t.scene, t.name)) : baseline;
    for (const auto& [key, region] :
         {std::pair{"reach-region", &b.reach_region}, std::pair{"final-region", &b.final_region}})
      if (!opt.settings.at(key).empty()) overrideRegion(*region, opt.settings.at(key), key);
    if (!opt.settings.at("region-yaw").empty()) {  // both regions' base yaw (rad), e.g. sideways in a corridor
      const double yaw = vkc::trialSetting(opt, "region-yaw", -M_PI, M_PI);
      for (std::optional<vkc::BaseRegion>* r : {&b.reach_region, &b.final_region})
        if (*r) (*r)->yaw = yaw;
    }
    return b;
  };
  // --door-scene / --drawer-scene FILE: another scene file with the task open_door / open_drawer (a variant room)
  auto scene = [&](const char* key, vkc::Scene (*shipped)(const std::string&)) {
    const std::string& f = opt.settings.at(key);
    return f.empty() ? shipped("") : vkc::loadScene(f);
  };
  std::vector<Task> tasks = {{"open_door", scene("door-scene", vkc::doorRoomScene), {}},
                             {"open_drawer", scene("drawer-scene", vkc::drawerRoomScene), {}}};
  const std::vector<std::string> task_names = vkc::trialSettingList(opt, "tasks", {"open_door", "open_drawer"});
  std::vector<vkc::TrialKey> trials;
  for (Task& t : tasks) {
    if (std::find(task_names.begin(), task_names.end(), t.name) == task_names.end()) continue;
    t.starts = vkc::sampleStarts(t.scene, t.name, opt.starts, kSeed);
    for (int s = 0; s < static_cast<int>(t.starts.size()); ++s)
      for (const auto& m : methods) trials.push_back({t.name, m, s});
  }
  std::printf("VKC planner vs baselines B1, B2 (Sec. IV-C): %d seeded starts per task (seed %u), %d tr%s per method "
              "and start; baseline arm IK %s, latch keys %s; B2 refinement %s; intermediate base poses %s; act base "
              "motion %s, lag %g; act arm %s; shard %d/%d\n",
              opt.starts, kSeed, tries, tries == 1 ? "y" : "ies", vkc::toString(baseline.arm_solver),
              baseline.schedule_latches ? "turned first" : "left closed",
              vkc::toString(baseline.b2_refinement),
              regions ? "drawn from the scene's reach and final regions" : "from whole-chain IK",
              act_base == "optimized" ? "optimized with the object at its goal"
              : act_base == "astar"   ? "A* around the object at its goal"
                                      : "A* ignoring the object",
              baseline.act_base_lag,
              baseline.arm_any_free_solution ? "the nearest collision-free solution" : "the nearest solution only",
              opt.shard_index + 1, opt.shard_count);

  const std::vector<std::string> columns = {"start_x", "start_y", "start_yaw", "success", "authors_success",
                                            "status", "base_effort", "arm_effort", "planning_time", "tries",
                                            "reason", "checks", "reach_base_effort", "act_base_effort", "reach_end_x",
                                            "reach_end_y", "reach_end_yaw"};
  vkc::runTrials(opt, "ivc", columns, trials, [&](const vkc::TrialKey& key) {
    const Task& task = key.condition == "open_door" ? tasks[0] : tasks[1];
    const Eigen::Vector3d& start = task.starts.at(static_cast<std::size_t>(key.start));
    const vkc::TaskSetup setup = vkc::setupTask(task.scene, task.name, start);
    const vkc::BaselineOptions b = taskBaseline(task);
    Outcome o;
    double time = 0.0;
    bool authors = false;
    int used = 0;
    for (int k = 0; k < tries; ++k) {  // a failed try is retried with other draws, up to `tries`
      o = planOnce(setup, key.method, b, kSeed + 1000u * static_cast<unsigned>(key.start) + static_cast<unsigned>(k));
      time += o.planning_time;
      authors = authors || o.authors;
      ++used;
      if (o.status == vkc::PlanStatus::Success) break;
    }
    const bool ok = o.status == vkc::PlanStatus::Success;
    if (key.start == 0) {  // an empty trajectory (an early failure) leaves no file
      const auto path = firstStartCsv(opt.output, task.name, key.method);
      std::filesystem::remove(path);
      if (o.trajectory.cols() == static_cast<Eigen::Index>(o.joint_names.size()))
        vkc::writeTrajectoryCsv(path.string(), o.joint_names, o.trajectory);
    }
    // a try that ended before any trajectory (0 columns) has no efforts
    const bool columns = o.trajectory.cols() == static_cast<Eigen::Index>(o.roles.size());
    const vkc::PlanMetrics m =
        vkc::computeMetrics(o.trajectory, columns ? o.roles : std::vector<vkc::JointRole>{}, ok, time);
    // the base travel of each stage: the reach's rows, then the act's from the reach's last waypoint (its first)
    double reach_base = 0.0, act_base = 0.0;
    Eigen::Vector3d reach_end = Eigen::Vector3d::Constant(std::nan(""));  // the base (x, y, yaw) at the grasp
    const auto base = std::find(o.roles.begin(), o.roles.end(), vkc::JointRole::Base) - o.roles.begin();
    if (columns && base + 1 < static_cast<std::ptrdiff_t>(o.roles.size()) && o.reach_rows >= 1 &&
        o.reach_rows <= o.trajectory.rows()) {
      const Eigen::Index x = base, n = o.trajectory.rows(), r = o.reach_rows;
      reach_base = vkc::baseEffort(o.trajectory.topRows(r), static_cast<int>(x), static_cast<int>(x + 1));
      act_base = vkc::baseEffort(o.trajectory.bottomRows(n - r + 1), static_cast<int>(x), static_cast<int>(x + 1));
      if (x + 2 < static_cast<Eigen::Index>(o.roles.size()) &&
          o.roles[static_cast<std::size_t>(x + 2)] == vkc::JointRole::Base)
        reach_end = o.trajectory.row(r - 1).segment<3>(x).transpose();
    }
    if (!opt.quiet && !ok) std::printf("    %s failed: %s\n", key.method.c_str(), firstLine(o.reason).c_str());
    const auto f = vkc::trialField;
    return std::vector<std::string>{f(start.x()), f(start.y()), f(start.z()), ok ? "1" : "0", authors ? "1" : "0",
                                    vkc::toString(o.status), f(m.base_effort), f(m.arm_effort), f(time),
                                    std::to_string(used), firstLine(o.reason), o.checks, f(reach_base), f(act_base),
                                    ok ? f(reach_end.x()) : "", ok ? f(reach_end.y()) : "", ok ? f(reach_end.z()) : ""};
  });
  if (vkc::shardRunDone(opt)) return 0;

  // The summary: every shard's rows, the table beside the paper's numbers, the summary CSV and the pictures.
  const vkc::TrialTable table = vkc::readTrials(opt.output, "ivc", columns);
  const std::vector<vkc::TrialSummary> sum =
      vkc::summarizeTrials(table, "success",
                           {"base_effort", "arm_effort", "reach_base_effort", "act_base_effort", "reach_end_x",
                            "reach_end_y", "reach_end_yaw"},
                           {"planning_time", "authors_success"});
  const std::map<std::pair<std::string, std::string>, std::string> paper = {
      {{"open_door", "B1"}, "48 %"},
      {{"open_door", "B2"}, "higher than B1"},
      {{"open_door", "VKC"}, "significantly higher, lower efforts, longer time"},
      {{"open_drawer", "B1"}, "74 %"},
      {{"open_drawer", "B2"}, "higher than B1"},
      {{"open_drawer", "VKC"}, "significantly higher, lower efforts, longer time"}};
  const std::string md = vkc::trialsMarkdown(sum,
                                             {{"base effort (m)", "base_effort"},
                                              {"arm effort (rad)", "arm_effort"},
                                              {"time (s)", "planning_time"},
                                              {"authors' test (waypoints free, abs(θ-θ*) < 0.1)", "authors_success", true}},
                                             paper);
  std::printf("\n%s\n(success: validated; efforts: mean ± sd over the successes; time: mean ± sd over all trials, "
              "all tries; authors' test: the fraction passing the authors' own success test, which checks collisions at the waypoints only and no velocity or acceleration limits; %zu trials)\n",
              md.c_str(), table.rows.size());
  // the base effort split by stage: where a method's base travel comes from (the reach to the grasp, the act)
  const std::string stages =
      vkc::trialsMarkdown(sum,
                          {{"reach base effort (m)", "reach_base_effort"},
                           {"act base effort (m)", "act_base_effort"},
                           {"base x at the grasp (m)", "reach_end_x"},
                           {"base y at the grasp (m)", "reach_end_y"},
                           {"base yaw at the grasp (rad)", "reach_end_yaw"}},
                          {});
  std::printf("\nbase effort by stage, and where the reach leaves the base (mean ± sd over the successes):\n%s",
              stages.c_str());
  std::ofstream(opt.output / "ivc.md")
      << md << "\nBase effort by stage, and where the reach leaves the base (mean ± sd over the successes):\n\n"
      << stages;
  vkc::writeTrialSummaryCsv(opt.output / "ivc_summary.csv", sum,
                            {"base_effort", "arm_effort", "planning_time", "authors_success", "reach_base_effort",
                             "act_base_effort"});

  for (const Task& t : tasks)
    if (!t.starts.empty())
      drawFirstStart(t, taskBaseline(t), methods, table, opt.output);
  std::printf("wrote %s: ivc.csv (one row per trial), ivc_summary.csv, ivc.md, open_{door,drawer}_paths.svg and the "
              "first start's trajectories (*_start0.csv)\n",
              opt.output.string().c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "tutorial_06: %s\n", e.what());
  return 2;
}
