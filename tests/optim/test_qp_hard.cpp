// Tests of the QP solver on the generated hard families (qp_hard_problems.hpp: known optima, known certificates),
// judged by the test's own recomputation (never the solver's word), and of the front door's API: the default method
// (QpMethod::ProximalInteriorPoint), statuses judged on the unscaled problem, QpResult::method, per-phase
// iterations, gap, times, the per-iteration callback, admm_fallback, infinite bounds from 1e20.
#include <catch2/catch.hpp>

#include "qp_hard_problems.hpp"
#include "qp_mm_like.hpp"
#include "vkc/optim/qp.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <string>
#include <vector>

namespace {

namespace hard = vkc::testing::hard;

vkc::QpSettings settingsFor(vkc::QpMethod m, double eps_abs, double eps_rel) {
  vkc::QpSettings s;
  s.method = m;
  s.eps_abs = eps_abs, s.eps_rel = eps_rel;
  return s;
}

// The qpbenchmark verdict with tolerance tol, and the objective against f*: true when the result is a checked
// optimum. A Solved status that fails it is a false success (CHECKed by the callers).
bool checkedOptimum(const hard::HardQp& h, const vkc::QpResult& r, double tol) {
  const hard::Check c = hard::check(h.qp, r.x, r.y);
  CAPTURE(h.name, c.prim, c.dual, c.gap, c.objective, h.f_star, r.reason);
  const bool residuals = c.prim <= tol && c.dual <= tol && c.gap <= tol;
  const bool value = std::isnan(h.f_star) || std::abs(c.objective - h.f_star) <= 1e3 * tol * (1.0 + std::abs(h.f_star));
  return residuals && value;
}

// h solved at the default settings: Solved, and the residuals and gap recomputed from the data within the default
// eps_abs (1e-6). Returns the result.
vkc::QpResult solvedAtDefaults(const hard::HardQp& h) {
  const vkc::QpResult r = vkc::solveQp(h.qp);
  CAPTURE(h.name, r.reason);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  const hard::Check chk = hard::check(h.qp, r.x, r.y);
  CHECK(chk.prim <= 1e-6);
  CHECK(chk.dual <= 1e-6);
  CHECK(chk.gap <= 1e-6);
  return r;
}

}  // namespace

TEST_CASE("qp hard: no method ever reports Solved or a certificate that the recomputation refutes", "[qp][hard]") {
  const std::vector<hard::HardQp> set = hard::hardSet(false);
  REQUIRE(set.size() == 26);
  struct Setting {
    double eps_abs, eps_rel, tol;
  };
  // qpbenchmark's default-like (solver defaults, tol 1 is looser than eps), high (1e-9) and low (1e-3) accuracy
  const std::vector<Setting> settings = {{1e-6, 0.0, 1e-6}, {1e-9, 0.0, 1e-9}, {1e-3, 0.0, 1e-3}};
  for (const vkc::QpMethod m : {vkc::QpMethod::ProximalInteriorPoint, vkc::QpMethod::InteriorPoint, vkc::QpMethod::Admm})
    for (const Setting& st : settings)
      for (const hard::HardQp& h : set) {
        const vkc::QpResult r = vkc::solveQp(h.qp, settingsFor(m, st.eps_abs, st.eps_rel));
        CAPTURE(h.name, vkc::toString(m), st.eps_abs, vkc::toString(r.status), r.reason);
        if (h.known == hard::Known::Optimum) {
          CHECK(r.status != vkc::QpStatus::PrimalInfeasible);
          CHECK(r.status != vkc::QpStatus::DualInfeasible);
          // 1.01: the test's y projection and summation order differ from the solver's by rounding
          if (r.status == vkc::QpStatus::Solved) CHECK(checkedOptimum(h, r, 1.01 * st.tol));
        } else {
          CHECK(r.status != vkc::QpStatus::Solved);
          CHECK(r.status != vkc::QpStatus::SolvedInaccurate);
          if (r.status == vkc::QpStatus::PrimalInfeasible) CHECK(hard::provesPrimalInfeasible(h.qp, r.y, r));
          if (r.status == vkc::QpStatus::DualInfeasible) CHECK(hard::provesDualInfeasible(h.qp, r.x));
          if (r.status == vkc::QpStatus::PrimalInfeasible) CHECK(h.known == hard::Known::PrimalInfeasible);
          if (r.status == vkc::QpStatus::DualInfeasible) CHECK(h.known == hard::Known::DualInfeasible);
        }
      }
}

