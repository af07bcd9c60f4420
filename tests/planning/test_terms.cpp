// Every trajectory term's values and linearization against central finite differences on random states.
#include <catch2/catch.hpp>

#include <random>

#include "mini_vkc.hpp"
#include "term_test_helpers.hpp"
#include "vkc/planning/trajectory_terms.hpp"

using namespace vkc;

namespace {

using testing::centralDifferences;
using testing::denseFromTriplets;

Eigen::VectorXd randomTrajectory(const Model& m, int T, std::mt19937& rng) {
  Eigen::VectorXd X(T * m.nq());
  for (int t = 0; t < T; ++t) X.segment(t * m.nq(), m.nq()) = testing::randomConfiguration(m, rng);
  return X;
}

// Analytic sphere-sphere contacts: every sphere geometry against static obstacle spheres, and base vs hand;
// discrete at each waypoint and "swept" at fraction 0.5 of each segment.
struct SphereWorld {
  std::vector<std::pair<Eigen::Vector3d, double>> obstacles;
  std::vector<TrajectoryContact> operator()(const Model& m, const Eigen::MatrixXd& traj, double) const {
    std::vector<TrajectoryContact> out;
    Data d(m);
    struct Ball { int link; Eigen::Vector3d c; double r; };
    for (int t = 0; t < traj.rows(); ++t)
      for (double a : {0.0, 0.5}) {
        if (a > 0 && t + 1 >= traj.rows()) continue;
        Eigen::VectorXd q = traj.row(t).transpose();
        if (a > 0) q = (1 - a) * q + a * traj.row(t + 1).transpose();
        forwardKinematics(m, d, q);
        std::vector<Ball> balls;
        for (int l = 0; l < m.nlinks(); ++l)
          for (const auto& g : m.link(l).collision)
            balls.push_back({l, d.link_poses[l] * g.origin.translation(), g.shape.radius});
        auto add = [&](const Ball& A, const Eigen::Vector3d& cb, double rb, int lb) {
          TrajectoryContact c;
          c.step = t;
          c.fraction = a;
          c.link_a = A.link;
          c.link_b = lb;
          c.normal = (cb - A.c).normalized();
          c.distance = (cb - A.c).norm() - A.r - rb;
          c.point_a = A.c + A.r * c.normal;
          c.point_b = cb - rb * c.normal;
          out.push_back(c);
        };
        for (const auto& b : balls)
          for (const auto& o : obstacles) add(b, o.first, o.second, -1);
        add(balls[0], balls[1].c, balls[1].r, balls[1].link);
      }
    return out;
  }
};

}  // namespace

TEST_CASE("smoothness cost: exact quadratic of Eq. (1)", "[planning][terms]") {
  const Model m = testing::miniVkc();
  const int T = 6, n = m.nq();
  TrajectoryLayout L{T, n};
  Eigen::VectorXd wv = Eigen::VectorXd::LinSpaced(n, 1.0, 3.0), wa = Eigen::VectorXd::Constant(n, 5.0);
  SmoothnessCost cost(L, wv, wa);
  std::mt19937 rng(7);
  const Eigen::VectorXd X = randomTrajectory(m, T, rng);
  // direct evaluation of Eq. (1)
  double direct = 0;
  for (int t = 0; t + 1 < T; ++t)
    for (int j = 0; j < n; ++j) direct += wv[j] * std::pow(X[L.index(t + 1, j)] - X[L.index(t, j)], 2);
  for (int t = 1; t + 1 < T; ++t)
    for (int j = 0; j < n; ++j)
      direct += wa[j] * std::pow(X[L.index(t - 1, j)] - 2 * X[L.index(t, j)] + X[L.index(t + 1, j)], 2);
  CHECK(cost.evaluate(X) == Approx(direct).epsilon(1e-12));
  const Eigen::MatrixXd H(cost.hessian());
  CHECK(0.5 * X.dot(H * X) == Approx(direct).epsilon(1e-12));
  const auto lin = cost.linearize(X);
  const Eigen::MatrixXd Jfd = centralDifferences([&](const Eigen::VectorXd& x) { return cost.residuals(x); }, X);
  CHECK((denseFromTriplets(lin.jacobian, cost.rows(), L.size()) - Jfd).cwiseAbs().maxCoeff() < 1e-7);
}

TEST_CASE("velocity, acceleration limits and joint goal rows (Eqs. (3), (5))", "[planning][terms]") {
  const Model m = testing::miniVkc();
  const int T = 5, n = m.nq();
  TrajectoryLayout L{T, n};
  std::mt19937 rng(3);
  const Eigen::VectorXd X = randomTrajectory(m, T, rng);
  const LinearTerm vel = velocityLimits(L, Eigen::VectorXd::Constant(n, 0.5));
  const LinearTerm acc = accelerationLimits(L, Eigen::VectorXd::Constant(n, 0.3));
  REQUIRE(vel.rows() == (T - 1) * n);
  REQUIRE(acc.rows() == (T - 2) * n);
  const Eigen::VectorXd v = vel.evaluate(X), a = acc.evaluate(X);
  for (int t = 0; t + 1 < T; ++t)
    for (int j = 0; j < n; ++j) {
      const double dq = X[L.index(t + 1, j)] - X[L.index(t, j)];
      CHECK(v[t * n + j] == Approx(dq));
      CHECK(vel.violations(X)[t * n + j] == Approx(std::max(0.0, std::abs(dq) - 0.5)).margin(1e-15));
    }
  for (int t = 1; t + 1 < T; ++t)
    for (int j = 0; j < n; ++j)
      CHECK(a[(t - 1) * n + j] == Approx(X[L.index(t - 1, j)] - 2 * X[L.index(t, j)] + X[L.index(t + 1, j)]));
  for (const LinearTerm* term : {&vel, &acc}) {
    const Eigen::MatrixXd Jfd = centralDifferences([&](const Eigen::VectorXd& x) { return term->evaluate(x); }, X);
    CHECK((denseFromTriplets(term->entries(), term->rows(), L.size()) - Jfd).cwiseAbs().maxCoeff() < 1e-7);
  }
  const LinearTerm goal = jointGoal(m, L, "hinge", 1.2, 0.05);
  CHECK(goal.evaluate(X)[0] == Approx(X[L.index(T - 1, m.qIndex("hinge"))]));
  CHECK(goal.lower()[0] == Approx(1.15));
  CHECK(goal.upper()[0] == Approx(1.25));
  CHECK_THROWS_AS(jointGoal(m, L, "no_such_joint", 1.0, 0.05), InvalidArgument);
}

