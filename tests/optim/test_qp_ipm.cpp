// Tests of the interior-point method of vkc::QpSolver (QpMethod::InteriorPoint) against direct KKT solves, known
// LP optima, tight ADMM solutions and the KKT conditions; and its ADMM fallback for infeasible / non-convex data.
#include <catch2/catch.hpp>

#include "qp_test_helpers.hpp"
#include "vkc/optim/qp.hpp"

#include <Eigen/Dense>

#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using vkc::testing::checkKkt;
using vkc::testing::kInf;
using vkc::testing::randomFeasibleQp;
using vkc::testing::randomMatrix;

vkc::QpSettings ipm(double eps = 1e-8) {
  vkc::QpSettings s;
  s.method = vkc::QpMethod::InteriorPoint;
  s.eps_abs = s.eps_rel = eps;
  s.ipm_gap_tolerance = 1e-10;
  return s;
}

/// The reference optimum: the default QP method at tight tolerances, polished (the callers REQUIRE it Solved).
vkc::QpResult tightReference(const vkc::QpProblem& p) {
  vkc::QpSettings tight;
  tight.eps_abs = tight.eps_rel = 1e-10;
  tight.max_iter = 200000;
  tight.polish = true;
  return vkc::solveQp(p, tight);
}

}  // namespace

TEST_CASE("qp ipm: equality-constrained QP matches a direct KKT solve", "[qp][ipm]") {
  std::mt19937 rng(7);
  const int n = 12, m = 5;
  const Eigen::MatrixXd M = randomMatrix(rng, n, n, 1.0);
  const Eigen::MatrixXd P = M.transpose() * M + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd A = randomMatrix(rng, m, n, 1.0);
  const Eigen::VectorXd q = randomMatrix(rng, n, 1, 1.0), b = randomMatrix(rng, m, 1, 1.0);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = P;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  Eigen::VectorXd rhs(n + m);
  rhs << -q, b;
  const Eigen::VectorXd direct = K.fullPivLu().solve(rhs);
  vkc::QpProblem p{P.sparseView(), q, A.sparseView(), b, b};
  const vkc::QpResult r = vkc::solveQp(p, ipm());
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK((r.x - direct.head(n)).lpNorm<Eigen::Infinity>() < 1e-6);
  CHECK((r.y - direct.tail(m)).lpNorm<Eigen::Infinity>() < 1e-5);
  CHECK(r.iterations < 30);
}

TEST_CASE("qp ipm: an LP reaches its known vertex", "[qp][ipm]") {
  // min -x1 - x2  s.t. x1 + 2 x2 <= 4, 3 x1 + x2 <= 6, x >= 0: optimum (1.6, 1.2), objective -2.8.
  vkc::QpProblem p;
  p.P.resize(2, 2);
  p.q = Eigen::Vector2d(-1.0, -1.0);
  Eigen::MatrixXd A(4, 2);
  A << 1, 2, 3, 1, 1, 0, 0, 1;
  p.A = A.sparseView();
  p.l = Eigen::Vector4d(-kInf, -kInf, 0.0, 0.0);
  p.u = Eigen::Vector4d(4.0, 6.0, kInf, kInf);
  const vkc::QpResult r = vkc::solveQp(p, ipm());
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.x[0] == Approx(1.6).margin(1e-6));
  CHECK(r.x[1] == Approx(1.2).margin(1e-6));
  CHECK(r.objective == Approx(-2.8).margin(1e-6));
  // Multipliers of the two active rows: A'y = -q on the active rows -> y = (0.4, 0.2).
  CHECK(r.y[0] == Approx(0.4).margin(1e-6));
  CHECK(r.y[1] == Approx(0.2).margin(1e-6));
}

TEST_CASE("qp ipm: random QPs satisfy the KKT conditions and agree with tight ADMM", "[qp][ipm]") {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 12; ++trial) {
    CAPTURE(trial);
    const int n = 8 + trial, m = 6 + 2 * trial;
    const vkc::QpProblem p = randomFeasibleQp(rng, n, m, n / 2);
    const vkc::QpResult r = vkc::solveQp(p, ipm());
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK(r.iterations <= 40);
    checkKkt(p, r, 1e-6);
    const vkc::QpResult ref = tightReference(p);
    REQUIRE(ref.status == vkc::QpStatus::Solved);
    CHECK(r.objective == Approx(ref.objective).margin(1e-6));
    CHECK((r.x - ref.x).lpNorm<Eigen::Infinity>() < 1e-4);  // P has rank n/2 + 1e-2 I: unique optimum
  }
}

