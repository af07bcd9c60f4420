/// @file
/// @brief Generated families of hard convex QPs with known optima or known certificates (the kinds of the
/// Maros-Meszaros set): degenerate LPs with dependent equality rows, equality-only QPs, rank-deficient P, huge
/// bounds and free variables, data scaled over 12 orders of magnitude, a PDE boundary-control QP, feasible
/// problems that look infeasible, and primal / dual infeasible ones. Shared by tests/optim, benchmarks/bench_optim
/// and tools/vkc_qp_bench; nothing here depends on Catch2.
///
/// A known optimum is built from its KKT conditions: pick x*, a multiplier y* for every row (positive on rows made
/// upper-active, negative on lower-active ones, zero elsewhere, zero on some active rows too: degenerate), set the
/// bounds so that x* is feasible with those rows active and q = -(P x* + A' y*). Then (x*, y*) is optimal and the
/// optimal value f* = x*'P x*/2 + q'x* is known; the optimal x need not be unique (rank-deficient P, LPs), f* is.
#pragma once

#include "vkc/optim/qp.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace vkc::testing::hard {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// What a generated problem is known to be.
enum class Known { Optimum, PrimalInfeasible, DualInfeasible };

/// A generated problem and what is known about it.
struct HardQp {
  std::string family;   ///< family name (benchmark rows).
  std::string name;     ///< problem name.
  QpProblem qp;         ///< the data.
  Known known = Known::Optimum;
  double f_star = 0.0;  ///< the optimal value (Known::Optimum).
};

/// Independent (test-side) residuals of (x, y) on the problem: the qpbenchmark rules.
struct Check {
  double prim = kInf, dual = kInf, gap = kInf, objective = kInf;
};

/// Residuals, gap and objective of (x, y) recomputed from the data (y projected: wrong-signed entries on infinite
/// bounds count as zero).
inline Check check(const QpProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y_in) {
  Check c;
  if (x.size() != p.q.size() || y_in.size() != p.A.rows()) return c;
  const Eigen::SparseMatrix<double> Pu = p.P.triangularView<Eigen::Upper>();
  const Eigen::VectorXd Px = Pu.selfadjointView<Eigen::Upper>() * x;
  const Eigen::VectorXd Ax = p.A * x;
  Eigen::VectorXd y = y_in;
  double support = 0.0, prim = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const bool lo_inf = p.l[i] <= -1e20, hi_inf = p.u[i] >= 1e20;
    if (y[i] > 0 && hi_inf) y[i] = 0;
    if (y[i] < 0 && lo_inf) y[i] = 0;
    if (y[i] > 0) support += p.u[i] * y[i];
    if (y[i] < 0) support += p.l[i] * y[i];
    const double lo = lo_inf ? -kInf : p.l[i], hi = hi_inf ? kInf : p.u[i];
    prim = std::max(prim, std::abs(Ax[i] - std::min(std::max(Ax[i], lo), hi)));
  }
  c.prim = prim;
  c.dual = (Px + p.q + p.A.transpose() * y).lpNorm<Eigen::Infinity>();
  c.gap = std::abs(x.dot(Px) + p.q.dot(x) + support);
  c.objective = 0.5 * x.dot(Px) + p.q.dot(x);
  return c;
}

/// True when y proves primal infeasibility within the radius that the solver claims (QpStatus::PrimalInfeasible:
/// no feasible x with ||x||_inf <= R, R = 1e3 max(1, ||x_k||) for the interior points, 10 max(1, ||x_k||) for ADMM,
/// x_k the iterate returned in QpResult::x): support u'y+ + l'y- < 0, no multiplier on an infinite side, and
/// ||A'y||_1 R < |support|, checked on the data.
inline bool provesPrimalInfeasible(const QpProblem& p, Eigen::VectorXd y, const QpResult& r) {
  const double factor = r.method == QpMethod::Admm ? 10.0 : 1e3;
  const double radius = factor * std::max(1.0, r.x.size() > 0 ? r.x.lpNorm<Eigen::Infinity>() : 1.0);
  if (y.size() != p.A.rows() || !y.allFinite()) return false;
  double support = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (y[i] > 0 && p.u[i] >= 1e20) return false;
    if (y[i] < 0 && p.l[i] <= -1e20) return false;
    if (y[i] != 0.0) support += y[i] > 0 ? p.u[i] * y[i] : p.l[i] * y[i];  // (0 times an infinite bound: nothing)
  }
  const double scale = y.lpNorm<Eigen::Infinity>();
  return support < -1e-6 * scale && (p.A.transpose() * y).lpNorm<1>() * radius < -support;
}