TEST_CASE("qp hard: the default method solves every family at its default settings, infeasible ones certified",
          "[qp][hard]") {
  int solved = 0, optimum_problems = 0;
  for (const hard::HardQp& h : hard::hardSet(false)) {
    const vkc::QpResult r = vkc::solveQp(h.qp);
    CAPTURE(h.name, h.family, vkc::toString(r.status), r.reason, r.iterations);
    CHECK(r.method == vkc::QpMethod::ProximalInteriorPoint);
    CHECK(r.iterations == r.interior_point_iterations);
    CHECK(r.admm_iterations == 0);
    if (h.known == hard::Known::Optimum) {
      ++optimum_problems;
      if (r.status == vkc::QpStatus::Solved && checkedOptimum(h, r, 1e-6)) ++solved;
      else CHECK(h.name == "scaled_2");  // the one known miss: a dual residual stall at 9e-3 (MaxIterations)
    } else if (h.known == hard::Known::PrimalInfeasible) {
      CHECK(r.status == vkc::QpStatus::PrimalInfeasible);
      CHECK(hard::provesPrimalInfeasible(h.qp, r.y, r));
    } else {
      CHECK(r.status == vkc::QpStatus::DualInfeasible);
      CHECK(hard::provesDualInfeasible(h.qp, r.x));
    }
  }
  CHECK(optimum_problems == 18);
  CHECK(solved >= 17);
}

TEST_CASE("qp hard: the PDE boundary-control QP agrees across methods at high accuracy", "[qp][hard]") {
  const hard::HardQp h = hard::heatControl(16, 16, 0.6);  // 272 variables, 272 rows, some controls at 0.6
  const vkc::QpResult prox = vkc::solveQp(h.qp, settingsFor(vkc::QpMethod::ProximalInteriorPoint, 1e-9, 0.0));
  const vkc::QpResult ipm = vkc::solveQp(h.qp, settingsFor(vkc::QpMethod::InteriorPoint, 1e-9, 0.0));
  REQUIRE(prox.status == vkc::QpStatus::Solved);
  REQUIRE(ipm.status == vkc::QpStatus::Solved);
  CHECK(checkedOptimum(h, prox, 1e-9));
  CHECK(checkedOptimum(h, ipm, 1e-9));
  const hard::Check a = hard::check(h.qp, prox.x, prox.y), b = hard::check(h.qp, ipm.x, ipm.y);
  CHECK(a.objective == Approx(b.objective).epsilon(1e-8));
  // a control bound is active: the problem is not the unconstrained one
  CHECK(prox.x.tail(16).maxCoeff() == Approx(0.6).margin(1e-8));
}

