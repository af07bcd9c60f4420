/// @file
/// @brief Sequential convex optimization (TrajOpt-style penalty SQP with a trust region).
///
/// Solves
/// \f[ \min_x f(x) \quad \text{s.t.} \quad g(x) \le 0,\; h(x) = 0,\; A x \in [l, u],\; lb \le x \le ub \f]
/// by minimizing the exact \f$\ell_1\f$ merit function
/// \f$ \phi(x) = f(x) + \sum_k \mu_k \big(\sum_i \max(g_{k,i}(x), 0) + \sum_i |h_{k,i}(x)|\big) \f$
/// (one penalty coefficient \f$\mu_k\f$ per constraint term) with a sequence of convex QPs solved by vkc::QpSolver.
/// Each QP linearizes the nonlinear terms at the current point x0, enters the constraints as exact \f$\ell_1\f$
/// penalties with slack variables (so every QP is feasible), keeps the linear constraints and the bounds hard and
/// restricts the step to a trust box \f$|x - x_0|_\infty \le \Delta\f$. A step is accepted when the true merit
/// improvement is at least `improve_ratio_threshold` times the one predicted by the convex model; otherwise the box
/// shrinks and the QP is re-solved with new bounds only (same factorization, warm start). When a penalty level has
/// converged and some constraint is still violated, the coefficients of the violated terms are inflated.
/// Reference: Schulman et al., "Motion planning with sequential convex optimization and convex collision checking",
/// IJRR 2014 (Sec. 3); used by the paper's planner for Eqs. (1)-(7).
///
/// Two deviations from TrajOpt: the QP is written in the step \f$d = x - x_0\f$ (its row constants are then
/// residuals, so the QP tolerances stay meaningful), and a rejected step gets one second-order correction
/// (ScoSettings::second_order_correction, against the Maratos effect).
///
/// Usage:
/// @code
/// vkc::ScoProblem problem;
/// problem.setVariables(n, lb, ub);
/// problem.addQuadraticCost(H, g);                      // exact 1/2 x'Hx + g'x
/// vkc::ScoConstraintTerm c;
/// c.name = "clearance";
/// c.kind = vkc::ScoConstraintKind::Inequality;         // values <= 0
/// c.linearize = [&](const Eigen::VectorXd& x) {        // values and k x n Jacobian at x
///   return vkc::ScoLinearization::fromTriplets(values(x), jacobianTriplets(x), n);
/// };
/// problem.addConstraint(c);
/// const vkc::ScoResult r = vkc::solveSco(problem, x0);
/// if (r.status != vkc::ScoStatus::Converged) std::cerr << r.reason << "\n";
/// @endcode
#pragma once

#include "vkc/core/exceptions.hpp"
#include "vkc/optim/detail/sco_impl.hpp"
#include "vkc/optim/qp.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vkc {

/// @brief How a nonlinear cost residual r(x) enters the objective.
enum class ScoCostKind {
  SquaredError,   ///< \f$w \sum_i r_i(x)^2\f$, convexified by Gauss-Newton \f$w\|r_0 + J\,dx\|^2\f$.
  AbsoluteError,  ///< \f$w \sum_i |r_i(x)|\f$, convexified with two slacks per row.
  Hinge           ///< \f$w \sum_i \max(r_i(x), 0)\f$, convexified with one slack per row.
};

/// @brief Type of a nonlinear constraint term.
enum class ScoConstraintKind {
  Equality,   ///< \f$h(x) = 0\f$, penalized by \f$\mu \sum_i |h_i|\f$ (two slacks per row in the QP).
  Inequality  ///< \f$g(x) \le 0\f$, penalized by \f$\mu \sum_i \max(g_i, 0)\f$ (one slack per row in the QP).
};

/// @brief Values and Jacobian of a vector function at a point.
struct ScoLinearization {
  Eigen::VectorXd values;                ///< function values r(x0), k rows.
  Eigen::SparseMatrix<double> jacobian;  ///< k x n Jacobian dr/dx at x0 over ALL n variables.

  /// @brief Build from values and Jacobian triplets.
  /// @param values function values (k rows).
  /// @param triplets Jacobian entries (row < k, col < n); duplicates are summed.
  /// @param n number of optimization variables.
  /// @return the linearization.
  static ScoLinearization fromTriplets(Eigen::VectorXd values, const std::vector<Eigen::Triplet<double>>& triplets,
                                       Eigen::Index n) {
    ScoLinearization lin;
    lin.jacobian.resize(values.size(), n);
    lin.jacobian.setFromTriplets(triplets.begin(), triplets.end());
    lin.values = std::move(values);
    return lin;
  }
};

/// @brief Callback returning the values of a term at x; the number of rows may change from call to call.
using ScoEvaluateFn = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
/// @brief Callback returning values and Jacobian of a term at x; the number of rows may change from call to call.
using ScoLinearizeFn = std::function<ScoLinearization(const Eigen::VectorXd&)>;

/// @brief A nonlinear cost term \f$w\,\psi(r(x))\f$ with \f$\psi\f$ chosen by `kind`.
struct ScoCostTerm {
  std::string name;                              ///< name used in messages and reports.
  ScoCostKind kind = ScoCostKind::SquaredError;  ///< how the residual enters the objective.
  double weight = 1.0;                           ///< weight w >= 0.
  ScoEvaluateFn evaluate;    ///< r(x), used for the merit; if empty, `linearize(x).values` is used.
  ScoLinearizeFn linearize;  ///< r(x0) and its Jacobian, used to build the QP (required).
};

/// @brief A nonlinear constraint term \f$h(x) = 0\f$ or \f$g(x) \le 0\f$ (vector valued).
struct ScoConstraintTerm {
  std::string name;                                           ///< name used in messages and reports.
  ScoConstraintKind kind = ScoConstraintKind::Inequality;     ///< equality or inequality.
  double initial_penalty = 10.0;                              ///< initial merit coefficient \f$\mu\f$ (> 0).
  /// Largest violation of this term accepted at convergence; negative (the default) uses
  /// ScoSettings::cnt_tolerance. A caller whose own acceptance test is looser for some term (a planner that
  /// validates a closed chain to 1e-2 but collisions to a margin) sets it per term, so the solver does not spend
  /// penalty passes driving that term below what is checked.
  double tolerance = -1.0;
  ScoEvaluateFn evaluate;    ///< h(x) or g(x), used for the merit; if empty, `linearize(x).values` is used.
  ScoLinearizeFn linearize;  ///< values and Jacobian at x0, used to build the QP (required).
};

/// @brief A sparse exact quadratic cost \f$\tfrac12 x^\top P x + q^\top x + c\f$.
struct ScoQuadraticCost {
  std::string name;               ///< name used in reports.
  Eigen::SparseMatrix<double> P;  ///< n x n full symmetric positive semidefinite Hessian.
  Eigen::VectorXd q;              ///< n linear coefficients.
  double constant = 0.0;          ///< constant c.
};

/// @brief Hard linear constraints \f$l \le A x \le u\f$ (kept exactly in every QP).
struct ScoLinearConstraint {
  std::string name;               ///< name used in messages.
  Eigen::SparseMatrix<double> A;  ///< m x n matrix.
  Eigen::VectorXd l;              ///< m lower bounds (-infinity allowed).
  Eigen::VectorXd u;              ///< m upper bounds (+infinity allowed).
};

