/// @file
/// @brief Internals of the QP solver: detail::QpSolverCore, the machinery behind vkc::QpSolver (validation and
/// loading of the data, equilibration and KKT assembly, the dispatch to the methods, the proximal interior point's
/// driver and its polish, and the verdict on the unscaled problem that defines every status).
///
/// Included by vkc/optim/qp.hpp; include that header, not this one.
#pragma once

#include "vkc/optim/detail/qp_admm.hpp"
#include "vkc/optim/detail/qp_impl.hpp"
#include "vkc/optim/detail/qp_ipm.hpp"
#include "vkc/optim/detail/qp_pipm.hpp"
#include "vkc/optim/qp_types.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX-512 packet reductions (-march=native).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace vkc::detail {

/// The machinery behind QpSolver (which derives from it privately and adds only the public interface): the
/// methods are QpAdmm (qp_admm.hpp) on the shared QpCore (qp_core.hpp), QpIpm (qp_ipm.hpp) on QpAdmm, and QpPipm
/// (qp_pipm.hpp); this class validates, scales, dispatches and judges.
class QpSolverCore : protected QpIpm {
 protected:
  bool setupImpl(const QpProblem& problem, const QpSettings& settings) {
    settings_ = settings;
    have_iterate_ = false;
    warm_pending_ = false;
    rho_ = settings.rho;
    if (!validateSettings()) return false;
    const std::string bad = detail::qpValidateProblem(problem.P, problem.q, problem.A, problem.l, problem.u);
    if (!bad.empty()) return fail(bad);
    n_ = problem.q.size();
    m_ = problem.A.rows();
    P_in_ = problem.P.triangularView<Eigen::Upper>();
    P_in_.makeCompressed();
    psd_error_ = psd_.check(P_in_);
    A_in_ = problem.A;
    A_in_.makeCompressed();
    q_in_ = problem.q;
    l_in_ = problem.l.unaryExpr([](double b) { return detail::qpNormalizeBound(b); });
    u_in_ = problem.u.unaryExpr([](double b) { return detail::qpNormalizeBound(b); });
    valid_ = true;
    error_.clear();
    rebuild();
    return true;
  }

  bool updateBoundsImpl(const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
    if (!ready()) return false;
    std::string bad = detail::qpValidateProblem(P_in_, q_in_, A_in_, l, u);
    if (!bad.empty()) return fail(bad);
    l_in_ = l.unaryExpr([](double b) { return detail::qpNormalizeBound(b); });
    u_in_ = u.unaryExpr([](double b) { return detail::qpNormalizeBound(b); });
    l_ = E_.cwiseProduct(l_in_);
    u_ = E_.cwiseProduct(u_in_);
    std::vector<detail::QpRowType> old = type_;
    detail::qpRowTypes(l_, u_, type_);
    if (old != type_) {
      setRhoVector();
      updateKktRho();
    }
    return true;
  }

  bool updateLinearCostImpl(const Eigen::VectorXd& q) {
    if (!ready()) return false;
    if (q.size() != n_) return fail(detail::cat("q: expected size ", n_, ", got ", q.size()));
    std::string bad = detail::qpValidateProblem(P_in_, q, A_in_, l_in_, u_in_);
    if (!bad.empty()) return fail(bad);
    q_in_ = q;
    if (settings_.method != QpMethod::Admm) {
      // No factorization is kept between interior-point solves: re-equilibrate, so that the cost scaling follows
      // q (an SCO penalty increase multiplies parts of q by 10; a stale cost scale made the interior point diverge).
      rescale();
      return true;
    }
    q_ = c_ * D_.cwiseProduct(q_in_);
    return true;
  }

  bool updateMatricesImpl(const Eigen::SparseMatrix<double>& P, const Eigen::SparseMatrix<double>& A) {
    if (!ready()) return false;
    if (A.rows() != m_) return fail(detail::cat("A: expected ", m_, " rows, got ", A.rows()));
    std::string bad = detail::qpValidateProblem(P, q_in_, A, l_in_, u_in_);
    if (!bad.empty()) return fail(bad);
    P_in_ = P.triangularView<Eigen::Upper>();
    P_in_.makeCompressed();
    psd_error_ = psd_.check(P_in_);
    A_in_ = A;
    A_in_.makeCompressed();
    rescale();
    return true;
  }

  bool warmStartImpl(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    if (!valid_) return false;
    if (x.size() != n_ || y.size() != m_ || !x.allFinite() || !y.allFinite()) return false;
    setIterate(x, y);
    warm_pending_ = true;
    return true;
  }

