// Bad input to the planner (issue #16, D8 and D9): every malformed option or problem item gives
// PlanStatus::InvalidProblem naming it, and every option set returns within the time limit.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "mini_vkc.hpp"
#include "vkc/planning/baselines.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/planner.hpp"
#include "vkc/planning/tasks.hpp"

using namespace vkc;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// A pose goal for the mini VKC's hand (reachable).
PoseGoalSpec handGoal() {
  PoseGoalSpec g;
  g.link = "hand";
  g.pose = Eigen::Isometry3d(Eigen::Translation3d(1.2, 0.8, 0.45));
  g.weights << 1, 1, 1, 0, 0, 0;
  g.tolerance = 2e-3;
  return g;
}

PlannerOptions fastOptions() {
  PlannerOptions o;
  o.steps = 10;
  o.init = InitMethod::Stationary;
  return o;
}

// plan() on the edited mini problem and options; the status must be `expected` and the reason name `item`.
void expectStatus(const std::function<void(PlanningProblem&, PlannerOptions&)>& edit, PlanStatus expected,
                  const std::string& item) {
  PlanningProblem p = testing::miniJointGoalProblem();
  PlannerOptions o = fastOptions();
  edit(p, o);
  const PlanResult r = plan(p, o);
  CAPTURE(item, toString(r.status), r.reason);
  CHECK(r.status == expected);
  CHECK(r.reason.find(item) != std::string::npos);
}

void expectInvalid(const std::function<void(PlanningProblem&, PlannerOptions&)>& edit, const std::string& item) {
  expectStatus(edit, PlanStatus::InvalidProblem, item);
}

}  // namespace

TEST_CASE("bad input: the mini problem plans as is (the edits below are what breaks it)", "[planning][bad_input]") {
  const PlanResult r = plan(testing::miniJointGoalProblem(), fastOptions());
  CAPTURE(r.reason);
  CHECK(r.status == PlanStatus::Success);
}

TEST_CASE("bad input D8: a model without movable joints is InvalidProblem, not an assertion", "[planning][bad_input]") {
  PlanningProblem p;
  p.model = Model();  // one link "world", nq = 0
  p.start = Eigen::VectorXd(0);
  PoseGoalSpec g;
  g.link = "world";
  p.pose_goals.push_back(g);
  const PlanResult r = plan(p);
  CAPTURE(r.reason);
  CHECK(r.status == PlanStatus::InvalidProblem);
  CHECK(r.reason.find("nq = 0") != std::string::npos);
}

TEST_CASE("bad input D9: pose goals", "[planning][bad_input]") {
  auto withGoal = [](const std::function<void(PoseGoalSpec&)>& edit) {
    return [edit](PlanningProblem& p, PlannerOptions& o) {
      p.joint_goals.clear();
      p.pose_goals.push_back(handGoal());
      edit(p.pose_goals.back());
      o.init = InitMethod::Interpolated;
    };
  };
  SECTION("NaN translation") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.pose(0, 3) = kNaN; }), "pose_goals[0].pose"); }
  SECTION("infinite translation") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.pose(1, 3) = kInf; }), "pose_goals[0].pose"); }
  SECTION("rotation times 3 (not orthonormal)") {
    expectInvalid(withGoal([](PoseGoalSpec& g) { g.pose.linear() *= 3.0; }), "pose_goals[0].pose");
  }
  SECTION("reflection") {
    expectInvalid(withGoal([](PoseGoalSpec& g) { g.pose.linear() = Eigen::Vector3d(1, 1, -1).asDiagonal(); }),
                  "pose_goals[0].pose");
  }
  SECTION("negative weights") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.weights *= -1; }), "pose_goals[0].weights"); }
  SECTION("NaN weight") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.weights[2] = kNaN; }), "pose_goals[0].weights"); }
  SECTION("all weights zero") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.weights.setZero(); }), "pose_goals[0].weights"); }
  SECTION("negative tolerance") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.tolerance = -1; }), "pose_goals[0].tolerance"); }
  SECTION("infinite tolerance") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.tolerance = kInf; }), "pose_goals[0].tolerance"); }
  SECTION("unknown link") { expectInvalid(withGoal([](PoseGoalSpec& g) { g.link = "nowhere"; }), "nowhere"); }
}