TEST_CASE("qp ipm: an exact l1-penalty QP (slack form, nearly an LP) is solved exactly at loose tolerances", "[qp][ipm]") {
  // min 1e-3 |d|^2 + mu (n + p)  s.t. J d + n - p = -r, n, p >= 0, -delta <= d <= delta: the shape of the SCO
  // subproblems. With J = I the optimum is d = clamp(-r, -delta, delta) (mu dominates).
  const int k = 6;
  const double mu = 1e3, delta = 0.2;
  Eigen::VectorXd r0(k);
  r0 << 0.05, -0.1, 0.3, -0.4, 0.0, 0.15;
  const int n = 3 * k;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  P.topLeftCorner(k, k) = 2e-3 * Eigen::MatrixXd::Identity(k, k);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  q.tail(2 * k).setConstant(mu);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + k, n);
  A.topRows(n).setIdentity();
  for (int i = 0; i < k; ++i) {
    A(n + i, i) = 1.0;
    A(n + i, k + 2 * i) = 1.0;
    A(n + i, k + 2 * i + 1) = -1.0;
  }
  Eigen::VectorXd l(n + k), u(n + k);
  l.head(k).setConstant(-delta);
  u.head(k).setConstant(delta);
  l.segment(k, 2 * k).setZero();
  u.segment(k, 2 * k).setConstant(kInf);
  l.tail(k) = -r0;
  u.tail(k) = -r0;
  vkc::QpProblem p{P.sparseView(), q, A.sparseView(), l, u};
  vkc::QpSettings s = ipm(3e-3);
  s.ipm_gap_tolerance = 1e-6;
  const vkc::QpResult r = vkc::solveQp(p, s);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  for (int i = 0; i < k; ++i) CHECK(r.x[i] == Approx(std::clamp(-r0[i], -delta, delta)).margin(1e-5));
}

TEST_CASE("qp ipm: bound and cost updates keep working and match fresh solves", "[qp][ipm]") {
  std::mt19937 rng(99);
  vkc::QpProblem p = randomFeasibleQp(rng, 15, 20, 6);
  vkc::QpSolver solver;
  REQUIRE(solver.setup(p, ipm()));
  REQUIRE(solver.solve().status == vkc::QpStatus::Solved);
  const int symbolic = solver.symbolicAnalyses();
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < p.l.size(); ++i) {
      if (std::isfinite(p.u[i]) && p.u[i] > p.l[i]) p.u[i] += 0.1;
      if (std::isfinite(p.l[i]) && p.u[i] > p.l[i]) p.l[i] -= 0.05;
    }
    p.q *= 1.1;
    REQUIRE(solver.updateBounds(p.l, p.u));
    REQUIRE(solver.updateLinearCost(p.q));
    const vkc::QpResult r = solver.solve();
    const vkc::QpResult fresh = vkc::solveQp(p, ipm());
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK((r.x - fresh.x).lpNorm<Eigen::Infinity>() < 1e-6);
  }
  CHECK(solver.symbolicAnalyses() == symbolic);
}