TEST_CASE("variable bounds fix q_1 and apply joint limits (Eq. (4))", "[planning][terms]") {
  const Model m = testing::miniVkc();
  std::mt19937 rng(5);
  const Eigen::VectorXd q0 = testing::randomConfiguration(m, rng);
  Eigen::VectorXd lo, hi;
  variableBounds(m, q0, 4, lo, hi);
  CHECK(lo.head(m.nq()) == q0);
  CHECK(hi.head(m.nq()) == q0);
  CHECK(lo.tail(m.nq()) == m.lowerLimits());
  CHECK(hi.tail(m.nq()) == m.upperLimits());
}

TEST_CASE("closed chain and Cartesian goal: values and Jacobians vs finite differences (Eqs. (2), (3))",
          "[planning][terms]") {
  const Model m = testing::miniVkc();
  const int T = 4, n = m.nq();
  TrajectoryLayout L{T, n};
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd X = randomTrajectory(m, T, rng);
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = expSO3(Eigen::Vector3d::Random().eval() * 1.2);
    target.translation() = Eigen::Vector3d::Random();
    auto cc = closedChainTerm(m, L, "frame", target, 10.0);
    // value check: weighted poseError at every waypoint
    const Eigen::VectorXd val = cc->evaluate(X);
    REQUIRE(val.size() == 6 * T);
    Data d(m);
    for (int t = 0; t < T; ++t) {
      forwardKinematics(m, d, X.segment(t * n, n));
      const Vector6<double> e = poseError<double>(target, d.link_poses[m.linkIndex("frame")]);
      CHECK((val.segment(6 * t, 6) - 10.0 * e).norm() < 1e-12);
    }
    const auto lin = cc->linearize(X);
    const Eigen::MatrixXd Jfd = centralDifferences([&](const Eigen::VectorXd& x) { return cc->evaluate(x); }, X);
    CAPTURE(trial);
    CHECK((denseFromTriplets(lin.jacobian, lin.values.size(), L.size()) - Jfd).cwiseAbs().maxCoeff() < 1e-5);

    Vector6<double> w;
    w << 1, 2, 3, 0, 0, 0;  // position only
    auto goal = poseGoalTerm(m, L, "hand", target, w);
    const auto gl = goal->linearize(X);
    REQUIRE(gl.values.size() == 3);
    const Eigen::MatrixXd Gfd = centralDifferences([&](const Eigen::VectorXd& x) { return goal->evaluate(x); }, X);
    CHECK((denseFromTriplets(gl.jacobian, 3, L.size()) - Gfd).cwiseAbs().maxCoeff() < 1e-5);
    // only the last waypoint has non-zero columns
    CHECK(Gfd.leftCols((T - 1) * n).cwiseAbs().maxCoeff() < 1e-9);
  }
  CHECK_THROWS_AS(closedChainTerm(m, L, "no_link", Eigen::Isometry3d::Identity()), InvalidArgument);
}

TEST_CASE("collision hinges: discrete and swept contacts linearized vs finite differences (Eqs. (6), (7))",
          "[planning][terms]") {
  const Model m = testing::miniVkc();
  const int T = 4, n = m.nq();
  TrajectoryLayout L{T, n};
  SphereWorld world;
  world.obstacles = {{Eigen::Vector3d(1.0, 0.5, 0.4), 0.2}, {Eigen::Vector3d(-0.5, -0.8, 0.2), 0.3}};
  CollisionTerm term(m, L, world, 0.01, 100.0);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd X = randomTrajectory(m, T, rng);
    const auto contacts = term.findContacts(X);
    const auto lin = term.linearize(X);
    REQUIRE(lin.values.size() == static_cast<int>(contacts.size()));
    for (std::size_t i = 0; i < contacts.size(); ++i) CHECK(lin.values[i] == Approx(0.01 - contacts[i].distance));
    const Eigen::MatrixXd Jfd = centralDifferences([&](const Eigen::VectorXd& x) { return term.evaluate(x); }, X);
    CAPTURE(trial);
    CHECK((denseFromTriplets(lin.jacobian, lin.values.size(), L.size()) - Jfd).cwiseAbs().maxCoeff() < 1e-5);
    const Eigen::VectorXd viol = term.violations(lin.values);
    for (int i = 0; i < viol.size(); ++i) CHECK(viol[i] == Approx(std::max(0.0, lin.values[i])));
  }
}