TEST_CASE("bad input D9: joint goals", "[planning][bad_input]") {
  SECTION("NaN value") { expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.joint_goals[0].value = kNaN; }, "joint_goals[0].value"); }
  SECTION("negative tolerance") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.joint_goals[0].tolerance = -0.1; }, "joint_goals[0].tolerance");
  }
  SECTION("infinite tolerance does not bypass the limit check") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.joint_goals[0] = {"shoulder", 50.0, kInf}; },
                  "joint_goals[0].tolerance");
  }
  SECTION("conflicting goals on one joint are reported as such, not as a collision") {
    expectInvalid([](PlanningProblem& p, PlannerOptions& o) {
      p.joint_goals.push_back({"shoulder", -1.0, 0.05});
      o.init = InitMethod::Interpolated;
    }, "conflicting goals for joint 'shoulder'");
  }
  SECTION("overlapping goals on one joint are fine") {
    PlanningProblem p = testing::miniJointGoalProblem();
    p.joint_goals.push_back({"shoulder", 1.02, 0.05});
    const PlanResult r = plan(p, fastOptions());
    CAPTURE(r.reason);
    CHECK(r.status == PlanStatus::Success);
  }
  SECTION("no goal") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.joint_goals.clear(); }, "no goal");
  }
}

TEST_CASE("bad input D9: start and closed chains", "[planning][bad_input]") {
  SECTION("NaN start") { expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.start[1] = kNaN; }, "start"); }
  SECTION("start of the wrong size") { expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.start.resize(3); }, "start"); }
  SECTION("NaN closed-chain pose (it used to pass the start check: NaN > tol is false)") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T(0, 3) = kNaN;
      p.closed_chains.push_back({"frame", T});
    }, "closed_chains[0].pose");
  }
  SECTION("non-orthonormal closed-chain pose") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear()(0, 1) = 0.1;
      p.closed_chains.push_back({"frame", T});
    }, "closed_chains[0].pose");
  }
  SECTION("unknown closed-chain link") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) { p.closed_chains.push_back({"nothing", {}}); }, "nothing");
  }
  SECTION("NaN obstacle pose") {
    expectInvalid([](PlanningProblem& p, PlannerOptions&) {
      StaticObstacle ob{"box", Eigen::Isometry3d::Identity(), {Geometry{Shape::box(0.1, 0.1, 0.1), {}, "box"}}};
      ob.pose.translation() << 5, kNaN, 0;
      p.obstacles.push_back(ob);
    }, "obstacles[0].pose");
  }
}

