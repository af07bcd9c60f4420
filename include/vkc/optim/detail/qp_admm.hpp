/// @file
/// @brief Internals of the QP solver: ADMM (QpMethod::Admm), after OSQP (Stellato et al., 2020): the
/// quasi-definite KKT system with per-row penalties, the iteration with over-relaxation, adaptive rho,
/// infeasibility certificates (checked on the unscaled data) and the active-set polishing.
///
/// Uses the public types of vkc/optim/qp_types.hpp. Included by detail/qp_solver_core.hpp; include vkc/optim/qp.hpp,
/// not this header.
#pragma once

#include "vkc/optim/detail/qp_core.hpp"
#include "vkc/optim/detail/qp_impl.hpp"
#include "vkc/optim/qp_types.hpp"
#include "vkc/optim/detail/qp_pipm.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX-512 packet reductions (-march=native).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace vkc::detail {

/// ADMM on the state of QpCore.
class QpAdmm : public QpCore {
 protected:
  // ADMM iterations until a termination criterion holds; r holds the last residuals, iter the last iteration.
  QpStatus admmIterate(std::chrono::steady_clock::time_point t0, Residuals& r, int& iter) {
    Eigen::VectorXd rhs(n_ + m_), sol(n_ + m_), x_prev(n_), z_prev(m_), y_prev(m_), zt(m_), ztr(m_);
    const bool timed = std::isfinite(settings_.time_limit);
    for (iter = 1; iter <= settings_.max_iter; ++iter) {
      const bool check = (iter % settings_.check_termination == 0) || iter == settings_.max_iter;
      x_prev = x_;
      z_prev = z_;
      if (check) y_prev = y_;
      admmStep(x_prev, z_prev, rhs, sol, zt, ztr);
      if (timed && iter % kQpTimeCheckInterval == 0 && secondsSince(t0) > settings_.time_limit) {
        r = residuals(x_, z_, y_);
        return QpStatus::TimeLimit;
      }
      if (!check) continue;
      r = residuals(x_, z_, y_);
      double gap_tol = 0.0;
      const double gap = admmGap(gap_tol);
      if (settings_.callback) {
        QpIterationLog e;
        e.method = QpMethod::Admm;
        e.iteration = iter, e.primal_residual = r.prim, e.dual_residual = r.dual, e.gap = gap, e.mu = rho_;
        e.step = 1.0;
        settings_.callback(e);
      }
      if (r.prim <= r.eps_prim && r.dual <= r.eps_dual && gap <= gap_tol) return QpStatus::Solved;
      if (m_ > 0 && primalInfeasible(y_ - y_prev)) return QpStatus::PrimalInfeasible;
      if (dualInfeasible(x_ - x_prev)) return QpStatus::DualInfeasible;
      if (settings_.adaptive_rho && iter % settings_.adaptive_rho_interval == 0 && iter < settings_.max_iter &&
          m_ > 0) {
        if (!adaptRho(r)) return QpStatus::NonConvex;
      }
    }
    return QpStatus::MaxIterations;
  }

  // One ADMM iteration (the design note's steps 1-5): solve the KKT system, x-update with relaxation, z-tilde from
  // nu, project z onto [l, u], dual update. rhs, sol, zt, ztr are work vectors.
  void admmStep(const Eigen::VectorXd& x_prev, const Eigen::VectorXd& z_prev, Eigen::VectorXd& rhs,
                Eigen::VectorXd& sol, Eigen::VectorXd& zt, Eigen::VectorXd& ztr) {
    const double alpha = settings_.alpha, sigma = settings_.sigma;
    rhs.head(n_) = sigma * x_prev - q_;
    rhs.tail(m_) = z_prev - rho_inv_.cwiseProduct(y_);
    sol = ldlt_.solve(rhs);
    zt = z_prev + rho_inv_.cwiseProduct(sol.tail(m_) - y_);
    x_ = alpha * sol.head(n_) + (1.0 - alpha) * x_prev;
    ztr = alpha * zt + (1.0 - alpha) * z_prev;
    z_ = (ztr + rho_inv_.cwiseProduct(y_)).cwiseMax(l_).cwiseMin(u_);
    y_ += rho_vec_.cwiseProduct(ztr - z_);
  }

