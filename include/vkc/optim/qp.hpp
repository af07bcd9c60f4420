/// @file
/// @brief A self-contained sparse convex QP solver: the front door (problem, settings, result, QpSolver).
///
/// Solves
/// \f[ \min_x \tfrac12 x^\top P x + q^\top x \quad \text{s.t.} \quad l \le A x \le u, \f]
/// with \f$P \succeq 0\f$, by one of three methods (QpSettings::method):
/// - QpMethod::ProximalInteriorPoint (the default for general use): a proximal primal-dual interior point in the
///   manner of PIQP (detail/qp_pipm.hpp), robust to degenerate, rank-deficient and equality-only problems;
/// - QpMethod::InteriorPoint: a Mehrotra interior point on a reduced KKT system, fast on the planner's subproblems
///   (the SCO's method), with an optional ADMM fallback (QpSettings::admm_fallback);
/// - QpMethod::Admm: the ADMM iteration of Stellato et al. (OSQP, 2020) with Ruiz equilibration, adaptive
///   \f$\rho\f$, warm start, certificates and polishing.
///
/// Whatever the method, the status is judged on the unscaled problem (see QpStatus::Solved): Solved means that the
/// absolute primal and dual residuals and the absolute duality gap meet eps_abs + eps_rel * scale, and an
/// infeasibility status comes with a certificate checked on the unscaled data. QpResult::method names the method
/// that produced the result. The sparse LDL' factorization is detail/qp_ldl.hpp.
#pragma once

#include "vkc/core/exceptions.hpp"
#include "vkc/optim/detail/qp_impl.hpp"
#include "vkc/optim/detail/qp_pipm.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX-512 packet reductions (-march=native).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace vkc {

/// @brief Bounds whose magnitude reaches this value are infinite; `std::numeric_limits<double>::infinity()` works too.
inline constexpr double kQpInfinity = detail::kQpInf;

/// @brief Outcome of a QP solve.
enum class QpStatus {
  /// The recomputed, unscaled absolute residuals and duality gap meet their tolerances:
  /// \f$\|Ax - \Pi_{[l,u]}(Ax)\|_\infty \le \epsilon_a + \epsilon_r \max(\|Ax\|_\infty, \|\Pi(Ax)\|_\infty)\f$,
  /// \f$\|Px + q + A^\top y\|_\infty \le \epsilon_a + \epsilon_r \max(\|Px\|_\infty, \|A^\top y\|_\infty,
  /// \|q\|_\infty)\f$ and \f$|x^\top P x + q^\top x + u^\top y_+ + l^\top y_-| \le \epsilon_{g,a} +
  /// \epsilon_{g,r} \max(|x^\top P x|, |q^\top x|, |u^\top y_+ + l^\top y_-|)\f$ (infinite bounds skipped).
  Solved,
  /// Stopped (iteration limit or stall) with residuals and gap within `inaccurate_factor` times the tolerances.
  SolvedInaccurate,
  PrimalInfeasible,  ///< a primal infeasibility certificate was found (returned in QpResult::y).
  DualInfeasible,    ///< a dual infeasibility certificate (unbounded direction) was found (in QpResult::x).
  MaxIterations,     ///< iteration limit reached without convergence.
  NonConvex,         ///< P is not positive semidefinite (QpResult::reason names the failing diagonal entry or
                     ///< pivot), or the KKT matrix has the wrong inertia.
  InvalidInput,      ///< the data or the settings are malformed; QpResult::reason names the item.
  TimeLimit          ///< QpSettings::time_limit reached before convergence (QpResult::x holds the last iterate).
};

/// @brief Human-readable name of a QP status.
/// @param status the status.
/// @return a static string such as "Solved".
inline const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "Solved";
    case QpStatus::SolvedInaccurate: return "SolvedInaccurate";
    case QpStatus::PrimalInfeasible: return "PrimalInfeasible";
    case QpStatus::DualInfeasible: return "DualInfeasible";
    case QpStatus::MaxIterations: return "MaxIterations";
    case QpStatus::NonConvex: return "NonConvex";
    case QpStatus::InvalidInput: return "InvalidInput";
    case QpStatus::TimeLimit: return "TimeLimit";
  }
  return "Unknown";
}

