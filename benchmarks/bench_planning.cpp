// Planning time of the VKC planner on the Sec. IV-C door and drawer tasks (Husky+UR5e), over seeded starts drawn
// uniformly from each task's start region, its growth with T (15, 30, 60), and its growth with the number of
// obstacles (door room plus 0, 8, 32 or 128 clutter boxes placed where they block nothing: behind the start region
// and beyond the door's swing). Every plan is validated independently; the counters report the validated success
// rate, the median time per task (both stages, every try), the median of each stage's plan() call and the mean
// time split per task. The six household tasks of Sec. IV-D run as action sequences (planSequence() of
// sceneTaskActions(), validated by validateSequence()): success over seeded starts and the median time per task.
// BM_ReplanDoor replays both stages of the door task at 20 Hz with replan() (issue #20), the base pushed and a cart
// beside the path moving; BM_PlanThreads compares the door and drawer tasks planned with 1 and 2 threads (PlannerOptions::threads).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/planning/latch.hpp"
#include "vkc/planning/replan.hpp"
#include "vkc/planning/task_plan.hpp"
#include "vkc/planning/tasks.hpp"

namespace {

constexpr int kStarts = 10;  // seeded starts per benchmark run

// `count` boxes 0.3 x 0.3 x 0.8 m on a seeded random spot in x in [0.3, 2.0] (behind the door room's start region,
// x >= 2.5) or x in [7.8, 9.7] (beyond the door's swing and the base's path through the doorway), y in [-4.7, 4.7].
std::vector<vkc::StaticObstacle> clutter(int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> side(0.0, 1.0), ux(0.0, 1.0), uy(-4.7, 4.7);
  std::vector<vkc::StaticObstacle> out;
  for (int k = 0; k < count; ++k) {
    const double x = side(rng) < 0.5 ? 0.3 + 1.7 * ux(rng) : 7.8 + 1.9 * ux(rng);
    vkc::StaticObstacle o;
    o.name = "clutter_" + std::to_string(k);
    o.pose = Eigen::Isometry3d(Eigen::Translation3d(x, uy(rng), 0.4));
    o.geometries = {vkc::Geometry{vkc::Shape::box(0.3, 0.3, 0.8), Eigen::Isometry3d::Identity(), o.name}};
    out.push_back(o);
  }
  return out;
}

void runTask(benchmark::State& state, const vkc::Scene& scene, const std::string& task, int clutter_count = 0) {
  vkc::PlannerOptions options;
  options.steps = static_cast<int>(state.range(0));
  const std::vector<Eigen::Vector3d> starts = vkc::sampleStarts(scene, task, kStarts, 42);
  std::vector<vkc::TaskSetup> setups;
  const std::vector<vkc::StaticObstacle> extra = clutter(clutter_count);
  for (const auto& s : starts) {
    setups.push_back(vkc::setupTask(scene, task, s));
    setups.back().obstacles.insert(setups.back().obstacles.end(), extra.begin(), extra.end());
  }
  std::vector<double> times, reach_times, act_times;  // per task (both stages) and per plan() call
  int success = 0;
  vkc::PlanTiming sum;
  for (auto _ : state) {
    for (const auto& setup : setups) {
      const vkc::TaskPlanResult r = vkc::planTask(setup, options);
      times.push_back(r.planning_time);
      reach_times.push_back(r.reach.timing.total);
      act_times.push_back(r.act.timing.total);
      success += r.status == vkc::PlanStatus::Success;
      for (const vkc::PlanResult* p : {&r.reach, &r.act}) {
        sum.ik += p->timing.ik;
        sum.astar += p->timing.astar;
        sum.kinematics += p->timing.kinematics;
        sum.collision += p->timing.collision;
        sum.qp += p->timing.qp;
        sum.validation += p->timing.validation;
        sum.total += p->timing.total;
      }
    }
  }
  for (auto* v : {&times, &reach_times, &act_times}) std::sort(v->begin(), v->end());
  auto median = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v[v.size() / 2]; };
  const double n = static_cast<double>(times.size());
  state.counters["starts"] = n;
  state.counters["obstacles"] = setups.empty() ? 0.0 : static_cast<double>(setups.front().obstacles.size());
  state.counters["success_rate"] = success / n;
  state.counters["median_s"] = median(times);
  state.counters["reach_median_s"] = median(reach_times);  // one plan() call each (the last try's)
  state.counters["act_median_s"] = median(act_times);
  double total = 0.0;
  for (double t : times) total += t;
  state.counters["mean_s"] = times.empty() ? 0.0 : total / n;
  state.counters["ik_s"] = sum.ik / n;
  state.counters["astar_s"] = sum.astar / n;
  state.counters["kin_s"] = sum.kinematics / n;
  state.counters["coll_s"] = sum.collision / n;
  state.counters["qp_s"] = sum.qp / n;
  state.counters["valid_s"] = sum.validation / n;
}

