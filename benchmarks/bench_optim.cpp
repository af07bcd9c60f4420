// Benchmark of the QP solver (ADMM and interior point) on QPs shaped like one SCO step of trajectory optimization:
// T waypoints x 10 DoF, banded velocity + acceleration costs, velocity-limit rows, linearized collision rows with
// slacks (2 contacts per interior waypoint), fixed start/goal and a trust-region box.
// "cold" = setup (equilibration, symbolic + numeric factorization) + solve from zero;
// "warm" = bounds shrunk as after a rejected trust-region step, same factorization, warm start from the
// solution with the larger box.
// sco_settings: 0 = ADMM at OSQP's defaults (eps 1e-3), 1 = ScoSettings::defaultQp() (interior point, the SCO's),
// 2 = defaultQp() with method = Admm (the SCO default before the interior point), 3 = QpSettings() (the default:
// proximal interior point, eps_abs 1e-6).
// BM_QpHardFamily: the generated hard families of tests/optim/qp_hard_problems.hpp at default settings per method,
// with the qpbenchmark verdict (tol 1e-6 here, the default eps_abs): success and false successes per family.
#include <benchmark/benchmark.h>

#include "../tests/optim/qp_hard_problems.hpp"
#include "vkc/optim/qp.hpp"
#include "vkc/optim/sco.hpp"

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr int kDof = 10;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct TrajQp {
  vkc::QpProblem problem;
  Eigen::VectorXd l_shrunk, u_shrunk;  // bounds after a trust-region shrink
};