/// @brief The optimization problem: n variables with bounds, and cost / constraint terms over them.
///
/// Call setVariables() first. All adders throw vkc::InvalidArgument on malformed input (wrong sizes, NaN,
/// l > u, missing callbacks); callbacks that misbehave during solveSco() make it return ScoStatus::InvalidInput.
class ScoProblem {
 public:
  /// @brief Declare the variables and their bounds (clears nothing else; call before adding terms).
  /// @param n number of variables (>= 1).
  /// @param lb lower bounds (size n, -infinity allowed).
  /// @param ub upper bounds (size n, +infinity allowed, lb <= ub).
  /// @param names optional variable names (empty or size n).
  void setVariables(Eigen::Index n, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                    std::vector<std::string> names = {}) {
    check(n >= 1, "ScoProblem::setVariables: n: expected >= 1, got ", n);
    check(lb.size() == n, "ScoProblem::setVariables: lb: expected size ", n, ", got ", lb.size());
    check(ub.size() == n, "ScoProblem::setVariables: ub: expected size ", n, ", got ", ub.size());
    check(names.empty() || static_cast<Eigen::Index>(names.size()) == n,
          "ScoProblem::setVariables: names: expected 0 or ", n, " names, got ", names.size());
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::string var = names.empty() ? detail::cat("variable ", i) : detail::cat("variable '", names[i], "'");
      check(!std::isnan(lb[i]) && !std::isnan(ub[i]), "ScoProblem::setVariables: ", var,
            ": expected numeric bounds, got lb = ", lb[i], ", ub = ", ub[i]);
      check(lb[i] <= ub[i], "ScoProblem::setVariables: ", var, ": expected lb <= ub, got lb = ", lb[i],
            " > ub = ", ub[i]);
    }
    n_ = n;
    lb_ = lb;
    ub_ = ub;
    names_ = std::move(names);
  }

  /// @brief Add the exact quadratic cost \f$\tfrac12 x^\top P x + q^\top x + c\f$.
  /// @param P n x n positive semidefinite matrix, full symmetric or upper triangle only.
  /// @param q n linear coefficients.
  /// @param constant constant term c.
  /// @param name name used in reports.
  void addQuadraticCost(const Eigen::SparseMatrix<double>& P, const Eigen::VectorXd& q, double constant = 0.0,
                        std::string name = "quadratic") {
    requireVariables("addQuadraticCost");
    check(P.rows() == n_ && P.cols() == n_, "ScoProblem::addQuadraticCost '", name, "': P: expected ", n_, "x", n_,
          ", got ", P.rows(), "x", P.cols());
    check(q.size() == n_, "ScoProblem::addQuadraticCost '", name, "': q: expected size ", n_, ", got ", q.size());
    check(detail::scoAllFinite(P) && q.allFinite() && std::isfinite(constant), "ScoProblem::addQuadraticCost '",
          name, "': expected finite P, q and constant");
    ScoQuadraticCost c;
    c.P = detail::scoSymmetrize(P);
    const Eigen::SparseMatrix<double> asym = c.P - Eigen::SparseMatrix<double>(c.P.transpose());
    double worst = 0.0, scale = 1.0;
    for (int j = 0; j < asym.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(asym, j); it; ++it) worst = std::max(worst, std::abs(it.value()));
    for (int j = 0; j < c.P.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(c.P, j); it; ++it) scale = std::max(scale, std::abs(it.value()));
    check(worst <= 1e-9 * scale, "ScoProblem::addQuadraticCost '", name,
          "': P: expected a symmetric matrix or its upper triangle, got asymmetry ", worst);
    c.q = q;
    c.constant = constant;
    c.name = std::move(name);
    quadratic_.push_back(std::move(c));
  }

  /// @brief Add hard linear constraints \f$l \le A x \le u\f$.
  /// @param A m x n matrix.
  /// @param l m lower bounds.
  /// @param u m upper bounds (l <= u).
  /// @param name name used in messages.
  void addLinearConstraint(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& l, const Eigen::VectorXd& u,
                           std::string name = "linear") {
    requireVariables("addLinearConstraint");
    check(A.cols() == n_, "ScoProblem::addLinearConstraint '", name, "': A: expected ", n_, " columns, got ",
          A.cols());
    check(l.size() == A.rows() && u.size() == A.rows(), "ScoProblem::addLinearConstraint '", name,
          "': l, u: expected size ", A.rows(), ", got ", l.size(), " and ", u.size());
    check(detail::scoAllFinite(A), "ScoProblem::addLinearConstraint '", name, "': A: expected finite entries");
    for (Eigen::Index i = 0; i < l.size(); ++i)
      check(!std::isnan(l[i]) && !std::isnan(u[i]) && l[i] <= u[i], "ScoProblem::addLinearConstraint '", name,
            "': row ", i, ": expected l <= u, got l = ", l[i], ", u = ", u[i]);
    linear_.push_back(ScoLinearConstraint{std::move(name), A, l, u});
  }

  /// @brief Add a nonlinear cost term.
  /// @param term the term; `linearize` is required and `weight` must be finite and >= 0.
  void addCost(ScoCostTerm term) {
    requireVariables("addCost");
    check(static_cast<bool>(term.linearize), "ScoProblem::addCost '", term.name,
          "': linearize: expected a callback, got an empty std::function");
    check(std::isfinite(term.weight) && term.weight >= 0.0, "ScoProblem::addCost '", term.name,
          "': weight: expected a finite value >= 0, got ", term.weight);
    costs_.push_back(std::move(term));
  }

  /// @brief Add a nonlinear constraint term.
  /// @param term the term; `linearize` is required and `initial_penalty` must be finite and > 0.
  void addConstraint(ScoConstraintTerm term) {
    requireVariables("addConstraint");
    check(static_cast<bool>(term.linearize), "ScoProblem::addConstraint '", term.name,
          "': linearize: expected a callback, got an empty std::function");
    check(std::isfinite(term.initial_penalty) && term.initial_penalty > 0.0, "ScoProblem::addConstraint '",
          term.name, "': initial_penalty: expected a finite value > 0, got ", term.initial_penalty);
    check(!std::isnan(term.tolerance), "ScoProblem::addConstraint '", term.name,
          "': tolerance: expected a number (negative: use ScoSettings::cnt_tolerance), got NaN");
    constraints_.push_back(std::move(term));
  }

  /// @brief Number of variables.
  /// @return n (0 before setVariables()).
  Eigen::Index numVariables() const { return n_; }
  /// @brief Lower variable bounds.
  /// @return lb.
  const Eigen::VectorXd& lowerBounds() const { return lb_; }
  /// @brief Upper variable bounds.
  /// @return ub.
  const Eigen::VectorXd& upperBounds() const { return ub_; }
  /// @brief Variable names (may be empty).
  /// @return the names.
  const std::vector<std::string>& variableNames() const { return names_; }
  /// @brief The quadratic cost terms.
  /// @return the terms in insertion order.
  const std::vector<ScoQuadraticCost>& quadraticCosts() const { return quadratic_; }
  /// @brief The hard linear constraints.
  /// @return the blocks in insertion order.
  const std::vector<ScoLinearConstraint>& linearConstraints() const { return linear_; }
  /// @brief The nonlinear cost terms.
  /// @return the terms in insertion order.
  const std::vector<ScoCostTerm>& costs() const { return costs_; }
  /// @brief The nonlinear constraint terms.
  /// @return the terms in insertion order.
  const std::vector<ScoConstraintTerm>& constraints() const { return constraints_; }

 private:
  void requireVariables(const char* who) const {
    check(n_ > 0, "ScoProblem::", who, ": expected setVariables() to be called first, got no variables");
  }

  Eigen::Index n_ = 0;
  Eigen::VectorXd lb_, ub_;
  std::vector<std::string> names_;
  std::vector<ScoQuadraticCost> quadratic_;
  std::vector<ScoLinearConstraint> linear_;
  std::vector<ScoCostTerm> costs_;
  std::vector<ScoConstraintTerm> constraints_;
};

/// @brief Outcome of solveSco().
enum class ScoStatus {
  Converged,       ///< a penalty level converged with every constraint term within its tolerance.
  IterationLimit,  ///< max_iter SQP iterations in one penalty pass.
  PenaltyLimit,    ///< constraints still violated after max_merit_coeff_increases penalty passes.
  TimeLimit,       ///< max_time exceeded.
  QpFailure,       ///< max_qp_failures consecutive QP failures.
  InvalidInput     ///< bad x0 / settings, or a callback returned malformed values (reason names the term).
};

/// @brief Human-readable name of an SCO status.
/// @param status the status.
/// @return a static string such as "Converged".
inline const char* toString(ScoStatus status) {
  switch (status) {
    case ScoStatus::Converged: return "Converged";
    case ScoStatus::IterationLimit: return "IterationLimit";
    case ScoStatus::PenaltyLimit: return "PenaltyLimit";
    case ScoStatus::TimeLimit: return "TimeLimit";
    case ScoStatus::QpFailure: return "QpFailure";
    case ScoStatus::InvalidInput: return "InvalidInput";
  }
  return "Unknown";
}

/// @brief One QP solve of the trust-region loop (accepted or rejected step).
struct ScoIterationRecord {
  int iteration = 0;               ///< SQP iteration (convexification) index, counted over all penalty passes.
  int penalty_iteration = 0;       ///< penalty pass index (0-based).
  double merit = 0.0;              ///< true merit at the current point x0.
  double model_merit = 0.0;        ///< merit of the convex model at the QP solution.
  double model_improvement = 0.0;  ///< merit - model_merit (predicted improvement).
  /// merit - true merit at the QP solution (NaN when the model's improvement already ended the penalty level: such
  /// a step is not evaluated).
  double exact_improvement = 0.0;
  double ratio = 0.0;              ///< exact_improvement / model_improvement (NaN when not evaluated).
  double trust_radius = 0.0;       ///< trust box half-width used for this QP.
  double worst_violation = 0.0;    ///< largest constraint violation at the QP solution (NaN when not evaluated).
  bool accepted = false;           ///< whether the step was accepted.
  QpStatus qp_status = QpStatus::Solved;  ///< status of the QP solve.
  bool second_order_correction = false;   ///< this QP was a second-order-correction re-solve of a rejected step.
  Eigen::VectorXd x;  ///< the trial point (QP solution); filled only when ScoSettings::record_iterates is set.
  int qp_iterations = 0;           ///< iterations of the QP solve, by the method QpResult::method names.
  QpMethod qp_method = QpMethod::InteriorPoint;  ///< the method that produced the QP's result (ADMM after a fallback).
  int qp_interior_point_iterations = 0;  ///< interior-point iterations of the QP solve (before a fallback too).
  double qp_time = 0.0;            ///< wall time of the QP solve (its setup excluded), seconds.
};

