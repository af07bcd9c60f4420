// The differential-drive base model (issue #19): the no-side-slip and motion-limit terms against central finite
// differences, the drive initialization, a sideways goal under both base models, bad options, and (tagged [slow])
// the drawer task from seeded starts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mini_vkc.hpp"
#include "vkc/kinematics/ur_ik.hpp"
#include "term_test_helpers.hpp"
#include "untimed_options.hpp"
#include "vkc/planning/base_model.hpp"
#include "vkc/planning/initialization.hpp"
#include "vkc/planning/metrics.hpp"
#include "vkc/planning/planner.hpp"
#include "vkc/planning/reach_choice.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/planning/trajectory_terms.hpp"
#include "vkc/planning/validation.hpp"
#include "vkc/scenes/scene_file.hpp"

using namespace vkc;

namespace {

// A random flattened trajectory of T waypoints of n joints, base (x, y, yaw) in columns 0..2.
Eigen::VectorXd randomTrajectory(int T, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd X(T * n);
  for (int i = 0; i < X.size(); ++i) X[i] = U(rng);
  return X;
}

// Only the virtual base (x, y, yaw) and a base disc: a problem whose goal is a base pose.
Model baseOnlyModel() {
  using testing::miniJoint;
  using E = Eigen::Vector3d;
  std::vector<LinkSpec> links;
  for (const char* n : {"world", "vx", "vy", "base"}) links.push_back(LinkSpec{n, {}, {}});
  links[3].collision.push_back(Geometry{Shape::sphere(0.3), Eigen::Isometry3d::Identity(), "base"});
  std::vector<JointSpec> joints{
      miniJoint("base_x", JointType::Prismatic, "world", "vx", E::Zero(), E::UnitX(), -10, 10),
      miniJoint("base_y", JointType::Prismatic, "vx", "vy", E::Zero(), E::UnitY(), -10, 10),
      miniJoint("base_yaw", JointType::Revolute, "vy", "base", E(0, 0, 0.3), E::UnitZ(), -3.14, 3.14)};
  return Model("base_only", links, joints);
}

// Start at the origin facing +x, goal 1 m to the left with the same heading: a sideways step for a holonomic base.
PlanningProblem sidewaysProblem() {
  PlanningProblem p;
  p.model = baseOnlyModel();
  p.start = Eigen::Vector3d(0.0, 0.0, 0.0);
  p.joint_goals = {{"base_x", 0.0, 0.01}, {"base_y", 1.0, 0.01}, {"base_yaw", 0.0, 0.01}};
  return p;
}

}  // namespace

TEST_CASE("lateral slip term: values and Jacobian against central differences", "[planning][diff_drive]") {
  const TrajectoryLayout layout{6, 4};
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::VectorXd X = randomTrajectory(layout.steps, layout.dof, seed);
    LateralSlipTerm term(layout, 0, 1, 2);
    CHECK(term.isEquality());
    CHECK(term.type() == ConstraintType::LateralSlip);
    const Eigen::VectorXd v = term.evaluate(X);
    REQUIRE(v.size() == layout.steps - 1);
    for (int t = 0; t + 1 < layout.steps; ++t) {  // -sin(mid) dx + cos(mid) dy
      const double mid = 0.5 * (X[layout.index(t, 2)] + X[layout.index(t + 1, 2)]);
      const double dx = X[layout.index(t + 1, 0)] - X[layout.index(t, 0)];
      const double dy = X[layout.index(t + 1, 1)] - X[layout.index(t, 1)];
      CHECK(v[t] == Approx(-std::sin(mid) * dx + std::cos(mid) * dy).margin(1e-14));
    }
    const TermLinearization lin = term.linearize(X);
    CHECK((lin.values - v).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::MatrixXd J = testing::denseFromTriplets(lin.jacobian, static_cast<int>(v.size()), layout.size());
    const Eigen::MatrixXd Jfd = testing::centralDifferences([&](const Eigen::VectorXd& x) { return term.evaluate(x); }, X);
    CHECK((J - Jfd).cwiseAbs().maxCoeff() < 1e-8);
    CHECK(J.col(3).cwiseAbs().maxCoeff() == 0.0);  // the arm joint does not enter
  }
}

TEST_CASE("base motion term: forward, backward, yaw-rate and turning-radius rows against central differences",
          "[planning][diff_drive]") {
  const TrajectoryLayout layout{5, 4};
  BaseModelOptions o;
  o.model = BaseModel::DifferentialDrive;
  o.max_forward_step = 0.3;
  o.max_backward_step = 0.1;
  o.max_yaw_step = 0.4;
  o.min_turning_radius = 0.5;
  BaseMotionTerm term(layout, 0, 1, 2, o);
  REQUIRE(term.rowsPerStep() == 5);
  for (unsigned seed : {4u, 5u}) {
    const Eigen::VectorXd X = randomTrajectory(layout.steps, layout.dof, seed);
    const Eigen::VectorXd v = term.evaluate(X);
    REQUIRE(v.size() == 5 * (layout.steps - 1));
    for (int t = 0; t + 1 < layout.steps; ++t) {
      const BaseStep b = baseStep(layout.waypoint(X, t).head<3>(), layout.waypoint(X, t + 1).head<3>());
      CHECK(v[5 * t] == Approx(b.forward - 0.3).margin(1e-14));
      CHECK(v[5 * t + 1] == Approx(-b.forward - 0.1).margin(1e-14));
      CHECK(v[5 * t + 2] == Approx(b.yaw - 0.4).margin(1e-14));
      CHECK(v[5 * t + 3] == Approx(-b.yaw - 0.4).margin(1e-14));
      CHECK(v[5 * t + 4] == Approx(0.5 * std::abs(b.yaw) - std::abs(b.forward)).margin(1e-14));
      REQUIRE(std::abs(b.forward) > 1e-3);  // away from the kinks of |.|: the derivative exists
      REQUIRE(std::abs(b.yaw) > 1e-3);
    }
    const TermLinearization lin = term.linearize(X);
    const Eigen::MatrixXd J = testing::denseFromTriplets(lin.jacobian, static_cast<int>(v.size()), layout.size());
    const Eigen::MatrixXd Jfd = testing::centralDifferences([&](const Eigen::VectorXd& x) { return term.evaluate(x); }, X);
    CHECK((J - Jfd).cwiseAbs().maxCoeff() < 1e-8);
  }
  BaseModelOptions none;
  none.model = BaseModel::DifferentialDrive;
  CHECK(BaseMotionTerm(layout, 0, 1, 2, none).rowsPerStep() == 0);
}

