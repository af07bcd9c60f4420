// The door's latch (latch.hpp): "rotating the doorknob and pushing to open a door (two revolute joints)",
// Sec. IV-C. The latch value and its linearization against central finite differences, the initial schedule,
// the independent validation that refuses a door opened without its lever, the door task planning the lever turn
// from its ONE goal (planTask and grasp + operate), and bad latch specs named in the error.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "mini_vkc.hpp"
#include "term_test_helpers.hpp"
#include "untimed_options.hpp"
#include "vkc/planning/task_plan.hpp"

using namespace vkc;

namespace {

// The latch of the mini VKC: "hinge" held within 0.01 of 0 until "handle" >= 0.5.
JointLatch miniLatch() { return JointLatch{"mini_latch", "hinge", "handle", 0.0, 0.01, 0.5, +1}; }

// Column of a named joint in a task trajectory.
Eigen::Index latchColumn(const std::vector<std::string>& names, const std::string& joint) {
  const auto it = std::find(names.begin(), names.end(), joint);
  REQUIRE(it != names.end());
  return it - names.begin();
}

// The lever is past its unlatch angle at every waypoint where the hinge is more than its play open.
void checkLeverTurnedFirst(const Eigen::MatrixXd& traj, Eigen::Index hinge, Eigen::Index lever) {
  bool turned = false;
  for (int t = 0; t < traj.rows(); ++t) {
    CAPTURE(t, traj(t, hinge), traj(t, lever));
    if (traj(t, hinge) > 0.01 + 2e-3) CHECK(traj(t, lever) >= 0.5 - 2e-3);
    turned = turned || traj(t, lever) >= 0.5 - 2e-3;
  }
  CHECK(turned);
}

}  // namespace

TEST_CASE("latch: the value min(|h - c| - play, s (u - k)) and its branches", "[planning][latch]") {
  const JointLatch l = miniLatch();
  CHECK(latchBranches(l, 0.0, 0.0).value() == Approx(-0.01));      // closed: holds through the play
  CHECK(latchBranches(l, 0.3, 0.0).value() == Approx(0.29));       // open, lever up: violated by 0.29
  CHECK(latchBranches(l, 0.3, 0.2).value() == Approx(0.29));       // ... the hinge branch is the smaller one
  CHECK(latchBranches(l, 1.2, 0.2).value() == Approx(0.3));        // ... now the lever's
  CHECK(latchBranches(l, 1.2, 0.6).value() == Approx(-0.1));       // lever past 0.5: open is fine
  CHECK(latchBranches(l, -0.3, 0.0).value() == Approx(0.29));      // |h - c|: either side of closed
  JointLatch up = l;
  up.direction = -1;  // a key that releases when turned below its unlatch value
  CHECK(latchBranches(up, 1.2, 0.6).value() == Approx(0.1));
  CHECK(latchBranches(up, 1.2, 0.4).value() == Approx(-0.1));
  // a segment holds only with both ends in the same set: closed -> (lever turned, closed) -> open is fine, closed
  // with the lever up -> open with the lever down is not, though both of its ends satisfy the latch
  CHECK(latchSegmentValue(l, 0.0, 0.0, 0.0, 0.6) <= 0.0);
  CHECK(latchSegmentValue(l, 0.0, 0.6, 0.4, 0.6) <= 0.0);
  CHECK(latchBranches(l, 0.0, 0.0).value() <= 0.0);
  CHECK(latchBranches(l, 0.4, 0.6).value() <= 0.0);
  CHECK(latchSegmentValue(l, 0.0, 0.0, 0.4, 0.6) == Approx(0.39));  // max(a): the open end
}

