/// @file
/// @brief Internals of the QP solver: the proximal interior-point method (QpMethod::ProximalInteriorPoint).
///
/// A primal-dual interior point with proximal regularization in the manner of PIQP (Schwan, Jiang, Kuhn and Jones,
/// "PIQP: A Proximal Interior-Point Quadratic Programming Solver", CDC 2023): every Newton system is the
/// quasi-definite
/// \f[ \begin{bmatrix} P + \rho I & A_g^\top \\ A_g & -(W_g^{-1}) \end{bmatrix}, \qquad
///     W_i^{-1} = \Big(\tfrac{1}{s_{u,i}/z_{u,i} + \delta} + \tfrac{1}{s_{l,i}/z_{l,i} + \delta}\Big)^{-1}
///     \ (\text{inequality}), \quad W_i^{-1} = \delta\ (\text{equality}), \f]
/// with the proximal centers moved to the current iterate after every step (so the regularization changes the
/// path, not the solution). \f$\rho > 0\f$ makes a rank-deficient P and free directions harmless, \f$\delta > 0\f$
/// dependent or degenerate rows; both shrink with the barrier parameter and grow again when a factorization
/// fails. Rows with one nonzero that are not equalities (variable bounds) are folded into the diagonal of the x
/// block. Mehrotra's predictor-corrector chooses the centering. The method works on the equilibrated (scaled)
/// problem, but it measures its residuals, its duality gap and its infeasibility certificates on the unscaled one.
#pragma once

#include "vkc/optim/detail/qp_impl.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace vkc::detail {

/// A primal infeasibility certificate must rule out feasible points within this factor times the size of the
/// current iterate (at least 1): see qpCheckPrimalCertificate().
inline constexpr double kQpCertificateRadius = 1e3;
/// The same for ADMM's certificates (differences of iterates, less accurate than an interior point's diverging
/// multipliers): feasible points within 10 times the iterate's size are ruled out. Raise it for stronger
/// certificates at the price of more ADMM iterations on infeasible problems.
inline constexpr double kQpAdmmCertificateRadius = 10.0;

/// Iterations without a halving of the best residual-to-tolerance ratio after which the proximal interior point
/// stops as stalled (see QpPipm's kStallIterations).
inline constexpr int kQpPipmStallIterations = 150;

/// Options of one proximal interior-point solve (copied from QpSettings by the front door).
struct QpPipmOptions {
  double eps_abs = 1e-3, eps_rel = 1e-3;          ///< residual tolerances (unscaled, absolute + relative).
  double eps_gap_abs = 1e-3, eps_gap_rel = 1e-3;  ///< duality-gap tolerances (unscaled).
  double eps_prim_inf = 1e-4, eps_dual_inf = 1e-4; ///< certificate tolerances.
  int max_iter = 200;                              ///< iteration limit.
  double time_limit = std::numeric_limits<double>::infinity();  ///< seconds since t0.
  std::chrono::steady_clock::time_point t0;        ///< start of the solve() call.
  /// Per-iteration log: iteration, primal residual, dual residual, gap (unscaled), mu, step length.
  std::function<void(int, double, double, double, double, double)> log;
};

/// How a proximal interior-point solve ended.
enum class QpPipmExit { Solved, MaxIterations, Stalled, TimeLimit, PrimalInfeasible, DualInfeasible, NumericalFailure };

/// Outcome of a proximal interior-point solve: the best iterate (scaled), or the certificate (unscaled).
struct QpPipmOutput {
  QpPipmExit exit = QpPipmExit::MaxIterations;  ///< how it ended.
  int iterations = 0;                            ///< Newton iterations performed.
  int factorizations = 0;                        ///< numeric factorizations performed.
  Eigen::VectorXd x, y;                          ///< best iterate, scaled space.
  Eigen::VectorXd certificate;                   ///< unscaled certificate (y or x direction), normalized.
};

