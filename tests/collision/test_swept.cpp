// Swept checks: the motion bound against measured motion, a thin wall caught between two states, attribution,
// swept gradients, and the dense trajectory validator.
#include <catch2/catch.hpp>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

TEST_CASE("motion bound is an upper bound of the measured motion of geometry points", "[collision][swept]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  std::mt19937 rng(5);
  // sample points on every geometry (box corners, sphere/capsule/cylinder extreme points)
  std::vector<std::pair<int, Eigen::Vector3d>> points;
  for (int i = 0; i < model.nlinks(); ++i)
    for (const Geometry& g : model.link(i).collision) {
      const double r = (g.shape.type == ShapeType::Box) ? 0.0 : g.shape.radius;
      const Eigen::Vector3d h = g.shape.type == ShapeType::Box ? Eigen::Vector3d(0.5 * g.shape.size)
                                                                : Eigen::Vector3d(r, r, 0.5 * g.shape.length + r);
      for (int s = 0; s < 8; ++s)
        points.emplace_back(i, g.origin * Eigen::Vector3d((s & 1 ? 1 : -1) * h.x(), (s & 2 ? 1 : -1) * h.y(),
                                                          (s & 4 ? 1 : -1) * h.z()));
    }
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q0(model.nq()), q1(model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      q0[i] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
      q1[i] = q0[i] + std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    }
    const double bound = motionBound(model, scene, q0, q1);
    // path length of every point, finely sampled
    std::vector<Eigen::Vector3d> prev(points.size());
    std::vector<double> length(points.size(), 0.0);
    for (int s = 0; s <= 200; ++s) {
      const double t = s / 200.0;
      forwardKinematics(model, data, ((1 - t) * q0 + t * q1).eval());
      for (size_t k = 0; k < points.size(); ++k) {
        const Eigen::Vector3d p = data.link_poses[points[k].first] * points[k].second;
        if (s > 0) length[k] += (p - prev[k]).norm();
        prev[k] = p;
      }
    }
    const double longest = *std::max_element(length.begin(), length.end());
    CAPTURE(trial, bound, longest);
    CHECK(longest <= bound + 1e-12);
    CHECK(bound < 10.0 * longest + 1e-3);  // and not absurdly loose
    const int n = sweptSubsteps(model, scene, q0, q1, 0.01);
    CHECK(n == std::max(1, static_cast<int>(std::ceil(bound / 0.01))));
  }
}

TEST_CASE("a thin wall is caught between two states on either side of it", "[collision][swept]") {
  const Model model = floatingShape(Shape::sphere(0.05));
  Data data(model);
  CollisionScene scene(model);
  scene.addObstacle("wall", Shape::box(0.02, 2.0, 2.0), pose(0.103, 0, 0));  // off the sub-step grid
  const Eigen::VectorXd q0 = poseQ(-0.4, 0.1, 0.2), q1 = poseQ(0.6, 0.1, 0.2);
  // neither end state is close to the wall
  for (const auto& q : {q0, q1}) {
    forwardKinematics(model, data, q);
    scene.update(model, data);
    CHECK(scene.contacts(0.05).empty());
  }
  std::vector<SweptContact> swept;
  const int n = sweptContacts(model, data, scene, q0, q1, 0.0, swept, 0.01);
  CHECK(n == 100);  // 1 m of translation, 1 cm per step
  REQUIRE(swept.size() == 1);
  CHECK(swept[0].contact.name_b == "wall");
  CHECK(swept[0].fraction == Approx(0.5).margin(0.011));  // the wall is at the middle of the segment
  CHECK(swept[0].contact.distance == Approx(-0.057).margin(1e-6));  // centre at x = 0.10: pushed back by 0.057
  // gradients w.r.t. both end states: (1 - t) and t times the gradient at q(t)
  Eigen::RowVectorXd g0(model.nq()), g1(model.nq());
  sweptDistanceGradients(model, data, q0, q1, swept[0], g0, g1);
  const Eigen::RowVectorXd g = distanceGradient(model, data, swept[0].contact);
  CHECK((g0 + g1 - g).norm() < 1e-12);
  CHECK(g0.isApprox((1 - swept[0].fraction) * g, 1e-12));
  // finite differences of d(q(t)) with respect to q0 at fixed t
  const auto key = keyOf(swept[0].contact);
  const double t = swept[0].fraction, h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd a = q0, b = q0;
    a[i] += h;
    b[i] -= h;
    const double fd = (pairDistanceAt(model, data, scene, ((1 - t) * a + t * q1).eval(), key) -
                       pairDistanceAt(model, data, scene, ((1 - t) * b + t * q1).eval(), key)) /
                      (2 * h);
    CHECK(g0[i] == Approx(fd).margin(1e-5));
  }
  // the dense validator finds it too, with the pair's names
  Eigen::MatrixXd traj(3, model.nq());
  traj.row(0) = poseQ(-0.8, 0.1, 0.2).transpose();
  traj.row(1) = q0.transpose();
  traj.row(2) = q1.transpose();
  const TrajectoryCheck r = validateTrajectory(model, data, scene, traj);
  CHECK_FALSE(r.collision_free);
  CHECK(r.step == 1);
  CHECK(r.fraction > 0.4);
  CHECK(r.fraction < 0.5);  // first penetrating sub-state: sphere front reaches the wall at x = 0.093
  REQUIRE(r.contact.has_value());
  CHECK(r.contact->name_a == "body");
  CHECK(r.contact->name_b == "wall");
  CHECK(r.reason.find("'wall'") != std::string::npos);
  // a discrete check of the waypoints alone would miss it
  Eigen::MatrixXd ends(2, model.nq());
  ends.row(0) = q0.transpose();
  ends.row(1) = q1.transpose();
  CHECK(validateTrajectory(model, data, scene, ends, 10.0).collision_free);
  CHECK_FALSE(validateTrajectory(model, data, scene, ends, 0.01).collision_free);
  // a collision-free trajectory
  Eigen::MatrixXd free_traj(2, model.nq());
  free_traj.row(0) = poseQ(-0.4, 0.1, 0.2).transpose();
  free_traj.row(1) = poseQ(-0.4, 0.9, 0.5).transpose();
  const TrajectoryCheck ok = validateTrajectory(model, data, scene, free_traj);
  CHECK(ok.collision_free);
  CHECK(ok.step == -1);
  CHECK(ok.states_checked >= 2);  // conservative advancement: 0.85 m of motion >= 0.44 m from the wall
  CHECK(ok.states_checked < 30);  // (the dense grid has 86 states)
  // bad input
  CHECK_THROWS_AS(validateTrajectory(model, data, scene, Eigen::MatrixXd(2, 3)), InvalidArgument);
  CHECK_THROWS_AS(sweptSubsteps(model, scene, q0, q1, 0.0), InvalidArgument);
}

TEST_CASE("swept check of the arm sweeping its forearm through the table", "[collision][swept]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.nq()), q1 = q0;
  q0[model.qIndex("j_shoulder")] = 0.9;
  q0[model.qIndex("j_elbow")] = 0.2;  // above the table
  q1[model.qIndex("j_shoulder")] = 0.9;
  q1[model.qIndex("j_elbow")] = 2.3;  // folded under it
  std::vector<SweptContact> swept;
  sweptContacts(model, data, scene, q0, q1, 0.0, swept);
  bool forearm_table = false;
  for (const auto& s : swept)
    if (s.contact.name_a == "forearm" && s.contact.name_b == "table") {
      forearm_table = true;
      CHECK(s.fraction > 0.0);
      CHECK(s.fraction < 1.0);
    }
  CHECK(forearm_table);
}