// The QP in the step variables d (and slacks), as vkc::solveSco builds it.
TrajQp makeTrajQp(int T, double delta) {
  std::mt19937 rng(1234 + T);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  const int nx = T * kDof;
  const int contacts = 2 * (T - 2);
  const int nv = nx + contacts;
  // Current trajectory: straight line between two random configurations plus a wiggle.
  Eigen::VectorXd qa(kDof), qb(kDof), x0(nx);
  for (int j = 0; j < kDof; ++j) {
    qa[j] = ud(rng);
    qb[j] = ud(rng);
  }
  for (int t = 0; t < T; ++t) {
    const double s = static_cast<double>(t) / (T - 1);
    for (int j = 0; j < kDof; ++j) x0[t * kDof + j] = (1 - s) * qa[j] + s * qb[j] + 0.05 * std::sin(7.0 * s + j);
  }
  // Cost: w_v sum |x_{t+1} - x_t|^2 + w_a sum |x_{t+1} - 2 x_t + x_{t-1}|^2  (Hessian 2 (w_v Dv'Dv + w_a Da'Da)).
  std::vector<Eigen::Triplet<double>> dt;
  int row = 0;
  for (int t = 0; t + 1 < T; ++t)
    for (int j = 0; j < kDof; ++j, ++row) {
      dt.emplace_back(row, t * kDof + j, -1.0);
      dt.emplace_back(row, (t + 1) * kDof + j, 1.0);
    }
  Eigen::SparseMatrix<double> Dv(row, nv);
  Dv.setFromTriplets(dt.begin(), dt.end());
  dt.clear();
  row = 0;
  for (int t = 1; t + 1 < T; ++t)
    for (int j = 0; j < kDof; ++j, ++row) {
      dt.emplace_back(row, (t - 1) * kDof + j, 1.0);
      dt.emplace_back(row, t * kDof + j, -2.0);
      dt.emplace_back(row, (t + 1) * kDof + j, 1.0);
    }
  Eigen::SparseMatrix<double> Da(row, nv);
  Da.setFromTriplets(dt.begin(), dt.end());
  Eigen::SparseMatrix<double> P = 2.0 * Eigen::SparseMatrix<double>(Dv.transpose()) * Dv +
                                  2.0 * 0.5 * Eigen::SparseMatrix<double>(Da.transpose()) * Da;
  Eigen::VectorXd x0v = Eigen::VectorXd::Zero(nv);
  x0v.head(nx) = x0;
  Eigen::VectorXd q = P * x0v;
  for (int c = 0; c < contacts; ++c) q[nx + c] = 20.0;  // penalty coefficient of the collision slacks

  // Rows: box on d (nx), slacks >= 0, velocity limits, collision rows.
  std::vector<Eigen::Triplet<double>> at;
  std::vector<double> lo, hi;
  const double vmax = 0.2;
  for (int i = 0; i < nv; ++i) at.emplace_back(i, i, 1.0);
  row = nv;
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(nx, -2.9), ub = Eigen::VectorXd::Constant(nx, 2.9);
  for (int i = 0; i < nx; ++i) {
    const int t = i / kDof;
    const bool fixed = (t == 0 || t == T - 1);
    lo.push_back(fixed ? 0.0 : std::max(lb[i] - x0[i], -delta));
    hi.push_back(fixed ? 0.0 : std::min(ub[i] - x0[i], delta));
  }
  for (int c = 0; c < contacts; ++c) {
    lo.push_back(0.0);
    hi.push_back(kInf);
  }
  for (int t = 0; t + 1 < T; ++t)
    for (int j = 0; j < kDof; ++j, ++row) {
      at.emplace_back(row, t * kDof + j, -1.0);
      at.emplace_back(row, (t + 1) * kDof + j, 1.0);
      const double v = x0[(t + 1) * kDof + j] - x0[t * kDof + j];
      lo.push_back(-vmax - v);
      hi.push_back(vmax - v);
    }
  for (int c = 0; c < contacts; ++c, ++row) {
    const int t = 1 + c / 2;
    // n' J(q_t): dense over the 10 DoF of waypoint t (the first joints move the links more).
    for (int j = 0; j < kDof; ++j) at.emplace_back(row, t * kDof + j, nd(rng) * (1.0 - 0.07 * j));
    at.emplace_back(row, nx + c, -1.0);
    const double value = 0.05 * ud(rng);  // safety margin - distance at x0: about half of the rows are violated
    lo.push_back(-kInf);
    hi.push_back(-value);
  }
  TrajQp out;
  out.problem.P = P;
  out.problem.q = q;
  out.problem.A.resize(row, nv);
  out.problem.A.setFromTriplets(at.begin(), at.end());
  out.problem.l = Eigen::Map<Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
  out.problem.u = Eigen::Map<Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
  out.l_shrunk = out.problem.l;
  out.u_shrunk = out.problem.u;
  for (int i = 0; i < nx; ++i) {  // trust-region shrink by 0.5
    out.l_shrunk[i] = std::max(out.problem.l[i], -0.5 * delta);
    out.u_shrunk[i] = std::min(out.problem.u[i], 0.5 * delta);
  }
  return out;
}

vkc::QpSettings settingsFor(int which) {
  if (which == 0) {  // OSQP defaults: ADMM, eps 1e-3, no polishing
    vkc::QpSettings s;
    s.method = vkc::QpMethod::Admm;
    s.eps_abs = s.eps_rel = 1e-3;
    return s;
  }
  if (which == 3) return vkc::QpSettings();
  vkc::QpSettings s = vkc::ScoSettings::defaultQp();  // what solveSco uses
  if (which == 2) s.method = vkc::QpMethod::Admm;
  if (const char* e = std::getenv("QP_EPS_ABS")) s.eps_abs = std::atof(e);
  if (const char* e = std::getenv("QP_EPS_REL")) s.eps_rel = std::atof(e);
  if (const char* e = std::getenv("QP_POLISH")) s.polish = std::atoi(e) != 0;
  return s;
}