/// @brief Settings of solveSco(); defaults are TrajOpt's reference values.
struct ScoSettings {
  /// Accept a step when exact / predicted improvement >= this, in (0, 1); lower it to accept more steps on a model
  /// that predicts poorly.
  double improve_ratio_threshold = 0.25;
  /// A penalty level converges when the trust box half-width falls below this (in the variables' units); raise it
  /// to stop sooner where that precision is not needed.
  double min_trust_box_size = 1e-4;
  /// A penalty level converges when the predicted merit improvement is below this (merit units); raise it to stop
  /// sooner, lower it for a tighter optimum.
  double min_approx_improve = 1e-4;
  double min_approx_improve_frac = -std::numeric_limits<double>::infinity();  ///< ... or below this fraction of the merit.
  int max_iter = 50;                      ///< SQP iterations (convexifications) per penalty pass (IterationLimit after).
  double trust_shrink_ratio = 0.1;        ///< trust box factor after a rejected step, in (0, 1).
  double trust_expand_ratio = 1.5;        ///< trust box factor after an accepted step, >= 1.
  double initial_trust_box_size = 0.1;    ///< initial trust box half-width \f$\Delta\f$.
  double max_trust_box_size = 1e3;        ///< upper limit of \f$\Delta\f$.
  /// Largest allowed constraint violation at convergence (the constraint's units); a term's own
  /// ScoConstraintTerm::tolerance overrides it.
  double cnt_tolerance = 1e-4;
  int max_merit_coeff_increases = 5;      ///< number of penalty passes (PenaltyLimit after; raise it if still violated).
  double merit_coeff_increase_ratio = 10; ///< factor applied to the coefficients of violated terms, > 1.
  bool inflate_only_violated = true;      ///< inflate only the violated terms (false: all constraint terms).
  int max_qp_failures = 3;                ///< consecutive QP failures (with shrinking box) before QpFailure.
  /// When the current point already meets every term's tolerance, a penalty level also converges once the
  /// predicted improvement falls below this fraction of the merit (0 disables; not in TrajOpt). Raise it (the
  /// planner uses 0.03) when, near a feasible optimum with contacts coming and going, the model keeps predicting
  /// small gains the true merit does not show and the trust box shrinks over many rejected QPs.
  double feasible_improve_frac = 0.0;
  /// When an accepted step ends at a point that meets every term's tolerance, was not limited by the trust box
  /// (every component below 0.999 of its half-width), and its true merit improvement equals the predicted one
  /// within this relative error, the penalty level converges without another QP (0 disables; not in TrajOpt):
  /// the convex model was exact along the whole step to its unconstrained minimizer, as on a problem whose terms
  /// are linear there, and the next QP would only confirm that no improvement is left. A heuristic: a skipped
  /// QP could still have found a gain (then the result is feasible but less optimal). The planner uses 1e-3.
  double exact_model_stop = 0.0;
  /// End a QP early (QpSolver::setStopTest(), interior point only) once its solution cannot change the verdict:
  /// at an iterate with the residuals met, the predicted improvement is at most the improvement at that iterate
  /// plus its duality gap, and when that bound is below the convergence threshold (`min_approx_improve`, its
  /// fraction, or `feasible_improve_frac` at a feasible point) the level converges as it would have after the
  /// full solve, whose step would not be taken either. The QP then ends a few iterations after its residuals are
  /// met instead of at the complementarity tolerance. A QP whose improvement at an iterate is already above the
  /// threshold is solved to the end as before. Off: every QP is solved to its tolerances.
  bool qp_stop_at_convergence = true;
  /// With `qp_stop_at_convergence`, also end a QP early when its step is good enough to take (an inexact SQP
  /// step, not in TrajOpt): at an iterate with the residuals met whose predicted improvement a is positive and
  /// at least 1 / (1 + this) of the improvement at the QP's optimum (its duality gap g <= this times a: the
  /// optimum's improvement lies in [a, a + g]). The step is then judged (ratio test, acceptance) like a full
  /// solve's; the interior point's last iterations, which only sharpen complementarity, are skipped. Such a step
  /// ends inside the trust box and short of the QP's optimum: after it, `exact_model_stop` ends the level only
  /// when the QP's duality gap there (what the exact model could still gain) meets the convergence test.
  /// 0 (the default, TrajOpt's loop) solves every QP whose step is taken to its tolerances; 0.1 (within 10 % of
  /// the optimal model decrease) suits a planner that validates its result to a margin; raise it for fewer
  /// interior-point iterations per step, lower it for steps closer to the QP's optimum.
  double qp_inexact_step = 0.0;
  /// When a step is rejected, re-solve once with the constraint rows shifted by the values at the trial point
  /// (a second-order correction against the Maratos effect; same factorization, new bounds only). Not in TrajOpt.
  bool second_order_correction = true;
  /// After a rejected step the trust box shrinks from \f$\min(\Delta, \|x_{new} - x_0\|_\infty)\f$ instead of
  /// \f$\Delta\f$: when the QP step lies well inside the box, shrinking \f$\Delta\f$ alone returns the same rejected
  /// step several times. Turn off for TrajOpt's reference loop. Not in TrajOpt.
  bool shrink_from_step = true;
  /// When a QP is primal infeasible (the hard linear rows cannot be met within the trust box and the variable
  /// bounds: the current point is far from them), enter those rows from then on as exact \f$\ell_1\f$ penalties,
  /// as TrajOpt does with all its constraints ("elastic mode"): each linear block becomes an inequality term,
  /// penalized at the largest current coefficient, inflated like the others and converged to within
  /// `min(cnt_tolerance, qp.eps_abs)`. Off: an infeasible QP counts as a QP failure (the box shrinks).
  bool elastic_linear_constraints = true;
  /// Wall-time limit of solveSco() in seconds. Each QP solve gets the time left as its QpSettings::time_limit (or
  /// qp.time_limit when smaller), so a single QP cannot overrun it.
  double max_time = std::numeric_limits<double>::infinity();
  QpSettings qp = defaultQp();            ///< settings of the inner QP solves (see defaultQp()).
  std::function<void(const ScoIterationRecord&)> callback;  ///< optional, called after every QP solve.
  bool record_iterates = false;  ///< store every trial point in ScoIterationRecord::x (for plots and debugging).

  /// @brief QP settings used by default inside SCO: the interior-point method (QpMethod::InteriorPoint) with
  /// tolerances 1e-4 (TrajOpt's eps_abs). The subproblems are nearly linear (exact l1 penalties with large
  /// coefficients, a small smoothness cost), where ADMM at a loose tolerance can stop far from the optimum and the
  /// interior point does not. Polishing and warm start apply to the ADMM fallback. Use QpMethod::Admm for large,
  /// well-conditioned subproblems where many cheap iterations beat a few factorizations.
  /// @return the settings.
  static QpSettings defaultQp() {
    QpSettings s;
    s.method = QpMethod::InteriorPoint;
    s.admm_fallback = true;  // an interior-point solve that stalls is finished by ADMM (the result says so)
    s.eps_abs = 1e-4;
    s.eps_rel = 1e-4;
    s.polish = true;
    s.warm_start = true;
    return s;
  }
};

/// @brief Result of solveSco().
struct ScoResult {
  ScoStatus status = ScoStatus::InvalidInput;  ///< outcome.
  std::string reason;                          ///< human-readable explanation.
  Eigen::VectorXd x;                           ///< best (last accepted) point.
  double cost = std::numeric_limits<double>::quiet_NaN();   ///< f(x): quadratic plus nonlinear costs.
  double merit = std::numeric_limits<double>::quiet_NaN();  ///< merit at x with the final coefficients.
  double worst_violation = std::numeric_limits<double>::quiet_NaN();  ///< largest constraint violation at x.
  Eigen::VectorXd cost_values;            ///< value of each nonlinear cost term at x (insertion order).
  Eigen::VectorXd constraint_violations;  ///< largest row violation of each constraint term at x.
  Eigen::VectorXd penalty_coefficients;   ///< final \f$\mu\f$ of each constraint term.
  /// The hard linear rows became elastic after an infeasible QP (ScoSettings::elastic_linear_constraints); their
  /// violation then counts in `worst_violation` and the merit.
  bool elastic = false;
  int iterations = 0;                     ///< SQP iterations (convexifications).
  int penalty_iterations = 0;             ///< penalty passes started.
  int qp_solves = 0;                      ///< QP solves.
  /// Symbolic analyses (fill-reducing orderings) of the QP solver's KKT systems: one per QP whose sparsity pattern
  /// differs from the one before (QpSolver::symbolicAnalyses()); equal to the QPs set up when none repeats.
  int qp_symbolic_analyses = 0;
  int accepted_steps = 0;                 ///< accepted trust-region steps.
  std::vector<ScoIterationRecord> history;  ///< one record per QP solve.
  double total_time = 0.0;     ///< wall time of solveSco() in seconds.
  double qp_time = 0.0;        ///< time spent in QP setup/update/solve.
  double callback_time = 0.0;  ///< time spent in evaluate() / linearize() callbacks.
};

namespace detail {

/// Merit-function pieces at one point.
struct ScoPoint {
  bool ok = false;
  double cost = 0.0;
  Eigen::VectorXd cost_values;  // per nonlinear cost term
  Eigen::VectorXd viol;         // per constraint term: sum of violations
  Eigen::VectorXd worst;        // per constraint term: worst row
  std::vector<Eigen::VectorXd> cnt_values;  // raw values of each constraint term
  double worst_all = 0.0;
  std::string error;
  double merit(const Eigen::VectorXd& mu) const {
    return ok ? cost + (viol.size() ? mu.dot(viol) : 0.0) : std::numeric_limits<double>::infinity();
  }
};

inline int scoCostCode(ScoCostKind k) {
  return k == ScoCostKind::SquaredError ? 0 : (k == ScoCostKind::AbsoluteError ? 1 : 2);
}
inline int scoCntCode(ScoConstraintKind k) { return k == ScoConstraintKind::Equality ? 1 : 2; }

/// The solver state shared by the loop helpers.
class ScoEngine {
 public:
  ScoEngine(const ScoProblem& prob, const ScoSettings& set, ScoResult& res)
      : p_(prob), s_(set), res_(res), cnts_(&prob.constraints()) {
    n_ = p_.numVariables();
    Pq_.resize(n_, n_);
    qq_.setZero(n_);
    cq_ = 0.0;
    for (const ScoQuadraticCost& c : p_.quadraticCosts()) {
      Pq_ += c.P;
      qq_ += c.q;
      cq_ += c.constant;
    }
    for (const ScoLinearConstraint& c : p_.linearConstraints()) lin_rows_ += c.A.rows();
  }