TEST_CASE("latch term: waypoint and swept rows and their Jacobians vs central finite differences",
          "[planning][latch]") {
  const Model m = testing::miniVkc();
  const TrajectoryLayout layout{6, m.nq()};
  const int hi = m.qIndex("hinge"), ki = m.qIndex("handle");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd traj(layout.steps, m.nq());
    for (int t = 0; t < layout.steps; ++t) traj.row(t) = testing::randomConfiguration(m, rng).transpose();
    for (int t = 0; t < layout.steps; ++t) {  // hinge and lever over the whole range of both branches
      traj(t, hi) = 1.2 * U(rng);
      traj(t, ki) = 0.5 + 0.6 * U(rng);
    }
    const Eigen::VectorXd X = flatten(traj);
    for (bool swept : {false, true}) {
      LatchTerm term(m, layout, miniLatch(), swept);
      CHECK(term.type() == ConstraintType::Latch);
      CHECK_FALSE(term.isEquality());
      CHECK(term.name() == "latch:mini_latch");
      const Eigen::VectorXd v = term.evaluate(X);
      REQUIRE(v.size() == (swept ? layout.steps - 1 : layout.steps));
      for (int r = 0; r < v.size(); ++r) {
        const double expected =
            swept ? latchSegmentValue(miniLatch(), traj(r, hi), traj(r, ki), traj(r + 1, hi), traj(r + 1, ki))
                  : latchBranches(miniLatch(), traj(r, hi), traj(r, ki)).value();
        CHECK(v[r] == Approx(expected).margin(1e-15));
      }
      const TermLinearization lin = term.linearize(X);
      CHECK((lin.values - v).cwiseAbs().maxCoeff() == 0.0);
      const Eigen::MatrixXd J = testing::denseFromTriplets(lin.jacobian, static_cast<int>(v.size()), layout.size());
      const Eigen::MatrixXd Jfd =
          testing::centralDifferences([&](const Eigen::VectorXd& x) { return term.evaluate(x); }, X);
      CAPTURE(trial, swept);
      // random values are never at a kink (a tie of two pieces) within the 1e-6 step
      CHECK((J - Jfd).cwiseAbs().maxCoeff() < 1e-6);
      CHECK(J.cwiseAbs().sum() == Approx(static_cast<double>(v.size())));  // one unit slope per row
    }
  }
}

TEST_CASE("latch: the initial schedule turns the key before the latched joint moves", "[planning][latch]") {
  const Model m = testing::miniVkc();
  const int hi = m.qIndex("hinge"), ki = m.qIndex("handle"), T = 11;
  Eigen::MatrixXd traj = interpolatedInitialization(Eigen::VectorXd::Zero(m.nq()),
                                                    Eigen::VectorXd::Constant(m.nq(), 0.0), T);
  for (int t = 0; t < T; ++t) traj(t, hi) = 1.0 * t / (T - 1);  // the hinge opens at once, the lever stays up
  const Eigen::MatrixXd before = traj;
  REQUIRE(scheduleLatchInitialization(miniLatch(), m, traj, 0.6, 0.25));
  // m = ceil(0.6 / 0.25) = 3 waypoints of lever turn, then the hinge's profile in the remaining 7 segments
  for (int t = 0; t <= 3; ++t) {
    CHECK(traj(t, hi) == 0.0);
    CHECK(traj(t, ki) == Approx(0.6 * t / 3.0));
  }
  for (int t = 4; t < T; ++t) CHECK(traj(t, ki) == Approx(0.6));
  CHECK(traj(T - 1, hi) == Approx(1.0));
  CHECK(traj(5, hi) == Approx(1.0 * 2.0 / 7.0));
  for (int t = 0; t + 1 < T; ++t)
    CHECK(latchSegmentValue(miniLatch(), traj(t, hi), traj(t, ki), traj(t + 1, hi), traj(t + 1, ki)) <= 0.0);
  for (int j = 0; j < m.nq(); ++j)
    if (j != hi && j != ki) CHECK(traj.col(j) == before.col(j));
  // a trajectory that already satisfies the latch is left alone
  const Eigen::MatrixXd good = traj;
  CHECK_FALSE(scheduleLatchInitialization(miniLatch(), m, traj, 0.6, 0.25));
  CHECK(traj == good);
}