/// True when x is a direction of unbounded descent: Px ~ 0, q'x < 0, Ax in the recession cone (checked on data).
inline bool provesDualInfeasible(const QpProblem& p, const Eigen::VectorXd& x) {
  if (x.size() != p.q.size() || !x.allFinite()) return false;
  const double descent = p.q.dot(x);
  const Eigen::SparseMatrix<double> Pu = p.P.triangularView<Eigen::Upper>();
  const double px = (Pu.selfadjointView<Eigen::Upper>() * x).lpNorm<Eigen::Infinity>();
  double viol = 0.0;
  const Eigen::VectorXd Ax = p.A * x;
  for (Eigen::Index i = 0; i < Ax.size(); ++i) {
    if (p.u[i] < 1e20) viol = std::max(viol, Ax[i]);
    if (p.l[i] > -1e20) viol = std::max(viol, -Ax[i]);
  }
  return descent < 0 && 1e3 * (px + viol) < -descent;
}

/// The known-optimum construction of the file comment. Row kinds: 0 inactive two-sided, 1 equality, 2 upper active,
/// 3 lower active, 4 upper active with y = 0 (degenerate), 5 free, 6 upper only inactive.
inline HardQp fromKkt(const std::string& family, const std::string& name, const Eigen::MatrixXd& P,
                      const Eigen::MatrixXd& A, const Eigen::VectorXd& xs, const std::vector<int>& kind,
                      std::mt19937& rng) {
  std::uniform_real_distribution<double> ud(0.1, 1.0);
  const Eigen::Index m = A.rows();
  HardQp h;
  h.family = family, h.name = name;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m), l(m), u(m);
  const Eigen::VectorXd Ax = A * xs;
  for (Eigen::Index i = 0; i < m; ++i) {
    switch (kind[static_cast<std::size_t>(i)]) {
      case 0: l[i] = Ax[i] - ud(rng), u[i] = Ax[i] + ud(rng); break;
      case 1: l[i] = u[i] = Ax[i], y[i] = ud(rng) - 0.55; break;
      case 2: l[i] = -kInf, u[i] = Ax[i], y[i] = ud(rng); break;
      case 3: l[i] = Ax[i], u[i] = kInf, y[i] = -ud(rng); break;
      case 4: l[i] = Ax[i] - ud(rng), u[i] = Ax[i]; break;
      case 5: l[i] = -kInf, u[i] = kInf; break;
      default: l[i] = -kInf, u[i] = Ax[i] + ud(rng); break;
    }
  }
  h.qp.P = P.sparseView();
  h.qp.A = A.sparseView();
  h.qp.q = -(P * xs + A.transpose() * y);
  h.qp.l = l, h.qp.u = u;
  h.f_star = 0.5 * xs.dot(P * xs) + h.qp.q.dot(xs);
  return h;
}

inline Eigen::MatrixXd gaussian(std::mt19937& rng, int r, int c, double density = 1.0) {
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j)
      if (ud(rng) < density) M(i, j) = nd(rng);
  return M;
}

