// Bad input to the QP and SCO solvers (issue #16, D10): non-convex or non-symmetric P, invalid settings (every
// field by name), and the wall-time limits of QpSettings::time_limit / ScoSettings::max_time.
#include <catch2/catch.hpp>

#include "qp_test_helpers.hpp"
#include "vkc/optim/qp.hpp"
#include "vkc/optim/sco.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using vkc::testing::kInf;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

vkc::QpSettings method(vkc::QpMethod m) {
  vkc::QpSettings s;
  s.method = m;
  return s;
}

// The reproducer of the issue: 2 variables, x1 + x2 = 1, 0 <= x <= 0.7.
vkc::QpProblem twoVarQp(const Eigen::Matrix2d& P) {
  Eigen::MatrixXd A(3, 2);
  A << 1, 1, 1, 0, 0, 1;
  return vkc::QpProblem{P.sparseView(), Eigen::Vector2d(1, 1), A.sparseView(), Eigen::Vector3d(1, 0, 0),
                        Eigen::Vector3d(1, 0.7, 0.7)};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A chain-structured QP with n variables: banded P (second differences), box rows and n - 1 coupling rows.
vkc::QpProblem chainQp(int n) {
  std::vector<Eigen::Triplet<double>> tp, ta;
  for (int i = 0; i < n; ++i) {
    tp.emplace_back(i, i, 6.0);
    if (i + 1 < n) tp.emplace_back(i, i + 1, -4.0), tp.emplace_back(i + 1, i, -4.0);
    if (i + 2 < n) tp.emplace_back(i, i + 2, 1.0), tp.emplace_back(i + 2, i, 1.0);
    ta.emplace_back(i, i, 1.0);
  }
  for (int i = 0; i + 1 < n; ++i) ta.emplace_back(n + i, i, 1.0), ta.emplace_back(n + i, i + 1, 1.0);
  vkc::QpProblem p;
  p.P.resize(n, n);
  p.P.setFromTriplets(tp.begin(), tp.end());
  p.P.diagonal().array() += 1e-3;
  p.q = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  p.A.resize(2 * n - 1, n);
  p.A.setFromTriplets(ta.begin(), ta.end());
  p.l = Eigen::VectorXd::Constant(2 * n - 1, -0.5);
  p.u = Eigen::VectorXd::Constant(2 * n - 1, 0.5);
  return p;
}

}  // namespace

TEST_CASE("qp bad input: indefinite diagonal P is NonConvex with both methods, naming the entry", "[qp][bad]") {
  Eigen::Matrix2d P;
  P << 1, 0, 0, -1;
  for (const vkc::QpMethod m : {vkc::QpMethod::Admm, vkc::QpMethod::InteriorPoint}) {
    const vkc::QpResult r = vkc::solveQp(twoVarQp(P), method(m));
    CAPTURE(static_cast<int>(m), r.reason);
    CHECK(r.status == vkc::QpStatus::NonConvex);
    CHECK(contains(r.reason, "P(1,1) = -1"));
    CHECK(contains(r.reason, "not positive semidefinite"));
  }
}

TEST_CASE("qp bad input: indefiniteness hidden off the diagonal is NonConvex, naming the pivot", "[qp][bad]") {
  Eigen::Matrix2d P1, P2;
  P1 << 1, 2, 2, 1;  // eigenvalues 3 and -1, positive diagonal
  P2 << 0, 1, 1, 0;  // zero diagonal, eigenvalues +-1
  for (const Eigen::Matrix2d& P : {P1, P2})
    for (const vkc::QpMethod m : {vkc::QpMethod::Admm, vkc::QpMethod::InteriorPoint}) {
      const vkc::QpResult r = vkc::solveQp(twoVarQp(P), method(m));
      CAPTURE(P, static_cast<int>(m), r.reason);
      CHECK(r.status == vkc::QpStatus::NonConvex);
      CHECK(contains(r.reason, "P is not positive semidefinite: pivot"));
      CHECK(contains(r.reason, "(variable "));
    }
  // The upper triangle alone describes the same matrix.
  Eigen::Matrix2d U;
  U << 1, 2, 0, 1;
  CHECK(vkc::solveQp(twoVarQp(U)).status == vkc::QpStatus::NonConvex);
}

