// The planner on the small programmatic VKC: success with each initialization, and the failure statuses.
#include <catch2/catch.hpp>

#include "mini_vkc.hpp"
#include "untimed_options.hpp"
#include "vkc/planning/planner.hpp"
#include "vkc/planning/task_plan.hpp"

#include <algorithm>
#include <random>
#include <set>
#include <tuple>

using namespace vkc;

namespace {

PlanningProblem miniProblem() {
  PlanningProblem p;
  p.model = testing::miniVkc();
  p.start = Eigen::VectorXd::Zero(p.model.nq());
  p.start[p.model.qIndex("elbow")] = 0.5;
  p.start[p.model.qIndex("hinge")] = 0.1;
  Data d(p.model);
  forwardKinematics(p.model, d, p.start);
  p.closed_chains.push_back({"frame", d.link_poses[p.model.linkIndex("frame")]});
  p.joint_goals.push_back({"hinge", 0.8, 0.05});
  return p;
}

// The mini VKC without its closed chain and joint goal, with a position-only goal of the hand at (1.2, 0.8, 0.45):
// the base and the arm are redundant, so many configurations meet it.
PlanningProblem miniHandPositionProblem() {
  PlanningProblem p = miniProblem();
  p.closed_chains.clear();
  p.joint_goals.clear();
  PoseGoalSpec g;
  g.link = "hand";
  g.pose = Eigen::Isometry3d(Eigen::Translation3d(1.2, 0.8, 0.45));
  g.weights << 1, 1, 1, 0, 0, 0;
  g.tolerance = 2e-3;
  p.pose_goals.push_back(g);
  return p;
}

}  // namespace

TEST_CASE("planner: mini VKC joint goal succeeds with every initialization", "[planning][planner]") {
  PlanningProblem p = miniProblem();
  p.closed_chains.clear();  // the closed chain is exercised on the Husky+UR5e door and drawer (test_tasks.cpp)
  p.joint_goals = {{"shoulder", 1.0, 0.05}};
  for (InitMethod init : {InitMethod::Stationary, InitMethod::Interpolated, InitMethod::AStar}) {
    PlannerOptions o;
    o.init = init;
    o.steps = 15;
    const PlanResult r = plan(p, o);
    CAPTURE(toString(init), r.reason, toString(r.sco.status));
    REQUIRE(r.status == PlanStatus::Success);
    CHECK(r.validation.valid);
    const int h = p.model.qIndex("shoulder");
    CHECK(std::abs(r.trajectory(o.steps - 1, h) - 1.0) <= 0.05 + 1e-6);
    CHECK((r.trajectory.row(0).transpose() - p.start).norm() == Approx(0.0).margin(1e-9));
    for (int t = 0; t + 1 < o.steps; ++t)
      CHECK((r.trajectory.row(t + 1) - r.trajectory.row(t)).cwiseAbs().maxCoeff() <= o.velocity_limit + 1e-4);
  }
}