  // Values of a term at x, via evaluate() or linearize().values; timed.
  template <typename Term>
  bool termValues(const Term& t, const Eigen::VectorXd& x, Eigen::VectorXd& v, std::string& err) {
    const auto t0 = std::chrono::steady_clock::now();
    if (t.evaluate) v = t.evaluate(x);
    else v = t.linearize(x).values;
    res_.callback_time += scoSeconds(t0);
    if (!v.allFinite()) {
      err = detail::cat("term '", t.name, "': evaluate returned a non-finite value");
      return false;
    }
    return true;
  }

  ScoPoint evaluate(const Eigen::VectorXd& x) {
    ScoPoint pt;
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    pt.cost = 0.5 * x.dot(Pq_ * x) + qq_.dot(x) + cq_;
    pt.cost_values.setZero(static_cast<Eigen::Index>(costs.size()));
    pt.viol.setZero(static_cast<Eigen::Index>(cnts.size()));
    pt.worst.setZero(static_cast<Eigen::Index>(cnts.size()));
    pt.cnt_values.resize(cnts.size());
    Eigen::VectorXd v;
    for (std::size_t k = 0; k < costs.size(); ++k) {
      if (!termValues(costs[k], x, v, pt.error)) return pt;
      pt.cost_values[static_cast<Eigen::Index>(k)] = costs[k].weight * scoPenalty(scoCostCode(costs[k].kind), v);
      pt.cost += pt.cost_values[static_cast<Eigen::Index>(k)];
    }
    for (std::size_t k = 0; k < cnts.size(); ++k) {
      if (!termValues(cnts[k], x, v, pt.error)) return pt;
      const int code = scoCntCode(cnts[k].kind);
      pt.viol[static_cast<Eigen::Index>(k)] = scoPenalty(code, v);
      pt.worst[static_cast<Eigen::Index>(k)] = scoWorst(code, v);
      pt.cnt_values[k] = v;
    }
    pt.worst_all = pt.worst.size() ? pt.worst.maxCoeff() : 0.0;
    pt.ok = std::isfinite(pt.cost);
    if (!pt.ok) pt.error = "the cost is not finite";
    return pt;
  }

  // Linearize every term at x0 and assemble the QP (all but the trust-box bounds): linearize and check the terms,
  // lay out the slacks, build the convex cost and the rows, load the QP. Returns an error or "".
  std::string convexify(const Eigen::VectorXd& x0, const Eigen::VectorXd& mu) {
    x0_ = x0;
    if (std::string e = linearizeTerms(x0); !e.empty()) return e;
    const Eigen::Index nv = layoutSlacks();
    QpProblem qp;
    convexCost(x0, mu, nv, qp);
    qpRows(x0, nv, qp);
    return loadQp(qp);
  }

  // Penalty coefficients changed: only the slack costs change.
  bool updatePenalties(const Eigen::VectorXd& mu) {
    fillSlackCosts(mu, q_);
    const auto tq = std::chrono::steady_clock::now();
    const bool ok = qp_.updateLinearCost(q_);
    res_.qp_time += scoSeconds(tq);
    return ok;
  }

  // Solve the QP with trust box delta; x_new receives x0 + the step clamped into the box. With `soc` (the
  // constraint values at a rejected trial point x0 + d), the rows of every constraint term whose row count matches
  // are shifted to values(x0 + d) - J d: the second-order correction, same matrices, only new bounds.
  // time_left (s) caps the QP's own time limit, so one QP cannot overrun ScoSettings::max_time.
  QpResult solveBox(double delta, double time_left, Eigen::VectorXd& x_new,
                    const std::vector<Eigen::VectorXd>* soc = nullptr, const Eigen::VectorXd* d_trial = nullptr) {
    l_ = l_base_;
    u_ = u_base_;
    if (soc) {
      const auto& cnts = *cnts_;
      for (std::size_t k = 0; k < cnts.size(); ++k) {
        const ScoLinearization& L = cnt_lin_[k];
        if ((*soc)[k].size() != L.values.size() || L.values.size() == 0) continue;
        const Eigen::VectorXd rhs = -((*soc)[k] - L.jacobian * (*d_trial));
        u_.segment(cnt_row_[k], rhs.size()) = rhs;
        if (cnts[k].kind == ScoConstraintKind::Equality) l_.segment(cnt_row_[k], rhs.size()) = rhs;
      }
    }
    setBox(l_, u_, delta);
    const auto tq = std::chrono::steady_clock::now();
    QpResult r;
    if (!qp_.updateBounds(l_, u_)) {
      r.status = QpStatus::InvalidInput;
      r.reason = qp_.lastError();
    } else {
      qp_.setTimeLimit(std::max(std::min(s_.qp.time_limit, time_left), 1e-9));
      r = qp_.solve();
    }
    res_.qp_time += scoSeconds(tq);
    ++res_.qp_solves;
    res_.qp_symbolic_analyses = qp_.symbolicAnalyses();
    if (r.status == QpStatus::Solved || r.status == QpStatus::SolvedInaccurate || r.status == QpStatus::Stopped)
      x_new = stepPoint(r.x);
    return r;
  }

  // The trial point of a QP solution (its first n entries the step): x0 + the step clamped into the trust box of
  // the last solveBox(), then into the variable bounds.
  Eigen::VectorXd stepPoint(const Eigen::VectorXd& qp_x) const {
    return (x0_ + qp_x.head(n_).cwiseMax(l_.head(n_)).cwiseMin(u_.head(n_)))
        .cwiseMax(p_.lowerBounds())
        .cwiseMin(p_.upperBounds());
  }

  // The QP's stop test (QpSolver::setStopTest(); empty: none) for the solves that follow.
  void setQpStopTest(QpStopTest test) { qp_.setStopTest(std::move(test)); }

  // The constraint terms the QPs penalize: the problem's, followed by the elastic linear rows after goElastic().
  const std::vector<ScoConstraintTerm>& constraints() const { return *cnts_; }

  // Whether the hard linear rows are elastic (goElastic() was called).
  bool elastic() const { return elastic_; }

  // From now on the problem's hard linear rows enter the QPs only through `terms` (their l1 penalties, appended
  // to the problem's constraint terms) instead of as hard rows; the next convexify() builds the new layout.
  void goElastic(std::vector<ScoConstraintTerm> terms) {
    aug_cnts_ = p_.constraints();
    for (ScoConstraintTerm& t : terms) aug_cnts_.push_back(std::move(t));
    cnts_ = &aug_cnts_;
    elastic_ = true;
    qp_ready_ = false;
  }

  // Merit of the convex model (linearizations at x0) at x.
  double modelMerit(const Eigen::VectorXd& x, const Eigen::VectorXd& mu) const {
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    double m = 0.5 * x.dot(Pq_ * x) + qq_.dot(x) + cq_;
    const Eigen::VectorXd dx = x - x0_;
    for (std::size_t k = 0; k < costs.size(); ++k) {
      const Eigen::VectorXd a = cost_lin_[k].values + cost_lin_[k].jacobian * dx;
      m += costs[k].weight * scoPenalty(scoCostCode(costs[k].kind), a);
    }
    for (std::size_t k = 0; k < cnts.size(); ++k) {
      const Eigen::VectorXd a = cnt_lin_[k].values + cnt_lin_[k].jacobian * dx;
      m += mu[static_cast<Eigen::Index>(k)] * scoPenalty(scoCntCode(cnts[k].kind), a);
    }
    return m;
  }

 private:
  // Linearizations of every cost and constraint term at x0 (timed as callbacks), with their sizes and values
  // checked; returns an error naming the term, or "".
  std::string linearizeTerms(const Eigen::VectorXd& x0) {
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    cost_lin_.resize(costs.size());
    cnt_lin_.resize(cnts.size());
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < costs.size(); ++k) cost_lin_[k] = costs[k].linearize(x0);
    for (std::size_t k = 0; k < cnts.size(); ++k) cnt_lin_[k] = cnts[k].linearize(x0);
    res_.callback_time += scoSeconds(t0);
    auto checkLin = [&](const ScoLinearization& L, const std::string& name) -> std::string {
      if (L.jacobian.rows() != L.values.size() || L.jacobian.cols() != n_)
        return detail::cat("term '", name, "': linearize: expected a ", L.values.size(), "x", n_,
                           " Jacobian (values rows x n), got ", L.jacobian.rows(), "x", L.jacobian.cols());
      if (!L.values.allFinite() || !scoAllFinite(L.jacobian))
        return detail::cat("term '", name, "': linearize returned non-finite values or Jacobian entries");
      return {};
    };
    for (std::size_t k = 0; k < costs.size(); ++k)
      if (std::string e = checkLin(cost_lin_[k], costs[k].name); !e.empty()) return e;
    for (std::size_t k = 0; k < cnts.size(); ++k)
      if (std::string e = checkLin(cnt_lin_[k], cnts[k].name); !e.empty()) return e;
    return {};
  }

