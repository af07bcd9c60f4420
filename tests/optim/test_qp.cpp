// Tests of the ADMM QP solver (vkc/optim/qp.hpp) against direct KKT solves and KKT conditions.
#include <catch2/catch.hpp>

#include "qp_test_helpers.hpp"
#include "vkc/optim/qp.hpp"

#include <Eigen/Dense>

#include <limits>
#include <random>

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using vkc::testing::checkKkt;
using vkc::testing::kInf;
using vkc::testing::randomFeasibleQp;
using vkc::testing::randomMatrix;
using vkc::testing::randomVector;

SpMat toSparse(const Eigen::MatrixXd& M) { return M.sparseView(); }

// This file tests the ADMM method (QpMethod::Admm); the default method has test_qp_hard.cpp.
vkc::QpSettings admm() {
  vkc::QpSettings s;
  s.method = vkc::QpMethod::Admm;
  s.eps_abs = s.eps_rel = 1e-3;  // OSQP's defaults
  return s;
}

vkc::QpSettings tight() {
  vkc::QpSettings s = admm();
  s.eps_abs = 1e-9;
  s.eps_rel = 1e-9;
  s.max_iter = 20000;
  return s;
}

}  // namespace

TEST_CASE("qp: equality-constrained QP matches a direct KKT solve", "[qp]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 8 + trial, m = 3;
    const Eigen::MatrixXd M = randomMatrix(rng, n, n);
    const Eigen::MatrixXd P = M.transpose() * M + Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd A = randomMatrix(rng, m, n);
    const Eigen::VectorXd q = randomVector(rng, n), b = randomVector(rng, m);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = P;
    K.topRightCorner(n, m) = A.transpose();
    K.bottomLeftCorner(m, n) = A;
    Eigen::VectorXd rhs(n + m);
    rhs << -q, b;
    const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);

    vkc::QpProblem p{toSparse(P), q, toSparse(A), b, b};
    const vkc::QpResult r = vkc::solveQp(p, tight());
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK((r.x - sol.head(n)).lpNorm<Eigen::Infinity>() < 1e-6);
    CHECK((r.y - sol.tail(m)).lpNorm<Eigen::Infinity>() < 1e-6);
    CHECK(r.objective == Approx(0.5 * sol.head(n).dot(P * sol.head(n)) + q.dot(sol.head(n))).epsilon(1e-8));

    // Default tolerances + polishing reach the exact KKT solution too.
    vkc::QpSettings s = admm();
    s.polish = true;
    const vkc::QpResult rp = vkc::solveQp(p, s);
    REQUIRE(rp.status == vkc::QpStatus::Solved);
    CHECK(rp.polished);
    CHECK((rp.x - sol.head(n)).lpNorm<Eigen::Infinity>() < 1e-8);
  }
}

TEST_CASE("qp: unconstrained QP (m = 0) and upper-triangle P", "[qp]") {
  std::mt19937 rng(11);
  const int n = 6;
  const Eigen::MatrixXd M = randomMatrix(rng, n, n);
  const Eigen::MatrixXd P = M.transpose() * M + Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd q = randomVector(rng, n);
  const Eigen::VectorXd xstar = P.llt().solve(-q);
  vkc::QpProblem p{toSparse(P), q, SpMat(0, n), Eigen::VectorXd(0), Eigen::VectorXd(0)};
  const vkc::QpResult r = vkc::solveQp(p, tight());
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK((r.x - xstar).lpNorm<Eigen::Infinity>() < 1e-6);

  // Same problem with a free row and P given as its upper triangle only.
  Eigen::MatrixXd Pup = P.triangularView<Eigen::Upper>();
  vkc::QpProblem pu{toSparse(Pup), q, toSparse(Eigen::MatrixXd::Ones(1, n)), Eigen::VectorXd::Constant(1, -kInf),
                    Eigen::VectorXd::Constant(1, kInf)};
  const vkc::QpResult ru = vkc::solveQp(pu, tight());
  REQUIRE(ru.status == vkc::QpStatus::Solved);
  CHECK((ru.x - xstar).lpNorm<Eigen::Infinity>() < 1e-6);
  CHECK(std::abs(ru.y[0]) < 1e-6);
}

