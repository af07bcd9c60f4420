// Tests of the SCO solver (vkc/optim/sco.hpp) on classic NLPs and small trajectory / arm problems.
#include <catch2/catch.hpp>

#include "qp_test_helpers.hpp"
#include "vkc/optim/sco.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <limits>
#include <set>

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using vkc::testing::kInf;

vkc::ScoLinearization denseLin(const Eigen::VectorXd& v, const Eigen::MatrixXd& J) {
  vkc::ScoLinearization L;
  L.values = v;
  L.jacobian = J.sparseView();
  return L;
}

// Central finite-difference Jacobian of a term, for checking analytic Jacobians.
Eigen::MatrixXd fdJacobian(const vkc::ScoEvaluateFn& f, const Eigen::VectorXd& x) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  const double h = 1e-6;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

// Hock-Schittkowski 71.
vkc::ScoProblem hs71() {
  vkc::ScoProblem p;
  p.setVariables(4, Eigen::Vector4d::Constant(1.0), Eigen::Vector4d::Constant(5.0), {"x1", "x2", "x3", "x4"});
  // f = x1 x4 (x1 + x2 + x3) + x3 > 0 on the box: a squared error of r = sqrt(f) (Gauss-Newton gives a convex
  // model f0 + grad f . dx + (grad f . dx)^2 / (4 f0)).
  auto f = [](const Eigen::VectorXd& x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; };
  vkc::ScoCostTerm cost;
  cost.name = "objective";
  cost.kind = vkc::ScoCostKind::SquaredError;
  cost.evaluate = [f](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, std::sqrt(f(x))); };
  cost.linearize = [f](const Eigen::VectorXd& x) {
    Eigen::RowVector4d g;
    g << x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1.0, x[0] * (x[0] + x[1] + x[2]);
    const double r = std::sqrt(f(x));
    return denseLin(Eigen::VectorXd::Constant(1, r), g / (2 * r));
  };
  p.addCost(cost);
  vkc::ScoConstraintTerm prod;
  prod.name = "product >= 25";
  prod.kind = vkc::ScoConstraintKind::Inequality;
  prod.linearize = [](const Eigen::VectorXd& x) {
    Eigen::RowVector4d g;
    g << x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2];
    return denseLin(Eigen::VectorXd::Constant(1, 25.0 - x.prod()), -g);
  };
  p.addConstraint(prod);
  vkc::ScoConstraintTerm sphere;
  sphere.name = "sum of squares = 40";
  sphere.kind = vkc::ScoConstraintKind::Equality;
  sphere.linearize = [](const Eigen::VectorXd& x) {
    return denseLin(Eigen::VectorXd::Constant(1, x.squaredNorm() - 40.0), 2.0 * x.transpose());
  };
  p.addConstraint(sphere);
  return p;
}

// Rosenbrock residuals r = [1 - x, 10 (y - x^2)].
vkc::ScoCostTerm rosenbrock() {
  vkc::ScoCostTerm c;
  c.name = "rosenbrock";
  c.kind = vkc::ScoCostKind::SquaredError;
  c.linearize = [](const Eigen::VectorXd& x) {
    Eigen::Vector2d r(1.0 - x[0], 10.0 * (x[1] - x[0] * x[0]));
    Eigen::Matrix2d J;
    J << -1.0, 0.0, -20.0 * x[0], 10.0;
    return denseLin(r, J);
  };
  return c;
}

// Disk constraint x^2 + y^2 <= radius2.
vkc::ScoConstraintTerm disk(double radius2) {
  vkc::ScoConstraintTerm c;
  c.name = "disk";
  c.kind = vkc::ScoConstraintKind::Inequality;
  c.linearize = [radius2](const Eigen::VectorXd& x) {
    return denseLin(Eigen::VectorXd::Constant(1, x.squaredNorm() - radius2), 2.0 * x.transpose());
  };
  return c;
}

// Second-order smoothness Hessian sum_t |p_{t+1} - p_t|^2 over T points of dimension d (variables interleaved).
SpMat velocityHessian(int T, int d) {
  std::vector<Eigen::Triplet<double>> tr;
  for (int t = 0; t + 1 < T; ++t)
    for (int k = 0; k < d; ++k) {
      const int a = t * d + k, b = (t + 1) * d + k;
      tr.emplace_back(a, a, 2.0);
      tr.emplace_back(b, b, 2.0);
      tr.emplace_back(a, b, -2.0);
      tr.emplace_back(b, a, -2.0);
    }
  SpMat H(T * d, T * d);
  H.setFromTriplets(tr.begin(), tr.end());
  return H;
}

// min |x - (2, 2)|^2 over [-10, 10]^2 subject to one inequality row (the exact_model_stop cases).
template <typename Linearize>
vkc::ScoProblem towardTwoTwo(const char* row_name, Linearize linearize) {
  vkc::ScoProblem p;
  p.setVariables(2, Eigen::Vector2d::Constant(-10.0), Eigen::Vector2d::Constant(10.0));
  SpMat H(2, 2);
  H.insert(0, 0) = 2.0;
  H.insert(1, 1) = 2.0;
  p.addQuadraticCost(H, Eigen::Vector2d(-4.0, -4.0), 8.0);
  vkc::ScoConstraintTerm row;
  row.name = row_name;
  row.kind = vkc::ScoConstraintKind::Inequality;
  row.linearize = linearize;
  p.addConstraint(row);
  return p;
}

}  // namespace

TEST_CASE("sco: Hock-Schittkowski 71", "[sco]") {
  const vkc::ScoProblem p = hs71();
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-6;
  s.min_approx_improve = 1e-8;
  s.min_trust_box_size = 1e-6;
  const vkc::ScoResult r = vkc::solveSco(p, Eigen::Vector4d(1, 5, 5, 1), s);
  CAPTURE(r.reason, r.x.transpose(), r.cost, r.iterations, r.qp_solves);
  REQUIRE(r.status == vkc::ScoStatus::Converged);
  CHECK(r.cost == Approx(17.0140173).epsilon(1e-5));
  CHECK((r.x - Eigen::Vector4d(1.0, 4.7429994, 3.8211503, 1.3794082)).lpNorm<Eigen::Infinity>() < 1e-3);
  CHECK(r.worst_violation < 1e-6);
  CHECK(r.x.prod() >= 25.0 - 1e-5);
  CHECK(r.x.squaredNorm() == Approx(40.0).margin(1e-5));
  CHECK(static_cast<int>(r.history.size()) == r.qp_solves);
  CHECK(r.qp_time > 0.0);
  CHECK(r.callback_time > 0.0);
  CHECK(r.qp_time + r.callback_time <= r.total_time * 1.0001 + 1e-6);
  // every QP has the same rows and the same (dense) Jacobian pattern: one symbolic analysis for all of them
  CHECK(r.iterations > 1);
  CHECK(r.qp_symbolic_analyses == 1);
}

