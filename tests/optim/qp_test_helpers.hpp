/// @file
/// @brief Test helper shared by the QP tests (ADMM and interior point): random data, random feasible QPs with every
/// row type, and the KKT-conditions check.
#pragma once

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <limits>
#include <random>

#include "vkc/optim/qp.hpp"

namespace vkc::testing {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A dense r x c matrix with N(0, 1) entries, each present with probability `density`.
inline Eigen::MatrixXd randomMatrix(std::mt19937& rng, int r, int c, double density = 1.0) {
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j)
      if (ud(rng) < density) M(i, j) = nd(rng);
  return M;
}

/// A vector with N(0, 1) entries.
inline Eigen::VectorXd randomVector(std::mt19937& rng, int n) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = nd(rng);
  return v;
}

/// Feasible random QP: P = M'M (rank deficient when k < n) + 1e-2 I; rows of every type around A x_f for a random
/// x_f: equality, upper only, lower only, free, two-sided.
inline QpProblem randomFeasibleQp(std::mt19937& rng, int n, int m, int k) {
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  QpProblem p;
  const Eigen::MatrixXd M = randomMatrix(rng, k, n, 0.5);
  Eigen::MatrixXd P = M.transpose() * M;
  P.diagonal().array() += 1e-2;
  p.P = P.sparseView();
  p.q = randomVector(rng, n);
  const Eigen::MatrixXd A = randomMatrix(rng, m, n, 0.4);
  p.A = A.sparseView();
  const Eigen::VectorXd Ax = A * randomVector(rng, n);
  p.l.resize(m);
  p.u.resize(m);
  for (int i = 0; i < m; ++i) {
    const double t = ud(rng);
    if (t < 0.15) p.l[i] = p.u[i] = Ax[i];
    else if (t < 0.35) p.l[i] = -kInf, p.u[i] = Ax[i] + ud(rng);
    else if (t < 0.55) p.l[i] = Ax[i] - ud(rng), p.u[i] = kInf;
    else if (t < 0.6) p.l[i] = -kInf, p.u[i] = kInf;
    else p.l[i] = Ax[i] - ud(rng), p.u[i] = Ax[i] + ud(rng);
  }
  return p;
}

/// KKT conditions of the QP at (x, y) with y > 0 on upper-active rows: stationarity, feasibility, complementarity
/// (P given in full or as its upper triangle).
inline void checkKkt(const QpProblem& p, const QpResult& r, double tol) {
  const Eigen::MatrixXd P = Eigen::MatrixXd(p.P).selfadjointView<Eigen::Upper>();
  const Eigen::MatrixXd A(p.A);
  const Eigen::VectorXd Ax = A * r.x;
  CHECK((P * r.x + p.q + A.transpose() * r.y).lpNorm<Eigen::Infinity>() < tol);
  for (int i = 0; i < A.rows(); ++i) {
    CAPTURE(i, Ax[i], p.l[i], p.u[i], r.y[i]);
    CHECK(Ax[i] >= p.l[i] - tol);
    CHECK(Ax[i] <= p.u[i] + tol);
    if (r.y[i] > tol) CHECK(Ax[i] == Approx(p.u[i]).margin(tol * 10));
    if (r.y[i] < -tol) CHECK(Ax[i] == Approx(p.l[i]).margin(tol * 10));
  }
}

}  // namespace vkc::testing