void BM_QpCold(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0));
  const TrajQp qp = makeTrajQp(T, 0.1);
  const vkc::QpSettings s = settingsFor(static_cast<int>(state.range(1)));
  int iters = 0, solved = 0, polished = 0;
  for (auto _ : state) {
    vkc::QpSolver solver;
    solver.setup(qp.problem, s);
    const vkc::QpResult r = solver.solve();
    benchmark::DoNotOptimize(r.x.data());
    iters = r.iterations;
    solved = r.status == vkc::QpStatus::Solved;
    polished = r.polished;
  }
  state.counters["iter"] = iters;
  state.counters["solved"] = solved;
  state.counters["polished"] = polished;
  state.counters["vars"] = static_cast<double>(qp.problem.q.size());
  state.counters["rows"] = static_cast<double>(qp.problem.A.rows());
}

void BM_QpWarm(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0));
  const TrajQp qp = makeTrajQp(T, 0.1);
  const vkc::QpSettings s = settingsFor(static_cast<int>(state.range(1)));
  vkc::QpSolver solver;
  solver.setup(qp.problem, s);
  const vkc::QpResult big = solver.solve();
  int iters = 0, solved = 0, polished = 0;
  for (auto _ : state) {
    state.PauseTiming();
    solver.updateBounds(qp.problem.l, qp.problem.u);
    solver.warmStart(big.x, big.y);
    state.ResumeTiming();
    solver.updateBounds(qp.l_shrunk, qp.u_shrunk);
    const vkc::QpResult r = solver.solve();
    benchmark::DoNotOptimize(r.x.data());
    iters = r.iterations;
    solved = r.status == vkc::QpStatus::Solved;
    polished = r.polished;
  }
  state.counters["iter"] = iters;
  state.counters["solved"] = solved;
  state.counters["polished"] = polished;
  state.counters["symbolic"] = solver.symbolicAnalyses();
}

void trajArgs(benchmark::internal::Benchmark* b) {
  for (int which : {0, 1, 2, 3})
    for (int T : {10, 20, 30, 50, 100}) b->Args({T, which});
  b->ArgNames({"T", "sco_settings"})->Unit(benchmark::kMillisecond);
}

// Whole SCO solve of the tutorial-03 problem: a 2-D point moving from (0, 0) to (1, 0) around a disk, T waypoints,
// velocity cost + clearance constraint (rows only for nearby waypoints).
void BM_ScoPointRobot(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0)), n = 2 * T;
  const Eigen::Vector2d center(0.5, 0.04);
  const double radius = 0.2, safety = 0.03, buffer = 0.05;
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -kInf), ub = Eigen::VectorXd::Constant(n, kInf);
  lb.head<2>() = ub.head<2>() = Eigen::Vector2d(0, 0);
  lb.tail<2>() = ub.tail<2>() = Eigen::Vector2d(1, 0);
  std::vector<Eigen::Triplet<double>> h;
  for (int t = 0; t + 1 < T; ++t)
    for (int k = 0; k < 2; ++k) {
      const int a = 2 * t + k, b = 2 * (t + 1) + k;
      h.emplace_back(a, a, 2.0);
      h.emplace_back(b, b, 2.0);
      h.emplace_back(a, b, -2.0);
      h.emplace_back(b, a, -2.0);
    }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(h.begin(), h.end());
  vkc::ScoProblem problem;
  problem.setVariables(n, lb, ub);
  problem.addQuadraticCost(H, Eigen::VectorXd::Zero(n));
  auto rows = [=](const Eigen::VectorXd& x) {
    std::vector<double> v;
    std::vector<Eigen::Triplet<double>> jac;
    for (int t = 0; t < T; ++t) {
      const Eigen::Vector2d d = x.segment<2>(2 * t) - center;
      const double dist = d.norm() - radius;
      if (dist > safety + buffer) continue;
      const Eigen::Vector2d nrm = d / std::max(d.norm(), 1e-12);
      jac.emplace_back(static_cast<int>(v.size()), 2 * t, -nrm.x());
      jac.emplace_back(static_cast<int>(v.size()), 2 * t + 1, -nrm.y());
      v.push_back(safety - dist);
    }
    return vkc::ScoLinearization::fromTriplets(
        Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())), jac, n);
  };
  vkc::ScoConstraintTerm c;
  c.name = "clearance";
  c.linearize = rows;
  c.evaluate = [rows](const Eigen::VectorXd& x) { return rows(x).values; };
  problem.addConstraint(c);
  Eigen::VectorXd x0(n);
  for (int t = 0; t < T; ++t) x0.segment<2>(2 * t) = Eigen::Vector2d(t / (T - 1.0), 0.0);
  vkc::ScoResult r;
  for (auto _ : state) {
    r = vkc::solveSco(problem, x0);
    benchmark::DoNotOptimize(r.x.data());
  }
  state.counters["converged"] = r.status == vkc::ScoStatus::Converged;
  state.counters["qp_solves"] = r.qp_solves;
  state.counters["qp_share"] = r.qp_time / r.total_time;
}

