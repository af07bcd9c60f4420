// Multi-step tasks as action sequences on one VKC (task_plan.hpp): the bookkeeping of attach / detach between
// actions, continuity at the joins, placed objects staying put, malformed and failing sequences reported with the
// action's name, the door as grasp + operate against planTask(), and the stick study of Sec. IV-B as pick + use.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <set>

#include "untimed_options.hpp"
#include "vkc/planning/task_plan.hpp"

using namespace vkc;

namespace {


// Tutorial 07's tool goal: the stick's tip on the cube's -y face, 3 cm above its centre, the stick level and
// pointing at the cube (+y), its roll free.
ToolGoal stickOnCube() {
  ToolGoal g;
  g.T_target_tip.translation() = Eigen::Vector3d(0.0, -0.05, 0.03);
  g.weights << 1, 1, 1, 1, 0, 1;
  return g;
}

// The stick study from the nominal start of arena scenario 1, planned once for the tests that inspect it.
const SequenceResult& stickRun() {
  static const SequenceResult r = [] {
    const Scene scene = arenaScene(1);
    return planSequence(setupSequence(scene, scene.start.nominal), {pick("stick"), use("stick", "target_cube",
                                                                                         stickOnCube())},
                        testing::untimedOptions());
  }();
  return r;
}

bool hasPair(const PlanningProblem& p, const std::string& a, const std::string& b) {
  return std::any_of(p.allowed_pairs.begin(), p.allowed_pairs.end(), [&](const auto& pr) {
    return (pr.first == a && pr.second == b) || (pr.first == b && pr.second == a);
  });
}

std::set<std::string> names(const Model& m) {
  const std::vector<std::string> n = m.qNames();
  return {n.begin(), n.end()};
}

}  // namespace

TEST_CASE("actions: attach then detach keeps the joint names, nq, the values and the object's world pose",
          "[planning][actions]") {
  const Scene scene = doorRoomScene();
  const SequenceSetup setup = setupSequence(scene, Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  const VkcState& s0 = setup.scene.state;
  const std::string ee = setup.scene.robot.ee_link;
  const VkcState s1 = attach(s0, ee, "door", "door_handle");  // at the current poses: nothing moves
  const VkcState s2 = detach(s1, "door");
  for (const VkcState* s : {&s1, &s2}) {
    CHECK(s->model.nq() == s0.model.nq());
    CHECK(names(s->model) == names(s0.model));
    for (const std::string& j : s0.model.qNames()) CHECK(s->jointValue(j) == s0.jointValue(j));
    for (const std::string& l : s0.object("door").links)
      CHECK(s->linkPose(l).isApprox(s0.linkPose(l), 1e-12));
  }
  CHECK(s1.object("door").attached);
  CHECK(s1.object("door").closed_chain);
  CHECK_FALSE(s2.object("door").attached);
  CHECK(s2.object("door").parent_link == s0.world_link);
  CHECK(s2.object("door").T_parent_root.isApprox(s0.object("door").T_parent_root, 1e-12));
}

TEST_CASE("actions: a malformed sequence names the action and the object, nothing is planned",
          "[planning][actions]") {
  const Scene arena = arenaScene(1);
  const SequenceSetup setup = setupSequence(arena, arena.start.nominal);
  REQUIRE(setup.ok);
  Placement somewhere;
  somewhere.pose.translation() = Eigen::Vector3d(9.0, 5.0, 0.65);
  struct Case {
    std::vector<Action> actions;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {{pick("cup")}, "action 1 (pick 'cup'): no object named 'cup'"},
      {{pick("stick"), place("cup", somewhere)}, "action 2 (place 'cup'): no object named 'cup'"},
      {{place("stick", somewhere)}, "action 1 (place 'stick'): 'stick' is not held"},
      {{pick("stick"), place("stick", somewhere), place("stick", somewhere)},
       "action 3 (place 'stick'): 'stick' is not held"},
      {{pick("small_table")}, "action 1 (pick 'small_table'): 'small_table' is anchored"},
      {{pick("stick"), pick("target_cube")}, "action 2 (pick 'target_cube'): the hand already holds 'stick'"},
      {{use("stick", "target_cube", stickOnCube())},
       "action 1 (use 'stick' on 'target_cube'): tool 'stick' is not held"},
      {{pick("target_cube"), use("target_cube", "stick", stickOnCube())}, "'target_cube' has no tip link"},
      {{operate("stick", "x", 1.0)}, "action 1 (operate 'stick' (x = 1)): 'stick' is a free object"},
  };
  for (const Case& c : cases) {
    const SequenceResult r = planSequence(setup, c.actions);
    CAPTURE(r.reason);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find(c.reason) != std::string::npos);
    CHECK(r.actions.empty());
    CHECK(r.trajectory.rows() == 0);
  }
  const SequenceSetup door = setupSequence(doorRoomScene(), Eigen::Vector3d(3.5, 0.0, 0.0));
  const SequenceResult r1 = planSequence(door, {pick("door")});
  CHECK(r1.reason.find("action 1 (pick 'door'): 'door' is anchored") != std::string::npos);
  const SequenceResult r2 = planSequence(door, {operate("door", "hinge", 1.0)});
  CHECK(r2.reason.find("'door' has no movable joint named 'hinge'") != std::string::npos);
  CHECK(checkSequence(door, {operate("door", "door_hinge", 1.0)}).empty());
}