/// @brief Algorithm used by QpSolver::solve().
enum class QpMethod {
  Admm,           ///< OSQP-style ADMM (cheap iterations, many of them; infeasibility certificates).
  InteriorPoint,  ///< primal-dual interior point (Mehrotra predictor-corrector) on a reduced KKT system; accurate in
                  ///< a few tens of factorizations; the SCO's method; ADMM after it when QpSettings::admm_fallback.
  ProximalInteriorPoint  ///< proximal interior point after PIQP (detail/qp_pipm.hpp): the default; robust to
                         ///< degenerate, rank-deficient, equality-only and badly scaled problems; never falls back.
};

/// @brief Human-readable name of a QP method.
/// @param method the method.
/// @return a static string such as "ProximalInteriorPoint".
inline const char* toString(QpMethod method) {
  switch (method) {
    case QpMethod::Admm: return "Admm";
    case QpMethod::InteriorPoint: return "InteriorPoint";
    case QpMethod::ProximalInteriorPoint: return "ProximalInteriorPoint";
  }
  return "Unknown";
}

/// @brief One line of the per-iteration log (QpSettings::callback), unscaled residuals of the iterate.
struct QpIterationLog {
  QpMethod method = QpMethod::ProximalInteriorPoint;  ///< the method iterating.
  int iteration = 0;            ///< iteration of that method (1 = the first).
  double primal_residual = 0;   ///< \f$\|Ax - \Pi(Ax)\|_\infty\f$ (interior points) or \f$\|Ax - z\|_\infty\f$ (ADMM).
  double dual_residual = 0;     ///< \f$\|Px + q + A^\top y\|_\infty\f$.
  double gap = 0;               ///< duality gap \f$|x^\top P x + q^\top x + u^\top y_+ + l^\top y_-|\f$ (NaN: not computed).
  double mu = 0;                ///< barrier parameter (interior points, scaled) or \f$\rho\f$ (ADMM).
  double step = 0;              ///< step length (interior points; 1 for ADMM).
};

/// @brief Data of the QP \f$\min \tfrac12 x^\top P x + q^\top x\f$ s.t. \f$l \le Ax \le u\f$.
///
/// `P` may be given either as the full symmetric matrix or as its upper triangle only: if `P` stores any entry
/// strictly below the diagonal it must be symmetric (checked to 1e-9 relative), and in both cases only the upper
/// triangle is read. Bounds may be \f$\pm\infty\f$ (or \f$\pm\f$kQpInfinity); \f$l_i = u_i\f$ makes row i an equality.
struct QpProblem {
  Eigen::SparseMatrix<double> P;  ///< n x n positive semidefinite cost Hessian (upper triangle or full symmetric).
  Eigen::VectorXd q;              ///< n linear cost coefficients; its size defines n.
  Eigen::SparseMatrix<double> A;  ///< m x n constraint matrix (m may be 0).
  Eigen::VectorXd l;              ///< m lower bounds (-infinity allowed).
  Eigen::VectorXd u;              ///< m upper bounds (+infinity allowed).
};