  // The reason of res.status after ADMM (MaxIterations becomes SolvedInaccurate when the residuals are within
  // inaccurate_factor of the tolerances). Returns true when the result is final: an infeasibility certificate
  // (x or y holds it) or a factorization failure.
  bool admmReportStatus(QpResult& res, const Residuals& r) {
    switch (res.status) {
      case QpStatus::Solved:
        res.reason = "primal and dual residuals below tolerance";
        return false;
      case QpStatus::PrimalInfeasible:
        res.reason = "primal infeasibility certificate found (y holds it)";
        res.x = D_.cwiseProduct(x_);
        res.y = cert_;
        res.primal_residual = r.prim;
        res.dual_residual = r.dual;
        have_iterate_ = false;  // the iterates diverge; do not warm start from them
        return true;
      case QpStatus::DualInfeasible:
        res.reason = "dual infeasibility certificate found: the objective is unbounded below along x";
        res.x = cert_;
        res.y = E_.cwiseProduct(y_) / c_;
        res.primal_residual = r.prim;
        res.dual_residual = r.dual;
        have_iterate_ = false;
        return true;
      case QpStatus::NonConvex:
        res.reason = factor_error_;
        return true;
      case QpStatus::TimeLimit:
        res.reason = cat("time limit ", settings_.time_limit, " s reached after ", res.iterations,
                                 " ADMM iterations (primal residual ", r.prim, ", dual residual ", r.dual, ")");
        return false;
      default:
        if (r.prim <= settings_.inaccurate_factor * r.eps_prim && r.dual <= settings_.inaccurate_factor * r.eps_dual) {
          res.status = QpStatus::SolvedInaccurate;
          res.reason = cat("iteration limit ", settings_.max_iter,
                                   " reached; residuals within ", settings_.inaccurate_factor, "x the tolerances");
        } else {
          res.reason = cat("iteration limit ", settings_.max_iter, " reached (primal residual ", r.prim,
                                   ", dual residual ", r.dual, ")");
        }
        return false;
    }
  }

  // Polish the ADMM point and adopt the polished one (as solution xs, ys and as the solver's iterate) when it meets
  // the tolerances and its worst normalized residual is no larger than the ADMM point's.
  void polishIfBetter(QpResult& res, const Residuals& r, Eigen::VectorXd& xs, Eigen::VectorXd& ys) {
    Eigen::VectorXd xp, zp, yp;
    Residuals rp;
    auto worst = [](const Residuals& q) {
      return std::max(q.prim / std::max(q.eps_prim, 1e-300), q.dual / std::max(q.eps_dual, 1e-300));
    };
    if (polish(xp, zp, yp, rp) && (rp.prim <= rp.eps_prim && rp.dual <= rp.eps_dual) && worst(rp) <= worst(r)) {
      xs = xp;
      ys = yp;
      x_ = xp;
      z_ = zp;
      y_ = yp;
      res.primal_residual = rp.prim;
      res.dual_residual = rp.dual;
      res.polished = true;
      if (res.status == QpStatus::SolvedInaccurate) {
        res.status = QpStatus::Solved;
        res.reason = "solved after polishing";
      }
    }
  }

  // ADMM from the current iterate (the old solve()): iterate, name the outcome, polish when asked.
  void solveAdmm(QpResult& res, std::chrono::steady_clock::time_point t0) {
    if (admm_stale_ && !factorize()) {
      res.status = QpStatus::NonConvex;
      res.reason = factor_error_;
      res.factorizations = factorizations_in_solve_;
      return;
    }
    Residuals r;
    int iter = 0;
    const QpStatus status = admmIterate(t0, r, iter);
    res.iterations = res.admm_iterations = std::min(iter, settings_.max_iter);
    res.rho = rho_;
    res.status = status;
    if (admmReportStatus(res, r)) {  // a certificate or a factorization failure: nothing to polish
      res.factorizations = factorizations_in_solve_;
      return;
    }
    res.primal_residual = r.prim;
    res.dual_residual = r.dual;
    Eigen::VectorXd xs = x_, ys = y_;
    if (settings_.polish && (status == QpStatus::Solved || res.status == QpStatus::SolvedInaccurate))
      polishIfBetter(res, r, xs, ys);
    res.x = D_.cwiseProduct(xs);
    res.y = E_.cwiseProduct(ys) / c_;
    res.factorizations = factorizations_in_solve_;
  }

  void setRhoVector() {
    rho_vec_.resize(m_);
    for (Eigen::Index i = 0; i < m_; ++i) {
      switch (type_[static_cast<std::size_t>(i)]) {
        case QpRowType::Free: rho_vec_[i] = settings_.rho_min; break;
        case QpRowType::Equality: rho_vec_[i] = std::min(settings_.rho_max, settings_.rho_eq_factor * rho_); break;
        case QpRowType::Inequality: rho_vec_[i] = rho_; break;
      }
    }
    rho_inv_ = rho_vec_.cwiseInverse();
  }

