// The paper's baselines B1 / B2 (Sec. IV-C) on the drawer: both validated, the hand on the handle at every
// waypoint (the closed chain of Eq. (2) by IK), B2 collision-free at every waypoint by construction; the analytic
// UR arm IK continuous and deterministic; the door's lever turned before its hinge moves; the intermediate base poses
// drawn from the scene's hand-given reach and final regions; bad inputs.
#include <catch2/catch.hpp>

#include <tuple>

#include "vkc/planning/baselines.hpp"
#include "vkc/planning/task_plan.hpp"
#include "untimed_options.hpp"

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
    // the base moved along its planned motion from the reach pose to the "open" pose (an intermediate goal, a joint
    // goal of that plan within 1e-3 per joint)
    CHECK((r.act.trajectory.row(r.act.trajectory.rows() - 1).head<2>() -
           r.act.goal_configuration.head<2>().transpose())
              .norm() < 2e-3);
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
  o = {};
  o.act_base_lag = 0.1;
  CHECK(validateBaselineOptions(o).find("options.act_base_lag") != std::string::npos);
}

TEST_CASE("baselines: the act's base waits while the key turns, then follows its path at (k / m)^lag",
          "[planning][baselines]") {
  const Eigen::MatrixXd path = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);  // uniform along a 4 m path
  Eigen::MatrixXd b = path;
  detail::baselineHoldBase(b, 0, 2.0);  // no wait, lag 2: 4 (t / 4)^2
  CHECK(b(1, 0) == Approx(0.25));
  CHECK(b(2, 0) == Approx(1.0));
  CHECK(b(3, 0) == Approx(2.25));
  CHECK(b(4, 0) == Approx(4.0));
  b = path;
  detail::baselineHoldBase(b, 1);  // held through waypoint 1, then uniform over the three left
  CHECK(b(1, 0) == 0.0);
  CHECK(b(2, 0) == Approx(4.0 / 3.0));
  CHECK(b(3, 0) == Approx(8.0 / 3.0));
  CHECK(b(4, 0) == Approx(4.0));
  b = path;
  detail::baselineHoldBase(b, 0);  // no wait, lag 1: unchanged
  CHECK(b == path);
}

