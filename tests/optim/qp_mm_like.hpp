/// @file
/// @brief QPs built in the manner of problems of the Maros-Meszaros set whose definitions are formulas (CUTEr's
/// POWELL20, CVXQP1-3, LISWET / YAO, DTOC3, HUESTIS, BOYD, AUG2D), at sizes we choose, and "Q-variants" of LP files (a
/// sparse rank-deficient P added to a Netlib LP, as QAFIRO, QBRANDY, ... are Netlib LPs with a quadratic term).
/// For vkc_qp_bench (tools/), which judges them by the qpbenchmark rules (residuals and gap recomputed from the data;
/// no optimum is assumed). These are our reading of the definitions, not the set's files: a rate on them is not a
/// rate on the Maros-Meszaros set. Test-side code; nothing here depends on Catch2.
#pragma once

#include "qp_hard_problems.hpp"
#include "vkc/optim/qp.hpp"

#include <Eigen/SparseCore>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace vkc::testing::mmlike {

using hard::HardQp;
using hard::kInf;
using Triplets = std::vector<Eigen::Triplet<double>>;

inline Eigen::SparseMatrix<double> sparse(Eigen::Index rows, Eigen::Index cols, const Triplets& t) {
  Eigen::SparseMatrix<double> M(rows, cols);
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

inline HardQp make(const std::string& family, const std::string& name, Eigen::SparseMatrix<double> P,
                   Eigen::VectorXd q, Eigen::SparseMatrix<double> A, Eigen::VectorXd l, Eigen::VectorXd u) {
  HardQp h;
  h.family = family, h.name = name;
  h.qp.P = P.triangularView<Eigen::Upper>();
  h.qp.q = std::move(q);
  h.qp.A = std::move(A);
  h.qp.l = std::move(l);
  h.qp.u = std::move(u);
  return h;
}

/// POWELL20 (n even): min ½‖x‖² s.t. x_{k+1} − x_k ≥ −½ + (−1)^k k (k = 1..n−1) and x_1 − x_n ≥ n − ½. The rows'
/// left sides sum to zero and so do their right sides: every feasible point has every row active, the feasible set
/// is a line and has no interior (n active rows of rank n − 1).
inline HardQp powell20(int n) {
  Triplets a, p;
  Eigen::VectorXd l(n), u = Eigen::VectorXd::Constant(n, kInf);
  for (int k = 1; k <= n - 1; ++k) {
    a.emplace_back(k - 1, k, 1.0), a.emplace_back(k - 1, k - 1, -1.0);
    l[k - 1] = -0.5 + ((k % 2 == 0) ? k : -k);
  }
  a.emplace_back(n - 1, 0, 1.0), a.emplace_back(n - 1, n - 1, -1.0);
  l[n - 1] = n - 0.5;
  for (int i = 0; i < n; ++i) p.emplace_back(i, i, 1.0);
  return make("POWELL20-like", "powell20_" + std::to_string(n), sparse(n, n, p), Eigen::VectorXd::Zero(n),
              sparse(n, n, a), l, u);
}

/// CVXQP1/2/3 (CUTEr): min Σ_i (i/2)(x_i + x_{(2i−1) mod n + 1} + x_{(3i−1) mod n + 1})² s.t.
/// x_i + 2 x_{(4i−1) mod n + 1} + 3 x_{(5i−1) mod n + 1} = 6 for i = 1..m, 0.1 ≤ x ≤ 10, with m = n/2 (variant 1),
/// n/4 (2) or 3n/4 (3).
inline HardQp cvxqp(int n, int variant) {
  const int m = variant == 1 ? n / 2 : (variant == 2 ? n / 4 : 3 * n / 4);
  Triplets p, a;
  for (int i = 1; i <= n; ++i) {
    const int j[3] = {i - 1, (2 * i - 1) % n, (3 * i - 1) % n};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.emplace_back(j[r], j[c], static_cast<double>(i));  // i v v' (duplicates add)
  }
  for (int i = 1; i <= m; ++i) {
    a.emplace_back(i - 1, i - 1, 1.0);
    a.emplace_back(i - 1, (4 * i - 1) % n, 2.0);
    a.emplace_back(i - 1, (5 * i - 1) % n, 3.0);
  }
  for (int i = 0; i < n; ++i) a.emplace_back(m + i, i, 1.0);
  Eigen::VectorXd l(m + n), u(m + n);
  l.head(m).setConstant(6.0), u.head(m).setConstant(6.0);
  l.tail(n).setConstant(0.1), u.tail(n).setConstant(10.0);
  return make("CVXQP-like", "cvxqp" + std::to_string(variant) + "_" + std::to_string(n), sparse(n, n, p),
              Eigen::VectorXd::Zero(n), sparse(m + n, n, a), l, u);
}

/// LISWET / YAO: the least-squares fit of x (n + k values) to samples t_i of sin(π s) (concave) plus a
/// deterministic perturbation, under the constraint that every k-th difference of x is ≥ 0 (k = 2: convex). The
/// data violate the constraint everywhere, so most rows are active at the optimum, and many degenerately.
inline HardQp liswet(int n, int k, unsigned seed) {
  const int nx = n + k;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  Triplets p, a;
  Eigen::VectorXd q(nx);
  const double pi = std::acos(-1.0);
  for (int i = 0; i < nx; ++i) {
    p.emplace_back(i, i, 1.0);
    q[i] = -(std::sin(pi * i / (nx - 1)) + noise(rng));
  }
  std::vector<double> binom(static_cast<std::size_t>(k + 1), 1.0);
  for (int j = 1; j <= k; ++j) binom[static_cast<std::size_t>(j)] = binom[static_cast<std::size_t>(j - 1)] * (k - j + 1) / j;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= k; ++j)
      a.emplace_back(i, i + j, ((k - j) % 2 == 0 ? 1.0 : -1.0) * binom[static_cast<std::size_t>(j)]);
  return make("LISWET-like", "liswet" + std::to_string(k) + "_" + std::to_string(n), sparse(nx, nx, p), q,
              sparse(n, nx, a), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Constant(n, kInf));
}

