// replan() (issue #20): warm-started replanning on the small programmatic VKC, with a moved start, a shifted plan
// and a moved obstacle, and its bad input.
#include <catch2/catch.hpp>

#include "mini_vkc.hpp"
#include "untimed_options.hpp"
#include "vkc/planning/replan.hpp"

#include <memory>

using namespace vkc;

namespace {

// The mini VKC swinging its shoulder to 1 rad, a box 4 cm below the hand's start (contacts from the first
// waypoint on: within d_safe + buffer = 5 cm).
PlanningProblem replanProblem() {
  PlanningProblem p = testing::miniJointGoalProblem();
  Data d(p.model);
  forwardKinematics(p.model, d, p.start);
  Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
  box.translation() = d.link_poses[p.model.linkIndex("hand")].translation() - Eigen::Vector3d(0.0, 0.0, 0.19);
  p.obstacles.push_back({"box", box, {Geometry{Shape::box(0.2, 0.2, 0.2), Eigen::Isometry3d::Identity(), "box"}}});
  return p;
}

PlannerOptions replanOptions() {
  PlannerOptions o = testing::untimedOptions();
  o.steps = 15;
  return o;
}

}  // namespace

TEST_CASE("replan: the warm start shifts the previous plan and fades the start offset out", "[planning][replan]") {
  Eigen::MatrixXd prev(3, 2);
  prev << 0, 10, 1, 11, 2, 12;
  const Eigen::MatrixXd w = shiftedWarmStart(prev, Eigen::Vector2d(0.5, 11.0), 1);
  // shifted rows (1, 11), (2, 12), (2, 12); offset (0.5, 11) - (1, 11) = (-0.5, 0) with weights 1, 0.5, 0
  Eigen::MatrixXd expected(3, 2);
  expected << 0.5, 11, 1.75, 12, 2, 12;
  CHECK((w - expected).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((shiftedWarmStart(prev, prev.row(0).transpose(), 0) - prev).cwiseAbs().maxCoeff() == 0.0);
  CHECK_THROWS_AS(shiftedWarmStart(prev, Eigen::Vector2d(0, 0), 3), InvalidArgument);
}

TEST_CASE("replan: a start moved by 5 cm re-optimizes the previous plan without IK or A*", "[planning][replan]") {
  const PlanningProblem p = replanProblem();
  const PlannerOptions o = replanOptions();
  const PlanResult first = plan(p, o);
  CAPTURE(first.reason);
  REQUIRE(first.status == PlanStatus::Success);
  Eigen::VectorXd start = p.start;
  start[p.model.qIndex("base_x")] += 0.03;
  start[p.model.qIndex("base_y")] -= 0.04;  // 5 cm
  const PlanResult r = replan(p, first, start, {}, o);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(r.validation.valid);
  CHECK(r.attempts == 1);  // the warm start itself validated
  CHECK(r.timing.ik == 0.0);
  CHECK(r.timing.astar == 0.0);
  CHECK((r.trajectory.row(0).transpose() - start).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(std::abs(r.trajectory(o.steps - 1, p.model.qIndex("shoulder")) - 1.0) <= 0.05 + 1e-6);
  // the warm start's SCO began from ReplanOptions::initial_trust_box (0.02), not the cold plan's 0.2
  REQUIRE_FALSE(r.sco.history.empty());
  CHECK(r.sco.history.front().trust_radius == ReplanOptions{}.initial_trust_box);
  ReplanOptions wide;
  wide.initial_trust_box = o.sco.initial_trust_box_size;
  const PlanResult rw = replan(p, first, start, {}, o, wide);
  REQUIRE_FALSE(rw.sco.history.empty());
  CHECK(rw.sco.history.front().trust_radius == o.sco.initial_trust_box_size);
  // the initialization was the shifted previous plan, not a fresh one
  CHECK((r.initial_trajectory.row(o.steps - 1) - first.trajectory.row(o.steps - 1)).cwiseAbs().maxCoeff() < 1e-12);
  // a cold plan from the same start needs at least as many QP solves
  PlanningProblem moved = p;
  moved.start = start;
  const PlanResult cold = plan(moved, o);
  REQUIRE(cold.status == PlanStatus::Success);
  CAPTURE(r.sco.qp_solves, cold.sco.qp_solves);
  CHECK(r.sco.qp_solves <= cold.sco.qp_solves);
}

TEST_CASE("replan: after 3 executed waypoints, with the obstacle moved by 10 cm", "[planning][replan]") {
  const PlanningProblem p = replanProblem();
  const PlannerOptions o = replanOptions();
  const PlanResult first = plan(p, o);
  REQUIRE(first.status == PlanStatus::Success);
  StaticObstacle box = p.obstacles.front();
  box.pose.translation().x() += 0.1;
  ReplanOptions ro;
  ro.shift_steps = 3;
  const Eigen::VectorXd start = first.trajectory.row(3).transpose();
  const PlanResult r = replan(p, first, start, {box}, o, ro);
  CAPTURE(r.reason);
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(r.validation.valid);
  CHECK((r.trajectory.row(0).transpose() - start).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(std::abs(r.trajectory(o.steps - 1, p.model.qIndex("shoulder")) - 1.0) <= 0.05 + 1e-6);
  // the warm start began where the previous plan was after 3 steps and held its last waypoint
  CHECK((r.initial_trajectory.row(1) - first.trajectory.row(4)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((r.initial_trajectory.row(o.steps - 1) - first.trajectory.row(o.steps - 1)).cwiseAbs().maxCoeff() < 1e-12);
  // the moved box replaced the problem's (one obstacle, at its new place): the validation checked against it
  PlanningProblem moved = p;
  moved.obstacles = {box};
  moved.start = start;
  CollisionScene scene = makeCollisionScene(moved);
  CHECK(validatePlan(moved, r.trajectory, scene, detail::plannerValidationOptions(o)).valid);
}

TEST_CASE("replan: cycles sharing a QpOrderingMemory derive their QP orderings from the last cycle's and plan as "
          "without it, to rounding",
          "[planning][replan]") {
  const PlanningProblem p = replanProblem();
  const PlannerOptions o = replanOptions();
  const PlanResult first = plan(p, o);
  REQUIRE(first.status == PlanStatus::Success);
  ReplanOptions shared, own;
  shared.shift_steps = own.shift_steps = 1;
  shared.qp_ordering_memory = std::make_shared<QpOrderingMemory>();
  PlanResult a = first, b = first;
  for (int cycle = 0; cycle < 4; ++cycle) {
    CAPTURE(cycle);
    const Eigen::VectorXd start = a.trajectory.row(1).transpose();
    a = replan(p, a, start, {}, o, shared);
    b = replan(p, b, start, {}, o, own);
    CAPTURE(a.reason, b.reason);
    REQUIRE(a.status == PlanStatus::Success);
    REQUIRE(b.status == PlanStatus::Success);
    CHECK(a.validation.valid);
    CHECK((a.trajectory - b.trajectory).cwiseAbs().maxCoeff() < 1e-6);
  }
  // every cycle's solver ordered its patterns through the shared memory (at least one analysis per cycle; whether
  // a cycle's order is derived or AMD's depends on its contacts, which tests/optim checks on a known pattern)
  const QpOrderingMemory& mem = *shared.qp_ordering_memory;
  CAPTURE(mem.amd_orderings, mem.reused_orderings);
  CHECK(mem.amd_orderings + mem.reused_orderings >= 4);
}

TEST_CASE("replan: bad input gives InvalidProblem naming the item", "[planning][replan]") {
  const PlanningProblem p = replanProblem();
  const PlannerOptions o = replanOptions();
  PlanResult prev;
  prev.trajectory = Eigen::MatrixXd::Zero(o.steps, p.model.nq());
  for (int t = 0; t < o.steps; ++t) prev.trajectory.row(t) = p.start.transpose();
  struct Case {
    std::string item;
    PlanResult previous;
    Eigen::VectorXd start;
    std::vector<StaticObstacle> obstacles;
    ReplanOptions ro;
  };
  std::vector<Case> cases;
  cases.push_back({"previous.trajectory", PlanResult{}, p.start, {}, {}});
  cases.back().previous.trajectory = Eigen::MatrixXd::Zero(o.steps + 1, p.model.nq());
  cases.push_back({"previous.trajectory", prev, p.start, {}, {}});
  cases.back().previous.trajectory(2, 1) = std::numeric_limits<double>::quiet_NaN();
  cases.push_back({"previous.goal_configuration", prev, p.start, {}, {}});
  cases.back().previous.goal_configuration = Eigen::VectorXd::Zero(2);
  cases.push_back({"new_start", prev, Eigen::VectorXd::Zero(3), {}, {}});
  cases.push_back({"changed_obstacles[0]", prev, p.start, {StaticObstacle{}}, {}});
  cases.push_back({"replan.shift_steps", prev, p.start, {}, {}});
  cases.back().ro.shift_steps = o.steps;
  cases.push_back({"replan.initial_trust_box", prev, p.start, {}, {}});
  cases.back().ro.initial_trust_box = 0.0;
  cases.push_back({"replan.initial_trust_box", prev, p.start, {}, {}});
  cases.back().ro.initial_trust_box = 0.5 * o.sco.min_trust_box_size;
  cases.push_back({"replan.initial_trust_box", prev, p.start, {}, {}});
  cases.back().ro.initial_trust_box = std::numeric_limits<double>::quiet_NaN();
  cases.push_back({"replan.feasible_improve_frac", prev, p.start, {}, {}});
  cases.back().ro.feasible_improve_frac = 1.0;
  cases.push_back({"replan.feasible_improve_frac", prev, p.start, {}, {}});
  cases.back().ro.feasible_improve_frac = -0.1;
  for (const Case& c : cases) {
    const PlanResult r = replan(p, c.previous, c.start, c.obstacles, o, c.ro);
    CAPTURE(c.item, r.reason);
    CHECK(r.status == PlanStatus::InvalidProblem);
    CHECK(r.reason.rfind(c.item + ":", 0) == 0);
  }
}
