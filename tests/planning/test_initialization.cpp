// Initializations of Sec. IV-B on the small programmatic VKC: Stationary and Interpolated shapes, the A* base path
// around an obstacle, the goal configuration by IK (goal joint held, closed chain met, collision-free), and the
// projection of an initial trajectory onto the closed chain of Eq. (2).
#include <catch2/catch.hpp>

#include "mini_vkc.hpp"
#include "vkc/planning/initialization.hpp"

using namespace vkc;

namespace {

PlanningProblem closedChainProblem() {
  PlanningProblem p;
  p.model = testing::miniVkc();
  p.start = Eigen::VectorXd::Zero(p.model.nq());  // elbow 0: the door's hinge axis is vertical, so turning the
  p.start[p.model.qIndex("hinge")] = 0.1;         // hinge is possible by moving the base around the frame
  Data d(p.model);
  forwardKinematics(p.model, d, p.start);
  p.closed_chains.push_back({"frame", d.link_poses[p.model.linkIndex("frame")]});
  p.joint_goals.push_back({"hinge", 0.8, 0.05});
  return p;
}

double closedChainError(const PlanningProblem& p, const Eigen::VectorXd& q) {
  Data d(p.model);
  forwardKinematics(p.model, d, q);
  return poseError<double>(p.closed_chains.front().pose, d.link_poses[p.model.linkIndex("frame")])
      .cwiseAbs()
      .maxCoeff();
}

}  // namespace

TEST_CASE("initialization: stationary and interpolated trajectories", "[planning][init]") {
  const Eigen::Vector3d a(0.0, 1.0, -1.0), b(1.0, 3.0, -1.0);
  const Eigen::MatrixXd s = stationaryInitialization(a, 4);
  REQUIRE(s.rows() == 4);
  for (int t = 0; t < 4; ++t) CHECK((s.row(t).transpose() - a).norm() == 0.0);
  const Eigen::MatrixXd l = interpolatedInitialization(a, b, 5);
  CHECK((l.row(0).transpose() - a).norm() == 0.0);
  CHECK((l.row(4).transpose() - b).norm() == 0.0);
  CHECK((l.row(2).transpose() - 0.5 * (a + b)).norm() == Approx(0.0).margin(1e-15));
  CHECK_THROWS_WITH(interpolatedInitialization(a, Eigen::Vector2d::Zero(), 5), Catch::Contains("size"));
  CHECK_THROWS_WITH(stationaryInitialization(a, 1), Catch::Contains("T >= 2"));
}

TEST_CASE("initialization: goal configuration holds the goal joint, the closed chain, and is collision-free",
          "[planning][init]") {
  const PlanningProblem p = closedChainProblem();
  CollisionScene scene = makeCollisionScene(p);
  const GoalConfigurationResult g = goalConfiguration(p, scene);
  CAPTURE(g.reason);
  REQUIRE(g.found);
  CHECK(g.q[p.model.qIndex("hinge")] == Approx(0.8).margin(1e-12));
  CHECK(closedChainError(p, g.q) < 1e-4);
  Data d(p.model);
  forwardKinematics(p.model, d, g.q);
  scene.update(p.model, d);
  CHECK_FALSE(scene.isColliding());
}

TEST_CASE("initialization: projection onto the closed chain keeps the start and the goal-joint schedule",
          "[planning][init]") {
  const PlanningProblem p = closedChainProblem();
  CollisionScene scene = makeCollisionScene(p);
  const GoalConfigurationResult g = goalConfiguration(p, scene);
  REQUIRE(g.found);
  const int T = 12;
  const Eigen::MatrixXd before = interpolatedInitialization(p.start, g.q, T);
  // interpolating the joints breaks the closed chain between its two (closed) ends
  double worst_before = 0.0;
  for (int t = 0; t < T; ++t) worst_before = std::max(worst_before, closedChainError(p, before.row(t).transpose()));
  CHECK(worst_before > 1e-2);
  Eigen::MatrixXd after = before;
  const int moved = projectOntoClosedChain(p, after);
  CHECK(moved == T - 1);
  CHECK((after.row(0) - before.row(0)).norm() == 0.0);
  const int h = p.model.qIndex("hinge");
  for (int t = 0; t < T; ++t) {
    CAPTURE(t);
    CHECK(closedChainError(p, after.row(t).transpose()) < 1e-5);
    CHECK(after(t, h) == before(t, h));
  }
  Eigen::MatrixXd wrong(T, 3);
  CHECK_THROWS_WITH(projectOntoClosedChain(p, wrong), Catch::Contains("columns"));

  // A waypoint whose correction exceeds max_change gets the last accepted correction, not its raw value (which
  // would make the trajectory jump by the whole correction there).
  std::vector<double> corr(T, 0.0);
  for (int t = 1; t < T; ++t) corr[t] = (after.row(t) - before.row(t)).cwiseAbs().maxCoeff();
  const double cap = 0.5 * *std::max_element(corr.begin(), corr.end());
  int first_fail = 1;
  while (first_fail < T && corr[first_fail] <= cap) ++first_fail;
  REQUIRE(first_fail > 1);   // some waypoints are accepted first ...
  REQUIRE(first_fail < T);  // ... and one is refused
  Eigen::MatrixXd capped = before;
  projectOntoClosedChain(p, capped, cap);
  for (int t = 1; t < first_fail; ++t) CHECK((capped.row(t) - after.row(t)).norm() == 0.0);
  const Eigen::RowVectorXd last = after.row(first_fail - 1) - before.row(first_fail - 1);
  Eigen::RowVectorXd expected = before.row(first_fail) + last;
  expected = expected.cwiseMax(p.model.lowerLimits().transpose()).cwiseMin(p.model.upperLimits().transpose());
  expected[h] = before(first_fail, h);
  CHECK((capped.row(first_fail) - expected).cwiseAbs().maxCoeff() == Approx(0.0).margin(1e-15));
}

