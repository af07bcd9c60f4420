// The six household tasks of Sec. IV-D (householdScene()) as action sequences: the actions each task becomes
// (sceneTaskActions(), placementOn()), the goal-configuration clearance the stages rely on, and the tasks that
// plan and validate from their nominal start.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "untimed_options.hpp"
#include "vkc/planning/task_plan.hpp"

using namespace vkc;

namespace {


// The value of a column of a sequence's joined trajectory at its last row.
double lastValue(const SequenceResult& r, const std::string& joint) {
  const auto it = std::find(r.joint_names.begin(), r.joint_names.end(), joint);
  REQUIRE(it != r.joint_names.end());
  return r.trajectory(r.trajectory.rows() - 1, it - r.joint_names.begin());
}

// A task's first action (an operate of `object`'s `joint`) after its grasp from `start`: the setup, the task's
// actions, the grasp and the act problem that follows it.
struct GraspedAct {
  SequenceSetup setup;
  std::vector<Action> actions;
  ActionResult grasp;
  PlanningProblem act;
};
GraspedAct graspedAct(const Scene& s, const std::string& task, const Eigen::Vector3d& start, const std::string& object,
                      const std::string& joint, const PlannerOptions& options) {
  GraspedAct r{setupSequence(s, start), sceneTaskActions(s, task), {}, {}};
  r.grasp = planAction(r.setup, r.setup.scene.state, grasp(object), options, 1);
  REQUIRE(r.grasp.status == PlanStatus::Success);
  TaskSetup view = detail::actionView(r.setup, r.grasp.end_state, object, std::nullopt);
  view.goals = {{r.grasp.end_state.object(object).jointName(joint), r.actions[0].value, r.actions[0].joint_tolerance}};
  r.act = actProblem(view, r.grasp.end_state);
  return r;
}

}  // namespace

TEST_CASE("household: placementOn puts the cube on the dining table's top, anywhere with free yaw",
          "[planning][household]") {
  const Scene s = householdScene();
  const Placement p = placementOn(s, "target_cube", "dining_table");
  const Eigen::Vector3d table = sceneObject(s, "dining_table").pose.translation();
  // top 1.4 x 0.9 at 0.75 m (catalogue), cube edge 0.1 with its root at its centre
  CHECK(p.pose.translation().x() == Approx(table.x()).margin(1e-9));
  CHECK(p.pose.translation().y() == Approx(table.y()).margin(1e-9));
  CHECK(p.pose.translation().z() == Approx(0.80).margin(1e-9));
  CHECK(p.half_extent.x() == Approx(0.7 - 0.15).margin(1e-9));
  CHECK(p.half_extent.y() == Approx(0.45 - 0.15).margin(1e-9));
  CHECK(p.free_yaw);
  CHECK(p.support == "dining_table");
  CHECK_THROWS_WITH(placementOn(s, "target_cube", "sofa"), Catch::Contains("sofa"));
}

TEST_CASE("household: each task becomes the paper's actions, with no intermediate goal", "[planning][household]") {
  const Scene s = householdScene();
  const std::vector<Action> pp = sceneTaskActions(s, "pick_place");
  REQUIRE(pp.size() == 2);
  CHECK(pp[0].kind == ActionKind::Pick);
  CHECK(pp[1].kind == ActionKind::Place);
  CHECK(pp[1].placement.support == "dining_table");
  const std::vector<Action> nd = sceneTaskActions(s, "open_narrow_door");
  REQUIRE(nd.size() == 2);
  CHECK(nd[0].kind == ActionKind::Operate);
  CHECK(nd[0].joint == "narrow_door_hinge");
  CHECK(nd[1].kind == ActionKind::Goto);  // pass through
  CHECK(nd[1].region.center.x() > 4.55);
  for (const char* t : {"open_low_drawer", "pull_dishwasher_rack", "open_fridge", "open_cabinet"}) {
    const std::vector<Action> a = sceneTaskActions(s, t);
    REQUIRE(a.size() == 1);
    CHECK(a[0].kind == ActionKind::Operate);
    CHECK(a[0].value == Approx(sceneTask(s, t).joint_goals.begin()->second));
    CHECK(checkSequence(setupSequence(s, sceneTask(s, t).start.nominal), a).empty());
  }
  CHECK_THROWS_WITH(sceneTaskActions(s, "fly"), Catch::Contains("fly"));
}