void BM_PlanDoor(benchmark::State& state) { runTask(state, vkc::doorRoomScene(), "open_door"); }
void BM_PlanDrawer(benchmark::State& state) { runTask(state, vkc::drawerRoomScene(), "open_drawer"); }
void BM_PlanDoorClutter(benchmark::State& state) {
  runTask(state, vkc::doorRoomScene(), "open_door", static_cast<int>(state.range(1)));
}

// One Sec. IV-D household task (index into householdScene().tasks) as an action sequence from kStarts seeded
// starts: validated success rate, median and mean time per task (every action, every try). Each task is planned with
// tutorial 08's safety distance: 0.005 m for the narrow door (its doorway leaves the base 0-4 mm at the default
// 0.01 m, and most pass-throughs then miss by a fraction of a millimetre and are planned again), the default else.
void BM_Household(benchmark::State& state) {
  const vkc::Scene scene = vkc::householdScene();
  const vkc::SceneTask& task = scene.tasks.at(static_cast<std::size_t>(state.range(0)));
  state.SetLabel(task.name);
  const std::vector<Eigen::Vector3d> starts = vkc::sampleStarts(scene, task.name, kStarts, 42);
  const std::vector<vkc::Action> actions = vkc::sceneTaskActions(scene, task.name);
  vkc::PlannerOptions options;
  if (task.name == "open_narrow_door") options.safety_distance = 0.005;  // as tutorial 08 plans it
  std::vector<vkc::SequenceSetup> setups;
  for (const Eigen::Vector3d& s : starts) setups.push_back(vkc::setupSequence(scene, s));
  double success = 0.0, total = 0.0;
  std::vector<double> times;
  for (auto _ : state) {
    success = 0.0;
    total = 0.0;
    times.clear();
    for (const vkc::SequenceSetup& setup : setups) {
      const vkc::SequenceResult r = vkc::planSequence(setup, actions, options);
      success += r.status == vkc::PlanStatus::Success;
      times.push_back(r.planning_time);
      total += r.planning_time;
    }
  }
  const double n = std::max<std::size_t>(1, setups.size());
  state.counters["starts"] = static_cast<double>(setups.size());
  state.counters["success_rate"] = success / n;
  std::sort(times.begin(), times.end());
  state.counters["median_s"] = times.empty() ? 0.0 : times[times.size() / 2];
  state.counters["mean_s"] = total / n;
}