/// Unscaled infeasibility certificates, shared by every method. A primal certificate y (m) proves that no x
/// satisfies l <= Ax <= u: \f$\sigma(y) = u^\top y_+ + l^\top y_- < 0\f$ (no y_i > 0 on an infinite u_i, no y_i < 0
/// on an infinite l_i) and \f$A^\top y = 0\f$. Numerically, y (normalized to \f$\|y\|_\infty = 1\f$) passes when
/// \f$\sigma(y) < -\epsilon\f$, \f$\|A^\top y\|_\infty < \epsilon\f$ and \f$\|A^\top y\|_1 R < |\sigma(y)|\f$:
/// then no x with \f$\|x\|_\infty \le R\f$ is feasible (R = radius, at least 1).
inline bool qpCheckPrimalCertificate(const QpSpMat& A, const Eigen::VectorXd& l, const Eigen::VectorXd& u,
                                     Eigen::VectorXd y, double eps, double radius) {
  const Eigen::Index m = A.rows();
  if (m == 0 || y.size() != m || !y.allFinite()) return false;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (y[i] > 0 && std::isinf(u[i])) y[i] = 0.0;
    if (y[i] < 0 && std::isinf(l[i])) y[i] = 0.0;
  }
  const double norm = y.lpNorm<Eigen::Infinity>();
  if (!(norm > 0)) return false;
  y /= norm;
  double support = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) support += y[i] > 0 ? u[i] * y[i] : (y[i] < 0 ? l[i] * y[i] : 0.0);
  const Eigen::VectorXd Aty = A.transpose() * y;
  return support < -eps && Aty.lpNorm<Eigen::Infinity>() < eps && Aty.lpNorm<1>() * std::max(radius, 1.0) < -support;
}

/// Unscaled dual-infeasibility certificate: a direction x (normalized, \f$\|x\|_\infty = 1\f$) with
/// \f$q^\top x < -\epsilon\f$, \f$\|Px\|_\infty < \epsilon\f$ and Ax in the recession cone of [l, u] to within
/// \f$\epsilon\f$ (\f$(Ax)_i \le \epsilon\f$ where u_i is finite, \f$\ge -\epsilon\f$ where l_i is finite), and the
/// descent \f$|q^\top x|\f$ more than 10 times what those errors could explain for a dual point of size
/// y_norm1 (\f$\|y\|_1\f$) and a primal point of size x_norm1.
inline bool qpCheckDualCertificate(const QpSpMat& Pu, const Eigen::VectorXd& q, const QpSpMat& A,
                                   const Eigen::VectorXd& l, const Eigen::VectorXd& u, Eigen::VectorXd x, double eps,
                                   double y_norm1, double x_norm1) {
  if (x.size() != q.size() || !x.allFinite()) return false;
  const double norm = x.lpNorm<Eigen::Infinity>();
  if (!(norm > 0)) return false;
  x /= norm;
  const double descent = q.dot(x);
  if (!(descent < -eps)) return false;
  const double px = (Pu.selfadjointView<Eigen::Upper>() * x).lpNorm<Eigen::Infinity>();
  if (!(px < eps)) return false;
  double viol = 0.0;
  if (A.rows() > 0) {
    const Eigen::VectorXd Ax = A * x;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      if (std::isfinite(u[i])) viol = std::max(viol, Ax[i]);
      if (std::isfinite(l[i])) viol = std::max(viol, -Ax[i]);
    }
  }
  if (!(viol < eps)) return false;
  return 10.0 * (viol * y_norm1 + px * x_norm1) < -descent;
}

/// The proximal interior-point method (see the file comment). Keeps the symbolic analysis of its reduced Newton
/// system while the pattern of P, A and the row kinds are unchanged.
class QpPipm {
 public:
  /// Solve the scaled problem (Pu, q, A, l, u with row kinds `type`; P_s = c D P D, A_s = E A D). P must be PSD.
  QpPipmOutput solve(const QpSpMat& Pu, const Eigen::VectorXd& q, const QpSpMat& A, const Eigen::VectorXd& l,
                     const Eigen::VectorXd& u, const std::vector<QpRowType>& type, const Eigen::VectorXd& D,
                     const Eigen::VectorXd& E, double c, const QpPipmOptions& o) {
    P_ = &Pu, q_ = &q, A_ = &A, l_ = &l, u_ = &u, D_ = &D, E_ = &E, c_ = c, o_ = &o;
    n_ = q.size();
    m_ = A.rows();
    QpPipmOutput out;
    splitRows(type);
    prepareSystem();
    start(out);
    iterate(out);
    return out;
  }