TEST_CASE("planner: bad inputs give statuses naming the problem, never exceptions", "[planning][planner]") {
  PlannerOptions o;
  o.steps = 10;
  o.init = InitMethod::Stationary;
  {
    PlanningProblem p = miniProblem();
    p.joint_goals = {{"no_such_joint", 1.0, 0.05}};
    const PlanResult r = plan(p, o);
    CHECK(r.status == PlanStatus::GoalJointNotInChain);
    CHECK(r.reason.find("no_such_joint") != std::string::npos);
  }
  {
    PlanningProblem p = miniProblem();
    p.start[p.model.qIndex("elbow")] = 2.9;  // limit 2.5
    const PlanResult r = plan(p, o);
    CHECK(r.status == PlanStatus::StartOutsideLimits);
    CHECK(r.reason.find("elbow") != std::string::npos);
  }
  {
    PlanningProblem p = miniProblem();
    p.joint_goals = {{"hinge", 2.5, 0.05}};  // limit 1.6
    const PlanResult r = plan(p, o);
    CHECK(r.status == PlanStatus::GoalUnreachable);
    CHECK(r.reason.find("hinge") != std::string::npos);
  }
  {
    PlanningProblem p = miniProblem();
    p.start = Eigen::VectorXd::Zero(3);
    CHECK(plan(p, o).status == PlanStatus::InvalidProblem);
  }
  {
    PlannerOptions bad = o;
    bad.collision_tolerance_fraction = -0.1;
    const PlanResult r = plan(miniProblem(), bad);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find("collision_tolerance_fraction") != std::string::npos);
  }
  {
    PlanningProblem p = miniProblem();
    p.closed_chains[0].pose.translation().x() += 0.3;
    CHECK(plan(p, o).status == PlanStatus::StartViolatesClosedChain);
  }
  {
    PlanningProblem p = miniProblem();
    Data d(p.model);
    forwardKinematics(p.model, d, p.start);
    p.obstacles.push_back({"pillar", d.link_poses[p.model.linkIndex("base")],
                           {Geometry{Shape::box(0.2, 0.2, 0.2), Eigen::Isometry3d::Identity(), "pillar"}}});
    const PlanResult r = plan(p, o);
    CHECK(r.status == PlanStatus::StartInCollision);
    CHECK(r.reason.find("pillar") != std::string::npos);
  }
}