  // Assemble ADMM's KKT matrix from the scaled data and the current rho when the data changed since (rebuild()
  // marks it pending); a new pattern makes the next factorization and polish analyze it again.
  void ensureKkt() {
    if (!kkt_pending_) return;
    kkt_pending_ = false;
    SpMat K;
    qpAssembleKkt(Pu_, A_, settings_.sigma, rho_inv_, K);
    const bool same = analyzed_ && qpSamePattern(K, K_);
    K_ = std::move(K);
    rho_diag_pos_.resize(static_cast<std::size_t>(m_));
    for (Eigen::Index i = 0; i < m_; ++i)
      rho_diag_pos_[static_cast<std::size_t>(i)] = K_.outerIndexPtr()[n_ + i + 1] - 1;
    if (!same) {
      analyzed_ = true;
      polish_analyzed_ = false;
      admm_analysis_pending_ = true;
    }
  }

  // New rho values into the KKT matrix; factorized now, or (interior-point mode, outside ADMM) when ADMM needs it.
  void updateKktRho(bool now = false) {
    if (kkt_pending_) {  // assembled with the new rho_inv_
      ensureKkt();
    } else {
      for (Eigen::Index i = 0; i < m_; ++i) K_.valuePtr()[rho_diag_pos_[static_cast<std::size_t>(i)]] = -rho_inv_[i];
    }
    if (now || settings_.method == QpMethod::Admm) factorize();
    else admm_stale_ = true;
  }

  void analyzeAdmm() {
    ensureKkt();
    if (!admm_analysis_pending_) return;
    ldlt_.analyzePattern(K_);
    admm_analysis_pending_ = false;
    ++symbolic_count_;
  }

  bool factorize() {
    analyzeAdmm();
    admm_stale_ = false;
    ldlt_.factorize(K_);
    ++numeric_count_;
    ++factorizations_in_solve_;
    factor_ok_ = false;
    if (ldlt_.info() != Eigen::Success) {
      factor_error_ = "KKT factorization failed (zero pivot): P is probably not positive semidefinite";
      return false;
    }
    const Eigen::VectorXd& d = ldlt_.vectorD();
    Eigen::Index pos = 0;
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (d[i] > 0) ++pos;
    if (pos != n_) {
      factor_error_ = cat("KKT matrix has ", pos, " positive pivots, expected n = ", n_,
                                  ": P + sigma I is not positive definite (P is not positive semidefinite)");
      return false;
    }
    factor_ok_ = true;
    return true;
  }

  // Unscaled duality gap |x'Px + q'x + u'y+ + l'y-| of the ADMM iterate (infinite bounds skipped) and its
  // tolerance (gap_tol).
  double admmGap(double& gap_tol) const {
    const Eigen::VectorXd Px = Pu_.selfadjointView<Eigen::Upper>() * x_;
    double support = 0.0;
    for (Eigen::Index i = 0; i < m_; ++i) {
      if (y_[i] > 0 && std::isfinite(u_[i])) support += u_[i] * y_[i];
      if (y_[i] < 0 && std::isfinite(l_[i])) support += l_[i] * y_[i];
    }
    const double xPx = x_.dot(Px) / c_, qx = q_.dot(x_) / c_;
    support /= c_;
    gap_tol = gapAbs() + gapRel() * std::max({std::abs(xPx), std::abs(qx), std::abs(support)});
    return std::abs(xPx + qx + support);
  }

  // Primal infeasibility: A' dy = 0 and u' max(dy, 0) + l' min(dy, 0) < 0 (dy projected on the bounds' polar cone).
  bool primalInfeasible(Eigen::VectorXd dy) {
    for (Eigen::Index i = 0; i < m_; ++i) {
      const bool inf_u = std::isinf(u_[i]), inf_l = std::isinf(l_[i]);
      if (inf_u && inf_l) dy[i] = 0.0;
      else if (inf_u) dy[i] = std::min(dy[i], 0.0);
      else if (inf_l) dy[i] = std::max(dy[i], 0.0);
    }
    const Eigen::VectorXd dyu = E_.cwiseProduct(dy);
    const double norm = dyu.lpNorm<Eigen::Infinity>();
    if (norm <= kQpDivTol) return false;
    double support = 0.0;
    for (Eigen::Index i = 0; i < m_; ++i) {
      if (dy[i] > 0) support += u_[i] * dy[i];
      else if (dy[i] < 0) support += l_[i] * dy[i];
    }
    const double eps = settings_.eps_prim_inf;
    if (!(support < -eps * norm)) return false;
    const Eigen::VectorXd Atdy = D_.cwiseInverse().cwiseProduct(A_.transpose() * dy);
    if (Atdy.lpNorm<Eigen::Infinity>() >= eps * norm) return false;
    // the certificate must also pass the unscaled check that judge() applies
    const double radius = kQpAdmmCertificateRadius * std::max(1.0, D_.cwiseProduct(x_).lpNorm<Eigen::Infinity>());
    if (!qpCheckPrimalCertificate(A_in_, l_in_, u_in_, dyu / norm, eps, radius)) return false;
    cert_ = dyu / norm;
    return true;
  }

