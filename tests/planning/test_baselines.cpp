// The paper's baselines B1 / B2 (Sec. IV-C) on the drawer: both validated, the hand on the handle at every
// waypoint (the closed chain of Eq. (2) by IK), B2 collision-free at every waypoint by construction; bad inputs.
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