/// Degenerate LP (P = 0): equality rows with dependent copies (a row repeated and the sum of two rows), x >= 0 as
/// rows with many x*_j = 0 and zero multipliers on some of them (primal and dual degenerate).
inline HardQp degenerateLp(unsigned seed, int n = 30, int me = 10) {
  std::mt19937 rng(seed);
  Eigen::MatrixXd Ae = gaussian(rng, me, n, 0.5);
  Eigen::MatrixXd A(me + 2 + n, n);
  A << Ae, Ae.row(0), Ae.row(1) + Ae.row(2), Eigen::MatrixXd::Identity(n, n);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  Eigen::VectorXd xs(n);
  std::vector<int> kind(static_cast<std::size_t>(A.rows()), 1);
  for (int j = 0; j < n; ++j) {
    const double t = ud(rng);
    // x_j = 0 with a positive reduced cost, x_j = 0 with a zero one (degenerate), or x_j > 0
    xs[j] = t < 0.6 ? 0.0 : 0.5 + ud(rng);
    kind[static_cast<std::size_t>(me + 2 + j)] = t < 0.4 ? 3 : (t < 0.6 ? 7 : 8);
  }
  HardQp h = fromKkt("degenerate LP", "deglp_" + std::to_string(seed), Eigen::MatrixXd::Zero(n, n), A, xs, kind, rng);
  // bound rows: kind 3 active with y < 0; 7 active with y = 0 (degenerate); 8 inactive: all are x_j in [0, inf)
  for (int j = 0; j < n; ++j) h.qp.l[me + 2 + j] = 0.0, h.qp.u[me + 2 + j] = kInf;
  return h;
}

/// Equality-only QP with a rank-deficient P (rank k) and dependent rows; unique f*.
inline HardQp equalityOnly(unsigned seed, int n = 40, int me = 15, int k = 5) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd M = gaussian(rng, k, n);
  const Eigen::MatrixXd Ae = gaussian(rng, me, n, 0.3);
  Eigen::MatrixXd A(me + 3, n);
  A << Ae, Ae.row(0), 2.0 * Ae.row(1) - Ae.row(3), Ae.row(4);
  std::vector<int> kind(static_cast<std::size_t>(A.rows()), 1);
  return fromKkt("equality only", "eqonly_" + std::to_string(seed), M.transpose() * M, A,
                 gaussian(rng, n, 1), kind, rng);
}

/// Rank-deficient P (rank k << n) with every row kind, degenerate active rows and free rows.
inline HardQp rankDeficient(unsigned seed, int n = 40, int m = 50, int k = 3, double density = 0.3) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd M = gaussian(rng, k, n, std::min(1.0, 10.0 * density));
  const Eigen::MatrixXd A = gaussian(rng, m, n, density);
  std::vector<int> kind(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) kind[static_cast<std::size_t>(i)] = i % 7;
  return fromKkt("rank-deficient P", "rankdef_" + std::to_string(seed), M.transpose() * M, A,
                 gaussian(rng, n, 1), kind, rng);
}

/// Huge finite bounds (1e15..1e19) on inactive rows, bounds at and beyond 1e20 (infinite) and free variables
/// (columns without any bound row).
inline HardQp hugeBounds(unsigned seed, int n = 30, int m = 30) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd M = gaussian(rng, n / 2, n);
  const Eigen::MatrixXd A = gaussian(rng, m, n, 0.3);
  std::vector<int> kind(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) kind[static_cast<std::size_t>(i)] = (i % 3 == 0) ? 2 : (i % 3 == 1 ? 3 : 0);
  HardQp h = fromKkt("huge bounds, free variables", "huge_" + std::to_string(seed), M.transpose() * M, A,
                     gaussian(rng, n, 1), kind, rng);
  for (int i = 0; i < m; ++i) {
    if (kind[static_cast<std::size_t>(i)] == 2) h.qp.l[i] = (i % 2 == 0) ? -1e20 : -1e19;
    if (kind[static_cast<std::size_t>(i)] == 3) h.qp.u[i] = (i % 2 == 0) ? 1e30 : 1e15;
  }
  return h;
}