  // Dual infeasibility: P dx = 0, q' dx < 0, A dx in the recession cone of [l, u].
  bool dualInfeasible(const Eigen::VectorXd& dx) {
    const Eigen::VectorXd dxu = D_.cwiseProduct(dx);
    const double norm = dxu.lpNorm<Eigen::Infinity>();
    if (norm <= kQpDivTol) return false;
    const double eps = settings_.eps_dual_inf;
    if (!(q_.dot(dx) / c_ < -eps * norm)) return false;
    const Eigen::VectorXd Pdx = Pu_.selfadjointView<Eigen::Upper>() * dx;
    if (D_.cwiseInverse().cwiseProduct(Pdx).lpNorm<Eigen::Infinity>() / c_ >= eps * norm) return false;
    if (m_ > 0) {
      const Eigen::VectorXd Adx = E_.cwiseInverse().cwiseProduct(A_ * dx);
      for (Eigen::Index i = 0; i < m_; ++i) {
        if (!std::isinf(u_[i]) && Adx[i] > eps * norm) return false;
        if (!std::isinf(l_[i]) && Adx[i] < -eps * norm) return false;
      }
    }
    if (!qpCheckDualCertificate(P_in_, q_in_, A_in_, l_in_, u_in_, dxu / norm, eps,
                                        (E_.cwiseProduct(y_) / c_).lpNorm<1>(), 0.0))
      return false;
    cert_ = dxu / norm;
    return true;
  }

  // rho <- rho sqrt(relative primal residual / relative dual residual), in the scaled problem.
  bool adaptRho(const Residuals&) {
    const Eigen::VectorXd Ax = A_ * x_;
    const Eigen::VectorXd Px = Pu_.selfadjointView<Eigen::Upper>() * x_;
    const Eigen::VectorXd Aty = A_.transpose() * y_;
    const double prim = (Ax - z_).lpNorm<Eigen::Infinity>() /
                        (std::max(Ax.lpNorm<Eigen::Infinity>(), z_.lpNorm<Eigen::Infinity>()) + kQpDivTol);
    const double dual = (Px + q_ + Aty).lpNorm<Eigen::Infinity>() /
                        (std::max({Px.lpNorm<Eigen::Infinity>(), Aty.lpNorm<Eigen::Infinity>(),
                                   q_.lpNorm<Eigen::Infinity>()}) + kQpDivTol);
    double rho_new = rho_ * std::sqrt(prim / (dual + kQpDivTol));
    rho_new = std::clamp(rho_new, settings_.rho_min, settings_.rho_max);
    if (!std::isfinite(rho_new)) return true;
    if (rho_new > rho_ * settings_.adaptive_rho_tolerance || rho_new < rho_ / settings_.adaptive_rho_tolerance) {
      rho_ = rho_new;
      setRhoVector();
      updateKktRho(true);
      return factor_ok_;
    }
    return true;
  }