TEST_CASE("qp: random feasible problems satisfy the KKT conditions", "[qp]") {
  std::mt19937 rng(20240601);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 5 + trial % 20, m = 3 + (trial * 7) % 25, k = (trial % 3 == 0) ? n / 2 : n;
    CAPTURE(trial, n, m, k);
    const vkc::QpProblem p = randomFeasibleQp(rng, n, m, k);
    vkc::QpSettings s = tight();
    const vkc::QpResult r = vkc::solveQp(p, s);
    REQUIRE(r.status == vkc::QpStatus::Solved);
    checkKkt(p, r, 1e-6);
    // Default tolerances with polishing agree with the tight solution.
    vkc::QpSettings sp = admm();
    sp.polish = true;
    const vkc::QpResult rp = vkc::solveQp(p, sp);
    REQUIRE((rp.status == vkc::QpStatus::Solved || rp.status == vkc::QpStatus::SolvedInaccurate));
    CHECK(rp.objective == Approx(r.objective).epsilon(1e-3).margin(1e-3));
    if (rp.polished) checkKkt(p, rp, 1e-6);
  }
}

TEST_CASE("qp: polishing turns a loose ADMM solution into the exact one", "[qp]") {
  std::mt19937 rng(555);
  int polished = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    const vkc::QpProblem p = randomFeasibleQp(rng, 30, 40, 30);
    const vkc::QpResult exact = vkc::solveQp(p, tight());
    REQUIRE(exact.status == vkc::QpStatus::Solved);
    vkc::QpSettings loose = admm();  // eps 1e-3
    loose.polish = true;
    const vkc::QpResult r = vkc::solveQp(p, loose);
    REQUIRE(r.status == vkc::QpStatus::Solved);
    if (!r.polished) continue;
    ++polished;
    checkKkt(p, r, 1e-7);
    CHECK(r.objective == Approx(exact.objective).epsilon(1e-7).margin(1e-7));
  }
  CHECK(polished >= trials * 3 / 4);
  // A single polishing pass (OSQP's scheme) succeeds less often than the active-set refinement.
  std::mt19937 rng2(555);
  int single = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const vkc::QpProblem p = randomFeasibleQp(rng2, 30, 40, 30);
    vkc::QpSettings one = admm();
    one.polish = true;
    one.polish_passes = 1;
    single += vkc::solveQp(p, one).polished ? 1 : 0;
  }
  CHECK(single <= polished);
}

TEST_CASE("qp: primal infeasible problems are detected", "[qp]") {
  SECTION("x >= 1 and x <= 0") {
    vkc::QpProblem p;
    p.P = toSparse(Eigen::MatrixXd::Identity(2, 2));
    p.q = Eigen::Vector2d(1.0, -1.0);
    Eigen::MatrixXd A(2, 2);
    A << 1, 0, 1, 0;
    p.A = toSparse(A);
    p.l = Eigen::Vector2d(1.0, -kInf);
    p.u = Eigen::Vector2d(kInf, 0.0);
    const vkc::QpResult r = vkc::solveQp(p, admm());
    REQUIRE(r.status == vkc::QpStatus::PrimalInfeasible);
    // The certificate: A'y = 0 and u'y+ + l'y- < 0.
    CHECK((A.transpose() * r.y).lpNorm<Eigen::Infinity>() < 1e-3);
    double support = 0.0;
    for (int i = 0; i < 2; ++i) support += r.y[i] > 0 ? p.u[i] * r.y[i] : (r.y[i] < 0 ? p.l[i] * r.y[i] : 0.0);
    CHECK(support < 0.0);
  }
  SECTION("LP with conflicting equalities") {
    vkc::QpProblem p;
    p.P = SpMat(3, 3);
    p.q = Eigen::Vector3d(1, 1, 1);
    Eigen::MatrixXd A(4, 3);
    A << 1, 1, 0, 0, 1, 1, 1, 2, 1, Eigen::RowVector3d::Ones();
    p.A = toSparse(A);
    p.l = Eigen::Vector4d(1, 1, 3, -10);  // row 3 = row 1 + row 2 requires 2, not 3
    p.u = Eigen::Vector4d(1, 1, 3, 10);
    const vkc::QpResult r = vkc::solveQp(p, admm());
    CHECK(r.status == vkc::QpStatus::PrimalInfeasible);
  }
}