// Door or drawer (Sec. IV-C) with the base model of the second argument (0: Holonomic, 1: DifferentialDrive,
// issue #19) from the first argument's number of seeded starts (seed 42): validated success rate, median and mean
// time per task, the largest lateral slip of a step over the successes (m) and the mean base and arm efforts.
void runBaseModel(benchmark::State& state, const vkc::Scene& scene, const std::string& task) {
  vkc::PlannerOptions options;
  options.base.model = state.range(1) == 0 ? vkc::BaseModel::Holonomic : vkc::BaseModel::DifferentialDrive;
  state.SetLabel(vkc::toString(options.base.model));
  const std::vector<Eigen::Vector3d> starts =
      vkc::sampleStarts(scene, task, static_cast<int>(state.range(0)), 42);
  std::vector<vkc::TaskSetup> setups;
  for (const auto& s : starts) setups.push_back(vkc::setupTask(scene, task, s));
  std::vector<double> times;
  double success = 0.0, max_slip = 0.0, base_effort = 0.0, arm_effort = 0.0;
  for (auto _ : state) {
    times.clear();
    success = max_slip = base_effort = arm_effort = 0.0;
    for (const auto& setup : setups) {
      const vkc::TaskPlanResult r = vkc::planTask(setup, options);
      times.push_back(r.planning_time);
      if (r.status != vkc::PlanStatus::Success) continue;
      const vkc::PlanMetrics m = vkc::computeMetrics(r.trajectory, r.roles, true, r.planning_time);
      success += 1.0;
      max_slip = std::max(max_slip, m.max_lateral_slip);
      base_effort += m.base_effort;
      arm_effort += m.arm_effort;
    }
  }
  std::sort(times.begin(), times.end());
  double total = 0.0;
  for (double t : times) total += t;
  const double n = std::max<std::size_t>(1, times.size());
  state.counters["starts"] = static_cast<double>(times.size());
  state.counters["success_rate"] = success / n;
  state.counters["median_s"] = times.empty() ? 0.0 : times[times.size() / 2];
  state.counters["mean_s"] = total / n;
  state.counters["max_slip_m"] = max_slip;
  state.counters["base_effort_m"] = base_effort / std::max(1.0, success);
  state.counters["arm_effort_rad"] = arm_effort / std::max(1.0, success);
}

void BM_PlanDoorBaseModel(benchmark::State& state) { runBaseModel(state, vkc::doorRoomScene(), "open_door"); }
void BM_PlanDrawerBaseModel(benchmark::State& state) { runBaseModel(state, vkc::drawerRoomScene(), "open_drawer"); }

// One Sec. IV-D household task (index) as an action sequence with a differential-drive base from kStarts seeded
// starts: validated success rate (validateSequence() and every step's lateral slip within 1 mm), median time, the
// largest lateral slip of a step over the successes (m).
void BM_HouseholdDiffDrive(benchmark::State& state) {
  const vkc::Scene scene = vkc::householdScene();
  const vkc::SceneTask& task = scene.tasks.at(static_cast<std::size_t>(state.range(0)));
  state.SetLabel(task.name);
  vkc::PlannerOptions options;
  options.base.model = vkc::BaseModel::DifferentialDrive;
  const std::vector<Eigen::Vector3d> starts = vkc::sampleStarts(scene, task.name, kStarts, 42);
  const std::vector<vkc::Action> actions = vkc::sceneTaskActions(scene, task.name);
  std::vector<vkc::SequenceSetup> setups;
  for (const Eigen::Vector3d& s : starts) setups.push_back(vkc::setupSequence(scene, s));
  double success = 0.0, max_slip = 0.0;
  std::vector<double> times;
  for (auto _ : state) {
    success = max_slip = 0.0;
    times.clear();
    for (const vkc::SequenceSetup& setup : setups) {
      const vkc::SequenceResult r = vkc::planSequence(setup, actions, options);
      times.push_back(r.planning_time);
      if (r.status != vkc::PlanStatus::Success) continue;
      const double slip = vkc::computeMetrics(r.trajectory, r.roles, true, r.planning_time).max_lateral_slip;
      max_slip = std::max(max_slip, slip);
      success += slip <= 1e-3 ? 1.0 : 0.0;
    }
  }
  const double n = std::max<std::size_t>(1, setups.size());
  state.counters["starts"] = static_cast<double>(setups.size());
  state.counters["success_rate"] = success / n;
  std::sort(times.begin(), times.end());
  state.counters["median_s"] = times.empty() ? 0.0 : times[times.size() / 2];
  state.counters["max_slip_m"] = max_slip;
}