TEST_CASE("sco: HS71 with TrajOpt's reference loop (no second-order correction) and default settings", "[sco]") {
  const vkc::ScoProblem p = hs71();
  vkc::ScoSettings s;  // reference defaults
  const vkc::ScoResult with_soc = vkc::solveSco(p, Eigen::Vector4d(1, 5, 5, 1), s);
  REQUIRE(with_soc.status == vkc::ScoStatus::Converged);
  CHECK(with_soc.cost == Approx(17.0140173).epsilon(1e-5));
  CHECK(with_soc.worst_violation < s.cnt_tolerance);
  s.second_order_correction = false;
  s.max_iter = 500;
  const vkc::ScoResult plain = vkc::solveSco(p, Eigen::Vector4d(1, 5, 5, 1), s);
  CAPTURE(plain.reason, plain.iterations, with_soc.iterations);
  REQUIRE(plain.status == vkc::ScoStatus::Converged);
  CHECK(plain.cost == Approx(17.0140173).epsilon(1e-3));
  CHECK(with_soc.iterations < plain.iterations);  // the correction avoids the zig-zag along the sphere
  for (const auto& h : plain.history) CHECK_FALSE(h.second_order_correction);
}

TEST_CASE("sco: Rosenbrock constrained to the unit disk", "[sco]") {
  vkc::ScoProblem p;
  p.setVariables(2, Eigen::Vector2d::Constant(-kInf), Eigen::Vector2d::Constant(kInf));
  p.addCost(rosenbrock());
  p.addConstraint(disk(1.0));
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-7;
  s.min_approx_improve = 1e-10;
  s.min_trust_box_size = 1e-7;
  s.max_iter = 200;
  const vkc::ScoResult r = vkc::solveSco(p, Eigen::Vector2d(-1.0, 0.0), s);
  CAPTURE(r.reason, r.x.transpose(), r.cost, r.iterations);
  REQUIRE(r.status == vkc::ScoStatus::Converged);
  // Reference optimum (KKT point on the circle): (0.786415, 0.617698), f = 0.0456748.
  CHECK(r.x[0] == Approx(0.786415).margin(1e-4));
  CHECK(r.x[1] == Approx(0.617698).margin(1e-4));
  CHECK(r.cost == Approx(0.0456748).epsilon(1e-3));
  CHECK(r.x.squaredNorm() <= 1.0 + 1e-6);
  // KKT check: grad f parallel to -grad g, multiplier >= 0.
  const Eigen::Vector2d x = r.x;
  const Eigen::Vector2d gf(-2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]), 200 * (x[1] - x[0] * x[0]));
  const Eigen::Vector2d gg = 2 * x;
  const double lambda = -gf.dot(gg) / gg.squaredNorm();
  CHECK(lambda > 0);
  CHECK((gf + lambda * gg).norm() < 1e-3);

  // The iteration limit is reported.
  vkc::ScoSettings lim = s;
  lim.max_iter = 1;
  const vkc::ScoResult rl = vkc::solveSco(p, Eigen::Vector2d(-1.0, 0.0), lim);
  CHECK(rl.status == vkc::ScoStatus::IterationLimit);
  CHECK(rl.reason.find("iteration limit") != std::string::npos);
}

namespace {

// A 2-D point trajectory from (0, 0) to (1, 0) past a disc offset upwards: velocity cost, start and goal as bounds,
// and a collision-like term with one row per waypoint near the disc (the row count changes between linearizations;
// `row_counts`, if given, collects them). x0 is the straight line.
struct PointObstacle {
  static constexpr int T = 20, d = 2, n = T * d;
  const Eigen::Vector2d start{0.0, 0.0}, goal{1.0, 0.0}, center{0.5, 0.03};
  const double radius = 0.2, margin = 0.02, buffer = 0.05;
  Eigen::VectorXd lb, ub, x0;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&, std::vector<Eigen::Triplet<double>>*)> rows;
  vkc::ScoConstraintTerm obs;
  vkc::ScoProblem p;

  explicit PointObstacle(std::set<Eigen::Index>* row_counts = nullptr) {
    lb = Eigen::VectorXd::Constant(n, -kInf), ub = Eigen::VectorXd::Constant(n, kInf);
    lb.head(2) = ub.head(2) = start;
    lb.tail(2) = ub.tail(2) = goal;
    p.setVariables(n, lb, ub);
    p.addQuadraticCost(velocityHessian(T, d), Eigen::VectorXd::Zero(n), 0.0, "velocity");
    const Eigen::Vector2d c = center;
    const double reach = radius + margin + buffer, keep = radius + margin;
    rows = [c, reach, keep](const Eigen::VectorXd& x, std::vector<Eigen::Triplet<double>>* tr) {
      std::vector<double> vals;
      for (int t = 0; t < T; ++t) {
        const Eigen::Vector2d dvec = x.segment<2>(2 * t) - c;
        const double dist = dvec.norm();
        if (dist >= reach) continue;
        const Eigen::Vector2d nrm = dvec / std::max(dist, 1e-12);
        if (tr) {
          tr->emplace_back(static_cast<int>(vals.size()), 2 * t, -nrm[0]);
          tr->emplace_back(static_cast<int>(vals.size()), 2 * t + 1, -nrm[1]);
        }
        vals.push_back(keep - dist);  // <= 0
      }
      return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(vals.data(), static_cast<Eigen::Index>(vals.size())));
    };
    obs.name = "obstacle";
    obs.kind = vkc::ScoConstraintKind::Inequality;
    auto f = rows;
    obs.evaluate = [f](const Eigen::VectorXd& x) { return f(x, nullptr); };
    obs.linearize = [f, row_counts](const Eigen::VectorXd& x) {
      std::vector<Eigen::Triplet<double>> tr;
      Eigen::VectorXd v = f(x, &tr);
      if (row_counts) row_counts->insert(v.size());
      return vkc::ScoLinearization::fromTriplets(v, tr, n);
    };
    p.addConstraint(obs);
    x0.resize(n);
    for (int t = 0; t < T; ++t) x0.segment<2>(2 * t) = start + (goal - start) * t / (T - 1.0);
  }
};

}  // namespace