  // Slack layout after the n step variables: two per row of an absolute-error cost or an equality constraint, one
  // per row of a hinge cost or an inequality. Returns the number of QP variables.
  Eigen::Index layoutSlacks() {
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    Eigen::Index s = 0;
    cost_slack_.assign(costs.size(), 0);
    cnt_slack_.assign(cnts.size(), 0);
    for (std::size_t k = 0; k < costs.size(); ++k) {
      cost_slack_[k] = n_ + s;
      const Eigen::Index r = cost_lin_[k].values.size();
      if (costs[k].kind == ScoCostKind::AbsoluteError) s += 2 * r;
      else if (costs[k].kind == ScoCostKind::Hinge) s += r;
    }
    for (std::size_t k = 0; k < cnts.size(); ++k) {
      cnt_slack_[k] = n_ + s;
      const Eigen::Index r = cnt_lin_[k].values.size();
      s += cnts[k].kind == ScoConstraintKind::Equality ? 2 * r : r;
    }
    ns_ = s;
    return n_ + s;
  }

  // The QP's cost. Its variables are the step d = x - x0 and the slacks: all row constants are then residuals,
  // which keeps the QP's relative tolerances meaningful. Cost: quadratic terms + Gauss-Newton terms in d + the
  // slack costs (weights and penalties mu).
  void convexCost(const Eigen::VectorXd& x0, const Eigen::VectorXd& mu, Eigen::Index nv, QpProblem& qp) const {
    const auto& costs = p_.costs();
    ScoSpMat P = Pq_;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(nv);
    q.head(n_) = Pq_ * x0 + qq_;
    for (std::size_t k = 0; k < costs.size(); ++k) {
      if (costs[k].kind != ScoCostKind::SquaredError || costs[k].weight == 0.0) continue;
      const ScoLinearization& L = cost_lin_[k];
      const double w = costs[k].weight;
      const ScoSpMat JtJ = ScoSpMat(L.jacobian.transpose()) * L.jacobian;
      P += 2.0 * w * JtJ;
      // w |r0 + J d|^2
      q.head(n_) += 2.0 * w * (L.jacobian.transpose() * L.values);
    }
    P.conservativeResize(nv, nv);
    P.makeCompressed();
    fillSlackCosts(mu, q);
    qp.P = P;
    qp.q = q;
  }

  // The QP's rows: [trust box on x (n)] [slacks >= 0 (s)] [linear] [penalty rows of the non-quadratic costs and of
  // the constraints]; the box rows get the initial trust box.
  void qpRows(const Eigen::VectorXd& x0, Eigen::Index nv, QpProblem& qp) {
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    std::vector<Eigen::Triplet<double>> tr;
    Eigen::Index rows = 0;
    std::vector<double> lo, hi;
    for (Eigen::Index i = 0; i < nv; ++i) tr.emplace_back(static_cast<int>(i), static_cast<int>(i), 1.0);
    rows = nv;
    lo.assign(static_cast<std::size_t>(nv), 0.0);
    hi.assign(static_cast<std::size_t>(nv), std::numeric_limits<double>::infinity());
    for (const ScoLinearConstraint& c : p_.linearConstraints()) {
      if (elastic_) break;  // their penalty rows follow with the constraint terms'
      for (int j = 0; j < c.A.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(c.A, j); it; ++it)
          tr.emplace_back(static_cast<int>(rows + it.row()), j, it.value());
      const Eigen::VectorXd Ax0 = c.A * x0;
      for (Eigen::Index i = 0; i < c.A.rows(); ++i) {
        lo.push_back(c.l[i] - Ax0[i]);
        hi.push_back(c.u[i] - Ax0[i]);
      }
      rows += c.A.rows();
    }
    auto addPenaltyRows = [&](const ScoLinearization& L, Eigen::Index slack0, bool two) {
      const Eigen::VectorXd rhs = -L.values;  // J d + slacks  (=|<=)  -r0
      for (int j = 0; j < L.jacobian.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(L.jacobian, j); it; ++it)
          tr.emplace_back(static_cast<int>(rows + it.row()), j, it.value());
      for (Eigen::Index i = 0; i < L.values.size(); ++i) {
        if (two) {
          tr.emplace_back(static_cast<int>(rows + i), static_cast<int>(slack0 + 2 * i), 1.0);       // n
          tr.emplace_back(static_cast<int>(rows + i), static_cast<int>(slack0 + 2 * i + 1), -1.0);  // p
          lo.push_back(rhs[i]);
        } else {
          tr.emplace_back(static_cast<int>(rows + i), static_cast<int>(slack0 + i), -1.0);
          lo.push_back(-std::numeric_limits<double>::infinity());
        }
        hi.push_back(rhs[i]);
      }
      rows += L.values.size();
    };
    for (std::size_t k = 0; k < costs.size(); ++k)
      if (costs[k].kind != ScoCostKind::SquaredError)
        addPenaltyRows(cost_lin_[k], cost_slack_[k], costs[k].kind == ScoCostKind::AbsoluteError);
    cnt_row_.assign(cnts.size(), 0);
    for (std::size_t k = 0; k < cnts.size(); ++k) {
      cnt_row_[k] = rows;
      addPenaltyRows(cnt_lin_[k], cnt_slack_[k], cnts[k].kind == ScoConstraintKind::Equality);
    }
    qp.A.resize(rows, nv);
    qp.A.setFromTriplets(tr.begin(), tr.end());
    qp.A.makeCompressed();
    qp.l = Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
    qp.u = Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
    setBox(qp.l, qp.u, s_.initial_trust_box_size);
  }

  // Load the QP into the solver: with the interior point a fresh setup (the symbolic analysis is kept when the
  // KKT pattern is unchanged); with ADMM data updates when the shape is unchanged (factorization pattern and warm
  // start reused), else a setup warm-started at step 0. Keeps the bounds for the trust-box re-solves.
  std::string loadQp(QpProblem& qp) {
    const Eigen::Index nv = qp.A.cols(), rows = qp.A.rows();
    const auto tq = std::chrono::steady_clock::now();
    bool ok;
    const bool same_shape = qp_ready_ && qp_.numVariables() == nv && qp_.numConstraints() == rows;
    if (same_shape && s_.qp.method == QpMethod::InteriorPoint) {
      ok = qp_.setup(qp, s_.qp);
    } else if (same_shape) {
      ok = qp_.updateLinearCost(qp.q) && qp_.updateMatrices(qp.P, qp.A) && qp_.updateBounds(qp.l, qp.u);
    } else {
      ok = qp_.setup(qp, s_.qp);
      if (ok) qp_.warmStart(initialGuess(), Eigen::VectorXd::Zero(rows));
    }
    res_.qp_time += scoSeconds(tq);
    qp_ready_ = ok;
    l_base_ = qp.l;
    u_base_ = qp.u;
    l_ = std::move(qp.l);
    u_ = std::move(qp.u);
    q_ = std::move(qp.q);
    if (!ok) return detail::cat("QP setup failed: ", qp_.lastError());
    return {};
  }

  void fillSlackCosts(const Eigen::VectorXd& mu, Eigen::VectorXd& q) const {
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    for (std::size_t k = 0; k < costs.size(); ++k) {
      if (costs[k].kind == ScoCostKind::SquaredError) continue;
      const Eigen::Index r = cost_lin_[k].values.size();
      const Eigen::Index len = costs[k].kind == ScoCostKind::AbsoluteError ? 2 * r : r;
      q.segment(cost_slack_[k], len).setConstant(costs[k].weight);
    }
    for (std::size_t k = 0; k < cnts.size(); ++k) {
      const Eigen::Index r = cnt_lin_[k].values.size();
      const Eigen::Index len = cnts[k].kind == ScoConstraintKind::Equality ? 2 * r : r;
      q.segment(cnt_slack_[k], len).setConstant(mu[static_cast<Eigen::Index>(k)]);
    }
  }

  // Box rows of the step d: [max(lb - x0, -delta), min(ub - x0, delta)]; x0 lies within [lb, ub], so the
  // interval contains 0 and never crosses (the min/max below only guard against rounding).
  void setBox(Eigen::VectorXd& l, Eigen::VectorXd& u, double delta) const {
    for (Eigen::Index i = 0; i < n_; ++i) {
      const double lo = std::max(p_.lowerBounds()[i] - x0_[i], -delta);
      const double hi = std::min(p_.upperBounds()[i] - x0_[i], delta);
      l[i] = std::min(lo, hi);
      u[i] = std::max(lo, hi);
    }
  }