TEST_CASE("baselines: the act's base motion is planned with the door open and the drawer closed, as the authors' "
          "moveBase()",
          "[planning][baselines]") {
  // the door: the robot alone, the arm as at the reach's start, the door at its goal; every waypoint of the motion
  // is collision-free with the door open, from the grasp to the open base pose
  const Scene scene = doorRoomScene();
  const TaskSetup setup = setupTask(scene, "open_door", sampleStarts(scene, "open_door", 1, 2021).front());
  REQUIRE(setup.ok);
  BaselineOptions o = withTaskRegions(BaselineOptions{}, sceneTask(scene, "open_door"));
  const BaselineResult reach = planBaselineReach(reachProblem(setup), o);
  REQUIRE(reach.status == PlanStatus::Success);
  const Eigen::VectorXd q_start = reach.model_trajectory.row(0).transpose(),
                        q_grasp = reach.model_trajectory.row(reach.model_trajectory.rows() - 1).transpose();
  const Eigen::Vector3d to(5.7, -0.25, 0.0);  // the door room's final region's centre
  std::string why;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const Eigen::MatrixXd b = detail::baselineBaseMotion(setup, q_start, q_grasp, o, to, 30, deadline, why);
  CAPTURE(why);
  REQUIRE(b.rows() == 30);
  const Model& fm = setup.state.model;
  const std::vector<std::string>& bj = setup.state.base_joints;
  CHECK(b(0, 0) == Approx(q_grasp[fm.qIndex(bj[0])]).margin(1e-9));
  CHECK(b(0, 1) == Approx(q_grasp[fm.qIndex(bj[1])]).margin(1e-9));
  CHECK((b.row(29).transpose() - to).cwiseAbs().maxCoeff() <= 1e-3 + 1e-9);
  Eigen::VectorXd q = q_grasp;
  for (const std::string& a : setup.robot.arm_joints) q[fm.qIndex(a)] = q_start[fm.qIndex(a)];
  q[fm.qIndex("door_hinge")] = 1.5;
  const PlanningProblem open = stageProblem(setup, setup.state.withConfiguration(q), setup.robot.ee_link);
  CollisionScene cs = makeCollisionScene(open);
  Data d(open.model);
  for (int t = 0; t < 30; ++t) {
    CAPTURE(t);
    Eigen::VectorXd x = open.start;
    for (int k = 0; k < 3; ++k) x[open.model.qIndex(open.base_joints[k])] = b(t, k);
    forwardKinematics(open.model, d, x);
    cs.update(open.model, d);
    CHECK_FALSE(cs.isColliding(o.validation.penetration_tolerance));
  }
  // the drawer: pulled out it overlaps the robot at the grasp, so the motion is planned with it closed (and found)
  const Scene drawer = drawerRoomScene();
  const TaskSetup ds = setupTask(drawer, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(ds.ok);
  const BaselineResult dr =
      planBaselineReach(reachProblem(ds), withTaskRegions(BaselineOptions{}, sceneTask(drawer, "open_drawer")));
  REQUIRE(dr.status == PlanStatus::Success);
  const Eigen::VectorXd dq = dr.model_trajectory.row(dr.model_trajectory.rows() - 1).transpose();
  const std::vector<std::string>& dj = ds.state.base_joints;
  const Eigen::Vector3d dto(dq[ds.state.model.qIndex(dj[0])] - 0.6, dq[ds.state.model.qIndex(dj[1])],
                            dq[ds.state.model.qIndex(dj[2])]);
  const Eigen::MatrixXd db =
      detail::baselineBaseMotion(ds, dr.model_trajectory.row(0).transpose(), dq, o, dto, 30, deadline, why);
  CAPTURE(why);
  CHECK(db.rows() == 30);
}

TEST_CASE("baselines: sampleBaseRegion draws uniformly inside a turned region, deterministically",
          "[planning][baselines]") {
  BaseRegion r;
  r.center = Eigen::Vector2d(1.0, -2.0);
  r.half_extent = Eigen::Vector2d(0.4, 0.1);
  r.yaw = 0.5;
  r.free_yaw = true;
  std::mt19937 rng(3), again(3);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d b = sampleBaseRegion(r, rng, 0.3);
    CHECK(b == sampleBaseRegion(r, again, 0.3));  // the same seed, the same draws
    REQUIRE(inBaseRegion(r, b, 0.3));
    const Eigen::Vector2d d = b.head<2>() - r.center;  // in the region's axes
    const Eigen::Vector3d local(std::cos(r.yaw) * d.x() + std::sin(r.yaw) * d.y(),
                                -std::sin(r.yaw) * d.x() + std::cos(r.yaw) * d.y(), b.z() - r.yaw);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  // the draws fill the region: within 2 % of each side
  CHECK(lo.x() == Approx(-0.4).margin(0.008));
  CHECK(hi.x() == Approx(0.4).margin(0.008));
  CHECK(lo.y() == Approx(-0.1).margin(0.002));
  CHECK(hi.y() == Approx(0.1).margin(0.002));
  CHECK(lo.z() == Approx(-0.3).margin(0.006));
  CHECK(hi.z() == Approx(0.3).margin(0.006));
  // outside: 0.05 m past the long side in the region's own axes, or turned past the spread
  const Eigen::Vector2d out = r.center + Eigen::Vector2d(std::cos(r.yaw), std::sin(r.yaw)) * 0.45;
  CHECK_FALSE(inBaseRegion(r, Eigen::Vector3d(out.x(), out.y(), r.yaw), 0.3));
  CHECK_FALSE(inBaseRegion(r, Eigen::Vector3d(r.center.x(), r.center.y(), r.yaw + 0.31), 0.3));
  CHECK(inBaseRegion(r, Eigen::Vector3d(r.center.x(), r.center.y(), r.yaw + 2 * M_PI), 0.3));  // modulo 2 pi
  r.free_yaw = false;  // a fixed heading: the region's yaw exactly
  CHECK(sampleBaseRegion(r, rng, 0.3).z() == r.yaw);
}

TEST_CASE("baselines: the scene files declare the reach and final regions of Fig. 4e/4m", "[planning][baselines]") {
  const Scene door_room = doorRoomScene(), drawer_room = drawerRoomScene();
  const SceneTask& door = sceneTask(door_room, "open_door");
  const SceneTask& drawer = sceneTask(drawer_room, "open_drawer");
  REQUIRE(door.regions.count("reach") == 1);
  REQUIRE(door.regions.count("final") == 1);
  CHECK(door.regions.at("reach").center.isApprox(Eigen::Vector2d(4.2, -0.35)));
  CHECK(door.regions.at("final").center.isApprox(Eigen::Vector2d(5.7, -0.25)));
  CHECK(drawer.regions.at("reach").center.isApprox(Eigen::Vector2d(3.2, 2.5)));
  CHECK(drawer.regions.at("final").center.isApprox(Eigen::Vector2d(2.65, 2.5)));
  for (const SceneTask* t : {&door, &drawer})
    for (const auto& [name, r] : t->regions) {
      CAPTURE(t->name, name);
      CHECK_FALSE(r.free_yaw);  // the authors' fixed heading, facing the object
      CHECK(r.yaw == 0.0);
    }
  const BaselineOptions o = withTaskRegions({}, door);
  REQUIRE(o.reach_region);
  REQUIRE(o.final_region);
  CHECK(o.final_region->half_extent.isApprox(Eigen::Vector2d(0.2, 0.15)));
  CHECK_FALSE(withTaskRegions({}, SceneTask{}).reach_region);  // no regions: whole-chain IK stays
}

TEST_CASE("baselines: the authors' rooms hold their corridors, starts and reachable regions",
          "[planning][baselines]") {
  // door_room_authors.json / drawer_room_authors.json: the authors' benchmark rooms (tutorial 06 --door-scene,
  // --drawer-scene). The starts lie where their room leaves space: the door's before its corridor (x <= -0.5), the
  // drawer's at the ends of the big table (x 0..2.25, y 0.875..4.125: a base there collides and is not drawn); the
  // first draws of the regions reach the handle collision-free by the analytic arm IK, as the files' comments say.
  const Scene door = loadScene(modelPath("scenes/door_room_authors.json"));
  const Scene drawer = loadScene(modelPath("scenes/drawer_room_authors.json"));
  const std::vector<Eigen::Vector3d> door_starts = sampleStarts(door, "open_door", 6, 2021);
  const std::vector<Eigen::Vector3d> drawer_starts = sampleStarts(drawer, "open_drawer", 6, 2021);
  REQUIRE(door_starts.size() == 6);
  REQUIRE(drawer_starts.size() == 6);
  for (const Eigen::Vector3d& s : door_starts) CHECK(s.x() <= -0.5);
  for (const Eigen::Vector3d& s : drawer_starts) {
    CAPTURE(s.transpose());
    CHECK((s.y() < 0.875 || s.y() > 4.125));
  }
  const auto far = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (const auto& [scene, task, start] : {std::tuple{&door, "open_door", door_starts[0]},
                                           std::tuple{&drawer, "open_drawer", drawer_starts[0]}}) {
    CAPTURE(task);
    const PlanningProblem reach = reachProblem(setupTask(*scene, task, start));
    CollisionScene cs = makeCollisionScene(reach);
    const BaselineOptions o = withTaskRegions({}, sceneTask(*scene, task));
    REQUIRE(o.reach_region);
    int draw = -1;
    const GoalConfigurationResult g = detail::baselineReachBasePose(reach, cs, o, far, draw);
    CHECK(g.found);
    CHECK(draw >= 0);
  }
  // a start inside the start region but on the big table collides: the table is where theirs is
  CHECK_FALSE(setupTask(drawer, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0)).ok);
}