/// A known-optimum QP whose rows and columns are scaled by 10^e, e uniform in [-6, 6] (12 orders of magnitude):
/// x = S x~ for the unscaled solution x~, so f* is unchanged.
inline HardQp badlyScaled(unsigned seed, int n = 25, int m = 30) {
  std::mt19937 rng(seed);
  HardQp h = rankDeficient(seed + 1000, n, m, n / 2);
  std::uniform_int_distribution<int> ex(-6, 6);
  Eigen::VectorXd s(n), r(m);
  for (int j = 0; j < n; ++j) s[j] = std::pow(10.0, ex(rng));
  for (int i = 0; i < m; ++i) r[i] = std::pow(10.0, ex(rng));
  // x = S x~: P -> S^-1 P S^-1, q -> S^-1 q, A -> R A S^-1, bounds -> R l, R u
  const Eigen::MatrixXd P0(h.qp.P), A0(h.qp.A);
  const Eigen::VectorXd si = s.cwiseInverse();
  const Eigen::MatrixXd P = si.asDiagonal() * P0 * si.asDiagonal();
  const Eigen::MatrixXd A = r.asDiagonal() * A0 * si.asDiagonal();
  h.qp.P = P.sparseView(0.0, 0.0);
  h.qp.A = A.sparseView(0.0, 0.0);
  h.qp.q = si.cwiseProduct(h.qp.q);
  for (int i = 0; i < m; ++i) {
    if (std::isfinite(h.qp.l[i])) h.qp.l[i] *= r[i];
    if (std::isfinite(h.qp.u[i])) h.qp.u[i] *= r[i];
  }
  h.family = "badly scaled (1e-6..1e6)";
  h.name = "scaled_" + std::to_string(seed);
  return h;
}

/// 1-D heat equation with boundary control, implicit Euler (N interior nodes, T steps): states w_t (N each), the
/// control v_t at the left boundary, 0 <= v_t <= v_max; min 1/2 sum_t ||w_t - target||^2 h + alpha/2 sum v_t^2.
/// The optimum is not known in closed form: tests compare methods and check KKT; f* is left at NaN.
inline HardQp heatControl(int N = 30, int T = 30, double v_max = 0.6) {
  const int nw = N * T, n = nw + T;
  const double h = 1.0 / (N + 1), dt = 0.02, alpha = 1e-3, kappa = dt / (h * h);
  std::vector<Eigen::Triplet<double>> pt, at;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (int t = 0; t < T; ++t)
    for (int i = 0; i < N; ++i) {
      const int k = t * N + i;
      const double target = 0.5 * std::sin(3.14159265358979 * (i + 1) * h);
      pt.emplace_back(k, k, h);
      q[k] = -h * target;
    }
  for (int t = 0; t < T; ++t) pt.emplace_back(nw + t, nw + t, alpha);
  // (1 + 2 kappa) w_t,i - kappa (w_t,i-1 + w_t,i+1) - w_{t-1},i = kappa v_t [i = 0]
  int row = 0;
  for (int t = 0; t < T; ++t)
    for (int i = 0; i < N; ++i, ++row) {
      const int k = t * N + i;
      at.emplace_back(row, k, 1.0 + 2.0 * kappa);
      if (i > 0) at.emplace_back(row, k - 1, -kappa);
      if (i + 1 < N) at.emplace_back(row, k + 1, -kappa);
      if (t > 0) at.emplace_back(row, k - N, -1.0);
      if (i == 0) at.emplace_back(row, nw + t, -kappa);
    }
  for (int t = 0; t < T; ++t, ++row) at.emplace_back(row, nw + t, 1.0);
  HardQp hq;
  hq.family = "PDE boundary control";
  hq.name = "heat_" + std::to_string(N) + "x" + std::to_string(T);
  hq.qp.P.resize(n, n);
  hq.qp.P.setFromTriplets(pt.begin(), pt.end());
  hq.qp.q = q;
  hq.qp.A.resize(row, n);
  hq.qp.A.setFromTriplets(at.begin(), at.end());
  hq.qp.l = Eigen::VectorXd::Zero(row);
  hq.qp.u = Eigen::VectorXd::Zero(row);
  hq.qp.u.tail(T).setConstant(v_max);
  hq.f_star = std::numeric_limits<double>::quiet_NaN();
  return hq;
}