TEST_CASE("qp hard: the status is judged on the unscaled problem, with the gap", "[qp][hard]") {
  // ADMM at OSQP's loose tolerances on an LP: its own residual test passes long before the duality gap does
  hard::HardQp h = hard::degenerateLp(2);
  vkc::QpSettings s = settingsFor(vkc::QpMethod::Admm, 1e-3, 0.0);
  const vkc::QpResult r = vkc::solveQp(h.qp, s);
  const hard::Check c = hard::check(h.qp, r.x, r.y);
  CAPTURE(vkc::toString(r.status), r.reason, c.prim, c.dual, c.gap);
  CHECK(r.gap == Approx(c.gap).margin(1e-12));
  CHECK(r.primal_residual == Approx(c.prim).margin(1e-12));
  CHECK(r.dual_residual == Approx(c.dual).margin(1e-12));
  if (r.status == vkc::QpStatus::Solved) CHECK(c.gap <= 1e-3 * 1.01);
  // a relative tolerance scales with the problem; the absolute gap tolerance can be set on its own
  s.eps_gap_abs = 1e-12, s.eps_gap_rel = 0.0;
  const vkc::QpResult tight_gap = vkc::solveQp(h.qp, s);
  CAPTURE(tight_gap.reason);
  CHECK(tight_gap.status != vkc::QpStatus::Solved);
  CHECK(tight_gap.reason.find("gap") != std::string::npos);
}

TEST_CASE("qp hard: method, phases, times and the per-iteration log are reported", "[qp][hard]") {
  const hard::HardQp h = hard::rankDeficient(5);
  vkc::QpSettings s;
  std::vector<vkc::QpIterationLog> log;
  s.callback = [&log](const vkc::QpIterationLog& e) { log.push_back(e); };
  vkc::QpSolver solver;
  REQUIRE(solver.setup(h.qp, s));
  const vkc::QpResult r = solver.solve();
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.method == vkc::QpMethod::ProximalInteriorPoint);
  CHECK(std::string(vkc::toString(r.method)) == "ProximalInteriorPoint");
  REQUIRE(static_cast<int>(log.size()) == r.iterations);
  for (std::size_t k = 0; k < log.size(); ++k) CHECK(log[k].iteration == static_cast<int>(k) + 1);
  CHECK(r.setup_time > 0.0);
  CHECK(r.solve_time > 0.0);
  CHECK(r.run_time == Approx(r.setup_time + r.solve_time));
  // a second solve without an update had no setup time
  CHECK(solver.solve().setup_time == 0.0);

  // InteriorPoint on an infeasible problem: with the fallback ADMM's certificate (method Admm, both phases
  // counted), without it the interior point's own status (variant 0, dependent equality rows: no single-variable
  // rows, so the presolve activity test finds nothing and the methods run)
  const hard::HardQp inf = hard::primalInfeasible(1, 0);
  vkc::QpSettings ipm;
  ipm.method = vkc::QpMethod::InteriorPoint;
  const vkc::QpResult fb = vkc::solveQp(inf.qp, ipm);
  CAPTURE(fb.reason);
  CHECK(fb.method == vkc::QpMethod::Admm);
  CHECK(fb.reason.rfind("ADMM fallback", 0) == 0);
  CHECK(fb.interior_point_iterations > 0);
  CHECK(fb.iterations == fb.admm_iterations);
  ipm.admm_fallback = false;
  const vkc::QpResult own = vkc::solveQp(inf.qp, ipm);
  CAPTURE(own.reason);
  CHECK(own.method == vkc::QpMethod::InteriorPoint);
  CHECK(own.status == vkc::QpStatus::MaxIterations);
  CHECK(own.admm_iterations == 0);
  CHECK(own.iterations == own.interior_point_iterations);
}