TEST_CASE("qp bad input: a larger indefinite P names the variable of the failing pivot", "[qp][bad]") {
  // P = M'M + I with the coupling of variables 3 and 7 raised until their 2x2 minor is negative: every diagonal
  // entry stays positive, so only the factorization can find it.
  std::mt19937 rng(11);
  const Eigen::MatrixXd M = vkc::testing::randomMatrix(rng, 6, 10);
  Eigen::MatrixXd P = M.transpose() * M + Eigen::MatrixXd::Identity(10, 10);
  P(3, 7) = P(7, 3) = 1.5 * std::sqrt(P(3, 3) * P(7, 7));
  REQUIRE((P.diagonal().array() > 0).all());
  vkc::QpProblem p;
  p.P = P.sparseView();
  p.q = Eigen::VectorXd::Zero(10);
  p.A = Eigen::MatrixXd::Identity(10, 10).sparseView();
  p.l = -Eigen::VectorXd::Ones(10);
  p.u = Eigen::VectorXd::Ones(10);
  const vkc::QpResult r = vkc::solveQp(p);
  CAPTURE(r.reason);
  CHECK(r.status == vkc::QpStatus::NonConvex);
  CHECK(contains(r.reason, "P is not positive semidefinite: pivot"));
  CHECK((contains(r.reason, "(variable 3,") || contains(r.reason, "(variable 7,")));
}

TEST_CASE("qp bad input: PSD but singular or zero P still solves to the known optimum", "[qp][bad]") {
  // min 0.5 x'Px + q'x, x1 + x2 = 1, 0 <= x <= 0.7 with q = (1, 1): on the line the cost is 1 + P-part.
  Eigen::Matrix2d rank1, zero, id;
  rank1 << 1, 2, 2, 4;  // (x1 + 2 x2)^2 / 2: minimal at x2 as small as allowed: x = (0.7, 0.3)
  zero.setZero();       // an LP: every point of the segment is optimal, objective 1
  id.setIdentity();     // x = (0.5, 0.5), objective 1.25
  for (const vkc::QpMethod m : {vkc::QpMethod::Admm, vkc::QpMethod::InteriorPoint}) {
    vkc::QpSettings s = method(m);
    s.eps_abs = s.eps_rel = 1e-7;
    s.max_iter = 20000;
    s.polish = true;
    const vkc::QpResult a = vkc::solveQp(twoVarQp(rank1), s);
    CAPTURE(static_cast<int>(m), a.reason);
    REQUIRE(a.status == vkc::QpStatus::Solved);
    CHECK(a.x[0] == Approx(0.7).margin(1e-4));
    CHECK(a.x[1] == Approx(0.3).margin(1e-4));
    CHECK(a.objective == Approx(0.5 * 1.3 * 1.3 + 1.0).margin(1e-4));
    const vkc::QpResult b = vkc::solveQp(twoVarQp(zero), s);
    REQUIRE(b.status == vkc::QpStatus::Solved);
    CHECK(b.objective == Approx(1.0).margin(1e-4));
    const vkc::QpResult c = vkc::solveQp(twoVarQp(id), s);
    REQUIRE(c.status == vkc::QpStatus::Solved);
    CHECK(c.x[0] == Approx(0.5).margin(1e-4));
    CHECK(c.objective == Approx(1.25).margin(1e-4));
  }
  // A rank-deficient M'M of size 40 (rounding errors make it slightly indefinite in floating point).
  std::mt19937 rng(5);
  const Eigen::MatrixXd M = vkc::testing::randomMatrix(rng, 10, 40);
  vkc::QpProblem p;
  p.P = (M.transpose() * M).sparseView();
  p.q = vkc::testing::randomVector(rng, 40);
  p.A = Eigen::MatrixXd::Identity(40, 40).sparseView();
  p.l = -Eigen::VectorXd::Ones(40);
  p.u = Eigen::VectorXd::Ones(40);
  for (const vkc::QpMethod m : {vkc::QpMethod::Admm, vkc::QpMethod::InteriorPoint}) {
    const vkc::QpResult r = vkc::solveQp(p, method(m));
    CAPTURE(r.reason);
    CHECK((r.status == vkc::QpStatus::Solved || r.status == vkc::QpStatus::SolvedInaccurate));
  }
}

