// The planner on the paper's Sec. IV-C tasks with the Husky+UR5e: door (turn the lever past its latch and push open
// to 1.5 rad) and drawer (pull 0.6 m), each from seeded starts; success means the INDEPENDENT validation passed.
#include <catch2/catch.hpp>

#include "untimed_options.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/tasks.hpp"

using namespace vkc;

namespace {

void checkTask(const Scene& scene, const std::string& task, const Eigen::Vector3d& start, const std::string& goal_joint,
               double goal) {
  const TaskSetup setup = setupTask(scene, task, start);
  REQUIRE(setup.ok);
  const PlannerOptions options = testing::untimedOptions();
  const TaskPlanResult r = planTask(setup, options);
  CAPTURE(task, start.transpose(), r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(r.reach.validation.valid);
  CHECK(r.act.validation.valid);
  // the one goal holds at the end, the frame never moved (Eq. (2)), limits of Eq. (5) hold, in the scene's names
  const auto it = std::find(r.joint_names.begin(), r.joint_names.end(), goal_joint);
  REQUIRE(it != r.joint_names.end());
  CHECK(std::abs(r.trajectory(r.trajectory.rows() - 1, it - r.joint_names.begin()) - goal) <= 0.05 + 1e-6);
  CHECK(r.act.worst_violation[static_cast<int>(ConstraintType::ClosedChain)] < 1e-2);
  const PlanningProblem act = stageProblem(setup, r.grasped, r.grasped.object(setup.object).root_link);
  Data d(act.model);
  const int frame = act.model.linkIndex(r.grasped.object(setup.object).root_link);
  for (int t = 0; t < r.act.trajectory.rows(); ++t) {
    forwardKinematics(act.model, d, r.act.trajectory.row(t).transpose());
    CHECK((d.link_poses[frame].translation() - r.grasped.object(setup.object).T_world_root.translation()).norm() <
          1e-2);
  }
  for (int t = 0; t + 1 < r.trajectory.rows(); ++t)
    CHECK((r.trajectory.row(t + 1) - r.trajectory.row(t)).cwiseAbs().maxCoeff() <= 0.5 + 1e-4);
  // a latched object (the door, latch.hpp): its key is past the unlatch value wherever the latched joint is open
  for (const JointLatch& l : setup.latches) {
    const auto h = std::find(r.joint_names.begin(), r.joint_names.end(), l.latched_joint);
    const auto k = std::find(r.joint_names.begin(), r.joint_names.end(), l.key_joint);
    REQUIRE(h != r.joint_names.end());
    REQUIRE(k != r.joint_names.end());
    for (int t = 0; t < r.trajectory.rows(); ++t)
      CHECK(latchBranches(l, r.trajectory(t, h - r.joint_names.begin()), r.trajectory(t, k - r.joint_names.begin()))
                .value() <= 1e-3);
  }
  const PlanMetrics m = computeMetrics(r.trajectory, r.roles, true, r.planning_time);
  CHECK(m.base_effort > 0.0);
  CHECK(m.arm_effort > 0.0);
}

}  // namespace

TEST_CASE("tasks: push the door open to 1.5 rad from seeded starts (Sec. IV-C)", "[planning][tasks]") {
  const Scene scene = doorRoomScene();
  REQUIRE(setupTask(scene, "open_door", Eigen::Vector3d(3.5, 0.0, 0.0)).latches.size() == 1);  // the lever's latch
  // (4.19, -3.0, 0.69): from beside the wall; without the goal attraction the reach stage ended with the base
  // beside the door and the act stage failed.
  for (const Eigen::Vector3d& start :
       {Eigen::Vector3d(3.5, 0.0, 0.0), Eigen::Vector3d(4.0, 2.5, -0.5), Eigen::Vector3d(4.19, -3.0, 0.69)})
    checkTask(scene, "open_door", start, "door_hinge", 1.5);
}

TEST_CASE("tasks: pull the drawer 0.6 m from seeded starts (Sec. IV-C)", "[planning][tasks]") {
  const Scene scene = drawerRoomScene();
  for (const Eigen::Vector3d& start : {Eigen::Vector3d(0.5, 2.5, 0.0), Eigen::Vector3d(0.8, 4.0, -0.3)})
    checkTask(scene, "open_drawer", start, "drawer_joint", 0.6);
}

TEST_CASE("tasks: a start in collision is reported, not planned", "[planning][tasks]") {
  const Scene scene = doorRoomScene();
  const TaskSetup setup = setupTask(scene, "open_door", Eigen::Vector3d(4.9, 2.0, 0.0));  // inside the wall
  CHECK_FALSE(setup.ok);
  const TaskPlanResult r = planTask(setup);
  CHECK(r.status == PlanStatus::StartInCollision);
  CHECK(r.reason.find("wall") != std::string::npos);
}

TEST_CASE("tasks: seeded starts are reproducible, inside the start region and collision-free", "[planning][tasks]") {
  const Scene scene = doorRoomScene();
  const std::vector<Eigen::Vector3d> a = sampleStarts(scene, "open_door", 5, 11);
  const std::vector<Eigen::Vector3d> b = sampleStarts(scene, "open_door", 5, 11);
  const std::vector<Eigen::Vector3d> c = sampleStarts(scene, "open_door", 5, 12);
  REQUIRE(a.size() == 5);
  REQUIRE(c.size() == 5);
  const StartRegion& r = sceneTask(scene, "open_door").start;
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(a[k] == b[k]);
    CHECK(a[k].x() >= r.min.x());
    CHECK(a[k].x() <= r.max.x());
    CHECK(a[k].y() >= r.min.y());
    CHECK(a[k].y() <= r.max.y());
    CHECK(a[k].z() >= r.yaw_min);
    CHECK(a[k].z() <= r.yaw_max);
    CHECK(setupTask(scene, "open_door", a[k]).ok);
  }
  CHECK(a[0] != c[0]);
  CHECK_THROWS_WITH(sampleStarts(scene, "no_such_task", 1, 1), Catch::Contains("no_such_task"));
}