// A 0.4 x 0.4 x 0.9 m cart `side` m to the right of a stage's base path, at its middle waypoint (BM_ReplanDoor).
vkc::StaticObstacle cartBeside(const vkc::PlanningProblem& p, const Eigen::MatrixXd& traj, double side) {
  const int ix = p.model.qIndex(p.base_joints[0]), iy = p.model.qIndex(p.base_joints[1]);
  const int T = static_cast<int>(traj.rows()), k = T / 2;
  Eigen::Vector2d d(traj(std::min(k + 1, T - 1), ix) - traj(std::max(k - 1, 0), ix),
                    traj(std::min(k + 1, T - 1), iy) - traj(std::max(k - 1, 0), iy));
  d = d.norm() < 1e-6 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(d.normalized());
  const Eigen::Vector2d c = Eigen::Vector2d(traj(k, ix), traj(k, iy)) + side * Eigen::Vector2d(d.y(), -d.x());
  vkc::StaticObstacle o;
  o.name = "cart";
  o.pose = Eigen::Isometry3d(Eigen::Translation3d(c.x(), c.y(), 0.45));
  o.geometries = {vkc::Geometry{vkc::Shape::box(0.4, 0.4, 0.9), Eigen::Isometry3d::Identity(), o.name}};
  return o;
}

// What one stage's replay measured (BM_ReplanDoor).
struct ReplayStats {
  std::vector<double> wall, cpu, push;
  double cycles = 0.0, success = 0.0, start_in_collision = 0.0, qps = 0.0;
  double checksum = 0.0;  // sum of every successful replan's trajectory (equal sums: the same plans)
};

double threadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One stage of BM_ReplanDoor: for every cycle k = 1 .. T - 2 the robot has executed one more waypoint, its base is
// pushed by up to `push` m and the cart moved to within move/2 of its first place (so by up to `move` m between
// cycles), and replan() re-optimizes the previous plan shifted by one waypoint. On the act's closed chain the arm
// and the door comply with the push (IK with the base and the lever held, the hinge too while latched), so that the
// start holds Eq. (2); a push they cannot take up within 0.25 rad of any joint is halved (up to 3 times, then none).
void replayStage(const vkc::PlanningProblem& problem0, vkc::PlanResult prev, const vkc::PlannerOptions& options,
                 double push, double move, std::mt19937& rng, ReplayStats& st) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  vkc::PlanningProblem problem = problem0;
  const vkc::Model& m = problem.model;
  const vkc::StaticObstacle cart0 = cartBeside(problem, prev.trajectory, 1.0);
  const int ix = m.qIndex(problem.base_joints[0]), iy = m.qIndex(problem.base_joints[1]);
  const bool closed = !problem.closed_chains.empty();
  vkc::Data data(m);
  vkc::ReplanOptions ro;
  ro.shift_steps = 1;
  ro.qp_ordering_memory = std::make_shared<vkc::QpOrderingMemory>();  // one per replanning loop
  for (int k = 1; k + 1 < options.steps; ++k) {
    const Eigen::VectorXd planned = prev.trajectory.row(1).transpose();
    Eigen::VectorXd start = planned;
    const double a = 2.0 * M_PI * u(rng);
    double r = push * std::sqrt(u(rng));
    for (int halving = 0; halving < 4; ++halving, r *= 0.5) {
      Eigen::VectorXd q = planned;
      q[ix] += r * std::cos(a);
      q[iy] += r * std::sin(a);
      if (!closed || r == 0.0) {
        start = q;
        break;
      }
      vkc::IkOptions ik;
      ik.mask.assign(static_cast<std::size_t>(m.nq()), true);
      for (const std::string& j : problem.base_joints) ik.mask[static_cast<std::size_t>(m.qIndex(j))] = false;
      for (const vkc::JointLatch& l : problem.latches) {
        ik.mask[static_cast<std::size_t>(m.qIndex(l.key_joint))] = false;  // the hand keeps the lever where it is
        if (vkc::latchBranches(l, q[m.qIndex(l.latched_joint)], q[m.qIndex(l.key_joint)]).key > 0.0)
          ik.mask[static_cast<std::size_t>(m.qIndex(l.latched_joint))] = false;
      }
      ik.max_restarts = 0;
      const vkc::ClosedChainSpec& cc = problem.closed_chains.front();
      const vkc::IkResult res = vkc::solveIk(m, data, m.linkIndex(cc.link), cc.pose, q, ik);
      if (res.status == vkc::IkStatus::Converged && (res.q - q).cwiseAbs().maxCoeff() <= 0.25) {
        start = res.q;
        break;
      }
    }
    st.push.push_back(std::hypot(start[ix] - planned[ix], start[iy] - planned[iy]));
    vkc::StaticObstacle cart = cart0;
    const double rc = 0.5 * move * std::sqrt(u(rng)), ac = 2.0 * M_PI * u(rng);
    cart.pose.translation() += Eigen::Vector3d(rc * std::cos(ac), rc * std::sin(ac), 0.0);
    const double c0 = threadCpuSeconds();
    const vkc::PlanResult next = vkc::replan(problem, prev, start, {cart}, options, ro);
    st.cpu.push_back(threadCpuSeconds() - c0);
    st.wall.push_back(next.timing.total);
    st.cycles += 1.0;
    st.qps += next.sco.qp_solves;
    if (next.status == vkc::PlanStatus::StartInCollision) st.start_in_collision += 1.0;
    if (next.status != vkc::PlanStatus::Success) continue;
    st.success += 1.0;
    st.checksum += next.trajectory.sum();
    prev = next;
    for (vkc::StaticObstacle& o : problem.obstacles)
      if (o.name == "cart") o = cart;
    if (std::none_of(problem.obstacles.begin(), problem.obstacles.end(),
                     [](const vkc::StaticObstacle& o) { return o.name == "cart"; }))
      problem.obstacles.push_back(cart);
  }
}