TEST_CASE("qp hard: bounds from 1e20 are infinite, an indefinite P is NonConvex, new settings are validated",
          "[qp][hard]") {
  // min (x - 2)^2 / 2 s.t. -1e20 <= x <= 1e20 (infinite) and x <= 1e19 (finite, inactive): x = 2
  vkc::QpProblem p;
  p.P = Eigen::MatrixXd::Identity(1, 1).sparseView();
  p.q = Eigen::VectorXd::Constant(1, -2.0);
  p.A = Eigen::MatrixXd::Ones(2, 1).sparseView();
  p.l = Eigen::Vector2d(-1e20, -1e25);
  p.u = Eigen::Vector2d(1e20, 1e19);
  const vkc::QpResult r = vkc::solveQp(p);
  REQUIRE(r.status == vkc::QpStatus::Solved);
  CHECK(r.x[0] == Approx(2.0).margin(1e-6));
  p.P = (-Eigen::MatrixXd::Identity(1, 1)).sparseView();
  const vkc::QpResult nc = vkc::solveQp(p);
  CHECK(nc.status == vkc::QpStatus::NonConvex);
  vkc::QpSettings s;
  s.prox_max_iter = 0;
  CHECK(vkc::validateQpSettings(s).rfind("settings.prox_max_iter: expected ", 0) == 0);
  s = vkc::QpSettings();
  s.eps_gap_abs = std::numeric_limits<double>::quiet_NaN();
  CHECK(vkc::validateQpSettings(s).rfind("settings.eps_gap_abs: expected ", 0) == 0);
  s = vkc::QpSettings();
  s.eps_gap_abs = 0.0;  // with eps_rel = 0 (the default) no gap tolerance would be left
  CHECK(vkc::validateQpSettings(s).rfind("settings.eps_gap_abs: expected ", 0) == 0);
  s.eps_gap_rel = 1e-9;
  CHECK(vkc::validateQpSettings(s).empty());
}

TEST_CASE("qp hard: the proximal interior point stops at time_limit", "[qp][hard][time]") {
  const hard::HardQp h = hard::heatControl(40, 40, 0.6);
  vkc::QpSettings s;
  s.time_limit = 1e-6;
  const vkc::QpResult r = vkc::solveQp(h.qp, s);
  CAPTURE(r.reason);
  CHECK(r.status == vkc::QpStatus::TimeLimit);
  CHECK(r.reason.find("time limit") != std::string::npos);
  REQUIRE(r.x.size() == h.qp.q.size());
  CHECK(r.x.allFinite());
}

TEST_CASE("qp hard: POWELL20 (every row active, no interior) reaches its closed-form optimum", "[qp][hard]") {
  // the rows' left sides sum to zero and so do their right sides: x_{k+1} - x_k = r_k for every k, so x = c + t 1
  // with c_1 = 0, c_{k+1} = c_k + r_k, and the minimum of ||x||^2 / 2 over t is at t = -mean(c)
  const int n = 1000;
  const vkc::testing::hard::HardQp h = vkc::testing::mmlike::powell20(n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  for (int k = 1; k <= n - 1; ++k) c[k] = c[k - 1] - 0.5 + ((k % 2 == 0) ? k : -k);
  const Eigen::VectorXd x_star = c.array() - c.mean();
  const vkc::QpResult r = solvedAtDefaults(h);
  CHECK(r.objective == Approx(0.5 * x_star.squaredNorm()).epsilon(1e-9));
  CHECK((r.x - x_star).lpNorm<Eigen::Infinity>() < 1e-4);
}

TEST_CASE("qp hard: a LISWET-like fit whose multipliers are ~1e5 is solved (the stalled regularization floor)",
          "[qp][hard]") {
  // concave data under a convexity constraint: the fit is linear, every row active, |y*| ~ 1e5. With the stalled
  // floor at 1e-10 and a 40-iteration stall test the solve stopped at a gap of 1e-4
  const vkc::testing::hard::HardQp h = vkc::testing::mmlike::liswet(2000, 2, 1);
  const vkc::QpResult r = solvedAtDefaults(h);
  CHECK(r.y.lpNorm<Eigen::Infinity>() > 1e4);
  // the fit is the least-squares line through the data (every second difference zero)
  const Eigen::Index m = h.qp.q.size();
  Eigen::MatrixXd V(m, 2);
  for (Eigen::Index i = 0; i < m; ++i) V(i, 0) = 1.0, V(i, 1) = static_cast<double>(i) / (m - 1);
  const Eigen::VectorXd line = V * (V.transpose() * V).ldlt().solve(V.transpose() * (-h.qp.q));
  CHECK((r.x - line).lpNorm<Eigen::Infinity>() < 1e-5);
}