 private:
  static constexpr double kRhoInit = 1e-6, kDeltaInit = 1e-4, kRegMin = 1e-8, kRegMax = 1e2;
  static constexpr double kFrac = 0.99;  // fraction of the step to the boundary
  // no halving of the best score in this many iterations: stalled (the tolerances are out of reach in double
  // precision, or the problem is nearly infeasible). Patient, because the score may have to get worse for a long
  // time first: where the optimal multipliers are large (the LISWET-like fits of tests/optim/qp_mm_like.hpp,
  // |y*| ~ 1e5), y grows by at most about residual / delta per step, and the gap grows with it before it falls
  // (40 stopped them all; 150 solves them; prox_max_iter bounds the cost either way)
  static constexpr int kStallIterations = kQpPipmStallIterations;
  static constexpr double kMuResidualFloor = 1e-2;  // see iterate(): the corrector's target vs the residuals
  static constexpr int kStallRegIterations = 5;      // see iterate(): the regularization of a stalling solve
  static constexpr double kRegMinStalled = 1e-14;  // see iterate(); 1e-10 left the LISWET-like fits at ~1e-5

  // Row kinds: eq (equality), lower/upper finite sides of inequality rows, folded (one nonzero, not an equality).
  void splitRows(const std::vector<QpRowType>& type) {
    const Eigen::Index m = m_;
    eq_.setZero(m), fu_.setZero(m), fl_.setZero(m), uf_.setZero(m), lf_.setZero(m), b_.setZero(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      // exact equalities only: a narrow range stays a range (the status is judged on the true bounds)
      const double lo = (*l_)[i], hi = (*u_)[i];
      (void)type;
      if (lo == hi) {
        eq_[i] = 1.0;
        b_[i] = 0.5 * ((*l_)[i] + (*u_)[i]);
      } else {
        if (std::isfinite(hi)) fu_[i] = 1.0, uf_[i] = hi;
        if (std::isfinite(lo)) fl_[i] = 1.0, lf_[i] = lo;
      }
    }
    ncomp_ = fu_.sum() + fl_.sum();
    std::vector<int> cnt(static_cast<std::size_t>(m), 0);
    fold_col_.assign(static_cast<std::size_t>(m), -1);
    fold_a_.setZero(m);
    for (int j = 0; j < A_->outerSize(); ++j)
      for (QpSpMat::InnerIterator it(*A_, j); it; ++it) {
        ++cnt[static_cast<std::size_t>(it.row())];
        fold_col_[static_cast<std::size_t>(it.row())] = j;
        fold_a_[it.row()] = it.value();
      }
    gen_.clear();
    gpos_.assign(static_cast<std::size_t>(m), -1);
    for (Eigen::Index i = 0; i < m; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const bool active = eq_[i] > 0 || fu_[i] > 0 || fl_[i] > 0;
      if (active && (eq_[i] > 0 || cnt[k] > 1)) {
        gpos_[k] = static_cast<int>(gen_.size());
        gen_.push_back(static_cast<int>(i));
        fold_col_[k] = -1;
        fold_a_[i] = 0.0;
      } else if (!active || cnt[k] == 0) {
        fold_col_[k] = -1;
        fold_a_[i] = 0.0;
      }
    }
  }

  // Reduced Newton matrix (upper triangle, every diagonal present): its pattern, the slot of each diagonal entry;
  // symbolic analysis only for a new pattern.
  void prepareSystem() {
    const int n = static_cast<int>(n_), mg = static_cast<int>(gen_.size()), N = n + mg;
    std::vector<QpTriplet> trip;
    trip.reserve(static_cast<std::size_t>(P_->nonZeros() + A_->nonZeros() + N));
    for (int j = 0; j < n; ++j) {
      for (QpSpMat::InnerIterator it(*P_, j); it; ++it)
        if (it.row() < j) trip.emplace_back(static_cast<int>(it.row()), j, it.value());
      trip.emplace_back(j, j, 1.0);
    }
    for (int j = 0; j < n; ++j)
      for (QpSpMat::InnerIterator it(*A_, j); it; ++it) {
        const int g = gpos_[static_cast<std::size_t>(it.row())];
        if (g >= 0) trip.emplace_back(j, n + g, it.value());
      }
    for (int g = 0; g < mg; ++g) trip.emplace_back(n + g, n + g, -1.0);
    QpSpMat K(N, N);
    K.setFromTriplets(trip.begin(), trip.end());
    K.makeCompressed();
    const bool same = analyzed_ && qpSamePattern(K, K_);
    K_ = std::move(K);
    diag_slot_.resize(static_cast<std::size_t>(N));
    for (int j = 0; j < N; ++j) diag_slot_[static_cast<std::size_t>(j)] = K_.outerIndexPtr()[j + 1] - 1;
    if (!same) {
      ldlt_.analyzePattern(K_);
      analyzed_ = true;
    }
    pdiag_.setZero(n_);
    for (int j = 0; j < n; ++j)
      for (QpSpMat::InnerIterator it(*P_, j); it; ++it)
        if (it.row() == j) pdiag_[j] += it.value();
  }