// The whole door task (Sec. IV-C: reach, then the act on the closed chain) replayed as model-predictive control at
// 20 Hz (issue #20): from each of kStarts seeded starts, planTask() once; then each stage is replayed with
// replayStage(): the base pushed by up to the first argument in cm per cycle, and a cart 1 m beside the stage's
// path (it appears at the first replan) moved by up to the second argument in cm between cycles. Counters per stage
// (reach_, act_): validated success among the cycles whose start is collision-free (a push into the door or the
// cart is not a tracking error a robot can have) and over all cycles, the median and 95th percentile of the wall
// and thread-CPU time per replan, QPs per replan, the median push applied, and a checksum (the sum of the
// successful replans' trajectories: equal sums, the same plans).
void BM_ReplanDoor(benchmark::State& state) {
  const vkc::Scene scene = vkc::doorRoomScene();
  const double push = 0.01 * static_cast<double>(state.range(0)), move = 0.01 * static_cast<double>(state.range(1));
  const vkc::PlannerOptions options;
  std::vector<vkc::TaskSetup> setups;
  for (const Eigen::Vector3d& s : vkc::sampleStarts(scene, "open_door", kStarts, 42))
    setups.push_back(vkc::setupTask(scene, "open_door", s));
  ReplayStats reach, act;
  double cold_ok = 0.0;
  for (auto _ : state) {
    reach = act = ReplayStats{};
    cold_ok = 0.0;
    std::mt19937 rng(11);
    for (const vkc::TaskSetup& setup : setups) {
      const vkc::TaskPlanResult cold = vkc::planTask(setup, options);
      if (cold.status != vkc::PlanStatus::Success) continue;
      cold_ok += 1.0;
      replayStage(vkc::reachProblem(setup), cold.reach, options, push, move, rng, reach);
      replayStage(vkc::actProblem(setup, cold.grasped), cold.act, options, push, move, rng, act);
    }
  }
  auto quantile = [](std::vector<double> v, double f) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))];
  };
  state.counters["cold_tasks_validated"] = cold_ok;
  for (const auto& [name, st] : {std::pair<std::string, const ReplayStats&>{"reach_", reach}, {"act_", act}}) {
    const double n = std::max(1.0, st.cycles), free = std::max(1.0, st.cycles - st.start_in_collision);
    state.counters[name + "cycles"] = st.cycles;
    state.counters[name + "success_free_start"] = st.success / free;
    state.counters[name + "success_all"] = st.success / n;
    state.counters[name + "median_ms"] = 1e3 * quantile(st.wall, 0.5);
    state.counters[name + "p95_ms"] = 1e3 * quantile(st.wall, 0.95);
    state.counters[name + "cpu_median_ms"] = 1e3 * quantile(st.cpu, 0.5);
    state.counters[name + "cpu_p95_ms"] = 1e3 * quantile(st.cpu, 0.95);
    state.counters[name + "qps"] = st.qps / n;
    state.counters[name + "push_median_mm"] = 1e3 * quantile(st.push, 0.5);
    state.counters[name + "checksum"] = st.checksum;
  }
}