TEST_CASE("household: a goal configuration keeps the requested clearance to the scene", "[planning][household]") {
  const Scene s = householdScene();
  const SequenceSetup setup = setupSequence(s, sceneTask(s, "open_fridge").start.nominal);
  const TaskSetup view = detail::actionView(setup, setup.scene.state, "fridge", setup.grasps.at("fridge"));
  const PlanningProblem reach = reachProblem(view);
  CollisionScene scene = makeCollisionScene(reach);
  GoalIkOptions ik;
  ik.clearance = 0.01;
  const GoalConfigurationResult g = goalConfiguration(reach, scene, ik);
  REQUIRE(g.found);
  Data d(reach.model);
  forwardKinematics(reach.model, d, g.q);
  scene.update(reach.model, d);
  CHECK(scene.contacts(0.0099).empty());
  ik.clearance = -1.0;
  CHECK(validateGoalIkOptions(ik).find("clearance") != std::string::npos);
}

TEST_CASE("household: the low drawer, the dishwasher rack, the fridge and the cabinet behind the chair plan and "
          "validate from their nominal starts",
          "[planning][household]") {
  const Scene s = householdScene();
  const PlannerOptions options = testing::untimedOptions();
  for (const char* name : {"open_low_drawer", "pull_dishwasher_rack", "open_fridge", "open_cabinet"}) {
    const SceneTask& t = sceneTask(s, name);
    const SequenceSetup setup = setupSequence(s, t.start.nominal);
    REQUIRE(setup.ok);
    const SequenceResult r = planSequence(setup, sceneTaskActions(s, name), options);
    CAPTURE(name, r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    // the same independent check as the door's: collision, limits, closed chain, goal, continuity at the joins
    const SequenceValidation v = validateSequence(r, options);
    CHECK(v.valid);
    CHECK(v.max_join_gap < 1e-9);
    const auto& [joint, goal] = *t.joint_goals.begin();
    const std::string column = setup.scene.state.object(t.object).jointName(joint);
    CHECK(std::abs(lastValue(r, column) - goal) <= 0.05 + 1e-6);
    CHECK_FALSE(r.final_state.object(t.object).attached);  // released, resting at its new value
    CHECK(r.metrics.base_effort > 0.0);
    CHECK(r.metrics.arm_effort > 0.0);
  }
}

TEST_CASE("household: pick the cube off the coffee table and place it on the dining table, no intermediate pose",
          "[planning][household]") {
  const Scene s = householdScene();
  const PlannerOptions options = testing::untimedOptions();
  const SequenceSetup setup = setupSequence(s, sceneTask(s, "pick_place").start.nominal);
  const SequenceResult r = planSequence(setup, sceneTaskActions(s, "pick_place"), options);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(validateSequence(r, options).valid);
  // the cube rests on the dining table's top (0.75 m, edge 0.1: its centre at 0.80 to within the 0..6 mm of the
  // lowering), inside the table's outline, released, and it stays there through the retreat
  const Eigen::Vector3d placed = r.actions[1].end_state.linkPose("target_cube").translation();
  const Eigen::Vector3d table = sceneObject(s, "dining_table").pose.translation();
  CHECK(placed.z() == Approx(0.80).margin(0.007));
  CHECK(std::abs(placed.x() - table.x()) <= 0.55 + 1e-2);
  CHECK(std::abs(placed.y() - table.y()) <= 0.30 + 1e-2);
  CHECK_FALSE(r.final_state.object("target_cube").attached);
  CHECK((r.final_state.linkPose("target_cube").translation() - placed).norm() < 1e-12);
  CHECK(r.validation.max_join_gap < 1e-9);
}

TEST_CASE("household: five of the six tasks succeed from 10 seeded starts each", "[planning][household][slow]") {
  const Scene s = householdScene();
  const PlannerOptions options = testing::untimedOptions();
  for (const char* name : {"pick_place", "open_low_drawer", "pull_dishwasher_rack", "open_fridge", "open_cabinet"}) {
    int ok = 0;
    const std::vector<Eigen::Vector3d> starts = sampleStarts(s, name, 10, 14);
    REQUIRE(starts.size() == 10);
    for (const Eigen::Vector3d& st : starts)
      ok += planSequence(setupSequence(s, st), sceneTaskActions(s, name), options).status == PlanStatus::Success;
    CAPTURE(name);
    CHECK(ok >= 9);
  }
}

// [slow]: 16 s under the sanitizers; the Release pass runs it.
TEST_CASE("household: the narrow door is pushed open from west of the wall, then the base turns and passes through",
          "[planning][household][slow]") {
  const Scene s = householdScene();
  PlannerOptions options = testing::untimedOptions();
  options.safety_distance = 0.005;      // the doorway leaves 0.01 m per side (tutorial 08)
  options.goal_attraction_weight = 0.0;  // the one goal only, as the paper states it ("VKC" of tutorial 08)
  const SequenceSetup setup = setupSequence(s, sceneTask(s, "open_narrow_door").start.nominal);
  std::vector<Action> actions = sceneTaskActions(s, "open_narrow_door");
  REQUIRE(actions.size() == 2);
  CHECK(actions[1].region.stow_arm);  // the scene file's goto keys
  CHECK(actions[1].region.turn_first);
  const SequenceResult r = planSequence(setup, actions, options);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(validateSequence(r, options).valid);
  CHECK(r.validation.max_join_gap < 1e-9);
  REQUIRE(r.actions.size() == 2);
  std::vector<std::string> op, go;
  for (const StageResult& st : r.actions[0].stages) op.push_back(st.name);
  for (const StageResult& st : r.actions[1].stages) go.push_back(st.name);
  CHECK(op == std::vector<std::string>{"reach", "act", "retreat"});
  CHECK(go == std::vector<std::string>{"turn", "goto"});
  const std::string hinge = setup.scene.state.object("narrow_door").jointName("narrow_door_hinge");
  // wide open (1.56 +- 0.01 rad): the robot fits between the jamb and the panel only from 1.5 rad on, with about
  // 3 mm to spare (0.708 m) from 1.55 rad
  CHECK(std::abs(lastValue(r, hinge) - actions[0].value) <= actions[0].joint_tolerance + 1e-6);
  CHECK(lastValue(r, hinge) >= 1.55 - 1e-6);
  // the act ends with the base west of the wall (x 4.45..4.55), the arm reaching through the doorway
  const StageResult& act = r.actions[0].stages[1];
  CHECK(act.plan.model_trajectory(act.plan.model_trajectory.rows() - 1, 0) < 4.45);
  // the open hand leaves the lever sideways, along the grasp's retreat direction (-x of ee_link), 0.1 m
  const StageResult& back = r.actions[0].stages[2];
  const std::string ee = setup.scene.robot.ee_link;
  const Eigen::Isometry3d e0 = back.start.linkPose(ee);
  const Eigen::Isometry3d e1 = back.start.withConfiguration(detail::lastModelQ(back.plan)).linkPose(ee);
  const Eigen::Vector3d want = e0.linear() * setup.grasps.at("narrow_door").retreat_direction * 0.1;
  CHECK((e1.translation() - e0.translation() - want).norm() < 0.02);
  // (before the hinge act's base-damped projection, closedChainBaseWeight(), the act ended where the whole-chain
  // retreat failed and the arm alone backed off with the base held; from where the act ends now the whole-chain
  // retreat succeeds, and the base moves less than 0.1 m)
  const Eigen::MatrixXd& bq = back.plan.model_trajectory;
  CHECK((bq.bottomRows(1).leftCols(2) - bq.topRows(1).leftCols(2)).norm() < 0.1);
  // the turn ends on the region's centre line (y = 2.98, within kTurnLineTolerance) facing along it, toward the
  // region (its yaw at the bearing of the centre from the base's projection onto the line: the region's yaw 0, within
  // 0.05 rad); the goto ends in the region with the arm at home (0.05 rad) and the base past the wall and the panel
  const StageResult& turn = r.actions[1].stages[0];
  const Eigen::MatrixXd& tq = turn.plan.model_trajectory;
  const Eigen::Vector2d c = actions[1].region.center;
  const Eigen::Vector2d on = detail::centreLinePoint(c, actions[1].region.yaw, Eigen::Vector2d(tq(0, 0), tq(0, 1)));
  const double bearing = std::atan2(c.y() - on.y(), c.x() - on.x());
  CHECK(std::abs(bearing - actions[1].region.yaw) < 1e-12);
  CHECK(std::abs(std::remainder(tq(tq.rows() - 1, 2) - bearing, 2 * M_PI)) < 0.05 + 1e-6);
  CHECK(std::abs(tq(tq.rows() - 1, 1) - c.y()) <= detail::kTurnLineTolerance + 1e-6);
  CHECK(lastValue(r, "base_x") > 4.55 + setup.scene.robot.length / 2);
  CHECK((Eigen::Vector2d(lastValue(r, "base_x"), lastValue(r, "base_y")) - c).cwiseAbs().maxCoeff() <= 0.2 + 1e-2);
  for (std::size_t i = 0; i < setup.scene.robot.arm_joints.size(); ++i)
    CHECK(std::abs(lastValue(r, setup.scene.robot.arm_joints[i]) - setup.scene.robot.home[i]) <= 0.05 + 1e-6);
}

// [slow]: two reaches, a goal search and one sequence (about 3 s in Release); the sanitizer pass skips it.
TEST_CASE("household: from a reach in another arm branch the narrow door's push keeps the base west of the wall "
          "(base_on_start_side)",
          "[planning][household][slow]") {
  const Scene s = householdScene();
  PlannerOptions options = testing::untimedOptions();
  options.safety_distance = 0.005;  // as tutorial 08 plans the narrow door
  options.goal_attraction_weight = 0.0;
  // tutorial 08's start 12 (seed 14): its reach leaves the arm with wrist_2 at -pi beside the handle
  const GraspedAct ga = graspedAct(s, "open_narrow_door", sampleStarts(s, "open_narrow_door", 20, 14).at(11),
                                   "narrow_door", "narrow_door_hinge", options);
  const SequenceSetup& setup = ga.setup;
  const std::vector<Action>& actions = ga.actions;
  REQUIRE(actions[0].base_on_start_side);  // the scene file's key
  const PlanningProblem& act = ga.act;
  const PlanningProblem held = detail::withHeldLatchKeys(act, detail::latchesOpenedByGoal(act, options));
  int ix = -1, iy = -1, iyaw = -1;
  detail::planarBaseIndices(act, ix, iy, iyaw);
  // the plain goal search puts the base east of the wall (x 4.45..4.55), in the panel's sweep
  CollisionScene scene = makeCollisionScene(held);
  const GoalConfigurationResult plain = goalConfiguration(held, scene, options.ik);
  REQUIRE(plain.found);
  CHECK(plain.q[ix] > 4.55);
  // the seeds: bases west of the wall, each on the closed chain (the frame where it is) and collision-free
  PlannerOptions seeded = options;
  detail::actGoalSeeds(act, setup.scene.robot, seeded);
  REQUIRE(seeded.ik.seeds.size() == static_cast<std::size_t>(detail::kActSeedCount));
  REQUIRE(seeded.ik.score);
  Data d(act.model);
  const int frame = act.model.linkIndex(act.closed_chains.front().link);
  for (const Eigen::VectorXd& q : seeded.ik.seeds) {
    CHECK(q[ix] < 4.45);
    forwardKinematics(act.model, d, q);
    CHECK(poseError(Eigen::Isometry3d(d.link_poses[frame].matrix()), act.closed_chains.front().pose).norm() < 1e-6);
    scene.update(act.model, d);
    CHECK_FALSE(scene.isColliding(0.0));
    CHECK(seeded.ik.score(q) < 1e3);                                // on the start's side
  }
  CHECK(seeded.ik.score(plain.q) >= 1e3);  // beyond the wall
  // the task from this start: the push ends west of the wall, then the base passes through
  const SequenceResult r = planSequence(setup, actions, options);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  const Eigen::MatrixXd& push = r.actions[0].stages[1].plan.model_trajectory;
  CHECK(push(push.rows() - 1, 0) < 4.45);
  CHECK(lastValue(r, "base_x") > 4.55 + setup.scene.robot.length / 2);
}

TEST_CASE("household: the cabinet's act turns its goal placement back toward the start's heading "
          "(actTurnVariants)",
          "[planning][household][slow]") {
  const Scene s = householdScene();
  const PlannerOptions options = testing::untimedOptions();
  // BM_Household's first start of the cabinet (10 starts, seed 42): the reach leaves the base facing the cabinet
  // (yaw about -3.2) and the act's first goal search finds one placement, turned about +3 rad
  const GraspedAct ga = graspedAct(s, "open_cabinet", sampleStarts(s, "open_cabinet", 10, 42).at(0), "cabinet",
                                   "cabinet_door_joint", options);
  const SequenceSetup& setup = ga.setup;
  const std::vector<Action>& actions = ga.actions;
  const PlanningProblem& act = ga.act;
  int ix = -1, iy = -1, iyaw = -1;
  detail::planarBaseIndices(act, ix, iy, iyaw);
  CollisionScene scene = makeCollisionScene(act);
  const GoalConfigurationResult plain = goalConfiguration(act, scene, options.ik);
  REQUIRE(plain.found);
  CHECK(std::abs(plain.q[iyaw] - act.start[iyaw]) > detail::kActLongTurn);
  // with the variants: a placement that turns at most kActTurnCount steps, on the closed chain, collision-free
  // only a revolute act joint (the cabinet's hinge) gets them: a prismatic joint (the base's x) or a joint the act
  // does not have leaves the options as they were
  const std::string hinge = ga.grasp.end_state.object("cabinet").jointName("cabinet_door_joint");
  REQUIRE(act.model.joint(act.model.jointIndex(hinge)).type == JointType::Revolute);
  std::string prismatic;
  for (int j = 0; j < act.model.njoints() && prismatic.empty(); ++j)
    if (act.model.joint(j).type == JointType::Prismatic) prismatic = act.model.joint(j).name;
  REQUIRE(!prismatic.empty());
  for (const std::string& other : {prismatic, std::string("no_such_joint")}) {
    PlannerOptions kept = options;
    detail::actTurnVariants(act, other, kept);
    CHECK_FALSE(kept.ik.variants);
  }
  PlannerOptions turned = options;
  detail::actTurnVariants(act, hinge, turned);
  REQUIRE(turned.ik.variants);
  const GoalConfigurationResult back = goalConfiguration(act, scene, turned.ik);
  REQUIRE(back.found);
  CHECK(std::abs(back.q[iyaw] - act.start[iyaw]) <= detail::kActTurnCount * detail::kActTurnStep + 1e-9);
  CHECK((back.q - act.start).squaredNorm() < (plain.q - act.start).squaredNorm());
  Data d(act.model);
  const int frame = act.model.linkIndex(act.closed_chains.front().link);
  forwardKinematics(act.model, d, back.q);
  CHECK(poseError(Eigen::Isometry3d(d.link_poses[frame].matrix()), act.closed_chains.front().pose).norm() < 1e-6);
  scene.update(act.model, d);
  CHECK_FALSE(scene.isColliding(0.0));
  // a solution that turns less than kActLongTurn has no variants: the search is as without them
  CHECK(turned.ik.variants(back.q).empty());
  // the task from this start: the act plans with its first goal placement
  const SequenceResult r = planSequence(setup, actions, options);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  REQUIRE(r.actions.front().stages.size() >= 2);
  CHECK(r.actions.front().attempts == 1);
  CHECK(r.actions.front().stages[1].name == "act");
  CHECK(r.actions.front().stages[1].plan.attempts == 1);
}

TEST_CASE("household: a turn before a goto with the region's yaw held seeds and ranks its goal on the region's "
          "centre line (turnOnCentreLine)",
          "[planning][household]") {
  const Scene s = householdScene();
  const SequenceSetup setup = setupSequence(s, sceneTask(s, "open_narrow_door").start.nominal);
  const VkcState& state = setup.scene.state;
  const PlanningProblem p =
      stageProblem(detail::actionView(setup, state, "", std::nullopt), state, state.base_link);
  int ix = -1, iy = -1, iyaw = -1;
  detail::planarBaseIndices(p, ix, iy, iyaw);
  REQUIRE(ix >= 0);
  // a region 1 m east of the base and 0.4 m north of it, its centre line along +x (yaw 0)
  const Eigen::Vector2d at(p.start[ix], p.start[iy]);
  const Eigen::Vector2d center = at + Eigen::Vector2d(1.0, 0.4);
  PlannerOptions o;
  o.ik.seeds = {p.start};
  detail::turnOnCentreLine(p, center, 0.0, o);
  // the first seed: the base's projection onto the line (x kept, y on it), facing the centre (due east, within a
  // turn of the start's yaw); the seed the options had comes after it
  REQUIRE(o.ik.seeds.size() == 2);
  const Eigen::VectorXd& seed = o.ik.seeds.front();
  CHECK(seed[ix] == Approx(at.x()).margin(1e-12));
  CHECK(seed[iy] == Approx(center.y()).margin(1e-12));
  CHECK(std::abs(std::remainder(seed[iyaw], 2 * M_PI)) < 1e-12);
  CHECK(std::abs(seed[iyaw] - p.start[iyaw]) <= M_PI + 1e-12);
  CHECK((o.ik.seeds.back() - p.start).norm() == 0.0);
  for (int i = 0; i < p.model.nq(); ++i)
    if (i != ix && i != iy && i != iyaw) CHECK(seed[i] == p.start[i]);
  // centreLinePoint(): the nearest point of the line through the centre along the heading
  const Eigen::Vector2d foot = detail::centreLinePoint(Eigen::Vector2d(1.0, 2.0), M_PI / 4, Eigen::Vector2d(3.0, 2.0));
  CHECK(foot.x() == Approx(2.0).epsilon(1e-12));
  CHECK(foot.y() == Approx(3.0).epsilon(1e-12));
  const Eigen::Vector2d along = detail::centreLinePoint(center, 0.0, Eigen::Vector2d(0.5, 7.0));
  CHECK(along.x() == Approx(0.5).epsilon(1e-12));
  CHECK(along.y() == Approx(center.y()).epsilon(1e-12));
  // the score: squared joint distance from the start plus kTurnLineWeight times the squared distance from the line
  REQUIRE(o.ik.score);
  CHECK(o.ik.score(p.start) == Approx(detail::kTurnLineWeight * 0.4 * 0.4).epsilon(1e-12));
  Eigen::VectorXd q = p.start;
  q[iy] = center.y() + 0.1;  // 0.5 m from the start, 0.1 m off the line
  CHECK(o.ik.score(q) == Approx(0.25 + detail::kTurnLineWeight * 0.01).epsilon(1e-12));
  q[iy] = center.y();  // on the line: the joint distance alone
  CHECK(o.ik.score(q) == Approx(0.16).epsilon(1e-12));
}

TEST_CASE("household: a goto's region goal starts with its penalty over the smallest region weight (gotoGoalPenalty)",
          "[planning][household]") {
  Vector6<double> w = Vector6<double>::Ones();
  CHECK(detail::gotoGoalPenalty(10.0, w) == 10.0);  // a point goal: unchanged
  w[0] = detail::regionWeight(0.2, 0.01);          // 0.05: 10 / 0.05
  w[1] = detail::regionWeight(0.1, 0.01);          // 0.1
  CHECK(detail::regionWeight(0.2, 0.01) == Approx(0.05).epsilon(1e-15));
  CHECK(detail::gotoGoalPenalty(10.0, w) == Approx(200.0).epsilon(1e-12));
  w[0] = 0.0;  // a free axis is left out: the other weight decides
  CHECK(detail::gotoGoalPenalty(10.0, w) == Approx(100.0).epsilon(1e-12));
  w[1] = 0.0;
  CHECK(detail::gotoGoalPenalty(10.0, w) == 10.0);
  w[5] = 0.0;  // the yaw's weight does not count
  w[0] = 0.5;
  CHECK(detail::gotoGoalPenalty(4.0, w) == Approx(8.0).epsilon(1e-12));
}