/// DTOC3 (discrete-time optimal control, N periods, h = 1/N): states y_t ∈ R² (t = 1..N), controls x_t
/// (t = 1..N−1); min Σ_t h (2 y_{t+1,1}² + y_{t+1,2}² + 6 x_t²)/2 s.t. y_{t+1,1} = y_{t,1} + h y_{t,2},
/// y_{t+1,2} = y_{t,2} − h y_{t,1} + h x_t, y_1 = (15, 5). Equality-constrained only.
inline HardQp dtoc3(int N) {
  const double h = 1.0 / N;
  const int ny = 2 * N, nu = N - 1, n = ny + nu;
  auto Y = [](int t, int c) { return 2 * (t - 1) + c; };      // t = 1..N, c = 0, 1
  auto U = [&](int t) { return ny + (t - 1); };               // t = 1..N-1
  Triplets p, a;
  for (int t = 1; t <= N - 1; ++t) {
    p.emplace_back(Y(t + 1, 0), Y(t + 1, 0), 2.0 * h);
    p.emplace_back(Y(t + 1, 1), Y(t + 1, 1), 1.0 * h);
    p.emplace_back(U(t), U(t), 6.0 * h);
  }
  int row = 0;
  std::vector<double> b;
  for (int t = 1; t <= N - 1; ++t) {
    a.emplace_back(row, Y(t + 1, 0), 1.0), a.emplace_back(row, Y(t, 0), -1.0), a.emplace_back(row, Y(t, 1), -h);
    b.push_back(0.0), ++row;
    a.emplace_back(row, Y(t + 1, 1), 1.0), a.emplace_back(row, Y(t, 1), -1.0), a.emplace_back(row, Y(t, 0), h);
    a.emplace_back(row, U(t), -h);
    b.push_back(0.0), ++row;
  }
  a.emplace_back(row, Y(1, 0), 1.0), b.push_back(15.0), ++row;
  a.emplace_back(row, Y(1, 1), 1.0), b.push_back(5.0), ++row;
  const Eigen::VectorXd bb = Eigen::Map<const Eigen::VectorXd>(b.data(), row);
  return make("DTOC3-like", "dtoc3_" + std::to_string(N), sparse(n, n, p), Eigen::VectorXd::Zero(n),
              sparse(row, n, a), bb, bb);
}

/// HUESTIS-like: min ½‖x‖² s.t. Σ x_i = 1e4 and Σ i x_i = 0.6 n 1e4 (two dense rows, the second's coefficients
/// spanning four orders of magnitude and its right side 6e7 at n = 10^4), x ≥ 0.
inline HardQp huestis(int n) {
  Triplets p, a;
  for (int i = 0; i < n; ++i) {
    p.emplace_back(i, i, 1.0);
    a.emplace_back(0, i, 1.0);
    a.emplace_back(1, i, static_cast<double>(i + 1));
    a.emplace_back(2 + i, i, 1.0);
  }
  Eigen::VectorXd l(n + 2), u(n + 2);
  l[0] = u[0] = 1e4;
  l[1] = u[1] = 0.6 * n * 1e4;
  l.tail(n).setZero(), u.tail(n).setConstant(kInf);
  return make("HUESTIS-like", "huestis_" + std::to_string(n), sparse(n, n, p), Eigen::VectorXd::Zero(n),
              sparse(n + 2, n, a), l, u);
}