TEST_CASE("sco: 2-D point trajectory around a circular obstacle (rows vary)", "[sco]") {
  std::set<Eigen::Index> row_counts;
  const PointObstacle po(&row_counts);
  const int T = po.T, d = po.d, n = po.n;
  const Eigen::Vector2d start = po.start, goal = po.goal, center = po.center;
  const double radius = po.radius, margin = po.margin;
  const Eigen::VectorXd &lb = po.lb, &ub = po.ub, &x0 = po.x0;
  const vkc::ScoProblem& p = po.p;
  const vkc::ScoConstraintTerm& obs = po.obs;
  const auto rows = po.rows;
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-4;
  s.record_iterates = true;
  const vkc::ScoResult r = vkc::solveSco(p, x0, s);
  CAPTURE(r.reason, r.iterations, r.qp_solves);
  REQUIRE(r.status == vkc::ScoStatus::Converged);
  // the obstacle rows come and go with the waypoints near the circle: the QP patterns differ, and each new one is
  // analyzed (at most once per QP set up)
  CHECK(r.qp_symbolic_analyses > 1);
  CHECK(r.qp_symbolic_analyses <= r.iterations);
  CHECK(r.x.head(2).isApprox(start));
  // Recorded trial points respect the bounds and the trust box of their QP; the last accepted one is the result.
  Eigen::VectorXd last_accepted = x0;
  for (const auto& h : r.history) {
    if (h.x.size() == 0) continue;
    CHECK(h.x.head(2).isApprox(start));
    if (h.accepted) last_accepted = h.x;
  }
  CHECK((last_accepted - r.x).norm() < 1e-12);
  CHECK((r.x.tail(2) - goal).norm() < 1e-12);
  for (int t = 0; t < T; ++t) CHECK((r.x.segment<2>(2 * t) - center).norm() >= radius + margin - 1e-4);
  // The obstacle is offset upwards, so the path goes below it.
  CHECK(r.x[2 * (T / 2) + 1] < center[1] - radius);
  // Cost: at least the straight line's, and below a detour through the bounding square.
  const double straight = 1.0 / (T - 1.0);
  CHECK(r.cost >= straight);
  CHECK(r.cost < 2.0 * straight * 3.0);
  CHECK(row_counts.size() >= 2);  // the number of reported rows changed between linearizations
  // The reported history is consistent.
  int accepted = 0;
  for (const auto& h : r.history) accepted += h.accepted ? 1 : 0;
  CHECK(accepted == r.accepted_steps);
  CHECK(r.history.front().worst_violation < r.history.front().merit);

  // The same obstacle as a hinge cost (weight 100) gives a similar path.
  vkc::ScoProblem ph;
  ph.setVariables(n, lb, ub);
  ph.addQuadraticCost(velocityHessian(T, d), Eigen::VectorXd::Zero(n), 0.0, "velocity");
  vkc::ScoCostTerm hinge;
  hinge.name = "obstacle hinge";
  hinge.kind = vkc::ScoCostKind::Hinge;
  hinge.weight = 100.0;
  hinge.evaluate = obs.evaluate;
  hinge.linearize = [rows, cols = n](const Eigen::VectorXd& x) {
    std::vector<Eigen::Triplet<double>> tr;
    Eigen::VectorXd v = rows(x, &tr);
    return vkc::ScoLinearization::fromTriplets(v, tr, cols);
  };
  ph.addCost(hinge);
  const vkc::ScoResult rh = vkc::solveSco(ph, x0, s);
  REQUIRE(rh.status == vkc::ScoStatus::Converged);
  for (int t = 0; t < T; ++t) CHECK((rh.x.segment<2>(2 * t) - center).norm() >= radius + margin - 1e-3);
  CHECK(rh.cost == Approx(r.cost).epsilon(1e-2));
}

namespace {

// Planar 3-link arm with unit links; joint positions p_0 = 0, p_1, p_2, p_3 (end effector).
struct Arm {
  static Eigen::Vector2d point(const Eigen::VectorXd& q, int link, double s) {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    double a = 0.0;
    for (int i = 0; i <= link; ++i) {
      a += q[i];
      const double len = (i == link) ? s : 1.0;
      p += len * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return p;
  }
  // d point / d q for the point at fraction s of link `link`.
  static Eigen::Matrix<double, 2, 3> jacobian(const Eigen::VectorXd& q, int link, double s) {
    Eigen::Matrix<double, 2, 3> J = Eigen::Matrix<double, 2, 3>::Zero();
    const Eigen::Vector2d p = point(q, link, s);
    Eigen::Vector2d joint = Eigen::Vector2d::Zero();
    double a = 0.0;
    for (int i = 0; i <= link; ++i) {
      const Eigen::Vector2d r = p - joint;
      J.col(i) = Eigen::Vector2d(-r[1], r[0]);
      a += q[i];
      joint += Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return J;
  }
};

// Vertical wall: segment from (1.2, -2) to (1.2, wall_top), thickness 2 * wall_half.
constexpr double kWallX = 1.2, kWallTop = 0.9, kWallHalf = 0.05;

double wallDistance(const Eigen::Vector2d& p, Eigen::Vector2d* grad) {
  const Eigen::Vector2d c(kWallX, std::clamp(p[1], -2.0, kWallTop));
  const Eigen::Vector2d dv = p - c;
  const double dist = dv.norm();
  if (grad) *grad = dv / std::max(dist, 1e-12);
  return dist - kWallHalf;
}

}  // namespace

TEST_CASE("sco: planar 3-link arm reaches a target behind a wall", "[sco]") {
  const Eigen::Vector2d target(1.75, 0.2);
  const double margin = 0.03, buffer = 0.1;
  const int samples = 21;
  vkc::ScoProblem p;
  p.setVariables(3, Eigen::Vector3d::Constant(-M_PI), Eigen::Vector3d::Constant(M_PI), {"q1", "q2", "q3"});
  const Eigen::Vector3d q_init(1.0, -0.5, -0.5);
  // Stay close to the initial configuration: |q - q_init|^2 * 0.01.
  p.addQuadraticCost(SpMat(0.02 * Eigen::MatrixXd::Identity(3, 3).sparseView()), -0.02 * q_init,
                     0.01 * q_init.squaredNorm(), "stay close");
  vkc::ScoConstraintTerm reach;
  reach.name = "reach target";
  reach.kind = vkc::ScoConstraintKind::Equality;
  reach.evaluate = [target](const Eigen::VectorXd& q) { return Eigen::VectorXd(Arm::point(q, 2, 1.0) - target); };
  reach.linearize = [target](const Eigen::VectorXd& q) {
    return denseLin(Arm::point(q, 2, 1.0) - target, Arm::jacobian(q, 2, 1.0));
  };
  p.addConstraint(reach);
  auto wallRows = [=](const Eigen::VectorXd& q, Eigen::MatrixXd* J) {
    std::vector<double> vals;
    std::vector<Eigen::RowVector3d> jr;
    for (int link = 0; link < 3; ++link)
      for (int k = 0; k < samples; ++k) {
        const double s = static_cast<double>(k) / (samples - 1);
        Eigen::Vector2d g;
        const double dist = wallDistance(Arm::point(q, link, s), &g);
        if (dist >= margin + buffer) continue;
        vals.push_back(margin - dist);
        jr.push_back(-g.transpose() * Arm::jacobian(q, link, s));
      }
    if (J) {
      J->resize(static_cast<Eigen::Index>(vals.size()), 3);
      for (std::size_t i = 0; i < jr.size(); ++i) J->row(static_cast<Eigen::Index>(i)) = jr[i];
    }
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(vals.data(), static_cast<Eigen::Index>(vals.size())));
  };
  vkc::ScoConstraintTerm wall;
  wall.name = "wall clearance";
  wall.kind = vkc::ScoConstraintKind::Inequality;
  wall.evaluate = [wallRows](const Eigen::VectorXd& q) { return wallRows(q, nullptr); };
  wall.linearize = [wallRows](const Eigen::VectorXd& q) {
    Eigen::MatrixXd J;
    Eigen::VectorXd v = wallRows(q, &J);
    return denseLin(v, J);
  };
  p.addConstraint(wall);

