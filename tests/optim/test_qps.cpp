// The QPS reader of vkc_qp_bench (tests/optim/qps_reader.hpp) on the two hand-written files of tests/data/qp, whose
// optima are known in closed form, and on malformed files: each error names the line and what was expected.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <random>
#include <fstream>
#include <string>

#include "qp_hard_problems.hpp"
#include "qps_reader.hpp"
#include "vkc/optim/qp.hpp"

namespace {

std::string qpsData(const std::string& name) { return std::string(VKC_TEST_DATA_DIR) + "/qp/" + name; }

// The problem in a file holding `text` (the file is removed again, also when the reader throws).
vkc::QpProblem qpsText(const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vkc_test_qps_" + std::to_string(std::random_device{}()) + ".qps"))
          .string();
  std::ofstream(path) << text;
  vkc::QpProblem p;
  try {
    p = vkc::testing::readQps(path);
  } catch (...) {
    std::remove(path.c_str());
    throw;
  }
  std::remove(path.c_str());
  return p;
}

// The reader's error on a file holding `text` (empty when it reads).
std::string qpsError(const std::string& text) {
  try {
    (void)qpsText(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

// A file's problem solved at high accuracy (eps_abs 1e-9, eps_rel 0): Solved, and optimal by the residuals and the
// gap recomputed from the data (not by the solver's word). Returns the result.
vkc::QpResult solvedAtHighAccuracy(const vkc::QpProblem& p) {
  vkc::QpSettings s;
  s.eps_abs = 1e-9;
  s.eps_rel = 0.0;
  const vkc::QpResult r = vkc::solveQp(p, s);
  CAPTURE(r.reason);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  const vkc::testing::hard::Check c = vkc::testing::hard::check(p, r.x, r.y);
  CHECK(c.prim <= 1e-9);
  CHECK(c.dual <= 1e-9);
  CHECK(c.gap <= 1e-9);
  CHECK(r.objective == Approx(c.objective).margin(1e-9));
  return r;
}

}  // namespace

TEST_CASE("QPS reader: HS21 has the known optimum x = (2, 0), objective 0.04 without the constant",
          "[optim][qp][qps]") {
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("HS21.QPS"));
  REQUIRE(p.q.size() == 2);
  REQUIRE(p.A.rows() == 3);  // the row R1 and one bound row per bounded column
  CHECK(p.P.coeff(0, 0) == Approx(0.02));
  CHECK(p.P.coeff(1, 1) == Approx(2.0));
  CHECK(p.l[0] == Approx(10.0));
  CHECK(std::isinf(p.u[0]));
  CHECK(p.l[1] == Approx(2.0));
  CHECK(p.u[1] == Approx(50.0));
  const vkc::QpResult r = vkc::solveQp(p);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.x[0] == Approx(2.0).margin(1e-5));
  CHECK(r.x[1] == Approx(0.0).margin(1e-5));
  CHECK(r.objective == Approx(0.04).margin(1e-6));
}

TEST_CASE("QPS reader: DEGLP3 (a dependent equality, a ranged row, a free column) solves to -3",
          "[optim][qp][qps]") {
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("DEGLP3.QPS"));
  REQUIRE(p.q.size() == 3);
  CHECK(p.P.nonZeros() == 0);
  // E1, E2, R (ranged: x1 - x2 in [0, 1]), G3, then the bound rows of x1 and x2 (x3 is free: none)
  REQUIRE(p.A.rows() == 6);
  CHECK(p.l[2] == Approx(0.0));
  CHECK(p.u[2] == Approx(1.0));
  const vkc::QpResult r = vkc::solveQp(p);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.objective == Approx(-3.0).margin(1e-5));
  CHECK(r.x[2] == Approx(-1.0).margin(1e-5));
  CHECK(r.x[0] + r.x[1] == Approx(3.0).margin(1e-5));
  CHECK(r.x[0] - r.x[1] >= -1e-5);
  CHECK(r.x[0] - r.x[1] <= 1.0 + 1e-5);
}

TEST_CASE("QPS reader: a malformed file names the line and what was expected", "[optim][qp][qps][bad]") {
  const std::string head = "NAME T\nROWS\n N  OBJ\n G  R1\nCOLUMNS\n";
  CHECK(qpsError(head + "    X1  R1  ten\nENDATA\n") == "line 6: expected a number, got 'ten'");
  CHECK(qpsError(head + "    X1  R9  1.0\nENDATA\n") == "line 6: unknown row 'R9'");
  CHECK(qpsError(head + "    X1  R1  1.0\nBOUNDS\n UP BND  X7  1.0\nENDATA\n") == "line 8: unknown column 'X7'");
  CHECK(qpsError(head + "    X1  R1  1.0\nBOUNDS\n XX BND  X1  1.0\nENDATA\n") ==
        "line 8: unknown bound type 'XX'");
  CHECK(qpsError(head + "    X1  R1  1.0\nSOS\n S1 SOS  X1  1\nENDATA\n") == "line 8: unsupported section 'SOS'");
  CHECK(qpsError("NAME T\nROWS\n N\n") == "line 3: ROWS expects TYPE NAME, got 1 fields");
  // a third field on a ROWS line, or a row without its value, is not silently dropped (GLPK's fixed-format files
  // were read as 41 columns instead of 20 before the reader knew their continuation lines)
  CHECK(qpsError("NAME T\nROWS\n N  OBJ\n G  R1  R2\n") == "line 4: ROWS expects TYPE NAME, got 3 fields");
  CHECK(qpsError(head + "    X1  R1\nENDATA\n") ==
        "line 6: COLUMNS expects COLUMN ROW VALUE [ROW VALUE], got 2 fields");
  CHECK_THROWS_WITH(vkc::testing::readQps(qpsData("NO_SUCH_FILE.QPS")), Catch::Contains("cannot open"));
}