// The door act stage's infeasible SCO subproblem in two variables: a trust box |x_j| <= 0.2 (single-variable rows)
// and a velocity row 0.5 <= x_1 - x_0 <= 1 that the box cannot reach (x_1 - x_0 <= 0.4).
TEST_CASE("qp: a row out of reach of the single-variable rows is infeasible, by the activity test or each method",
          "[qp]") {
  vkc::QpProblem p;
  p.P = toSparse(Eigen::MatrixXd::Identity(2, 2));
  p.q = Eigen::Vector2d(0.3, -0.1);
  Eigen::MatrixXd A(3, 2);
  A << 1, 0, 0, 1, -1, 1;
  p.A = toSparse(A);
  p.l = Eigen::Vector3d(-0.2, -0.2, 0.5);
  p.u = Eigen::Vector3d(0.2, 0.2, 1.0);
  for (const vkc::QpMethod method :
       {vkc::QpMethod::InteriorPoint, vkc::QpMethod::ProximalInteriorPoint, vkc::QpMethod::Admm}) {
    CAPTURE(vkc::toString(method));
    vkc::QpSettings s;
    s.method = method;
    const vkc::QpResult r = vkc::solveQp(p, s);
    REQUIRE(r.status == vkc::QpStatus::PrimalInfeasible);
    CHECK(r.method == method);
    const bool activity = method == vkc::QpMethod::InteriorPoint;  // the other two find their own certificates
    CHECK((r.reason.find("activity test") != std::string::npos) == activity);
    if (activity) CHECK(r.reason.find("row 2") != std::string::npos);
    // the test's own check of the certificate: A'y = 0 and u'y+ + l'y- < 0 (the activity test's: exactly
    // -(0.5 - 0.4) / |y|_inf with |y|_inf = 1)
    const Eigen::VectorXd y = r.y / r.y.lpNorm<Eigen::Infinity>();
    CHECK((A.transpose() * y).lpNorm<Eigen::Infinity>() < (activity ? 1e-12 : 1e-4));
    double support = 0.0;
    for (int i = 0; i < 3; ++i) support += y[i] > 0 ? p.u[i] * y[i] : (y[i] < 0 ? p.l[i] * y[i] : 0.0);
    CHECK(support < -1e-3);
    if (activity) CHECK(support == Approx(-0.1).margin(1e-12));
  }
  SECTION("two single-variable rows that do not meet") {
    vkc::QpProblem b = p;  // rows 1 and 3: x_1 <= -0.3 and x_1 >= -0.2
    Eigen::MatrixXd B(4, 2);
    B << A, 0, 1;
    b.A = toSparse(B);
    b.l = Eigen::Vector4d(-0.2, -kInf, -1.0, -0.2);
    b.u = Eigen::Vector4d(0.2, -0.3, 1.0, kInf);
    vkc::QpSettings s;
    s.method = vkc::QpMethod::InteriorPoint;
    s.admm_fallback = false;  // the certificate comes from the activity test, not ADMM
    const vkc::QpResult r = vkc::solveQp(b, s);
    REQUIRE(r.status == vkc::QpStatus::PrimalInfeasible);
    CHECK(r.reason.find("variable 1") != std::string::npos);
    CHECK((B.transpose() * r.y).lpNorm<Eigen::Infinity>() < 1e-12);
  }
  SECTION("within reach: solved as before") {
    vkc::QpProblem f = p;
    f.l[2] = 0.3;  // reachable: the optimum (-0.2, 0.1) has x_0 on its box bound and x_1 - x_0 = 0.3
    vkc::QpSettings s;
    s.eps_abs = 1e-10;  // the row is weakly active (zero multiplier): x converges like the square root of the gap
    const vkc::QpResult r = vkc::solveQp(f, s);
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK(r.iterations > 0);
    CHECK(r.x[0] == Approx(-0.2).margin(1e-4));
    CHECK(r.x[1] == Approx(0.1).margin(1e-4));
  }
}

