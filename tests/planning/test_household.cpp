// The six household tasks of Sec. IV-D (householdScene()) as action sequences: the actions each task becomes
// (sceneTaskActions(), placementOn()), the goal-configuration clearance the stages rely on, and the tasks that
// plan and validate from their nominal start.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "vkc/planning/task_plan.hpp"

using namespace vkc;

namespace {

// No wall-time limits: the outcome must not depend on the machine's speed (see test_tasks.cpp).
PlannerOptions householdOptions() {
  PlannerOptions o;
  o.time_limit = 1e6;
  o.sco.max_time = 1e6;
  return o;
}

// The value of a column of a sequence's joined trajectory at its last row.
double lastValue(const SequenceResult& r, const std::string& joint) {
  const auto it = std::find(r.joint_names.begin(), r.joint_names.end(), joint);
  REQUIRE(it != r.joint_names.end());
  return r.trajectory(r.trajectory.rows() - 1, it - r.joint_names.begin());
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

TEST_CASE("household: the fridge, the cabinet behind the chair and the low drawer plan and validate from their "
          "nominal starts",
          "[planning][household]") {
  const Scene s = householdScene();
  const PlannerOptions options = householdOptions();
  for (const char* name : {"open_fridge", "open_cabinet", "open_low_drawer"}) {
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