/// @brief Settings of the ADMM QP solver; defaults follow OSQP.
struct QpSettings {
  double rho = 0.1;                    ///< initial ADMM step \f$\rho\f$ for inequality rows (adaptive_rho retunes it).
  double sigma = 1e-6;                 ///< regularization \f$\sigma\f$ of the x-block (keeps the KKT quasi-definite).
  double alpha = 1.6;                  ///< relaxation parameter, in (0, 2); 1 turns relaxation off.
  /// Absolute tolerance of the primal and dual residuals and (unless eps_gap_abs is set) of the duality gap. The
  /// default 1e-6 with eps_rel = 0 makes Solved mean residuals and gap below 1e-6 in the problem's own units, for
  /// every method; ADMM (OSQP's defaults: 1e-3 and 1e-3) needs looser values to be fast.
  double eps_abs = 1e-6;
  double eps_rel = 0.0;                ///< relative tolerance (times the scale of each quantity, QpStatus::Solved).
  double eps_prim_inf = 1e-4;          ///< tolerance of the primal infeasibility certificate (raise it to detect sooner).
  double eps_dual_inf = 1e-4;          ///< tolerance of the dual infeasibility certificate.
  int max_iter = 4000;                 ///< maximum number of ADMM iterations per solve (raise it on MaxIterations).
  int check_termination = 25;          ///< residuals and certificates are checked every this many iterations.
  bool adaptive_rho = true;            ///< adapt \f$\rho\f$ from the ratio of the residuals.
  int adaptive_rho_interval = 25;      ///< iterations between \f$\rho\f$ updates (multiple of check_termination is best).
  double adaptive_rho_tolerance = 5.0; ///< a new \f$\rho\f$ is adopted only when it changes by more than this factor.
  double rho_min = 1e-6;               ///< smallest \f$\rho\f$ (also used for free rows).
  double rho_max = 1e6;                ///< largest \f$\rho\f$.
  double rho_eq_factor = 1e3;          ///< equality rows use rho_eq_factor times \f$\rho\f$.
  int scaling_iterations = 10;         ///< passes of Ruiz equilibration (0 disables scaling; more for badly scaled data).
  /// Start each solve from the previous solution (else from zero); turn off when successive problems are unrelated.
  bool warm_start = true;
  /// Polish the solution by solving the KKT system on the guessed active set; turn on when an accurate solution or
  /// active set matters (one factorization per pass).
  bool polish = false;
  double polish_delta = 1e-6;          ///< regularization of the polishing KKT system.
  int polish_refine_iter = 3;          ///< iterative-refinement steps of the polishing solve.
  int polish_passes = 8;               ///< active-set corrections of the polishing guess (1 = OSQP's single solve).
  double inaccurate_factor = 10.0;     ///< SolvedInaccurate when residuals are within this factor of the tolerances.
  /// Algorithm of solve(): QpMethod::ProximalInteriorPoint for general use (hard, degenerate or badly scaled data),
  /// QpMethod::InteriorPoint for the planner's nearly linear subproblems, QpMethod::Admm for large
  /// well-conditioned ones and cheap warm-started re-solves.
  QpMethod method = QpMethod::ProximalInteriorPoint;
  int ipm_max_iter = 60;               ///< iteration limit of QpMethod::InteriorPoint (before the ADMM fallback).
  /// QpMethod::InteriorPoint only: when it does not converge, run ADMM (QpResult::method then says Admm and the
  /// reason starts with "ADMM fallback"); false returns the interior point's own status.
  bool admm_fallback = true;
  int prox_max_iter = 200;             ///< iteration limit of QpMethod::ProximalInteriorPoint.
  /// Absolute tolerance of the duality gap; a negative value means "eps_abs" (see QpStatus::Solved).
  double eps_gap_abs = -1.0;
  /// Relative tolerance of the duality gap; a negative value means "eps_rel".
  double eps_gap_rel = -1.0;
  /// Optional per-iteration log (the verbose output of other solvers): called once per iteration of the interior
  /// points, once per termination check of ADMM. It must not throw.
  std::function<void(const QpIterationLog&)> callback;
  /// Interior point: besides the residual tests, exit only when the complementarity gap \f$\sum_i s_i\lambda_i\f$
  /// (unscaled) is below ipm_gap_tolerance \f$(1 + |f|)\f$, f the objective value (> 0).
  double ipm_gap_tolerance = 1e-6;
  /// Wall-time limit of one solve() call in seconds (> 0; +infinity: none). ADMM reads the clock every
  /// kQpTimeCheckInterval iterations, the interior points once per iteration; setup and updates are not counted.
  double time_limit = std::numeric_limits<double>::infinity();
};

/// @brief ADMM iterations between two clock readings when QpSettings::time_limit is finite.
inline constexpr int kQpTimeCheckInterval = 8;

