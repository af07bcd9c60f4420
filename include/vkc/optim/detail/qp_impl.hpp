/// @file
/// @brief Internals of the QP solver: input validation, Ruiz equilibration, KKT assembly, the test of P >= 0.
#pragma once

#include "vkc/core/exceptions.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace vkc::detail {

using QpSpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using QpTriplet = Eigen::Triplet<double, int>;

/// Bounds with |b| >= this value are treated as infinite (1e20, as in PIQP and ProxQP; the Maros-Meszaros files
/// write 1e20 or 1e30 for a missing bound).
inline constexpr double kQpInf = 1e20;
/// Scaling factors are kept within [kQpMinScaling, kQpMaxScaling].
inline constexpr double kQpMinScaling = 1e-4;
inline constexpr double kQpMaxScaling = 1e4;
/// Rows with u - l below this (in scaled units) are treated as equality rows.
inline constexpr double kQpEqTol = 1e-4;
/// Guard against division by zero in relative residuals.
inline constexpr double kQpDivTol = 1e-10;

/// Row type: 0 inequality, 1 equality, -1 free (both bounds infinite).
enum class QpRowType : int { Free = -1, Inequality = 0, Equality = 1 };

/// Convert a bound to +-infinity when its magnitude reaches kQpInf.
inline double qpNormalizeBound(double b) {
  if (b >= kQpInf) return std::numeric_limits<double>::infinity();
  if (b <= -kQpInf) return -std::numeric_limits<double>::infinity();
  return b;
}

inline bool qpAllFinite(const QpSpMat& M) {
  const double* v = M.valuePtr();
  const Eigen::Index nnz = M.isCompressed() ? M.nonZeros() : M.data().size();
  for (Eigen::Index k = 0; k < nnz; ++k)
    if (!std::isfinite(v[k])) return false;
  return true;
}

/// First non-finite entry of a sparse matrix as "(i,j) = v", or an empty string.
inline std::string qpFirstNonFinite(const QpSpMat& M) {
  for (int j = 0; j < M.outerSize(); ++j)
    for (QpSpMat::InnerIterator it(M, j); it; ++it)
      if (!std::isfinite(it.value())) {
        std::ostringstream os;
        os << "(" << it.row() << "," << it.col() << ") = " << it.value();
        return os.str();
      }
  return {};
}

/// Validate the problem data; returns an empty string when valid, otherwise a reason naming the item.
inline std::string qpValidateProblem(const QpSpMat& P, const Eigen::VectorXd& q, const QpSpMat& A,
                                     const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  std::ostringstream os;
  const Eigen::Index n = q.size();
  if (n < 1) return "q: expected at least one variable (size >= 1), got size 0";
  if (P.rows() != n || P.cols() != n) {
    os << "P: expected " << n << "x" << n << " (n = q.size()), got " << P.rows() << "x" << P.cols();
    return os.str();
  }
  if (A.cols() != n) {
    os << "A: expected " << n << " columns (n = q.size()), got " << A.cols();
    return os.str();
  }
  const Eigen::Index m = A.rows();
  if (l.size() != m) {
    os << "l: expected size " << m << " (rows of A), got " << l.size();
    return os.str();
  }
  if (u.size() != m) {
    os << "u: expected size " << m << " (rows of A), got " << u.size();
    return os.str();
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(q[i])) {
      os << "q[" << i << "]: expected a finite value, got " << q[i];
      return os.str();
    }
  if (std::string bad = qpFirstNonFinite(P); !bad.empty()) return "P" + bad + ": expected finite entries";
  if (std::string bad = qpFirstNonFinite(A); !bad.empty()) return "A" + bad + ": expected finite entries";
  for (Eigen::Index i = 0; i < m; ++i) {
    if (std::isnan(l[i])) {
      os << "l[" << i << "]: expected a number or -infinity, got NaN";
      return os.str();
    }
    if (std::isnan(u[i])) {
      os << "u[" << i << "]: expected a number or +infinity, got NaN";
      return os.str();
    }
    if (l[i] >= kQpInf) {
      os << "l[" << i << "]: expected < +infinity, got " << l[i];
      return os.str();
    }
    if (u[i] <= -kQpInf) {
      os << "u[" << i << "]: expected > -infinity, got " << u[i];
      return os.str();
    }
    if (l[i] > u[i]) {
      os << "bounds of row " << i << ": expected l[" << i << "] <= u[" << i << "], got l = " << l[i]
         << " > u = " << u[i];
      return os.str();
    }
  }
  // Symmetry: a matrix with strictly-lower entries must be symmetric; an upper-triangular one is taken as
  // the upper triangle of a symmetric matrix.
  bool has_lower = false;
  double max_abs = 0.0;
  for (int j = 0; j < P.outerSize(); ++j)
    for (QpSpMat::InnerIterator it(P, j); it; ++it) {
      if (it.row() > it.col() && it.value() != 0.0) has_lower = true;
      max_abs = std::max(max_abs, std::abs(it.value()));
    }
  if (has_lower) {
    const QpSpMat Pt = P.transpose();
    const QpSpMat D = P - Pt;
    const double tol = 1e-9 * std::max(1.0, max_abs);
    for (int j = 0; j < D.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(D, j); it; ++it)
        if (std::abs(it.value()) > tol) {
          os << "P: expected a symmetric matrix (or only its upper triangle), got P(" << it.row() << ","
             << it.col() << ") = " << P.coeff(it.row(), it.col()) << " but P(" << it.col() << "," << it.row()
             << ") = " << P.coeff(it.col(), it.row());
          return os.str();
        }
  }
  return {};
}