// One generated family (range 0: index in familyNames()) with one method (range 1: 0 prox, 1 ipm, 2 admm), default
// settings otherwise; every problem once per benchmark iteration.
std::vector<std::string> familyNames() {
  std::vector<std::string> names;
  for (const auto& h : vkc::testing::hard::hardSet(true))
    if (std::find(names.begin(), names.end(), h.family) == names.end()) names.push_back(h.family);
  return names;
}

void BM_QpHardFamily(benchmark::State& state) {
  namespace hard = vkc::testing::hard;
  const std::string family = familyNames()[static_cast<std::size_t>(state.range(0))];
  std::vector<hard::HardQp> set;
  for (auto& h : hard::hardSet(true))
    if (h.family == family) set.push_back(std::move(h));
  vkc::QpSettings s;
  const vkc::QpMethod methods[] = {vkc::QpMethod::ProximalInteriorPoint, vkc::QpMethod::InteriorPoint,
                                   vkc::QpMethod::Admm};
  s.method = methods[state.range(1)];
  int success = 0, false_success = 0;
  for (auto _ : state) {
    success = false_success = 0;
    for (const auto& h : set) {
      const vkc::QpResult r = vkc::solveQp(h.qp, s);
      benchmark::DoNotOptimize(r.x.data());
      bool ok = false;
      if (h.known == hard::Known::Optimum) {
        const hard::Check c = hard::check(h.qp, r.x, r.y);
        const bool checked = c.prim <= 1.01e-6 && c.dual <= 1.01e-6 && c.gap <= 1.01e-6;
        ok = r.status == vkc::QpStatus::Solved && checked;
        false_success += r.status == vkc::QpStatus::Solved && !checked;
      } else if (h.known == hard::Known::PrimalInfeasible) {
        ok = r.status == vkc::QpStatus::PrimalInfeasible && hard::provesPrimalInfeasible(h.qp, r.y, r);
        false_success += r.status == vkc::QpStatus::Solved;
      } else {
        ok = r.status == vkc::QpStatus::DualInfeasible && hard::provesDualInfeasible(h.qp, r.x);
        false_success += r.status == vkc::QpStatus::Solved;
      }
      success += ok;
    }
  }
  state.SetLabel(family + " / " + vkc::toString(s.method));
  state.counters["problems"] = static_cast<double>(set.size());
  state.counters["success"] = success;
  state.counters["false_success"] = false_success;
}

void hardArgs(benchmark::internal::Benchmark* b) {
  const int families = static_cast<int>(familyNames().size());
  for (int m = 0; m < 3; ++m)
    for (int f = 0; f < families; ++f) b->Args({f, m});
  b->ArgNames({"family", "method"})->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_QpCold)->Apply(trajArgs);
BENCHMARK(BM_QpWarm)->Apply(trajArgs);
BENCHMARK(BM_QpHardFamily)->Apply(hardArgs);
BENCHMARK(BM_ScoPointRobot)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