TEST_CASE("planner: the goal attraction picks the IK goal configuration among those meeting a pose goal",
          "[planning][planner]") {
  // A position-only goal for the hand leaves the base and the arm redundant; without the attraction the
  // smoothness cost of Eq. (1) keeps the last waypoint near the start, with it the last waypoint moves to the IK
  // goal configuration the initialization aimed at (the one checked collision-free).
  PlanningProblem p = miniHandPositionProblem();
  double off[2];
  for (int k = 0; k < 2; ++k) {
    PlannerOptions o;
    o.init = InitMethod::Interpolated;
    o.steps = 15;
    o.goal_attraction_weight = k == 0 ? 0.0 : 5.0;
    // the converged optima are compared: the interpolated init already meets the goal and is within 3 % of the
    // optimal merit, where the default feasible-point stop would keep it
    o.sco.feasible_improve_frac = 0.0;
    const PlanResult r = plan(p, o);
    CAPTURE(k, r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    REQUIRE(r.goal_configuration.size() == p.model.nq());
    Data d(p.model);
    forwardKinematics(p.model, d, r.trajectory.row(o.steps - 1).transpose());
    const Eigen::Vector3d goal = p.pose_goals[0].pose.translation();
    CHECK((d.link_poses[p.model.linkIndex("hand")].translation() - goal).norm() < 2e-3 * 1.8);
    off[k] = (r.trajectory.row(o.steps - 1).transpose() - r.goal_configuration).norm();
  }
  CAPTURE(off[0], off[1]);
  CHECK(off[1] < 0.5 * off[0]);
}

TEST_CASE("planner: identical inputs give bit-identical plans, across runs and thread counts", "[planning][planner]") {
  // Determinism (issue #20): the planner has no hidden state (IK seeds are fixed, caches are per call), so two
  // runs on the same problem, in the same process, give the same trajectory to the last bit, with the same SCO
  // iterations; and the threads only share out the collision sampling's runs (PlannerOptions::collision_chunks),
  // whose contacts are gathered in run order, so 2 or 3 threads give that trajectory too. The problem takes the
  // goal IK, the A* init and a box near the base (collision sampling and contact linearization from the first
  // waypoint on). Without time limits, so that the outcome cannot depend on the machine's speed.
  PlanningProblem p = miniProblem();
  p.closed_chains.clear();  // the mini door's hinge goal has no IK solution; the shoulder's has
  p.joint_goals = {{"shoulder", 1.0, 0.05}};
  PlannerOptions o = testing::untimedOptions();
  o.steps = 12;
  o.collision_chunks = 3;
  Data d(p.model);
  forwardKinematics(p.model, d, p.start);
  // a box 4 cm behind the base's sphere (radius 0.3): contacts within d_safe + buffer = 5 cm from the start on
  Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
  box.translation() = d.link_poses[p.model.linkIndex("base")].translation() + Eigen::Vector3d(-0.44, 0.0, 0.0);
  p.obstacles.push_back({"box", box, {Geometry{Shape::box(0.2, 0.2, 0.2), Eigen::Isometry3d::Identity(), "box"}}});
  CollisionScene scene = makeCollisionScene(p);
  scene.update(p.model, d);
  REQUIRE_FALSE(scene.contacts(o.safety_distance + o.collision_buffer).empty());  // collision rows from the start
  const int threads[4] = {1, 1, 2, 3};
  PlanResult r[4];
  for (int k = 0; k < 4; ++k) {
    o.threads = threads[k];
    r[k] = plan(p, o);
  }
  CAPTURE(r[0].reason);
  REQUIRE(r[0].status == PlanStatus::Success);
  REQUIRE(r[0].goal_configuration.size() == p.model.nq());
  for (int k = 1; k < 4; ++k) {
    CAPTURE(k, threads[k]);
    REQUIRE(r[k].status == PlanStatus::Success);
    CHECK(r[0].sco.iterations == r[k].sco.iterations);
    CHECK(r[0].sco.qp_solves == r[k].sco.qp_solves);
    REQUIRE(r[0].trajectory.rows() == r[k].trajectory.rows());
    REQUIRE(r[0].trajectory.cols() == r[k].trajectory.cols());
    CHECK((r[0].trajectory.array() == r[k].trajectory.array()).all());
    CHECK((r[0].goal_configuration.array() == r[k].goal_configuration.array()).all());
    CHECK(r[0].sco.merit == r[k].sco.merit);
    // the validation's collision check shares its segments among the threads too: the same verdict
    CHECK(r[k].validation.valid);
    CHECK(r[0].validation.reason == r[k].validation.reason);
  }
  // the optimizer moved the plan away from its initialization (a test of a no-op would pass trivially)
  CHECK((r[0].trajectory - r[0].initial_trajectory).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("planner: a thread count or a chunk count below 1 is refused, naming the option", "[planning][planner]") {
  for (int bad : {0, -1, kMaxPlanThreads + 1}) {
    PlannerOptions o;
    o.threads = bad;
    const PlanResult r = plan(miniProblem(), o);
    CAPTURE(bad, r.reason);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find("options.threads") != std::string::npos);
  }
  PlannerOptions o;
  o.collision_chunks = 0;
  const PlanResult r = plan(miniProblem(), o);
  CHECK(r.status == PlanStatus::InvalidProblem);
  CHECK(r.reason.find("options.collision_chunks") != std::string::npos);
}

TEST_CASE("scene contacts in runs: the same contacts for 1, 2 and 3 threads, every close pair reported",
          "[planning][planner][contacts]") {
  // SceneContactSource with 4 runs of segments (the planner's collision_chunks): each run starts with a scene
  // query at its first waypoint, so the contacts are a function of the runs alone; the threads that sweep them
  // (each over its own scene copy) must not change a bit. And each run keeps the sampling guarantee: a pair that
  // comes closer than threshold - resolution / 2 on a segment (dense oracle, 200 states per segment) is reported
  // for that segment.
  const Model m = testing::miniVkc();
  CollisionScene scene(m);
  auto at = [](double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); };
  scene.addObstacle("wall", Shape::box(0.1, 3.0, 1.5), at(1.3, 0.0, 0.5));
  scene.addObstacle("ball", Shape::sphere(0.1), at(-0.5, -0.7, 0.45));
  const double rho = 0.02, threshold = 0.05;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  using SegmentPair = std::tuple<int, int, int>;  // step, link_a, link_b (-1: an obstacle)
  int reported_runs = 0;
  for (int trial = 0; trial < 6; ++trial) {
    // the base to the wall, away and back (base_x 0.95 -> 0.35 -> 0.95; the wall's face at x = 1.25), the other
    // joints on a random walk: contacts in the first and the last runs
    Eigen::MatrixXd traj(13, m.nq());
    Eigen::VectorXd q = testing::randomConfiguration(m, rng);
    const int bx = m.qIndex("base_x");
    for (int t = 0; t < traj.rows(); ++t) {
      q[bx] = 0.35 + 0.1 * std::abs(t - 6);
      traj.row(t) = q.transpose();
      for (int i = 0; i < m.nq(); ++i)
        q[i] = std::clamp(q[i] + 0.15 * u(rng), std::max(m.lowerLimits()[i], -1.2), std::min(m.upperLimits()[i], 1.2));
    }
    std::vector<TrajectoryContact> out[3];
    for (int k = 0; k < 3; ++k)
      out[k] = SceneContactSource(scene, rho, 1000, nullptr, kContactLookahead, 4, k + 1)(m, traj, threshold);
    for (int k = 1; k < 3; ++k) {
      REQUIRE(out[k].size() == out[0].size());
      for (std::size_t i = 0; i < out[0].size(); ++i) {
        const TrajectoryContact &a = out[0][i], &b = out[k][i];
        CHECK((a.step == b.step && a.fraction == b.fraction && a.link_a == b.link_a && a.link_b == b.link_b &&
               a.distance == b.distance && a.point_a == b.point_a && a.point_b == b.point_b && a.normal == b.normal));
      }
    }
    std::set<SegmentPair> reported;
    std::vector<int> steps;
    for (const TrajectoryContact& c : out[0]) {
      reported.insert({c.step, c.link_a, c.link_b});
      steps.push_back(c.step);
    }
    reported_runs += !steps.empty() && *std::min_element(steps.begin(), steps.end()) < 3 &&
                     *std::max_element(steps.begin(), steps.end()) >= 9;
    CollisionScene oracle = scene;
    Data d(m);
    for (int t = 0; t + 1 < traj.rows(); ++t)
      for (int s = 0; s <= 200; ++s) {
        const double a = s / 200.0;
        forwardKinematics(m, d, (1 - a) * traj.row(t).transpose() + a * traj.row(t + 1).transpose());
        oracle.update(m, d);
        for (const Contact& c : oracle.contacts(threshold - 0.5 * rho - 1e-9)) {
          // reported for this segment (a link-obstacle pair by its link), or (at a waypoint) for the next one
          const bool here = reported.count({t, c.link_a, c.link_b}) ||
                            (s == 200 && reported.count({t + 1, c.link_a, c.link_b}));
          CAPTURE(trial, t, a, c.name_a, c.name_b, c.distance);
          CHECK(here);
        }
      }
  }
  CHECK(reported_runs >= 4);  // contacts in the first and the last runs: the gathering in run order is tested
}

TEST_CASE("sequence validation: a stage's own validation is reused only for its own rows and tolerances, and a bad "
          "join is still caught",
          "[planning][planner]") {
  const Scene scene = drawerRoomScene();
  const PlannerOptions options = testing::untimedOptions();
  const SequenceSetup setup = setupSequence(scene, sceneTask(scene, "open_drawer").start.nominal);
  REQUIRE(setup.ok);
  const SequenceResult r = planSequence(setup, sceneTaskActions(scene, "open_drawer"), options);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  std::vector<const StageResult*> stages;
  for (const ActionResult& a : r.actions)
    for (const StageResult& s : a.stages)
      if (s.first_row >= 0) stages.push_back(&s);
  const std::size_t n = stages.size();
  REQUIRE(n >= 2);
  REQUIRE(r.joins.size() == n - 1);
  auto all = [](const std::vector<bool>& b, bool value) {
    return std::all_of(b.begin(), b.end(), [value](bool x) { return x == value; });
  };
  // the sequence's own validation reused every stage's report
  const SequenceValidation v = validateSequence(r, options);
  CHECK(v.valid);
  CHECK(v.reused.size() == n);
  CHECK(all(v.reused, true));
  // other tolerances: every stage checked again, with the same verdict and the same dense collision check
  PlannerOptions other = options;
  other.validation.goal_tolerance_slack *= 2.0;
  const SequenceValidation w = validateSequence(r, other);
  CHECK(w.valid);
  REQUIRE(w.reused.size() == n);
  CHECK(all(w.reused, false));
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(w.stages[k].valid);
    CHECK(w.stages[k].checked_states == v.stages[k].checked_states);
    CHECK(w.stages[k].checked_states == stages[k]->plan.validation.checked_states);
  }
  // one bit of one row inside the last stage changed (not a join): that stage alone is checked again
  SequenceResult nudged = r;
  const int mid = (stages.back()->first_row + stages.back()->last_row) / 2;
  REQUIRE(mid > stages.back()->first_row);
  nudged.trajectory(mid, 0) = std::nextafter(nudged.trajectory(mid, 0), 1e9);
  const SequenceValidation m = validateSequence(nudged, options);
  REQUIRE(m.reused.size() == n);
  CHECK(m.valid);
  CHECK_FALSE(m.reused.back());
  CHECK(std::count(m.reused.begin(), m.reused.end(), true) == static_cast<long>(n) - 1);
  // a bad join with every stage's rows untouched (all reused): the first stage's own last waypoint 1 cm off the
  // shared row
  SequenceResult gap = r;
  for (ActionResult& a : gap.actions)
    for (StageResult& st : a.stages)
      if (st.first_row >= 0 && st.last_row == r.joins[0]) st.plan.model_trajectory.bottomRows(1).array() += 0.01;
  const SequenceValidation g = validateSequence(gap, options);
  CHECK(all(g.reused, true));
  CHECK_FALSE(g.valid);
  CHECK(g.max_join_gap == Approx(0.01));
  CHECK(g.reason.find("do not join") != std::string::npos);
  // a step into the first join above the velocity limit: the two stages that share it checked again, the join caught
  SequenceResult jump = r;
  jump.trajectory.row(r.joins[0]).array() += 0.6;
  const SequenceValidation j = validateSequence(jump, options);
  REQUIRE(j.reused.size() == n);
  CHECK_FALSE((j.reused[0] || j.reused[1]));
  CHECK_FALSE(j.valid);
  CHECK(j.reason.find("above the velocity limit") != std::string::npos);
}