  // Step 0 with slacks set to the violations at x0 (a feasible QP point).
  Eigen::VectorXd initialGuess() const {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n_ + ns_);
    const auto& costs = p_.costs();
    const auto& cnts = *cnts_;
    auto fill = [&](const Eigen::VectorXd& v, Eigen::Index s0, bool two) {
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (two) {
          g[s0 + 2 * i] = std::max(-v[i], 0.0);
          g[s0 + 2 * i + 1] = std::max(v[i], 0.0);
        } else {
          g[s0 + i] = std::max(v[i], 0.0);
        }
      }
    };
    for (std::size_t k = 0; k < costs.size(); ++k)
      if (costs[k].kind != ScoCostKind::SquaredError)
        fill(cost_lin_[k].values, cost_slack_[k], costs[k].kind == ScoCostKind::AbsoluteError);
    for (std::size_t k = 0; k < cnts.size(); ++k)
      fill(cnt_lin_[k].values, cnt_slack_[k], cnts[k].kind == ScoConstraintKind::Equality);
    return g;
  }

  const ScoProblem& p_;
  const ScoSettings& s_;
  ScoResult& res_;
  Eigen::Index n_ = 0, ns_ = 0, lin_rows_ = 0;
  ScoSpMat Pq_;
  Eigen::VectorXd qq_;
  double cq_ = 0.0;
  Eigen::VectorXd x0_, l_, u_, q_, l_base_, u_base_;
  std::vector<Eigen::Index> cnt_row_;
  std::vector<ScoLinearization> cost_lin_, cnt_lin_;
  std::vector<Eigen::Index> cost_slack_, cnt_slack_;
  QpSolver qp_;
  bool qp_ready_ = false;
  const std::vector<ScoConstraintTerm>* cnts_;   // p_.constraints(), or aug_cnts_ once elastic
  std::vector<ScoConstraintTerm> aug_cnts_;      // the problem's terms and the elastic linear rows
  bool elastic_ = false;
};

}  // namespace detail

/// @brief Check every field of a ScoSettings, including its QP settings (validateQpSettings() with prefix
///   `<prefix>qp.`).
///
/// Rules: improve_ratio_threshold in (0, 1); 0 < min_trust_box_size <= initial_trust_box_size <=
/// max_trust_box_size < infinity; min_approx_improve finite and >= 0; min_approx_improve_frac a number (-infinity
/// allowed); max_iter, max_merit_coeff_increases, max_qp_failures >= 1; trust_shrink_ratio in (0, 1);
/// trust_expand_ratio finite and >= 1; cnt_tolerance finite and >= 0; merit_coeff_increase_ratio finite and > 1;
/// feasible_improve_frac and exact_model_stop in [0, 1); qp_inexact_step finite and >= 0; max_time > 0 (+infinity
/// allowed). solveSco() applies the same test.
/// @param settings the settings to check.
/// @param prefix prepended to the field name in the message (e.g. "options.sco.").
/// @return an empty string when every field is valid, otherwise `<prefix><field>: expected ..., got <value>` for
///   the first invalid field.
inline std::string validateScoSettings(const ScoSettings& settings, const std::string& prefix = "settings.") {
  const ScoSettings& s = settings;
  auto bad = [&](const char* name, double v, const char* expected) {
    return detail::cat(prefix, name, ": expected ", expected, ", got ", v);
  };
  if (!(s.improve_ratio_threshold > 0 && s.improve_ratio_threshold < 1))
    return bad("improve_ratio_threshold", s.improve_ratio_threshold, "a value in (0, 1)");
  if (!(s.min_trust_box_size > 0)) return bad("min_trust_box_size", s.min_trust_box_size, "> 0");
  if (!(s.initial_trust_box_size >= s.min_trust_box_size))
    return bad("initial_trust_box_size", s.initial_trust_box_size, ">= min_trust_box_size");
  if (!(s.max_trust_box_size >= s.initial_trust_box_size) || !std::isfinite(s.max_trust_box_size))
    return bad("max_trust_box_size", s.max_trust_box_size, "a finite value >= initial_trust_box_size");
  if (!(s.trust_shrink_ratio > 0 && s.trust_shrink_ratio < 1))
    return bad("trust_shrink_ratio", s.trust_shrink_ratio, "a value in (0, 1)");
  if (!(s.trust_expand_ratio >= 1) || !std::isfinite(s.trust_expand_ratio))
    return bad("trust_expand_ratio", s.trust_expand_ratio, "a finite value >= 1");
  if (!(s.min_approx_improve >= 0) || !std::isfinite(s.min_approx_improve))
    return bad("min_approx_improve", s.min_approx_improve, "a finite value >= 0");
  if (std::isnan(s.min_approx_improve_frac)) return bad("min_approx_improve_frac", s.min_approx_improve_frac, "a number");
  if (s.max_iter < 1) return bad("max_iter", s.max_iter, ">= 1");
  if (!(s.cnt_tolerance >= 0) || !std::isfinite(s.cnt_tolerance))
    return bad("cnt_tolerance", s.cnt_tolerance, "a finite value >= 0");
  if (s.max_merit_coeff_increases < 1) return bad("max_merit_coeff_increases", s.max_merit_coeff_increases, ">= 1");
  if (!(s.merit_coeff_increase_ratio > 1) || !std::isfinite(s.merit_coeff_increase_ratio))
    return bad("merit_coeff_increase_ratio", s.merit_coeff_increase_ratio, "a finite value > 1");
  if (s.max_qp_failures < 1) return bad("max_qp_failures", s.max_qp_failures, ">= 1");
  if (!(s.feasible_improve_frac >= 0 && s.feasible_improve_frac < 1))
    return bad("feasible_improve_frac", s.feasible_improve_frac, "a value in [0, 1)");
  if (!(s.exact_model_stop >= 0 && s.exact_model_stop < 1))
    return bad("exact_model_stop", s.exact_model_stop, "a value in [0, 1)");
  if (!(s.qp_inexact_step >= 0) || !std::isfinite(s.qp_inexact_step))
    return bad("qp_inexact_step", s.qp_inexact_step, "a finite value >= 0");
  if (!(s.max_time > 0)) return bad("max_time", s.max_time, "a value > 0 in seconds (+infinity: no limit)");
  return validateQpSettings(s.qp, prefix + "qp.");
}

namespace detail {

/// The hard linear rows \f$l \le Ax \le u\f$ of `c` as an l1-penalized inequality term
/// \f$[Ax - u;\ l - Ax] \le 0\f$ (finite sides only), for ScoSettings::elastic_linear_constraints.
inline ScoConstraintTerm scoElasticTerm(const ScoLinearConstraint& c, double penalty, double tolerance) {
  std::vector<Eigen::Triplet<double>> tr;
  std::vector<double> h;
  Eigen::SparseMatrix<double, Eigen::RowMajor> A = c.A;
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (const double sign : {1.0, -1.0}) {
      const double b = sign > 0 ? c.u[i] : c.l[i];
      if (std::isinf(b) || std::abs(b) >= kQpInfinity) continue;
      const int row = static_cast<int>(h.size());
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, i); it; ++it)
        tr.emplace_back(row, static_cast<int>(it.col()), sign * it.value());
      h.push_back(sign * b);
    }
  auto G = std::make_shared<ScoSpMat>(static_cast<Eigen::Index>(h.size()), c.A.cols());
  G->setFromTriplets(tr.begin(), tr.end());
  G->makeCompressed();
  auto hv = std::make_shared<Eigen::VectorXd>(Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size())));
  ScoConstraintTerm t;
  t.name = c.name + " (elastic)";
  t.kind = ScoConstraintKind::Inequality;
  t.initial_penalty = penalty;
  t.tolerance = tolerance;
  t.evaluate = [G, hv](const Eigen::VectorXd& x) { return Eigen::VectorXd(*G * x - *hv); };
  t.linearize = [G, hv](const Eigen::VectorXd& x) {
    ScoLinearization lin;
    lin.values = *G * x - *hv;
    lin.jacobian = *G;
    return lin;
  };
  return t;
}

/// What one trust-region loop of solveSco() ended with.
enum class ScoStepOutcome {
  Accepted,        ///< a step was accepted (or the linear rows became elastic): relinearize and iterate again
  LevelConverged,  ///< the model predicts too little improvement, or the trust box fell below its minimum
  Stopped          ///< solveSco() ends (time limit, QP failures, bad callbacks); the result holds why
};

// The penalty SQP of solveSco() (TrajOpt's BasicTrustRegionSQP, /work/shared/design/sco-and-qp.md): penalty passes,
// each a sequence of SQP iterations (convexify once, then the trust-region loop), then the penalty adjustment.
class ScoDriver {
 public:
  ScoDriver(const ScoProblem& problem, const ScoSettings& settings, ScoResult& res,
            std::chrono::steady_clock::time_point t_start)
      : p_(problem), s_(settings), res_(res), t_start_(t_start), eng_(problem, settings, res) {}

  // Run from x0 (already validated) and return the result.
  ScoResult run(const Eigen::VectorXd& x0) {
    initPenalties();
    x_ = x0.cwiseMax(p_.lowerBounds()).cwiseMin(p_.upperBounds());  // step 1: clamp x0 into the bounds
    cur_ = eng_.evaluate(x_);
    if (!cur_.ok) return finish(ScoStatus::InvalidInput, detail::cat("at the initial point: ", cur_.error));
    store();
    delta_ = s_.initial_trust_box_size;
    for (int pass = 0; pass < s_.max_merit_coeff_increases; ++pass) {
      res_.penalty_iterations = pass + 1;
      if (!penaltyPass(pass)) return std::move(res_);
      store();
      if (cnts_->empty() || feasible(cur_))
        return finish(ScoStatus::Converged,
                      detail::cat("converged: every constraint term within its tolerance (worst violation ",
                                  cur_.worst_all, ") after ", res_.iterations, " SQP iterations"));
      if (pass + 1 == s_.max_merit_coeff_increases) break;
      increasePenalties();
      store();
    }
    return finish(ScoStatus::PenaltyLimit,
                  detail::cat("constraints still violated after ", s_.max_merit_coeff_increases,
                              " penalty passes (worst violation ", cur_.worst_all,
                              "; terms over their tolerance: ", violatedTermNames(), ")"));
  }