TEST_CASE("qp bad input: updateMatrices re-tests P", "[qp][bad]") {
  Eigen::Matrix2d good, bad;
  good << 2, 1, 1, 2;
  bad << 1, 2, 2, 1;
  vkc::QpProblem p = twoVarQp(good);
  vkc::QpSolver solver;
  REQUIRE(solver.setup(p));
  REQUIRE(solver.solve().status == vkc::QpStatus::Solved);
  REQUIRE(solver.updateMatrices(bad.sparseView(), p.A));
  const vkc::QpResult r = solver.solve();
  CHECK(r.status == vkc::QpStatus::NonConvex);
  CHECK(contains(r.reason, "not positive semidefinite"));
  REQUIRE(solver.updateMatrices(good.sparseView(), p.A));
  const vkc::QpResult back = solver.solve();
  CHECK(back.status == vkc::QpStatus::Solved);
  // x1 + x2 = 1, P = [[2,1],[1,2]], q = (1,1): symmetric optimum (0.5, 0.5).
  CHECK(back.x[0] == Approx(0.5).margin(1e-2));
}

TEST_CASE("qp bad input: a non-symmetric P is InvalidInput naming the entries", "[qp][bad]") {
  Eigen::Matrix2d P;
  P << 2, 1, 0.5, 2;
  for (const vkc::QpMethod m : {vkc::QpMethod::Admm, vkc::QpMethod::InteriorPoint}) {
    const vkc::QpResult r = vkc::solveQp(twoVarQp(P), method(m));
    CAPTURE(r.reason);
    CHECK(r.status == vkc::QpStatus::InvalidInput);
    CHECK(contains(r.reason, "P: expected a symmetric matrix"));
    CHECK(contains(r.reason, "P(0,1) = 1"));
    CHECK(contains(r.reason, "P(1,0) = 0.5"));
  }
}

TEST_CASE("qp bad input: an invalid QpMethod is InvalidInput naming the value", "[qp][bad]") {
  vkc::QpSettings s;
  s.method = static_cast<vkc::QpMethod>(7);
  const vkc::QpResult r = vkc::solveQp(twoVarQp(Eigen::Matrix2d::Identity()), s);
  CHECK(r.status == vkc::QpStatus::InvalidInput);
  CHECK(contains(r.reason, "settings.method"));
  CHECK(contains(r.reason, "got 7"));
  CHECK(vkc::validateQpSettings(s) == r.reason);
}