TEST_CASE("qp: dual infeasible (unbounded) problems are detected", "[qp]") {
  SECTION("LP min -x1 s.t. x1 >= 0") {
    vkc::QpProblem p;
    p.P = SpMat(2, 2);
    p.q = Eigen::Vector2d(-1.0, 0.0);
    p.A = toSparse(Eigen::MatrixXd::Identity(2, 2));
    p.l = Eigen::Vector2d(0.0, -1.0);
    p.u = Eigen::Vector2d(kInf, 1.0);
    const vkc::QpResult r = vkc::solveQp(p, admm());
    REQUIRE(r.status == vkc::QpStatus::DualInfeasible);
    CHECK(r.x[0] > 0.9);  // normalized direction of unboundedness
    CHECK(std::abs(r.x[1]) < 1e-3);
  }
  SECTION("singular P, unbounded along its null space") {
    vkc::QpProblem p;
    p.P = toSparse(Eigen::Vector2d(1.0, 0.0).asDiagonal().toDenseMatrix());
    p.q = Eigen::Vector2d(0.5, -1.0);
    p.A = toSparse(Eigen::RowVector2d(0.0, -1.0));
    p.l = Eigen::VectorXd::Constant(1, -kInf);
    p.u = Eigen::VectorXd::Constant(1, 0.0);
    const vkc::QpResult r = vkc::solveQp(p, admm());
    CHECK(r.status == vkc::QpStatus::DualInfeasible);
  }
}

TEST_CASE("qp: LPs with bounded optima", "[qp]") {
  // max x + y s.t. x + 2y <= 4, 3x + y <= 6, x, y >= 0: optimum (1.6, 1.2).
  vkc::QpProblem p;
  p.P = SpMat(2, 2);
  p.q = Eigen::Vector2d(-1.0, -1.0);
  Eigen::MatrixXd A(4, 2);
  A << 1, 2, 3, 1, 1, 0, 0, 1;
  p.A = toSparse(A);
  p.l = Eigen::Vector4d(-kInf, -kInf, 0, 0);
  p.u = Eigen::Vector4d(4, 6, kInf, kInf);
  vkc::QpSettings s = tight();
  const vkc::QpResult r = vkc::solveQp(p, s);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.x[0] == Approx(1.6).margin(1e-6));
  CHECK(r.x[1] == Approx(1.2).margin(1e-6));
  CHECK(r.objective == Approx(-2.8).margin(1e-6));
  // Duals: 1 = y1 + 3 y2, 1 = 2 y1 + y2  ->  y1 = 0.4, y2 = 0.2.
  CHECK(r.y[0] == Approx(0.4).margin(1e-6));
  CHECK(r.y[1] == Approx(0.2).margin(1e-6));

  // A transportation-like LP checked against brute force over the vertices of a box: min c'x, 0 <= x <= 1,
  // sum x = 2 -> pick the two smallest costs.
  vkc::QpProblem t;
  t.P = SpMat(5, 5);
  t.q = (Eigen::VectorXd(5) << 3.0, -1.0, 2.0, 0.5, -2.0).finished();
  Eigen::MatrixXd At(6, 5);
  At << Eigen::RowVectorXd::Ones(5), Eigen::MatrixXd::Identity(5, 5);
  t.A = toSparse(At);
  t.l = (Eigen::VectorXd(6) << 2, 0, 0, 0, 0, 0).finished();
  t.u = (Eigen::VectorXd(6) << 2, 1, 1, 1, 1, 1).finished();
  vkc::QpSettings sp = admm();
  sp.polish = true;
  const vkc::QpResult rt = vkc::solveQp(t, sp);
  REQUIRE(rt.status == vkc::QpStatus::Solved);
  CHECK(rt.objective == Approx(-3.0).margin(1e-4));
  CHECK(rt.x[4] == Approx(1.0).margin(1e-4));
  CHECK(rt.x[1] == Approx(1.0).margin(1e-4));
}