TEST_CASE("qp ipm: infeasible, unbounded and non-convex problems fall back to ADMM's certificates", "[qp][ipm]") {
  {  // x1 + x2 <= 1 and x1 + x2 >= 3
    vkc::QpProblem p;
    p.P = Eigen::MatrixXd::Identity(2, 2).sparseView();
    p.q = Eigen::Vector2d(1.0, 1.0);
    Eigen::MatrixXd A(2, 2);
    A << 1, 1, 1, 1;
    p.A = A.sparseView();
    p.l = Eigen::Vector2d(-kInf, 3.0);
    p.u = Eigen::Vector2d(1.0, kInf);
    CHECK(vkc::solveQp(p, ipm(1e-4)).status == vkc::QpStatus::PrimalInfeasible);
  }
  {  // min -x1 s.t. x2 in [0, 1]: unbounded along x1
    vkc::QpProblem p;
    p.P.resize(2, 2);
    p.q = Eigen::Vector2d(-1.0, 0.0);
    Eigen::MatrixXd A(1, 2);
    A << 0, 1;
    p.A = A.sparseView();
    p.l = Eigen::VectorXd::Zero(1);
    p.u = Eigen::VectorXd::Ones(1);
    CHECK(vkc::solveQp(p, ipm(1e-4)).status == vkc::QpStatus::DualInfeasible);
  }
  {  // indefinite P
    vkc::QpProblem p;
    Eigen::MatrixXd P(2, 2);
    P << 1, 0, 0, -1;
    p.P = P.sparseView();
    p.q = Eigen::Vector2d(0.0, 0.0);
    p.A = Eigen::MatrixXd::Identity(2, 2).sparseView();
    p.l = Eigen::Vector2d(-1.0, -1.0);
    p.u = Eigen::Vector2d(1.0, 1.0);
    CHECK(vkc::solveQp(p, ipm(1e-4)).status == vkc::QpStatus::NonConvex);
  }
}

TEST_CASE("qp ipm: invalid interior-point settings are reported", "[qp][ipm]") {
  vkc::QpProblem p;
  p.P = Eigen::MatrixXd::Identity(2, 2).sparseView();
  p.q = Eigen::Vector2d(1.0, -1.0);
  p.A = Eigen::MatrixXd::Identity(2, 2).sparseView();
  p.l = Eigen::Vector2d(-1.0, -1.0);
  p.u = Eigen::Vector2d(1.0, 1.0);
  vkc::QpSettings s = ipm();
  s.ipm_max_iter = 0;
  vkc::QpResult r = vkc::solveQp(p, s);
  CHECK(r.status == vkc::QpStatus::InvalidInput);
  CHECK(r.reason.find("settings.ipm_max_iter") != std::string::npos);
  s = ipm();
  s.ipm_gap_tolerance = 0.0;
  r = vkc::solveQp(p, s);
  CHECK(r.status == vkc::QpStatus::InvalidInput);
  CHECK(r.reason.find("settings.ipm_gap_tolerance") != std::string::npos);
  r = vkc::solveQp(p, ipm());  // min 1/2|x|^2 + x1 - x2 on the box: x = (-1, 1)
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.x[0] == Approx(-1.0).margin(1e-6));
  CHECK(r.x[1] == Approx(1.0).margin(1e-6));
}

TEST_CASE("qp ipm: single-variable bound rows (folded into the x block) match tight ADMM and the KKT conditions",
          "[qp][ipm]") {
  // The SCO subproblem shape: general rows plus one bound row per variable (two-sided box, one-sided, equality,
  // free), a duplicated bound on the same variable, a scaled bound row (coefficient != 1) and an empty row.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    CAPTURE(trial);
    const int n = 10 + 3 * trial, mg = 4 + trial;
    vkc::QpProblem g = randomFeasibleQp(rng, n, mg, n / 2);
    const int m = mg + n + 2;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);
    A.topRows(mg) = Eigen::MatrixXd(g.A);
    Eigen::VectorXd l(m), u(m);
    l.head(mg) = g.l;
    u.head(mg) = g.u;
    for (int j = 0; j < n; ++j) {
      const int i = mg + j;
      const double scale = j % 4 == 3 ? 2.5 : 1.0;
      A(i, j) = scale;
      const double t = ud(rng);
      if (t < 0.5) l[i] = -0.3 * scale, u[i] = 0.4 * scale;  // box
      else if (t < 0.75) l[i] = -0.2 * scale, u[i] = kInf;   // one-sided
      else if (t < 0.9) l[i] = -kInf, u[i] = 0.1 * scale;
      else l[i] = -kInf, u[i] = kInf;                        // free
    }
    A(m - 2, 0) = -1.0;  // a second bound on x0: x0 >= -0.25
    l[m - 2] = -kInf;
    u[m - 2] = 0.25;
    l[m - 1] = -1.0;  // empty row
    u[m - 1] = 1.0;
    vkc::QpProblem p{g.P, g.q * 5.0, A.sparseView(), l, u};
    // The general rows of randomFeasibleQp are feasible at some x_f that may violate the box: keep feasibility by
    // relaxing the general rows' bounds.
    for (int i = 0; i < mg; ++i) {
      if (std::isfinite(p.l[i]) && p.l[i] < p.u[i]) p.l[i] -= 10.0;
      if (std::isfinite(p.u[i]) && p.l[i] < p.u[i]) p.u[i] += 10.0;
      if (p.l[i] == p.u[i]) p.l[i] = p.u[i] = 0.0;  // equality rows through x = 0 (inside every box)
    }
    const vkc::QpResult r = vkc::solveQp(p, ipm());
    REQUIRE(r.status == vkc::QpStatus::Solved);
    checkKkt(p, r, 1e-6);
    const vkc::QpResult ref = tightReference(p);
    REQUIRE(ref.status == vkc::QpStatus::Solved);
    CHECK(r.objective == Approx(ref.objective).margin(1e-6));
    CHECK((r.x - ref.x).lpNorm<Eigen::Infinity>() < 1e-4);
    CHECK(r.x[0] >= -0.25 - 1e-6);
  }
}