  // The analytic arm Jacobian agrees with finite differences.
  const Eigen::Vector3d qt(0.3, -0.7, 1.1);
  const vkc::ScoEvaluateFn ee = [](const Eigen::VectorXd& q) { return Eigen::VectorXd(Arm::point(q, 2, 0.6)); };
  CHECK((fdJacobian(ee, qt) - Arm::jacobian(qt, 2, 0.6)).norm() < 1e-7);

  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-4;
  const vkc::ScoResult r = vkc::solveSco(p, q_init, s);
  CAPTURE(r.reason, r.x.transpose(), r.iterations, r.qp_solves);
  REQUIRE(r.status == vkc::ScoStatus::Converged);
  CHECK((Arm::point(r.x, 2, 1.0) - target).norm() < 2e-4);
  // Dense check: no point of any link penetrates the wall.
  double min_dist = kInf;
  for (int link = 0; link < 3; ++link)
    for (int k = 0; k <= 400; ++k) min_dist = std::min(min_dist, wallDistance(Arm::point(r.x, link, k / 400.0), nullptr));
  CHECK(min_dist > 0.0);
  CHECK(r.constraint_violations.size() == 2);
  CHECK(r.constraint_violations.maxCoeff() < 1e-4);
  // Starting stretched through the wall is harder but must not crash; it returns a status with a reason.
  const vkc::ScoResult r2 = vkc::solveSco(p, Eigen::Vector3d(0.2, 0.0, 0.0), s);
  CHECK(!r2.reason.empty());
}

TEST_CASE("sco: bounds, hard linear constraints and l1 costs", "[sco]") {
  SECTION("x0 is clamped into both bounds and the optimum respects them") {
    vkc::ScoProblem p;
    p.setVariables(2, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
    // |x - (2, -1)|^2
    p.addQuadraticCost(SpMat(2.0 * Eigen::MatrixXd::Identity(2, 2).sparseView()), Eigen::Vector2d(-4, 2), 5.0);
    Eigen::Vector2d seen = Eigen::Vector2d::Constant(kInf);
    vkc::ScoCostTerm probe;  // zero-weight term that records where it is first linearized
    probe.name = "probe";
    probe.weight = 0.0;
    probe.linearize = [&seen](const Eigen::VectorXd& x) {
      if (!std::isfinite(seen[0])) seen = x;
      return denseLin(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 2));
    };
    p.addCost(probe);
    vkc::ScoSettings s;
    s.initial_trust_box_size = 0.5;
    const vkc::ScoResult r = vkc::solveSco(p, Eigen::Vector2d(-5, 7), s);
    REQUIRE(r.status == vkc::ScoStatus::Converged);
    CHECK(seen.isApprox(Eigen::Vector2d(0, 1)));
    CHECK(r.x[0] == Approx(1.0).margin(1e-6));
    CHECK(r.x[1] == Approx(0.0).margin(1e-6));
    CHECK(r.cost == Approx(2.0).margin(1e-5));
  }
  SECTION("a hard linear equality is kept exactly") {
    vkc::ScoProblem p;
    p.setVariables(2, Eigen::Vector2d::Constant(-10), Eigen::Vector2d::Constant(10));
    p.addCost(rosenbrock());
    p.addLinearConstraint(SpMat(Eigen::RowVector2d(1.0, 1.0).sparseView()), Eigen::VectorXd::Constant(1, 1.5),
                          Eigen::VectorXd::Constant(1, 1.5), "x + y = 1.5");
    vkc::ScoSettings s;
    s.min_approx_improve = 1e-10;
    s.min_trust_box_size = 1e-7;
    s.max_iter = 200;
    const vkc::ScoResult r = vkc::solveSco(p, Eigen::Vector2d(0.75, 0.75), s);
    REQUIRE(r.status == vkc::ScoStatus::Converged);
    CHECK(r.x.sum() == Approx(1.5).margin(1e-6));
    // Optimum on the line y = 1.5 - x: minimize (1-x)^2 + 100 (1.5 - x - x^2)^2 -> stationary near x = 0.8252.
    const double x = r.x[0];
    const double dfdx = -2 * (1 - x) + 200 * (1.5 - x - x * x) * (-1 - 2 * x);
    CHECK(std::abs(dfdx) < 1e-3);
  }
  SECTION("absolute-error cost reaches its kink exactly") {
    vkc::ScoProblem p;
    p.setVariables(1, Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 10.0));
    vkc::ScoCostTerm c;
    c.name = "|x^2 - 9|";
    c.kind = vkc::ScoCostKind::AbsoluteError;
    c.weight = 2.0;
    c.linearize = [](const Eigen::VectorXd& x) {
      return denseLin(Eigen::VectorXd::Constant(1, x[0] * x[0] - 9.0), Eigen::MatrixXd::Constant(1, 1, 2 * x[0]));
    };
    p.addCost(c);
    const vkc::ScoResult r = vkc::solveSco(p, Eigen::VectorXd::Constant(1, 1.0));
    REQUIRE(r.status == vkc::ScoStatus::Converged);
    CHECK(r.x[0] == Approx(3.0).margin(1e-4));
    CHECK(r.cost_values[0] == Approx(0.0).margin(1e-3));
  }
}