TEST_CASE("qp: degenerate and badly scaled data", "[qp]") {
  std::mt19937 rng(3);
  const int n = 6;
  const Eigen::MatrixXd M = randomMatrix(rng, n, n);
  const Eigen::MatrixXd P = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd q = randomVector(rng, n);
  const Eigen::MatrixXd A0 = randomMatrix(rng, 3, n);
  const Eigen::VectorXd b = randomVector(rng, 3);
  vkc::QpProblem base{toSparse(P), q, toSparse(A0), b, b};
  const vkc::QpResult r0 = vkc::solveQp(base, tight());
  REQUIRE(r0.status == vkc::QpStatus::Solved);

  SECTION("duplicated rows, a redundant equality and a zero row") {
    Eigen::MatrixXd A(7, n);
    A << A0, A0.row(0), A0.row(0) + A0.row(1), Eigen::RowVectorXd::Zero(n), A0.row(2);
    Eigen::VectorXd l(7), u(7);
    l << b, b[0], b[0] + b[1], -1.0, -kInf;
    u << b, b[0], b[0] + b[1], 1.0, b[2] + 1.0;
    vkc::QpProblem p{toSparse(P), q, toSparse(A), l, u};
    const vkc::QpResult r = vkc::solveQp(p, tight());
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK((r.x - r0.x).lpNorm<Eigen::Infinity>() < 1e-5);
  }
  SECTION("rows scaled by 1e4 and 1e-4, variables by 1e3") {
    // Substitute x = S w with S = diag(1e3, 1, ..., 1e-2) and scale constraint rows.
    Eigen::VectorXd sdiag = Eigen::VectorXd::Ones(n);
    sdiag[0] = 1e3;
    sdiag[n - 1] = 1e-2;
    const Eigen::MatrixXd S = sdiag.asDiagonal();
    Eigen::VectorXd rs(3);
    rs << 1e4, 1e-4, 1.0;
    const Eigen::MatrixXd R = rs.asDiagonal();
    vkc::QpProblem p{toSparse(S * P * S), S * q, toSparse(R * A0 * S), R * b, R * b};
    const vkc::QpResult r = vkc::solveQp(p, tight());
    REQUIRE(r.status == vkc::QpStatus::Solved);
    CHECK((S * r.x - r0.x).lpNorm<Eigen::Infinity>() < 1e-5);
    CHECK(r.objective == Approx(r0.objective).epsilon(1e-7));
  }
}

TEST_CASE("qp: warm start reduces iterations; bound updates reuse the factorization", "[qp]") {
  std::mt19937 rng(99);
  const vkc::QpProblem p = randomFeasibleQp(rng, 40, 60, 40);
  vkc::QpSettings s = admm();
  s.eps_abs = 1e-6;
  s.eps_rel = 1e-6;
  vkc::QpSolver solver;
  REQUIRE(solver.setup(p, s));
  const vkc::QpResult r1 = solver.solve();
  REQUIRE(r1.status == vkc::QpStatus::Solved);
  const int symbolic = solver.symbolicAnalyses();
  CHECK(symbolic == 1);

  // Shrink the bounds a little, as a trust-region step would.
  Eigen::VectorXd l = p.l, u = p.u;
  for (int i = 0; i < l.size(); ++i) {
    if (std::isfinite(l[i]) && std::isfinite(u[i]) && l[i] < u[i]) {
      const double mid = 0.5 * (l[i] + u[i]), half = 0.45 * (u[i] - l[i]);
      l[i] = mid - half;
      u[i] = mid + half;
    }
  }
  REQUIRE(solver.updateBounds(l, u));
  const vkc::QpResult warm = solver.solve();
  REQUIRE(warm.status == vkc::QpStatus::Solved);
  CHECK(solver.symbolicAnalyses() == symbolic);

  vkc::QpProblem p2 = p;
  p2.l = l;
  p2.u = u;
  vkc::QpSettings sc = s;
  sc.warm_start = false;
  const vkc::QpResult cold = vkc::solveQp(p2, sc);
  REQUIRE(cold.status == vkc::QpStatus::Solved);
  CHECK(warm.iterations < cold.iterations);
  CHECK(warm.objective == Approx(cold.objective).epsilon(1e-4));

  // Explicit warm start from the known solution converges at the first check.
  vkc::QpSolver s2;
  REQUIRE(s2.setup(p2, sc));
  REQUIRE(s2.warmStart(cold.x, cold.y));
  const vkc::QpResult again = s2.solve();
  CHECK(again.status == vkc::QpStatus::Solved);
  CHECK(again.iterations <= s.check_termination);
  CHECK_FALSE(s2.warmStart(Eigen::VectorXd::Zero(3), cold.y));

  // updateLinearCost and updateMatrices with the same pattern: symbolic analysis is reused, results match.
  vkc::QpProblem p3 = p2;
  p3.q *= 2.0;
  p3.P = p2.P * 1.5;
  p3.A = p2.A * 0.5;
  p3.l = p2.l * 0.5;
  p3.u = p2.u * 0.5;
  REQUIRE(solver.updateLinearCost(p3.q));
  REQUIRE(solver.updateMatrices(p3.P, p3.A));
  REQUIRE(solver.updateBounds(p3.l, p3.u));
  const vkc::QpResult r3 = solver.solve();
  CHECK(solver.symbolicAnalyses() == symbolic);
  const vkc::QpResult r3ref = vkc::solveQp(p3, s);
  REQUIRE(r3.status == vkc::QpStatus::Solved);
  REQUIRE(r3ref.status == vkc::QpStatus::Solved);
  CHECK(r3.objective == Approx(r3ref.objective).epsilon(1e-4));
}