 private:
  // Set the result's status and reason; the result is final.
  ScoResult finish(ScoStatus status, std::string why) {
    stop(status, std::move(why));
    return std::move(res_);
  }

  // Record that solveSco() ends with `status`; returns false (for "stop" returns).
  bool stop(ScoStatus status, std::string why) {
    res_.status = status;
    res_.reason = std::move(why);
    res_.total_time = scoSeconds(t_start_);
    return false;
  }

  // Initial penalty coefficients mu and per-term convergence tolerances.
  void initPenalties() {
    mu_.resize(static_cast<Eigen::Index>(cnts_->size()));
    for (std::size_t k = 0; k < cnts_->size(); ++k) mu_[static_cast<Eigen::Index>(k)] = (*cnts_)[k].initial_penalty;
    res_.penalty_coefficients = mu_;
    tol_.resize(mu_.size());
    for (std::size_t k = 0; k < cnts_->size(); ++k)
      tol_[static_cast<Eigen::Index>(k)] = (*cnts_)[k].tolerance >= 0.0 ? (*cnts_)[k].tolerance : s_.cnt_tolerance;
  }

  bool feasible(const ScoPoint& pt) const { return (pt.worst.array() < tol_.array()).all(); }

  // The current point x with its evaluation becomes the result's best point.
  void store() {
    res_.x = x_;
    res_.cost = cur_.cost;
    res_.merit = cur_.merit(mu_);
    res_.worst_violation = cur_.worst_all;
    res_.cost_values = cur_.cost_values;
    const Eigen::Index terms = static_cast<Eigen::Index>(p_.constraints().size());  // not the elastic ones
    res_.constraint_violations = cur_.worst.head(terms);
    res_.penalty_coefficients = mu_.head(terms);
  }

  // Step 2: SQP iterations at fixed penalties until the level converges; false when solveSco() stops.
  bool penaltyPass(int pass) {
    for (int it = 0;; ++it) {
      if (it >= s_.max_iter) {
        store();
        return stop(ScoStatus::IterationLimit,
                    detail::cat("SQP iteration limit ", s_.max_iter, " reached in penalty pass ", pass,
                                " (worst violation ", cur_.worst_all, ")"));
      }
      if (!convexifyIfNeeded()) return false;
      ++res_.iterations;
      const ScoStepOutcome outcome = trustRegionLoop(pass);
      if (outcome == ScoStepOutcome::Stopped) return false;
      if (outcome == ScoStepOutcome::LevelConverged) return true;
    }
  }

  // Convexify at x after an accepted step (or at the start); after a penalty increase only the slack costs change.
  bool convexifyIfNeeded() {
    if (need_convexify_) {
      if (std::string err = eng_.convexify(x_, mu_); !err.empty()) {
        store();
        return stop(err.rfind("QP", 0) == 0 ? ScoStatus::QpFailure : ScoStatus::InvalidInput, err);
      }
      need_convexify_ = false;
      penalties_changed_ = false;
    } else if (penalties_changed_) {
      eng_.updatePenalties(mu_);
      penalties_changed_ = false;
    }
    return true;
  }

  // The trust-region loop of one convexification: solve the QP in the box, compare the model's and the true
  // improvement of the merit, then accept (expand the box) or shrink and re-solve without relinearizing.
  ScoStepOutcome trustRegionLoop(int pass) {
    const double old_merit = cur_.merit(mu_);
    int qp_failures = 0;
    while (delta_ >= s_.min_trust_box_size) {
      if (scoSeconds(t_start_) > s_.max_time) {
        store();
        stop(ScoStatus::TimeLimit, detail::cat("time limit ", s_.max_time, " s exceeded"));
        return ScoStepOutcome::Stopped;
      }
      Eigen::VectorXd x_new;
      eng_.setQpStopTest(s_.qp_stop_at_convergence ? convergenceStopTest(old_merit) : QpStopTest());
      const QpResult qr = eng_.solveBox(delta_, s_.max_time - scoSeconds(t_start_), x_new);
      ScoIterationRecord rec;
      rec.iteration = res_.iterations;
      rec.penalty_iteration = pass;
      rec.merit = old_merit;
      rec.trust_radius = delta_;
      rec.qp_status = qr.status;
      rec.qp_iterations = qr.iterations;
      rec.qp_method = qr.method;
      rec.qp_interior_point_iterations = qr.interior_point_iterations;
      rec.qp_time = qr.solve_time;
      if (qr.status != QpStatus::Solved && qr.status != QpStatus::SolvedInaccurate && qr.status != QpStatus::Stopped) {
        if (qr.status == QpStatus::PrimalInfeasible && enterElasticMode(rec)) return ScoStepOutcome::Accepted;
        if (!shrinkAfterQpFailure(rec, qr, qp_failures)) return ScoStepOutcome::Stopped;
        continue;
      }
      qp_failures = 0;
      ScoPoint best;
      bool accepted = false;
      double approx = 0.0;
      if (judgeStep(rec, old_merit, x_new, best, accepted, approx)) return ScoStepOutcome::LevelConverged;
      if (!accepted && s_.second_order_correction && best.ok && !cnts_->empty())
        accepted = secondOrderCorrection(rec, old_merit, approx, x_new, best);
      if (!accepted) {
        // Shrink from the step actually taken: a box much larger than the step would take several re-solves
        // that return the same rejected point.
        const double step = s_.shrink_from_step ? (x_new - x_).lpNorm<Eigen::Infinity>() : delta_;
        delta_ = std::min(delta_, step) * s_.trust_shrink_ratio;
        continue;
      }
      const bool exact_model = s_.exact_model_stop > 0.0 && rec.ratio >= 1.0 - s_.exact_model_stop &&
                               rec.ratio <= 1.0 + s_.exact_model_stop &&
                               (x_new - x_).lpNorm<Eigen::Infinity>() < 0.999 * delta_;
      const bool inexact = qr.status == QpStatus::Stopped;  // qp_inexact_step: short of the QP's minimizer
      acceptStep(x_new, best);
      // see exact_model_stop; after an inexact step the exact model has at most the QP's duality gap left to give
      if (exact_model && feasible(cur_) && (!inexact || approxConverged(inexact_gap_, cur_.merit(mu_), true)))
        return ScoStepOutcome::LevelConverged;
      return ScoStepOutcome::Accepted;
    }
    return ScoStepOutcome::LevelConverged;
  }

  // An infeasible QP: only the hard linear rows can make it so (the penalty rows have slacks, and the box contains
  // the step 0 within the bounds). When allowed, they become l1-penalized terms (detail::scoElasticTerm) at the
  // largest current penalty, the current point is re-evaluated with them and the problem relinearized; the box is
  // kept (a smaller one only makes the rows harder to meet). False when not allowed or already elastic.
  bool enterElasticMode(ScoIterationRecord& rec) {
    if (!s_.elastic_linear_constraints || eng_.elastic() || p_.linearConstraints().empty()) return false;
    rec.model_merit = rec.ratio = std::numeric_limits<double>::quiet_NaN();
    rec.worst_violation = cur_.worst_all;
    record(rec);
    const double penalty = mu_.size() > 0 ? mu_.maxCoeff() : ScoConstraintTerm().initial_penalty;
    const double tolerance = std::max(std::min(s_.cnt_tolerance, s_.qp.eps_abs), 1e-9);
    std::vector<ScoConstraintTerm> terms;
    for (const ScoLinearConstraint& c : p_.linearConstraints()) terms.push_back(scoElasticTerm(c, penalty, tolerance));
    eng_.goElastic(std::move(terms));
    cnts_ = &eng_.constraints();
    const Eigen::Index k0 = mu_.size(), k1 = static_cast<Eigen::Index>(cnts_->size());
    mu_.conservativeResize(k1);
    tol_.conservativeResize(k1);
    for (Eigen::Index k = k0; k < k1; ++k) mu_[k] = penalty, tol_[k] = tolerance;
    res_.elastic = true;
    cur_ = eng_.evaluate(x_);
    need_convexify_ = true;
    store();
    return true;
  }

  // A QP failed: record it, stop on the time limit or after max_qp_failures in a row, else shrink the box.
  bool shrinkAfterQpFailure(ScoIterationRecord& rec, const QpResult& qr, int& qp_failures) {
    rec.model_merit = rec.ratio = std::numeric_limits<double>::quiet_NaN();
    rec.worst_violation = cur_.worst_all;
    record(rec);
    if (qr.status == QpStatus::TimeLimit && scoSeconds(t_start_) >= s_.max_time) {
      store();
      return stop(ScoStatus::TimeLimit,
                  detail::cat("time limit ", s_.max_time, " s exceeded during a QP solve (", qr.reason, ")"));
    }
    if (++qp_failures >= s_.max_qp_failures) {
      store();
      return stop(ScoStatus::QpFailure, detail::cat(qp_failures, " consecutive QP failures, last: ",
                                                    toString(qr.status), " (", qr.reason, ")"));
    }
    delta_ *= s_.trust_shrink_ratio;
    return true;
  }

