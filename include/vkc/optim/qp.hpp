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
#include "vkc/optim/detail/qp_ldl.hpp"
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

/// @brief ADMM solver for sparse convex QPs, with warm start and cheap data updates.
///
/// Typical use: `setup()` once, then `solve()`; after `updateBounds()` / `updateLinearCost()` the factorization is
/// reused; after `updateMatrices()` with an unchanged pattern only a numeric refactorization is done.
/// No method throws on bad data: invalid input makes `solve()` return QpStatus::InvalidInput with the reason.
class QpSolver {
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
  /// ProximalInteriorPoint: solvePipm() (detail::QpPipm). InteriorPoint (m > 0): the Mehrotra interior point, then
  /// ADMM only when it does not converge and QpSettings::admm_fallback is set. Admm: iterate (OSQP's steps), check
  /// termination (residuals and gap), certificates and \f$\rho\f$ every check_termination iterations, then polish
  /// when asked. Whatever ran, judge() recomputes the residuals and the gap on the unscaled data and sets the status
  /// (QpStatus::Solved only when all three meet their tolerances); certificates are checked there too.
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
  using SpMat = detail::QpSpMat;
  struct Residuals {
    double prim = std::numeric_limits<double>::infinity();
    double dual = std::numeric_limits<double>::infinity();
    double eps_prim = 0.0, eps_dual = 0.0;
    double prim_norm = 0.0, dual_norm = 0.0;  // normalizers (unscaled)
  };