  // Starting point: x = 0 with balanced slacks and multipliers (shiftPositive()), one affine Newton step, then the
  // slacks of the new x, made positive and balanced again.
  void start(QpPipmOutput& out) {
    const Eigen::Index m = m_;
    rho_ = kRhoInit, delta_ = kDeltaInit;
    x_.setZero(n_);
    ye_.setZero(m);
    Ax_.setZero(m);
    // slacks at x = 0 (at least 1), multipliers 1, lowered where the slack is far (a huge bound): such a row then
    // has a tiny weight in the first Newton step instead of pulling x towards its bound
    su_ = (fu_ > 0).select(uf_, 1.0), sl_ = (fl_ > 0).select(-lf_, 1.0);
    zu_ = fu_, zl_ = fl_;
    shiftPositive();
    residuals();
    if (factorize(out)) {
      rcu_ = -su_ * zu_ * fu_, rcl_ = -sl_ * zl_ * fl_;
      direction();
      if (dx_.allFinite()) {
        x_ += dx_, ye_ += dye_;
        su_ = fu_ * (su_ + dsu_), sl_ = fl_ * (sl_ + dsl_), zu_ = fu_ * (zu_ + dzu_), zl_ = fl_ * (zl_ + dzl_);
      }
    }
    Ax_ = (*A_) * x_;
    if (m > 0) {
      // the slacks follow the new x (an infeasible start where they would be negative)
      su_ = (fu_ > 0).select(uf_ - Ax_.array(), 1.0);
      sl_ = (fl_ > 0).select(Ax_.array() - lf_, 1.0);
    }
    shiftPositive();
  }

  // Slacks and multipliers at least kStart0 (a scaled problem's unit); a pair whose product exceeds kStartMu (a
  // far, huge bound such as 1e19) gets its multiplier lowered to kStartMu / s, so that mu is not dominated by it.
  void shiftPositive() {
    const double kStart0 = 1.0, kStartMu = 1e2;
    auto fix = [kStart0, kStartMu](Eigen::ArrayXd& sv, Eigen::ArrayXd& zv, const Eigen::ArrayXd& f) {
      for (Eigen::Index i = 0; i < sv.size(); ++i) {
        if (!(f[i] > 0)) {
          sv[i] = 1.0, zv[i] = 0.0;
          continue;
        }
        sv[i] = std::isfinite(sv[i]) ? std::max(sv[i], kStart0) : kStart0;
        zv[i] = std::isfinite(zv[i]) ? std::max(zv[i], kStart0) : kStart0;
        if (sv[i] * zv[i] > kStartMu) zv[i] = std::max(kStartMu / sv[i], 1e-300);
      }
    };
    fix(su_, zu_, fu_);
    fix(sl_, zl_, fl_);
  }

  // Residuals of the scaled KKT conditions at the iterate.
  void residuals() {
    y_ = (ye_ + zu_ - zl_).matrix();
    Px_.noalias() = P_->selfadjointView<Eigen::Upper>() * x_;
    rd_ = Px_ + *q_;
    if (m_ > 0) rd_.noalias() += A_->transpose() * y_;
    re_ = eq_ * (Ax_.array() - b_);
    ru_ = fu_ * (Ax_.array() + su_ - uf_);
    rl_ = fl_ * (lf_ - Ax_.array() + sl_);
  }