// A 1-D trajectory of 5 waypoints with a jump of 1 between waypoints 2 and 3, hard velocity rows
// |q_{t+1} - q_t| <= 0.3, the ends held at 0 and 1 by an equality term and a smoothness cost: the first QP is
// primal infeasible (the trust box 0.1 lets q_3 - q_2 change by at most 0.2, the rows need a change of 0.7), as the
// door's act stage had it when its starting trajectory jumped between two waypoints.
vkc::ScoProblem jumpingTrajectory() {
  vkc::ScoProblem p;
  p.setVariables(5, Eigen::VectorXd::Constant(5, -kInf), Eigen::VectorXd::Constant(5, kInf));
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(4, 5);  // q_{t+1} - q_t
  for (int t = 0; t < 4; ++t) V(t, t) = -1.0, V(t, t + 1) = 1.0;
  p.addQuadraticCost(SpMat((2.0 * V.transpose() * V).sparseView()), Eigen::VectorXd::Zero(5), 0.0, "smoothness");
  p.addLinearConstraint(SpMat(V.sparseView()), Eigen::VectorXd::Constant(4, -0.3), Eigen::VectorXd::Constant(4, 0.3),
                        "velocity");
  vkc::ScoConstraintTerm ends;
  ends.name = "q_0 = 0, q_4 = 1";
  ends.kind = vkc::ScoConstraintKind::Equality;
  ends.linearize = [](const Eigen::VectorXd& x) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, 5);
    J(0, 0) = 1.0, J(1, 4) = 1.0;
    return denseLin(Eigen::Vector2d(x[0], x[4] - 1.0), J);
  };
  p.addConstraint(ends);
  return p;
}

TEST_CASE("sco: an infeasible QP makes the hard linear rows elastic (l1 penalties), and the optimum is reached",
          "[sco]") {
  const vkc::ScoProblem p = jumpingTrajectory();
  Eigen::VectorXd x0(5);
  x0 << 0, 0, 0, 1, 1;
  vkc::ScoSettings s;
  s.initial_trust_box_size = 0.1;
  s.min_approx_improve = 1e-8;
  SECTION("elastic (the default)") {
    const vkc::ScoResult r = vkc::solveSco(p, x0, s);
    REQUIRE(r.status == vkc::ScoStatus::Converged);
    CHECK(r.elastic);
    REQUIRE(!r.history.empty());
    CHECK(r.history.front().qp_status == vkc::QpStatus::PrimalInfeasible);
    CHECK(r.history.back().qp_status == vkc::QpStatus::Solved);
    // the smoothest trajectory from 0 to 1 is the ramp t / 4 (steps 0.25 < 0.3: the velocity rows are inactive)
    for (int t = 0; t < 5; ++t) CHECK(r.x[t] == Approx(0.25 * t).margin(2e-3));
    for (int t = 0; t < 4; ++t) CHECK(std::abs(r.x[t + 1] - r.x[t]) <= 0.3 + 1e-4);
    CHECK(r.constraint_violations.size() == 1);  // the problem's terms only, not the elastic ones
    CHECK(r.penalty_coefficients.size() == 1);
  }
  SECTION("a feasible start never goes elastic") {
    Eigen::VectorXd ramp(5);
    ramp << 0, 0.2, 0.4, 0.6, 0.8;
    const vkc::ScoResult r = vkc::solveSco(p, ramp, s);
    REQUIRE(r.status == vkc::ScoStatus::Converged);
    CHECK_FALSE(r.elastic);
    for (int t = 0; t < 5; ++t) CHECK(r.x[t] == Approx(0.25 * t).margin(2e-3));
  }
  SECTION("elastic_linear_constraints off: three infeasible QPs with a shrinking box are a QP failure") {
    s.elastic_linear_constraints = false;
    const vkc::ScoResult r = vkc::solveSco(p, x0, s);
    CHECK(r.status == vkc::ScoStatus::QpFailure);
    CHECK(r.reason.find("PrimalInfeasible") != std::string::npos);
    CHECK_FALSE(r.elastic);
    REQUIRE(r.history.size() == 3);
    CHECK(r.history[1].trust_radius < r.history[0].trust_radius);
  }
}