TEST_CASE("initialization: the A* base path goes around an obstacle between start and goal", "[planning][init]") {
  PlanningProblem p;
  p.model = testing::miniVkc();
  p.start = Eigen::VectorXd::Zero(p.model.nq());
  p.joint_goals.push_back({"shoulder", 0.0, 0.05});
  p.obstacles.push_back({"block", Eigen::Isometry3d(Eigen::Translation3d(2.0, 0.0, 0.3)),
                         {Geometry{Shape::box(0.6, 1.0, 0.6), Eigen::Isometry3d::Identity(), "block"}}});
  Eigen::VectorXd goal = p.start;
  goal[p.model.qIndex("base_x")] = 4.0;
  GridOptions grid;
  grid.footprint_radius = 0.35;
  const AStarInitResult a = astarInitialization(p, goal, 20, grid);
  CAPTURE(a.reason);
  REQUIRE(a.found);
  REQUIRE(a.trajectory.rows() == 20);
  const int ix = p.model.qIndex("base_x"), iy = p.model.qIndex("base_y");
  CHECK(a.trajectory(0, ix) == Approx(0.0).margin(1e-9));
  CHECK(a.trajectory(19, ix) == Approx(4.0).margin(1e-9));
  // the straight line crosses the block (x in [1.7, 2.3], |y| <= 0.5); the path must pass beside it, clear of the
  // footprint radius
  double max_abs_y = 0.0;
  for (int t = 0; t < 20; ++t) {
    const double x = a.trajectory(t, ix), y = a.trajectory(t, iy);
    max_abs_y = std::max(max_abs_y, std::abs(y));
    if (x > 1.7 - 0.35 && x < 2.3 + 0.35) CHECK(std::abs(y) > 0.5);
  }
  CHECK(max_abs_y > 0.5 + 0.3);
}

namespace {

// The mini VKC reaching with its hand to a point beside its start (1.2 m to the left, 0.4 m up): the nearest IK
// solution turns the arm, not the base.
PlanningProblem sideReachProblem() {
  PlanningProblem p;
  p.model = testing::miniVkc();
  p.start = Eigen::VectorXd::Zero(p.model.nq());
  PoseGoalSpec g;
  g.link = "tip";
  g.pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 1.2, 0.4));
  g.weights << 1, 1, 1, 0, 0, 0;  // the position only
  p.pose_goals.push_back(g);
  return p;
}

// The angle between the base heading of q and the bearing of `p` from the base (rad, in [0, pi]).
double headingError(const PlanningProblem& pr, const Eigen::VectorXd& q, const Eigen::Vector2d& p) {
  const int ix = pr.model.qIndex("base_x"), iy = pr.model.qIndex("base_y"), iyaw = pr.model.qIndex("base_yaw");
  return std::abs(std::remainder(q[iyaw] - std::atan2(p.y() - q[iy], p.x() - q[ix]), 2.0 * M_PI));
}

double tipError(const PlanningProblem& p, const Eigen::VectorXd& q) {
  Data d(p.model);
  forwardKinematics(p.model, d, q);
  return (d.link_poses[p.model.linkIndex("tip")].translation() - p.pose_goals.front().pose.translation()).norm();
}

}  // namespace