/// BOYD-like: many variables, a few dense rows: min ½ x'Dx + q'x, D diagonal in [0, 1e-4] (a tenth of it zero),
/// q in [−1, 0], a_j'x ≤ ¼ Σ a_j with a_j dense in [0, 1], 0 ≤ x ≤ 1. Nearly an LP.
inline HardQp boyd(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  Triplets p, a;
  Eigen::VectorXd q(n), l(m + n), u(m + n);
  for (int i = 0; i < n; ++i) {
    const double d = ud(rng) < 0.1 ? 0.0 : 1e-4 * ud(rng);
    if (d > 0) p.emplace_back(i, i, d);
    q[i] = -ud(rng);
  }
  for (int j = 0; j < m; ++j) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
      const double v = ud(rng);
      a.emplace_back(j, i, v), s += v;
    }
    l[j] = -kInf, u[j] = 0.25 * s;
  }
  for (int i = 0; i < n; ++i) a.emplace_back(m + i, i, 1.0);
  l.tail(n).setZero(), u.tail(n).setOnes();
  return make("BOYD-like", "boyd_" + std::to_string(n), sparse(n, n, p), q, sparse(m + n, n, a), l, u);
}

/// AUG2D-like (the expanded system of a 2-D PDE): flows x_e on the edges of an N x N grid (right and up),
/// min ½‖x‖² s.t. the divergence at every node equals b_v, with b of zero mean. Equality-only, and the node rows are
/// dependent (they sum to zero) but consistent.
inline HardQp aug2d(int N) {
  auto node = [N](int i, int j) { return i * N + j; };
  Triplets p, a;
  int e = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      if (j + 1 < N) a.emplace_back(node(i, j), e, -1.0), a.emplace_back(node(i, j + 1), e, 1.0), p.emplace_back(e, e, 1.0), ++e;
      if (i + 1 < N) a.emplace_back(node(i, j), e, -1.0), a.emplace_back(node(i + 1, j), e, 1.0), p.emplace_back(e, e, 1.0), ++e;
    }
  const int nv = N * N;
  Eigen::VectorXd b(nv);
  const double pi = std::acos(-1.0);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) b[node(i, j)] = std::sin(2 * pi * (i + 0.5) / N) * std::cos(2 * pi * (j + 0.5) / N);
  b.array() -= b.mean();
  return make("AUG2D-like", "aug2d_" + std::to_string(N), sparse(e, e, p), Eigen::VectorXd::Zero(e), sparse(nv, e, a),
              b, b);
}

/// An LP file with a quadratic term added: P = B'B with B sparse (n/5 rows, 3 entries each, normal values times
/// the mean magnitude of the nonzero costs), so P is rank-deficient; as the set's QAFIRO, QBRANDY, ... add a
/// quadratic term to Netlib LPs (their P are the set's data, not this one).
inline QpProblem qVariant(QpProblem p, unsigned seed) {
  const Eigen::Index n = p.q.size();
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<Eigen::Index> col(0, n - 1);
  double s = 0.0;
  int nz = 0;
  for (Eigen::Index j = 0; j < n; ++j)
    if (p.q[j] != 0.0) s += std::abs(p.q[j]), ++nz;
  s = nz > 0 ? s / nz : 1.0;
  const Eigen::Index k = std::max<Eigen::Index>(1, n / 5);
  Triplets b;
  for (Eigen::Index r = 0; r < k; ++r)
    for (int e = 0; e < 3; ++e) b.emplace_back(r, col(rng), std::sqrt(s) * nd(rng));
  const Eigen::SparseMatrix<double> B = sparse(k, n, b);
  const Eigen::SparseMatrix<double> full = Eigen::SparseMatrix<double>(B.transpose()) * B;
  p.P = Eigen::SparseMatrix<double>(p.P.selfadjointView<Eigen::Upper>()) + full;
  p.P = Eigen::SparseMatrix<double>(p.P.triangularView<Eigen::Upper>());
  return p;
}

/// The set vkc_qp_bench --mm-like runs: each family at a small and a large size (up to ~10^4 variables).
inline std::vector<HardQp> mmLikeSet() {
  std::vector<HardQp> v;
  for (int n : {1000, 10000}) v.push_back(powell20(n));
  for (int n : {1000, 10000})
    for (int variant : {1, 2, 3}) v.push_back(cvxqp(n, variant));
  for (int n : {2000, 10000}) v.push_back(liswet(n, 2, 1));
  for (int n : {2000, 10000}) v.push_back(liswet(n, 3, 2));
  for (int N : {1000, 5000}) v.push_back(dtoc3(N));
  for (int n : {1000, 10000}) v.push_back(huestis(n));
  for (int N : {30, 100}) v.push_back(aug2d(N));
  v.push_back(boyd(5000, 10, 3));
  v.push_back(boyd(20000, 18, 4));
  return v;
}

}  // namespace vkc::testing::mmlike