/// Feasible problems that look infeasible: a feasible set of width 1e-7 (a range row meeting a bound), rows that
/// are dependent and consistent, and a feasible point far away (x_0 = 1e3). Known optimum.
inline HardQp looksInfeasible(unsigned seed) {
  std::mt19937 rng(seed);
  const int n = 12;
  const Eigen::MatrixXd M = gaussian(rng, n, n);
  Eigen::MatrixXd A(6 + n, n);
  const Eigen::MatrixXd B = gaussian(rng, 3, n);
  A << B, B.row(0) + B.row(1), 3.0 * B.row(2), B.row(1), Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd xs = gaussian(rng, n, 1);
  xs[0] = 1e3;  // far away (f* ~ 1e7: the gap is still reachable at 1e-9 absolute)
  std::vector<int> kind(static_cast<std::size_t>(A.rows()), 0);
  kind[0] = kind[1] = kind[2] = kind[3] = kind[4] = 1;  // dependent, consistent equalities
  kind[5] = 2;
  for (int j = 0; j < n; ++j) kind[static_cast<std::size_t>(6 + j)] = j < 4 ? 3 : 0;
  const Eigen::MatrixXd P = M.transpose() * M + 1e-3 * Eigen::MatrixXd::Identity(n, n);
  HardQp h = fromKkt("feasible, looks infeasible", "looksinf_" + std::to_string(seed), P, A, xs, kind, rng);
  // a sliver: row 5's range is [a x* - 1e-7, a x*] (its multiplier stays positive)
  h.qp.l[5] = h.qp.u[5] - 1e-7;
  return h;
}

/// Primal infeasible: consistent-looking dependent equalities off by 1e-3 (variant 0), or x >= 1 hidden in a sum of
/// rows against x <= 0 bounds (variant 1).
inline HardQp primalInfeasible(unsigned seed, int variant) {
  std::mt19937 rng(seed);
  const int n = 10;
  HardQp h;
  h.family = "primal infeasible";
  h.name = "pinf_" + std::to_string(seed) + "_" + std::to_string(variant);
  h.known = Known::PrimalInfeasible;
  const Eigen::MatrixXd M = gaussian(rng, n, n);
  h.qp.P = (M.transpose() * M).sparseView();
  h.qp.q = gaussian(rng, n, 1);
  if (variant == 0) {
    const Eigen::MatrixXd B = gaussian(rng, 4, n);
    Eigen::MatrixXd A(5, n);
    A << B, B.row(0) + B.row(1);
    const Eigen::VectorXd b = B * gaussian(rng, n, 1);
    Eigen::VectorXd bb(5);
    bb << b, b[0] + b[1] + 1e-3;
    h.qp.A = A.sparseView();
    h.qp.l = bb, h.qp.u = bb;
  } else {
    // sum_j x_j >= 1 (as a range with a huge upper bound) and x_j <= 0
    Eigen::MatrixXd A(n + 1, n);
    A << Eigen::RowVectorXd::Ones(n), Eigen::MatrixXd::Identity(n, n);
    h.qp.A = A.sparseView();
    h.qp.l = Eigen::VectorXd::Constant(n + 1, -kInf);
    h.qp.u = Eigen::VectorXd::Zero(n + 1);
    h.qp.l[0] = 1.0, h.qp.u[0] = 1e19;
  }
  return h;
}