TEST_CASE("sco: failures are reported with a status and a reason", "[sco]") {
  SECTION("conflicting constraints hit the penalty limit") {
    vkc::ScoProblem p;
    p.setVariables(1, Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, kInf));
    for (double sign : {1.0, -1.0}) {
      vkc::ScoConstraintTerm c;
      c.name = sign > 0 ? "x^3 <= -1" : "x^3 >= 1";
      c.linearize = [sign](const Eigen::VectorXd& x) {
        return denseLin(Eigen::VectorXd::Constant(1, sign * (x[0] * x[0] * x[0] + sign)),
                        Eigen::MatrixXd::Constant(1, 1, sign * 3 * x[0] * x[0]));
      };
      p.addConstraint(c);
    }
    const vkc::ScoResult r = vkc::solveSco(p, Eigen::VectorXd::Constant(1, 0.3));
    CHECK(r.status == vkc::ScoStatus::PenaltyLimit);
    CHECK(r.reason.find("x^3") != std::string::npos);
    CHECK(r.penalty_coefficients.minCoeff() > 10.0);
    CHECK(r.penalty_iterations == 5);
  }
  SECTION("time limit") {
    vkc::ScoSettings s;
    s.max_time = 1e-12;
    const vkc::ScoResult r = vkc::solveSco(hs71(), Eigen::Vector4d(1, 5, 5, 1), s);
    CHECK(r.status == vkc::ScoStatus::TimeLimit);
    CHECK(r.x.size() == 4);
  }
  SECTION("invalid x0, settings and callbacks") {
    const vkc::ScoProblem p = hs71();
    vkc::ScoResult r = vkc::solveSco(p, Eigen::Vector3d(1, 1, 1));
    CHECK(r.status == vkc::ScoStatus::InvalidInput);
    CHECK(r.reason.find("x0") != std::string::npos);
    r = vkc::solveSco(p, Eigen::Vector4d(1, std::nan(""), 1, 1));
    CHECK(r.status == vkc::ScoStatus::InvalidInput);
    vkc::ScoSettings s;
    s.trust_shrink_ratio = 1.5;
    r = vkc::solveSco(p, Eigen::Vector4d(1, 5, 5, 1), s);
    CHECK(r.status == vkc::ScoStatus::InvalidInput);
    CHECK(r.reason.find("trust_shrink_ratio") != std::string::npos);
    CHECK(vkc::solveSco(vkc::ScoProblem(), Eigen::VectorXd()).status == vkc::ScoStatus::InvalidInput);

    vkc::ScoProblem bad = hs71();
    vkc::ScoConstraintTerm wrong;
    wrong.name = "wrong jacobian size";
    wrong.linearize = [](const Eigen::VectorXd&) { return denseLin(Eigen::Vector2d(1, 1), Eigen::MatrixXd::Ones(2, 3)); };
    bad.addConstraint(wrong);
    r = vkc::solveSco(bad, Eigen::Vector4d(1, 5, 5, 1));
    CHECK(r.status == vkc::ScoStatus::InvalidInput);
    CHECK(r.reason.find("wrong jacobian size") != std::string::npos);

    vkc::ScoProblem nan = hs71();
    vkc::ScoCostTerm nanc;
    nanc.name = "nan cost";
    nanc.linearize = [](const Eigen::VectorXd&) {
      return denseLin(Eigen::VectorXd::Constant(1, std::nan("")), Eigen::MatrixXd::Ones(1, 4));
    };
    nan.addCost(nanc);
    r = vkc::solveSco(nan, Eigen::Vector4d(1, 5, 5, 1));
    CHECK(r.status == vkc::ScoStatus::InvalidInput);
    CHECK(r.reason.find("nan cost") != std::string::npos);
  }
  SECTION("adders throw InvalidArgument naming the item") {
    vkc::ScoProblem p;
    CHECK_THROWS_AS(p.addCost(rosenbrock()), vkc::InvalidArgument);
    CHECK_THROWS_WITH(p.setVariables(2, Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1), {"a", "b"}),
                      Catch::Contains("variable 'b'"));
    p.setVariables(2, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
    CHECK_THROWS_WITH(p.addQuadraticCost(SpMat(3, 3), Eigen::Vector3d::Zero()), Catch::Contains("P: expected 2x2"));
    CHECK_THROWS_WITH(p.addLinearConstraint(SpMat(1, 2), Eigen::VectorXd::Constant(1, 1.0),
                                            Eigen::VectorXd::Constant(1, 0.0), "lin"),
                      Catch::Contains("expected l <= u"));
    vkc::ScoConstraintTerm empty;
    empty.name = "no callbacks";
    CHECK_THROWS_WITH(p.addConstraint(empty), Catch::Contains("no callbacks"));
    vkc::ScoCostTerm neg = rosenbrock();
    neg.weight = -1.0;
    CHECK_THROWS_WITH(p.addCost(neg), Catch::Contains("weight"));
    Eigen::MatrixXd asym(2, 2);
    asym << 1, 2, 0.5, 1;
    CHECK_THROWS_WITH(p.addQuadraticCost(asym.sparseView(), Eigen::Vector2d::Zero()), Catch::Contains("symmetric"));
  }
}

TEST_CASE("sco: the callback sees every QP solve; rejected steps re-solve without relinearizing", "[sco]") {
  vkc::ScoProblem p;
  p.setVariables(2, Eigen::Vector2d::Constant(-kInf), Eigen::Vector2d::Constant(kInf));
  int linearizations = 0;
  vkc::ScoCostTerm c = rosenbrock();
  const vkc::ScoLinearizeFn base = c.linearize;
  c.linearize = [base, &linearizations](const Eigen::VectorXd& x) {
    ++linearizations;
    return base(x);
  };
  c.evaluate = [base](const Eigen::VectorXd& x) { return base(x).values; };
  p.addCost(c);
  int calls = 0;
  vkc::ScoSettings s;
  s.initial_trust_box_size = 2.0;  // too large at first: steps get rejected
  s.callback = [&calls](const vkc::ScoIterationRecord&) { ++calls; };
  const vkc::ScoResult r = vkc::solveSco(p, Eigen::Vector2d(-1.2, 1.0), s);
  REQUIRE(r.status == vkc::ScoStatus::Converged);
  CHECK(calls == r.qp_solves);
  CHECK(r.qp_solves > r.iterations);  // some steps were rejected and re-solved
  CHECK(linearizations == r.iterations);
  CHECK((r.x - Eigen::Vector2d(1, 1)).norm() < 1e-2);
  bool saw_reject = false;
  for (const auto& h : r.history) saw_reject |= !h.accepted;
  CHECK(saw_reject);
}

TEST_CASE("sco: per-term tolerances decide convergence and which penalties grow", "[sco]") {
  // x^3 <= -1 and x^3 >= 1 conflict: the best compromise x = 0 violates each by 1.
  auto conflicting = [](double tolerance) {
    vkc::ScoProblem p;
    p.setVariables(1, Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, kInf));
    for (double sign : {1.0, -1.0}) {
      vkc::ScoConstraintTerm c;
      c.name = sign > 0 ? "x^3 <= -1" : "x^3 >= 1";
      c.tolerance = sign > 0 ? tolerance : -1.0;  // the second term always uses cnt_tolerance
      c.linearize = [sign](const Eigen::VectorXd& x) {
        return denseLin(Eigen::VectorXd::Constant(1, sign * (x[0] * x[0] * x[0] + sign)),
                        Eigen::MatrixXd::Constant(1, 1, sign * 3 * x[0] * x[0]));
      };
      p.addConstraint(c);
    }
    return p;
  };
  vkc::ScoSettings s;
  s.cnt_tolerance = 1.5;  // both violations (1 each at the compromise) are accepted
  const vkc::ScoResult loose = vkc::solveSco(conflicting(-1.0), Eigen::VectorXd::Constant(1, 0.3), s);
  CHECK(loose.status == vkc::ScoStatus::Converged);
  CHECK(loose.penalty_iterations == 1);
  CHECK(loose.worst_violation < 1.5);
  CHECK(loose.worst_violation > 0.5);
  // A tight tolerance on the first term alone: only its penalty grows, and the report names only it.
  const vkc::ScoResult tight = vkc::solveSco(conflicting(1e-3), Eigen::VectorXd::Constant(1, 0.3), s);
  CHECK(tight.status == vkc::ScoStatus::PenaltyLimit);
  CHECK(tight.penalty_iterations == s.max_merit_coeff_increases);
  CHECK(tight.reason.find("'x^3 <= -1'") != std::string::npos);
  CHECK(tight.reason.find("'x^3 >= 1'") == std::string::npos);
  CHECK(tight.penalty_coefficients[0] > 10.0);
  // Bad values are named.
  vkc::ScoProblem p = conflicting(-1.0);
  vkc::ScoConstraintTerm c = p.constraints().front();
  c.tolerance = std::nan("");
  CHECK_THROWS_WITH(p.addConstraint(c), Catch::Contains("tolerance"));
  s.feasible_improve_frac = 1.0;
  const vkc::ScoResult bad = vkc::solveSco(conflicting(-1.0), Eigen::VectorXd::Constant(1, 0.3), s);
  CHECK(bad.status == vkc::ScoStatus::InvalidInput);
  CHECK(bad.reason.find("feasible_improve_frac") != std::string::npos);
}