TEST_CASE("qp ipm: a bound row turning into an equality (new reduced pattern) matches a fresh solve", "[qp][ipm]") {
  std::mt19937 rng(5);
  const int n = 12, mg = 6;
  vkc::QpProblem g = randomFeasibleQp(rng, n, mg, 6);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(mg + n, n);
  A.topRows(mg) = Eigen::MatrixXd(g.A);
  A.bottomRows(n).setIdentity();
  Eigen::VectorXd l(mg + n), u(mg + n);
  for (int i = 0; i < mg; ++i) l[i] = -kInf, u[i] = kInf;  // free general rows: only the bounds act
  l.tail(n).setConstant(-0.5);
  u.tail(n).setConstant(0.5);
  vkc::QpProblem p{g.P, g.q, A.sparseView(), l, u};
  vkc::QpSolver solver;
  REQUIRE(solver.setup(p, ipm()));
  REQUIRE(solver.solve().status == vkc::QpStatus::Solved);
  const int symbolic = solver.symbolicAnalyses();
  p.l[mg + 3] = p.u[mg + 3] = 0.2;  // x3 = 0.2: the row leaves the folded set
  REQUIRE(solver.updateBounds(p.l, p.u));
  const vkc::QpResult r = solver.solve();
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(solver.symbolicAnalyses() == symbolic + 1);
  CHECK(r.x[3] == Approx(0.2).margin(1e-7));
  const vkc::QpResult fresh = vkc::solveQp(p, ipm());
  CHECK((r.x - fresh.x).lpNorm<Eigen::Infinity>() < 1e-8);
  checkKkt(p, r, 1e-6);
}