TEST_CASE("planner: a long reach's goal and contacts start penalized above its smoothness tension",
          "[planning][planner]") {
  // detail::smoothnessTension(): the largest 2 ||W_vel (q_{t+1} - q_t)|| over the steps (base x, y weighted 40)
  PlanningProblem p = miniProblem();
  p.closed_chains.clear();
  p.joint_goals.clear();
  p.base_joints = {"base_x", "base_y", "base_yaw"};
  PlannerOptions o;
  o.steps = 15;
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(3, p.model.nq());
  X(1, p.model.qIndex("base_x")) = 0.3, X(1, p.model.qIndex("base_y")) = 0.4;  // 0.5 m at weight 40: 40
  X(2, p.model.qIndex("base_x")) = 0.3, X(2, p.model.qIndex("shoulder")) = 0.5;  // 0.5 rad at weight 5: 5
  CHECK(detail::smoothnessTension(p, o, X) == Approx(2.0 * 40.0 * 0.5));
  CHECK(detail::smoothnessTension(p, o, X.topRows(1)) == 0.0);
  // the hand 4 m ahead (x only): the initial steps of 0.29 m pull with a tension of 23 > the authors' 10; without
  // the factor the first penalty pass shortens the base path and leaves the goal metres behind, with it the goal
  // holds through that pass and the plan validates
  Data d(p.model);
  forwardKinematics(p.model, d, p.start);
  PoseGoalSpec g;
  g.link = "hand";
  g.pose = Eigen::Isometry3d(Eigen::Translation3d(d.link_poses[p.model.linkIndex("hand")].translation() +
                                                  Eigen::Vector3d(4.0, 0.0, 0.0)));
  g.weights << 1, 1, 1, 0, 0, 0;
  g.tolerance = 2e-3;
  p.pose_goals.push_back(g);
  double first_pass[2];
  for (int k = 0; k < 2; ++k) {
    o.motion_penalty_factor = k == 0 ? 0.0 : 4.0;
    o.init = InitMethod::Interpolated;
    o.goal_attraction_weight = 0.0;
    const PlanResult r = plan(p, o);
    CAPTURE(k, r.reason);
    REQUIRE(r.initial_trajectory.rows() == o.steps);
    CHECK(detail::smoothnessTension(p, o, r.initial_trajectory) > 20.0);
    first_pass[k] = 0.0;  // the largest violation at an accepted step of the first penalty pass
    for (const ScoIterationRecord& h : r.sco.history)
      if (h.penalty_iteration == 0 && h.accepted) first_pass[k] = std::max(first_pass[k], h.worst_violation);
    if (k == 1) CHECK(r.status == PlanStatus::Success);
  }
  CAPTURE(first_pass[0], first_pass[1]);
  CHECK(first_pass[0] > 0.5);
  CHECK(first_pass[1] < 0.05);
  o.motion_penalty_factor = -1.0;
  CHECK(validatePlannerOptions(o).find("options.motion_penalty_factor") != std::string::npos);
}