/// @brief Check every field of a QpSettings.
///
/// Rules: rho, sigma, polish_delta, ipm_gap_tolerance finite and > 0; alpha in (0, 2); eps_abs, eps_rel finite and
/// >= 0, not both 0; eps_prim_inf, eps_dual_inf finite and > 0; max_iter, check_termination, adaptive_rho_interval,
/// polish_passes, ipm_max_iter, prox_max_iter >= 1; eps_gap_abs, eps_gap_rel finite (negative: eps_abs, eps_rel;
/// not both 0 after that); scaling_iterations, polish_refine_iter >= 0; adaptive_rho_tolerance,
/// rho_eq_factor, inaccurate_factor finite and >= 1; 0 < rho_min <= rho_max (rho_max may be +infinity); method one
/// of the QpMethod values; time_limit > 0 (+infinity allowed). QpSolver::setup() applies the same test.
/// @param settings the settings to check.
/// @param prefix prepended to the field name in the message (e.g. "options.sco.qp.").
/// @return an empty string when every field is valid, otherwise `<prefix><field>: expected ..., got <value>` for
///   the first invalid field.
inline std::string validateQpSettings(const QpSettings& settings, const std::string& prefix = "settings.") {
  const QpSettings& s = settings;
  auto bad = [&](const char* name, double v, const char* expected) {
    return detail::cat(prefix, name, ": expected ", expected, ", got ", v);
  };
  auto posFinite = [](double v) { return v > 0 && std::isfinite(v); };
  auto nonNegFinite = [](double v) { return v >= 0 && std::isfinite(v); };
  auto atLeastOne = [](double v) { return v >= 1 && std::isfinite(v); };
  if (!posFinite(s.rho)) return bad("rho", s.rho, "a finite value > 0");
  if (!posFinite(s.sigma)) return bad("sigma", s.sigma, "a finite value > 0");
  if (!(s.alpha > 0 && s.alpha < 2)) return bad("alpha", s.alpha, "a value in (0, 2)");
  if (!nonNegFinite(s.eps_abs)) return bad("eps_abs", s.eps_abs, "a finite value >= 0");
  if (!nonNegFinite(s.eps_rel)) return bad("eps_rel", s.eps_rel, "a finite value >= 0");
  if (s.eps_abs == 0 && s.eps_rel == 0) return bad("eps_abs", s.eps_abs, "eps_abs or eps_rel > 0");
  if (!posFinite(s.eps_prim_inf)) return bad("eps_prim_inf", s.eps_prim_inf, "a finite value > 0");
  if (!posFinite(s.eps_dual_inf)) return bad("eps_dual_inf", s.eps_dual_inf, "a finite value > 0");
  if (s.max_iter < 1) return bad("max_iter", s.max_iter, ">= 1");
  if (s.check_termination < 1) return bad("check_termination", s.check_termination, ">= 1");
  if (s.adaptive_rho_interval < 1) return bad("adaptive_rho_interval", s.adaptive_rho_interval, ">= 1");
  if (!atLeastOne(s.adaptive_rho_tolerance))
    return bad("adaptive_rho_tolerance", s.adaptive_rho_tolerance, "a finite value >= 1");
  if (!(s.rho_min > 0 && s.rho_min <= s.rho_max)) return bad("rho_min", s.rho_min, "0 < rho_min <= rho_max");
  if (!atLeastOne(s.rho_eq_factor)) return bad("rho_eq_factor", s.rho_eq_factor, "a finite value >= 1");
  if (s.scaling_iterations < 0) return bad("scaling_iterations", s.scaling_iterations, ">= 0");
  if (!posFinite(s.polish_delta)) return bad("polish_delta", s.polish_delta, "a finite value > 0");
  if (s.polish_refine_iter < 0) return bad("polish_refine_iter", s.polish_refine_iter, ">= 0");
  if (s.polish_passes < 1) return bad("polish_passes", s.polish_passes, ">= 1");
  if (!atLeastOne(s.inaccurate_factor)) return bad("inaccurate_factor", s.inaccurate_factor, "a finite value >= 1");
  if (s.method != QpMethod::Admm && s.method != QpMethod::InteriorPoint && s.method != QpMethod::ProximalInteriorPoint)
    return bad("method", static_cast<int>(s.method),
               "QpMethod::Admm (0), QpMethod::InteriorPoint (1) or QpMethod::ProximalInteriorPoint (2)");
  if (s.prox_max_iter < 1) return bad("prox_max_iter", s.prox_max_iter, ">= 1");
  if (!(s.eps_gap_abs < 0 || std::isfinite(s.eps_gap_abs)))
    return bad("eps_gap_abs", s.eps_gap_abs, "a finite value >= 0 (negative: eps_abs)");
  if (!(s.eps_gap_rel < 0 || std::isfinite(s.eps_gap_rel)))
    return bad("eps_gap_rel", s.eps_gap_rel, "a finite value >= 0 (negative: eps_rel)");
  if (std::isnan(s.eps_gap_abs)) return bad("eps_gap_abs", s.eps_gap_abs, "a number");
  if (std::isnan(s.eps_gap_rel)) return bad("eps_gap_rel", s.eps_gap_rel, "a number");
  if ((s.eps_gap_abs < 0 ? s.eps_abs : s.eps_gap_abs) == 0 && (s.eps_gap_rel < 0 ? s.eps_rel : s.eps_gap_rel) == 0)
    return bad("eps_gap_abs", s.eps_gap_abs, "eps_gap_abs or eps_gap_rel > 0 (after defaulting to eps_abs, eps_rel)");
  if (s.ipm_max_iter < 1) return bad("ipm_max_iter", s.ipm_max_iter, ">= 1");
  if (!posFinite(s.ipm_gap_tolerance)) return bad("ipm_gap_tolerance", s.ipm_gap_tolerance, "a finite value > 0");
  if (!(s.time_limit > 0)) return bad("time_limit", s.time_limit, "a value > 0 in seconds (+infinity: no limit)");
  return {};
}