TEST_CASE("latch: bad specs give an error naming the item, the field and the joint", "[planning][latch]") {
  const Model m = testing::miniVkc();
  auto err = [&](JointLatch l) { return validateJointLatch(l, m, "latches[0]"); };
  CHECK(err(miniLatch()).empty());
  JointLatch l = miniLatch();
  l.key_joint = "knob";
  CHECK_THAT(err(l), Catch::Contains("latches[0].key_joint: 'knob' is not a movable joint") &&
                         Catch::Contains("mini_latch"));
  l = miniLatch();
  l.latched_joint = "grasp";  // a fixed joint
  CHECK_THAT(err(l), Catch::Contains("latches[0].latched_joint: 'grasp' is not a movable joint"));
  l = miniLatch();
  l.key_joint = "hinge";
  CHECK_THAT(err(l), Catch::Contains("latches[0].key_joint: 'hinge' is also the latched joint"));
  l = miniLatch();
  l.unlatch_angle = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(err(l), Catch::Contains("latches[0].unlatch_angle: expected a finite value, got nan"));
  l = miniLatch();
  l.play = std::numeric_limits<double>::infinity();
  CHECK_THAT(err(l), Catch::Contains("latches[0].play: expected a finite value >= 0, got inf"));
  l = miniLatch();
  l.play = -0.1;
  CHECK_THAT(err(l), Catch::Contains("latches[0].play"));
  l = miniLatch();
  l.closed_value = -std::numeric_limits<double>::infinity();
  CHECK_THAT(err(l), Catch::Contains("latches[0].closed_value: expected a finite value"));
  l = miniLatch();
  l.direction = 0;
  CHECK_THAT(err(l), Catch::Contains("latches[0].direction: expected +1 or -1, got 0"));
  l = miniLatch();
  l.unlatch_angle = 2.0;  // the handle's limit is 1.5: the latch could never open
  CHECK_THAT(err(l), Catch::Contains("latches[0].unlatch_angle: 2 is outside the limits") &&
                         Catch::Contains("could never open"));
  // the term refuses it, plan() returns InvalidProblem naming the item
  CHECK_THROWS_WITH(LatchTerm(m, TrajectoryLayout{5, m.nq()}, l), Catch::Contains("latch.unlatch_angle"));
  PlanningProblem p;
  p.model = m;
  p.start = Eigen::VectorXd::Zero(m.nq());
  p.joint_goals.push_back({"hinge", 1.0, 0.05});
  p.latches.push_back(miniLatch());
  p.latches.push_back(miniLatch());
  p.latches[1].key_joint = "knob";
  const PlanResult r = plan(p, testing::untimedOptions());
  CHECK(r.status == PlanStatus::InvalidProblem);
  CHECK_THAT(r.reason, Catch::Contains("latches[1].key_joint: 'knob'"));
  // a start that violates the latch (open with the lever up) is refused, naming it
  p.latches.pop_back();
  p.start[m.qIndex("hinge")] = 0.5;
  const PlanResult s = plan(p, testing::untimedOptions());
  CHECK(s.status == PlanStatus::StartOutsideLimits);
  CHECK_THAT(s.reason, Catch::Contains("start: latch 'mini_latch'"));
  // a scene object with a bad latch: setupTask names the object and the item; problemFromVkcState the joint
  Scene scene = doorRoomScene();
  for (SceneObject& o : scene.objects)
    if (o.name == "door") o.latches[0].latched_joint = "door_hinj";
  CHECK_THROWS_WITH(setupTask(scene, "open_door", Eigen::Vector3d(3.5, 0.0, 0.0)),
                    Catch::Contains("scene object 'door': latches[0].latched_joint: 'door_hinj'"));
  const TaskSetup good = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(good.ok);
  REQUIRE(good.latches.size() == 1);
  JointLatch bad = good.latches[0];
  bad.unlatch_angle = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(problemFromVkcState(good.state, good.robot.ee_link, {bad}),
                    Catch::Contains("latches[0].unlatch_angle: expected a finite value, got inf"));
}