TEST_CASE("actions: the stick study of Sec. IV-B as pick + use validates from the nominal start",
          "[planning][actions]") {
  const SequenceResult& r = stickRun();
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  REQUIRE(r.actions.size() == 2);
  REQUIRE(r.actions[0].stages.size() == 2);
  CHECK(r.actions[0].stages[0].name == "reach");
  CHECK(r.actions[0].stages[1].name == "lift");
  REQUIRE(r.actions[1].stages.size() == 1);
  CHECK(r.actions[1].stages[0].name == "use");
  CHECK(r.validation.valid);
  // the stick-table contact is allowed while the stick is picked (reach, lift) and checked again afterwards
  CHECK(hasPair(r.actions[0].stages[0].problem, "stick", "small_table"));
  CHECK(hasPair(r.actions[0].stages[1].problem, "stick", "small_table"));
  CHECK_FALSE(hasPair(r.actions[1].stages[0].problem, "stick", "small_table"));
  // only the tip (the stick's box) may touch the target
  CHECK(hasPair(r.actions[1].stages[0].problem, "stick", "target_cube"));
  CHECK_FALSE(hasPair(r.actions[1].stages[0].problem, "left_finger_link", "target_cube"));
  // the pick lifted the stick straight up by 0.1 m and attached it; the use put the tip on the cube's face
  const VkcState& picked = r.actions[0].end_state;
  CHECK(picked.object("stick").attached);
  const Eigen::Vector3d rest = r.actions[0].stages[0].start.linkPose("stick").translation();
  CHECK((picked.linkPose("stick").translation() - rest - Eigen::Vector3d(0, 0, 0.1)).norm() < 1.5e-2);
  const Eigen::Vector3d tip = r.final_state.linkPose("stick_tip").translation();
  CHECK((tip - (r.final_state.linkPose("target_cube").translation() + Eigen::Vector3d(0, -0.05, 0.03))).norm() <
        2e-2);
  // Sec. IV-C metrics: per action, and for the whole task (the base travels about 7 m there and back again)
  CHECK(r.metrics.success);
  CHECK(r.metrics.base_effort == Approx(r.actions[0].metrics.base_effort + r.actions[1].metrics.base_effort));
  CHECK(r.metrics.arm_effort == Approx(r.actions[0].metrics.arm_effort + r.actions[1].metrics.arm_effort));
  CHECK(r.actions[0].metrics.base_effort > 5.0);
  CHECK(r.actions[1].metrics.base_effort > 5.0);
}

// [slow]: 10 s under the sanitizers (the nominal-start stick study above runs there); the Release pass runs it.
TEST_CASE("actions: the stick study validates in the cluttered scenarios 2 and 3 (A* through the gap)",
          "[planning][actions][slow]") {
  for (int scenario : {2, 3}) {
    const Scene scene = arenaScene(scenario);
    const SequenceResult r = planSequence(setupSequence(scene, scene.start.nominal),
                                          {pick("stick"), use("stick", "target_cube", stickOnCube())},
                                          testing::untimedOptions());
    CAPTURE(scenario, r.reason);
    CHECK(r.status == PlanStatus::Success);
    CHECK(r.validation.valid);
    CHECK(r.validation.stages.size() == 3);
    CHECK(r.trajectory.rows() == 3 * 30 - 2);
  }
}