/// @brief Result of a QP solve (all quantities in the original, unscaled units).
struct QpResult {
  QpStatus status = QpStatus::InvalidInput;  ///< outcome.
  std::string reason;          ///< human-readable explanation of the status.
  QpMethod method = QpMethod::ProximalInteriorPoint;  ///< the method that produced x and y (ADMM after a fallback).
  Eigen::VectorXd x;           ///< primal solution (or the normalized unbounded direction when DualInfeasible).
  Eigen::VectorXd y;           ///< dual solution, y > 0 on active upper bounds (or the certificate when PrimalInfeasible).
  int iterations = 0;          ///< iterations of `method` (the one that produced the result).
  int interior_point_iterations = 0;  ///< iterations of the interior point (either kind) in this solve.
  int admm_iterations = 0;     ///< ADMM iterations in this solve (the method, or its fallback).
  /// \f$\|Ax - \Pi_{[l,u]}(Ax)\|_\infty\f$, recomputed on the unscaled data (for a certificate: the method's value).
  double primal_residual = std::numeric_limits<double>::infinity();
  /// \f$\|Px + q + A^\top y\|_\infty\f$, recomputed on the unscaled data.
  double dual_residual = std::numeric_limits<double>::infinity();
  /// Duality gap \f$|x^\top P x + q^\top x + u^\top y_+ + l^\top y_-|\f$ (infinite bounds skipped), unscaled.
  double gap = std::numeric_limits<double>::infinity();
  double objective = std::numeric_limits<double>::quiet_NaN();       ///< \f$\tfrac12 x^\top P x + q^\top x\f$.
  double rho = 0.0;            ///< final \f$\rho\f$ (scaled problem).
  int factorizations = 0;      ///< numeric KKT factorizations performed during this solve.
  bool polished = false;       ///< true when the polished solution was accepted.
  double solve_time = 0.0;     ///< wall time of solve() in seconds.
  double setup_time = 0.0;     ///< wall time of the setup() or update that preceded this solve, in seconds.
  double run_time = 0.0;       ///< setup_time + solve_time.
};

}  // namespace vkc