TEST_CASE("qp bad input: every QpSettings field is validated by name", "[qp][bad]") {
  using Mut = std::function<void(vkc::QpSettings&)>;
  const std::vector<std::pair<std::string, Mut>> cases = {
      {"rho", [](vkc::QpSettings& s) { s.rho = 0.0; }},
      {"rho", [](vkc::QpSettings& s) { s.rho = kInf; }},
      {"sigma", [](vkc::QpSettings& s) { s.sigma = -1.0; }},
      {"alpha", [](vkc::QpSettings& s) { s.alpha = 2.0; }},
      {"alpha", [](vkc::QpSettings& s) { s.alpha = kNaN; }},
      {"eps_abs", [](vkc::QpSettings& s) { s.eps_abs = -1e-3; }},
      {"eps_abs", [](vkc::QpSettings& s) { s.eps_abs = kInf; }},
      {"eps_rel", [](vkc::QpSettings& s) { s.eps_rel = kNaN; }},
      {"eps_abs", [](vkc::QpSettings& s) { s.eps_abs = s.eps_rel = 0.0; }},
      {"eps_prim_inf", [](vkc::QpSettings& s) { s.eps_prim_inf = 0.0; }},
      {"eps_dual_inf", [](vkc::QpSettings& s) { s.eps_dual_inf = kInf; }},
      {"max_iter", [](vkc::QpSettings& s) { s.max_iter = 0; }},
      {"check_termination", [](vkc::QpSettings& s) { s.check_termination = 0; }},
      {"adaptive_rho_interval", [](vkc::QpSettings& s) { s.adaptive_rho_interval = -3; }},
      {"adaptive_rho_tolerance", [](vkc::QpSettings& s) { s.adaptive_rho_tolerance = 0.5; }},
      {"rho_min", [](vkc::QpSettings& s) { s.rho_min = 0.0; }},
      {"rho_min", [](vkc::QpSettings& s) { s.rho_min = 10.0, s.rho_max = 1.0; }},
      {"rho_eq_factor", [](vkc::QpSettings& s) { s.rho_eq_factor = 0.1; }},
      {"scaling_iterations", [](vkc::QpSettings& s) { s.scaling_iterations = -1; }},
      {"polish_delta", [](vkc::QpSettings& s) { s.polish_delta = 0.0; }},
      {"polish_refine_iter", [](vkc::QpSettings& s) { s.polish_refine_iter = -1; }},
      {"polish_passes", [](vkc::QpSettings& s) { s.polish_passes = 0; }},
      {"inaccurate_factor", [](vkc::QpSettings& s) { s.inaccurate_factor = 0.9; }},
      {"method", [](vkc::QpSettings& s) { s.method = static_cast<vkc::QpMethod>(-1); }},
      {"ipm_max_iter", [](vkc::QpSettings& s) { s.ipm_max_iter = 0; }},
      {"ipm_gap_tolerance", [](vkc::QpSettings& s) { s.ipm_gap_tolerance = kNaN; }},
      {"time_limit", [](vkc::QpSettings& s) { s.time_limit = 0.0; }},
      {"time_limit", [](vkc::QpSettings& s) { s.time_limit = kNaN; }},
  };
  CHECK(vkc::validateQpSettings(vkc::QpSettings()).empty());
  CHECK(vkc::validateQpSettings(vkc::ScoSettings::defaultQp()).empty());
  const vkc::QpProblem p = twoVarQp(Eigen::Matrix2d::Identity());
  for (const auto& [field, mutate] : cases) {
    vkc::QpSettings s;
    mutate(s);
    const std::string why = vkc::validateQpSettings(s);
    CAPTURE(field, why);
    CHECK(why.rfind("settings." + field + ": expected ", 0) == 0);
    CHECK(vkc::validateQpSettings(s, "options.qp.").rfind("options.qp." + field + ": ", 0) == 0);
    const vkc::QpResult r = vkc::solveQp(p, s);
    CHECK(r.status == vkc::QpStatus::InvalidInput);
    CHECK(r.reason == why);
  }
}