/// Infinity-norm of each column of the symmetric matrix whose upper triangle is Pu.
inline void qpSymColNorms(const QpSpMat& Pu, Eigen::VectorXd& norms) {
  norms.setZero(Pu.cols());
  for (int j = 0; j < Pu.outerSize(); ++j)
    for (QpSpMat::InnerIterator it(Pu, j); it; ++it) {
      const double a = std::abs(it.value());
      norms[j] = std::max(norms[j], a);
      norms[it.row()] = std::max(norms[it.row()], a);
    }
}

/// Column and row infinity norms of A.
inline void qpColRowNorms(const QpSpMat& A, Eigen::VectorXd& cols, Eigen::VectorXd& rows) {
  cols.setZero(A.cols());
  rows.setZero(A.rows());
  for (int j = 0; j < A.outerSize(); ++j)
    for (QpSpMat::InnerIterator it(A, j); it; ++it) {
      const double a = std::abs(it.value());
      cols[j] = std::max(cols[j], a);
      rows[it.row()] = std::max(rows[it.row()], a);
    }
}

inline double qpLimitScaling(double v) {
  if (v < kQpMinScaling) return 1.0;
  return std::min(v, kQpMaxScaling);
}

/// Scale Pu <- diag(d) Pu diag(d), A <- diag(e) A diag(d) in place.
inline void qpScaleMatrices(QpSpMat& Pu, QpSpMat& A, const Eigen::VectorXd& d, const Eigen::VectorXd& e) {
  for (int j = 0; j < Pu.outerSize(); ++j)
    for (QpSpMat::InnerIterator it(Pu, j); it; ++it) it.valueRef() *= d[it.row()] * d[j];
  for (int j = 0; j < A.outerSize(); ++j)
    for (QpSpMat::InnerIterator it(A, j); it; ++it) it.valueRef() *= e[it.row()] * d[j];
}