TEST_CASE("qp: non-convex P is reported", "[qp]") {
  vkc::QpProblem p;
  p.P = toSparse(Eigen::Vector2d(-1.0, 1.0).asDiagonal().toDenseMatrix());
  p.q = Eigen::Vector2d::Zero();
  p.A = toSparse(Eigen::MatrixXd::Identity(2, 2));
  p.l = Eigen::Vector2d(-1, -1);
  p.u = Eigen::Vector2d(1, 1);
  const vkc::QpResult r = vkc::solveQp(p, admm());
  CHECK(r.status == vkc::QpStatus::NonConvex);
  CHECK(r.reason.find("positive") != std::string::npos);
}

TEST_CASE("qp: every invalid input is reported, never thrown", "[qp]") {
  const int n = 2;
  vkc::QpProblem good;
  good.P = toSparse(Eigen::MatrixXd::Identity(n, n));
  good.q = Eigen::Vector2d(1, 1);
  good.A = toSparse(Eigen::MatrixXd::Identity(n, n));
  good.l = Eigen::Vector2d(-1, -1);
  good.u = Eigen::Vector2d(1, 1);
  REQUIRE(vkc::solveQp(good, admm()).status == vkc::QpStatus::Solved);

  auto expectInvalid = [](const vkc::QpProblem& p, const std::string& item, const vkc::QpSettings& s = {}) {
    vkc::QpResult r;
    REQUIRE_NOTHROW(r = vkc::solveQp(p, s));
    CAPTURE(item, r.reason);
    CHECK(r.status == vkc::QpStatus::InvalidInput);
    CHECK(r.reason.find(item) != std::string::npos);
  };
  vkc::QpProblem p = good;
  p.P = toSparse(Eigen::MatrixXd::Identity(3, 3));
  expectInvalid(p, "P:");
  p = good;
  p.A = toSparse(Eigen::MatrixXd::Identity(2, 3));
  expectInvalid(p, "A:");
  p = good;
  p.l = Eigen::Vector3d(0, 0, 0);
  expectInvalid(p, "l:");
  p = good;
  p.u = Eigen::VectorXd(1);
  p.u << 1;
  expectInvalid(p, "u:");
  p = good;
  p.l[1] = 2.0;
  expectInvalid(p, "l[1] <= u[1]");
  p = good;
  p.q[0] = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(p, "q[0]");
  p = good;
  p.P.coeffRef(0, 0) = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(p, "P(0,0)");
  p = good;
  p.A.coeffRef(1, 1) = std::numeric_limits<double>::infinity();
  expectInvalid(p, "A(1,1)");
  p = good;
  p.l[0] = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(p, "l[0]");
  p = good;
  p.u[1] = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(p, "u[1]");
  p = good;
  p.l[0] = kInf;
  p.u[0] = kInf;
  expectInvalid(p, "l[0]");
  p = good;
  p.P.coeffRef(1, 0) = 0.5;  // lower entry without its mirror
  expectInvalid(p, "symmetric");
  p = good;
  p.q = Eigen::VectorXd(0);
  p.P = SpMat(0, 0);
  p.A = SpMat(0, 0);
  p.l = p.u = Eigen::VectorXd(0);
  expectInvalid(p, "q:");
  vkc::QpSettings s = admm();
  s.alpha = 2.0;
  expectInvalid(good, "settings.alpha", s);
  s = {};
  s.rho = -1;
  expectInvalid(good, "settings.rho", s);
  s = {};
  s.max_iter = 0;
  expectInvalid(good, "settings.max_iter", s);

  // Updates with bad data leave the solver reporting InvalidInput.
  vkc::QpSolver solver;
  REQUIRE(solver.setup(good));
  CHECK_FALSE(solver.updateBounds(Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 0)));
  const vkc::QpResult r = solver.solve();
  CHECK(r.status == vkc::QpStatus::InvalidInput);
  CHECK(r.reason.find("l[0] <= u[0]") != std::string::npos);
  vkc::QpSolver fresh;
  CHECK(fresh.solve().status == vkc::QpStatus::InvalidInput);
  CHECK_FALSE(fresh.updateLinearCost(Eigen::Vector2d(1, 1)));
}