TEST_CASE("sco bad input: every ScoSettings field is validated by name, QP settings included", "[sco][bad]") {
  using Mut = std::function<void(vkc::ScoSettings&)>;
  const std::vector<std::pair<std::string, Mut>> cases = {
      {"improve_ratio_threshold", [](vkc::ScoSettings& s) { s.improve_ratio_threshold = 1.0; }},
      {"min_trust_box_size", [](vkc::ScoSettings& s) { s.min_trust_box_size = 0.0; }},
      {"initial_trust_box_size", [](vkc::ScoSettings& s) { s.initial_trust_box_size = kNaN; }},
      {"max_trust_box_size", [](vkc::ScoSettings& s) { s.max_trust_box_size = kInf; }},
      {"trust_shrink_ratio", [](vkc::ScoSettings& s) { s.trust_shrink_ratio = 1.0; }},
      {"trust_expand_ratio", [](vkc::ScoSettings& s) { s.trust_expand_ratio = 0.5; }},
      {"min_approx_improve", [](vkc::ScoSettings& s) { s.min_approx_improve = -1.0; }},
      {"min_approx_improve_frac", [](vkc::ScoSettings& s) { s.min_approx_improve_frac = kNaN; }},
      {"max_iter", [](vkc::ScoSettings& s) { s.max_iter = 0; }},
      {"cnt_tolerance", [](vkc::ScoSettings& s) { s.cnt_tolerance = kInf; }},
      {"max_merit_coeff_increases", [](vkc::ScoSettings& s) { s.max_merit_coeff_increases = 0; }},
      {"merit_coeff_increase_ratio", [](vkc::ScoSettings& s) { s.merit_coeff_increase_ratio = 1.0; }},
      {"max_qp_failures", [](vkc::ScoSettings& s) { s.max_qp_failures = 0; }},
      {"feasible_improve_frac", [](vkc::ScoSettings& s) { s.feasible_improve_frac = 1.0; }},
      {"max_time", [](vkc::ScoSettings& s) { s.max_time = 0.0; }},
      {"qp.rho", [](vkc::ScoSettings& s) { s.qp.rho = -1.0; }},
      {"qp.method", [](vkc::ScoSettings& s) { s.qp.method = static_cast<vkc::QpMethod>(5); }},
      {"qp.time_limit", [](vkc::ScoSettings& s) { s.qp.time_limit = -1.0; }},
  };
  CHECK(vkc::validateScoSettings(vkc::ScoSettings()).empty());
  vkc::ScoProblem prob;
  prob.setVariables(2, Eigen::Vector2d::Constant(-kInf), Eigen::Vector2d::Constant(kInf));
  prob.addQuadraticCost(SpMat(Eigen::MatrixXd::Identity(2, 2).sparseView()), Eigen::Vector2d(-1.0, 1.0));
  REQUIRE(vkc::solveSco(prob, Eigen::Vector2d::Zero()).status == vkc::ScoStatus::Converged);
  for (const auto& [field, mutate] : cases) {
    vkc::ScoSettings s;
    mutate(s);
    const std::string why = vkc::validateScoSettings(s);
    CAPTURE(field, why);
    CHECK(why.rfind("settings." + field + ": expected ", 0) == 0);
    CHECK(vkc::validateScoSettings(s, "options.sco.").rfind("options.sco." + field + ": ", 0) == 0);
    const vkc::ScoResult r = vkc::solveSco(prob, Eigen::Vector2d::Zero(), s);
    CHECK(r.status == vkc::ScoStatus::InvalidInput);
    CHECK(r.reason == why);
  }
}

TEST_CASE("qp time limit: ADMM stops at time_limit with the TimeLimit status", "[qp][bad][time]") {
  // 10^8 ADMM iterations without a termination check would take minutes.
  const vkc::QpProblem p = chainQp(400);
  vkc::QpSettings s;
  s.method = vkc::QpMethod::Admm;
  s.max_iter = 100000000;
  s.check_termination = 100000000;
  s.adaptive_rho = false;
  s.time_limit = 0.05;
  const vkc::QpResult r = vkc::solveQp(p, s);
  CAPTURE(r.reason, r.solve_time, r.iterations);
  CHECK(r.status == vkc::QpStatus::TimeLimit);
  CHECK(std::string(vkc::toString(r.status)) == "TimeLimit");
  CHECK(contains(r.reason, "time limit 0.05 s reached after"));
  CHECK(r.solve_time >= 0.05);
  CHECK(r.solve_time < 0.5);
  CHECK(r.iterations > 0);
  CHECK(r.iterations < s.max_iter);
  REQUIRE(r.x.size() == 400);
  CHECK(r.x.allFinite());
}

