// Helpers for checking trajectory terms: central finite differences, and a term's sparse Jacobian as a dense matrix.
#pragma once

#include <Eigen/Core>

#include "vkc/planning/trajectory_terms.hpp"

namespace vkc::testing {

/// Central differences of a vector function of X (rows: values, columns: X), step h.
template <typename F>
Eigen::MatrixXd centralDifferences(F&& f, const Eigen::VectorXd& X, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(X);
  Eigen::MatrixXd J(f0.size(), X.size());
  for (int i = 0; i < X.size(); ++i) {
    Eigen::VectorXd xp = X, xm = X;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

/// A rows x cols dense matrix from triplets; entries at the same place are summed.
inline Eigen::MatrixXd denseFromTriplets(const Triplets& t, int rows, int cols) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, cols);
  for (const auto& e : t) J(e.row(), e.col()) += e.value();
  return J;
}

}  // namespace vkc::testing