TEST_CASE("planner: the start check accepts the closed-chain error that the optimizer leaves at a waypoint",
          "[planning][planner]") {
  PlannerOptions o;
  o.steps = 10;
  o.init = InitMethod::Stationary;
  // the default start tolerance is the optimizer's closed-chain tolerance, so a converged plan's waypoint is a start
  CHECK(o.closed_chain_start_tolerance ==
        Approx(o.closed_chain_tolerance_fraction * o.validation.closed_chain_tolerance));
  PlanningProblem p = miniProblem();
  p.closed_chains[0].pose.translation().x() += 0.002;  // 2 mm off: within the optimizer's 2.5 mm
  const PlanResult near = plan(p, o);
  CAPTURE(near.reason);
  CHECK(near.status != PlanStatus::StartViolatesClosedChain);
  p.closed_chains[0].pose.translation().x() += 0.001;  // 3 mm off
  const PlanResult far = plan(p, o);
  CHECK(far.status == PlanStatus::StartViolatesClosedChain);
  CHECK(far.reason.find("'frame'") != std::string::npos);
}

TEST_CASE("goal search: the fallback seed source is called only when the drawn seeds fall short, and once",
          "[planning][planner]") {
  PlanningProblem p = miniHandPositionProblem();  // a position goal of the hand: many solutions
  CollisionScene scene = makeCollisionScene(p);
  int calls = 0;
  Eigen::VectorXd given = p.start;
  GoalIkOptions o;
  o.fallback_seed_source = [&]() {
    ++calls;
    return std::vector<Eigen::VectorXd>{given};
  };
  // the drawn seeds give the one solution kept: the source is never called
  o.keep_solutions = 1;
  const GoalConfigurationResult enough = goalConfiguration(p, scene, o);
  REQUIRE(enough.found);
  CHECK(calls == 0);
  // more solutions asked for than the attempts give: called once, and its seed (a solution found above) is solved,
  // one IK attempt more than the same search without the source
  given = enough.q;
  o.keep_solutions = 1000;
  GoalIkOptions without = o;
  without.fallback_seed_source = nullptr;
  const GoalConfigurationResult drawn_only = goalConfiguration(p, scene, without);
  const GoalConfigurationResult short_of = goalConfiguration(p, scene, o);
  CHECK(short_of.found);
  CHECK(calls == 1);
  CHECK(short_of.attempts == drawn_only.attempts + 1);
  // a retry (no unperturbed seed) tries no caller seeds: not called
  o.try_unperturbed_seed = false;
  CHECK(goalConfiguration(p, scene, o).found);
  CHECK(calls == 1);
}