  // QpSolver::solve(): dispatch to QpSettings::method, then judge() on the unscaled problem.
  QpResult solveImpl() {
    const auto t0 = std::chrono::steady_clock::now();
    QpResult res;
    res.method = settings_.method;
    res.setup_time = setup_time_;
    setup_time_ = 0.0;
    if (refuseToSolve(res)) return finish(res, t0);
    startIterate();
    if (settings_.method == QpMethod::ProximalInteriorPoint) {
      solvePipm(res, t0);
      return finish(res, t0);
    }
    std::string prefix;
    if (settings_.method == QpMethod::InteriorPoint && m_ > 0) {
      if (solveIpm(res, t0)) return finish(res, t0);
      if (activityCertificate(res)) return finish(res, t0);  // before ADMM: a certificate without iterating
      if (!settings_.admm_fallback) {
        ipmNotConverged(res);
        return finish(res, t0);
      }
      prefix = detail::cat("ADMM fallback after the interior point did not converge in ", ipm_last_iterations_,
                           " iterations: ");
    } else if (settings_.method == QpMethod::InteriorPoint) {
      prefix = "ADMM (the interior point needs at least one constraint row): ";
    }
    res.method = QpMethod::Admm;
    solveAdmm(res, t0);
    if (!prefix.empty()) res.reason = prefix + res.reason;
    if (settings_.method == QpMethod::InteriorPoint && m_ > 0) res.interior_point_iterations = ipm_last_iterations_;
    return finish(res, t0);
  }


  // solve() cannot start (not set up, P not positive semidefinite, KKT factorization failed): fill res and say so.
  bool refuseToSolve(QpResult& res) {
    if (!valid_) {
      res.status = QpStatus::InvalidInput;
      res.reason = error_.empty() ? "solver not set up" : error_;
      return true;
    }
    factorizations_in_solve_ = 0;
    if (!psd_error_.empty()) {
      res.status = QpStatus::NonConvex;
      res.reason = psd_error_;
      return true;
    }
    if (!factor_ok_) {
      res.status = QpStatus::NonConvex;
      res.reason = factor_error_;
      return true;
    }
    return false;
  }

  // After a non-converged interior point, before its ADMM fallback (which needs hundreds of iterations for a
  // certificate): a row whose activity range over the bounds that the single-nonzero rows give misses its own
  // bounds (detail::QpActivityCheck) is a primal infeasibility certificate found without iterating, as with an SCO
  // subproblem whose linearized rows cannot be met within its trust box. True (res filled) when that certificate
  // passes the same check on the unscaled data as the methods' certificates. Not run on the way to a solution, so
  // a solve that converges pays nothing for it.
  bool activityCertificate(QpResult& res) {
    if (m_ == 0) return false;
    std::string why;
    Eigen::VectorXd& y = activity_y_;
    if (!activity_.run(A_in_, l_in_, u_in_, y, why)) return false;
    if (!detail::qpCheckPrimalCertificate(A_in_, l_in_, u_in_, y, settings_.eps_prim_inf, detail::kQpCertificateRadius))
      return false;
    res.status = QpStatus::PrimalInfeasible;
    res.reason = detail::cat("interior point did not converge in ", ipm_last_iterations_,
                             " iterations; the activity test found a primal infeasibility certificate (", why,
                             "; y holds it; checked on the unscaled data)");
    res.iterations = res.interior_point_iterations = ipm_last_iterations_;
    res.factorizations = factorizations_in_solve_;
    res.x = Eigen::VectorXd::Zero(n_);
    res.y = y / y.lpNorm<Eigen::Infinity>();
    return true;
  }

  // The starting iterate of solve(): the pending warm start, else the previous solution (warm_start), else zero.
  void startIterate() {
    if (!(warm_pending_ || (settings_.warm_start && have_iterate_))) {
      x_.setZero(n_);
      z_.setZero(m_);
      y_.setZero(m_);
    }
    warm_pending_ = false;
    have_iterate_ = true;
  }