  // Unscaled residuals, gap and their tolerances at (x, y) scaled; returns the score max(res / tol) (<= 1: solved).
  double score(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, double* prim_out = nullptr,
               double* dual_out = nullptr, double* gap_out = nullptr) const {
    const Eigen::VectorXd xu = D_->cwiseProduct(xs);
    double prim = 0, prim_norm = 0, support = 0;
    if (m_ > 0) {
      const Eigen::VectorXd Ax = (*A_) * xs;
      for (Eigen::Index i = 0; i < m_; ++i) {
        const double e = (*E_)[i], a = Ax[i] / e, lo = (*l_)[i] / e, hi = (*u_)[i] / e;
        const double z = std::min(std::max(a, lo), hi);
        prim = std::max(prim, std::abs(a - z));
        prim_norm = std::max({prim_norm, std::abs(a), std::abs(z)});
        const double yu = e * ys[i] / c_;
        if (yu > 0 && std::isfinite(hi)) support += hi * yu;
        if (yu < 0 && std::isfinite(lo)) support += lo * yu;
      }
    }
    const Eigen::VectorXd Px = P_->selfadjointView<Eigen::Upper>() * xs;
    Eigen::VectorXd Aty = Eigen::VectorXd::Zero(n_);
    if (m_ > 0) Aty = A_->transpose() * ys;
    const double cinv = 1.0 / c_;
    Eigen::VectorXd Dinv = D_->cwiseInverse();
    const double dual = cinv * Dinv.cwiseProduct(Px + *q_ + Aty).lpNorm<Eigen::Infinity>();
    const double dual_norm = cinv * std::max({Dinv.cwiseProduct(Px).lpNorm<Eigen::Infinity>(),
                                              Dinv.cwiseProduct(Aty).lpNorm<Eigen::Infinity>(),
                                              Dinv.cwiseProduct(*q_).lpNorm<Eigen::Infinity>()});
    const double xPx = cinv * xs.dot(Px), qx = cinv * q_->dot(xs);
    const double gap = std::abs(xPx + qx + support);
    const double gap_norm = std::max({std::abs(xPx), std::abs(qx), std::abs(support)});
    if (prim_out) *prim_out = prim;
    if (dual_out) *dual_out = dual;
    if (gap_out) *gap_out = gap;
    (void)xu;
    const double tp = o_->eps_abs + o_->eps_rel * prim_norm, td = o_->eps_abs + o_->eps_rel * dual_norm;
    const double tg = o_->eps_gap_abs + o_->eps_gap_rel * gap_norm;
    auto ratio = [](double r, double t) { return t > 0 ? r / t : (r > 0 ? std::numeric_limits<double>::infinity() : 0.0); };
    return std::max({ratio(prim, tp), ratio(dual, td), ratio(gap, tg)});
  }

  // Barrier weights and the diagonal of the reduced matrix; LDL'. On a zero pivot or a wrong inertia the
  // regularization grows (x100) and the factorization is retried; false when that does not help.
  bool factorize(QpPipmOutput& out) {
    const Eigen::Index n = n_;
    for (int attempt = 0; attempt < 8; ++attempt) {
      wu_ = fu_ / (su_ / zu_.max(1e-300) + delta_);
      wl_ = fl_ / (sl_ / zl_.max(1e-300) + delta_);
      w_ = eq_ / delta_ + wu_ + wl_;
      hd_ = pdiag_.array() + rho_;
      for (Eigen::Index i = 0; i < m_; ++i) {
        const int j = fold_col_[static_cast<std::size_t>(i)];
        if (j >= 0) hd_[j] += w_[i] * fold_a_[i] * fold_a_[i];
      }
      double* kv = K_.valuePtr();
      for (Eigen::Index j = 0; j < n; ++j) kv[diag_slot_[static_cast<std::size_t>(j)]] = hd_[j];
      for (std::size_t g = 0; g < gen_.size(); ++g)
        kv[diag_slot_[static_cast<std::size_t>(n) + g]] = -1.0 / w_[gen_[g]];
      ldlt_.factorize(K_);
      ++out.factorizations;
      bool ok = ldlt_.info() == Eigen::Success;
      if (ok) {
        const Eigen::VectorXd& d = ldlt_.vectorD();
        Eigen::Index pos = 0;
        for (Eigen::Index k = 0; k < d.size(); ++k) pos += d[k] > 0;
        ok = pos == n && d.allFinite();
      }
      if (ok) return true;
      rho_ = std::min(kRegMax, rho_ * 100), delta_ = std::min(kRegMax, delta_ * 100);
    }
    return false;
  }

  // K v (the regularized reduced matrix) for the iterative refinement.
  void multiplyK(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
    const Eigen::Index n = n_;
    const Eigen::VectorXd vx = v.head(n);
    out.resize(v.size());
    Eigen::VectorXd px = P_->selfadjointView<Eigen::Upper>() * vx;
    out.head(n) = px + ((hd_ - pdiag_.array()).matrix().cwiseProduct(vx));
    if (!gen_.empty()) {
      Eigen::VectorXd yg = Eigen::VectorXd::Zero(m_);
      for (std::size_t g = 0; g < gen_.size(); ++g) yg[gen_[g]] = v[n + static_cast<Eigen::Index>(g)];
      out.head(n).noalias() += A_->transpose() * yg;
      const Eigen::VectorXd av = (*A_) * vx;
      for (std::size_t g = 0; g < gen_.size(); ++g) {
        const int i = gen_[g];
        out[n + static_cast<Eigen::Index>(g)] = av[i] - v[n + static_cast<Eigen::Index>(g)] / w_[i];
      }
    }
  }