TEST_CASE("qp ipm: the LDL' factorization with precomputed row patterns matches a dense solve", "[qp][ipm]") {
  // Quasi-definite K = [[H, B'], [B, -C]] (H, C positive definite), sparse, upper triangle stored.
  std::mt19937 rng(11);
  const int n = 30, m = 20;
  const Eigen::MatrixXd M = randomMatrix(rng, n, n, 0.1);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = M.transpose() * M + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd B = randomMatrix(rng, m, n, 0.15);
  K.bottomLeftCorner(m, n) = B;
  K.topRightCorner(n, m) = B.transpose();
  K.bottomRightCorner(m, m) = -0.1 * Eigen::MatrixXd::Identity(m, m);
  vkc::detail::QpSpMat Ku = Eigen::MatrixXd(K.triangularView<Eigen::Upper>()).sparseView();
  for (int j = 0; j < n + m; ++j) Ku.coeffRef(j, j) = K(j, j);  // every diagonal entry stored
  Ku.makeCompressed();
  vkc::detail::QpLdl ldl;
  ldl.analyze(Ku);
  for (int round = 0; round < 2; ++round) {  // refactorize with new values on the same pattern
    if (round == 1) {
      for (int j = 0; j < n; ++j) K(j, j) += 2.0, Ku.coeffRef(j, j) += 2.0;
    }
    REQUIRE(ldl.factorize(Ku));
    CHECK(ldl.positivePivots() == n);
    const Eigen::VectorXd b = randomMatrix(rng, n + m, 1, 1.0);
    Eigen::VectorXd x = b;
    ldl.solveInPlace(x);
    const Eigen::VectorXd ref = K.fullPivLu().solve(b);
    CHECK((x - ref).lpNorm<Eigen::Infinity>() < 1e-9 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
  }
}

TEST_CASE("qp ipm: short inequality rows (2-3 nonzeros, folded as W a a') reach their closed-form projections",
          "[qp][ipm]") {
  // min 0.5 |x - c|^2 over rows on disjoint variables, so that the optimum is each row's own projection of c:
  // x = c + max(0, (b - a'c) / |a|^2) a onto a'x >= b (or the mirror for <=). Rows with 2 and 3 nonzeros are folded
  // into the x block; the 4-nonzero row and the equality stay general rows of the reduced system.
  const int n = 14;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  c[1] = 1.0, c[5] = 0.2, c[7] = c[8] = c[9] = c[10] = 1.0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, n);
  Eigen::VectorXd l = Eigen::VectorXd::Constant(6, -kInf), u = Eigen::VectorXd::Constant(6, kInf);
  A(0, 0) = -1.0, A(0, 1) = 1.0, u[0] = 0.2;                    // velocity-like: x1 - x0 <= 0.2 (active)
  A(1, 2) = 1.0, A(1, 3) = -2.0, A(1, 4) = 1.0, l[1] = 0.5;     // acceleration-like: x2 - 2 x3 + x4 >= 0.5 (active)
  A(2, 5) = 1.0, A(2, 6) = -1.0, l[2] = 0.1, u[2] = 0.3;        // ranged, inactive at c
  A.block(3, 7, 1, 4).setOnes(), u[3] = 1.0;                    // 4 nonzeros: a general row (active)
  A(4, 11) = 1.0, A(4, 12) = -1.0, l[4] = u[4] = 1.0;           // equality with 2 nonzeros: general
  A(5, 13) = 1.0, u[5] = -1.0;                                  // a bound row (one nonzero)
  const SpMat P = Eigen::MatrixXd::Identity(n, n).sparseView();
  const vkc::QpProblem p{P, -c, A.sparseView(), l, u};
  Eigen::VectorXd expect(n);
  expect << 0.4, 0.6, 0.5 / 6.0, -1.0 / 6.0, 0.5 / 6.0, 0.2, 0.0, 0.25, 0.25, 0.25, 0.25, 0.5, -0.5, -1.0;
  for (const double eps : {1e-8, 3e-3}) {  // tight, and the planner's tolerance
    CAPTURE(eps);
    vkc::QpSettings s = ipm(eps);
    if (eps > 1e-6) s.ipm_gap_tolerance = 1e-6;
    const vkc::QpResult r = vkc::solveQp(p, s);
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK(r.method == vkc::QpMethod::InteriorPoint);
    CHECK((r.x - expect).lpNorm<Eigen::Infinity>() < (eps > 1e-6 ? 1e-5 : 1e-7));
    CHECK(r.y[0] == Approx(0.4).margin(1e-5));    // multiplier of the velocity row: |c - x| / |a| per entry
    CHECK(r.y[1] == Approx(-0.5 / 6.0).margin(1e-5));  // lower side: negative
    CHECK(r.y[2] == Approx(0.0).margin(1e-5));
  }
}