// PlannerOptions::threads (issue #20) on the door (first argument 0) or the drawer (1), Sec. IV-C, from 20 seeded
// starts: each task is planned with 1 thread and with the second argument's thread count, alternately (so that a
// change of the machine's load hits both alike). Counters: the median wall time per task of each, the median of
// the paired ratios (N threads / 1 thread), the validated success rate, and the share of tasks whose trajectories
// are bit-identical between the two (must be 1).
void BM_PlanThreads(benchmark::State& state) {
  const bool door = state.range(0) == 0;
  const vkc::Scene scene = door ? vkc::doorRoomScene() : vkc::drawerRoomScene();
  const std::string task = door ? "open_door" : "open_drawer";
  vkc::PlannerOptions one, many;
  many.threads = static_cast<int>(state.range(1));
  one.collision_chunks = many.collision_chunks = many.threads;  // the same plan: it depends on the runs only
  std::vector<vkc::TaskSetup> setups;
  for (const Eigen::Vector3d& s : vkc::sampleStarts(scene, task, 20, 42))
    setups.push_back(vkc::setupTask(scene, task, s));
  std::vector<double> t1, tn, ratio;
  double success = 0.0, identical = 0.0;
  for (auto _ : state) {
    for (const vkc::TaskSetup& setup : setups) {
      const vkc::TaskPlanResult a = vkc::planTask(setup, one);
      const vkc::TaskPlanResult b = vkc::planTask(setup, many);
      t1.push_back(a.planning_time);
      tn.push_back(b.planning_time);
      ratio.push_back(b.planning_time / a.planning_time);
      success += b.status == vkc::PlanStatus::Success;
      identical += a.trajectory.rows() == b.trajectory.rows() && a.trajectory.cols() == b.trajectory.cols() &&
                   (a.trajectory.array() == b.trajectory.array()).all();
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  const double n = std::max<double>(1.0, static_cast<double>(t1.size()));
  state.counters["median_1_thread_s"] = median(t1);
  state.counters["median_n_threads_s"] = median(tn);
  state.counters["median_ratio"] = median(ratio);
  state.counters["success_rate"] = success / n;
  state.counters["identical"] = identical / n;
}

}  // namespace

BENCHMARK(BM_PlanThreads)->Args({0, 2})->Args({1, 2})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ReplanDoor)->Args({5, 10})->Args({0, 0})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_Household)->DenseRange(0, 5)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_PlanDoor)->Arg(30)->Arg(15)->Arg(60)->Arg(120)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_PlanDrawer)->Arg(30)->Arg(15)->Arg(60)->Arg(120)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_PlanDoorClutter)
    ->Args({30, 0})
    ->Args({30, 8})
    ->Args({30, 32})
    ->Args({30, 128})
    ->Args({30, 200})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(BM_PlanDoorBaseModel)->Args({50, 0})->Args({50, 1})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_PlanDrawerBaseModel)->Args({50, 0})->Args({50, 1})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_HouseholdDiffDrive)->DenseRange(0, 5)->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