  // Newton direction for the complementarity targets rcu_, rcl_ (s z rows): dy_i = W_i a_i dx + c_i, solved
  // through the reduced system with two steps of iterative refinement; slack and multiplier steps recovered.
  void direction() {
    const Eigen::Index n = n_;
    const Eigen::Index N = n + static_cast<Eigen::Index>(gen_.size());
    // c_i of dy_i = W_i a_i dx + c_i
    const Eigen::ArrayXd gu = fu_ * (ru_ + rcu_ / zu_.max(1e-300)), gl = fl_ * (rl_ + rcl_ / zl_.max(1e-300));
    cvec_ = eq_ * re_ / delta_ + wu_ * gu - wl_ * gl;
    Eigen::VectorXd rhs(N);
    rhs.head(n) = -rd_;
    for (Eigen::Index i = 0; i < m_; ++i) {
      const int j = fold_col_[static_cast<std::size_t>(i)];
      if (j >= 0) rhs[j] -= fold_a_[i] * cvec_[i];
    }
    for (std::size_t g = 0; g < gen_.size(); ++g) {
      const int i = gen_[g];
      rhs[n + static_cast<Eigen::Index>(g)] = -cvec_[i] / w_[i];
    }
    Eigen::VectorXd sol = ldlt_.solve(rhs), kv;
    for (int refine = 0; refine < 2; ++refine) {
      multiplyK(sol, kv);
      const Eigen::VectorXd r = rhs - kv;
      if (!(r.lpNorm<Eigen::Infinity>() > 1e-14 * (1.0 + rhs.lpNorm<Eigen::Infinity>()))) break;
      sol += ldlt_.solve(r);
    }
    dx_ = sol.head(n);
    const Eigen::ArrayXd adx = m_ > 0 ? ((*A_) * dx_).array() : Eigen::ArrayXd();
    dye_ = eq_ * (adx + re_) / delta_;
    // general equality rows take their multiplier step from the solve (it holds the refinement)
    for (std::size_t g = 0; g < gen_.size(); ++g) {
      const int i = gen_[g];
      if (eq_[i] > 0) dye_[i] = sol[n + static_cast<Eigen::Index>(g)];
    }
    dzu_ = wu_ * (adx + gu);
    dzl_ = wl_ * (-adx + gl);
    dsu_ = fu_ * (rcu_ - su_ * dzu_) / zu_.max(1e-300);
    dsl_ = fl_ * (rcl_ - sl_ * dzl_) / zl_.max(1e-300);
  }

  double stepToBoundary() const {
    auto maxStep = [](const Eigen::ArrayXd& v, const Eigen::ArrayXd& dv, const Eigen::ArrayXd& f) {
      double a = 1.0;
      for (Eigen::Index i = 0; i < v.size(); ++i)
        if (f[i] > 0 && dv[i] < 0) a = std::min(a, -v[i] / dv[i]);
      return a;
    };
    return std::min({maxStep(su_, dsu_, fu_), maxStep(sl_, dsl_, fl_), maxStep(zu_, dzu_, fu_),
                     maxStep(zl_, dzl_, fl_)});
  }

  double mu() const { return ncomp_ > 0 ? (su_ * zu_ * fu_ + sl_ * zl_ * fl_).sum() / ncomp_ : 0.0; }