TEST_CASE("sco: feasible_improve_frac stops a feasible point's small predicted gains", "[sco]") {
  const PointObstacle po;
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-4;
  const vkc::ScoResult full = vkc::solveSco(po.p, po.x0, s);
  REQUIRE(full.status == vkc::ScoStatus::Converged);
  s.feasible_improve_frac = 0.05;
  const vkc::ScoResult early = vkc::solveSco(po.p, po.x0, s);
  CAPTURE(full.qp_solves, early.qp_solves, full.cost, early.cost);
  REQUIRE(early.status == vkc::ScoStatus::Converged);
  CHECK(early.qp_solves < full.qp_solves);
  // still feasible to the tolerance, and the cost within the fraction of the fully converged one
  CHECK(early.worst_violation < s.cnt_tolerance);
  for (int t = 0; t < po.T; ++t)
    CHECK((early.x.segment<2>(2 * t) - po.center).norm() >= po.radius + po.margin - s.cnt_tolerance);
  // the same iterations as the full run up to the stop, which came at a predicted gain below the fraction
  REQUIRE(early.history.size() <= full.history.size());
  for (std::size_t k = 0; k < early.history.size(); ++k) CHECK(early.history[k].merit == full.history[k].merit);
  const vkc::ScoIterationRecord& last = early.history.back();
  CHECK(last.model_improvement < s.feasible_improve_frac * last.merit);
  CHECK(last.model_improvement >= s.min_approx_improve);  // the TrajOpt test alone would have gone on
  CHECK(early.cost >= full.cost * (1.0 - 1e-9));
}

TEST_CASE("sco: exact_model_stop skips the QP that would only confirm convergence after an exact step", "[sco]") {
  // min |x - (2, 2)|^2 + mu max(0, x1 + x2 - 1): the quadratic cost and the linear row are modelled exactly, so
  // every ratio is 1; the first steps are cut by the trust box (0.2, then 0.3, ...), the one that reaches the
  // optimum (0.5, 0.5) is not, and after it the default loop solves one more QP that predicts no gain.
  const vkc::ScoProblem p = towardTwoTwo("x1 + x2 <= 1", [](const Eigen::VectorXd& x) {
    return denseLin(Eigen::VectorXd::Constant(1, x[0] + x[1] - 1.0), Eigen::RowVector2d(1.0, 1.0));
  });
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-6;
  const vkc::ScoResult full = vkc::solveSco(p, Eigen::Vector2d(-0.2, 0.1), s);
  s.exact_model_stop = 1e-3;
  const vkc::ScoResult fast = vkc::solveSco(p, Eigen::Vector2d(-0.2, 0.1), s);
  CAPTURE(full.qp_solves, fast.qp_solves, full.x.transpose(), fast.x.transpose());
  REQUIRE(full.status == vkc::ScoStatus::Converged);
  REQUIRE(fast.status == vkc::ScoStatus::Converged);
  CHECK((full.x - Eigen::Vector2d(0.5, 0.5)).lpNorm<Eigen::Infinity>() < 1e-3);
  CHECK(fast.qp_solves == full.qp_solves - 1);
  CHECK((fast.x.array() == full.x.array()).all());  // the skipped QP would not have moved x
  CHECK(full.accepted_steps >= 2);                  // a box-limited step first: no stop there
  CHECK(fast.accepted_steps == full.accepted_steps);
  // An inexact step (qp_inexact_step) ends inside the box with the exact ratio 1 but short of the QP's optimum:
  // it must not end the level there.
  s.qp_inexact_step = 0.1;
  const vkc::ScoResult inexact = vkc::solveSco(p, Eigen::Vector2d(-0.2, 0.1), s);
  CAPTURE(inexact.qp_solves, inexact.x.transpose());
  REQUIRE(inexact.status == vkc::ScoStatus::Converged);
  CHECK((inexact.x - Eigen::Vector2d(0.5, 0.5)).lpNorm<Eigen::Infinity>() < 1e-3);
  int stopped = 0;
  for (const vkc::ScoIterationRecord& r : inexact.history) stopped += r.accepted && r.qp_status == vkc::QpStatus::Stopped;
  CHECK(stopped >= 1);  // some accepted steps were inexact
  s.exact_model_stop = 1.0;
  CHECK(vkc::validateScoSettings(s).find("settings.exact_model_stop") != std::string::npos);
}