TEST_CASE("qp ipm: a trajectory-shaped QP (smoothness P, velocity and acceleration rows on P's pattern) matches "
          "tight ADMM and the KKT conditions",
          "[qp][ipm]") {
  // T waypoints of one joint: P = the second-difference smoothness cost plus a small pull to a target (its pairs
  // (t, t + 1), (t, t + 2) are the slots the folded rows add to), velocity rows |x_{t+1} - x_t| <= v, acceleration
  // rows |x_{t+2} - 2 x_{t+1} + x_t| <= a, a start equality and an l1-penalized goal row (the SCO's slack form).
  const int T = 20, n = T + 1;  // x_0 .. x_{T-1}, slack s of the goal row
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  for (int t = 0; t + 2 < T; ++t) {
    const Eigen::Vector3d d(1.0, -2.0, 1.0);
    P.block(t, t, 3, 3) += d * d.transpose();
  }
  P.topLeftCorner(T, T) += 0.01 * Eigen::MatrixXd::Identity(T, T);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  q.head(T).setConstant(-0.01 * 3.0);  // pull towards 3: faster than the velocity limit allows
  q[T] = 10.0;                           // penalty of the goal slack
  const int mv = T - 1, ma = T - 2, m = mv + ma + 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd l(m), u(m);
  for (int t = 0; t < mv; ++t) A(t, t) = -1.0, A(t, t + 1) = 1.0, l[t] = -0.15, u[t] = 0.15;
  for (int t = 0; t < ma; ++t) {
    A(mv + t, t) = 1.0, A(mv + t, t + 1) = -2.0, A(mv + t, t + 2) = 1.0;
    l[mv + t] = -0.04, u[mv + t] = 0.04;
  }
  A(m - 3, 0) = 1.0, l[m - 3] = u[m - 3] = 0.0;                          // start x_0 = 0
  A(m - 2, T - 1) = 1.0, A(m - 2, T) = 1.0, l[m - 2] = 1.5, u[m - 2] = kInf;  // x_{T-1} + s >= 1.5
  A(m - 1, T) = 1.0, l[m - 1] = 0.0, u[m - 1] = kInf;                        // s >= 0
  const vkc::QpProblem p{P.sparseView(), q, A.sparseView(), l, u};
  const vkc::QpResult r = vkc::solveQp(p, ipm());
  REQUIRE(r.status == vkc::QpStatus::Solved);
  checkKkt(p, r, 1e-6);
  const vkc::QpResult ref = tightReference(p);
  REQUIRE(ref.status == vkc::QpStatus::Solved);
  CHECK(r.objective == Approx(ref.objective).margin(1e-7));
  CHECK((r.x - ref.x).lpNorm<Eigen::Infinity>() < 1e-5);
  // some velocity and acceleration rows are active (the goal row pulls against both limits)
  const Eigen::VectorXd Ax = p.A * r.x;
  int active = 0;
  for (int i = 0; i < mv + ma; ++i) active += std::abs(Ax[i]) > u[i] - 1e-6;
  CHECK(active >= 3);
}

TEST_CASE("qp ipm: the stop test ends a solve at an iterate within its gap of the optimum, or changes nothing",
          "[qp][ipm]") {
  std::mt19937 rng(23);
  const vkc::QpProblem p = randomFeasibleQp(rng, 30, 20, 10);
  vkc::QpSettings s = ipm(1e-6);
  vkc::QpSolver solver;
  REQUIRE(solver.setup(p, s));
  const vkc::QpResult full = solver.solve();
  REQUIRE(full.status == vkc::QpStatus::Solved);
  REQUIRE(full.interior_point_iterations >= 4);
  int calls = 0;
  double last_gap = -1.0;
  auto run = [&](vkc::QpStopVerdict verdict) {
    calls = 0;
    solver.setStopTest([&, verdict](const Eigen::VectorXd& x, double gap) {
      ++calls;
      CHECK(x.size() == p.q.size());
      CHECK(gap >= 0.0);
      last_gap = gap;
      return verdict;
    });
    REQUIRE(solver.setup(p, s));  // the test is kept across setups
    return solver.solve();
  };
  SECTION("Continue and Never: the same solve, bit for bit") {
    const vkc::QpResult c = run(vkc::QpStopVerdict::Continue);
    CHECK(calls >= 1);
    CHECK(c.status == vkc::QpStatus::Solved);
    CHECK((c.x.array() == full.x.array()).all());
    const vkc::QpResult n = run(vkc::QpStopVerdict::Never);
    CHECK(calls == 1);
    CHECK((n.x.array() == full.x.array()).all());
    CHECK(n.interior_point_iterations == full.interior_point_iterations);
  }
  SECTION("Stop: an earlier iterate whose objective is within its gap of the optimum") {
    const vkc::QpResult st = run(vkc::QpStopVerdict::Stop);
    CAPTURE(st.reason, last_gap, st.objective, full.objective);
    CHECK(calls == 1);
    CHECK(st.status == vkc::QpStatus::Stopped);
    CHECK(std::string(vkc::toString(st.status)) == "Stopped");
    CHECK(st.reason.find("stop test") != std::string::npos);
    CHECK(st.interior_point_iterations < full.interior_point_iterations);
    CHECK(st.primal_residual <= 1e-6 * (1.0 + (p.A * st.x).lpNorm<Eigen::Infinity>()) + 1e-9);
    CHECK(st.gap == Approx(last_gap).epsilon(1e-6).margin(1e-9));
    CHECK(st.objective >= full.objective - 1e-6);
    CHECK(st.objective <= full.objective + last_gap + 1e-6);
  }
  SECTION("an empty test, and ADMM, never ask") {
    solver.setStopTest({});
    REQUIRE(solver.setup(p, s));
    CHECK((solver.solve().x.array() == full.x.array()).all());
    s.method = vkc::QpMethod::Admm;
    const vkc::QpResult a = run(vkc::QpStopVerdict::Stop);
    CHECK(calls == 0);
    CHECK(a.status != vkc::QpStatus::Stopped);
  }
}

