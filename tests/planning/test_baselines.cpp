// The paper's baselines B1 / B2 (Sec. IV-C) on the drawer: both validated, the hand on the handle at every
// waypoint (the closed chain of Eq. (2) by IK), B2 collision-free at every waypoint by construction; the analytic
// UR arm IK continuous and deterministic; the door's lever turned before its hinge moves; bad inputs.
#include <catch2/catch.hpp>

#include "vkc/planning/baselines.hpp"

using namespace vkc;

TEST_CASE("baselines: B1 and B2 pull the drawer with the hand on the handle at every waypoint",
          "[planning][baselines]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(setup.ok);
  for (BaselineMethod method : {BaselineMethod::B1, BaselineMethod::B2}) {
    const BaselineTaskResult r = planTaskBaseline(setup, method);
    CAPTURE(toString(method), r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    CHECK(r.reach.validation.valid);
    CHECK(r.act.validation.valid);
    CHECK(r.act.steps_feasible);
    CHECK(r.act.failed_step == -1);
    REQUIRE(r.trajectory.rows() == 2 * 30 - 1);
    const PlanningProblem act = actProblem(setup, r.grasped);
    Data d(act.model);
    const int frame = act.model.linkIndex(act.closed_chains.front().link);
    CollisionScene cs = makeCollisionScene(act);
    for (int t = 0; t < r.act.trajectory.rows(); ++t) {
      CAPTURE(t);
      forwardKinematics(act.model, d, r.act.trajectory.row(t).transpose());
      CHECK(poseError<double>(act.closed_chains.front().pose, d.link_poses[frame]).norm() < 1e-4);
      cs.update(act.model, d);
      if (method == BaselineMethod::B2) CHECK_FALSE(cs.isColliding());
    }
    const int g = act.model.qIndex(act.joint_goals.front().joint);
    CHECK(std::abs(r.act.trajectory(r.act.trajectory.rows() - 1, g) - 0.6) <= 0.05 + 1e-6);
    // the base moved along the A* path from the reach pose to the "open" pose (an intermediate goal)
    CHECK((r.act.trajectory.row(r.act.trajectory.rows() - 1).head<2>() -
           r.act.goal_configuration.head<2>().transpose())
              .norm() < 1e-6);
  }
}

TEST_CASE("baselines: bad problems give statuses naming the problem", "[planning][baselines]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(setup.ok);
  const PlanningProblem reach = reachProblem(setup);
  {
    const BaselineResult r = planBaselineAct(reach, BaselineMethod::B1);  // no closed chain
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find("closed chain") != std::string::npos);
  }
  {
    PlanningProblem p = reach;
    p.pose_goals.clear();
    const BaselineResult r = planBaselineReach(p);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find("pose goal") != std::string::npos);
  }
  const BaselineResult reached = planBaselineReach(reach);
  REQUIRE(reached.status == PlanStatus::Success);
  const VkcState grasped =
      graspedState(setup, reached.model_trajectory.row(reached.model_trajectory.rows() - 1).transpose());
  {
    PlanningProblem act = actProblem(setup, grasped);
    act.joint_goals.push_back(act.joint_goals.front());
    const BaselineResult r = planBaselineAct(act, BaselineMethod::B2);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.find("exactly one joint goal") != std::string::npos);
  }
  {
    PlanningProblem act = actProblem(setup, grasped);
    act.joint_goals.front().joint = "no_such_joint";
    const BaselineResult r = planBaselineAct(act, BaselineMethod::B1);
    CHECK(r.status == PlanStatus::GoalJointNotInChain);
    CHECK(r.reason.find("no_such_joint") != std::string::npos);
  }
}