TEST_CASE("latch: the door catalogue entry declares it, only chains through both joints carry it",
          "[planning][latch]") {
  const ObjectInfo door = doorInfo();
  REQUIRE(door.latches.size() == 1);
  CHECK(door.latches[0].latched_joint == "door_hinge");
  CHECK(door.latches[0].key_joint == "door_handle_joint");
  CHECK(door.latches[0].unlatch_angle == 0.5);
  CHECK(door.latches[0].play == 0.01);
  CHECK(validateJointLatch(door.latches[0], loadUrdf(modelPath(door.file)), "doorInfo().latches[0]").empty());
  const TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  CHECK(reachProblem(setup).latches.empty());  // the door's joints are frozen while the hand reaches
  const VkcState grasped = attach(setup.state, setup.robot.ee_link, "door", "door_handle");
  const PlanningProblem act = actProblem(setup, grasped);
  REQUIRE(act.latches.size() == 1);
  CHECK(act.latches[0].name == "door_latch");
  REQUIRE(act.joint_goals.size() == 1);  // the ONE goal: the door angle, none on the lever
  CHECK(act.joint_goals[0].joint == "door_hinge");
  CHECK(validatePlanningProblem(act).empty());
}

TEST_CASE("latch: a door opened without turning its lever fails validation, naming the latch",
          "[planning][latch]") {
  const TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  const PlannerOptions options = testing::untimedOptions();
  const PlanResult reach = plan(reachProblem(setup), options);
  REQUIRE(reach.status == PlanStatus::Success);
  const VkcState grasped = graspedState(setup, reach.model_trajectory.bottomRows(1).transpose());
  const PlanningProblem act = actProblem(setup, grasped);
  REQUIRE(act.latches.size() == 1);
  // the door pushed open by a planner that does not know the latch: a motion that is otherwise valid
  PlanningProblem unlatched = act;
  unlatched.latches.clear();
  const PlanResult push = plan(unlatched, options);
  CAPTURE(push.reason);
  REQUIRE(push.status == PlanStatus::Success);
  const int lever = act.model.qIndex("door_handle_joint"), hinge = act.model.qIndex("door_hinge");
  REQUIRE(push.trajectory.col(lever).maxCoeff() < 0.5);  // the lever never passed its unlatch angle
  REQUIRE(push.trajectory(push.trajectory.rows() - 1, hinge) > 1.4);
  CollisionScene scene = makeCollisionScene(act);
  const ValidationReport rep = validatePlan(act, push.trajectory, scene, ValidationOptions{});
  CAPTURE(rep.reason);
  CHECK_FALSE(rep.valid);
  CHECK(rep.reason.rfind("latch 'door_latch' violated by ", 0) == 0);  // the only failed check
  CHECK(rep.reason.find("'door_hinge' = ") != std::string::npos);
  CHECK(rep.reason.find("'door_handle_joint' = ") != std::string::npos);
  CHECK(std::count(rep.reason.begin(), rep.reason.end(), '\n') == 1);
  CHECK(rep.worst[static_cast<int>(ConstraintType::Latch)] > 0.3);
  // the same motion with the lever turned as the latch asks is not refused for the latch: the check is on the
  // joint values, at every waypoint and between them
  Eigen::MatrixXd turned = push.trajectory;
  turned.col(lever).setConstant(0.6);
  turned(0, lever) = push.trajectory(0, lever);
  turned(1, hinge) = 0.0;
  const ValidationReport rep2 = validatePlan(act, turned, scene, ValidationOptions{});
  CHECK(rep2.reason.find("latch") == std::string::npos);
  // between waypoints: lever up and hinge closed at one waypoint, lever down and hinge open at the next; both
  // waypoints satisfy the latch, the motion between them does not
  Eigen::MatrixXd jump = turned;
  jump(1, lever) = push.trajectory(0, lever);
  jump(1, hinge) = 0.0;
  jump(2, lever) = 0.6;
  jump(2, hinge) = 0.3;
  REQUIRE(latchBranches(act.latches[0], jump(1, hinge), jump(1, lever)).value() <= 0.0);
  REQUIRE(latchBranches(act.latches[0], jump(2, hinge), jump(2, lever)).value() <= 0.0);
  const ValidationReport rep3 = validatePlan(act, jump, scene, ValidationOptions{});
  CHECK(rep3.reason.find("latch 'door_latch' violated by ") != std::string::npos);
  CHECK(rep3.reason.find("at waypoint 1 + ") != std::string::npos);
}