  // judgeStep()'s convergence test on a predicted improvement.
  bool approxConverged(double approx, double old_merit, bool feasible_now) const {
    const double approx_frac = approx / std::max(std::abs(old_merit), 1e-12);
    return approx < s_.min_approx_improve || approx_frac < s_.min_approx_improve_frac ||
           (approx_frac < s_.feasible_improve_frac && feasible_now);
  }

  // ScoSettings::qp_stop_at_convergence: at a QP iterate x (residuals met) with duality gap g, the model's
  // improvement at the optimum lies in [a, a + g], a = old merit - model merit at x's trial point (the model at
  // the optimum is at most the model at x, and at least the dual bound, which is the model at x minus g). Stop
  // when even a + g converges (judgeStep() then converges on a, the step is not taken); never ask again when a
  // alone does not (the full solve's improvement cannot converge either).
  QpStopTest convergenceStopTest(double old_merit) {
    const bool feasible_now = feasible(cur_);
    const double inexact = s_.qp_inexact_step;
    return [this, old_merit, feasible_now, inexact](const Eigen::VectorXd& x, double gap) {
      if (!std::isfinite(old_merit) || !std::isfinite(gap)) return QpStopVerdict::Never;
      const double a = old_merit - eng_.modelMerit(eng_.stepPoint(x), mu_);
      if (!approxConverged(a, old_merit, feasible_now)) {
        if (inexact <= 0.0) return QpStopVerdict::Never;
        // ScoSettings::qp_inexact_step: the step at x already gives all but a fraction of the optimal decrease
        if (!(a > 0.0 && gap <= inexact * a)) return QpStopVerdict::Continue;
        inexact_gap_ = gap;
        return QpStopVerdict::Stop;
      }
      if (!approxConverged(a + gap, old_merit, feasible_now)) return QpStopVerdict::Continue;
      inexact_gap_ = 0.0;  // a converged stop: no inexact step's gap may carry over to this QP's step
      return QpStopVerdict::Stop;
    };
  }

  // Model improvement (old merit - model merit at x_new) against the true one: the level converges when the
  // predicted improvement is too small (returns true); otherwise `accepted` says whether the ratio passes.
  // `best` receives the evaluation at x_new, `approx` the predicted improvement. The convergence test needs only
  // the model, so a converging step is not evaluated (its record's exact improvement, ratio and worst violation
  // are NaN): the evaluation is the costly part of an iteration (a planner's collision sweep of the trajectory).
  bool judgeStep(ScoIterationRecord& rec, double old_merit, const Eigen::VectorXd& x_new, ScoPoint& best,
                 bool& accepted, double& approx) {
    if (s_.record_iterates) rec.x = x_new;
    const double model = eng_.modelMerit(x_new, mu_);
    approx = old_merit - model;
    rec.model_merit = model;
    rec.model_improvement = approx;
    const bool converged = approxConverged(approx, old_merit, feasible(cur_));
    if (converged) {
      rec.exact_improvement = rec.ratio = rec.worst_violation = std::numeric_limits<double>::quiet_NaN();
      accepted = rec.accepted = false;
      record(rec);
      return true;
    }
    best = eng_.evaluate(x_new);
    const double new_merit = best.merit(mu_);
    const double exact = old_merit - new_merit;
    rec.exact_improvement = exact;
    rec.ratio = approx != 0.0 ? exact / approx : 0.0;
    rec.worst_violation = best.ok ? best.worst_all : std::numeric_limits<double>::infinity();
    accepted = exact >= 0.0 && rec.ratio >= s_.improve_ratio_threshold;
    rec.accepted = accepted;
    record(rec);
    return false;
  }

  // Second-order correction of a rejected step: re-solve with the constraint rows shifted by the curvature seen at
  // x_new (`trial`, the evaluation there). True when the corrected step is accepted (x_new and `trial` then hold it).
  bool secondOrderCorrection(const ScoIterationRecord& rec, double old_merit, double approx, Eigen::VectorXd& x_new,
                             ScoPoint& trial) {
    const Eigen::VectorXd d_trial = x_new - x_;
    Eigen::VectorXd x_soc;
    eng_.setQpStopTest({});  // the correction is solved to its tolerances (its step is what it is for)
    const QpResult qs = eng_.solveBox(delta_, s_.max_time - scoSeconds(t_start_), x_soc, &trial.cnt_values, &d_trial);
    ScoIterationRecord rs = rec;
    rs.second_order_correction = true;
    rs.qp_status = qs.status;
    rs.qp_iterations = qs.iterations;
    rs.qp_method = qs.method;
    rs.qp_interior_point_iterations = qs.interior_point_iterations;
    rs.qp_time = qs.solve_time;
    rs.accepted = false;
    rs.x.resize(0);
    if (qs.status == QpStatus::Solved || qs.status == QpStatus::SolvedInaccurate) {
      if (s_.record_iterates) rs.x = x_soc;
      const ScoPoint sp = eng_.evaluate(x_soc);
      rs.model_merit = eng_.modelMerit(x_soc, mu_);
      rs.exact_improvement = old_merit - sp.merit(mu_);
      rs.ratio = rs.exact_improvement / approx;  // against the improvement predicted for the original step
      rs.worst_violation = sp.ok ? sp.worst_all : std::numeric_limits<double>::infinity();
      if (rs.exact_improvement >= 0.0 && rs.ratio >= s_.improve_ratio_threshold) {
        rs.accepted = true;
        x_new = x_soc;
        trial = sp;
      }
    }
    record(rs);
    return rs.accepted;
  }

  // Move to the accepted point, expand the trust box, relinearize next.
  void acceptStep(const Eigen::VectorXd& x_new, const ScoPoint& best) {
    x_ = x_new;
    cur_ = best;
    ++res_.accepted_steps;
    store();
    delta_ = std::min(delta_ * s_.trust_expand_ratio, s_.max_trust_box_size);
    need_convexify_ = true;
  }

  // Step 3: multiply the penalty of the violated terms (or of all) and reset the trust box to at least
  // 1.5 min_trust_box_size / trust_shrink_ratio.
  void increasePenalties() {
    for (std::size_t k = 0; k < cnts_->size(); ++k) {
      const Eigen::Index kk = static_cast<Eigen::Index>(k);
      if (!s_.inflate_only_violated || cur_.worst[kk] >= tol_[kk]) mu_[kk] *= s_.merit_coeff_increase_ratio;
    }
    penalties_changed_ = true;
    delta_ = std::max(delta_, s_.min_trust_box_size / s_.trust_shrink_ratio * 1.5);
  }

  // 'a', 'b' for the constraint terms over their tolerance at the current point.
  std::string violatedTermNames() const {
    std::string names;
    for (Eigen::Index k = 0; k < cur_.worst.size(); ++k)
      if (cur_.worst[k] >= tol_[k]) names += (names.empty() ? "'" : ", '") + (*cnts_)[static_cast<std::size_t>(k)].name + "'";
    return names;
  }

  void record(const ScoIterationRecord& rec) {
    res_.history.push_back(rec);
    if (s_.callback) s_.callback(rec);
  }

  const ScoProblem& p_;
  const ScoSettings& s_;
  ScoResult& res_;
  std::chrono::steady_clock::time_point t_start_;
  ScoEngine eng_;
  const std::vector<ScoConstraintTerm>* cnts_ = &eng_.constraints();  // eng_'s terms (more once elastic)
  Eigen::VectorXd mu_, tol_, x_;
  ScoPoint cur_;
  double delta_ = 0.0;
  double inexact_gap_ = 0.0;  // duality gap of the last QP ended by qp_inexact_step (the model's gain it left)
  bool need_convexify_ = true, penalties_changed_ = false;
};

// The first problem with solveSco()'s input (variables declared, x0's size and values, settings), or "".
inline std::string scoInputError(const ScoProblem& problem, const Eigen::VectorXd& x0, const ScoSettings& settings) {
  const Eigen::Index n = problem.numVariables();
  if (n == 0) return "problem: expected setVariables() to be called, got no variables";
  if (x0.size() != n) return detail::cat("x0: expected size ", n, ", got ", x0.size());
  if (!x0.allFinite()) return "x0: expected finite values, got NaN or infinity";
  return validateScoSettings(settings);
}

}  // namespace detail

/// @brief Minimize a ScoProblem from x0 by penalty SQP with a trust region (TrajOpt's BasicTrustRegionSQP).
///
/// x0 is first clamped into [lb, ub]. Every QP solve is recorded in ScoResult::history and passed to
/// `settings.callback`. Never throws for algorithmic outcomes; exceptions thrown by user callbacks propagate.
/// @param problem the problem (costs, constraints, bounds).
/// @param x0 initial point (size n).
/// @param settings solver settings.
/// @return the result with status, reason, best point and diagnostics.
/// @note Implements the SCO scheme the paper uses for Eqs. (1)-(7) (TrajOpt, Schulman et al. 2014, Alg. 1-2).
inline ScoResult solveSco(const ScoProblem& problem, const Eigen::VectorXd& x0, const ScoSettings& settings = {}) {
  const auto t_start = std::chrono::steady_clock::now();
  ScoResult res;
  if (std::string bad = detail::scoInputError(problem, x0, settings); !bad.empty()) {
    res.status = ScoStatus::InvalidInput;
    res.reason = std::move(bad);
    res.total_time = detail::scoSeconds(t_start);
    return res;
  }
  detail::ScoDriver sqp(problem, settings, res, t_start);
  return sqp.run(x0);
}

}  // namespace vkc