/// Dual infeasible (unbounded below): an LP along a free recession direction (variant 0) or a QP whose rank-deficient
/// P leaves a descent direction inside the feasible cone (variant 1).
inline HardQp dualInfeasible(unsigned seed, int variant) {
  std::mt19937 rng(seed);
  const int n = 10;
  HardQp h;
  h.family = "dual infeasible";
  h.name = "dinf_" + std::to_string(seed) + "_" + std::to_string(variant);
  h.known = Known::DualInfeasible;
  // the null direction d of P (variant 1: M = G (I - d d' / d'd), so M d = 0) or e_0 (variant 0); rows keep A d >= 0
  // with lower bounds only
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  if (variant == 0) d[0] = 1.0;
  else d = gaussian(rng, n, 1);
  const Eigen::MatrixXd G = gaussian(rng, n - 2, n);
  const Eigen::MatrixXd M = G - (G * d) * (d.transpose() / d.squaredNorm());
  Eigen::MatrixXd P = variant == 0 ? Eigen::MatrixXd::Zero(n, n) : Eigen::MatrixXd(M.transpose() * M);
  Eigen::MatrixXd A = gaussian(rng, 8, n);
  for (int i = 0; i < 8; ++i)
    if (A.row(i).dot(d) < 0) A.row(i) *= -1.0;
  h.qp.P = P.sparseView();
  // variant 1: a cost part in the range of P, which cannot stop the descent along its null direction d
  const Eigen::VectorXd range_part = 0.1 * (M.transpose() * gaussian(rng, n - 2, 1));
  h.qp.q = -d / d.norm() + (variant == 0 ? Eigen::VectorXd::Zero(n) : range_part);
  if (variant == 0) h.qp.q.tail(n - 1) = Eigen::VectorXd::Zero(n - 1);
  h.qp.A = A.sparseView();
  h.qp.l = -Eigen::VectorXd::Ones(8);
  h.qp.u = Eigen::VectorXd::Constant(8, kInf);
  if (variant == 0) {
    // bound the other variables so that e_0 is the only way down
    Eigen::MatrixXd A2(8 + n - 1, n);
    A2 << A, Eigen::MatrixXd::Zero(n - 1, 1), Eigen::MatrixXd::Identity(n - 1, n - 1);
    h.qp.A = A2.sparseView();
    h.qp.l = Eigen::VectorXd::Constant(8 + n - 1, -1.0);
    h.qp.u = Eigen::VectorXd::Constant(8 + n - 1, kInf);
    h.qp.u.tail(n - 1).setOnes();
  }
  return h;
}

/// The committed set: every family, a few seeds each (about 25 small problems and one PDE problem).
inline std::vector<HardQp> hardSet(bool include_large = true) {
  std::vector<HardQp> v;
  for (unsigned s = 1; s <= 3; ++s) v.push_back(degenerateLp(s));
  for (unsigned s = 1; s <= 3; ++s) v.push_back(equalityOnly(s));
  for (unsigned s = 1; s <= 3; ++s) v.push_back(rankDeficient(s));
  for (unsigned s = 1; s <= 3; ++s) v.push_back(hugeBounds(s));
  for (unsigned s = 1; s <= 3; ++s) v.push_back(badlyScaled(s));
  for (unsigned s = 1; s <= 3; ++s) v.push_back(looksInfeasible(s));
  for (unsigned s = 1; s <= 2; ++s)
    for (int k = 0; k < 2; ++k) v.push_back(primalInfeasible(s, k));
  for (unsigned s = 1; s <= 2; ++s)
    for (int k = 0; k < 2; ++k) v.push_back(dualInfeasible(s, k));
  if (include_large) v.push_back(heatControl());
  return v;
}

/// Larger problems for the benchmark programs only (too slow for the tests under the sanitizers): heat-equation
/// boundary control with 10^4 and 4 10^4 states (the size class of the CONT problems), a degenerate LP with 1000
/// variables and a sparse rank-deficient QP with 2000 variables.
inline std::vector<HardQp> largeSet() {
  std::vector<HardQp> v;
  v.push_back(heatControl(100, 100));
  v.push_back(heatControl(200, 200));
  v.push_back(degenerateLp(7, 1000, 300));
  v.back().family = "degenerate LP (large)";
  v.push_back(rankDeficient(7, 2000, 2500, 20, 0.003));
  v.back().family = "rank-deficient P (large)";
  return v;
}

}  // namespace vkc::testing::hard