TEST_CASE("qp time limit: the interior point stops at time_limit; a loose limit changes nothing", "[qp][bad][time]") {
  const vkc::QpProblem p = chainQp(300);
  vkc::QpSettings s = vkc::ScoSettings::defaultQp();
  const vkc::QpResult free_run = vkc::solveQp(p, s);
  REQUIRE(free_run.status == vkc::QpStatus::Solved);
  REQUIRE(free_run.iterations > 1);
  s.time_limit = 1e-7;  // below the time of one iteration
  const vkc::QpResult r = vkc::solveQp(p, s);
  CAPTURE(r.reason);
  CHECK(r.status == vkc::QpStatus::TimeLimit);
  CHECK(contains(r.reason, "interior-point iterations"));
  CHECK(r.iterations == 0);
  CHECK(r.x.size() == 300);
  s.time_limit = 100.0;
  const vkc::QpResult loose = vkc::solveQp(p, s);
  REQUIRE(loose.status == vkc::QpStatus::Solved);
  CHECK(loose.iterations == free_run.iterations);
  CHECK(loose.x == free_run.x);  // bit-identical
  // ADMM too.
  vkc::QpSettings a;
  const vkc::QpResult a0 = vkc::solveQp(p, a);
  a.time_limit = 100.0;
  const vkc::QpResult a1 = vkc::solveQp(p, a);
  REQUIRE(a0.status == vkc::QpStatus::Solved);
  CHECK(a1.iterations == a0.iterations);
  CHECK(a1.x == a0.x);
}

TEST_CASE("qp time limit: setTimeLimit refuses non-positive values", "[qp][bad][time]") {
  vkc::QpSolver solver;
  REQUIRE(solver.setup(chainQp(20)));
  CHECK_FALSE(solver.setTimeLimit(0.0));
  CHECK_FALSE(solver.setTimeLimit(kNaN));
  CHECK_FALSE(solver.setTimeLimit(-1.0));
  CHECK(solver.setTimeLimit(kInf));
  CHECK(solver.solve().status == vkc::QpStatus::Solved);
}

TEST_CASE("sco time limit: a QP that would run for minutes cannot overrun max_time", "[sco][bad][time]") {
  // Hinge constraint terms make QP rows; ADMM without termination checks runs until its time limit.
  const int n = 200;
  vkc::ScoProblem prob;
  prob.setVariables(n, Eigen::VectorXd::Constant(n, -10.0), Eigen::VectorXd::Constant(n, 10.0));
  const vkc::QpProblem chain = chainQp(n);
  prob.addQuadraticCost(chain.P, chain.q);
  vkc::ScoConstraintTerm c;
  c.name = "sum >= 1";
  c.kind = vkc::ScoConstraintKind::Inequality;
  c.linearize = [](const Eigen::VectorXd& x) {
    vkc::ScoLinearization L;
    L.values = Eigen::VectorXd::Constant(1, 1.0 - x.sum());
    L.jacobian = Eigen::MatrixXd::Constant(1, x.size(), -1.0).sparseView();
    return L;
  };
  prob.addConstraint(c);
  vkc::ScoSettings s;
  s.qp.method = vkc::QpMethod::Admm;
  s.qp.max_iter = 100000000;
  s.qp.check_termination = 100000000;
  s.qp.adaptive_rho = false;
  s.max_time = 0.1;
  const vkc::ScoResult r = vkc::solveSco(prob, Eigen::VectorXd::Zero(n), s);
  CAPTURE(r.reason, r.total_time);
  CHECK(r.status == vkc::ScoStatus::TimeLimit);
  CHECK(contains(r.reason, "during a QP solve"));
  CHECK(r.total_time < 1.0);
  REQUIRE_FALSE(r.history.empty());
  CHECK(r.history.back().qp_status == vkc::QpStatus::TimeLimit);
}

TEST_CASE("qp bad input: the PSD verdicts cached per thread stay each matrix's own when matrices alternate", "[qp][bad]") {
  // Six matrices, more than the per-thread cache holds, in turn three times: hits (the first four again right after)
  // and replaced slots must both give each matrix its own verdict.
  const std::vector<std::pair<double, bool>> couplings = {{0.5, true},  {2.0, false}, {0.9, true},
                                                          {1.5, false}, {0.3, true},  {3.0, false}};
  for (int round = 0; round < 3; ++round)
    for (const auto& [a, psd] : couplings) {
      Eigen::Matrix2d P;
      P << 1, a, a, 1;
      const vkc::QpResult r = vkc::solveQp(twoVarQp(P), method(vkc::QpMethod::InteriorPoint));
      CAPTURE(round, a, r.reason);
      CHECK((r.status == vkc::QpStatus::NonConvex) == !psd);
      if (psd) CHECK(r.status == vkc::QpStatus::Solved);
    }
}
