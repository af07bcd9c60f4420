/// @file
/// @brief Warm-started replanning for model-predictive use: the previous plan, shifted in time by the waypoints
/// executed since, re-optimized from a new start state among changed obstacles.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "vkc/planning/planner.hpp"

namespace vkc {

/// @brief Settings of replan() beyond the planner's.
struct ReplanOptions {
  /// Waypoints of the previous plan executed since it was made (>= 0): the warm start drops them and holds the
  /// last waypoint for as many steps. 0 when the previous plan is re-optimized from a perturbed start.
  int shift_steps = 0;
  /// When the warm-started optimization fails validation, go on with the attempts of plan() (goal IK and a fresh
  /// initialization); false returns the warm start's outcome.
  bool fallback = true;
  /// Initial trust box of the warm-started optimization (ScoSettings::initial_trust_box_size, > 0 and at least
  /// the options' `sco.min_trust_box_size`). The warm start lies next to its optimum: from a 5 cm push the steps
  /// are centimetres, and a cold plan's 0.2 box made the door act's first QP a rejected step in most cycles
  /// (the door replay of bench_planning, BM_ReplanDoor, base pushed by up to 5 cm: 3.0 SCO iterations and 4.1 QPs
  /// per act cycle with 0.2 and 3 %; 2.0 and 2.7 with 0.02 and `feasible_improve_frac` below).
  double initial_trust_box = 0.02;
  /// ScoSettings::feasible_improve_frac of the warm-started optimization, in [0, 1): it stops at a feasible point
  /// whose convex model predicts a gain below this fraction of the merit. A replan only has to hand the robot a
  /// valid trajectory for the next cycle, which is replanned again; the cold plan's 3 % spends a QP per cycle on
  /// improvements of a few percent of the cost. BM_ReplanDoor, quiet machine, act cycles pushed / unperturbed:
  /// median 6.2 / 6.4 ms with 0.1, 5.1-5.2 / 4.85 ms with 0.3, 5.1-5.2 / 4.75 ms with 0.5; every cycle with a
  /// collision-free start validated in each. A stop this early needs PlannerOptions::closed_chain_start_tolerance
  /// at the optimizer's own tolerance: with its old 1e-3, 5 of 280 act cycles at 0.2 failed, the stopped plan's
  /// waypoint 1.37 mm off the closed chain refused as the next start.
  double feasible_improve_frac = 0.3;
  /// Where the QPs keep their last fill-reducing ordering across replan() calls (QpSettings::ordering_memory; it
  /// replaces the options' `sco.qp.ordering_memory` when set): give every cycle of a replanning loop the same one,
  /// so that a cycle's first QP derives its ordering from the previous cycle's last instead of a fresh AMD (its
  /// contact rows differ in a few rows). Empty: every solveSco() starts its own. The plans then depend on the
  /// previous cycles' patterns, by rounding only; not thread-safe (one memory per loop).
  std::shared_ptr<QpOrderingMemory> qp_ordering_memory;
};

/// @brief Check replan()'s input against the problem: the previous trajectory (T x n with T = options.steps, n the
///   chain's DoF, finite), its goal configuration (empty or size n, finite), the new start (size n, finite), the
///   changed obstacles (a non-empty name each), `replan.shift_steps` in [0, T - 1], `replan.initial_trust_box`
///   finite and at least `options.sco.min_trust_box_size` (and > 0), and `replan.feasible_improve_frac` in [0, 1).
/// @param problem the problem of the previous plan.
/// @param previous the previous plan.
/// @param new_start the start state of the new plan.
/// @param changed_obstacles obstacles that moved or appeared.
/// @param options planner settings (its `steps` is T).
/// @param replan replanning settings.
/// @return empty when valid, else `<item>: expected ..., got ...` for the first invalid item.
inline std::string validateReplanInput(const PlanningProblem& problem, const PlanResult& previous,
                                       const Eigen::VectorXd& new_start,
                                       const std::vector<StaticObstacle>& changed_obstacles,
                                       const PlannerOptions& options, const ReplanOptions& replan) {
  const int n = problem.model.nq(), T = options.steps;
  const Eigen::MatrixXd& P = previous.trajectory;
  if (P.rows() != T || P.cols() != n)
    return detail::cat("previous.trajectory: expected ", T, " x ", n, " (options.steps x the chain's DoF), got ",
                       P.rows(), " x ", P.cols());
  if (!P.allFinite()) return "previous.trajectory: expected finite values, got NaN or infinity";
  const Eigen::VectorXd& g = previous.goal_configuration;
  if (g.size() != 0 && (g.size() != n || !g.allFinite()))
    return detail::cat("previous.goal_configuration: expected empty or ", n, " finite values, got ", g.size(),
                       g.allFinite() ? " values" : " values with NaN or infinity");
  if (new_start.size() != n || !new_start.allFinite())
    return detail::cat("new_start: expected ", n, " finite values, got ", new_start.size(),
                       new_start.allFinite() ? " values" : " values with NaN or infinity");
  for (std::size_t i = 0; i < changed_obstacles.size(); ++i)
    if (changed_obstacles[i].name.empty())
      return detail::cat("changed_obstacles[", i, "]: expected a name (an obstacle of the problem to replace, or a "
                         "new one), got an empty one");
  if (replan.shift_steps < 0 || replan.shift_steps > T - 1)
    return detail::cat("replan.shift_steps: expected a count in [0, ", T - 1, "], got ", replan.shift_steps);
  if (!std::isfinite(replan.initial_trust_box) || replan.initial_trust_box <= 0.0 ||
      replan.initial_trust_box < options.sco.min_trust_box_size)
    return detail::cat("replan.initial_trust_box: expected a finite size > 0 and >= options.sco.min_trust_box_size = ",
                       options.sco.min_trust_box_size, ", got ", replan.initial_trust_box);
  if (!(replan.feasible_improve_frac >= 0.0 && replan.feasible_improve_frac < 1.0))
    return detail::cat("replan.feasible_improve_frac: expected a fraction in [0, 1), got ",
                       replan.feasible_improve_frac);
  return {};
}

/// @brief The warm start of replan(): the previous trajectory shifted by `shift` waypoints (the last one held), plus
///   the start offset `new_start - shifted[0]` fading out linearly, so that waypoint 1 is the new start and the last
///   one the previous plan's last.
/// @param previous T x n trajectory (T >= 2).
/// @param new_start the new start (size n).
/// @param shift waypoints to drop, in [0, T - 1].
/// @return the T x n initial trajectory.
inline Eigen::MatrixXd shiftedWarmStart(const Eigen::MatrixXd& previous, const Eigen::VectorXd& new_start, int shift) {
  const Eigen::Index T = previous.rows();
  check(T >= 2 && new_start.size() == previous.cols() && shift >= 0 && shift < T,
        "shiftedWarmStart: expected T >= 2 waypoints, a start of their size and a shift in [0, T - 1], got T = ", T,
        ", start size ", new_start.size(), " for ", previous.cols(), " columns, shift ", shift);
  Eigen::MatrixXd w(T, previous.cols());
  for (Eigen::Index t = 0; t < T; ++t) w.row(t) = previous.row(std::min<Eigen::Index>(t + shift, T - 1));
  const Eigen::RowVectorXd offset = new_start.transpose() - w.row(0);
  for (Eigen::Index t = 0; t < T; ++t) w.row(t) += (1.0 - static_cast<double>(t) / (T - 1.0)) * offset;
  return w;
}

/// @brief Replan from a new start state among changed obstacles, warm-started from a previous plan of the same
///   problem (model-predictive use while the robot moves).
///
/// The new problem is `problem` with start `new_start` and each of `changed_obstacles` replacing the problem's
/// obstacle of its name (or added, for a new name). The first attempt optimizes shiftedWarmStart() of the previous
/// trajectory (shifted by `replan.shift_steps`), with the previous goal configuration as the goal attraction's
/// target (PlannerOptions::goal_attraction_weight): no goal IK and no A*, and an SCO that starts next to its
/// optimum (the QP's interior point solves each subproblem afresh, so the warm start is the SCO's), from the trust
/// box `replan.initial_trust_box` and with the stop `replan.feasible_improve_frac`. It is
/// validated like plan()'s (validatePlan()); if it fails and `replan.fallback` is set, the attempts of plan()
/// follow (its reason then starts with "attempt 0 ...", the warm start). Everything else is plan()'s: the same
/// checks, statuses, time limit, Eqs. (1)-(7).
/// @param problem the problem of the previous plan (goals, closed chains, latches, obstacles).
/// @param previous the previous plan (its `trajectory`, T x n, and `goal_configuration`).
/// @param new_start the start state now (size n).
/// @param changed_obstacles obstacles that moved (same name) or appeared (new name).
/// @param options planner settings (the previous plan's; `steps` must be its T).
/// @param replan replanning settings.
/// @return plan()'s result for the new problem; InvalidProblem naming the item for bad input
///   (validateReplanInput()). Never throws.
inline PlanResult replan(const PlanningProblem& problem, const PlanResult& previous, const Eigen::VectorXd& new_start,
                         const std::vector<StaticObstacle>& changed_obstacles, const PlannerOptions& options = {},
                         const ReplanOptions& replan = {}) {
  if (std::string e = validateReplanInput(problem, previous, new_start, changed_obstacles, options, replan);
      !e.empty()) {
    PlanResult r;
    r.status = PlanStatus::InvalidProblem;
    r.reason = e;
    return r;
  }
  PlanningProblem p = problem;
  p.start = new_start;
  for (const StaticObstacle& o : changed_obstacles) {
    auto it = std::find_if(p.obstacles.begin(), p.obstacles.end(),
                           [&](const StaticObstacle& x) { return x.name == o.name; });
    if (it != p.obstacles.end()) *it = o;
    else p.obstacles.push_back(o);
  }
  const detail::WarmStart warm{shiftedWarmStart(previous.trajectory, new_start, replan.shift_steps),
                               previous.goal_configuration, replan.fallback, replan.initial_trust_box,
                               replan.feasible_improve_frac};
  if (!replan.qp_ordering_memory) return detail::planImpl(p, options, &warm);
  PlannerOptions o = options;
  o.sco.qp.ordering_memory = replan.qp_ordering_memory;
  return detail::planImpl(p, o, &warm);
}

}  // namespace vkc