  // The proximal interior point (detail::QpPipm) on the scaled problem; its best iterate becomes the solver's
  // iterate, a certificate is returned as it is (judge() checks it again).
  void solvePipm(QpResult& res, std::chrono::steady_clock::time_point t0) {
    detail::QpPipmOptions o;
    o.eps_abs = settings_.eps_abs, o.eps_rel = settings_.eps_rel;
    o.eps_gap_abs = gapAbs(), o.eps_gap_rel = gapRel();
    o.eps_prim_inf = settings_.eps_prim_inf, o.eps_dual_inf = settings_.eps_dual_inf;
    o.max_iter = settings_.prox_max_iter;
    o.time_limit = settings_.time_limit;
    o.t0 = t0;
    if (settings_.callback) {
      o.log = [this](int it, double prim, double dual, double gap, double mu, double step) {
        QpIterationLog e;
        e.method = QpMethod::ProximalInteriorPoint;
        e.iteration = it, e.primal_residual = prim, e.dual_residual = dual, e.gap = gap, e.mu = mu, e.step = step;
        settings_.callback(e);
      };
    }
    const detail::QpPipmOutput out = pipm_.solve(Pu_, q_, A_, l_, u_, type_, D_, E_, c_, o);
    numeric_count_ += out.factorizations;
    factorizations_in_solve_ += out.factorizations;
    res.factorizations = factorizations_in_solve_;
    res.iterations = res.interior_point_iterations = out.iterations;
    res.x = D_.cwiseProduct(out.x);
    res.y = E_.cwiseProduct(out.y) / c_;
    switch (out.exit) {
      case detail::QpPipmExit::Solved:
        res.status = QpStatus::Solved;
        res.reason = "proximal interior point: residuals and duality gap below tolerance";
        break;
      case detail::QpPipmExit::MaxIterations:
        res.status = QpStatus::MaxIterations;
        res.reason = detail::cat("proximal interior point: iteration limit prox_max_iter = ", settings_.prox_max_iter,
                                 " reached");
        break;
      case detail::QpPipmExit::Stalled:
        res.status = QpStatus::MaxIterations;
        res.reason = detail::cat("proximal interior point: stalled (no halving of the worst residual-to-tolerance ratio "
                                 "in ", kQpPipmStallIterations, " iterations) after ", out.iterations, " iterations");
        break;
      case detail::QpPipmExit::TimeLimit:
        res.status = QpStatus::TimeLimit;
        res.reason = detail::cat("time limit ", settings_.time_limit, " s reached after ", out.iterations,
                                 " proximal interior-point iterations");
        break;
      case detail::QpPipmExit::PrimalInfeasible:
        res.status = QpStatus::PrimalInfeasible;
        res.reason = "primal infeasibility certificate found (y holds it; checked on the unscaled data)";
        res.y = out.certificate;
        have_iterate_ = false;
        return;
      case detail::QpPipmExit::DualInfeasible:
        res.status = QpStatus::DualInfeasible;
        res.reason = "dual infeasibility certificate found: the objective is unbounded below along x (checked on the "
                     "unscaled data)";
        res.x = out.certificate;
        have_iterate_ = false;
        return;
      case detail::QpPipmExit::NumericalFailure:
        res.status = QpStatus::MaxIterations;
        res.reason = detail::cat("proximal interior point: the Newton system could not be factorized or solved after ",
                                 out.iterations, " iterations, even with the largest regularization");
        break;
    }
    x_ = out.x;
    y_ = out.y;
    z_ = (A_ * x_).cwiseMax(l_).cwiseMin(u_);
    if (out.exit == detail::QpPipmExit::Stalled || out.exit == detail::QpPipmExit::MaxIterations ||
        out.exit == detail::QpPipmExit::NumericalFailure)
      polishStalledPipm(res);
  }

  // A stalled proximal interior point (a degenerate LP whose dual residual stays along a near-null direction of
  // the regularized Newton matrix) may end at a point whose active set is right (MIPLIB's p0201, nw460): the
  // active-set polish (QpAdmm::polish(), from that point) then solves the KKT system on it exactly. Its point
  // replaces the interior point's only when its primal and dual residuals meet the tolerances (on Netlib's finnis
  // the guessed set is degenerate and it is rejected); judge() then decides the status from the recomputed
  // residuals and gap, as for every result.
  void polishStalledPipm(QpResult& res) {
    if (m_ == 0) return;
    Eigen::VectorXd xp, zp, yp;
    Residuals rp;
    if (!polish(xp, zp, yp, rp) || !(rp.prim <= rp.eps_prim && rp.dual <= rp.eps_dual)) return;
    x_ = xp, z_ = zp, y_ = yp;
    res.x = D_.cwiseProduct(xp);
    res.y = E_.cwiseProduct(yp) / c_;
    res.polished = true;
    res.reason += "; the active-set polish from its last point met the residual tolerances";
  }

