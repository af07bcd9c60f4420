/// @file
/// @brief The QP solver's public types: the problem, the settings (and their validation), the status, the method,
/// the per-iteration log and the result. vkc/optim/qp.hpp (QpSolver, solveQp) includes this header.
///
/// The problem is
/// \f[ \min_x \tfrac12 x^\top P x + q^\top x \quad \text{s.t.} \quad l \le A x \le u, \f]
/// with \f$P \succeq 0\f$. The status is judged on the unscaled problem (see QpStatus::Solved).
#pragma once

#include "vkc/core/exceptions.hpp"
#include "vkc/optim/detail/qp_impl.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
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
  TimeLimit,         ///< QpSettings::time_limit reached before convergence (QpResult::x holds the last iterate).
  /// The interior point (QpMethod::InteriorPoint) was ended by the caller's stop test (QpSolver::setStopTest()) at
  /// an iterate whose primal and dual residuals meet their tolerances; QpResult::x, y hold that iterate and
  /// QpResult::gap its duality gap, which may be above the gap tolerance.
  Stopped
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
    case QpStatus::Stopped: return "Stopped";
  }
  return "Unknown";
}

/// @brief Answer of a QP stop test (QpSolver::setStopTest()).
enum class QpStopVerdict {
  Continue,  ///< go on iterating; ask again at the next iterate
  Stop,      ///< end the solve at this iterate (QpStatus::Stopped)
  Never      ///< go on to convergence without asking again in this solve
};

/// @brief A QP stop test: the unscaled primal iterate x (size n) and its duality gap
/// \f$|x^\top P x + q^\top x + u^\top y_+ + l^\top y_-|\f$ (an upper bound on the objective's distance to the
/// optimum when the residuals are met) in, a verdict out.
using QpStopTest = std::function<QpStopVerdict(const Eigen::VectorXd& x, double gap)>;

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

/// @brief The fill-reducing ordering an interior-point solve last used, kept for the next one
///   (QpSettings::ordering_memory): successive subproblems of an SCO, and of a replanning loop's cycles, differ in
///   a few rows (the contacts), so the next ordering starts from it instead of a fresh AMD.
///
/// Each node of the reduced Newton system (a variable, or a general row named by its variables) is kept as a
/// 64-bit hash in elimination order. A new pattern keeps the order of the nodes it shares with it and eliminates
/// each new node just before its earliest neighbour; when more than a fraction of its nodes are new, or the
/// factor this order gives has more than 1.15 times the nonzeros per node of the last AMD order, AMD orders it
/// afresh (and after such a failure the next 1, 3, 7, 15, 16 patterns go straight to AMD). Either way the
/// factorization is exact: the order changes only the rounding and the fill.
/// Not thread-safe: share one only between solvers that run one after another.
struct QpOrderingMemory {
  std::vector<std::uint64_t> order;  ///< hashes of the nodes in the elimination order of the last analysis.
  double amd_fill_per_node = 0.0;    ///< nonzeros of L per node of the last AMD ordering (0: none yet).
  int amd_orderings = 0;             ///< AMD orderings computed with this memory.
  int reused_orderings = 0;          ///< orderings derived from the previous one instead.
  int backoff = 0;                   ///< patterns skipped after the last too-dense derived order (0: it was kept).
  int skip = 0;                      ///< patterns still to order with AMD before the next derived order.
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
  int prox_max_iter = 500;             ///< iteration limit of QpMethod::ProximalInteriorPoint (Netlib's finnis: 277).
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
  /// QpMethod::InteriorPoint: where the solver keeps its last fill-reducing ordering (QpOrderingMemory), shared by
  /// the solvers given the same pointer, e.g. a replanning loop's cycles (ReplanOptions::qp_ordering_memory).
  /// Empty (the default): each solver keeps its own, so that its second and later patterns start from its first.
  std::shared_ptr<QpOrderingMemory> ordering_memory;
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

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