TEST_CASE("QPS reader: fixed MPS as GLPK writes it ('$' comments, a blank name field continuing the column)",
          "[optim][qp][qps]") {
  // min x1 + 3 x2 s.t. x1 + x2 >= 1, 2 x1 + x2 <= 4, x >= 0: the optimum is x = (1, 0), objective 1
  const vkc::QpProblem p = qpsText(
      "NAME          FIX\nROWS\n N  COST      $ Cost   $\n G  R1        $ first row\n L  R2\nCOLUMNS\n"
      "    X1        COST             1.0   R1   1.0\n              R2               2.0\n"
      "    X2        COST             3.0\n              R1               1.0   R2   1.0\n"
      "RHS\n    RHS       R1               1.0   R2   4.0\nENDATA\n");
  REQUIRE(p.q.size() == 2);
  CHECK(p.q[0] == 1.0);
  CHECK(p.q[1] == 3.0);
  REQUIRE(p.A.rows() == 4);  // R1, R2 and the bound rows x1 >= 0, x2 >= 0
  CHECK(p.A.coeff(0, 0) == 1.0);
  CHECK(p.A.coeff(1, 0) == 2.0);
  CHECK(p.A.coeff(0, 1) == 1.0);
  CHECK(p.A.coeff(1, 1) == 1.0);
  CHECK(p.l[0] == 1.0);
  CHECK(p.u[1] == 4.0);
  const vkc::QpResult r = solvedAtHighAccuracy(p);
  CHECK(r.x[0] == Approx(1.0).margin(1e-7));
  CHECK(r.x[1] == Approx(0.0).margin(1e-7));
  CHECK(r.objective == Approx(1.0).margin(1e-8));
}

TEST_CASE("QPS reader: the MIPLIB and CoinUtils variants (markers, BV with a value, a second part after ENDATA "
          "with both triangles of QUADOBJ)", "[optim][qp][qps]") {
  // min x1^2 + x1 x2 + x2^2 - x1 (P = [2 1; 1 2]) s.t. x1 + x2 >= 0.5, x1 binary (relaxed to [0, 1]), x2 <= 3
  const std::string lp =
      "NAME V\nROWS\n N  OBJ\n G  R1\nCOLUMNS\n    M1  'MARKER'  'INTORG'\n    X1  OBJ  -1.0  R1  1.0\n"
      "    M2  'MARKER'  'INTEND'\n    X2  R1  1.0\nRHS\n    RHS  R1  0.5\nBOUNDS\n BV BND  X1  1.0\n"
      " UP BND  X2  3.0\nENDATA\n";
  const vkc::QpProblem one = qpsText(lp + "NAME V\nQUADOBJ\n    X1  X1  2.0\n    X2  X1  1.0\n    X2  X2  2.0\nENDATA\n");
  const vkc::QpProblem both = qpsText(lp + "NAME V\nQUADOBJ\n    X1  X1  2.0\n    X1  X2  1.0\n    X2  X1  1.0\n"
                                           "    X2  X2  2.0\nENDATA\n");
  for (const vkc::QpProblem* p : {&one, &both}) {
    REQUIRE(p->q.size() == 2);
    CHECK(p->P.coeff(0, 0) == 2.0);
    CHECK(p->P.coeff(0, 1) == 1.0);  // once, not doubled by the second triangle
    CHECK(p->P.coeff(1, 0) == 0.0);  // upper triangle only
    CHECK(p->P.coeff(1, 1) == 2.0);
    REQUIRE(p->A.rows() == 3);  // R1, the bound rows of x1 ([0, 1]) and x2 ([0, 3])
    CHECK(p->l[1] == 0.0);
    CHECK(p->u[1] == 1.0);
    CHECK(p->u[2] == 3.0);
  }
  // unconstrained minimum: 2 x1 + x2 = 1, x1 + 2 x2 = 0 -> (2/3, -1/3), outside x2 >= 0; on x2 = 0: x1 = 1/2, and
  // x1 + x2 = 0.5 holds: the optimum is (0.5, 0) with objective 0.25 - 0.5 = -0.25
  vkc::QpSettings tight;
  tight.eps_abs = 1e-9;
  tight.eps_rel = 0.0;
  const vkc::QpResult r = vkc::solveQp(both, tight);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  // a gap of 1e-9 bounds |x - x*| by sqrt(2 gap / lambda_min(P) = 1), about 4.5e-5
  CHECK(r.x[0] == Approx(0.5).margin(1e-4));
  CHECK(r.x[1] == Approx(0.0).margin(1e-4));
  CHECK(r.objective == Approx(-0.25).margin(1e-8));
  CHECK(qpsError(lp + "BOUNDS\n UP BND  X2  3.0\nENDATA\n") ==
        "line 16: after ENDATA only a NAME and a quadratic section may follow, got 'BOUNDS'");
}