  // QpMethod::InteriorPoint without its fallback: its last iterate and a status that says it did not converge.
  void ipmNotConverged(QpResult& res) {
    res.status = QpStatus::MaxIterations;
    res.reason = detail::cat("interior point did not converge in ", ipm_last_iterations_,
                             " iterations (stalled, iteration limit or a failed factorization; admm_fallback is off)");
    res.x = ipm_last_x_;
    res.y = ipm_last_y_;
    res.iterations = res.interior_point_iterations = ipm_last_iterations_;
    res.factorizations = factorizations_in_solve_;
  }

  QpResult finish(QpResult& res, std::chrono::steady_clock::time_point t0) {
    judge(res);
    res.solve_time = secondsSince(t0);
    res.run_time = res.setup_time + res.solve_time;
    return std::move(res);
  }

  // The verdict on the unscaled problem (QpStatus::Solved's definition): certificates are checked again (a
  // rejected one becomes MaxIterations); otherwise y loses wrong-signed entries on infinite bounds, the residuals,
  // gap and objective are recomputed, and Solved / SolvedInaccurate / MaxIterations follow from them (TimeLimit
  // stays, with the recomputed values).
  void judge(QpResult& res) const {
    if (res.status == QpStatus::InvalidInput || res.status == QpStatus::NonConvex) return;
    if (res.status == QpStatus::PrimalInfeasible || res.status == QpStatus::DualInfeasible) {
      judgeCertificate(res);
      return;
    }
    if (res.x.size() != n_ || res.y.size() != m_ || !res.x.allFinite() || !res.y.allFinite()) {
      if (res.status != QpStatus::TimeLimit) {
        res.status = QpStatus::MaxIterations;
        res.reason += "; no finite iterate";
      }
      return;
    }
    for (Eigen::Index i = 0; i < m_; ++i) {
      if (res.y[i] > 0 && std::isinf(u_in_[i])) res.y[i] = 0.0;
      if (res.y[i] < 0 && std::isinf(l_in_[i])) res.y[i] = 0.0;
    }
    // work vectors kept between solves (no allocation per solve on the SCO's many small QPs)
    Eigen::VectorXd &Px = judge_px_, &Ax = judge_ax_, &Aty = judge_aty_, &z = judge_z_;
    Px.noalias() = P_in_.selfadjointView<Eigen::Upper>() * res.x;
    Ax.noalias() = A_in_ * res.x;
    Aty.noalias() = A_in_.transpose() * res.y;
    z = Ax.cwiseMax(l_in_).cwiseMin(u_in_);
    double support = 0.0;
    for (Eigen::Index i = 0; i < m_; ++i) support += res.y[i] > 0 ? u_in_[i] * res.y[i] : (res.y[i] < 0 ? l_in_[i] * res.y[i] : 0.0);
    const double xPx = res.x.dot(Px), qx = q_in_.dot(res.x);
    const double prim = m_ > 0 ? (Ax - z).lpNorm<Eigen::Infinity>() : 0.0;
    const double dual = (Px + q_in_ + Aty).lpNorm<Eigen::Infinity>();  // no temporary: a fused expression
    const double gap = std::abs(xPx + qx + support);
    res.primal_residual = prim, res.dual_residual = dual, res.gap = gap;
    res.objective = 0.5 * xPx + qx;
    auto inf = [](const Eigen::VectorXd& v) { return v.size() > 0 ? v.lpNorm<Eigen::Infinity>() : 0.0; };
    const double tp = settings_.eps_abs + settings_.eps_rel * std::max(inf(Ax), inf(z));
    const double td = settings_.eps_abs + settings_.eps_rel * std::max({inf(Px), inf(Aty), inf(q_in_)});
    const double tg = gapAbs() + gapRel() * std::max({std::abs(xPx), std::abs(qx), std::abs(support)});
    auto ratio = [](double v, double t) { return t > 0 ? v / t : (v > 0 ? std::numeric_limits<double>::infinity() : 0.0); };
    const double score = std::max({ratio(prim, tp), ratio(dual, td), ratio(gap, tg)});
    if (res.status == QpStatus::TimeLimit || res.status == QpStatus::Stopped) return;
    // the message only when the verdict differs from the method's (formatting costs more than the check itself)
    auto check = [&]() {
      return detail::cat("unscaled check: primal residual ", prim, " (tolerance ", tp, "), dual residual ", dual,
                         " (", td, "), gap ", gap, " (", tg, ")");
    };
    if (score <= 1.0) {
      if (res.status != QpStatus::Solved) res.reason += "; yet the " + check() + " meets every tolerance";
      res.status = QpStatus::Solved;
    } else if (score <= settings_.inaccurate_factor) {
      if (res.status == QpStatus::Solved) res.reason += "; but the " + check() + ": within inaccurate_factor";
      else res.reason += "; " + check();
      res.status = QpStatus::SolvedInaccurate;
    } else {
      if (res.status == QpStatus::Solved || res.status == QpStatus::SolvedInaccurate)
        res.reason += "; but the " + check() + ": not solved";
      else res.reason += "; " + check();
      res.status = QpStatus::MaxIterations;
    }
  }

