/// @file
/// @brief Internals of the SCO solver: term evaluation, convex model, QP assembly.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace vkc::detail {

using ScoSpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Seconds elapsed since t0.
inline double scoSeconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Penalty function of a residual vector: 0 squared (sum r^2), 1 absolute (sum |r|), 2 hinge (sum max(r, 0)).
inline double scoPenalty(int kind, const Eigen::VectorXd& r) {
  if (r.size() == 0) return 0.0;
  switch (kind) {
    case 0: return r.squaredNorm();
    case 1: return r.lpNorm<1>();
    default: return r.cwiseMax(0.0).sum();
  }
}

/// Largest row violation: max |r| (absolute / equality) or max max(r, 0) (hinge / inequality).
inline double scoWorst(int kind, const Eigen::VectorXd& r) {
  if (r.size() == 0) return 0.0;
  if (kind == 1) return r.cwiseAbs().maxCoeff();
  return std::max(0.0, r.maxCoeff());
}

/// Full symmetric version of a matrix given as full symmetric or as its upper triangle.
inline ScoSpMat scoSymmetrize(const ScoSpMat& P) {
  bool has_lower = false;
  for (int j = 0; j < P.outerSize(); ++j)
    for (ScoSpMat::InnerIterator it(P, j); it; ++it)
      if (it.row() > it.col() && it.value() != 0.0) has_lower = true;
  if (has_lower) return P;
  ScoSpMat U = P.triangularView<Eigen::Upper>();
  ScoSpMat D = U.triangularView<Eigen::StrictlyUpper>();
  ScoSpMat S = U + ScoSpMat(D.transpose());
  S.makeCompressed();
  return S;
}

/// Whether every stored value is finite.
inline bool scoAllFinite(const ScoSpMat& M) {
  for (int j = 0; j < M.outerSize(); ++j)
    for (ScoSpMat::InnerIterator it(M, j); it; ++it)
      if (!std::isfinite(it.value())) return false;
  return true;
}

}  // namespace vkc::detail