  // Certificates from the current iterate (y or x growing along a direction), checked on the unscaled data.
  QpPipmExit certificates(QpPipmOutput& out) {
    const double cinv = 1.0 / c_;
    if (m_ > 0) {
      for (const Eigen::VectorXd* cand : {&y_, &dyv_}) {
        if (cand->size() != m_) continue;
        const Eigen::VectorXd yu = E_->cwiseProduct(*cand) * cinv;
        const Eigen::VectorXd xu = D_->cwiseProduct(x_);
        if (qpCheckPrimalCertificate(Au_, lu_, uu_, yu, o_->eps_prim_inf,
                                     kQpCertificateRadius * std::max(1.0, xu.lpNorm<Eigen::Infinity>()))) {
          out.certificate = yu / yu.lpNorm<Eigen::Infinity>();
          return QpPipmExit::PrimalInfeasible;
        }
      }
    }
    for (const Eigen::VectorXd* cand : {&x_, &dx_}) {
      if (cand->size() != n_) continue;
      const Eigen::VectorXd xu = D_->cwiseProduct(*cand);
      const double ynorm = m_ > 0 ? (E_->cwiseProduct(y_) * cinv).lpNorm<1>() : 0.0;
      if (qpCheckDualCertificate(Pu_, qu_, Au_, lu_, uu_, xu, o_->eps_dual_inf, ynorm, 0.0)) {
        out.certificate = xu / xu.lpNorm<Eigen::Infinity>();
        return QpPipmExit::DualInfeasible;
      }
    }
    return QpPipmExit::MaxIterations;
  }

  // Unscaled copies of the data for the certificate checks (made once per solve).
  void unscaledData() {
    Pu_ = *P_, Au_ = *A_;
    const Eigen::VectorXd Dinv = D_->cwiseInverse(), Einv = E_->cwiseInverse();
    for (int j = 0; j < Pu_.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(Pu_, j); it; ++it) it.valueRef() *= Dinv[it.row()] * Dinv[j] / c_;
    for (int j = 0; j < Au_.outerSize(); ++j)
      for (QpSpMat::InnerIterator it(Au_, j); it; ++it) it.valueRef() *= Einv[it.row()] * Dinv[j];
    qu_ = Dinv.cwiseProduct(*q_) / c_;
    lu_ = Einv.cwiseProduct(*l_);
    uu_ = Einv.cwiseProduct(*u_);
  }