TEST_CASE("bad input D9: planner options are checked up front, by name", "[planning][bad_input]") {
  using Edit = std::function<void(PlannerOptions&)>;
  const std::vector<std::pair<std::string, Edit>> cases{
      {"options.velocity_limit", [](PlannerOptions& o) { o.velocity_limit = kNaN; }},
      {"options.acceleration_limit", [](PlannerOptions& o) { o.acceleration_limit = 0; }},
      {"options.time_limit", [](PlannerOptions& o) { o.time_limit = kNaN; }},
      {"options.time_limit", [](PlannerOptions& o) { o.time_limit = -1; }},
      {"options.safety_distance", [](PlannerOptions& o) { o.safety_distance = -1; }},
      {"options.collision_buffer", [](PlannerOptions& o) { o.collision_buffer = kInf; }},
      {"options.collision_resolution", [](PlannerOptions& o) { o.collision_resolution = 0; }},
      {"options.collision_max_substeps", [](PlannerOptions& o) { o.collision_max_substeps = 1 << 30; }},
      {"options.collision_max_substeps", [](PlannerOptions& o) { o.collision_max_substeps = 0; }},
      {"options.steps", [](PlannerOptions& o) { o.steps = 2; }},
      {"options.steps", [](PlannerOptions& o) { o.steps = 1 << 30; }},
      {"options.init", [](PlannerOptions& o) { o.init = static_cast<InitMethod>(7); }},
      {"options.velocity_weight", [](PlannerOptions& o) { o.velocity_weight = -1; }},
      {"options.base_velocity_weight", [](PlannerOptions& o) { o.base_velocity_weight = kNaN; }},
      {"options.acceleration_weight", [](PlannerOptions& o) { o.acceleration_weight = kInf; }},
      {"options.collision_penalty", [](PlannerOptions& o) { o.collision_penalty = 0; }},
      {"options.closed_chain_penalty", [](PlannerOptions& o) { o.closed_chain_penalty = kNaN; }},
      {"options.joint_goal_penalty", [](PlannerOptions& o) { o.joint_goal_penalty = -5; }},
      {"options.pose_goal_penalty", [](PlannerOptions& o) { o.pose_goal_penalty = kInf; }},
      {"options.goal_attraction_weight", [](PlannerOptions& o) { o.goal_attraction_weight = kNaN; }},
      {"options.pose_goal_tolerance_fraction", [](PlannerOptions& o) { o.pose_goal_tolerance_fraction = 2; }},
      {"options.closed_chain_tolerance_fraction", [](PlannerOptions& o) { o.closed_chain_tolerance_fraction = 0; }},
      {"options.start_penetration_tolerance", [](PlannerOptions& o) { o.start_penetration_tolerance = -1; }},
      {"options.closed_chain_start_tolerance", [](PlannerOptions& o) { o.closed_chain_start_tolerance = kNaN; }},
      {"options.attempts", [](PlannerOptions& o) { o.attempts = 0; }},
      {"options.sco.qp.alpha", [](PlannerOptions& o) { o.sco.qp.alpha = 5; }},
      {"options.sco.max_iter", [](PlannerOptions& o) { o.sco.max_iter = 0; }},
      {"options.sco.trust_shrink_ratio", [](PlannerOptions& o) { o.sco.trust_shrink_ratio = kNaN; }},
      {"options.ik.arm_noise", [](PlannerOptions& o) { o.ik.arm_noise = -1; }},
      {"options.ik.max_attempts", [](PlannerOptions& o) { o.ik.max_attempts = 0; }},
      {"options.ik.tolerance", [](PlannerOptions& o) { o.ik.tolerance = kNaN; }},
      {"options.grid.resolution", [](PlannerOptions& o) { o.grid.resolution = 1e-9; }},
      {"options.grid.z_max", [](PlannerOptions& o) { o.grid.z_max = -1; }},
      {"options.validation.collision_step", [](PlannerOptions& o) { o.validation.collision_step = 1e-12; }},
      {"options.validation.closed_chain_tolerance", [](PlannerOptions& o) { o.validation.closed_chain_tolerance = -1; }},
  };
  for (const auto& c : cases) {
    const auto& edit = c.second;  // a named reference: C++17 lambdas cannot capture structured bindings
    CAPTURE(c.first);
    expectInvalid([&edit](PlanningProblem&, PlannerOptions& o) { edit(o); }, c.first);
  }
  CHECK(validatePlannerOptions(PlannerOptions{}).empty());
}