  static double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
        res.reason = detail::cat("time limit ", settings_.time_limit, " s reached after ", res.iterations,
                                 " ADMM iterations (primal residual ", r.prim, ", dual residual ", r.dual, ")");
        return false;
      default:
        if (r.prim <= settings_.inaccurate_factor * r.eps_prim && r.dual <= settings_.inaccurate_factor * r.eps_dual) {
          res.status = QpStatus::SolvedInaccurate;
          res.reason = detail::cat("iteration limit ", settings_.max_iter,
                                   " reached; residuals within ", settings_.inaccurate_factor, "x the tolerances");
        } else {
          res.reason = detail::cat("iteration limit ", settings_.max_iter, " reached (primal residual ", r.prim,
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

  double gapAbs() const { return settings_.eps_gap_abs < 0 ? settings_.eps_abs : settings_.eps_gap_abs; }
  double gapRel() const { return settings_.eps_gap_rel < 0 ? settings_.eps_rel : settings_.eps_gap_rel; }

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
    const Eigen::VectorXd Px = P_in_.selfadjointView<Eigen::Upper>() * res.x;
    const Eigen::VectorXd Ax = A_in_ * res.x;
    const Eigen::VectorXd Aty = A_in_.transpose() * res.y;
    const Eigen::VectorXd z = Ax.cwiseMax(l_in_).cwiseMin(u_in_);
    double support = 0.0;
    for (Eigen::Index i = 0; i < m_; ++i) support += res.y[i] > 0 ? u_in_[i] * res.y[i] : (res.y[i] < 0 ? l_in_[i] * res.y[i] : 0.0);
    const double xPx = res.x.dot(Px), qx = q_in_.dot(res.x);
    const double prim = m_ > 0 ? (Ax - z).lpNorm<Eigen::Infinity>() : 0.0;
    const double dual = (Px + q_in_ + Aty).lpNorm<Eigen::Infinity>();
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
    const std::string check = detail::cat("unscaled check: primal residual ", prim, " (tolerance ", tp,
                                          "), dual residual ", dual, " (", td, "), gap ", gap, " (", tg, ")");
    if (score <= 1.0) {
      if (res.status != QpStatus::Solved) res.reason += "; yet the " + check + " meets every tolerance";
      res.status = QpStatus::Solved;
    } else if (score <= settings_.inaccurate_factor) {
      if (res.status == QpStatus::Solved) res.reason += "; but the " + check + ": within inaccurate_factor";
      else res.reason += "; " + check;
      res.status = QpStatus::SolvedInaccurate;
    } else {
      if (res.status == QpStatus::Solved || res.status == QpStatus::SolvedInaccurate)
        res.reason += "; but the " + check + ": not solved";
      else res.reason += "; " + check;
      res.status = QpStatus::MaxIterations;
    }
  }

  // A certificate checked on the unscaled data (detail::qpCheckPrimalCertificate / qpCheckDualCertificate, with
  // the tolerances eps_prim_inf / eps_dual_inf); a rejected one is not returned as infeasibility.
  void judgeCertificate(QpResult& res) const {
    bool ok = false;
    if (res.status == QpStatus::PrimalInfeasible) {
      ok = detail::qpCheckPrimalCertificate(A_in_, l_in_, u_in_, res.y, settings_.eps_prim_inf,
                                            detail::kQpCertificateRadius *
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

  void setRhoVector() {
    rho_vec_.resize(m_);
    for (Eigen::Index i = 0; i < m_; ++i) {
      switch (type_[static_cast<std::size_t>(i)]) {
        case detail::QpRowType::Free: rho_vec_[i] = settings_.rho_min; break;
        case detail::QpRowType::Equality: rho_vec_[i] = std::min(settings_.rho_max, settings_.rho_eq_factor * rho_); break;
        case detail::QpRowType::Inequality: rho_vec_[i] = rho_; break;
      }
    }
    rho_inv_ = rho_vec_.cwiseInverse();
  }

  // New rho values into the KKT matrix; factorized now, or (interior-point mode, outside ADMM) when ADMM needs it.
  void updateKktRho(bool now = false) {
    for (Eigen::Index i = 0; i < m_; ++i) K_.valuePtr()[rho_diag_pos_[static_cast<std::size_t>(i)]] = -rho_inv_[i];
    if (now || settings_.method == QpMethod::Admm) factorize();
    else admm_stale_ = true;
  }

  void analyzeAdmm() {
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
      factor_error_ = detail::cat("KKT matrix has ", pos, " positive pivots, expected n = ", n_,
                                  ": P + sigma I is not positive definite (P is not positive semidefinite)");
      return false;
    }
    factor_ok_ = true;
    return true;
  }

  void setIterate(const Eigen::VectorXd& xu, const Eigen::VectorXd& yu) {
    x_ = D_.cwiseInverse().cwiseProduct(xu);
    y_ = c_ * E_.cwiseInverse().cwiseProduct(yu);
    z_ = (A_ * x_).cwiseMax(l_).cwiseMin(u_);
    have_iterate_ = true;
  }

  Residuals residuals(const Eigen::VectorXd& x, const Eigen::VectorXd& z, const Eigen::VectorXd& y) const {
    Residuals r;
    const Eigen::VectorXd Einv = E_.cwiseInverse(), Dinv = D_.cwiseInverse();
    if (m_ > 0) {
      const Eigen::VectorXd Ax = A_ * x;
      r.prim = Einv.cwiseProduct(Ax - z).lpNorm<Eigen::Infinity>();
      r.prim_norm = std::max(Einv.cwiseProduct(Ax).lpNorm<Eigen::Infinity>(), Einv.cwiseProduct(z).lpNorm<Eigen::Infinity>());
    } else {
      r.prim = 0.0;
    }
    const Eigen::VectorXd Px = Pu_.selfadjointView<Eigen::Upper>() * x;
    Eigen::VectorXd Aty = Eigen::VectorXd::Zero(n_);
    if (m_ > 0) Aty = A_.transpose() * y;
    const double cinv = 1.0 / c_;
    r.dual = cinv * Dinv.cwiseProduct(Px + q_ + Aty).lpNorm<Eigen::Infinity>();
    r.dual_norm = cinv * std::max({Dinv.cwiseProduct(Px).lpNorm<Eigen::Infinity>(),
                                   Dinv.cwiseProduct(Aty).lpNorm<Eigen::Infinity>(),
                                   Dinv.cwiseProduct(q_).lpNorm<Eigen::Infinity>()});
    r.eps_prim = settings_.eps_abs + settings_.eps_rel * r.prim_norm;
    r.eps_dual = settings_.eps_abs + settings_.eps_rel * r.dual_norm;
    return r;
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
    if (norm <= detail::kQpDivTol) return false;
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
    const double radius = detail::kQpCertificateRadius * std::max(1.0, D_.cwiseProduct(x_).lpNorm<Eigen::Infinity>());
    if (!detail::qpCheckPrimalCertificate(A_in_, l_in_, u_in_, dyu / norm, eps, radius)) return false;
    cert_ = dyu / norm;
    return true;
  }

  // Dual infeasibility: P dx = 0, q' dx < 0, A dx in the recession cone of [l, u].
  bool dualInfeasible(const Eigen::VectorXd& dx) {
    const Eigen::VectorXd dxu = D_.cwiseProduct(dx);
    const double norm = dxu.lpNorm<Eigen::Infinity>();
    if (norm <= detail::kQpDivTol) return false;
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
    if (!detail::qpCheckDualCertificate(P_in_, q_in_, A_in_, l_in_, u_in_, dxu / norm, eps,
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
                        (std::max(Ax.lpNorm<Eigen::Infinity>(), z_.lpNorm<Eigen::Infinity>()) + detail::kQpDivTol);
    const double dual = (Px + q_ + Aty).lpNorm<Eigen::Infinity>() /
                        (std::max({Px.lpNorm<Eigen::Infinity>(), Aty.lpNorm<Eigen::Infinity>(),
                                   q_.lpNorm<Eigen::Infinity>()}) + detail::kQpDivTol);
    double rho_new = rho_ * std::sqrt(prim / (dual + detail::kQpDivTol));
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

  // Reduced Newton system of the interior point. Rows that are not equalities and have at most one nonzero (bounds
  // on one variable: the SCO's trust box and slack >= 0 rows) are eliminated: their W_i a_ij^2 goes onto the
  // diagonal of P + sigma I and their right-hand side into the x rows, so the system is
  // [[P + sigma I + A_b' W_b A_b, A_g'], [A_g, -W_g^-1]] over the general rows g only. It is stored permuted in a
  // fill-reducing (AMD) order, so that each factorization works on it in place (no permuted copy); the ordering
  // and the symbolic analysis are redone only when the pattern changes. Fills the values of P and A_g.
  void ipmPrepare(const std::vector<char>& eq) {
    ipmSplitFoldedRows(eq);
    if (!ipmPatternUnchanged()) ipmAnalyzePattern();
    ipmFillValues();
  }

  // Which rows are folded into the x block (ipm_fold_col_, ipm_fold_a_: their one column and entry) and which are
  // general (ipm_gen_, ipm_gpos_).
  void ipmSplitFoldedRows(const std::vector<char>& eq) {
    const int n = static_cast<int>(n_), m = static_cast<int>(m_);
    const int* Ao = A_.outerIndexPtr();
    const int* Ai = A_.innerIndexPtr();
    const double* Av = A_.valuePtr();
    std::vector<int> cnt(static_cast<std::size_t>(m), 0);
    ipm_fold_col_.assign(static_cast<std::size_t>(m), -1);
    ipm_fold_a_.setZero(m);
    for (int j = 0; j < n; ++j)
      for (int k = Ao[j]; k < Ao[j + 1]; ++k) {
        const std::size_t i = static_cast<std::size_t>(Ai[k]);
        ++cnt[i];
        ipm_fold_col_[i] = j;
        ipm_fold_a_[Ai[k]] = Av[k];
      }
    ipm_gen_.clear();
    ipm_gpos_.assign(static_cast<std::size_t>(m), -1);
    for (int i = 0; i < m; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (eq[k] || cnt[k] > 1) {
        ipm_gpos_[k] = static_cast<int>(ipm_gen_.size());
        ipm_gen_.push_back(i);
        ipm_fold_col_[k] = -1;
        ipm_fold_a_[i] = 0.0;
      } else if (cnt[k] == 0) {
        ipm_fold_col_[k] = -1;
      }
    }
  }

  // The reduced pattern is a function of the patterns of P and A and of the general rows: true when those are the
  // ones last analyzed.
  bool ipmPatternUnchanged() const {
    const Eigen::Index n = n_;
    auto sameIdx = [](const std::vector<int>& v, const int* p, Eigen::Index size) {
      return static_cast<Eigen::Index>(v.size()) == size && std::equal(v.begin(), v.end(), p);
    };
    return ipm_analyzed_ && ipm_gen_ == ipm_key_gen_ && sameIdx(ipm_key_p_outer_, Pu_.outerIndexPtr(), n + 1) &&
           sameIdx(ipm_key_p_inner_, Pu_.innerIndexPtr(), Pu_.nonZeros()) &&
           sameIdx(ipm_key_a_outer_, A_.outerIndexPtr(), n + 1) &&
           sameIdx(ipm_key_a_inner_, A_.innerIndexPtr(), A_.nonZeros());
  }

  // New pattern: build the reduced upper triangle, order it (AMD), store it permuted with the slot of every source
  // entry (diagonal, P, A), and redo the symbolic analysis.
  void ipmAnalyzePattern() {
    const int n = static_cast<int>(n_);
    const int* Ao = A_.outerIndexPtr();
    const int* Ai = A_.innerIndexPtr();
    const int mg = static_cast<int>(ipm_gen_.size()), N = n + mg;
    const int nnz_p = static_cast<int>(Pu_.nonZeros());
    // Unpermuted upper triangle; the values are codes naming the source of each entry: j < N the diagonal entry j,
    // N + k the k-th stored entry of P, N + nnz(P) + k the k-th stored entry of A.
    std::vector<detail::QpTriplet> trip;
    trip.reserve(static_cast<std::size_t>(N + nnz_p + A_.nonZeros()));
    for (int j = 0; j < N; ++j) trip.emplace_back(j, j, static_cast<double>(j));
    for (int j = 0; j < n; ++j)
      for (int k = Pu_.outerIndexPtr()[j]; k < Pu_.outerIndexPtr()[j + 1]; ++k)
        if (Pu_.innerIndexPtr()[k] < j) trip.emplace_back(Pu_.innerIndexPtr()[k], j, static_cast<double>(N + k));
    for (int j = 0; j < n; ++j)
      for (int k = Ao[j]; k < Ao[j + 1]; ++k) {
        const int g = ipm_gpos_[static_cast<std::size_t>(Ai[k])];
        if (g >= 0) trip.emplace_back(j, n + g, static_cast<double>(N + nnz_p + k));
      }
    SpMat Kr(N, N);
    Kr.setFromTriplets(trip.begin(), trip.end());
    Kr.makeCompressed();
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
    // The self-adjoint overload orders the full symmetric pattern directly (the same ordering as
    // SimplicialLDLT's, without its A + A' pattern pass).
    Eigen::AMDOrdering<int> amd;
    amd(Kr.selfadjointView<Eigen::Upper>(), pinv);
    ipm_perm_.resize(static_cast<std::size_t>(N));
    if (pinv.size() == N) {
      for (int k = 0; k < N; ++k) ipm_perm_[static_cast<std::size_t>(pinv.indices()[k])] = k;
    } else {
      for (int k = 0; k < N; ++k) ipm_perm_[static_cast<std::size_t>(k)] = k;
    }
    std::vector<detail::QpTriplet> tp;
    tp.reserve(static_cast<std::size_t>(Kr.nonZeros()));
    for (int j = 0; j < N; ++j)
      for (SpMat::InnerIterator it(Kr, j); it; ++it) {
        const int a = ipm_perm_[static_cast<std::size_t>(it.row())], b = ipm_perm_[static_cast<std::size_t>(j)];
        tp.emplace_back(std::min(a, b), std::max(a, b), it.value());
      }
    ipm_Kp_.resize(N, N);
    ipm_Kp_.setFromTriplets(tp.begin(), tp.end());
    ipm_Kp_.makeCompressed();
    ipm_diag_slot_.assign(static_cast<std::size_t>(N), -1);
    ipm_p_slot_.assign(static_cast<std::size_t>(nnz_p), -1);
    ipm_a_slot_.assign(static_cast<std::size_t>(A_.nonZeros()), -1);
    for (int sl = 0; sl < static_cast<int>(ipm_Kp_.nonZeros()); ++sl) {
      const int code = static_cast<int>(ipm_Kp_.valuePtr()[sl]);
      if (code < N) ipm_diag_slot_[static_cast<std::size_t>(code)] = sl;
      else if (code < N + nnz_p) ipm_p_slot_[static_cast<std::size_t>(code - N)] = sl;
      else ipm_a_slot_[static_cast<std::size_t>(code - N - nnz_p)] = sl;
    }
    ipm_ldl_.analyze(ipm_Kp_);
    ipm_key_gen_ = ipm_gen_;
    ipm_key_p_outer_.assign(Pu_.outerIndexPtr(), Pu_.outerIndexPtr() + n + 1);
    ipm_key_p_inner_.assign(Pu_.innerIndexPtr(), Pu_.innerIndexPtr() + nnz_p);
    ipm_key_a_outer_.assign(Ao, Ao + n + 1);
    ipm_key_a_inner_.assign(Ai, Ai + A_.nonZeros());
    ipm_analyzed_ = true;
    ++symbolic_count_;
  }

  // Values of P (its diagonal plus sigma into ipm_hdiag_) and of the general rows of A into the permuted system.
  void ipmFillValues() {
    const int n = static_cast<int>(n_);
    const double* Av = A_.valuePtr();
    double* kv = ipm_Kp_.valuePtr();
    ipm_hdiag_.setConstant(n, settings_.sigma);
    for (int j = 0; j < n; ++j)
      for (int k = Pu_.outerIndexPtr()[j]; k < Pu_.outerIndexPtr()[j + 1]; ++k) {
        if (Pu_.innerIndexPtr()[k] == j) ipm_hdiag_[j] += Pu_.valuePtr()[k];
        else if (Pu_.innerIndexPtr()[k] < j) kv[ipm_p_slot_[static_cast<std::size_t>(k)]] = Pu_.valuePtr()[k];
      }
    for (int k = 0; k < static_cast<int>(A_.nonZeros()); ++k) {
      const int sl = ipm_a_slot_[static_cast<std::size_t>(k)];
      if (sl >= 0) kv[sl] = Av[k];
    }
    ipm_rp_.resize(static_cast<Eigen::Index>(n) + static_cast<Eigen::Index>(ipm_gen_.size()));
  }

  // Solve the factorized reduced system for rhs (unpermuted order), in place.
  void ipmSolveReduced(Eigen::VectorXd& v) {
    const Eigen::Index N = v.size();
    for (Eigen::Index k = 0; k < N; ++k) ipm_rp_[ipm_perm_[static_cast<std::size_t>(k)]] = v[k];
    ipm_ldl_.solveInPlace(ipm_rp_);
    for (Eigen::Index k = 0; k < N; ++k) v[k] = ipm_rp_[ipm_perm_[static_cast<std::size_t>(k)]];
  }

  // Working arrays of one interior-point solve (scaled space). Rows with a finite lower bound get a slack
  // s_l = a_i'x - l_i >= 0 and a multiplier lam_l >= 0, rows with a finite upper bound s_u = u_i - a_i'x and lam_u;
  // equality rows a multiplier y_e. A side without a finite bound has mask 0, slack 1 and multiplier 0, so that
  // every update is branch-free and leaves it inert.
  struct IpmIterate {
    static constexpr double kEqReg = 1e-8;   // regularization of the equality rows' diagonal
    static constexpr double kWMin = 1e-13;   // clamp of the barrier weights W_i
    static constexpr double kWMax = 1e13;
    static constexpr double kFrac = 0.995;   // fraction of the step to the boundary taken
    static constexpr int kRefine = 1;        // iterative-refinement passes of a Newton solve
    // Floor of the initial slacks: an interior point gains little from the previous solution (it lies on the
    // boundary), so every solve starts cold from x = 0 with unit multipliers and slacks at least this.
    static constexpr double kSlack0 = 0.1;

    std::vector<char> eq;                 // row i is an equality
    Eigen::ArrayXd fu, fl, fe, uf, lf, b;  // masks of the upper / lower / equality sides, finite bounds, equality rhs
    double ncomp = 0.0;                   // number of complementarity pairs
    Eigen::Index N = 0;                   // size of the reduced Newton system
    std::size_t mg = 0;                   // number of general (unfolded) rows
    std::vector<int> fold_rows;           // folded rows with one nonzero
    Eigen::VectorXd x, Ax;
    Eigen::ArrayXd sl, ll, su, lu, ye, W;
    Eigen::VectorXd y, Px, Aty, rd, rhs, sol, t, hd, dx, dy, corr;
    Eigen::ArrayXd ru, rl, rlc, ruc, ci, dsl, dsu, dll, dlu, dye;
    Eigen::ArrayXd dsl_a, dsu_a, dll_a, dlu_a;
    Eigen::ArrayXd Einv;
    Eigen::VectorXd Dinv;
    double cinv = 1.0, q_norm = 0.0, w_max = 0.0, gap = 0.0;
    // best iterate so far (near the solution the Newton systems get ill-conditioned and a step can undo progress)
    Residuals best_r;
    double best_score = std::numeric_limits<double>::infinity();
    int best_it = 0;
    Eigen::VectorXd best_x;
    Eigen::ArrayXd best_ll, best_lu, best_ye;
  };

  // Primal-dual interior point (Mehrotra predictor-corrector) in the scaled space; see IpmIterate for the slacks and
  // multipliers. The Newton system is [[P + sigma I, A'], [A, -W^-1]] with W_i = lam_u/s_u + lam_l/s_l, reduced by
  // ipmPrepare() (single-variable inequality rows folded into the x block) and factorized by its own LDL'
  // (detail::QpLdl), so ADMM's matrix and factorization stay untouched for the fallback. Per iteration: residuals
  // and termination test, keep the best iterate, factorize the Newton system, predictor-corrector step. Returns
  // false (iterates untouched) when it does not converge.
  bool solveIpm(QpResult& res, std::chrono::steady_clock::time_point t0) {
    IpmIterate w;
    auto failed = [&](int iterations) {
      const bool best = w.best_x.size() == n_;
      const Eigen::VectorXd xs = best ? w.best_x : w.x;
      const Eigen::VectorXd ys = best ? Eigen::VectorXd((w.best_ye + w.best_lu - w.best_ll).matrix()) : w.y;
      ipm_last_x_ = D_.cwiseProduct(xs);
      ipm_last_y_ = ys.size() == m_ ? Eigen::VectorXd(E_.cwiseProduct(ys) / c_) : Eigen::VectorXd::Zero(m_);
      ipm_last_iterations_ = std::min(iterations, settings_.ipm_max_iter);
      return false;
    };
    ipmSplitRows(w);
    ipmPrepare(w.eq);
    ipmColdStart(w);
    bool converged = false;
    const bool timed = std::isfinite(settings_.time_limit);
    Residuals r;
    int it = 0;
    for (it = 1; it <= settings_.ipm_max_iter; ++it) {
      const double score = ipmResiduals(w, r);
      if (score <= 1.0) {
        converged = true;
        break;
      }
      if (timed && secondsSince(t0) > settings_.time_limit) {
        ipmTimeLimit(res, w.x, w.y, r, it - 1);
        return true;
      }
      if (settings_.callback) {
        QpIterationLog e;
        e.method = QpMethod::InteriorPoint;
        e.iteration = it, e.primal_residual = r.prim, e.dual_residual = r.dual;
        e.gap = std::numeric_limits<double>::quiet_NaN();
        e.mu = w.ncomp > 0 ? w.gap / w.ncomp : 0.0, e.step = 1.0;
        settings_.callback(e);
      }
      if (!ipmKeepBest(w, r, score, it)) break;  // no progress for 8 iterations
      if (!ipmFactorizeNewtonSystem(w)) return failed(it);
      if (!ipmPredictorCorrectorStep(w)) return failed(it);
    }
    if (converged) {
      res.status = QpStatus::Solved;
      res.reason = "interior point: residuals and complementarity gap below tolerance";
    } else if (!ipmRestoreBest(res, w, r)) {
      return failed(it);
    }
    ipmStoreSolution(res, w, r, it);
    return true;
  }

  // Row data of the interior point as arrays: side masks, finite bounds, equality right-hand sides.
  void ipmSplitRows(IpmIterate& w) const {
    const Eigen::Index m = m_;
    w.eq.assign(static_cast<std::size_t>(m), 0);
    w.fu.resize(m), w.fl.resize(m), w.fe.resize(m), w.uf.resize(m), w.lf.resize(m), w.b.resize(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      w.eq[k] = type_[k] == detail::QpRowType::Equality;
      const bool hl = !w.eq[k] && std::isfinite(l_[i]), hu = !w.eq[k] && std::isfinite(u_[i]);
      w.fe[i] = w.eq[k] ? 1.0 : 0.0;
      w.fl[i] = hl ? 1.0 : 0.0;
      w.fu[i] = hu ? 1.0 : 0.0;
      w.lf[i] = hl ? l_[i] : 0.0;
      w.uf[i] = hu ? u_[i] : 0.0;
      w.b[i] = w.eq[k] ? 0.5 * (l_[i] + u_[i]) : 0.0;
    }
    w.ncomp = w.fu.sum() + w.fl.sum();
  }

  // Cold start at x = 0 with unit multipliers and slacks max(a_i'x - l_i, kSlack0) (u_i - a_i'x likewise); sizes the
  // work arrays (after ipmPrepare(), which fixes the reduced system's size).
  void ipmColdStart(IpmIterate& w) const {
    const Eigen::Index n = n_, m = m_;
    w.N = n + static_cast<Eigen::Index>(ipm_gen_.size());
    w.mg = ipm_gen_.size();
    for (Eigen::Index i = 0; i < m; ++i)
      if (ipm_fold_col_[static_cast<std::size_t>(i)] >= 0) w.fold_rows.push_back(static_cast<int>(i));
    const Eigen::Index N = w.N;
    w.x = Eigen::VectorXd::Zero(n), w.Ax = Eigen::VectorXd::Zero(m);
    w.sl = (w.fl > 0).select((w.Ax.array() - w.lf).max(IpmIterate::kSlack0), 1.0), w.ll = w.fl;
    w.su = (w.fu > 0).select((w.uf - w.Ax.array()).max(IpmIterate::kSlack0), 1.0), w.lu = w.fu;
    w.ye = Eigen::ArrayXd::Zero(m), w.W = Eigen::ArrayXd::Zero(m);
    w.y.resize(m), w.Px.resize(n), w.Aty.resize(n), w.rd.resize(n), w.rhs.resize(N), w.sol.resize(N), w.t.resize(m);
    w.hd.resize(n), w.dx.resize(n), w.dy.resize(m), w.corr.resize(N);
    for (Eigen::ArrayXd* a : {&w.ru, &w.rl, &w.rlc, &w.ruc, &w.ci, &w.dsl, &w.dsu, &w.dll, &w.dlu, &w.dye, &w.dsl_a,
                              &w.dsu_a, &w.dll_a, &w.dlu_a})
      a->resize(m);
    w.Einv = E_.cwiseInverse().array();
    w.Dinv = D_.cwiseInverse();
    w.cinv = 1.0 / c_;
    w.q_norm = w.Dinv.cwiseProduct(q_).lpNorm<Eigen::Infinity>();
  }

  // Residuals and complementarity gap at the current iterate, in unscaled units (the normalizers of residuals());
  // returns the termination score (<= 1: converged).
  double ipmResiduals(IpmIterate& w, Residuals& r) const {
    w.y = (w.ye + w.lu - w.ll).matrix();
    w.Px.noalias() = Pu_.selfadjointView<Eigen::Upper>() * w.x;
    w.Aty.noalias() = A_.transpose() * w.y;
    w.rd = w.Px + q_ + w.Aty;
    w.ru = w.fu * (w.Ax.array() + w.su - w.uf);
    w.rl = w.fl * (w.Ax.array() - w.sl - w.lf);
    const double prim = (w.Einv * w.ru.abs().max(w.rl.abs()).max((w.fe * (w.Ax.array() - w.b)).abs())).maxCoeff();
    w.gap = (w.su * w.lu + w.sl * w.ll).sum();
    r.prim = prim;
    r.prim_norm = (w.Einv * w.Ax.array()).abs().maxCoeff();
    r.dual = w.cinv * w.Dinv.cwiseProduct(w.rd).lpNorm<Eigen::Infinity>();
    r.dual_norm = w.cinv * std::max({w.Dinv.cwiseProduct(w.Px).lpNorm<Eigen::Infinity>(),
                                     w.Dinv.cwiseProduct(w.Aty).lpNorm<Eigen::Infinity>(), w.q_norm});
    r.eps_prim = settings_.eps_abs + settings_.eps_rel * r.prim_norm;
    r.eps_dual = settings_.eps_abs + settings_.eps_rel * r.dual_norm;
    const double xPx = w.cinv * w.x.dot(w.Px), qx = w.cinv * q_.dot(w.x);
    const double obj = 0.5 * xPx + qx;
    // the absolute duality gap of QpStatus::Solved (judge() applies it again on the unscaled data)
    double support = 0.0;
    for (Eigen::Index i = 0; i < m_; ++i) {
      const double yi = w.y[i];
      if (yi > 0 && std::isfinite(u_[i])) support += u_[i] * yi;
      if (yi < 0 && std::isfinite(l_[i])) support += l_[i] * yi;
    }
    support *= w.cinv;
    const double gap_tol = gapAbs() + gapRel() * std::max({std::abs(xPx), std::abs(qx), std::abs(support)});
    return std::max({r.prim / std::max(r.eps_prim, 1e-300), r.dual / std::max(r.eps_dual, 1e-300),
                     w.cinv * w.gap / (settings_.ipm_gap_tolerance * (1.0 + std::abs(obj))),
                     std::abs(xPx + qx + support) / std::max(gap_tol, 1e-300)});
  }

  // Remember the iterate when its score is the best so far; false when the best is 8 iterations old (stalled).
  static bool ipmKeepBest(IpmIterate& w, const Residuals& r, double score, int it) {
    if (score < w.best_score) {
      w.best_score = score;
      w.best_it = it;
      w.best_x = w.x, w.best_ll = w.ll, w.best_lu = w.lu, w.best_ye = w.ye, w.best_r = r;
    } else if (it - w.best_it >= 8) {
      return false;
    }
    return true;
  }

  // Diagonal values of the reduced Newton system from the barrier weights W, then its LDL' factorization; false
  // when it fails or the inertia is wrong (not n positive pivots: P is not positive semidefinite, and ADMM's
  // factorization will report it).
  bool ipmFactorizeNewtonSystem(IpmIterate& w) {
    const Eigen::Index n = n_;
    w.W = (w.lu / w.su + w.ll / w.sl).max(IpmIterate::kWMin).min(IpmIterate::kWMax);
    w.w_max = (w.fe > 0).select(0.0, w.W).maxCoeff();
    double* kv = ipm_Kp_.valuePtr();
    for (std::size_t g = 0; g < w.mg; ++g) {
      const int i = ipm_gen_[g];
      kv[ipm_diag_slot_[static_cast<std::size_t>(n) + g]] =
          w.eq[static_cast<std::size_t>(i)] ? -IpmIterate::kEqReg : -1.0 / w.W[i];
    }
    w.hd = ipm_hdiag_;
    for (const int i : w.fold_rows)
      w.hd[ipm_fold_col_[static_cast<std::size_t>(i)]] += w.W[i] * ipm_fold_a_[i] * ipm_fold_a_[i];
    for (Eigen::Index j = 0; j < n; ++j) kv[ipm_diag_slot_[static_cast<std::size_t>(j)]] = w.hd[j];
    const bool factored = ipm_ldl_.factorize(ipm_Kp_);
    ++numeric_count_;
    ++factorizations_in_solve_;
    if (!factored) return false;
    return ipm_ldl_.positivePivots() == n;
  }

  // Mehrotra's step: an affine-scaling predictor gives the centering sigma = (mu_aff / mu)^3, the corrector aims at
  // sigma mu with the predictor's second-order term, and the iterate moves kFrac of the way to the boundary.
  // False when the step vanishes or is not finite.
  bool ipmPredictorCorrectorStep(IpmIterate& w) {
    const double mu = w.ncomp > 0 ? w.gap / w.ncomp : 0.0;
    w.ruc = -w.su * w.lu;
    w.rlc = -w.sl * w.ll;
    ipmNewtonDirection(w);
    const double a_aff = ipmStepToBoundary(w);
    const double gap_aff = ((w.su + a_aff * w.dsu) * (w.lu + a_aff * w.dlu) + (w.sl + a_aff * w.dsl) * (w.ll + a_aff * w.dll)).sum();
    const double mu_aff = w.ncomp > 0 ? gap_aff / w.ncomp : 0.0;
    const double sig = mu > 0 ? std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), 3) : 0.0;
    w.dsl_a = w.dsl, w.dsu_a = w.dsu, w.dll_a = w.dll, w.dlu_a = w.dlu;
    w.ruc = w.fu * (sig * mu - w.su * w.lu - w.dsu_a * w.dlu_a);
    w.rlc = w.fl * (sig * mu - w.sl * w.ll - w.dsl_a * w.dll_a);
    ipmNewtonDirection(w);
    const double a = std::min(1.0, IpmIterate::kFrac * ipmStepToBoundary(w));
    if (!(a > 1e-10) || !w.sol.allFinite()) return false;
    w.x += a * w.dx;
    w.sl += a * w.dsl;
    w.su += a * w.dsu;
    w.ll += a * w.dll;
    w.lu += a * w.dlu;
    w.ye += a * w.dye;
    w.Ax.noalias() = A_ * w.x;
    return true;
  }

  // Newton direction for the complementarity targets ruc (s_u lam_u rows) and rlc (s_l lam_l rows): solve the
  // reduced system, recover the slack and multiplier steps, and refine once against the unregularized equations
  // when W is badly spread (near the solution).
  void ipmNewtonDirection(IpmIterate& w) {
    const Eigen::Index n = n_;
    w.ci = w.fu * (w.ruc / w.su + w.lu / w.su * w.ru) + w.fl * (-w.rlc / w.sl + w.ll / w.sl * w.rl);
    w.rhs.head(n) = -w.rd;
    for (std::size_t g = 0; g < w.mg; ++g) {
      const int i = ipm_gen_[g];
      w.rhs[n + static_cast<Eigen::Index>(g)] = w.eq[static_cast<std::size_t>(i)] ? w.b[i] - w.Ax[i] : -w.ci[i] / w.W[i];
    }
    for (const int i : w.fold_rows)  // folded bound row: A_b' W_b (-c / W)
      w.rhs[ipm_fold_col_[static_cast<std::size_t>(i)]] -= ipm_fold_a_[i] * w.ci[i];
    w.sol = w.rhs;
    ipmSolveReduced(w.sol);
    for (int refine = 0;; ++refine) {
      w.dx = w.sol.head(n);
      w.t.noalias() = A_ * w.dx;
      w.dye.setZero();
      for (std::size_t g = 0; g < w.mg; ++g) {
        const int i = ipm_gen_[g];
        if (w.eq[static_cast<std::size_t>(i)]) w.dye[i] = w.sol[n + static_cast<Eigen::Index>(g)];
      }
      w.dsu = w.fu * (-w.ru - w.t.array());
      w.dlu = w.fu * (w.ruc - w.lu * w.dsu) / w.su;
      w.dsl = w.fl * (w.t.array() + w.rl);
      w.dll = w.fl * (w.rlc - w.ll * w.dsl) / w.sl;
      w.dy = (w.dye + w.dlu - w.dll).matrix();
      if (refine == IpmIterate::kRefine || w.w_max < 1e8) break;
      // Iterative refinement: the multipliers of inequality rows are exact functions of dx, so only the
      // stationarity rows and the equality rows leave a residual.
      w.corr.head(n) = -w.rd - Pu_.selfadjointView<Eigen::Upper>() * w.dx - A_.transpose() * w.dy;
      for (std::size_t g = 0; g < w.mg; ++g) {
        const int i = ipm_gen_[g];
        w.corr[n + static_cast<Eigen::Index>(g)] = w.eq[static_cast<std::size_t>(i)] ? w.b[i] - w.Ax[i] - w.t[i] : 0.0;
      }
      if (w.corr.lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + w.rhs.lpNorm<Eigen::Infinity>())) break;
      ipmSolveReduced(w.corr);
      w.sol.head(n) = w.dx + w.corr.head(n);
      for (std::size_t g = 0; g < w.mg; ++g)
        w.sol[n + static_cast<Eigen::Index>(g)] = w.dye[ipm_gen_[g]] + w.corr[n + static_cast<Eigen::Index>(g)];
    }
  }

  // Largest step in (0, 1] that keeps every slack and multiplier non-negative (inert sides have a zero step).
  static double ipmStepToBoundary(const IpmIterate& w) {
    auto maxStep = [](const Eigen::ArrayXd& v, const Eigen::ArrayXd& dv) {
      return (dv < 0.0).select(-v / dv, 1.0).minCoeff();
    };
    return std::min({1.0, maxStep(w.sl, w.dsl), maxStep(w.su, w.dsu), maxStep(w.ll, w.dll), maxStep(w.lu, w.dlu)});
  }

  // Not converged: fall back to the best iterate when its score is within inaccurate_factor (SolvedInaccurate);
  // false otherwise.
  bool ipmRestoreBest(QpResult& res, IpmIterate& w, Residuals& r) const {
    if (!(w.best_score <= settings_.inaccurate_factor)) return false;
    w.x = w.best_x, w.ll = w.best_ll, w.lu = w.best_lu, w.ye = w.best_ye, r = w.best_r;
    w.Ax = A_ * w.x;
    res.status = QpStatus::SolvedInaccurate;
    res.reason = detail::cat("interior point: stalled or iteration limit ", settings_.ipm_max_iter,
                             " reached; residuals and gap within ", settings_.inaccurate_factor, "x the tolerances");
    return true;
  }

  // Adopt the interior point's solution as the solver's iterate (x, y, z = Pi(Ax)) and report it unscaled.
  void ipmStoreSolution(QpResult& res, IpmIterate& w, const Residuals& r, int it) {
    w.y = (w.ye + w.lu - w.ll).matrix();
    x_ = w.x;
    y_ = w.y;
    z_ = w.Ax.cwiseMax(l_).cwiseMin(u_);
    res.iterations = res.interior_point_iterations = std::min(it, settings_.ipm_max_iter);
    res.primal_residual = r.prim;
    res.dual_residual = r.dual;
    res.rho = rho_;
    res.x = D_.cwiseProduct(x_);
    res.y = E_.cwiseProduct(y_) * w.cinv;
    res.objective = w.cinv * (0.5 * x_.dot(Pu_.selfadjointView<Eigen::Upper>() * x_) + q_.dot(x_));
    res.factorizations = factorizations_in_solve_;
  }

  // Interior point stopped by the time limit: report its current iterate (scaled x, y) without touching the
  // solver's iterates (an interior iterate is a poor warm start for ADMM).
  void ipmTimeLimit(QpResult& res, const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Residuals& r,
                    int iterations) {
    res.status = QpStatus::TimeLimit;
    res.reason = detail::cat("time limit ", settings_.time_limit, " s reached after ", iterations,
                             " interior-point iterations (primal residual ", r.prim, ", dual residual ", r.dual, ")");
    res.iterations = iterations;
    res.primal_residual = r.prim;
    res.dual_residual = r.dual;
    res.rho = rho_;
    res.x = D_.cwiseProduct(x);
    res.y = E_.cwiseProduct(y) / c_;
    res.objective = (0.5 * x.dot(Pu_.selfadjointView<Eigen::Upper>() * x) + q_.dot(x)) / c_;
    res.factorizations = factorizations_in_solve_;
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
        const bool eq = type_[static_cast<std::size_t>(i)] == detail::QpRowType::Equality;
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
      const bool eq = type_[static_cast<std::size_t>(i)] == detail::QpRowType::Equality;
      if (sideOf(i) == 0) yp[i] = 0.0;
      else if (!eq && sideOf(i) < 0) yp[i] = std::min(yp[i], 0.0);
      else if (!eq && sideOf(i) > 0) yp[i] = std::max(yp[i], 0.0);
    }
    zp = (A_ * xp).cwiseMax(l_).cwiseMin(u_);
    rp = residuals(xp, zp, yp);
    return true;
  }

  QpSettings settings_;
  bool valid_ = false;
  std::string error_;
  Eigen::Index n_ = 0, m_ = 0;
  SpMat P_in_, A_in_;                          // unscaled data (P upper triangle)
  Eigen::VectorXd q_in_, l_in_, u_in_;
  SpMat Pu_, A_;                               // scaled data
  Eigen::VectorXd q_, l_, u_;
  Eigen::VectorXd D_, E_;
  double c_ = 1.0;
  std::vector<detail::QpRowType> type_;
  double rho_ = 0.1;
  Eigen::VectorXd rho_vec_, rho_inv_;
  SpMat K_;
  std::vector<int> rho_diag_pos_;
  Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::AMDOrdering<int>> ldlt_, ldlt_polish_;
  bool analyzed_ = false, factor_ok_ = false, polish_analyzed_ = false, admm_stale_ = false;
  bool admm_analysis_pending_ = false;
  // Interior point's reduced KKT system (see ipmPrepare()).
  detail::QpLdl ipm_ldl_;
  bool ipm_analyzed_ = false;
  std::vector<int> ipm_gen_, ipm_gpos_, ipm_fold_col_;  // general rows; row -> general index (-1: folded);
                                                        // column of each folded row (-1: not folded or empty)
  std::vector<int> ipm_key_gen_, ipm_key_p_outer_, ipm_key_p_inner_, ipm_key_a_outer_, ipm_key_a_inner_;  // the
                                                // general rows and P, A patterns of the analyzed reduced system
  std::vector<int> ipm_perm_;                   // reduced index -> position in the fill-reducing order
  SpMat ipm_Kp_;                                // permuted reduced KKT matrix (upper triangle)
  std::vector<int> ipm_diag_slot_;              // slot of each diagonal entry (reduced, unpermuted index)
  std::vector<int> ipm_p_slot_, ipm_a_slot_;    // slot of each P storage entry (-1: diagonal), each A entry (-1: folded)
  Eigen::VectorXd ipm_hdiag_, ipm_fold_a_, ipm_rp_;
  std::string factor_error_;
  detail::QpPsdCheck psd_;   // P >= 0 test, cached per matrix
  std::string psd_error_;    // its verdict for the loaded P ("" = PSD)
  int symbolic_count_ = 0, numeric_count_ = 0, factorizations_in_solve_ = 0;
  Eigen::VectorXd x_, z_, y_, cert_;
  bool have_iterate_ = false, warm_pending_ = false;
  detail::QpPipm pipm_;            // the proximal interior point (keeps its symbolic analysis)
  double setup_time_ = 0.0;        // setup and update time since the last solve
  Eigen::VectorXd ipm_last_x_, ipm_last_y_;  // unscaled last iterate of a non-converged InteriorPoint solve
  int ipm_last_iterations_ = 0;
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