TEST_CASE("baselines: the analytic UR arm IK moves the arm continuously and deterministically",
          "[planning][baselines]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(setup.ok);
  BaselineOptions o;
  REQUIRE(o.arm_solver == BaselineArmSolver::AnalyticUr);
  for (BaselineMethod method : {BaselineMethod::B1, BaselineMethod::B2}) {
    const BaselineTaskResult r = planTaskBaseline(setup, method, o);
    CAPTURE(toString(method), r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    const PlanningProblem act = actProblem(setup, r.grasped);
    const UrIkGeometry g = urIkGeometry(act.model);
    Data d(act.model);
    const int frame = act.model.linkIndex(act.closed_chains.front().link);
    double worst_step = 0.0;
    for (int t = 0; t < r.act.trajectory.rows(); ++t) {
      forwardKinematics(act.model, d, r.act.trajectory.row(t).transpose());
      // the analytic IK meets the closed chain far tighter than the numerical IK's 1e-5
      CHECK(poseError<double>(act.closed_chains.front().pose, d.link_poses[frame]).norm() < 1e-3);
      if (t > 0)
        for (int i = 0; i < 6; ++i)
          worst_step = std::max(worst_step, std::abs(r.act.trajectory(t, g.q_index[i]) -
                                                     r.act.trajectory(t - 1, g.q_index[i])));
    }
    CHECK(worst_step <= o.velocity_limit);  // no branch switch: every arm step within Eq. (5)'s per-step limit
    const BaselineTaskResult again = planTaskBaseline(setup, method, o);
    CHECK(again.act.trajectory == r.act.trajectory);  // deterministic
  }
  // the numerical arm IK is still available (arms that are not a UR) and still pulls the drawer
  o.arm_solver = BaselineArmSolver::Numerical;
  CHECK(planTaskBaseline(setup, BaselineMethod::B1, o).status == PlanStatus::Success);
}

TEST_CASE("baselines: the door's lever is turned past its unlatch value before the hinge or the base moves",
          "[planning][baselines]") {
  const Scene scene = doorRoomScene();
  const std::vector<Eigen::Vector3d> starts = sampleStarts(scene, "open_door", 1, 2021);
  REQUIRE(starts.size() == 1);
  const TaskSetup setup = setupTask(scene, "open_door", starts.front());
  REQUIRE(setup.ok);
  for (BaselineMethod method : {BaselineMethod::B1, BaselineMethod::B2}) {
    const BaselineTaskResult r = planTaskBaseline(setup, method);
    CAPTURE(toString(method), r.reason);
    REQUIRE(r.reach.status == PlanStatus::Success);
    const PlanningProblem act = actProblem(setup, r.grasped);
    REQUIRE(act.latches.size() == 1);
    const JointLatch& l = act.latches.front();
    const int hi = act.model.qIndex(l.latched_joint), ki = act.model.qIndex(l.key_joint);
    const Eigen::MatrixXd& q = r.act.trajectory;
    REQUIRE(q.rows() >= 6);  // past the lever turn: 0.6 rad at 0.25 per waypoint, 3 waypoints
    for (int t = 1; t <= 3; ++t) {
      CAPTURE(t);
      CHECK(q(t, ki) == Approx(std::min(0.6, 0.2 * t)).margin(1e-12));
      CHECK(q(t, hi) == q(0, hi));
      CHECK(q.row(t).head<3>() == q.row(0).head<3>());  // the base waits while the lever turns
    }
    for (int t = 0; t < q.rows(); ++t) {
      CAPTURE(t);
      if (std::abs(q(t, hi) - l.closed_value) > l.play) CHECK(q(t, ki) >= l.unlatch_angle + 0.1 - 1e-12);
    }
    CHECK(r.act.validation.reason.find("latch") == std::string::npos);
  }
}

TEST_CASE("baselines: bad options name the field", "[planning][baselines]") {
  BaselineOptions o;
  CHECK(validateBaselineOptions(o).empty());
  o.latch_key_step = 0.0;
  CHECK(validateBaselineOptions(o).find("options.latch_key_step") != std::string::npos);
  o = {};
  o.latch_key_margin = -1.0;
  CHECK(validateBaselineOptions(o).find("options.latch_key_margin") != std::string::npos);
  o = {};
  o.ur_ik.singular_epsilon = std::nan("");
  CHECK(validateBaselineOptions(o).find("options.ur_ik.singular_epsilon") != std::string::npos);
  o = {};
  o.ur_ik.verify_tolerance = 0.0;
  CHECK(validateBaselineOptions(o).find("options.ur_ik.verify_tolerance") != std::string::npos);
}