TEST_CASE("actions: the joined trajectory is continuous at the joins, in the scene's own joint names",
          "[planning][actions]") {
  const SequenceResult& r = stickRun();
  REQUIRE(r.status == PlanStatus::Success);
  const std::vector<std::string> cols = {"base_x", "base_y", "base_yaw", "shoulder_pan_joint"};
  for (const std::string& c : cols)
    CHECK(std::find(r.joint_names.begin(), r.joint_names.end(), c) != r.joint_names.end());
  // three stages of T = 30, each shared waypoint once
  CHECK(r.trajectory.rows() == 3 * 30 - 2);
  REQUIRE(r.joins.size() == 2);
  CHECK(r.validation.max_join_gap == 0.0);
  const double bound = testing::untimedOptions().velocity_limit + 1e-4;
  const Eigen::MatrixXd& X = r.trajectory;
  for (std::size_t k = 0; k < r.joins.size(); ++k) {
    const int j = r.joins[k];
    const double step = std::max((X.row(j) - X.row(j - 1)).cwiseAbs().maxCoeff(),
                                 (X.row(j + 1) - X.row(j)).cwiseAbs().maxCoeff());
    CHECK(step <= bound);
    CHECK(step > 0.0);
    CHECK(step == r.validation.join_steps[k]);
  }
  // within the actions the same bound holds: the join is no different from any other step
  double within = 0.0;
  for (int t = 0; t + 1 < X.rows(); ++t) within = std::max(within, (X.row(t + 1) - X.row(t)).cwiseAbs().maxCoeff());
  CHECK(within <= bound);
  // a broken join is caught: shift the use stage by 1 cm in x
  SequenceResult broken = r;
  broken.trajectory.bottomRows(X.rows() - r.joins[1]).col(0).array() += 0.01;
  const SequenceValidation v = validateSequence(broken, testing::untimedOptions());
  CHECK_FALSE(v.valid);
  CHECK(v.max_join_gap == Approx(0.01));
}

TEST_CASE("actions: a placed object stays where it was placed through later actions", "[planning][actions]") {
  const Scene scene = arenaScene(1);
  const SequenceSetup setup = setupSequence(scene, scene.start.nominal);
  Placement p;
  p.pose = setup.scene.state.linkPose("stick");
  p.pose.translation().y() -= 0.1;  // back on its table, 0.1 m further south
  p.support = "small_table";
  BaseRegion away;
  away.center = Eigen::Vector2d(7.0, 3.0);
  away.half_extent = Eigen::Vector2d(0.3, 0.3);
  const SequenceResult r =
      planSequence(setup, {pick("stick"), place("stick", p), goTo(away)}, testing::untimedOptions());
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(r.validation.valid);
  REQUIRE(r.actions.size() == 3);
  std::vector<std::string> stages;
  for (const StageResult& s : r.actions[1].stages) stages.push_back(s.name);
  CHECK(stages == std::vector<std::string>{"carry", "lower", "retreat"});
  const VkcState& placed = r.actions[1].end_state;
  CHECK_FALSE(placed.object("stick").attached);
  const Eigen::Isometry3d T = placed.linkPose("stick");
  CHECK((T.translation().head<2>() - p.pose.translation().head<2>()).norm() < 1e-2);
  CHECK(T.translation().z() - p.pose.translation().z() >= -1e-3);  // resting, not sunk into the table
  CHECK(T.translation().z() - p.pose.translation().z() <= 6e-3);
  // through the goto (the base leaves), the stick does not move: check it along the goto's rows
  const StageResult& go = r.actions[2].stages.at(0);
  const Model& m = go.problem.model;
  Data d(m);
  for (int t = go.first_row; t <= go.last_row; t += 7) {
    Eigen::VectorXd q = go.plan.trajectory.row(t - go.first_row).transpose();
    forwardKinematics(m, d, q);
    CHECK(d.link_poses[m.linkIndex("stick")].isApprox(T, 1e-9));
  }
  CHECK(r.final_state.linkPose("stick").isApprox(T, 1e-12));
  CHECK_FALSE(hasPair(go.problem, "right_finger_link", "stick"));
  const Eigen::Vector3d base_end(r.trajectory(r.trajectory.rows() - 1, 0), r.trajectory(r.trajectory.rows() - 1, 1),
                                 0.0);
  CHECK(std::abs(base_end.x() - 7.0) <= 0.3 + 1e-6);
  CHECK(std::abs(base_end.y() - 3.0) <= 0.3 + 1e-6);
}