// The methods, on the types above (these headers use them and are not for direct inclusion).
#include "vkc/optim/detail/qp_admm.hpp"
#include "vkc/optim/detail/qp_ipm.hpp"

namespace vkc {

/// @brief Sparse convex QP solver (three methods, QpSettings::method), with warm start and cheap data updates.
///
/// Typical use: `setup()` once, then `solve()`; after `updateBounds()` / `updateLinearCost()` ADMM's factorization is
/// reused; after `updateMatrices()` with an unchanged pattern only a numeric refactorization is done; the interior
/// points refactorize every iteration and keep their symbolic analyses while the pattern is unchanged. The methods
/// are detail::QpAdmm (detail/qp_admm.hpp) on the shared detail::QpCore, detail::QpIpm (detail/qp_ipm.hpp) on
/// QpAdmm, and detail::QpPipm (detail/qp_pipm.hpp); this class validates, scales, dispatches and judges.
/// No method throws on bad data: invalid input makes `solve()` return QpStatus::InvalidInput with the reason.
class QpSolver : private detail::QpIpm {
 public:
  /// @brief Load a problem: validate, equilibrate, assemble and factorize the KKT matrix.
  /// @param problem the QP data.
  /// @param settings solver settings.
  /// @return true on success; false when the input is invalid (see lastError(); solve() then returns InvalidInput).
  ///   P is tested for positive semidefiniteness here (one sparse LDL' of P, skipped when P is diagonally dominant or
  ///   unchanged since the last test); an indefinite P makes solve() return QpStatus::NonConvex naming the pivot.
  bool setup(const QpProblem& problem, const QpSettings& settings = QpSettings()) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = setupImpl(problem, settings);
    setup_time_ = secondsSince(t0);
    return ok;
  }

  /// @brief Replace the bounds; keeps the factorization unless a row changes between equality and inequality.
  /// @param l new lower bounds (size m).
  /// @param u new upper bounds (size m).
  /// @return true on success; false on invalid input (solve() then returns InvalidInput).
  bool updateBounds(const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = updateBoundsImpl(l, u);
    setup_time_ += secondsSince(t0);
    return ok;
  }