  // A certificate checked on the unscaled data (detail::qpCheckPrimalCertificate / qpCheckDualCertificate, with
  // the tolerances eps_prim_inf / eps_dual_inf); a rejected one is not returned as infeasibility.
  void judgeCertificate(QpResult& res) const {
    bool ok = false;
    if (res.status == QpStatus::PrimalInfeasible) {
      // the certificate returned is the one checked: a sign on a side without a bound (a method's round-off,
      // ~1e-12) would make its support function infinite, so it is zeroed here as the check does
      if (res.y.size() == l_in_.size())
        for (Eigen::Index i = 0; i < res.y.size(); ++i)
          if ((res.y[i] > 0 && std::isinf(u_in_[i])) || (res.y[i] < 0 && std::isinf(l_in_[i]))) res.y[i] = 0.0;
      ok = detail::qpCheckPrimalCertificate(A_in_, l_in_, u_in_, res.y, settings_.eps_prim_inf,
                                            (res.method == QpMethod::Admm ? detail::kQpAdmmCertificateRadius : detail::kQpCertificateRadius) *
                                                std::max(1.0, res.x.size() == n_ ? res.x.lpNorm<Eigen::Infinity>() : 1.0));
    } else {
      ok = detail::qpCheckDualCertificate(P_in_, q_in_, A_in_, l_in_, u_in_, res.x, settings_.eps_dual_inf, 0.0, 0.0);
    }
    if (!ok) {
      res.reason = detail::cat(toString(res.status), " certificate rejected by the check on the unscaled data (",
                               res.reason, ")");
      res.status = QpStatus::MaxIterations;
    }
  }

  bool ready() {
    if (!valid_) {
      if (error_.empty()) error_ = "solver not set up";
      return false;
    }
    return true;
  }

  bool fail(const std::string& why) {
    valid_ = false;
    error_ = why;
    return false;
  }

  bool validateSettings() {
    const std::string bad = validateQpSettings(settings_);
    return bad.empty() ? true : fail(bad);
  }

  // rebuild() keeping the current iterate (in unscaled units) for warm starting.
  void rescale() {
    Eigen::VectorXd xu, yu;
    const bool had = have_iterate_;
    if (had) {
      xu = D_.cwiseProduct(x_);
      yu = E_.cwiseProduct(y_) / c_;
    }
    rebuild();
    if (had) setIterate(xu, yu);
  }

  // Scale the stored unscaled data; with ADMM assemble the KKT matrix and factorize it (symbolic analysis only when
  // the pattern changed).
  void rebuild() {
    Pu_ = P_in_;
    A_ = A_in_;
    q_ = q_in_;
    detail::qpRuizEquilibrate(Pu_, q_, A_, settings_.scaling_iterations, D_, E_, c_);
    l_ = E_.cwiseProduct(l_in_);
    u_ = E_.cwiseProduct(u_in_);
    detail::qpRowTypes(l_, u_, type_);
    setRhoVector();
    // The interior points factorize their own systems: ADMM's KKT matrix is assembled (and ordered) only when
    // ADMM or the polish first needs it (ensureKkt()).
    kkt_pending_ = true;
    if (settings_.method == QpMethod::Admm) {
      ensureKkt();
      analyzeAdmm();
    }
    if (settings_.method == QpMethod::Admm) {
      factorize();
    } else {
      admm_stale_ = true;  // the interior point factorizes its own values; ADMM factorizes on demand
      factor_ok_ = true;
    }
  }

  bool valid_ = false;
  std::string error_;
  detail::QpPsdCheck psd_;   // P >= 0 test, cached per matrix
  std::string psd_error_;    // its verdict for the loaded P ("" = PSD)
  detail::QpPipm pipm_;      // the proximal interior point (keeps its symbolic analysis)
  detail::QpActivityCheck activity_;  // the presolve infeasibility test (work arrays)
  Eigen::VectorXd activity_y_;        // its certificate
  double setup_time_ = 0.0;  // setup and update time since the last solve
  mutable Eigen::VectorXd judge_px_, judge_ax_, judge_aty_, judge_z_;  // work vectors of judge()
};

}  // namespace vkc::detail

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