TEST_CASE("drive along a path: turn in place, drive straight, no lateral slip", "[planning][diff_drive]") {
  BaseModelOptions o;
  o.model = BaseModel::DifferentialDrive;
  const std::vector<Eigen::Vector2d> path{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  SECTION("forward and backward allowed") {
    const Eigen::MatrixXd d = driveAlongPath(path, {0.0, 0.0, 0.0}, 0.0, 30, o, 0.5, -3.14, 3.14);
    REQUIRE(d.rows() == 30);
    CHECK(d.row(0).isApprox(Eigen::RowVector3d(0, 0, 0)));
    CHECK(d.row(29).isApprox(Eigen::RowVector3d(1, 1, 0)));
    CHECK(lateralSlips(d, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-12);
    // no step both moves and turns (piecewise drives and turns in place)
    for (int t = 0; t + 1 < 30; ++t) {
      const BaseStep b = baseStep(d.row(t).transpose(), d.row(t + 1).transpose());
      CHECK(std::min(std::abs(b.forward), std::abs(b.yaw)) < 1e-12);
    }
  }
  SECTION("forward only: every step drives forward or turns") {
    o.max_backward_step = 0.0;
    const Eigen::MatrixXd d = driveAlongPath({{0.0, 0.0}, {-1.0, 0.0}}, {0.0, 0.0, 0.0}, 0.0, 20, o, 0.5, -3.2, 3.2);
    CHECK(lateralSlips(d, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-12);
    double turned = 0.0;
    for (int t = 0; t + 1 < 20; ++t) {
      const BaseStep b = baseStep(d.row(t).transpose(), d.row(t + 1).transpose());
      CHECK(b.forward > -1e-12);
      turned += std::abs(b.yaw);
    }
    CHECK(turned == Approx(2 * M_PI).margin(1e-9));  // about and back
    CHECK(d.row(19).isApprox(Eigen::RowVector3d(-1, 0, 0)));
  }
  SECTION("backward allowed: a straight drive behind the base reverses without turning") {
    const Eigen::MatrixXd d = driveAlongPath({{0.0, 0.0}, {-1.0, 0.0}}, {0.0, 0.0, 0.0}, 0.0, 20, o, 0.5, -3.14, 3.14);
    CHECK(d.col(2).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(d(19, 0) == Approx(-1.0));
  }
  SECTION("a minimum turning radius: the corner becomes an arc of that radius, no turn in place") {
    o.min_turning_radius = 0.5;
    const int T = 40;
    const Eigen::MatrixXd d =
        driveAlongPath({{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}}, {0.0, 0.0, 0.0}, M_PI / 2, T, o, 0.5, -3.14, 3.14);
    CHECK(d.row(T - 1).isApprox(Eigen::RowVector3d(2, 2, M_PI / 2)));
    CHECK(lateralSlips(d, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-12);
    int turning = 0;
    for (int t = 0; t + 1 < T; ++t) {
      CAPTURE(t);
      const BaseStep b = baseStep(d.row(t).transpose(), d.row(t + 1).transpose());
      if (std::abs(b.yaw) < 1e-12) continue;
      ++turning;
      REQUIRE(std::abs(b.forward) > 1e-9);  // no turn in place
      CHECK(std::abs(b.forward) / (2.0 * std::sin(0.5 * std::abs(b.yaw))) == Approx(0.5).epsilon(1e-9));  // its radius
    }
    CHECK(turning >= 2);
    // the arc cuts the corner (2, 0) by r (sqrt(2) - 1) at its middle
    double nearest = 1e9;
    for (int t = 0; t < T; ++t) nearest = std::min(nearest, (d.row(t).head<2>() - Eigen::RowVector2d(2, 0)).norm());
    CHECK(nearest >= 0.5 * (std::sqrt(2.0) - 1.0) - 1e-9);
    CHECK(nearest < 0.5);
    // a corner too sharp for the segments (tangent length r tan(a / 2) above half of one) still turns in place
    o.min_turning_radius = 3.0;
    const Eigen::MatrixXd e =
        driveAlongPath({{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}}, {0.0, 0.0, 0.0}, M_PI / 2, T, o, 0.5, -3.14, 3.14);
    bool in_place = false;
    for (int t = 0; t + 1 < T; ++t) {
      const BaseStep b = baseStep(e.row(t).transpose(), e.row(t + 1).transpose());
      in_place = in_place || (std::abs(b.forward) < 1e-12 && std::abs(b.yaw) > 1e-3);
    }
    CHECK(in_place);
  }
  SECTION("driveInitialization: a corner is driven as the smoother arc where it fits") {
    PlanningProblem p;
    p.model = baseOnlyModel();
    Eigen::MatrixXd init = interpolatedInitialization(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, M_PI / 2), 40);
    driveInitialization(p, {{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}}, o, 0.5, init);
    CHECK(init.row(39).isApprox(Eigen::RowVector3d(2, 2, M_PI / 2)));
    CHECK(lateralSlips(init, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-12);
    for (int t = 0; t + 1 < 40; ++t) {  // the headings at both ends are the segments': no turn in place at all
      const BaseStep b = baseStep(init.row(t).transpose(), init.row(t + 1).transpose());
      CHECK(!(std::abs(b.forward) < 1e-12 && std::abs(b.yaw) > 1e-12));
    }
    const Eigen::MatrixXd in_place = driveAlongPath({{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}}, {0.0, 0.0, 0.0}, M_PI / 2,
                                                    40, o, 0.5, -3.14, 3.14);
    auto smoothness = [](const Eigen::MatrixXd& d) {
      double c = 0.0;
      for (int t = 0; t + 1 < d.rows(); ++t) c += (d.row(t + 1) - d.row(t)).squaredNorm();
      for (int t = 1; t + 1 < d.rows(); ++t) c += (d.row(t + 1) - 2 * d.row(t) + d.row(t - 1)).squaredNorm();
      return c;
    };
    CHECK(smoothness(init) < smoothness(in_place));
  }
  SECTION("a path of one point: the straight drive from the start to it") {
    const Eigen::MatrixXd d = driveAlongPath({{0.0, 1.0}}, {0.0, 0.0, 0.0}, 0.0, 30, o, 0.5, -3.14, 3.14);
    CHECK(d.row(29).isApprox(Eigen::RowVector3d(0, 1, 0)));
    CHECK(lateralSlips(d, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(d.col(2).maxCoeff() == Approx(M_PI / 2));  // turned left, drove, turned back
  }
  SECTION("the smooth connection: ends exact, heading along the curve, small slip") {
    Eigen::MatrixXd d;
    REQUIRE(smoothDrive({0.0, 0.0, 0.0}, {1.0, 1.0, M_PI / 2}, 30, true, -3.14, 3.14, d));
    CHECK(d.row(0).isApprox(Eigen::RowVector3d(0, 0, 0)));
    CHECK(d.row(29).isApprox(Eigen::RowVector3d(1, 1, M_PI / 2)));
    CHECK(lateralSlips(d, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-3);
    for (int t = 0; t + 1 < 30; ++t) {
      CHECK(d(t + 1, 2) >= d(t, 2) - 1e-12);  // a left turn throughout
      CHECK(baseStep(d.row(t).transpose(), d.row(t + 1).transpose()).forward > 0.0);
    }
    CHECK_FALSE(smoothDrive({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 30, true, -3.14, 3.14, d));  // a turn in place
  }
  CHECK_THROWS_AS(driveAlongPath({}, {0, 0, 0}, 0.0, 10, o, 0.5, -3, 3), InvalidArgument);
}

TEST_CASE("a sideways goal: the holonomic plan slips, the differential-drive plan validates without slip",
          "[planning][diff_drive]") {
  const PlanningProblem p = sidewaysProblem();
  PlannerOptions holo = testing::untimedOptions();
  holo.init = InitMethod::Interpolated;
  const PlanResult h = plan(p, holo);
  REQUIRE(h.status == PlanStatus::Success);
  const std::vector<JointRole> roles(3, JointRole::Base);
  const PlanMetrics hm = computeMetrics(h.trajectory, roles, true, h.timing.total);
  CHECK(hm.max_lateral_slip > 0.02);  // ~1 m / 29 steps sideways
  CHECK(hm.lateral_slip == Approx(1.0).margin(0.05));

  PlannerOptions dd = holo;
  dd.base.model = BaseModel::DifferentialDrive;
  // the holonomic plan fails the differential-drive validation, naming the slip
  CollisionScene scene = makeCollisionScene(p);
  ValidationOptions vdd = detail::plannerValidationOptions(dd);
  const ValidationReport bad = validatePlan(p, h.trajectory, scene, vdd);
  CHECK_FALSE(bad.valid);
  CHECK_THAT(bad.reason, Catch::Contains("lateral slip"));
  CHECK(bad.worst[static_cast<int>(ConstraintType::LateralSlip)] > 0.02);

  const PlanResult d = plan(p, dd);
  INFO(d.reason);
  REQUIRE(d.status == PlanStatus::Success);
  const PlanMetrics dm = computeMetrics(d.trajectory, roles, true, d.timing.total);
  CHECK(dm.max_lateral_slip <= 1e-3);
  CHECK(d.validation.max_lateral_slip <= 1e-3);
  CHECK(d.trajectory(29, 1) == Approx(1.0).margin(0.011));
  CHECK(d.trajectory.col(2).cwiseAbs().maxCoeff() > 0.5);  // it turned to drive there
  CHECK(validatePlan(p, d.trajectory, scene, vdd).valid);
  // the initialization was a drive already (the smooth connection of the two poses): little slip before optimizing
  CHECK(lateralSlips(d.initial_trajectory, 0, 1, 2).cwiseAbs().maxCoeff() < 0.1 * hm.max_lateral_slip);

  SECTION("a yaw-rate limit holds") {
    dd.base.max_yaw_step = 0.15;
    const PlanResult r = plan(p, dd);
    INFO(r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    for (int t = 0; t + 1 < 30; ++t) CHECK(std::abs(r.trajectory(t + 1, 2) - r.trajectory(t, 2)) <= 0.15 + 1e-4);
    CHECK(r.validation.max_lateral_slip <= 1e-3);
  }
}

TEST_CASE("differential drive: bad options and problems give InvalidProblem naming the item",
          "[planning][diff_drive]") {
  const PlanningProblem p = sidewaysProblem();
  PlannerOptions o = testing::untimedOptions();
  o.base.model = BaseModel::DifferentialDrive;
  auto reasonOf = [&](const PlannerOptions& opt, const PlanningProblem& prob) {
    const PlanResult r = plan(prob, opt);
    CHECK(r.status == PlanStatus::InvalidProblem);
    return r.reason;
  };
  PlannerOptions b = o;
  b.base.max_forward_step = 0.0;
  CHECK_THAT(reasonOf(b, p), Catch::Contains("options.base.max_forward_step"));
  b = o;
  b.base.model = static_cast<BaseModel>(7);
  CHECK_THAT(reasonOf(b, p), Catch::Contains("options.base.model"));
  b = o;
  b.base.min_turning_radius = -1.0;
  CHECK_THAT(reasonOf(b, p), Catch::Contains("options.base.min_turning_radius"));
  b = o;
  b.base.max_yaw_step = std::nan("");
  CHECK_THAT(reasonOf(b, p), Catch::Contains("options.base.max_yaw_step"));
  b = o;
  b.validation.lateral_slip_tolerance = 0.0;
  CHECK_THAT(reasonOf(b, p), Catch::Contains("options.validation.lateral_slip_tolerance"));
  PlanningProblem nobase = p;
  nobase.base_joints = {"base_x", "base_y", "no_such_yaw"};
  CHECK_THAT(reasonOf(o, nobase), Catch::Contains("options.base.model") && Catch::Contains("no_such_yaw"));
  // the same problem plans holonomically (no base joint is needed there)
  PlannerOptions h = testing::untimedOptions();
  h.init = InitMethod::Interpolated;
  CHECK(plan(nobase, h).status == PlanStatus::Success);
}

// The virtual base, a six-joint arm and a door held at its handle (the VKC of the act, inverted: tip -> handle
// (about the grip's x axis) -> door -> hinge -> frame), with Base, Arm and Object roles.
PlanningProblem heldDoorProblem() {
  using testing::miniJoint;
  using E = Eigen::Vector3d;
  std::vector<LinkSpec> links;
  for (const char* n : {"world", "vx", "vy", "base", "l1", "l2", "l3", "l4", "l5", "hand", "tip", "door", "frame"})
    links.push_back(LinkSpec{n, {}, {}});
  std::vector<JointSpec> joints{
      miniJoint("base_x", JointType::Prismatic, "world", "vx", E::Zero(), E::UnitX(), -10, 10),
      miniJoint("base_y", JointType::Prismatic, "vx", "vy", E::Zero(), E::UnitY(), -10, 10),
      miniJoint("base_yaw", JointType::Revolute, "vy", "base", E(0, 0, 0.1), E::UnitZ(), -3.14, 3.14),
      miniJoint("pan", JointType::Revolute, "base", "l1", E(0.2, 0, 0.4), E::UnitZ(), -3, 3),
      miniJoint("lift", JointType::Revolute, "l1", "l2", E(0, 0, 0.1), E::UnitY(), -3, 3),
      miniJoint("elbow", JointType::Revolute, "l2", "l3", E(0.4, 0, 0), E::UnitY(), -3, 3),
      miniJoint("wrist1", JointType::Revolute, "l3", "l4", E(0.35, 0, 0), E::UnitY(), -3, 3),
      miniJoint("wrist2", JointType::Revolute, "l4", "l5", E(0.05, 0, 0), E::UnitZ(), -3, 3),
      miniJoint("wrist3", JointType::Revolute, "l5", "hand", E(0.05, 0, 0), E::UnitX(), -3, 3),
      miniJoint("grasp", JointType::Fixed, "hand", "tip", E(0.1, 0, 0), E::UnitX(), 0, 0),
      miniJoint("handle", JointType::Revolute, "tip", "door", E::Zero(), E::UnitX(), -1.5, 1.5),
      miniJoint("hinge", JointType::Revolute, "door", "frame", E(0, -0.6, 0), -E::UnitZ(), -1.6, 1.6)};
  PlanningProblem p;
  p.model = Model("held_door", links, joints);
  p.base_joints = {"base_x", "base_y", "base_yaw"};
  p.roles.assign(p.model.nq(), JointRole::Arm);
  for (int i : {0, 1, 2}) p.roles[i] = JointRole::Base;
  for (const char* o : {"handle", "hinge"}) p.roles[p.model.qIndex(o)] = JointRole::Object;
  p.start = Eigen::VectorXd::Zero(p.model.nq());
  p.start[p.model.qIndex("lift")] = -0.3;
  p.start[p.model.qIndex("elbow")] = 0.6;
  p.start[p.model.qIndex("wrist1")] = -0.3;
  Data data(p.model);
  forwardKinematics(p.model, data, p.start);
  p.closed_chains.push_back({"frame", data.link_poses[p.model.linkIndex("frame")]});
  p.joint_goals.push_back({"hinge", 0.25, 0.01});
  return p;
}

TEST_CASE("closed-chain drive initialization: the base waits while the handle turns, drives with the door, no slip",
          "[planning][diff_drive]") {
  // The handle turns first (the hand stays put: its axis runs through the grip), then the hinge opens to 0.25 rad;
  // the goal placement lies straight behind the start, where the hand has gone.
  const PlanningProblem p = heldDoorProblem();
  const Model& m = p.model;
  Data data(m);
  const int frame = m.linkIndex("frame"), T = 12, hi = m.qIndex("hinge"), ki = m.qIndex("handle");
  Eigen::VectorXd goal = p.start;
  goal[hi] = 0.25, goal[ki] = 0.5;
  // the base placement follows the hand along the base's heading (x), the arm solved onto the closed chain
  forwardKinematics(m, data, p.start);
  const Eigen::Vector3d hand0 = data.link_poses[m.linkIndex("hand")].translation();
  forwardKinematics(m, data, goal);
  const Eigen::Isometry3d hand_frame = data.link_poses[m.linkIndex("hand")].inverse() * data.link_poses[frame];
  const Eigen::Vector3d d = (p.closed_chains[0].pose * hand_frame.inverse()).translation() - hand0;
  goal[0] = d.x();  // straight back along the heading (the arm takes up the sideways part)
  IkOptions ik;
  ik.mask.assign(m.nq(), true);
  for (int i : {0, 1, 2, hi, ki}) ik.mask[i] = false;
  ik.tolerance = 1e-9;
  const IkResult gr = solveIk(m, data, frame, p.closed_chains[0].pose, goal, ik);
  REQUIRE(gr.status == IkStatus::Converged);
  Eigen::MatrixXd init = interpolatedInitialization(p.start, gr.q, T);
  for (int t = 0; t < T; ++t) {  // the handle turns in steps 1..3, then the hinge opens
    init(t, ki) = t <= 3 ? 0.5 * t / 3.0 : 0.5;
    init(t, hi) = t <= 3 ? 0.0 : 0.25 * (t - 3) / (T - 4.0);
  }
  driveInitialization(p, {}, BaseModelOptions{}, 0.5, init);
  Eigen::MatrixXd whole = init;  // the ordinary projection, for comparison
  const int moved = closedChainDriveInitialization(p, init);
  CHECK(moved == T - 1);
  for (int t = 1; t <= 3; ++t) CHECK((init.row(t).head<3>() - init.row(0).head<3>()).norm() < 1e-9);  // waits
  CHECK((init.row(T - 1).head<3>() - gr.q.head<3>().transpose()).norm() < 1e-9);
  CHECK(std::abs(d.x()) > 0.1);
  CHECK((init.row(T / 2).head<2>() - init.row(0).head<2>()).norm() > 0.005);  // drives while the hinge opens
  CHECK(lateralSlips(init, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-12);  // one straight drive, resampled
  for (int t = 1; t < T; ++t) {  // on the closed chain, the object joints as scheduled
    INFO("waypoint " << t << ": " << init.row(t) << " before: " << whole.row(t));
    forwardKinematics(m, data, init.row(t).transpose());
    CHECK((data.link_poses[frame].translation() - p.closed_chains[0].pose.translation()).norm() < 1e-5);
    CHECK(init(t, hi) == whole(t, hi));
  }
  // projecting every joint (the holonomic way) moves the base off the drive
  projectOntoClosedChain(p, whole);
  CHECK(lateralSlips(whole, 0, 1, 2).cwiseAbs().maxCoeff() > 1e-3);
  // no closed chain: nothing to do; bad max_change
  PlanningProblem open = p;
  open.closed_chains.clear();
  Eigen::MatrixXd same = init;
  CHECK(closedChainDriveInitialization(open, same) == -1);
  CHECK(same == init);
  CHECK_THROWS_WITH(closedChainDriveInitialization(p, same, 0.0), Catch::Contains("max_change"));
}

TEST_CASE("drawer with a differential-drive base from seeded starts: validated, no lateral slip",
          "[planning][diff_drive][slow]") {
  // The door's act is below (its first attempt from the reach the act chose); its whole task is tutorial 09's.
  const Scene scene = drawerRoomScene();
  PlannerOptions o;
  o.base.model = BaseModel::DifferentialDrive;
  int ok = 0;
  for (const Eigen::Vector3d& s : sampleStarts(scene, "open_drawer", 3, 42)) {
    const TaskPlanResult r = planTask(setupTask(scene, "open_drawer", s), o);
    INFO(r.reason);
    if (r.status != PlanStatus::Success) continue;
    ++ok;
    CHECK(computeMetrics(r.trajectory, r.roles, true, r.planning_time).max_lateral_slip <= 1e-3);
    CHECK(r.act.validation.max_lateral_slip <= 1e-3);
  }
  CHECK(ok == 3);
}

TEST_CASE("drawer with a differential-drive base: the act backs out straight, following the drawer along the heading",
          "[planning][diff_drive][slow]") {
  // The act's goal placement is the one in which the base follows the drawer along its own heading (the planner's
  // detail::followingDrivePlacement()): the yaw of the act's start, the base moved along that heading only, backward
  // by about the drawer's 0.6 m opening.
  const Scene scene = drawerRoomScene();
  PlannerOptions o;
  o.base.model = BaseModel::DifferentialDrive;
  for (const Eigen::Vector3d& s : sampleStarts(scene, "open_drawer", 3, 42)) {
    const TaskPlanResult r = planTask(setupTask(scene, "open_drawer", s), o);
    INFO(r.reason);
    REQUIRE(r.status == PlanStatus::Success);
    const Eigen::MatrixXd& init = r.act.initial_trajectory;
    const Eigen::VectorXd& g = r.act.goal_configuration;  // base x, y, yaw are the chain's first three joints
    REQUIRE(g.size() == init.cols());
    const double yaw = init(0, 2), dx = g[0] - init(0, 0), dy = g[1] - init(0, 1);
    CHECK(g[2] == Approx(yaw).margin(1e-12));
    CHECK(std::abs(-std::sin(yaw) * dx + std::cos(yaw) * dy) < 1e-9);  // no sideways part
    CHECK(std::cos(yaw) * dx + std::sin(yaw) * dy < -0.5);              // backward, by most of the 0.6 m
    CHECK(lateralSlips(init, 0, 1, 2).cwiseAbs().maxCoeff() < 1e-9);    // the straight drive does not slip
    CHECK(r.act.validation.max_lateral_slip <= 1e-3);
  }
}

// `o` with a differential-drive base whose goal searches face the target.
PlannerOptions facingDiffDrive(PlannerOptions o = PlannerOptions()) {
  o.base.model = BaseModel::DifferentialDrive;
  o.ik.face_target = true;
  return o;
}

// The door task from (3.5, 0, 0): its setup, its reach problem and the reach's goal facing the handle.
struct FacingDoorReach {
  TaskSetup setup;
  PlanningProblem reach;
  GoalConfigurationResult goal;
};
FacingDoorReach facingDoorReach() {
  TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  PlanningProblem reach = reachProblem(setup);
  CollisionScene scene = makeCollisionScene(reach);
  GoalIkOptions face;
  face.face_target = true;
  GoalConfigurationResult goal = goalConfiguration(reach, scene, face);
  REQUIRE(goal.found);
  return FacingDoorReach{std::move(setup), std::move(reach), std::move(goal)};
}

TEST_CASE("reach chosen by the act: the arm's branches keep the hand, the hooks leave the act's size alone",
          "[planning][diff_drive][reach_choice]") {
  const FacingDoorReach door = facingDoorReach();
  const TaskSetup& setup = door.setup;
  const PlanningProblem& reach = door.reach;
  const GoalConfigurationResult& q = door.goal;
  const int nq = reach.model.nq();

  PlannerOptions o;
  o.ik.variants = [](const Eigen::VectorXd&) { return std::vector<Eigen::VectorXd>{Eigen::VectorXd::Constant(3, 7.0)}; };
  o.ik.score = [](const Eigen::VectorXd&) { return 42.0; };
  ReachChoiceOptions choice;
  chooseReachByAct(setup, o, choice);

  // a configuration of another size (the act stage's): the caller's hooks, untouched
  const Eigen::VectorXd other = Eigen::VectorXd::Zero(nq + 2);
  REQUIRE(o.ik.variants(other).size() == 1);
  CHECK(o.ik.variants(other).front()[0] == 7.0);
  CHECK(o.ik.score(other) == 42.0);

  // the reach's size: every variant puts the hand where q does, with the base shifted by a pair of the shifts
  const UrIkGeometry g = urIkGeometry(reach.model);
  Data d(reach.model);
  forwardKinematics(reach.model, d, q.q);
  const Eigen::Isometry3d hand = d.link_poses[g.flange_link];
  const std::vector<Eigen::VectorXd> vars = o.ik.variants(q.q);
  CHECK(vars.size() >= 10);  // 10 placements, at least one branch each
  CHECK(vars.size() <= 8 * 10);
  const Eigen::Vector2d ahead(std::cos(q.q[2]), std::sin(q.q[2])), left(-ahead.y(), ahead.x());
  int other_shoulder = 0;
  for (const Eigen::VectorXd& v : vars) {
    REQUIRE(v.size() == nq);
    forwardKinematics(reach.model, d, v);
    CHECK((d.link_poses[g.flange_link].translation() - hand.translation()).norm() < 1e-6);
    CHECK((d.link_poses[g.flange_link].linear() - hand.linear()).norm() < 1e-6);
    const Eigen::Vector2d shift = v.head<2>() - q.q.head<2>();
    const double f = shift.dot(ahead), sd = shift.dot(left);
    CHECK(std::min(std::abs(f), std::abs(f - 0.25)) < 1e-9);
    CHECK(std::abs(sd / 0.2 - std::round(sd / 0.2)) < 1e-9);
    CHECK(std::abs(sd) <= 0.4 + 1e-9);
    CHECK(v[2] == q.q[2]);
    if (std::abs(v[g.q_index[0]] - q.q[g.q_index[0]]) > 1.0) ++other_shoulder;
  }
  CHECK(other_shoulder > 0);  // the other shoulder root, which random seeds rarely reach
  // the score: the act's defect (>= 0, in steps of 1000 per m) plus the squared distance from the reach's start
  const double sq = o.ik.score(q.q);
  CHECK(std::isfinite(sq));
  CHECK(sq >= (q.q - reach.start).squaredNorm() - 1e-12);

  // bad settings name the field
  ReachChoiceOptions bad;
  bad.side_shifts.clear();
  PlannerOptions o2;
  CHECK_THROWS_WITH(chooseReachByAct(setup, o2, bad), Catch::Contains("side_shifts"));
  bad = {};
  bad.forward_shifts = {std::nan("")};
  CHECK_THROWS_WITH(chooseReachByAct(setup, o2, bad), Catch::Contains("forward_shifts"));
  CHECK(validateReachChoiceOptions({}).empty());
  // planTask() checks its reach choice before planning anything
  bad = {};
  bad.side_shifts = {0.0, std::numeric_limits<double>::infinity()};
  o2.base.model = BaseModel::DifferentialDrive;
  const TaskPlanResult r = planTask(setup, o2, 2, bad);
  CHECK(r.status == PlanStatus::InvalidProblem);
  CHECK_THAT(r.reason, Catch::Contains("reach_choice.side_shifts"));
  CHECK(r.trajectory.rows() == 0);
}

TEST_CASE("the reach chosen by the act: the bounded scores pick what the full scores pick",
          "[planning][diff_drive][reach_choice]") {
  // the waypoints coarse to fine: every one once, the ends first
  for (int T : {0, 1, 2, 5, 30}) {
    const std::vector<int> order = detail::coarseToFineWaypoints(T);
    REQUIRE(static_cast<int>(order.size()) == T);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int t = 0; t < T; ++t) CHECK(sorted[t] == t);
    if (T >= 2) CHECK((order[0] == 0 && order[1] == T - 1));
  }
  const TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  const PlanningProblem reach = reachProblem(setup);
  PlannerOptions o = facingDiffDrive();
  const PlannerOptions plain = o;
  chooseReachByAct(setup, o);
  std::vector<Eigen::VectorXd> scored;  // every solution the goal search scored, the bound and the score given
  std::vector<double> given, belows;
  const auto hook = o.ik.score_below;
  REQUIRE(hook);
  o.ik.score_below = [&](const Eigen::VectorXd& q, double below) {
    scored.push_back(q);
    belows.push_back(below);
    given.push_back(hook(q, below));
    return given.back();
  };
  CollisionScene scene = makeCollisionScene(reach);
  const GoalConfigurationResult g = goalConfiguration(reach, scene, o.ik);
  REQUIRE(g.found);
  REQUIRE(scored.size() >= 10);
  // the full scores (no bound) of the same solutions, and the first of the least
  const PlanningProblem act = actProblem(setup, graspedState(setup, reach.chain.toModelQ(scored[0])));
  CollisionScene act_scene = makeCollisionScene(act);
  std::vector<double> full;
  std::size_t pick = 0;
  int bounded = 0;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scored.size(); ++i) {
    full.push_back(detail::reachCandidateScore(setup, reach, act, act_scene, plain, scored[i]));
    CHECK(full[i] == o.ik.score(scored[i]));  // the unbounded hook gives the full score
    if (full[i] < full[pick]) pick = i;
    INFO("solution " << i << ": given " << given[i] << ", full score " << full[i] << ", below " << belows[i]);
    CHECK(belows[i] == least);  // each bounded by the least given before it
    if (full[i] < belows[i]) {
      CHECK(given[i] == full[i]);  // below the bound: the score itself
    } else {
      ++bounded;
      CHECK(given[i] >= belows[i]);  // a lower bound, no better than the least before it
      CHECK(given[i] <= full[i] * (1.0 + 1e-12));
    }
    least = std::min(least, given[i]);
  }
  CHECK(g.q == scored[pick]);  // the same pick
  CHECK(bounded >= static_cast<int>(scored.size()) / 2);  // most of the door's solutions need no full score
  // the defect's limit: below it the defect itself (the same number), at or above it a bound between the two
  const double d = detail::reachActDefect(setup, reach, act, act_scene, plain, g.q);
  REQUIRE(d > 0.0);
  CHECK(detail::reachActDefect(setup, reach, act, act_scene, plain, g.q, 2.0 * d) == d);
  const double half = detail::reachActDefect(setup, reach, act, act_scene, plain, g.q, 0.5 * d);
  CHECK(half >= 0.5 * d);
  CHECK(half <= d * (1.0 + 1e-12));
}

TEST_CASE("the reach chosen by the act: the waypoint terms from its link pairs are those of the whole scene's contacts",
          "[planning][diff_drive][reach_choice]") {
  const PlannerOptions o = facingDiffDrive();
  const FacingDoorReach door = facingDoorReach();
  const TaskSetup& setup = door.setup;
  const PlanningProblem& reach = door.reach;
  const GoalConfigurationResult& g = door.goal;
  PlanningProblem act = actProblem(setup, graspedState(setup, reach.chain.toModelQ(g.q)));
  act.start = detail::reachActStart(reach, act, g.q);
  CollisionScene act_scene = makeCollisionScene(act);
  const detail::ReachTermPairs pairs = detail::reachTermPairs(setup, act, act_scene);
  REQUIRE(!pairs.pairs.empty());
  // the terms as one query of every pair gives them: the fixed link (the door frame) against a robot link other than
  // the base within d_safe + buffer, two such links within d_safe, in the order of contacts()
  const std::string& frame = setup.state.object(setup.object).root_link;
  auto arm = [&](const std::string& l) {
    return l != setup.robot.base_link && act.model.hasLink(l) && setup.state.linkOwner(l) == nullptr;
  };
  const double frame_margin = o.safety_distance + o.collision_buffer, self_margin = o.safety_distance;
  Data data(act.model), scratch(act.model);
  std::vector<Contact> contacts;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::vector<JointRole> roles = jointRoles(act);
  int with_frame = 0, with_self = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q = act.start;
    if (k > 0)  // the arm (and the door) moved about the act's start
      for (int i = 0; i < q.size(); ++i)
        if (roles[i] != JointRole::Base) q[i] = std::clamp(q[i] + noise(rng), act.model.lowerLimits()[i], act.model.upperLimits()[i]);
    std::vector<double> frame_terms, self_terms;
    detail::reachWaypointTerms(pairs, act, act_scene, o, scratch, contacts, q, frame_terms, self_terms);
    forwardKinematics(act.model, data, q);
    act_scene.update(act.model, data);
    std::vector<double> frame_expected, self_expected;
    for (const Contact& c : act_scene.contacts(std::max(frame_margin, self_margin))) {
      if ((c.name_a == frame) != (c.name_b == frame)) {
        if (c.distance < frame_margin && arm(c.name_a == frame ? c.name_b : c.name_a))
          frame_expected.push_back(frame_margin - c.distance);
      } else if (c.distance < self_margin && arm(c.name_a) && arm(c.name_b)) {
        self_expected.push_back(self_margin - c.distance);
      }
    }
    INFO("configuration " << k);
    CHECK(frame_terms == frame_expected);  // bit for bit, in the same order
    CHECK(self_terms == self_expected);
    with_frame += !frame_expected.empty();
    with_self += !self_expected.empty();
  }
  CHECK(with_frame >= 5);  // the comparison saw both kinds of term
  CHECK(with_self >= 5);
}

TEST_CASE("the reach chosen by the act: the act's goal searches of the rank with fewer IK iterations pick the same",
          "[planning][diff_drive][reach_choice]") {
  const TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  const PlanningProblem reach = reachProblem(setup);
  const PlannerOptions plain = facingDiffDrive();
  auto pick = [&](int iterations, double& score) {
    PlannerOptions o = plain;
    ReachChoiceOptions choice;
    choice.act_ik_iterations = iterations;
    chooseReachByAct(setup, o, choice);
    CollisionScene scene = makeCollisionScene(reach);
    const GoalConfigurationResult g = goalConfiguration(reach, scene, o.ik);
    REQUIRE(g.found);
    score = o.ik.score(g.q);
    return g.q;
  };
  CHECK(ReachChoiceOptions{}.act_ik_iterations == 25);
  double few = 0.0, own = 0.0;
  const Eigen::VectorXd q_few = pick(25, few), q_own = pick(0, own);  // 0: the act's own 150
  CHECK(q_few == q_own);  // the same candidate: the door's winner has no placement on a straight drive either way
  CHECK(few == own);      // and the same placement off it (its score, bit for bit)
  CHECK(own > 1000.0 * 0.1);  // a defect of decimetres: the winner's act passes the frame's margin on the way
  // a bad count names the field, in chooseReachByAct() and in planTask()
  ReachChoiceOptions bad;
  bad.act_ik_iterations = -1;
  CHECK_THAT(validateReachChoiceOptions(bad), Catch::Contains("act_ik_iterations") && Catch::Contains("got -1"));
  PlannerOptions o = plain;
  CHECK_THROWS_WITH(chooseReachByAct(setup, o, bad), Catch::Contains("choice.act_ik_iterations"));
  const TaskPlanResult r = planTask(setup, plain, 2, bad);
  CHECK(r.status == PlanStatus::InvalidProblem);
  CHECK_THAT(r.reason, Catch::Contains("reach_choice.act_ik_iterations"));
}

TEST_CASE("goal search off a straight drive: the lazily checked fallback is the nearest collision-free placement",
          "[planning][diff_drive]") {
  // the door's act (its collision scene): placements around the act's start, some pushed into the wall
  const FacingDoorReach door = facingDoorReach();
  const PlanningProblem act =
      actProblem(door.setup, graspedState(door.setup, door.reach.chain.toModelQ(door.goal.q)));
  CollisionScene scene = makeCollisionScene(act);
  const Model& m = act.model;
  Data data(m);
  GoalIkOptions plainik;
  std::vector<Eigen::VectorXd> list;
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    Eigen::VectorXd q = act.start;
    for (int i = 0; i < 3; ++i) q[i] += (i < 2 ? 0.6 : 0.5) * N(rng);  // the base: some into the door or the wall
    list.push_back(q);
  }
  // two of equal distance, both free: the first found is the one returned
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m.nq());
  e[3] = 1e-3;
  list.insert(list.begin() + 5, act.start - e);
  list.insert(list.begin() + 5, act.start + e);
  // the oracle: every placement checked in the order found, then the nearest (the search's way before)
  std::vector<Eigen::VectorXd> free;
  for (const Eigen::VectorXd& q : list)
    if (detail::goalCollisionFree(m, data, scene, plainik, q)) free.push_back(q);
  REQUIRE(free.size() >= 3);
  REQUIRE(free.size() < list.size());  // some collide
  const Eigen::VectorXd nearest = detail::nearestGoalSolution(free, act.start, act.start, plainik);
  std::vector<Eigen::VectorXd> out;
  REQUIRE(detail::unalignedGoalFallback(m, data, scene, plainik, act.start, list, out));
  REQUIRE(out.size() == 1);
  CHECK(out.front() == nearest);
  CHECK(out.front() == act.start + e);
  // the nearest in collision is skipped: the nearest colliding placement before the free ones farther than it
  std::vector<Eigen::VectorXd> colliding;
  for (const Eigen::VectorXd& q : list)
    if (!detail::goalCollisionFree(m, data, scene, plainik, q)) colliding.push_back(q);
  const Eigen::VectorXd c = detail::nearestGoalSolution(colliding, act.start, act.start, plainik);
  std::vector<Eigen::VectorXd> blocked{c}, farther;
  for (const Eigen::VectorXd& q : free)
    if ((q - act.start).squaredNorm() > (c - act.start).squaredNorm()) blocked.push_back(q), farther.push_back(q);
  REQUIRE(farther.size() >= 2);
  out.clear();
  REQUIRE(detail::unalignedGoalFallback(m, data, scene, plainik, act.start, blocked, out));
  CHECK(out.front() == detail::nearestGoalSolution(farther, act.start, act.start, plainik));
  CHECK(out.front() != c);
  // with a hook the caller ranks: every free one, in the order found, and false
  GoalIkOptions hooked;
  hooked.score = [](const Eigen::VectorXd& q) { return q[0]; };
  out.clear();
  CHECK_FALSE(detail::unalignedGoalFallback(m, data, scene, hooked, act.start, list, out));
  REQUIRE(out.size() == free.size());
  for (std::size_t k = 0; k < free.size(); ++k) CHECK(out[k] == free[k]);
  // none free: false, nothing returned
  out.clear();
  CHECK_FALSE(detail::unalignedGoalFallback(m, data, scene, plainik, act.start, colliding, out));
  CHECK(out.empty());
}

TEST_CASE("planTask's differential-drive probe is skipped when the act from the plain reach passes the frame",
          "[planning][diff_drive][reach_choice]") {
  PlannerOptions o;
  o.base.model = BaseModel::DifferentialDrive;
  o.attempts = 1;  // the probe's settings
  // the door: the plain reach's arm branch sweeps the forearm through the door frame over the act's initial
  // trajectory, so the probe's act would fail; planTask() goes straight to the reach chosen by the act
  const TaskSetup door = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(door.ok);
  CHECK_FALSE(detail::plainProbeWorthPlanning(door, o));
  // the drawer: the act from the plain reach is clear of the cabinet, the probe plans (and succeeds, above)
  const TaskSetup drawer = setupTask(drawerRoomScene(), "open_drawer", Eigen::Vector3d(0.5, 2.5, 0.0));
  REQUIRE(drawer.ok);
  CHECK(detail::plainProbeWorthPlanning(drawer, o));
}

TEST_CASE("the door's act with a differential-drive base plans at its first attempt from the reach the act chose",
          "[planning][diff_drive]") {
  // The reach that chooseReachByAct() picks for the door (tutorial 09): the base before the doorway facing it, the
  // arm in shoulder root 0 with the pan 0.06 rad below its +pi limit, the hand at the lever's grasp (solved below).
  const TaskSetup setup = setupTask(doorRoomScene(), "open_door", Eigen::Vector3d(3.5, 0.0, 0.0));
  REQUIRE(setup.ok);
  const PlanningProblem reach = reachProblem(setup);
  Eigen::VectorXd q(9);
  q << 4.158, -0.321, 0.174, 3.082, -1.891, -1.489, 0.239, 1.456, -3.142;
  REQUIRE(reach.model.nq() == 9);
  {
    Data d(reach.model);
    IkOptions ik;
    ik.mask.assign(9, true);
    ik.mask[0] = ik.mask[1] = ik.mask[2] = false;  // the base held, the arm onto the grasp
    ik.tolerance = 1e-9;
    const IkResult r = solveIk(reach.model, d, reach.model.linkIndex(reach.pose_goals[0].link),
                               reach.pose_goals[0].pose, q, ik);
    REQUIRE(r.status == IkStatus::Converged);
    q = r.q;
  }
  const PlanningProblem act = actProblem(setup, graspedState(setup, reach.chain.toModelQ(q)));
  PlannerOptions o = facingDiffDrive(testing::untimedOptions());
  // the cause of the first attempts that failed: 60 drawn seeds (the default goal search) give one placement on a
  // straight drive, 2.5 m through the doorway with the arm stretched, from which the closed chain cannot be kept
  const PlanningProblem held = detail::withHeldLatchKeys(act, detail::latchesOpenedByGoal(act, o));
  CollisionScene scene = makeCollisionScene(held);
  GoalIkOptions few = o.ik;
  few.keep_solutions = 6;
  const GoalConfigurationResult g60 = goalConfiguration(held, scene, few);
  REQUIRE(g60.found);
  CHECK(g60.q[0] > 6.3);
  // plan() searches kDriveActGoalAttempts seeds for such an act: its first attempt plans, without side slip
  o.attempts = 1;
  const PlanResult p = plan(act, o);
  INFO(p.reason);
  REQUIRE(p.status == PlanStatus::Success);
  CHECK(p.validation.max_lateral_slip <= 1e-3);
  CHECK(p.goal_configuration[0] < 6.0);  // the placement about 1.1 m through the doorway, the base turned
  CHECK(p.goal_configuration[2] > q[2] + 0.15);
}

TEST_CASE("a goal hint: the probe's reach goal, planned toward without a second goal search, gives the same plan",
          "[planning][diff_drive][reach_choice]") {
  const Scene scene = drawerRoomScene();
  const TaskSetup setup = setupTask(scene, "open_drawer", sampleStarts(scene, "open_drawer", 1, 42).front());
  REQUIRE(setup.ok);
  const PlanningProblem reach = reachProblem(setup);
  PlannerOptions o = facingDiffDrive(testing::untimedOptions());
  o.attempts = 1;
  // the probe's reach goal is the goal search's own (the same search as the reach's first attempt)
  PlannerOptions probed = o;
  CHECK(detail::plainProbeWorthPlanning(setup, o, &probed));  // the drawer's plain try is planned
  REQUIRE(probed.goal_hint);
  CollisionScene scene_r = makeCollisionScene(reach);
  const GoalConfigurationResult searched = goalConfiguration(reach, scene_r, o.ik);
  REQUIRE(searched.found);
  const Eigen::VectorXd probe_goal = probed.goal_hint(reach);
  CHECK(probe_goal == searched.q);
  PlanningProblem elsewhere = reach;  // another start (another stage): no hint
  elsewhere.start[0] += 0.1;
  CHECK(probed.goal_hint(elsewhere).size() == 0);
  // a probe not worth planning (the door's act from its reach passes the frame) leaves no hint
  PlannerOptions door_probed = o;
  const bool door_worth = detail::plainProbeWorthPlanning(facingDoorReach().setup, o, &door_probed);
  CHECK(static_cast<bool>(door_probed.goal_hint) == door_worth);

  const PlanResult plain = plan(reach, o);
  REQUIRE(plain.status == PlanStatus::Success);
  CHECK(plain.goal_configuration == searched.q);
  int calls = 0;
  PlannerOptions hinted = o;
  hinted.goal_hint = [&](const PlanningProblem& p) {
    ++calls;
    CHECK(p.start == reach.start);
    return probe_goal;
  };
  const PlanResult h = plan(reach, hinted);
  CHECK(calls == 1);  // the first attempt only
  REQUIRE(h.status == PlanStatus::Success);
  CHECK(h.goal_configuration == searched.q);  // a solution of the goal converges where it is: the same goal ...
  CHECK(h.trajectory == plain.trajectory);    // ... and the same plan, bit for bit

  // a hint of the wrong size, or none (empty), leaves the goal search as it was
  for (const Eigen::VectorXd& bad : {Eigen::VectorXd(), Eigen::VectorXd(Eigen::VectorXd::Zero(reach.model.nq() + 1))}) {
    hinted.goal_hint = [bad](const PlanningProblem&) { return bad; };
    const PlanResult b = plan(reach, hinted);
    REQUIRE(b.status == PlanStatus::Success);
    CHECK(b.trajectory == plain.trajectory);
  }
}