TEST_CASE("initialization: face_target puts a reaching base facing its target, the default does not",
          "[planning][init]") {
  const PlanningProblem p = sideReachProblem();
  CollisionScene scene = makeCollisionScene(p);
  const Eigen::Vector2d target(0.0, 1.2);
  const GoalConfigurationResult nearest = goalConfiguration(p, scene);
  REQUIRE(nearest.found);
  CHECK(tipError(p, nearest.q) < 1e-3);
  CHECK(headingError(p, nearest.q, target) > 0.3);  // turned part of the way: the arm reaches to the left
  GoalIkOptions o;
  o.face_target = true;
  for (double tol : {0.3, 0.1}) {
    o.facing_tolerance = tol;
    const GoalConfigurationResult f = goalConfiguration(p, scene, o);
    CAPTURE(tol, f.reason);
    REQUIRE(f.found);
    CHECK(tipError(p, f.q) < 1e-3);
    CHECK(headingError(p, f.q, target) <= tol);
  }
  o.facing_tolerance = 0.0;
  CHECK_THAT(validateGoalIkOptions(o, "options.ik."), Catch::Contains("options.ik.facing_tolerance") &&
                                                        Catch::Contains("(0, pi]"));
  o.facing_tolerance = 4.0;
  CHECK_THAT(validateGoalIkOptions(o), Catch::Contains("ik.facing_tolerance"));
  o = {};
  CHECK(o.ik_iterations == 150);  // the goal search's budget per attempt before the option existed
  o.ik_iterations = 0;
  CHECK_THAT(validateGoalIkOptions(o, "options.ik."), Catch::Contains("options.ik.ik_iterations") &&
                                                        Catch::Contains("got 0"));
}

TEST_CASE("initialization: face_target on a closed chain keeps placements on a straight drive from the start first",
          "[planning][init]") {
  // the criterion: both headings within the tolerance of the line between the positions, both forward or both
  // backward, and the yaw not a whole turn away
  const Eigen::Vector3d start(1.0, 1.0, 0.1);
  auto aligned = [&](double x, double y, double yaw) {
    return detail::baseAlignedWithDrive(Eigen::Vector3d(x, y, yaw), start, 0, 1, 2, 0.3);
  };
  CHECK(aligned(2.0, 1.0, 0.0));            // straight ahead
  CHECK(aligned(0.0, 1.0, 0.2));            // straight behind (backward)
  CHECK_FALSE(aligned(2.0, 1.0, M_PI - 0.1));  // ahead, but turned about: a half turn in place
  CHECK_FALSE(aligned(2.0, 1.0, 2 * M_PI));    // ahead along the heading, but a whole turn away
  CHECK_FALSE(aligned(2.0, 1.0, 1.2));      // the goal's heading across the line
  CHECK_FALSE(aligned(1.0, 2.0, M_PI / 2)); // the line is across the start's heading
  CHECK(aligned(1.02, 1.03, 2.0));          // within 5 cm: no drive
  // the mini VKC must move its base sideways to turn the hinge: no placement is aligned, the ordinary search's
  // solution is kept
  const PlanningProblem p = closedChainProblem();
  CollisionScene scene = makeCollisionScene(p);
  GoalIkOptions o;
  o.face_target = true;
  o.facing_tolerance = 0.3;
  const GoalConfigurationResult g = goalConfiguration(p, scene, o);
  CAPTURE(g.reason);
  REQUIRE(g.found);
  CHECK(g.q[p.model.qIndex("hinge")] == Approx(0.8).margin(1e-12));
  CHECK(closedChainError(p, g.q) < 1e-4);
  CHECK_FALSE(detail::baseAlignedWithDrive(g.q, p.start, p.model.qIndex("base_x"), p.model.qIndex("base_y"),
                                           p.model.qIndex("base_yaw"), 0.3));
}

