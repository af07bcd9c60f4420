// distanceGradient() against central finite differences of the signed distance on random configurations.
#include <catch2/catch.hpp>

#include "collision_helpers.hpp"

using namespace vkc;
using namespace vkc::testing;

TEST_CASE("distance gradient matches central finite differences (arm among obstacles)", "[collision][gradient]") {
  const Model model = testArm();
  Data data(model);
  CollisionScene scene(model);
  addArmObstacles(scene);
  std::mt19937 rng(7);
  int checked_obstacle_sep = 0, checked_obstacle_pen = 0, checked_self_sep = 0, checked_self_pen = 0;
  int generic_pen = 0, generic_pen_ok = 0;
  auto shapeOf = [&](const Contact& c, bool b) -> ShapeType {
    if (!b) return model.link(c.link_a).collision[c.geom_a].shape.type;
    if (c.link_b >= 0) return model.link(c.link_b).collision[c.geom_b].shape.type;
    return scene.obstacle(c.obstacle).geometries[c.geom_b].shape.type;
  };
  const double h = 1e-5;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i)
      q[i] = std::uniform_real_distribution<double>(model.lowerLimits()[i], model.upperLimits()[i])(rng);
    forwardKinematics(model, data, q);
    scene.update(model, data);
    const auto contacts = scene.contacts(0.1);
    for (const Contact& c : contacts) {
      if (std::abs(c.distance) < 2e-3) continue;  // avoid touching configurations (non-smooth)
      forwardKinematics(model, data, q);
      scene.update(model, data);
      const Eigen::RowVectorXd g = distanceGradient(model, data, c);
      Eigen::RowVectorXd fd(model.nq());
      for (int i = 0; i < model.nq(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        fd[i] = (pairDistanceAt(model, data, scene, qp, keyOf(c)) - pairDistanceAt(model, data, scene, qm, keyOf(c))) /
                (2 * h);
      }
      CAPTURE(trial, c.name_a, c.name_b, c.geom_a, c.geom_b, c.distance, g, fd);
      const double err = (g - fd).lpNorm<Eigen::Infinity>();
      const double tol = 2e-3 * std::max(1.0, fd.lpNorm<Eigen::Infinity>());
      const ShapeType ta = shapeOf(c, false), tb = shapeOf(c, true);
      // exact narrow phases: everything but cylinder/capsule against cylinder/capsule (see fcl_narrowphase.hpp)
      const auto round = [](ShapeType t) { return t == ShapeType::Cylinder || t == ShapeType::Capsule; };
      const bool exact_pair = !(round(ta) && round(tb));
      if (c.distance < 0 && !exact_pair) {
        // penetration of cylinders / capsules against each other: depth from a multi-start minimization of the
        // projection overlap, which is piecewise smooth; checked statistically below
        ++generic_pen;
        generic_pen_ok += err < tol;
      } else {
        CHECK(err < tol);
      }
      if (c.isSelfCollision())
        ++(c.distance < 0 ? checked_self_pen : checked_self_sep);
      else
        ++(c.distance < 0 ? checked_obstacle_pen : checked_obstacle_sep);
    }
  }
  INFO("link-obstacle separated/penetrating " << checked_obstacle_sep << "/" << checked_obstacle_pen
                                               << ", link-link " << checked_self_sep << "/" << checked_self_pen);
  INFO("generic penetrating pairs within tolerance: " << generic_pen_ok << " / " << generic_pen);
  CHECK(generic_pen_ok >= 0.9 * generic_pen);
  CHECK(checked_obstacle_sep >= 20);
  CHECK(checked_obstacle_pen >= 10);
  CHECK(checked_self_sep >= 10);
  CHECK(checked_self_pen >= 5);
}

TEST_CASE("distance gradient of a translating sphere is minus the normal", "[collision][gradient]") {
  const Model model = floatingShape(Shape::sphere(0.1));
  Data data(model);
  CollisionScene scene(model);
  scene.addObstacle("box", Shape::box(1, 1, 1), Eigen::Isometry3d::Identity());
  for (double x : {0.7, 0.58}) {
    forwardKinematics(model, data, poseQ(x, 0.2, 0.1, 0.3, 0.2, 0.1));
    scene.update(model, data);
    const auto cs = scene.contacts(1.0);
    REQUIRE(cs.size() == 1);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, model.nq());
    distanceGradient(model, data, cs[0], G.row(1));  // writes into a row of a larger matrix
    CHECK(G.row(1).head<3>().isApprox(Eigen::RowVector3d(1, 0, 0), 1e-9));
    CHECK(G.row(1).tail<3>().norm() < 1e-9);  // rotating a sphere about its centre does not change d
    CHECK(G.row(0).norm() == 0.0);
  }
  Eigen::RowVectorXd wrong(2);
  forwardKinematics(model, data, poseQ(0.7, 0, 0));
  scene.update(model, data);
  CHECK_THROWS_AS(distanceGradient(model, data, scene.contacts(1.0).at(0), wrong), InvalidArgument);
}