  // Solve the equality-constrained QP on the guessed active set (scaled space), then refine the guess a few
  // times (add violated rows, drop rows with wrong-signed multipliers) like a primal-dual active-set method.
  // The reduced KKT system is solved through the full KKT pattern (active rows get -delta on the diagonal,
  // inactive rows a large negative value that decouples them), so the symbolic analysis of the ADMM matrix is
  // reused and every pass costs one numeric factorization; iterative refinement against the exact reduced
  // system removes the regularization error.
  bool polish(Eigen::VectorXd& xp, Eigen::VectorXd& zp, Eigen::VectorXd& yp, Residuals& rp) {
    constexpr double kDecouple = 1e6;
    std::vector<int> side(static_cast<std::size_t>(m_), 0);  // -1 lower active, +1 upper active
    auto sideOf = [&](Eigen::Index i) -> int& { return side[static_cast<std::size_t>(i)]; };
    for (Eigen::Index i = 0; i < m_; ++i) {
      if (z_[i] - l_[i] < -y_[i] && std::isfinite(l_[i])) sideOf(i) = -1;
      else if (u_[i] - z_[i] < y_[i] && std::isfinite(u_[i])) sideOf(i) = 1;
    }
    ensureKkt();
    if (!polish_analyzed_) {
      ldlt_polish_.analyzePattern(K_);
      polish_analyzed_ = true;
    }
    SpMat Kp = K_;
    Eigen::VectorXd sol(n_ + m_), rhs(n_ + m_), r(n_ + m_);
    Eigen::VectorXd x, nu;
    for (int pass = 0; pass < settings_.polish_passes; ++pass) {
      for (Eigen::Index i = 0; i < m_; ++i)
        Kp.valuePtr()[rho_diag_pos_[static_cast<std::size_t>(i)]] = sideOf(i) != 0 ? -settings_.polish_delta : -kDecouple;
      ldlt_polish_.factorize(Kp);
      if (ldlt_polish_.info() != Eigen::Success) return false;
      rhs.head(n_) = -q_;
      for (Eigen::Index i = 0; i < m_; ++i) rhs[n_ + i] = sideOf(i) < 0 ? l_[i] : (sideOf(i) > 0 ? u_[i] : 0.0);
      sol = ldlt_polish_.solve(rhs);
      for (int it = 0; it <= settings_.polish_refine_iter; ++it) {
        for (Eigen::Index i = 0; i < m_; ++i)
          if (sideOf(i) == 0) sol[n_ + i] = 0.0;
        if (it == settings_.polish_refine_iter) break;
        x = sol.head(n_);
        nu = sol.tail(m_);
        r.head(n_) = rhs.head(n_) - (Pu_.selfadjointView<Eigen::Upper>() * x + A_.transpose() * nu);
        const Eigen::VectorXd Ax = A_ * x;
        for (Eigen::Index i = 0; i < m_; ++i) r[n_ + i] = sideOf(i) != 0 ? rhs[n_ + i] - Ax[i] : 0.0;
        sol += ldlt_polish_.solve(r);
      }
      if (!sol.allFinite()) return false;
      // Update the guess.
      bool changed = false;
      const Eigen::VectorXd Ax = A_ * sol.head(n_);
      for (Eigen::Index i = 0; i < m_; ++i) {
        const bool eq = type_[static_cast<std::size_t>(i)] == QpRowType::Equality;
        if (sideOf(i) == 0) {
          if (Ax[i] > u_[i] + 1e-10 * (1.0 + std::abs(u_[i]))) sideOf(i) = 1, changed = true;
          else if (Ax[i] < l_[i] - 1e-10 * (1.0 + std::abs(l_[i]))) sideOf(i) = -1, changed = true;
        } else if (!eq && sideOf(i) * sol[n_ + i] < -1e-10) {
          sideOf(i) = 0;
          changed = true;
        }
      }
      if (!changed) break;
    }
    xp = sol.head(n_);
    yp = sol.tail(m_);
    // Multipliers of the wrong sign are clipped to zero; the clipping then shows up in the dual residual, so a bad
    // final guess is rejected by the residual test.
    for (Eigen::Index i = 0; i < m_; ++i) {
      const bool eq = type_[static_cast<std::size_t>(i)] == QpRowType::Equality;
      if (sideOf(i) == 0) yp[i] = 0.0;
      else if (!eq && sideOf(i) < 0) yp[i] = std::min(yp[i], 0.0);
      else if (!eq && sideOf(i) > 0) yp[i] = std::max(yp[i], 0.0);
    }
    zp = (A_ * xp).cwiseMax(l_).cwiseMin(u_);
    rp = residuals(xp, zp, yp);
    return true;
  }

  Eigen::VectorXd rho_vec_, rho_inv_;
  SpMat K_;
  std::vector<int> rho_diag_pos_;
  Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::AMDOrdering<int>> ldlt_, ldlt_polish_;
  bool analyzed_ = false, factor_ok_ = false, polish_analyzed_ = false, admm_stale_ = false;
  bool admm_analysis_pending_ = false;
  bool kkt_pending_ = false;  // K_ is out of date with the scaled data (ensureKkt())
  std::string factor_error_;
  Eigen::VectorXd cert_;
};

}  // namespace vkc::detail

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