TEST_CASE("initialization: caller seeds are solved first, and a score picks the solution returned",
          "[planning][init]") {
  const PlanningProblem p = closedChainProblem();
  CollisionScene scene = makeCollisionScene(p);
  GoalIkOptions other;
  other.seed = 7;
  other.try_unperturbed_seed = false;
  const GoalConfigurationResult g1 = goalConfiguration(p, scene, other);  // some solution away from the default's
  REQUIRE(g1.found);
  const GoalConfigurationResult g0 = goalConfiguration(p, scene);
  REQUIRE(g0.found);
  REQUIRE((g0.q - g1.q).norm() > 1e-3);  // otherwise the checks below could not tell them apart
  GoalIkOptions o;
  o.seeds = {g1.q};
  o.keep_solutions = 1;  // the seed's own solution is the first kept: IK from a solution stays there
  const GoalConfigurationResult s = goalConfiguration(p, scene, o);
  REQUIRE(s.found);
  CHECK(s.attempts == 1);
  CHECK((s.q - g1.q).cwiseAbs().maxCoeff() < 1e-9);
  o.try_unperturbed_seed = false;  // a retry: the caller seeds are not repeated
  CHECK((goalConfiguration(p, scene, o).q - g1.q).norm() > 1e-3);
  // with three solutions kept (the seed's and two drawn), the score picks; the default is the nearest the start
  o.try_unperturbed_seed = true;
  o.keep_solutions = 3;
  const GoalConfigurationResult nearest = goalConfiguration(p, scene, o);
  REQUIRE(nearest.found);
  o.score = [&](const Eigen::VectorXd& q) { return (q - g1.q).norm(); };
  const GoalConfigurationResult scored = goalConfiguration(p, scene, o);
  REQUIRE(scored.found);
  CHECK(scored.attempts > 1);
  CHECK((scored.q - g1.q).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((nearest.q - p.start).norm() <= (scored.q - p.start).norm());
  o.seeds = {Eigen::VectorXd::Zero(2)};
  CHECK_THROWS_WITH(goalConfiguration(p, scene, o), Catch::Contains("ik.seeds[0]") && Catch::Contains("expected"));
}

TEST_CASE("initialization: a bounded score picks the first of the least, each solution bounded by the least "
          "before it", "[planning][init]") {
  // six 1-D solutions; exact scores 5, 3, 7, 3, 9, 4 (a tie at 1 and 3: the first, 1, must win)
  std::vector<Eigen::VectorXd> sols;
  const std::vector<double> exact{5.0, 3.0, 7.0, 3.0, 9.0, 4.0};
  for (int k = 0; k < 6; ++k) sols.push_back(Eigen::VectorXd::Constant(1, k));
  auto index = [](const Eigen::VectorXd& q) { return static_cast<std::size_t>(q[0]); };
  std::vector<double> belows;
  GoalIkOptions o;
  o.score_below = [&](const Eigen::VectorXd& q, double below) {
    belows.push_back(below);
    const double s = exact[index(q)];
    return s < below ? s : below + 0.5 * (s - below);  // a bound between `below` and the score
  };
  o.score = [&](const Eigen::VectorXd&) { return -1.0; };  // not used when score_below is set
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(1), fallback = Eigen::VectorXd::Constant(1, -1.0);
  const Eigen::VectorXd q = detail::nearestGoalSolution(sols, start, fallback, o);
  CHECK(q[0] == 1.0);
  CHECK(belows == std::vector<double>{std::numeric_limits<double>::infinity(), 5.0, 3.0, 3.0, 3.0, 3.0});
  // every score infinite: none is picked (the fallback), as with `score`
  o.score_below = [&](const Eigen::VectorXd&, double) { return std::numeric_limits<double>::infinity(); };
  CHECK(detail::nearestGoalSolution(sols, start, fallback, o)[0] == -1.0);
  // without score_below the ordinary score picks (here the first of -1)
  o.score_below = {};
  CHECK(detail::nearestGoalSolution(sols, start, fallback, o)[0] == 0.0);
}

TEST_CASE("initialization: variants of the solutions join them, and the defect of an initialization counts its "
          "contacts and its closed-chain error", "[planning][init]") {
  const PlanningProblem p = closedChainProblem();
  CollisionScene scene = makeCollisionScene(p);
  const GoalConfigurationResult g0 = goalConfiguration(p, scene);
  REQUIRE(g0.found);
  // variants are not checked against the goal, only for their size, the limits and collisions: a wrist turned by
  // 0.5 rad joins the solutions and the score picks it; one outside the yaw limits and one of the wrong size do not
  GoalIkOptions o;
  int calls = 0;
  o.variants = [&](const Eigen::VectorXd& q) {
    ++calls;
    Eigen::VectorXd v = q, out_of_limits = q;
    v[p.model.qIndex("wrist")] += q[p.model.qIndex("wrist")] > 0 ? -0.5 : 0.5;
    out_of_limits[p.model.qIndex("base_yaw")] = 4.0;  // outside [-3.14, 3.14]
    return std::vector<Eigen::VectorXd>{v, out_of_limits, Eigen::VectorXd::Zero(2)};
  };
  const double w = g0.q[p.model.qIndex("wrist")] > 0 ? -0.5 : 0.5;
  o.score = [&](const Eigen::VectorXd& q) {
    return std::abs(q[p.model.qIndex("wrist")] - (g0.q[p.model.qIndex("wrist")] + w)) +
           1e-3 * std::abs(q[p.model.qIndex("base_yaw")] - 4.0);  // the out-of-limits variant would win if kept
  };
  const GoalConfigurationResult g = goalConfiguration(p, scene, o);
  REQUIRE(g.found);
  CHECK(calls >= 1);
  CHECK(g.q[p.model.qIndex("wrist")] == Approx(g0.q[p.model.qIndex("wrist")] + w).margin(1e-12));
  CHECK(std::abs(g.q[p.model.qIndex("base_yaw")]) <= 3.14);
  // the defect: 0 for waypoints clear of everything by the margin and on the closed chain; the closed-chain error
  // of a waypoint off it; with a filter (that accepts no pair here) the closed-chain error does not count
  Eigen::MatrixXd traj = p.start.transpose().replicate(2, 1);
  CHECK(initialTrajectoryDefect(p, scene, traj, 0.0) == Approx(0.0).margin(1e-9));
  traj(1, p.model.qIndex("base_x")) += 0.2;  // the base moves, the frame with it: 0.2 m off its fixed pose
  const double off = closedChainError(p, traj.row(1).transpose());
  CHECK(off == Approx(0.2 * std::cos(0.1)).epsilon(1e-9));  // the error in the frame's axes, turned by the hinge
  CHECK(initialTrajectoryDefect(p, scene, traj, 0.0) == Approx(off).epsilon(1e-12));
  CHECK(initialTrajectoryDefect(p, scene, traj, 0.0, [](const Contact&) { return false; }) == 0.0);
  // a margin of 10 m counts every pair at both waypoints, each by 10 m less its distance
  Data d(p.model);
  forwardKinematics(p.model, d, p.start);
  scene.update(p.model, d);
  const std::vector<Contact> near = scene.contacts(10.0);
  REQUIRE_FALSE(near.empty());
  double expected = 0.0;
  for (const Contact& c : near) expected += 10.0 - c.distance;
  const Eigen::MatrixXd still = p.start.transpose().replicate(2, 1);
  CHECK(initialTrajectoryDefect(p, scene, still, 10.0) == Approx(2.0 * expected).epsilon(1e-12));
  CHECK_THROWS_WITH(initialTrajectoryDefect(p, scene, Eigen::MatrixXd::Zero(2, 1), 0.0), Catch::Contains("columns"));
  CHECK_THROWS_WITH(initialTrajectoryDefect(p, scene, still, -1.0), Catch::Contains("margin"));
}

TEST_CASE("initialization: a hinge act's projection damps the base and still closes the chain",
          "[planning][init]") {
  PlanningProblem p = closedChainProblem();
  p.base_joints = {"base_x", "base_y", "base_yaw"};
  // closedChainBaseWeight(): the weight for a revolute goal joint (the hinge), 1 for a prismatic one or none
  CHECK(closedChainBaseWeight(p) == kClosedChainBaseWeight);
  CHECK(kClosedChainBaseWeight > 1.0);
  PlanningProblem slide = p;
  slide.joint_goals = {{"base_x", 0.3, 0.05}};
  CHECK(closedChainBaseWeight(slide) == 1.0);
  slide.joint_goals.clear();
  CHECK(closedChainBaseWeight(slide) == 1.0);

  CollisionScene scene = makeCollisionScene(p);
  const GoalConfigurationResult g = goalConfiguration(p, scene);
  REQUIRE(g.found);
  const int T = 12;
  const Eigen::MatrixXd before = interpolatedInitialization(p.start, g.q, T);
  Eigen::MatrixXd heavy = before, equal = before;
  const auto never = std::chrono::steady_clock::time_point::max();
  CHECK(projectOntoClosedChain(p, heavy, 1.0, never, {}, kClosedChainBaseWeight) == T - 1);
  CHECK(projectOntoClosedChain(p, equal) == T - 1);  // the default: equal damping
  const int h = p.model.qIndex("hinge");
  for (int t = 0; t < T; ++t) {
    CAPTURE(t);
    CHECK(closedChainError(p, heavy.row(t).transpose()) < 1e-5);
    CHECK(closedChainError(p, equal.row(t).transpose()) < 1e-5);
    CHECK(heavy(t, h) == before(t, h));
  }
  // the weight changes the IK's path (the mini chain's one-dimensional null space leaves the base little choice
  // here, so it need not move less: the weighted least change itself is checked in test_ik)
  CHECK((heavy - equal).cwiseAbs().maxCoeff() > 1e-6);
  CHECK_THROWS_WITH(projectOntoClosedChain(p, heavy, 1.0, never, {}, 0.0),
                    Catch::Contains("base_weight must be finite and > 0, got 0"));
}