TEST_CASE("bad input D9: the door reach with the options that used to succeed", "[planning][bad_input][door]") {
  // plan_bad_goals_accepted.cpp: these gave Success (sco.qp.alpha = 5: the QP setup failed and the unoptimized
  // initialization was accepted)
  const Scene s = doorRoomScene();
  const TaskSetup setup = setupTask(s, "open_door", sceneTask(s, "open_door").start.nominal);
  REQUIRE(setup.ok);
  auto run = [&](const std::function<void(PlanningProblem&, PlannerOptions&)>& edit) {
    PlanningProblem p = reachProblem(setup);
    PlannerOptions o;
    edit(p, o);
    return plan(p, o);
  };
  struct Case {
    std::string item;
    std::function<void(PlanningProblem&, PlannerOptions&)> edit;
  };
  const std::vector<Case> cases{
      {"options.sco.qp.alpha", [](PlanningProblem&, PlannerOptions& o) { o.sco.qp.alpha = 5; }},
      {"options.ik.arm_noise", [](PlanningProblem&, PlannerOptions& o) { o.ik.arm_noise = -1; o.ik.try_unperturbed_seed = false; }},
      {"pose_goals[0].pose", [](PlanningProblem& p, PlannerOptions&) { p.pose_goals[0].pose.linear() *= 3.0; }},
      {"pose_goals[0].weights", [](PlanningProblem& p, PlannerOptions&) { p.pose_goals[0].weights *= -1; }},
  };
  for (const Case& c : cases) {
    const PlanResult r = run(c.edit);
    CAPTURE(c.item, toString(r.status), r.reason);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find(c.item) != std::string::npos);
  }
  // and the tasks layer propagates InvalidProblem without retrying
  PlannerOptions bad;
  bad.sco.qp.alpha = 5;
  const TaskPlanResult t = planTask(setup, bad);
  CHECK(t.status == PlanStatus::InvalidProblem);
  CHECK(t.reason.find("options.sco.qp.alpha") != std::string::npos);
  BaselineOptions bb;
  bb.ik.arm_noise = -1;
  const BaselineTaskResult b = planTaskBaseline(setup, BaselineMethod::B2, bb);
  CHECK(b.status == PlanStatus::InvalidProblem);
  CHECK(b.reason.find("options.ik.arm_noise") != std::string::npos);
}

TEST_CASE("bad input D9: plan() returns within its time limit whatever the options", "[planning][bad_input][time]") {
  // Options that would run for minutes: a huge T, a tiny collision resolution with the largest substep count. The
  // limit is 0.05 s, the bound generous: this is a hang test, not a speed test. (The pose goal at T = 10000 plans
  // in about 0.23 s on a quiet machine since exact_model_stop 0.05, so a limit of 0.3 s no longer stopped it.)
  struct Case {
    const char* what;
    InitMethod init;
    int steps;
    std::function<void(PlanningProblem&)> edit;
  };
  const std::vector<Case> cases{
      {"huge T, closed chain (projection, optimizer)", InitMethod::Stationary, 10000,
       [](PlanningProblem& p) {
         p.joint_goals = {{"hinge", 0.8, 0.05}};
         Data d(p.model);
         forwardKinematics(p.model, d, p.start);
         p.closed_chains.push_back({"frame", d.link_poses[p.model.linkIndex("frame")]});
       }},
      {"huge T, pose goal (IK, optimizer)", InitMethod::Interpolated, 10000,
       [](PlanningProblem& p) {
         p.joint_goals.clear();
         p.pose_goals.push_back(handGoal());
       }},
      {"the base grazing a wall (collision sampling)", InitMethod::Stationary, 1000,
       [](PlanningProblem& p) {
         p.joint_goals = {{"base_x", 1.0, 0.05}};  // the base sphere (r 0.3) passes 3 cm from the wall
         p.obstacles.push_back({"wall", Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.38, 0.1)),
                                {Geometry{Shape::box(2.0, 0.1, 0.1), Eigen::Isometry3d::Identity(), "wall"}}});
       }},
  };
  for (const Case& c : cases) {
    PlanningProblem p = testing::miniJointGoalProblem();
    c.edit(p);
    PlannerOptions o;
    o.init = c.init;
    o.steps = c.steps;
    o.collision_resolution = 1e-12;
    o.collision_max_substeps = kMaxCollisionSubsteps;
    o.time_limit = 0.05;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult r = plan(p, o);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CAPTURE(c.what, toString(r.status), r.reason, took);
    CHECK(took < 3.0);
    CHECK(r.status == PlanStatus::TimeLimit);
    CHECK(r.reason.find("time limit") != std::string::npos);
  }
}