TEST_CASE("sco: exact_model_stop at 5 % skips the confirming QP after a nearly exact step on a curved row", "[sco]") {
  // min |x - (2, 2)|^2 + mu max(0, x1 + x2 + 0.02 x1^2 - 1): the curved row makes the last steps' ratios 0.981 and
  // 0.9986, not 1. At 1e-3 (0.14 % off) the loop solves one more QP, which predicts no gain; at 0.05 the level ends
  // after the 0.9986 step, at the same point. The 0.981 step ends infeasible (no stop there at either value).
  const vkc::ScoProblem p = towardTwoTwo("x1 + x2 + 0.02 x1^2 <= 1", [](const Eigen::VectorXd& x) {
    return denseLin(Eigen::VectorXd::Constant(1, x[0] + x[1] + 0.02 * x[0] * x[0] - 1.0),
                    Eigen::RowVector2d(1.0 + 0.04 * x[0], 1.0));
  });
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-4;
  s.exact_model_stop = 1e-3;
  const vkc::ScoResult tight = vkc::solveSco(p, Eigen::Vector2d(-0.2, 0.1), s);
  s.exact_model_stop = 0.05;
  const vkc::ScoResult loose = vkc::solveSco(p, Eigen::Vector2d(-0.2, 0.1), s);
  CAPTURE(tight.qp_solves, loose.qp_solves, tight.x.transpose(), loose.x.transpose());
  REQUIRE(tight.status == vkc::ScoStatus::Converged);
  REQUIRE(loose.status == vkc::ScoStatus::Converged);
  // the optimum: the row active and the cost's gradient parallel to the row's normal (to the QPs' tolerances)
  const Eigen::Vector2d x = loose.x, grad(2.0 * (x[0] - 2.0), 2.0 * (x[1] - 2.0)), normal(1.0 + 0.04 * x[0], 1.0);
  CHECK(std::abs(x[0] + x[1] + 0.02 * x[0] * x[0] - 1.0) < 1e-4);
  CHECK(std::abs(grad[0] * normal[1] - grad[1] * normal[0]) < 5e-3);
  CHECK(loose.qp_solves == tight.qp_solves - 1);
  CHECK((loose.x.array() == tight.x.array()).all());  // the skipped QP would not have moved x
  REQUIRE(!loose.history.empty());
  const vkc::ScoIterationRecord& last = loose.history.back();
  CHECK(last.accepted);
  CHECK(std::abs(last.ratio - 1.0) > 1e-3);  // outside the tight test's window ...
  CHECK(std::abs(last.ratio - 1.0) <= 0.05);  // ... inside the loose one's
  CHECK(last.qp_status != vkc::QpStatus::Stopped);  // a full solve's step
  const vkc::ScoIterationRecord& confirm = tight.history.back();  // the QP the loose run skipped
  CHECK(!confirm.accepted);
  CHECK(confirm.model_improvement < s.min_approx_improve);
}

TEST_CASE("sco: qp_stop_at_convergence ends the converging QPs early and changes no step", "[sco]") {
  // The point trajectory around the obstacle with the planner's stop at small feasible gains: the QPs whose step
  // is not taken (the level converges on their predicted gain) end as soon as the gain is known to be small.
  const PointObstacle po;
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-4;
  s.feasible_improve_frac = 0.03;
  s.qp_inexact_step = 0.0;  // every step a full solve's (qp_inexact_step's own test below)
  s.qp_stop_at_convergence = false;
  const vkc::ScoResult full = vkc::solveSco(po.p, po.x0, s);
  s.qp_stop_at_convergence = true;
  const vkc::ScoResult fast = vkc::solveSco(po.p, po.x0, s);
  REQUIRE(full.status == vkc::ScoStatus::Converged);
  REQUIRE(fast.status == vkc::ScoStatus::Converged);
  CHECK((fast.x.array() == full.x.array()).all());
  CHECK(fast.accepted_steps == full.accepted_steps);
  REQUIRE(fast.history.size() == full.history.size());
  int stopped = 0, its_full = 0, its_fast = 0;
  for (std::size_t k = 0; k < full.history.size(); ++k) {
    const vkc::ScoIterationRecord &a = full.history[k], &b = fast.history[k];
    CHECK(a.merit == b.merit);
    CHECK(a.accepted == b.accepted);
    its_full += a.qp_interior_point_iterations;
    its_fast += b.qp_interior_point_iterations;
    if (b.qp_status != vkc::QpStatus::Stopped) continue;
    ++stopped;
    // a stopped QP's predicted gain is a lower bound of the full solve's, and both converge the level
    CHECK(std::isnan(b.ratio));
    CHECK(b.model_improvement <= a.model_improvement + 1e-9);
    CHECK(b.qp_interior_point_iterations < a.qp_interior_point_iterations);
  }
  CAPTURE(its_full, its_fast, stopped);
  CHECK(stopped >= 1);
  CHECK(its_fast < its_full);
}

TEST_CASE("sco: qp_inexact_step takes a QP's step before its last iterations", "[sco]") {
  // The point trajectory around the obstacle with the planner's stop at small feasible gains, every QP solved to
  // its tolerances (0) or ended once its step gives at least 1 / 1.1 of the optimal model decrease (0.1).
  const PointObstacle po;
  vkc::ScoSettings s;
  s.cnt_tolerance = 1e-4;
  s.feasible_improve_frac = 0.03;
  s.qp_inexact_step = 0.0;
  const vkc::ScoResult full = vkc::solveSco(po.p, po.x0, s);
  s.qp_inexact_step = 0.1;
  const vkc::ScoResult fast = vkc::solveSco(po.p, po.x0, s);
  REQUIRE(full.status == vkc::ScoStatus::Converged);
  REQUIRE(fast.status == vkc::ScoStatus::Converged);
  // still feasible to the tolerance, and the cost close to the fully solved run's
  CHECK(fast.worst_violation < s.cnt_tolerance);
  for (int t = 0; t < po.T; ++t)
    CHECK((fast.x.segment<2>(2 * t) - po.center).norm() >= po.radius + po.margin - s.cnt_tolerance);
  CAPTURE(full.cost, fast.cost, full.qp_solves, fast.qp_solves);
  CHECK(fast.cost <= full.cost * 1.05);
  // the first QP is the same in both runs: the early step's predicted gain lies within the bound of the full one's
  REQUIRE(!full.history.empty());
  REQUIRE(!fast.history.empty());
  const vkc::ScoIterationRecord &a = full.history.front(), &b = fast.history.front();
  CHECK(a.merit == b.merit);
  CHECK(b.qp_status == vkc::QpStatus::Stopped);
  CHECK(b.qp_interior_point_iterations < a.qp_interior_point_iterations);
  CHECK(b.model_improvement > 0.0);
  CHECK(b.model_improvement <= a.model_improvement * (1.0 + 1e-3));
  CHECK(b.model_improvement >= a.model_improvement / 1.1 * (1.0 - 1e-3));
  CHECK(b.accepted);  // a judged step, not a converging one
  int its_full = 0, its_fast = 0;
  for (const vkc::ScoIterationRecord& r : full.history) its_full += r.qp_interior_point_iterations;
  for (const vkc::ScoIterationRecord& r : fast.history) its_fast += r.qp_interior_point_iterations;
  CAPTURE(its_full, its_fast);
  CHECK(its_fast < its_full);
  s.qp_inexact_step = -0.1;
  CHECK(vkc::validateScoSettings(s).find("settings.qp_inexact_step") != std::string::npos);
  s.qp_inexact_step = std::nan("");
  CHECK(vkc::validateScoSettings(s).find("settings.qp_inexact_step") != std::string::npos);
}