/// Modified Ruiz equilibration of [[P, A'], [A, 0]] followed by cost scaling (OSQP's scheme).
/// On return Pu, A, q are the scaled data and D, E, c the factors: P_s = c D P D, q_s = c D q, A_s = E A D.
/// One sweep over P and one over A per pass: each sweep scales the values and takes the norms the next pass needs;
/// a pass's cost factor is applied to P in the next sweep (the same products in the same order as scaling P by it
/// at once, and the norms of c P are c times those of P, exactly, for c > 0).
inline void qpRuizEquilibrate(QpSpMat& Pu, Eigen::VectorXd& q, QpSpMat& A, int passes, Eigen::VectorXd& D,
                              Eigen::VectorXd& E, double& c) {
  const Eigen::Index n = q.size(), m = A.rows();
  D.setOnes(n);
  E.setOnes(m);
  c = 1.0;
  if (passes <= 0) return;
  Eigen::VectorXd dn(n), an(n), en(m), dtmp(n), etmp(m);
  qpSymColNorms(Pu, dn);
  qpColRowNorms(A, an, en);
  double pending = 1.0;  // the previous pass's cost factor, not yet applied to P
  for (int pass = 0; pass < passes; ++pass) {
    for (Eigen::Index j = 0; j < n; ++j) dtmp[j] = 1.0 / std::sqrt(qpLimitScaling(std::max(dn[j], an[j])));
    for (Eigen::Index i = 0; i < m; ++i) etmp[i] = 1.0 / std::sqrt(qpLimitScaling(en[i]));
    dn.setZero();
    for (int j = 0; j < Pu.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(Pu, j); it; ++it) {
        double& v = it.valueRef();
        v *= pending;
        v *= dtmp[it.row()] * dtmp[j];
        const double a = std::abs(v);
        dn[j] = std::max(dn[j], a);
        dn[it.row()] = std::max(dn[it.row()], a);
      }
    an.setZero();
    en.setZero();
    for (int j = 0; j < A.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(A, j); it; ++it) {
        double& v = it.valueRef();
        v *= etmp[it.row()] * dtmp[j];
        const double a = std::abs(v);
        an[j] = std::max(an[j], a);
        en[it.row()] = std::max(en[it.row()], a);
      }
    q.array() *= dtmp.array();
    D.array() *= dtmp.array();
    E.array() *= etmp.array();
    // Cost scaling (dn: the column norms of the scaled P).
    // (plain loops: GCC 12 reports false -Wmaybe-uninitialized in Eigen's AVX-512 reductions here)
    double mean_p = 0.0, q_inf = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      mean_p += dn[j];
      q_inf = std::max(q_inf, std::abs(q[j]));
    }
    mean_p = n > 0 ? mean_p / static_cast<double>(n) : 0.0;
    const double q_norm = qpLimitScaling(q_inf);
    const double ctmp = 1.0 / qpLimitScaling(std::max(mean_p, q_norm));
    pending = ctmp;
    for (Eigen::Index j = 0; j < n; ++j) dn[j] *= ctmp;
    q *= ctmp;
    c *= ctmp;
  }
  for (int k = 0; k < static_cast<int>(Pu.nonZeros()); ++k) Pu.valuePtr()[k] *= pending;
}

/// Row types of the (scaled) bounds.
inline void qpRowTypes(const Eigen::VectorXd& l, const Eigen::VectorXd& u, std::vector<QpRowType>& type) {
  type.resize(static_cast<std::size_t>(l.size()));
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    if (std::isinf(l[i]) && std::isinf(u[i]))
      type[static_cast<std::size_t>(i)] = QpRowType::Free;
    else if (u[i] - l[i] < kQpEqTol)
      type[static_cast<std::size_t>(i)] = QpRowType::Equality;
    else
      type[static_cast<std::size_t>(i)] = QpRowType::Inequality;
  }
}

/// Upper triangle of [[Pu + sigma I, A'], [A, -diag(rho_inv)]] with every diagonal entry present.
inline void qpAssembleKkt(const QpSpMat& Pu, const QpSpMat& A, double sigma, const Eigen::VectorXd& rho_inv,
                          QpSpMat& K) {
  const int n = static_cast<int>(Pu.cols()), m = static_cast<int>(A.rows());
  std::vector<QpTriplet> trip;
  trip.reserve(static_cast<std::size_t>(Pu.nonZeros() + A.nonZeros() + n + m));
  for (int j = 0; j < n; ++j) {
    for (QpSpMat::InnerIterator it(Pu, j); it; ++it)
      if (it.row() <= j) trip.emplace_back(static_cast<int>(it.row()), j, it.value());
    trip.emplace_back(j, j, sigma);
  }
  for (int j = 0; j < n; ++j)
    for (QpSpMat::InnerIterator it(A, j); it; ++it) trip.emplace_back(j, n + static_cast<int>(it.row()), it.value());
  for (int i = 0; i < m; ++i) trip.emplace_back(n + i, n + i, -rho_inv[i]);
  K.resize(n + m, n + m);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
}