TEST_CASE("QPS reader: GALENET (Netlib's infeasible LP) gets a primal infeasibility certificate that checks, with "
          "no sign on a side without a bound", "[optim][qp][qps]") {
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("GALENET.QPS"));
  REQUIRE(p.q.size() == 8);
  for (vkc::QpMethod method : {vkc::QpMethod::ProximalInteriorPoint, vkc::QpMethod::InteriorPoint,
                               vkc::QpMethod::Admm}) {
    vkc::QpSettings s;
    s.method = method;
    const vkc::QpResult r = vkc::solveQp(p, s);
    CAPTURE(vkc::toString(method), r.reason);
    REQUIRE(r.status == vkc::QpStatus::PrimalInfeasible);
    for (Eigen::Index i = 0; i < r.y.size(); ++i) {
      CAPTURE(i, r.y[i], p.l[i], p.u[i]);
      CHECK_FALSE((r.y[i] > 0 && std::isinf(p.u[i])));
      CHECK_FALSE((r.y[i] < 0 && std::isinf(p.l[i])));
    }
    CHECK(vkc::testing::hard::provesPrimalInfeasible(p, r.y, r));
  }
}

TEST_CASE("QPS reader: scOneInt's LP relaxation at high accuracy reaches its vertex (the proximal interior point's "
          "complementarity target kept above the residuals)", "[optim][qp][qps]") {
  // min 24 x1 + 12 x2 + 16 x3 + 4 y1 + 2 y2 + 3 y3 s.t. y1 + 3 y2 >= 15, y1 + 2 y3 >= 10, 2 y1 + 2 y2 >= 20,
  // 15 x1 >= y1, 20 x2 >= y2, 5 x3 >= y3, x, y >= 0, x3 <= 7. With x at its rows (x1 = y1 / 15, ...), the cost is
  // 5.6 y1 + 2.6 y2 + 6.2 y3; along the three rows' edges it is 57 - 0.1 y1 up to y1 = 7.5 and rises after: the
  // vertex y = (7.5, 2.5, 1.25), x = (0.5, 0.125, 0.25), objective 56.25, all three rows active.
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("SCONEINT.QPS"));
  REQUIRE(p.q.size() == 6);
  const vkc::QpResult r = solvedAtHighAccuracy(p);  // it stalled at a dual residual of 3e-8 before
  CHECK(r.objective == Approx(56.25).margin(1e-7));
  const Eigen::VectorXd x_star = (Eigen::VectorXd(6) << 0.5, 0.125, 0.25, 7.5, 2.5, 1.25).finished();
  CHECK((r.x - x_star).lpNorm<Eigen::Infinity>() < 1e-6);
}

TEST_CASE("QPS reader: nw460's LP relaxation at high accuracy (the regularization floor of a stalling solve)",
          "[optim][qp][qps]") {
  // a two-row knapsack relaxation (Nemhauser and Wolsey, p. 460): with the stalled floor at 1e-10 the dual residual
  // stayed at ~6e-8 and only the polish solved it; at 1e-14 the interior point does. Optimality is checked by the
  // recomputed residuals and gap, not the solver's word
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("NW460.QPS"));
  REQUIRE(p.q.size() == 9);
  CHECK(solvedAtHighAccuracy(p).objective == Approx(-371.0027635).epsilon(1e-8));
}

TEST_CASE("QPS reader: lseu's LP relaxation at high accuracy: the proximal interior point stalls, the active-set "
          "polish from its last point is checked optimal", "[optim][qp][qps]") {
  // MIPLIB's lseu (28 rows, 89 binaries read as [0, 1]); its file states the LP relaxation's value, 834.68
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("LSEU.QPS"));
  REQUIRE(p.q.size() == 89);
  const vkc::QpResult r = solvedAtHighAccuracy(p);
  CHECK(r.polished);
  CHECK(r.objective == Approx(834.68).epsilon(1e-5));
}

TEST_CASE("QPS reader: p0033's LP relaxation at high accuracy (the regularization floor lowered when the proximal "
          "interior point stalls)", "[optim][qp][qps]") {
  // it stalled with a dual residual of 5e-8 before, and the polish from that point guessed a degenerate active set;
  // optimality is checked by the recomputed residuals and gap
  const vkc::QpProblem p = vkc::testing::readQps(qpsData("P0033.QPS"));
  REQUIRE(p.q.size() == 33);
  CHECK(solvedAtHighAccuracy(p).objective == Approx(2520.57).epsilon(1e-5));  // MIPLIB's p0033: LP relaxation
}