TEST_CASE("qp ipm: columns with one general row and a diagonal cost (penalty slacks) eliminated in closed form reach "
          "their known l1 optima",
          "[qp][ipm]") {
  // min 0.5 |x - 1|^2 + mu (s + n + p) over x in R^6 and the slacks, s.t. x0 + x1 + x2 - s <= 0 (a hinge row) and
  // x3 + x4 + x5 + n - p = 0.6 (a two-sided row), s, n, p >= 0, |x| <= 10. Every column has a diagonal cost and
  // one general row, so the reduced system keeps only the two row nodes. With mu = 0.5 the l1 optimum is
  // x = 1 - mu = 0.5 (both rows stay violated): s = 1.5, n = 0, p = 1.5 - 0.6 = 0.9, objective 1.95 - 3 (the
  // constant 0.5 |1|^2 = 3 is not in the QP), and the hinge row's multiplier is its penalty.
  const int nx = 6, n = nx + 3, is = 6, in = 7, ip = 8;
  const double mu = 0.5;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  P.topLeftCorner(nx, nx).setIdentity();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  q.head(nx).setConstant(-1.0);
  q.tail(3).setConstant(mu);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 2, n);
  Eigen::VectorXd l(n + 2), u(n + 2);
  A.topRows(n).setIdentity();
  l.head(nx).setConstant(-10.0), u.head(nx).setConstant(10.0);
  l.segment(nx, 3).setZero(), u.segment(nx, 3).setConstant(kInf);
  A(n, 0) = A(n, 1) = A(n, 2) = 1.0, A(n, is) = -1.0, l[n] = -kInf, u[n] = 0.0;
  A(n + 1, 3) = A(n + 1, 4) = A(n + 1, 5) = 1.0, A(n + 1, in) = 1.0, A(n + 1, ip) = -1.0;
  l[n + 1] = u[n + 1] = 0.6;
  const vkc::QpProblem p{P.sparseView(), q, A.sparseView(), l, u};
  const vkc::QpResult r = vkc::solveQp(p, ipm());
  REQUIRE(r.status == vkc::QpStatus::Solved);
  checkKkt(p, r, 1e-6);
  for (int j = 0; j < nx; ++j) CHECK(r.x[j] == Approx(0.5).margin(1e-6));
  CHECK(r.x[is] == Approx(1.5).margin(1e-6));
  CHECK(r.x[in] == Approx(0.0).margin(1e-6));
  CHECK(r.x[ip] == Approx(0.9).margin(1e-6));
  CHECK(r.objective == Approx(1.95 - 3.0).margin(1e-6));
  CHECK(r.y[n] == Approx(mu).margin(1e-6));
}