  // The iterations: residuals and termination test (unscaled), certificates, factorization, predictor-corrector
  // step, proximal centers moved to the iterate and the regularization shrunk with mu. Stops when solved, on a
  // certificate, at the iteration or time limit, or when the factorization fails with the largest regularization.
  void iterate(QpPipmOutput& out) {
    unscaledData();
    double best = std::numeric_limits<double>::infinity();
    int best_it = 0;
    bool have_prev = false;
    double mu_prev = mu();
    const bool timed = std::isfinite(o_->time_limit);
    out.x = x_, out.y = Eigen::VectorXd::Zero(m_);
    for (int it = 0;; ++it) {
      Ax_ = (*A_) * x_;
      residuals();
      double prim = 0, dual = 0, gap = 0;
      const double s = score(x_, y_, &prim, &dual, &gap);
      if (s < best || !have_prev) {
        if (s < 0.5 * best || !have_prev) best_it = it;  // progress: the best score halved
        best = s, out.x = x_, out.y = y_;
        have_prev = true;
      }
      out.iterations = it;
      if (s <= 1.0) {
        out.exit = QpPipmExit::Solved;
        return;
      }
      if (it > 0) {
        const QpPipmExit cert = certificates(out);
        if (cert != QpPipmExit::MaxIterations) {
          out.exit = cert;
          return;
        }
      }
      if (it >= o_->max_iter) {
        out.exit = QpPipmExit::MaxIterations;
        return;
      }
      if (it - best_it >= kStallIterations) {
        out.exit = QpPipmExit::Stalled;
        return;
      }
      if (timed && std::chrono::duration<double>(std::chrono::steady_clock::now() - o_->t0).count() > o_->time_limit) {
        out.exit = QpPipmExit::TimeLimit;
        return;
      }
      if (!factorize(out)) {
        out.exit = QpPipmExit::NumericalFailure;
        return;
      }
      const double mu0 = mu();
      // predictor
      rcu_ = -su_ * zu_ * fu_, rcl_ = -sl_ * zl_ * fl_;
      direction();
      const double a_aff = stepToBoundary();
      const double mu_aff = ncomp_ > 0 ? (fu_ * (su_ + a_aff * dsu_) * (zu_ + a_aff * dzu_) +
                                          fl_ * (sl_ + a_aff * dsl_) * (zl_ + a_aff * dzl_)).sum() / ncomp_
                                       : 0.0;
      const double sig = mu0 > 0 ? std::pow(std::clamp(mu_aff / mu0, 0.0, 1.0), 3) : 0.0;
      // the complementarity target stays above kMuResidualFloor of the largest scaled residual (never above mu0):
      // where Mehrotra's sigma ~ 0 while the residuals are left, the iterates run onto the boundary and mu
      // collapses (MIPLIB's p0548: mu 1e-92 with the dual residual at 0.15, and no progress from there on)
      double res = rd_.size() > 0 ? rd_.lpNorm<Eigen::Infinity>() : 0.0;
      if (m_ > 0) res = std::max({res, re_.abs().maxCoeff(), ru_.abs().maxCoeff(), rl_.abs().maxCoeff()});
      const double target = std::max(sig * mu0, std::min(mu0, kMuResidualFloor * res));
      // corrector
      rcu_ = fu_ * (target - su_ * zu_ - dsu_ * dzu_);
      rcl_ = fl_ * (target - sl_ * zl_ - dsl_ * dzl_);
      direction();
      if (!dx_.allFinite() || !dzu_.allFinite() || !dzl_.allFinite() || !dye_.allFinite()) {
        out.exit = QpPipmExit::NumericalFailure;
        return;
      }
      const double a = std::min(1.0, kFrac * stepToBoundary());
      x_ += a * dx_;
      ye_ += a * dye_;
      su_ = (fu_ > 0).select(su_ + a * dsu_, 1.0), sl_ = (fl_ > 0).select(sl_ + a * dsl_, 1.0);
      zu_ = fu_ * (zu_ + a * dzu_), zl_ = fl_ * (zl_ + a * dzl_);
      su_ = (fu_ > 0).select(su_.max(1e-300), 1.0), sl_ = (fl_ > 0).select(sl_.max(1e-300), 1.0);
      dyv_ = (dye_ + dzu_ - dzl_).matrix();
      const double mu1 = mu();
      if (o_->log) o_->log(it + 1, prim, dual, gap, mu1, a);
      // regularization follows mu (PIQP's rule): shrink by the relative decrease of mu
      const double rate = mu_prev > 0 ? std::clamp(std::abs(mu1 - mu_prev) / mu_prev, 0.0, 1.0) : 1.0;
      // no halving of the best score in kStallRegIterations: the regularization floor drops to kRegMinStalled and
      // both shrink by 10 per iteration. A variable whose rows are all inactive moves by its dual residual over
      // rho per step and keeps that residual (Netlib's finnis: columns of cost 1e-5 at x ~ 5000 whose bound
      // x >= 0 has to become active), so a smaller rho is what moves it. Likewise a multiplier that has far to go
      // moves by the primal residual over delta per step (a full step leaves the residual delta dy), so a smaller
      // delta is what lets y reach a large optimum (the LISWET-like fits: |y*| ~ 1e5)
      const bool stalling = it - best_it >= kStallRegIterations;
      const double reg_min = stalling ? kRegMinStalled : kRegMin;
      rho_ = std::max(reg_min, (1.0 - rate) * rho_);
      delta_ = std::max(reg_min, (1.0 - rate) * delta_);
      if (ncomp_ == 0 || stalling) rho_ = std::max(reg_min, 0.1 * rho_), delta_ = std::max(reg_min, 0.1 * delta_);
      mu_prev = mu1;
    }
  }

  const QpSpMat *P_ = nullptr, *A_ = nullptr;
  const Eigen::VectorXd *q_ = nullptr, *l_ = nullptr, *u_ = nullptr, *D_ = nullptr, *E_ = nullptr;
  double c_ = 1.0;
  const QpPipmOptions* o_ = nullptr;
  Eigen::Index n_ = 0, m_ = 0;
  Eigen::ArrayXd eq_, fu_, fl_, uf_, lf_, b_, fold_a_;
  double ncomp_ = 0;
  std::vector<int> fold_col_, gen_, gpos_, diag_slot_;
  QpSpMat K_;
  Eigen::SimplicialLDLT<QpSpMat, Eigen::Upper, Eigen::AMDOrdering<int>> ldlt_;
  bool analyzed_ = false;
  Eigen::VectorXd pdiag_;
  double rho_ = kRhoInit, delta_ = kDeltaInit;
  Eigen::VectorXd x_, Ax_, y_, Px_, rd_, dx_, dyv_;
  Eigen::ArrayXd su_, sl_, zu_, zl_, ye_, re_, ru_, rl_, rcu_, rcl_, wu_, wl_, w_, hd_, cvec_;
  Eigen::ArrayXd dsu_, dsl_, dzu_, dzl_, dye_;
  QpSpMat Pu_, Au_;  // unscaled data
  Eigen::VectorXd qu_, lu_, uu_;
};

}  // namespace vkc::detail