/// True when two compressed sparse matrices have the same size and the same pattern.
inline bool qpSamePattern(const QpSpMat& a, const QpSpMat& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  if (!a.isCompressed() || !b.isCompressed()) return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

/// Presolve test of primal infeasibility by row activities (as LP presolvers do it): the rows with a single nonzero
/// give each variable an interval, and a row with several nonzeros whose activity range over those intervals misses
/// its bounds [l_i, u_i] (or a variable whose intervals do not meet) proves the problem infeasible. The proof is a
/// certificate y: \f$y_i = \mp 1\f$ on that row and, on the single-nonzero rows giving the bounds it uses, the
/// multipliers that make \f$A^\top y = 0\f$, so that \f$u^\top y_+ + l^\top y_-\f$ equals minus the gap. O(nnz(A)) per
/// call; the caller still checks the certificate (qpCheckPrimalCertificate()).
class QpActivityCheck {
 public:
  /// Find the row (or variable) with the largest gap; returns false when every row's range meets its bounds,
  /// else true with the certificate in y (size m) and the offending row or variable in `why`.
  bool run(const QpSpMat& A, const Eigen::VectorXd& l, const Eigen::VectorXd& u, Eigen::VectorXd& y,
           std::string& why) {
    const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
    const double inf = std::numeric_limits<double>::infinity();
    cnt_.assign(static_cast<std::size_t>(m), 0);
    for (int k = 0; k < static_cast<int>(A.nonZeros()); ++k) ++cnt_[static_cast<std::size_t>(A.innerIndexPtr()[k])];
    lo_.assign(static_cast<std::size_t>(n), -inf), hi_.assign(static_cast<std::size_t>(n), inf);
    lo_row_.assign(static_cast<std::size_t>(n), -1), hi_row_.assign(static_cast<std::size_t>(n), -1);
    lo_a_.assign(static_cast<std::size_t>(n), 0.0), hi_a_.assign(static_cast<std::size_t>(n), 0.0);
    bool any_bound = false;
    for (int j = 0; j < n; ++j)
      for (QpSpMat::InnerIterator it(A, j); it; ++it) {
        const int r = static_cast<int>(it.row());
        const double a = it.value();
        if (cnt_[static_cast<std::size_t>(r)] != 1 || a == 0.0) continue;
        const double cl = a > 0 ? l[r] / a : u[r] / a, ch = a > 0 ? u[r] / a : l[r] / a;
        const std::size_t jj = static_cast<std::size_t>(j);
        if (cl > lo_[jj]) lo_[jj] = cl, lo_row_[jj] = r, lo_a_[jj] = a, any_bound = true;
        if (ch < hi_[jj]) hi_[jj] = ch, hi_row_[jj] = r, hi_a_[jj] = a, any_bound = true;
      }
    if (!any_bound) return false;
    y.setZero(m);
    double worst = 0.0;
    int var = -1;
    for (int j = 0; j < n; ++j) {
      const std::size_t jj = static_cast<std::size_t>(j);
      if (lo_[jj] - hi_[jj] > worst) worst = lo_[jj] - hi_[jj], var = j;
    }
    if (var >= 0) {  // x_var >= lo from one row and <= hi < lo from another
      const std::size_t jj = static_cast<std::size_t>(var);
      y[hi_row_[jj]] += 1.0 / hi_a_[jj];
      y[lo_row_[jj]] -= 1.0 / lo_a_[jj];
      why = cat("variable ", var, " must lie in [", lo_[jj], ", ", hi_[jj], "] by rows ", lo_row_[jj], " and ",
                hi_row_[jj]);
      return true;
    }
    // activity range of every row with several nonzeros; infinite ends counted apart
    amin_.assign(static_cast<std::size_t>(m), 0.0), amax_.assign(static_cast<std::size_t>(m), 0.0);
    nmin_.assign(static_cast<std::size_t>(m), 0), nmax_.assign(static_cast<std::size_t>(m), 0);
    for (int j = 0; j < n; ++j)
      for (QpSpMat::InnerIterator it(A, j); it; ++it) {
        const std::size_t r = static_cast<std::size_t>(it.row()), jj = static_cast<std::size_t>(j);
        if (cnt_[r] < 2) continue;
        const double a = it.value();
        if (a == 0.0) continue;
        const double bmin = a > 0 ? lo_[jj] : hi_[jj], bmax = a > 0 ? hi_[jj] : lo_[jj];
        if (std::isinf(bmin)) ++nmin_[r]; else amin_[r] += a * bmin;
        if (std::isinf(bmax)) ++nmax_[r]; else amax_[r] += a * bmax;
      }
    int row = -1;
    double side = 0.0;  // -1: the activity stays below l, +1: above u
    for (int r = 0; r < m; ++r) {
      const std::size_t rr = static_cast<std::size_t>(r);
      if (cnt_[rr] < 2) continue;
      if (nmax_[rr] == 0 && std::isfinite(l[r]) && l[r] - amax_[rr] > worst) worst = l[r] - amax_[rr], row = r, side = -1;
      if (nmin_[rr] == 0 && std::isfinite(u[r]) && amin_[rr] - u[r] > worst) worst = amin_[rr] - u[r], row = r, side = 1;
    }
    if (row < 0) return false;
    y[row] = side;
    for (int j = 0; j < n; ++j)
      for (QpSpMat::InnerIterator it(A, j); it; ++it) {
        if (it.row() != row || it.value() == 0.0) continue;
        const std::size_t jj = static_cast<std::size_t>(j);
        const double a = it.value();
        const bool use_hi = (a > 0) == (side < 0);  // the bound at which the row's activity is extreme
        y[use_hi ? hi_row_[jj] : lo_row_[jj]] += -side * a / (use_hi ? hi_a_[jj] : lo_a_[jj]);
      }
    const std::size_t rr = static_cast<std::size_t>(row);
    why = cat("row ", row, " has activity in [", amin_[rr], ", ", amax_[rr], "] within the bounds of its variables, "
              "its bounds are [", l[row], ", ", u[row], "]");
    return true;
  }

 private:
  std::vector<int> cnt_, lo_row_, hi_row_, nmin_, nmax_;
  std::vector<double> lo_, hi_, lo_a_, hi_a_, amin_, amax_;
};

/// Positive-semidefiniteness test of the cost Hessian, given by its upper triangle (compressed).
///
/// The KKT inertia that ADMM and the interior point check is the inertia of \f$P + \sigma I + A^\top R A\f$
/// (R the penalty or barrier weights), which is positive definite for many indefinite P; so P is tested on its own:
/// 1. a diagonal entry below \f$-\tau s\f$ (s = largest |P_ij|, \f$\tau\f$ = kTol) is an immediate failure;
/// 2. a diagonally dominant P (every \f$P_{jj} \ge \sum_{i \ne j} |P_{ij}|\f$) passes without factorization;
/// 3. otherwise \f$\tilde P = S P S + 2\tau I\f$ with the Jacobi scaling \f$S_{jj} = P_{jj}^{-1/2}\f$ (\f$s^{-1/2}\f$
///    for diagonal entries below \f$\tau s\f$) is factorized by a sparse LDL' (AMD order; symbolic analysis once
///    per pattern) and every pivot must be positive: P passes when its scaled smallest eigenvalue is above about
///    \f$-2\tau\f$, so rounding errors in a PSD P are tolerated.
/// The last verdict is cached by the checker, and the last kThreadKeys verdicts per thread (the SCO builds a new QpSolver per solveSco() call,
/// a replanning loop one per cycle, on the same cost Hessian): checking the same matrix again (same pattern and
/// values; for a PSD verdict trailing empty columns are ignored: they cannot change it, and the SCO's slack columns
/// come and go with its rows) costs one comparison.
class QpPsdCheck {
 public:
  /// Relative tolerance \f$\tau\f$ of the test.
  static constexpr double kTol = 1e-8;

  /// Test Pu (upper triangle of P); returns an empty string when P is PSD, else a reason naming the failing
  /// diagonal entry or pivot (by variable index).
  std::string check(const QpSpMat& Pu) {
    if (matches(Pu, key_)) return key_.verdict;
    ThreadKeys& recent = threadRecent();
    for (const Key& k : recent.keys)
      if (matches(Pu, k)) {
        key_ = k;
        return key_.verdict;
      }
    store(Pu, key_);
    key_.verdict = compute(Pu);
    recent.keys[recent.next] = key_;  // replaces the oldest
    recent.next = (recent.next + 1) % kThreadKeys;
    return key_.verdict;
  }

 private:
  // A checked matrix: its columns up to the last non-empty one (pointers, rows, values) and its verdict.
  struct Key {
    bool set = false;
    Eigen::Index cols = 0;  // a failed verdict names a pivot of the whole matrix: it is reused at this size only
    std::vector<int> outer, inner;
    std::vector<double> values;
    std::string verdict;
  };

  static Eigen::Index leadingColumns(const QpSpMat& Pu) {
    Eigen::Index ne = Pu.cols();
    while (ne > 0 && Pu.outerIndexPtr()[ne] == Pu.outerIndexPtr()[ne - 1]) --ne;
    return ne;
  }

  static bool matches(const QpSpMat& Pu, const Key& k) {
    if (!k.set || !Pu.isCompressed() || (!k.verdict.empty() && k.cols != Pu.cols())) return false;
    const Eigen::Index ne = leadingColumns(Pu);
    if (static_cast<Eigen::Index>(k.outer.size()) != ne + 1) return false;
    const int nnz = Pu.outerIndexPtr()[ne];
    return static_cast<int>(k.inner.size()) == nnz && std::equal(k.outer.begin(), k.outer.end(), Pu.outerIndexPtr()) &&
           std::equal(k.inner.begin(), k.inner.end(), Pu.innerIndexPtr()) &&
           std::equal(k.values.begin(), k.values.end(), Pu.valuePtr());
  }

  static void store(const QpSpMat& Pu, Key& k) {
    const Eigen::Index ne = leadingColumns(Pu);
    const int nnz = Pu.outerIndexPtr()[ne];
    k.outer.assign(Pu.outerIndexPtr(), Pu.outerIndexPtr() + ne + 1);
    k.inner.assign(Pu.innerIndexPtr(), Pu.innerIndexPtr() + nnz);
    k.values.assign(Pu.valuePtr(), Pu.valuePtr() + nnz);
    k.cols = Pu.cols();
    k.set = Pu.isCompressed();
  }

  // The matrices this thread checked last (a plan's stages alternate between a few Hessians, e.g. the reach's and
  // the act's of one task): a hit skips the factorization, the verdict is the same.
  static constexpr std::size_t kThreadKeys = 4;
  struct ThreadKeys {
    std::array<Key, kThreadKeys> keys;
    std::size_t next = 0;  // the slot the next miss overwrites
  };
  static ThreadKeys& threadRecent() {
    static thread_local ThreadKeys recent;
    return recent;
  }

  std::string compute(const QpSpMat& Pu) {
    const Eigen::Index n = Pu.cols();
    Eigen::VectorXd diag = Eigen::VectorXd::Zero(n), off = Eigen::VectorXd::Zero(n);
    double scale = 0.0;
    for (int j = 0; j < Pu.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(Pu, j); it; ++it) {
        const double a = std::abs(it.value());
        scale = std::max(scale, a);
        if (it.row() == j) {
          diag[j] = it.value();
        } else if (it.row() < j) {
          off[j] += a;
          off[it.row()] += a;
        }
      }
    if (scale == 0.0) return {};
    std::ostringstream os;
    for (Eigen::Index j = 0; j < n; ++j)
      if (diag[j] < -kTol * scale) {
        os << "P(" << j << "," << j << ") = " << diag[j]
           << ": a negative diagonal entry, P is not positive semidefinite";
        return os.str();
      }
    if ((diag.array() >= off.array()).all()) return {};  // diagonally dominant (Gershgorin)
    Eigen::VectorXd d(n);
    for (Eigen::Index j = 0; j < n; ++j) d[j] = 1.0 / std::sqrt(diag[j] > kTol * scale ? diag[j] : scale);
    QpSpMat S = Pu;
    for (int j = 0; j < S.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(S, j); it; ++it) it.valueRef() *= d[it.row()] * d[j];
    if (!analyzed_ || !qpSamePattern(S, pattern_)) {
      ldlt_.setShift(2.0 * kTol);
      ldlt_.analyzePattern(S);
      pattern_ = S;
      analyzed_ = true;
    }
    ldlt_.factorize(S);
    const Eigen::VectorXd& D = ldlt_.vectorD();
    const auto& pinv = ldlt_.permutationPinv().indices();
    // On a zero pivot Eigen stops with D(k) = 0 there: the first non-positive entry is always a computed one.
    for (Eigen::Index k = 0; k < n; ++k) {
      if (D[k] > 0.0) continue;
      const Eigen::Index var = pinv.size() == n ? pinv[k] : k;
      os << "P is not positive semidefinite: pivot " << k << " (variable " << var << ", P(" << var << "," << var
         << ") = " << diag[var] << ") of the LDL' factorization of the Jacobi-scaled P + " << 2.0 * kTol
         << " I is " << D[k] << " (expected > 0)";
      return os.str();
    }
    return {};
  }

  Eigen::SimplicialLDLT<QpSpMat, Eigen::Upper, Eigen::AMDOrdering<int>> ldlt_;
  QpSpMat pattern_;
  bool analyzed_ = false;
  Key key_;
};

}  // namespace vkc::detail