TEST_CASE("bad input D9: planTask and the baselines keep their time limit", "[planning][bad_input][time][door]") {
  const Scene s = doorRoomScene();
  const TaskSetup setup = setupTask(s, "open_door", sceneTask(s, "open_door").start.nominal);
  REQUIRE(setup.ok);
  {
    PlannerOptions o;
    o.steps = 5000;
    o.collision_resolution = 1e-12;
    o.collision_max_substeps = kMaxCollisionSubsteps;
    o.time_limit = 0.05;
    const auto t0 = std::chrono::steady_clock::now();
    const TaskPlanResult r = planTask(setup, o, 5);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CAPTURE(toString(r.status), r.reason, took);
    CHECK(took < 3.0);
    CHECK(r.status == PlanStatus::TimeLimit);
  }
  {
    const Scene drawer = drawerRoomScene();
    const TaskSetup drawer_setup = setupTask(drawer, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
    REQUIRE(drawer_setup.ok);
    BaselineOptions o;  // 10000 waypoints of arm IK and a 0.1 mm validation step take far longer than 0.05 s
    o.steps = kMaxPlanSteps;
    o.validation.collision_step = 1e-4;
    o.time_limit = 0.05;
    const auto t0 = std::chrono::steady_clock::now();
    const BaselineTaskResult r = planTaskBaseline(drawer_setup, BaselineMethod::B2, o);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CAPTURE(toString(r.status), r.reason, took);
    CHECK(took < 3.0);
    CHECK(r.status == PlanStatus::TimeLimit);
  }
}

TEST_CASE("bad input: a goal configuration in collision is reported as such, not as the start",
          "[planning][bad_input]") {
  PlanningProblem p = testing::miniJointGoalProblem();
  p.joint_goals = {{"base_x", 1.0, 0.05}};  // the base sphere (r 0.3) would end inside the pillar
  p.obstacles.push_back({"pillar", Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.1)),
                         {Geometry{Shape::box(0.2, 0.2, 0.2), Eigen::Isometry3d::Identity(), "pillar"}}});
  PlannerOptions o = fastOptions();
  o.init = InitMethod::Interpolated;
  const PlanResult r = plan(p, o);
  CAPTURE(toString(r.status), r.reason);
  CHECK(r.status == PlanStatus::GoalUnreachable);
  CHECK(r.reason.find("goal configuration") != std::string::npos);
  CHECK(r.reason.find("pillar") != std::string::npos);
}

TEST_CASE("bad input: computeMetrics of a try without a trajectory is zero effort; a role count mismatch throws",
          "[planning][bad_input]") {
  const std::vector<JointRole> roles{JointRole::Base, JointRole::Base, JointRole::Base, JointRole::Arm};
  const PlanMetrics none = computeMetrics(Eigen::MatrixXd(), roles, false, 0.25);
  CHECK_FALSE(none.success);
  CHECK(none.planning_time == 0.25);
  CHECK(none.base_effort == 0.0);
  CHECK(none.arm_effort == 0.0);
  CHECK(none.max_lateral_slip == 0.0);
  Eigen::MatrixXd traj = Eigen::MatrixXd::Zero(2, 4);
  traj(1, 0) = 0.3;  // base x, y: 0.5 m of travel
  traj(1, 1) = 0.4;
  traj(1, 3) = -0.2;  // the arm joint: 0.2 rad
  const PlanMetrics m = computeMetrics(traj, roles, true, 1.0);
  CHECK(m.base_effort == Approx(0.5));
  CHECK(m.arm_effort == Approx(0.2));
  CHECK_THROWS_AS(computeMetrics(traj, std::vector<JointRole>(3, JointRole::Arm), true, 1.0), InvalidArgument);
}
