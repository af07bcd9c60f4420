/// @file
/// @brief Internals of the QP solver: the sparse LDL' factorization of the interior point's reduced KKT system.
#pragma once

#include "vkc/optim/detail/qp_impl.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace vkc::detail {

/// Sparse LDL' factorization of a symmetric quasi-definite matrix given by its upper triangle and already in its
/// elimination order (the up-looking algorithm of Davis's LDL, as in Eigen::SimplicialLDLT). analyze() computes the
/// elimination tree and, unlike Eigen, the row patterns of L and the slot of every entry once, so that factorize()
/// is a pure numeric pass without tree walks; used by the interior point, which refactorizes the same pattern
/// 10-20 times per solve.
struct QpLdl {
  int n = 0;
  std::vector<int> Lp, Li;     ///< strictly lower part of L by columns: column pointers, row indices.
  std::vector<double> Lx, D;   ///< values of L, diagonal D.
  std::vector<int> rp, ri, rs; ///< row patterns of L (topological order): pointers, columns, slots in Li/Lx.
  std::vector<double> Y;       ///< dense work vector (kept zero between uses).

  /// Symbolic analysis of the pattern of K (square, upper triangle, compressed, diagonal stored).
  void analyze(const QpSpMat& K) {
    n = static_cast<int>(K.cols());
    const int* Kp = K.outerIndexPtr();
    const int* Ki = K.innerIndexPtr();
    std::vector<int> parent(static_cast<std::size_t>(n), -1), flag(static_cast<std::size_t>(n)),
        cnt(static_cast<std::size_t>(n), 0), stack(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      flag[k] = k;
      for (int p = Kp[k]; p < Kp[k + 1]; ++p)
        for (int i = Ki[p]; i < k && flag[i] != k; i = parent[i]) {
          if (parent[i] == -1) parent[i] = k;
          ++cnt[i];
          flag[i] = k;
        }
    }
    Lp.assign(static_cast<std::size_t>(n) + 1, 0);
    for (int k = 0; k < n; ++k) Lp[k + 1] = Lp[k] + cnt[k];
    Li.assign(static_cast<std::size_t>(Lp[n]), 0);
    Lx.assign(static_cast<std::size_t>(Lp[n]), 0.0);
    D.assign(static_cast<std::size_t>(n), 0.0);
    Y.assign(static_cast<std::size_t>(n), 0.0);
    rp.assign(static_cast<std::size_t>(n) + 1, 0);
    ri.clear();
    rs.clear();
    ri.reserve(static_cast<std::size_t>(Lp[n]));
    rs.reserve(static_cast<std::size_t>(Lp[n]));
    std::fill(cnt.begin(), cnt.end(), 0);
    for (int k = 0; k < n; ++k) {
      flag[k] = k;
      int top = n;
      for (int p = Kp[k]; p < Kp[k + 1]; ++p) {
        int len = 0;
        for (int i = Ki[p]; i < k && flag[i] != k; i = parent[i]) {
          stack[len++] = i;
          flag[i] = k;
        }
        while (len > 0) stack[--top] = stack[--len];
      }
      for (; top < n; ++top) {
        const int i = stack[top];
        const int slot = Lp[i] + cnt[i]++;
        Li[slot] = k;
        ri.push_back(i);
        rs.push_back(slot);
      }
      rp[k + 1] = static_cast<int>(ri.size());
    }
  }

  /// Numeric factorization of K (the pattern given to analyze()); false on a zero pivot.
  bool factorize(const QpSpMat& K) {
    const int* Kp = K.outerIndexPtr();
    const int* Ki = K.innerIndexPtr();
    const double* Kx = K.valuePtr();
    double* y = Y.data();
    for (int k = 0; k < n; ++k) {
      for (int p = Kp[k]; p < Kp[k + 1]; ++p) y[Ki[p]] += Kx[p];
      double d = y[k];
      y[k] = 0.0;
      for (int q = rp[k]; q < rp[k + 1]; ++q) {
        const int i = ri[q], slot = rs[q];
        const double yi = y[i];
        y[i] = 0.0;
        for (int p = Lp[i]; p < slot; ++p) y[Li[p]] -= Lx[p] * yi;
        const double lki = yi / D[i];
        d -= lki * yi;
        Lx[slot] = lki;
      }
      if (d == 0.0) {
        std::fill(Y.begin(), Y.end(), 0.0);
        return false;
      }
      D[k] = d;
    }
    return true;
  }

  /// Solve L D L' x = b in place (b in the elimination order).
  void solveInPlace(Eigen::VectorXd& b) const {
    double* x = b.data();
    for (int j = 0; j < n; ++j) {
      const double xj = x[j];
      for (int p = Lp[j]; p < Lp[j + 1]; ++p) x[Li[p]] -= Lx[p] * xj;
    }
    for (int j = 0; j < n; ++j) x[j] /= D[j];
    for (int j = n - 1; j >= 0; --j) {
      double xj = x[j];
      for (int p = Lp[j]; p < Lp[j + 1]; ++p) xj -= Lx[p] * x[Li[p]];
      x[j] = xj;
    }
  }

  /// Number of positive entries of D.
  int positivePivots() const {
    int pos = 0;
    for (int k = 0; k < n; ++k) pos += D[k] > 0.0;
    return pos;
  }
};

}  // namespace vkc::detail