TEST_CASE("baselines: with the scene's regions B1 and B2 stand where the regions say, deterministically",
          "[planning][baselines]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(setup.ok);
  const BaselineOptions o = withTaskRegions({}, sceneTask(scene, "open_drawer"));
  for (BaselineMethod method : {BaselineMethod::B1, BaselineMethod::B2}) {
    const BaselineTaskResult r = planTaskBaseline(setup, method, o);
    CAPTURE(toString(method), r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    REQUIRE(r.reach.region_draw >= 0);  // the region path, not whole-chain IK
    REQUIRE(r.act.region_draw >= 0);
    const Eigen::Vector3d reach_base = r.reach.goal_configuration.head<3>(), open_base = r.act.goal_configuration.head<3>();
    CHECK(inBaseRegion(*o.reach_region, reach_base, o.region_yaw_spread));
    CHECK(inBaseRegion(*o.final_region, open_base, o.region_yaw_spread));
    // the reach stage ends, and the act stage starts, at the drawn reach pose; the act stage ends at the drawn one
    CHECK((r.reach.trajectory.bottomRows<1>().leftCols<3>().transpose() - reach_base).norm() < 1e-9);
    CHECK((r.act.trajectory.topRows<1>().leftCols<3>().transpose() - reach_base).norm() < 1e-9);
    CHECK((r.act.trajectory.bottomRows<1>().leftCols<2>().transpose() - open_base.head<2>()).norm() < 1e-6);
    // the hand at the grasp at the drawn reach pose (the analytic arm IK)
    const PlanningProblem reach = reachProblem(setup);
    Data d(reach.model);
    forwardKinematics(reach.model, d, r.reach.goal_configuration);
    CHECK(poseError<double>(reach.pose_goals.front().pose, d.link_poses[reach.model.linkIndex(reach.pose_goals.front().link)])
              .norm() < 1e-3);
    const BaselineTaskResult again = planTaskBaseline(setup, method, o);
    CHECK(again.trajectory == r.trajectory);  // deterministic for a seed
  }
  BaselineOptions other = o;
  other.region_seed = o.region_seed + 10;
  const BaselineResult a = planBaselineReach(reachProblem(setup), o), b = planBaselineReach(reachProblem(setup), other);
  REQUIRE(a.region_draw >= 0);
  REQUIRE(b.region_draw >= 0);
  CHECK((a.goal_configuration.head<2>() - b.goal_configuration.head<2>()).norm() > 1e-3);  // another seed, another pose
  CHECK(planBaselineReach(reachProblem(setup)).region_draw == -1);  // without regions: whole-chain IK
}

TEST_CASE("baselines: the door's drawn base poses lie in the door room's regions", "[planning][baselines]") {
  const Scene scene = doorRoomScene();
  const TaskSetup setup = setupTask(scene, "open_door", sampleStarts(scene, "open_door", 1, 2021).front());
  REQUIRE(setup.ok);
  const BaselineOptions o = withTaskRegions({}, sceneTask(scene, "open_door"));
  const BaselineTaskResult r = planTaskBaseline(setup, BaselineMethod::B1, o);
  CAPTURE(r.reason);
  REQUIRE(r.reach.status == PlanStatus::Success);
  CHECK(inBaseRegion(*o.reach_region, r.reach.goal_configuration.head<3>(), o.region_yaw_spread));
  REQUIRE(r.act.region_draw >= 0);
  CHECK(inBaseRegion(*o.final_region, r.act.goal_configuration.head<3>(), o.region_yaw_spread));
  CHECK(r.act.goal_configuration.x() > 5.05);  // the final pose is through the doorway (the wall's far face)
}

TEST_CASE("baselines: a region without a feasible pose fails the stage, and bad regions name the field",
          "[planning][baselines]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(setup.ok);
  BaselineOptions o;
  BaseRegion far;  // 3.5 m from the drawer: out of the arm's reach
  far.center = Eigen::Vector2d(0.5, 2.5);
  far.free_yaw = false;
  o.reach_region = far;
  o.region_draws = 3;
  const BaselineResult r = planBaselineReach(reachProblem(setup), o);
  CHECK(r.status == PlanStatus::GoalUnreachable);
  CHECK(r.reason.find("none of 3 base poses drawn from the reach region") != std::string::npos);
  o.region_draws = 0;
  CHECK(validateBaselineOptions(o).find("options.region_draws") != std::string::npos);
  o = {};
  o.region_yaw_spread = 4.0;
  CHECK(validateBaselineOptions(o).find("options.region_yaw_spread") != std::string::npos);
  o = {};
  far.half_extent = Eigen::Vector2d(-0.1, 0.0);
  o.final_region = far;
  CHECK(validateBaselineOptions(o).find("options.final_region") != std::string::npos);
}

TEST_CASE("baselines: arm_any_free_solution keeps every B1 waypoint collision-free, as the authors' arm IK does",
          "[planning][baselines]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(setup.ok);
  BaselineOptions o = withTaskRegions({}, sceneTask(scene, "open_drawer"));
  o.arm_any_free_solution = true;
  const BaselineTaskResult r = planTaskBaseline(setup, BaselineMethod::B1, o);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  const PlanningProblem act = actProblem(setup, r.grasped);
  Data d(act.model);
  CollisionScene cs = makeCollisionScene(act);
  for (int t = 0; t < r.act.trajectory.rows(); ++t) {
    CAPTURE(t);
    forwardKinematics(act.model, d, r.act.trajectory.row(t).transpose());
    cs.update(act.model, d);
    CHECK_FALSE(cs.isColliding());
  }
  // on the door every analytic solution collides with the door frame part way through the swing: B1 now stops there
  const Scene door = doorRoomScene();
  const TaskSetup ds = setupTask(door, "open_door", sampleStarts(door, "open_door", 1, 2021).front());
  BaselineOptions od = withTaskRegions({}, sceneTask(door, "open_door"));
  od.arm_any_free_solution = true;
  const BaselineTaskResult rd = planTaskBaseline(ds, BaselineMethod::B1, od);
  CHECK(rd.status == PlanStatus::NotConverged);
  CHECK(rd.act.failed_step > 3);  // after the lever turned
  CHECK(rd.reason.find("every analytic IK solution collides") != std::string::npos);
}

TEST_CASE("baselineStagePlanner: a sequence planned stage by stage as B1 gives planTaskBaseline()'s motion",
          "[planning][baselines]") {
  // the drawer of Sec. IV-C as grasp + operate, every stage by the baseline (whole-chain IK poses, no regions), on
  // the same IK seed as planTaskBaseline(): the reach and act stages are the same motion; the retreat follows
  const Scene scene = drawerRoomScene();
  const Eigen::Vector3d start = sceneTask(scene, "open_drawer").start.nominal;
  PlannerOptions stage;
  stage.time_limit = 30.0;
  BaselineOptions b;
  b.time_limit = 30.0;
  b.ik = stage.ik;
  b.optimize_act_base = false;  // the stage planner's act has no task setup: both take the A* base path
  const BaselineTaskResult task = planTaskBaseline(setupTask(scene, "open_drawer", start), BaselineMethod::B1, b);
  CAPTURE(task.reason);
  REQUIRE(task.status == PlanStatus::Success);
  SequenceSetup setup = setupSequence(scene, start);
  setup.objects_in_grid = false;  // planTaskBaseline()'s A* grid holds the obstacles only
  setup.stage_planner = baselineStagePlanner(BaselineMethod::B1, b);
  const SequenceResult r =
      planSequence(setup, {grasp("drawer_cabinet"), operate("drawer_cabinet", "drawer_joint", 0.6)}, stage);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(r.validation.valid);
  REQUIRE(r.trajectory.rows() >= task.trajectory.rows());
  for (std::size_t c = 0; c < task.joint_names.size(); ++c) {
    const auto it = std::find(r.joint_names.begin(), r.joint_names.end(), task.joint_names[c]);
    REQUIRE(it != r.joint_names.end());
    CAPTURE(task.joint_names[c]);
    CHECK((r.trajectory.topRows(task.trajectory.rows()).col(it - r.joint_names.begin()) -
           task.trajectory.col(static_cast<Eigen::Index>(c)))
              .cwiseAbs()
              .maxCoeff() < 1e-9);
  }
  CHECK(r.actions.back().stages.back().name == "retreat");
}

TEST_CASE("baselines: B2 pushes the door on when the arm collides (Both, Authors); Shrink holds it; B1 stops where "
          "every arm solution collides",
          "[planning][baselines]") {
  // the first start of tutorial 06 with its draws (seed 2021): with the refinement the authors' sampleArmPose2 makes
  // (a colliding IK solution moves the door a tenth of a step further) B2 reaches the door's goal with every
  // waypoint collision-free; shrinking the step instead holds the door where the base runs into it
  const Scene door = doorRoomScene();
  const TaskSetup ds = setupTask(door, "open_door", sampleStarts(door, "open_door", 1, 2021).front());
  REQUIRE(ds.ok);
  BaselineOptions o = withTaskRegions({}, sceneTask(door, "open_door"));
  o.region_seed = 2021;
  o.ik.seed = 2021;
  const BaselineTaskResult advance = planTaskBaseline(ds, BaselineMethod::B2, o);
  CAPTURE(advance.reason);
  REQUIRE(advance.act.steps_feasible);
  CHECK(advance.act.colliding_waypoints == 0);
  const PlanningProblem act = actProblem(ds, advance.grasped);
  const int hinge = act.model.qIndex("door_hinge");
  const Eigen::MatrixXd& tr = advance.act.trajectory;
  CHECK(tr(tr.rows() - 1, hinge) == Approx(1.5).margin(1e-9));
  bool pushed_on = false;  // some step longer than the plain remaining / steps-left step
  for (int t = 1; t < tr.rows(); ++t) {
    CHECK(tr(t, hinge) >= tr(t - 1, hinge));  // the door never moves back
    const double plain = (1.5 - tr(t - 1, hinge)) / (tr.rows() - t);
    pushed_on = pushed_on || tr(t, hinge) - tr(t - 1, hinge) > plain + 1e-9;
  }
  CHECK(pushed_on);
  // validation still fails it (the arm switches branch between waypoints, Eq. (5)): the paper's B2 failures
  CHECK(advance.status == PlanStatus::NotConverged);
  CHECK(advance.act.validation.reason.find("velocity limit exceeded") != std::string::npos);

  o.b2_refinement = B2Refinement::Shrink;
  const BaselineTaskResult shrink = planTaskBaseline(ds, BaselineMethod::B2, o);
  CHECK_FALSE(shrink.act.steps_feasible);
  CHECK(shrink.act.failed_step > 3);

  o.b2_refinement = B2Refinement::Authors;  // as the default here: the first longer step clears the door
  const BaselineTaskResult authors = planTaskBaseline(ds, BaselineMethod::B2, o);
  REQUIRE(authors.act.steps_feasible);
  CHECK(authors.act.colliding_waypoints == 0);

  o.b2_refinement = B2Refinement::Both;
  const BaselineTaskResult b1 = planTaskBaseline(ds, BaselineMethod::B1, o);
  CHECK_FALSE(b1.act.steps_feasible);
  CHECK(b1.reason.find("every analytic IK solution collides") != std::string::npos);
  // the nearest solution taken collision or not: the whole trajectory exists, and its colliding waypoints are counted
  o.arm_any_free_solution = false;
  const BaselineTaskResult b1_nearest = planTaskBaseline(ds, BaselineMethod::B1, o);
  REQUIRE(b1_nearest.act.steps_feasible);
  CHECK(b1_nearest.act.colliding_waypoints > 0);
  CHECK(b1_nearest.act.colliding_waypoints < b1_nearest.act.trajectory.rows());
}

TEST_CASE("planner: an act's goal seeds with the base following the object keep it on the pull's line, in the "
          "authors' drawer corridor", "[planning][planner]") {
  // the authors' drawer room, tutorial 06's start 6 and seed (one try, no pull): the reach ends sideways at x 3.10
  // in the 1.25 m corridor; pulling the drawer 0.6 m moves the cabinet's frame 0.6 m from the hand, and a
  // whole-chain IK solution moves the base by all of it into the table behind (x 2.50), so the drawn seeds gave one
  // turned placement (yaw 3.7 rad off) and the act failed its closed chain
  const Scene drawer = loadScene(modelPath("scenes/drawer_room_authors.json"));
  const Eigen::Vector3d start = sampleStarts(drawer, "open_drawer", 7, 2021).at(6);
  const TaskSetup setup = setupTask(drawer, "open_drawer", start);
  REQUIRE(setup.ok);
  // (without the following seeds the act failed in the GCC build; whether it does depends on the rounding of the
  // drawn IK solutions, so that is not asserted)
  {
    PlannerOptions o = testing::untimedOptions();  // the sanitized build at load hit the default time limit here
    o.goal_attraction_weight = 0.0;
    o.attempts = 1;
    o.ik.seed = 2021 + 1000u * 6;
    o.act_follow_seeds = 4;
    const TaskPlanResult r = planTask(setup, o, 1);
    CAPTURE(r.reason);
    REQUIRE(r.reach.status == PlanStatus::Success);
    CHECK(r.status == PlanStatus::Success);
    const PlanningProblem act = actProblem(setup, r.grasped);
    CollisionScene cs = makeCollisionScene(act);
    const std::vector<Eigen::VectorXd> seeds =
        detail::followingActSeeds(act, cs, 4, std::chrono::steady_clock::time_point::max());
    REQUIRE(!seeds.empty());
    CHECK(seeds.size() <= 4);
    int ix = -1, iy = -1, iyaw = -1;
    detail::planarBaseIndices(act, ix, iy, iyaw);
    Data d(act.model);
    double last_x = -1e9;
    for (const Eigen::VectorXd& q : seeds) {
      // the base moved back along x only (the pull's line), by 0.2 .. 0.6 m, its yaw kept; the closed chain holds
      CHECK(q[iy] == Approx(act.start[iy]).margin(1e-9));
      CHECK(q[iyaw] == Approx(act.start[iyaw]).margin(1e-9));
      const double back = act.start[ix] - q[ix];
      CHECK(back >= 0.12 - 1e-9);
      CHECK(back <= 0.6 + 1e-9);
      CHECK(q[ix] > last_x);  // the largest shift first
      last_x = q[ix];
      forwardKinematics(act.model, d, q);
      const ClosedChainSpec& cc = act.closed_chains.front();
      CHECK(poseError<double>(cc.pose, d.link_poses[act.model.linkIndex(cc.link)]).cwiseAbs().maxCoeff() < 1e-6);
      cs.update(act.model, d);
      CHECK_FALSE(cs.isColliding(0.0));
    }
  }
}