// [slow]: 21 starts planned three ways (8 s in Release, about 2 min under ASan); the sanitizer pass skips it
// (tests/CMakeLists.txt), the Release pass runs it.
TEST_CASE("actions: the door as grasp + operate gives planTask()'s motion on the same seed",
          "[planning][actions][slow]") {
  const Scene scene = doorRoomScene();
  const PlannerOptions options = testing::untimedOptions();
  // the nominal start and 20 seeded ones; on some of them planTask() needs its second try (another base placement
  // at the handle), which the sequence must reproduce too
  std::vector<Eigen::Vector3d> starts = {Eigen::Vector3d(3.5, 0.0, 0.0)};
  for (const Eigen::Vector3d& s : sampleStarts(scene, "open_door", 20, 7)) starts.push_back(s);
  int retried = 0;
  for (const Eigen::Vector3d& start : starts) {
    const TaskPlanResult task = planTask(setupTask(scene, "open_door", start), options);
    CAPTURE(start.transpose(), task.reason);
    REQUIRE(task.status == PlanStatus::Success);
    retried += task.reason.find("after failed tries") != std::string::npos;
    SequenceSetup setup = setupSequence(scene, start);
    setup.objects_in_grid = false;  // planTask()'s A* grid holds the obstacles only (the door is a model link)
    for (const std::vector<Action>& actions :
         {std::vector<Action>{grasp("door"), operate("door", "door_hinge", 1.5)},
          std::vector<Action>{operate("door", "door_hinge", 1.5)}}) {
      const SequenceResult r = planSequence(setup, actions, options);
      CAPTURE(actions.size(), r.reason);
      REQUIRE(r.status == PlanStatus::Success);
      CHECK(r.validation.valid);
      // planTask's reach and act are the sequence's first two stages, bit for bit; the retreat follows (planTask()
      // is itself grasp + operate without the release: this checks its mapping of the stages and the columns)
      REQUIRE(r.trajectory.rows() == task.trajectory.rows() + 29);
      for (std::size_t c = 0; c < task.joint_names.size(); ++c) {
        const auto it = std::find(r.joint_names.begin(), r.joint_names.end(), task.joint_names[c]);
        REQUIRE(it != r.joint_names.end());
        CHECK(r.trajectory.topRows(task.trajectory.rows()).col(it - r.joint_names.begin()) ==
              task.trajectory.col(static_cast<Eigen::Index>(c)));
      }
      CHECK(r.actions.back().stages.back().name == "retreat");
      // released, the door stays at its angle; its frame is re-anchored where the act left it, within the
      // closed-chain tolerance of Eq. (2), not exactly
      CHECK_FALSE(r.final_state.object("door").attached);
      CHECK(std::abs(r.final_state.jointValue("door_hinge") - 1.5) <= 0.05 + 1e-6);
      CHECK((r.final_state.linkPose("door_frame").translation() -
             setup.scene.state.linkPose("door_frame").translation())
                .norm() < 1e-2);
    }
  }
  CHECK(retried >= 1);
}

TEST_CASE("actions: planSequence cuts every stage to what is left of the sequence's time limit",
          "[planning][actions][time]") {
  const Scene scene = doorRoomScene();
  const SequenceSetup setup = setupSequence(scene, sceneTask(scene, "open_door").start.nominal);
  PlannerOptions o = testing::untimedOptions();  // no limit of a stage's own: only the sequence's
  o.steps = 5000;                                 // a reach of 5000 waypoints sampled every 1e-12: far beyond 0.3 s
  o.collision_resolution = 1e-12;
  o.collision_max_substeps = kMaxCollisionSubsteps;
  const auto t0 = std::chrono::steady_clock::now();
  const SequenceResult r = planSequence(setup, {grasp("door"), operate("door", "door_hinge", 1.5)}, o, 5, 0.3);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CAPTURE(toString(r.status), r.reason, took);
  CHECK(r.status == PlanStatus::TimeLimit);
  CHECK(r.reason.rfind("action 1 (grasp 'door'): stage 'reach': ", 0) == 0);
  CHECK(took < 3.0);  // the limit plus plan()'s bounded overshoot (bad input D9 bounds planTask() the same way)
  CHECK(planSequence(setup, {grasp("door")}, o, 1, 0.0).status == PlanStatus::InvalidProblem);
  CHECK(planSequence(setup, {grasp("door")}, o, 1, 0.0).reason.find("time_limit") != std::string::npos);
}

TEST_CASE("actions: a failing action ends the sequence with a status naming it, never a success",
          "[planning][actions]") {
  const Scene scene = arenaScene(1);
  const SequenceSetup setup = setupSequence(scene, scene.start.nominal);
  Placement out_of_reach;
  out_of_reach.pose.translation() = Eigen::Vector3d(9.0, 5.0, 3.0);  // 3 m up: the arm reaches about 1.3 m
  PlannerOptions options = testing::untimedOptions();
  const SequenceResult r = planSequence(setup, {pick("stick"), place("stick", out_of_reach), goTo(BaseRegion{})},
                                        options, 1);
  CAPTURE(r.reason);
  CHECK(r.status != PlanStatus::Success);
  CHECK(r.reason.rfind("action 2 (place 'stick'): stage 'carry': ", 0) == 0);
  REQUIRE(r.actions.size() == 2);
  CHECK(r.actions[0].status == PlanStatus::Success);
  CHECK(r.actions[1].status != PlanStatus::Success);
  CHECK_FALSE(r.metrics.success);
  CHECK_FALSE(r.validation.valid);
  CHECK(r.final_state.object("stick").attached);  // the scene the last successful action left
}