TEST_CASE("latch: the door task plans the lever turn from its one goal (planTask and grasp + operate)",
          "[planning][latch]") {
  const Scene scene = doorRoomScene();
  const Eigen::Vector3d start = sceneTask(scene, "open_door").start.nominal;
  const PlannerOptions options = testing::untimedOptions();
  const TaskPlanResult task = planTask(setupTask(scene, "open_door", start), options);
  CAPTURE(task.reason);
  REQUIRE(task.status == PlanStatus::Success);
  CHECK(task.act.validation.valid);
  CHECK(task.act.worst_violation[static_cast<int>(ConstraintType::Latch)] <= 1e-3);
  const Eigen::Index hinge = latchColumn(task.joint_names, "door_hinge");
  const Eigen::Index lever = latchColumn(task.joint_names, "door_handle_joint");
  CHECK(std::abs(task.trajectory(task.trajectory.rows() - 1, hinge) - 1.5) <= 0.05 + 1e-6);
  checkLeverTurnedFirst(task.trajectory, hinge, lever);
  SequenceSetup setup = setupSequence(scene, start);
  setup.objects_in_grid = false;  // as planTask()
  const SequenceResult seq = planSequence(setup, {grasp("door"), operate("door", "door_hinge", 1.5)}, options);
  CAPTURE(seq.reason);
  REQUIRE(seq.status == PlanStatus::Success);
  CHECK(seq.validation.valid);
  REQUIRE(seq.trajectory.rows() >= task.trajectory.rows());
  const Eigen::Index sh = latchColumn(seq.joint_names, "door_hinge");
  const Eigen::Index sl = latchColumn(seq.joint_names, "door_handle_joint");
  CHECK(seq.trajectory.topRows(task.trajectory.rows()).col(sh) == task.trajectory.col(hinge));
  CHECK(seq.trajectory.topRows(task.trajectory.rows()).col(sl) == task.trajectory.col(lever));
  checkLeverTurnedFirst(seq.trajectory, sh, sl);
}

TEST_CASE("latch: a chain through the hinge but not the lever cannot push the latched door open",
          "[planning][latch]") {
  const TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  // the hand holds the panel: the lever is a side branch, frozen at 0 (not turned), so the hinge keeps its play
  const VkcState on_panel = attach(setup.state, setup.robot.ee_link, "door", "door_panel");
  const PlanningProblem push = actProblem(setup, on_panel);
  CHECK(push.latches.empty());
  const int hinge = push.model.qIndex("door_hinge");
  CHECK(push.model.lowerLimits()[hinge] == 0.0);
  CHECK(push.model.upperLimits()[hinge] == 0.01);
  CHECK_FALSE(push.model.jointQIndex(push.model.jointIndex("door_handle_joint")) >= 0);
  const PlanResult r = plan(push, testing::untimedOptions());
  CHECK(r.status == PlanStatus::GoalUnreachable);  // the goal 1.5 rad is outside [0, 0.01]
  CHECK_THAT(r.reason, Catch::Contains("'door_hinge'"));
  // the lever turned (frozen past its unlatch angle): the hinge is free again
  const VkcState turned = attach(setup.state.withJointValue("door_handle_joint", 0.6), setup.robot.ee_link, "door",
                                 "door_panel");
  const PlanningProblem free_push = actProblem(setup, turned);
  CHECK(free_push.model.upperLimits()[free_push.model.qIndex("door_hinge")] == Approx(1.5707963267948966));
}