namespace {

// Two joints over T waypoints with a smoothness cost each, the start fixed, and l1-penalized "contact" rows on
// both joints at waypoints t and t + 1 (4 entries and a slack: general rows), one per entry of `contacts`.
vkc::QpProblem contactQp(const std::vector<int>& contacts) {
  const int T = 12, nx = 2 * T, nc = static_cast<int>(contacts.size()), n = nx + nc;
  auto at = [](int t, int j) { return 2 * t + j; };
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < 2; ++j)
    for (int t = 0; t + 2 < T; ++t) {
      const Eigen::Vector3d d(1.0, -2.0, 1.0);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) P(at(t + a, j), at(t + b, j)) += d[a] * d[b];
    }
  P.topLeftCorner(nx, nx) += 0.01 * Eigen::MatrixXd::Identity(nx, nx);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (int t = 0; t < T; ++t) q[at(t, 0)] = -0.01 * 2.0, q[at(t, 1)] = -0.01 * 1.0;  // pull towards (2, 1)
  q.tail(nc).setConstant(5.0);
  const int m = n + 2 + nc;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd l(m), u(m);
  A.topRows(n).setIdentity();
  l.head(nx).setConstant(-5.0), u.head(nx).setConstant(5.0);
  l.segment(nx, nc).setZero(), u.segment(nx, nc).setConstant(kInf);
  A(n, at(0, 0)) = 1.0, A(n + 1, at(0, 1)) = 1.0;
  l[n] = u[n] = l[n + 1] = u[n + 1] = 0.0;
  for (int c = 0; c < nc; ++c) {  // x0 + 0.5 x1 at t and t + 1 below 1.2 (a contact's linearized distance)
    const int t = contacts[static_cast<std::size_t>(c)], row = n + 2 + c;
    A(row, at(t, 0)) = A(row, at(t + 1, 0)) = 1.0;
    A(row, at(t, 1)) = A(row, at(t + 1, 1)) = 0.5;
    A(row, nx + c) = -1.0;
    l[row] = -kInf, u[row] = 2.4;
  }
  return vkc::QpProblem{P.sparseView(), q, A.sparseView(), l, u};
}

}  // namespace

TEST_CASE("qp ipm: a pattern that differs in one row derives its ordering from the last one (QpOrderingMemory) "
          "and matches a fresh solve; an unrelated one is ordered afresh",
          "[qp][ipm]") {
  vkc::QpSettings s = ipm();
  s.ordering_memory = std::make_shared<vkc::QpOrderingMemory>();
  const vkc::QpProblem p1 = contactQp({3, 6, 9}), p2 = contactQp({4, 6, 9});
  const vkc::QpResult r1 = vkc::solveQp(p1, s);
  REQUIRE(r1.status == vkc::QpStatus::Solved);
  CHECK(s.ordering_memory->amd_orderings == 1);
  CHECK(s.ordering_memory->reused_orderings == 0);
  const vkc::QpResult r2 = vkc::solveQp(p2, s);  // another solver, the same memory: one contact moved
  REQUIRE(r2.status == vkc::QpStatus::Solved);
  CHECK(s.ordering_memory->amd_orderings == 1);
  CHECK(s.ordering_memory->reused_orderings == 1);
  const vkc::QpResult fresh = vkc::solveQp(p2, ipm());
  REQUIRE(fresh.status == vkc::QpStatus::Solved);
  checkKkt(p2, r2, 1e-6);
  CHECK(r2.objective == Approx(fresh.objective).epsilon(1e-9));
  CHECK((r2.x - fresh.x).lpNorm<Eigen::Infinity>() < 1e-7);
  // a contact is active: the pull towards (2, 1) would give a row value of 5 > 2.4 near the end
  const Eigen::VectorXd Ax = p2.A * r2.x;
  CHECK(Ax.tail(3).maxCoeff() == Approx(2.4).margin(1e-5));
  // a problem of another shape shares no node: AMD
  std::mt19937 rng(5);
  const vkc::QpProblem other = randomFeasibleQp(rng, 12, 10, 3);
  const vkc::QpResult r3 = vkc::solveQp(other, s);
  REQUIRE(r3.status == vkc::QpStatus::Solved);
  CHECK(s.ordering_memory->amd_orderings == 2);
  CHECK(s.ordering_memory->reused_orderings == 1);
}
