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
///
/// Layout: the public types are vkc/optim/qp_types.hpp (included here); the methods are detail/qp_pipm.hpp,
/// detail/qp_ipm.hpp and detail/qp_admm.hpp on the shared state of detail/qp_core.hpp; the machinery that loads,
/// scales, dispatches and judges is detail/qp_solver_core.hpp.
#pragma once

#include "vkc/optim/detail/qp_solver_core.hpp"
#include "vkc/optim/qp_types.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <chrono>
#include <string>

namespace vkc {

/// @brief Sparse convex QP solver (three methods, QpSettings::method), with warm start and cheap data updates.
///
/// Typical use: `setup()` once, then `solve()`; after `updateBounds()` / `updateLinearCost()` ADMM's factorization is
/// reused; after `updateMatrices()` with an unchanged pattern only a numeric refactorization is done; the interior
/// points refactorize every iteration and keep their symbolic analyses while the pattern is unchanged. The methods
/// are detail::QpAdmm (detail/qp_admm.hpp) on the shared detail::QpCore, detail::QpIpm (detail/qp_ipm.hpp) on
/// QpAdmm, and detail::QpPipm (detail/qp_pipm.hpp); detail::QpSolverCore validates, scales, dispatches and judges.
/// No method throws on bad data: invalid input makes `solve()` return QpStatus::InvalidInput with the reason.
class QpSolver : private detail::QpSolverCore {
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

  /// @brief Start the next solve from (x, y) instead of the previous solution (or zero).
  /// @param x primal guess (size n).
  /// @param y dual guess (size m).
  /// @return true on success; false when the sizes are wrong or values non-finite (the guess is then ignored).
  bool warmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y) { return warmStartImpl(x, y); }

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
  QpResult solve() { return solveImpl(); }

  /// @param seconds the wall-time limit of one solve() call, > 0 (+infinity: none).
  /// @return true on success; false (limit unchanged) when seconds is not > 0 or is NaN.
  bool setTimeLimit(double seconds) {
    if (!(seconds > 0)) return false;
    settings_.time_limit = seconds;
    return true;
  }

  /// @brief Let the caller end the interior point's solves early (QpMethod::InteriorPoint only; kept across setups
  ///   and updates until replaced).
  ///
  /// At each iterate whose primal and dual residuals meet their tolerances, before the gap does, `test` gets the
  /// unscaled x and the duality gap; QpStopVerdict::Stop ends the solve there with QpStatus::Stopped, Never stops
  /// asking for the rest of that solve. The SCO uses it to end a QP as soon as its convex model's improvement is
  /// known to be below its convergence threshold (the step is then not taken, so its exact value is not needed).
  /// @param test the test; an empty function (the default) disables it.
  void setStopTest(QpStopTest test) { stop_test_ = std::move(test); }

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