  /// @brief Replace the linear cost q (the scaling is kept by ADMM; the interior points re-equilibrate).
  /// @param q new linear cost (size n).
  /// @return true on success; false on invalid input.
  bool updateLinearCost(const Eigen::VectorXd& q) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = updateLinearCostImpl(q);
    setup_time_ += secondsSince(t0);
    return ok;
  }

  /// @brief Replace P and A (same dimensions). With an unchanged sparsity pattern the symbolic analysis is reused.
  ///
  /// The problem is re-equilibrated; the current iterate is kept (in unscaled units) for warm starting.
  /// @param P new cost Hessian (n x n, upper triangle or full symmetric).
  /// @param A new constraint matrix (m x n).
  /// @return true on success; false on invalid input.
  bool updateMatrices(const Eigen::SparseMatrix<double>& P, const Eigen::SparseMatrix<double>& A) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = updateMatricesImpl(P, A);
    setup_time_ += secondsSince(t0);
    return ok;
  }

 private:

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

 public:

  /// @brief Start the next solve from (x, y) instead of the previous solution (or zero).
  /// @param x primal guess (size n).
  /// @param y dual guess (size m).
  /// @return true on success; false when the sizes are wrong or values non-finite (the guess is then ignored).
  bool warmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    if (!valid_) return false;
    if (x.size() != n_ || y.size() != m_ || !x.allFinite() || !y.allFinite()) return false;
    setIterate(x, y);
    warm_pending_ = true;
    return true;
  }

  /// @brief Solve the loaded problem with QpSettings::method, then judge the result on the unscaled problem.
  ///
  /// ProximalInteriorPoint: solvePipm() (detail::QpPipm); when it stalls or stops at its iteration limit, the
  /// active-set polish from its last point, kept when it meets the residual tolerances (QpResult::polished).
  /// InteriorPoint (m > 0): the Mehrotra interior point, then
  /// ADMM only when it does not converge and QpSettings::admm_fallback is set. Admm: iterate (OSQP's steps), check
  /// termination (residuals and gap), certificates and \f$\rho\f$ every check_termination iterations, then polish
  /// when asked; when the interior point does not converge, an activity test (detail::QpActivityCheck) comes first
  /// and returns PrimalInfeasible when a row cannot be met within the bounds its single-variable rows give. Whatever
  /// ran, judge()
  /// recomputes the residuals and the gap on the unscaled data and sets the status (QpStatus::Solved only when all
  /// three meet their tolerances); certificates are checked there too.
  /// @return the result; never throws.
  QpResult solve() {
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

  /// @brief Change QpSettings::time_limit for the next solves (nothing else is redone).
  /// @param seconds the wall-time limit of one solve() call, > 0 (+infinity: none).
  /// @return true on success; false (limit unchanged) when seconds is not > 0 or is NaN.
  bool setTimeLimit(double seconds) {
    if (!(seconds > 0)) return false;
    settings_.time_limit = seconds;
    return true;
  }

  /// @brief The reason of the last failed setup/update, or an empty string.
  /// @return the message.
  const std::string& lastError() const { return error_; }

  /// @brief Number of variables n of the loaded problem.
  /// @return n (0 before a successful setup).
  Eigen::Index numVariables() const { return n_; }

  /// @brief Number of constraint rows m of the loaded problem.
  /// @return m.
  Eigen::Index numConstraints() const { return m_; }

  /// @brief Number of symbolic analyses (sparsity-pattern orderings) done since construction.
  /// @return the count; it stays constant across updates that keep the KKT pattern.
  int symbolicAnalyses() const { return symbolic_count_; }

  /// @brief Total number of numeric KKT factorizations since construction.
  /// @return the count.
  int numericFactorizations() const { return numeric_count_; }

 private:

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
                                 "in 40 iterations) after ", out.iterations, " iterations");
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
    if (res.status == QpStatus::TimeLimit) return;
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

  // Scale the stored unscaled data, assemble the KKT matrix and factorize it (symbolic analysis only when the
  // pattern changed).
  void rebuild() {
    Pu_ = P_in_;
    A_ = A_in_;
    q_ = q_in_;
    detail::qpRuizEquilibrate(Pu_, q_, A_, settings_.scaling_iterations, D_, E_, c_);
    l_ = E_.cwiseProduct(l_in_);
    u_ = E_.cwiseProduct(u_in_);
    detail::qpRowTypes(l_, u_, type_);
    setRhoVector();
    SpMat K;
    detail::qpAssembleKkt(Pu_, A_, settings_.sigma, rho_inv_, K);
    const bool same = analyzed_ && detail::qpSamePattern(K, K_);
    K_ = std::move(K);
    rho_diag_pos_.resize(static_cast<std::size_t>(m_));
    for (Eigen::Index i = 0; i < m_; ++i)
      rho_diag_pos_[static_cast<std::size_t>(i)] = K_.outerIndexPtr()[n_ + i + 1] - 1;
    if (!same) {
      analyzed_ = true;
      polish_analyzed_ = false;
      admm_analysis_pending_ = true;
    }
    // The interior point factorizes its own reduced system: ADMM's ordering is computed when ADMM first needs it.
    if (settings_.method == QpMethod::Admm) analyzeAdmm();  // the interior points factorize their own systems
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

/// @brief Solve one QP from a cold start.
/// @param problem the QP data.
/// @param settings solver settings.
/// @return the result (status InvalidInput with a reason for malformed data; never throws).
inline QpResult solveQp(const QpProblem& problem, const QpSettings& settings = QpSettings()) {
  QpSolver solver;
  if (!solver.setup(problem, settings)) {
    QpResult res;
    res.status = QpStatus::InvalidInput;
    res.reason = solver.lastError();
    return res;
  }
  return solver.solve();
}

}  // namespace vkc

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

