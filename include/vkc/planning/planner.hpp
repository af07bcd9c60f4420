/// @file
/// @brief The VKC planner: one trajectory optimization (Eqs. (1)-(7) of the paper) from a start to ONE goal,
/// initialized Stationary, Interpolated or A*-based (Sec. IV-B), solved by SCO, validated independently.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/kinematics/ur_ik.hpp"
#include "vkc/optim/sco.hpp"
#include "vkc/planning/base_model.hpp"
#include "vkc/planning/detail/timing.hpp"
#include "vkc/planning/initialization.hpp"
#include "vkc/planning/problem.hpp"
#include "vkc/planning/scene_contacts.hpp"
#include "vkc/planning/trajectory_terms.hpp"
#include "vkc/planning/validation.hpp"

namespace vkc {

/// @brief How the initial trajectory is made (Sec. IV-B of the paper).
enum class InitMethod {
  Stationary,    ///< every waypoint = start
  Interpolated,  ///< linear from the start to an IK goal configuration
  AStar          ///< A* base path to the goal configuration's base, other joints interpolated
};

/// @brief Name of an initialization method.
/// @param m the method.
/// @return "stationary", "interpolated" or "astar".
inline const char* toString(InitMethod m) {
  switch (m) {
    case InitMethod::Stationary: return "stationary";
    case InitMethod::Interpolated: return "interpolated";
    case InitMethod::AStar: return "astar";
  }
  return "unknown";
}

/// @brief Outcome of plan().
enum class PlanStatus {
  Success,                   ///< the trajectory passed validatePlan()
  InvalidProblem,            ///< malformed problem (sizes, NaN, unknown names): see the reason
  GoalJointNotInChain,       ///< a joint goal names a joint that is not a movable chain joint
  StartOutsideLimits,        ///< the start violates a joint limit or a joint latch (latch.hpp)
  StartInCollision,          ///< the start penetrates an obstacle or itself
  StartViolatesClosedChain,  ///< the start does not satisfy the closed chain of Eq. (2)
  GoalUnreachable,           ///< a goal value outside the limits, or no collision-free goal configuration by IK
  NotConverged,              ///< the optimizer's result failed validation (reason: SCO status + failed checks)
  TimeLimit                  ///< the planning time limit was reached
};

/// @brief Name of a plan status.
/// @param s the status.
/// @return a static string such as "Success".
inline const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Success: return "Success";
    case PlanStatus::InvalidProblem: return "InvalidProblem";
    case PlanStatus::GoalJointNotInChain: return "GoalJointNotInChain";
    case PlanStatus::StartOutsideLimits: return "StartOutsideLimits";
    case PlanStatus::StartInCollision: return "StartInCollision";
    case PlanStatus::StartViolatesClosedChain: return "StartViolatesClosedChain";
    case PlanStatus::GoalUnreachable: return "GoalUnreachable";
    case PlanStatus::NotConverged: return "NotConverged";
    case PlanStatus::TimeLimit: return "TimeLimit";
  }
  return "Unknown";
}

/// @brief Settings of plan(); defaults follow the authors' settings (experiments.md) where they exist.
struct PlannerOptions {
  int steps = 30;                      ///< T
  InitMethod init = InitMethod::AStar; ///< initialization
  double velocity_weight = 5.0;        ///< \f$W_{vel}\f$ of non-base joints (Eq. (1))
  double base_velocity_weight = 40.0;  ///< \f$W_{vel}\f$ of base x and y (authors: 30-49)
  double acceleration_weight = 5.0;    ///< \f$W_{acc}\f$ of every joint (Eq. (1))
  double velocity_limit = 0.5;         ///< \f$\xi_{vel}\f$ per step (Eq. (5))
  double acceleration_limit = 0.3;     ///< \f$\xi_{acc}\f$ per step (Eq. (5))
  double safety_distance = 0.01;       ///< \f$d_{safe}\f$ of Eqs. (6), (7) (m)
  double collision_buffer = 0.04;      ///< contacts within d_safe + buffer are linearized (m)
  /// Largest (estimated) motion of a geometry pair between the optimizer's swept-collision samples (m; see
  /// SceneContactSource). At most 2 d_safe, so a converged plan does not dip below 0 between samples; smaller
  /// values sample more densely (slower), larger ones may miss dips between samples.
  double collision_resolution = 0.02;
  int collision_max_substeps = 32;     ///< no sample step shorter than 1 / this of a segment
  /// The optimizer's collision sampling sweeps the T - 1 segments in this many consecutive runs, each started by a
  /// scene query at its first waypoint (SceneContactSource): the unit of work of `threads`. The plan depends on it
  /// (a run's start is sampled afresh), never on `threads`; more runs than threads gain nothing, and with the
  /// default 1 the threads have nothing to share, so set both (e.g. 2 and 2). 1 keeps the plans of the single
  /// sweep: with 2 as the default, the household narrow door's goto failed on 7 more of 21 starts.
  int collision_chunks = 1;
  /// Threads of plan() (>= 1; the calling thread is one of them): the runs of the collision sampling
  /// (`collision_chunks`) are swept in parallel, each thread over its own copy of the collision scene, and the
  /// validation's collision check shares its segments among them (validatePlan()). The plan is bit-identical for
  /// every count; 1 (the default) starts no thread.
  int threads = 1;
  double collision_penalty = 10.0;     ///< initial \f$\mu\f$ of the collision term (authors: 10)
  double closed_chain_penalty = 10.0;  ///< initial \f$\mu\f$ of the closed chain (authors: weight 10)
  double joint_goal_penalty = 100.0;   ///< initial \f$\mu\f$ of joint goals (authors: 100)
  double pose_goal_penalty = 10.0;     ///< initial \f$\mu\f$ of pose goals (authors: 10)
  /// T below which the initial penalties of the per-waypoint constraints (`collision_penalty`,
  /// `closed_chain_penalty`, `latch_penalty`, `base.penalty`) and of the joint goals grow as \f$(T_{ref} / T)^2\f$;
  /// 0 keeps them as given for every T. The \f$\ell_1\f$ penalty of a constraint is exact only when \f$\mu\f$
  /// exceeds the constraint's multiplier, and for the same motion in fewer waypoints the multipliers grow: each
  /// step is longer (a larger pull of Eq. (1)'s smoothness) and fewer rows share it. The authors' penalties are for
  /// T = 30; at T = 15 they leave the door's first penalty pass stuck on a violated row, and the second pass
  /// restarts from a collapsed trust box. Joint goals are linear rows (their model is exact, a larger \f$\mu\f$
  /// costs the trust region nothing); the pose goals keep `pose_goal_penalty`: on their curved rows a larger
  /// \f$\mu\f$ makes the trust region reject the steps that trade goal error for smoothness. Set it to the T the
  /// penalties were tuned for.
  int penalty_reference_steps = 30;
  /// Factor \f$\kappa\f$ of the initial penalties of the pose goals (Eq. (3)) and of the collision term (Eqs. (6),
  /// (7)) against the initial trajectory's smoothness tension \f$\tau\f$ (detail::smoothnessTension(): the largest
  /// \f$2\|W_{vel}(q_{t+1} - q_t)\|\f$ over its steps, the pull of Eq. (1) on a waypoint of a uniform motion): each
  /// starts at \f$\max(\mu, \kappa\tau)\f$. The \f$\ell_1\f$ penalty holds a row only while \f$\mu\f$ exceeds its
  /// multiplier, and a row that holds the end (a goal) or a waypoint (a contact) of a long motion against that pull
  /// carries a multiplier of about \f$\tau\f$, which grows with the length of each step: a 6 m reach at T = 30 with
  /// the base weight 40 has \f$\tau \approx 17\f$, above the authors' 10, and its first penalty pass trades the
  /// hand's goal for a shorter base path (metres off the goal, the base turned back), a basin the later passes do
  /// not leave. Motions with \f$\kappa\tau\f$ below the given penalties keep them. 0 disables it.
  double motion_penalty_factor = 4.0;
  /// Goal configurations of an act on a closed chain (Eq. (2)) in which the base follows the object: at most this
  /// many, made and tried only when the drawn seeds give fewer than GoalIkOptions::keep_solutions
  /// (GoalIkOptions::fallback_seed_source, when the caller gives no fallback seeds), with a Holonomic base and a UR
  /// arm. The goal
  /// joints displace the object's fixed link from where the hand holds it by a shift s (its horizontal part); the
  /// base is put at the start's pose moved by f s for f = 1, 0.9, ..., 0.2 in turn, and at each the arm's
  /// collision-free closed-form solution (solveUrIk()) nearest the start's arm, if any, is a seed
  /// (detail::followingActSeeds()). The drawn seeds of whole-chain IK rarely find one where the base has little room
  /// (a drawer pulled toward a table across a 1.25 m corridor: a whole-chain solution moves the base by the whole
  /// shift, into the table, and the rest turn it about); these keep it on the pull's line with the arm taking up what
  /// the base cannot. They are solutions of the one goal, ranked with the others by nearness to the start. 0 disables
  /// them.
  int act_follow_seeds = 4;
  /// Initial \f$\mu\f$ of the joint latches (LatchTerm), like the closed chain's and the collisions': the
  /// initialization already turns the key first (scheduleLatchInitialization()), so the term only has to keep it
  /// turned; a larger \f$\mu\f$ (the joint goals' 100) makes the first QPs hold the key harder than the closed
  /// chain lets the hand follow and costs QP solves, with the same success on the door.
  double latch_penalty = 10.0;
  /// How far past its unlatch value the planner turns a latch's key when the goal opens the latched joint
  /// (rad or m): the key's value in the goal configuration and in the initial schedule
  /// (scheduleLatchInitialization()), so that the optimizer starts with the latch released by a margin.
  double latch_key_margin = 0.1;
  /// Largest key change per waypoint in the initial latch schedule (rad or m; scheduleLatchInitialization()).
  double latch_key_step = 0.25;
  /// Weight w of the soft pull of the last waypoint toward the IK goal configuration \f$q_g\f$ (Interpolated and
  /// A* inits): cost \f$w\,\|q_T - q_g\|^2\f$ added to Eq. (1). The goal constraints of Eq. (3) decide what the last
  /// waypoint must satisfy; this term only chooses among the configurations that satisfy them (for a Cartesian goal
  /// the base could otherwise end anywhere the arm still reaches, e.g. squeezed beside a door), so the placement
  /// checked collision-free by IK is the one the optimizer converges to. 0 disables it (the base may then end
  /// beside a door, where the act stage fails); raise it when the plan ends far from the IK goal configuration.
  double goal_attraction_weight = 5.0;
  /// Move the initial trajectory onto the closed chain of Eq. (2) before optimizing (projectOntoClosedChain()).
  bool project_closed_chain_init = true;
  /// Convergence tolerance of the closed-chain terms (Eq. (2)), as a fraction of
  /// ValidationOptions::closed_chain_tolerance (ScoConstraintTerm::tolerance).
  double closed_chain_tolerance_fraction = 0.25;
  /// Convergence tolerance of pose goals (Eq. (3)), as a fraction of each goal's PoseGoalSpec::tolerance.
  double pose_goal_tolerance_fraction = 0.25;
  /// Convergence tolerance of the collision term (Eqs. (6), (7)), as a fraction of `safety_distance`: the samples
  /// keep at least (1 - this) d_safe clearance.
  double collision_tolerance_fraction = 0.2;
  double start_penetration_tolerance = 0.0;  ///< deeper start penetration is StartInCollision (m)
  /// A larger closed-chain error of the start (Eq. (2), largest pose-error component) is StartViolatesClosedChain.
  /// The default is the optimizer's own closed-chain tolerance at the defaults (closed_chain_tolerance_fraction x
  /// ValidationOptions::closed_chain_tolerance), so that any waypoint of a converged plan is a valid start for the
  /// next plan or replan() (with 1e-3, 5 of 280 pushed act cycles of BM_ReplanDoor started 1.37 mm off and failed
  /// when the warm attempt stopped at 20 % improvement).
  double closed_chain_start_tolerance = 2.5e-3;
  int attempts = 2;                    ///< plan attempts, each with the next goal configuration (IK seed)
  double time_limit = 10.0;            ///< overall wall-time limit (s)
  ScoSettings sco = defaultSco();      ///< SCO settings (time limit capped by time_limit)
  GridOptions grid;                    ///< A* grid
  GoalIkOptions ik;                    ///< goal-configuration IK (`face_target` is set for a DifferentialDrive base)
  ValidationOptions validation;        ///< validation tolerances (velocity/acceleration limits copied from above)
  /// The base model of the virtual base (base_model.hpp), in every stage of a task: Holonomic (the paper's), or
  /// DifferentialDrive, which adds the no-side-slip rows (LateralSlipTerm) and the base's motion limits
  /// (BaseMotionTerm) to the problem, initializes the base as a drive along the A* path (driveInitialization());
  /// on a closed chain (an act) as a straight drive to the goal placement, re-timed by the object's schedule
  /// (closedChainDriveInitialization()); and is checked by the validation (copied into `validation.base`).
  BaseModelOptions base;
  /// A goal configuration the caller already found for a problem (planTask()'s probe of a differential-drive task:
  /// its reach's): called with the problem on plan()'s first attempt before the goal search, it returns a
  /// configuration of the problem's nq entries, or an empty vector for none (another problem). One given is solved as
  /// the goal search's only seed (hintedGoal(): a solution of the same goal converges where it is and is checked for
  /// collisions as any); if it gives no solution the goal search runs as without it. Empty (the default): none.
  std::function<Eigen::VectorXd(const PlanningProblem&)> goal_hint;

  /// @brief SCO settings used by default: the VKC authors' values (constraint tolerance 1e-3, trust expand 1.5 /
  /// shrink 0.5, min trust box 1e-3, min approx improve 1e-3), 100 iterations per penalty pass; the interior-point
  /// QP with tolerance 3e-3 (polishing and at most 1000 iterations apply to its ADMM fallback), no second-order
  /// correction; and a stop at feasible points whose predicted gain is below 3 % of the merit
  /// (ScoSettings::feasible_improve_frac; the terms' own tolerances are set by plan(), see the `*_tolerance_fraction`
  /// options): late iterations past that point only push violations below what validation checks, at the cost's
  /// expense; and a stop after an accepted feasible step that the convex model predicted within 5 % without
  /// touching the trust box (ScoSettings::exact_model_stop): the QP after it only confirms convergence. A
  /// tighter window solves that QP more often; a looser one may skip a QP that would still find a gain (the plan
  /// is then valid but less optimal).
  /// @return the settings.
  static ScoSettings defaultSco() {
    ScoSettings s;
    s.cnt_tolerance = 1e-3;
    s.trust_expand_ratio = 1.5;
    s.trust_shrink_ratio = 0.5;
    s.min_trust_box_size = 1e-3;
    s.min_approx_improve = 1e-3;
    s.max_iter = 100;
    s.initial_trust_box_size = 0.2;
    s.qp.eps_abs = 3e-3;
    s.qp.eps_rel = 3e-3;
    s.qp.max_iter = 1000;
    s.qp.polish = true;
    // the interior-point QP (ScoSettings::defaultQp()) returns exact steps; the second-order correction then
    // costs QP solves without a validated gain
    s.second_order_correction = false;
    s.feasible_improve_frac = 3e-2;
    s.exact_model_stop = 5e-2;
    return s;
  }
};

/// Largest T accepted by plan() (PlannerOptions::steps; the paper uses 30).
inline constexpr int kMaxPlanSteps = 10000;
/// Largest PlannerOptions::collision_max_substeps accepted by plan(): the contact source's sampling of one segment
/// is bounded by twice this per pair (SceneContactSource), so larger values only buy unbounded work.
inline constexpr int kMaxCollisionSubsteps = 4096;
/// Largest PlannerOptions::threads accepted by plan().
inline constexpr int kMaxPlanThreads = 256;

/// @brief Check every field of PlannerOptions, including its SCO/QP settings (validateScoSettings()), its A*
///   grid (validateGridOptions()), its goal IK (validateGoalIkOptions()) and its validation tolerances
///   (validateValidationOptions(); its velocity and acceleration limits are the planner's, copied by plan()).
///
/// Rules: steps (T) in [3, kMaxPlanSteps]; init one of the InitMethod values; the weights of Eq. (1)
/// (velocity_weight, base_velocity_weight, acceleration_weight) finite and >= 0; the limits of Eq. (5)
/// (velocity_limit, acceleration_limit) finite and > 0; safety_distance (\f$d_{safe}\f$ of Eqs. (6), (7)) finite
/// and > 0; collision_buffer finite and >= 0; collision_resolution finite and > 0; collision_max_substeps in
/// [1, kMaxCollisionSubsteps]; collision_chunks in [1, kMaxPlanSteps]; threads in [1, kMaxPlanThreads]; base as
/// validateBaseModelOptions(); the five initial penalties and latch_key_step finite and > 0; goal_attraction_weight,
/// motion_penalty_factor and latch_key_margin finite and >= 0;
/// the three `*_tolerance_fraction` in (0, 1]; start_penetration_tolerance and closed_chain_start_tolerance finite
/// and >= 0; attempts in [1, 1000]; act_follow_seeds in [0, 100]; penalty_reference_steps in [0, kMaxPlanSteps];
/// time_limit > 0 (+infinity: no limit).
/// @param options the options.
/// @return empty when valid, else `options.<field>: expected ..., got <value>` for the first invalid field.
inline std::string validatePlannerOptions(const PlannerOptions& options) {
  const PlannerOptions& o = options;
  auto bad = [](const char* name, double v, const char* expected) {
    return detail::cat("options.", name, ": expected ", expected, ", got ", v);
  };
  auto posFinite = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto nonNegFinite = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (o.steps < 3 || o.steps > kMaxPlanSteps) return bad("steps", o.steps, "T in [3, 10000]");
  if (o.init != InitMethod::Stationary && o.init != InitMethod::Interpolated && o.init != InitMethod::AStar)
    return bad("init", static_cast<int>(o.init), "InitMethod::Stationary (0), Interpolated (1) or AStar (2)");
  for (const auto& [name, v] : {std::pair<const char*, double>{"velocity_weight", o.velocity_weight},
                                {"base_velocity_weight", o.base_velocity_weight},
                                {"acceleration_weight", o.acceleration_weight},
                                {"collision_buffer", o.collision_buffer},
                                {"goal_attraction_weight", o.goal_attraction_weight},
                                {"motion_penalty_factor", o.motion_penalty_factor},
                                {"latch_key_margin", o.latch_key_margin},
                                {"start_penetration_tolerance", o.start_penetration_tolerance},
                                {"closed_chain_start_tolerance", o.closed_chain_start_tolerance}})
    if (!nonNegFinite(v)) return bad(name, v, "a finite value >= 0");
  for (const auto& [name, v] : {std::pair<const char*, double>{"velocity_limit", o.velocity_limit},
                                {"acceleration_limit", o.acceleration_limit},
                                {"safety_distance", o.safety_distance},
                                {"collision_resolution", o.collision_resolution},
                                {"collision_penalty", o.collision_penalty},
                                {"closed_chain_penalty", o.closed_chain_penalty},
                                {"joint_goal_penalty", o.joint_goal_penalty},
                                {"pose_goal_penalty", o.pose_goal_penalty},
                                {"latch_penalty", o.latch_penalty},
                                {"latch_key_step", o.latch_key_step}})
    if (!posFinite(v)) return bad(name, v, "a finite value > 0");
  for (const auto& [name, v] : {std::pair<const char*, double>{"closed_chain_tolerance_fraction",
                                                               o.closed_chain_tolerance_fraction},
                                {"pose_goal_tolerance_fraction", o.pose_goal_tolerance_fraction},
                                {"collision_tolerance_fraction", o.collision_tolerance_fraction}})
    if (!(v > 0.0 && v <= 1.0)) return bad(name, v, "a fraction in (0, 1]");
  if (o.collision_max_substeps < 1 || o.collision_max_substeps > kMaxCollisionSubsteps)
    return bad("collision_max_substeps", o.collision_max_substeps, "a count in [1, 4096]");
  if (o.collision_chunks < 1 || o.collision_chunks > kMaxPlanSteps)
    return bad("collision_chunks", o.collision_chunks, "a count in [1, 10000]");
  if (o.threads < 1 || o.threads > kMaxPlanThreads)
    return bad("threads", o.threads, "a thread count in [1, 256]");
  if (o.attempts < 1 || o.attempts > 1000) return bad("attempts", o.attempts, "a count in [1, 1000]");
  if (o.act_follow_seeds < 0 || o.act_follow_seeds > 100)
    return bad("act_follow_seeds", o.act_follow_seeds, "a count in [0, 100]");
  if (o.penalty_reference_steps < 0 || o.penalty_reference_steps > kMaxPlanSteps)
    return bad("penalty_reference_steps", o.penalty_reference_steps, "a T in [0, 10000] (0: no scaling)");
  if (!(o.time_limit > 0.0)) return bad("time_limit", o.time_limit, "a value > 0 in seconds (+infinity: no limit)");
  if (std::string e = validateScoSettings(o.sco, "options.sco."); !e.empty()) return e;
  if (std::string e = validateGridOptions(o.grid, "options.grid."); !e.empty()) return e;
  if (std::string e = validateGoalIkOptions(o.ik, "options.ik."); !e.empty()) return e;
  if (std::string e = validateBaseModelOptions(o.base, "options.base."); !e.empty()) return e;
  ValidationOptions v = o.validation;
  v.velocity_limit = o.velocity_limit;  // as plan() uses them
  v.acceleration_limit = o.acceleration_limit;
  v.base = o.base;
  return validateValidationOptions(v, "options.validation.");
}

/// @brief Wall time of a plan() call, split by activity (seconds). With PlannerOptions::threads > 1, `kinematics` and
/// `collision` sum the times of every thread of the collision sampling, so they can exceed their share of `total`.
struct PlanTiming {
  double total = 0.0;       ///< everything
  double ik = 0.0;          ///< goal-configuration IK (with its collision checks), closed-chain projection of the init
  double astar = 0.0;       ///< grid building and A*
  double kinematics = 0.0;  ///< FK and Jacobians inside the optimizer (pose terms and contact linearization)
  double collision = 0.0;   ///< collision queries inside the optimizer
  double qp = 0.0;          ///< QP setup and solves
  double validation = 0.0;  ///< validatePlan()
};

/// @brief Result of plan().
struct PlanResult {
  PlanStatus status = PlanStatus::InvalidProblem;  ///< outcome
  std::string reason;                               ///< what went wrong (names the joint, link or pair)
  Eigen::MatrixXd trajectory;                       ///< T x n chain trajectory (empty on early failure)
  std::vector<std::string> joint_names;             ///< chain joint names (columns of `trajectory`)
  Eigen::MatrixXd model_trajectory;                 ///< T x N trajectory of the full scene model (if known)
  std::vector<std::string> model_joint_names;       ///< the scene model's joint names (columns of the above)
  Eigen::MatrixXd initial_trajectory;               ///< the initialization that was optimized
  Eigen::VectorXd goal_configuration;               ///< the IK goal configuration used (if any)
  std::vector<Eigen::Vector2d> base_path;           ///< A* base path (if A* was used and found one)
  ValidationReport validation;                      ///< the independent check of `trajectory`
  /// Worst violation per constraint type (from `validation`), indexed by static_cast<int>(ConstraintType).
  std::array<double, kNumConstraintTypes> worst_violation{};
  ScoResult sco;                                    ///< the SCO run of the last attempt (history, statuses)
  int attempts = 0;                                 ///< attempts made
  PlanTiming timing;                                ///< time split
};

namespace detail {

inline ScoConstraintTerm wrapTerm(std::shared_ptr<NonlinearTerm> term, double penalty, int n, double* clock) {
  ScoConstraintTerm c;
  c.name = term->name();
  c.kind = term->isEquality() ? ScoConstraintKind::Equality : ScoConstraintKind::Inequality;
  c.initial_penalty = penalty;
  c.evaluate = [term, clock](const Eigen::VectorXd& x) {
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::VectorXd v = term->evaluate(x);
    if (clock) *clock += secondsSince(t0);
    return v;
  };
  c.linearize = [term, n, clock](const Eigen::VectorXd& x) {
    const auto t0 = std::chrono::steady_clock::now();
    TermLinearization lin = term->linearize(x);
    ScoLinearization out = ScoLinearization::fromTriplets(std::move(lin.values), lin.jacobian, n);
    if (clock) *clock += secondsSince(t0);
    return out;
  };
  return c;
}

inline ScoConstraintTerm wrapLinearSoft(const LinearTerm& lt, double penalty, int n) {
  // l <= Ax <= u as two inequality rows per row: Ax - u <= 0 and l - Ax <= 0.
  auto term = std::make_shared<LinearTerm>(lt);
  ScoConstraintTerm c;
  c.name = lt.name();
  c.kind = ScoConstraintKind::Inequality;
  c.initial_penalty = penalty;
  auto values = [term](const Eigen::VectorXd& x) {
    const Eigen::VectorXd a = term->evaluate(x);
    Eigen::VectorXd v(2 * a.size());
    v << a - term->upper(), term->lower() - a;
    return v;
  };
  c.evaluate = values;
  c.linearize = [term, values, n](const Eigen::VectorXd& x) {
    Triplets t;
    for (const auto& e : term->entries()) {
      t.emplace_back(e.row(), e.col(), e.value());
      t.emplace_back(e.row() + term->rows(), e.col(), -e.value());
    }
    return ScoLinearization::fromTriplets(values(x), t, n);
  };
  return c;
}

inline Eigen::SparseMatrix<double> toSparse(const LinearTerm& lt, int n) {
  Eigen::SparseMatrix<double> A(lt.rows(), n);
  A.setFromTriplets(lt.entries().begin(), lt.entries().end());
  return A;
}

}  // namespace detail

namespace detail {

/// A failed input check: the status plan() returns and why (status Success: the check passed).
struct PlanCheck {
  PlanStatus status = PlanStatus::Success;  ///< outcome of the check
  std::string reason;                       ///< why it failed
};

/// The checks of plan() before anything is computed: options, problem, sizes, goal joints and their limits.
inline PlanCheck checkPlanInput(const PlanningProblem& problem, const PlannerOptions& options) {
  const Model& m = problem.model;
  if (std::string e = validatePlannerOptions(options); !e.empty()) return {PlanStatus::InvalidProblem, e};
  for (std::size_t i = 0; i < problem.joint_goals.size(); ++i) {
    const JointGoalSpec& g = problem.joint_goals[i];
    if (!m.hasJoint(g.joint) || m.jointQIndex(m.jointIndex(g.joint)) < 0)
      return {PlanStatus::GoalJointNotInChain,
              cat("joint_goals[", i, "]: goal joint '", g.joint, "' is not a movable joint of the chain '", m.name(), "'")};
  }
  if (std::string e = validatePlanningProblem(problem); !e.empty()) return {PlanStatus::InvalidProblem, e};
  if (options.base.model == BaseModel::DifferentialDrive)
    for (std::size_t b = 0; b < 3; ++b)
      if (problem.base_joints.size() != 3 || !m.hasJoint(problem.base_joints[b]) ||
          m.jointQIndex(m.jointIndex(problem.base_joints[b])) < 0)
        return {PlanStatus::InvalidProblem,
                cat("options.base.model: DifferentialDrive needs the planar base joints (x, y, yaw) of "
                    "problem.base_joints in the chain '", m.name(), "', got ",
                    problem.base_joints.size() == 3 ? cat("'", problem.base_joints[b], "', not a movable joint of it")
                                                    : cat(problem.base_joints.size(), " base joint names"))};
  const double variables = static_cast<double>(options.steps) * m.nq();
  if (variables > 5e5)
    return {PlanStatus::InvalidProblem, cat("options.steps: T = ", options.steps, " x nq = ", m.nq(), " gives ",
                                            variables, " variables, expected at most 5e5")};
  for (const JointGoalSpec& g : problem.joint_goals) {  // finite tolerance (validated): no limit is bypassed
    const int qi = m.qIndex(g.joint);
    if (g.value + g.tolerance < m.lowerLimits()[qi] || g.value - g.tolerance > m.upperLimits()[qi])
      return {PlanStatus::GoalUnreachable, cat("goal joint '", g.joint, "': value ", g.value, " is outside its limits [",
                                               m.lowerLimits()[qi], ", ", m.upperLimits()[qi], "]")};
  }
  return {};
}

/// The checks of the start state (Eqs. (2), (4), (6)): limits, closed chains, collisions; `scene` is left at it.
inline PlanCheck checkStart(const PlanningProblem& problem, const PlannerOptions& options, CollisionScene& scene) {
  const Model& m = problem.model;
  for (int i = 0; i < m.nq(); ++i)
    if (problem.start[i] < m.lowerLimits()[i] - 1e-9 || problem.start[i] > m.upperLimits()[i] + 1e-9)
      return {PlanStatus::StartOutsideLimits,
              cat("start: joint '", m.qNames()[i], "' = ", problem.start[i], " is outside its limits [",
                  m.lowerLimits()[i], ", ", m.upperLimits()[i], "]")};
  for (const JointLatch& l : problem.latches) {
    const double h = problem.start[m.qIndex(l.latched_joint)], k = problem.start[m.qIndex(l.key_joint)];
    if (!(latchBranches(l, h, k).value() <= options.validation.latch_tolerance))
      return {PlanStatus::StartOutsideLimits,
              cat("start: latch '", l.name, "': '", l.latched_joint, "' = ", h, " is more than its play ", l.play,
                  " from its closed value ", l.closed_value, " while '", l.key_joint, "' = ", k,
                  " is not past its unlatch value ", l.unlatch_angle)};
  }
  Data data(m);
  forwardKinematics(m, data, problem.start);
  for (const ClosedChainSpec& c : problem.closed_chains) {
    const double e = poseError<double>(c.pose, data.link_poses[m.linkIndex(c.link)])
                         .cwiseAbs()
                         .maxCoeff<Eigen::PropagateNaN>();
    if (!(e <= options.closed_chain_start_tolerance))  // a NaN error fails too
      return {PlanStatus::StartViolatesClosedChain,
              cat("start: closed-chain link '", c.link, "' is ", e, " off its fixed pose")};
  }
  scene.update(m, data);
  const std::vector<Contact> cs = scene.contacts(-options.start_penetration_tolerance);
  if (!cs.empty())
    return {PlanStatus::StartInCollision, cat("start: '", cs.front().name_a, "' and '", cs.front().name_b,
                                              "' penetrate by ", -cs.front().distance, " m")};
  return {};
}

/// Whether an SCO run left the initialization untouched without converging (QP failures or the time limit before
/// any accepted step): its x is the initial trajectory, which must not pass for an optimized plan.
inline bool scoDidNotOptimize(const ScoResult& r) {
  return r.accepted_steps == 0 && (r.status == ScoStatus::QpFailure || r.status == ScoStatus::TimeLimit);
}

/// The latches whose latched joint the goal opens, each with the key value held in the goal configuration and in
/// the initial schedule: `latch_key_margin` past its unlatch value, clamped to the key's limits (rad or m).
inline std::vector<std::pair<JointLatch, double>> latchesOpenedByGoal(const PlanningProblem& problem,
                                                                      const PlannerOptions& options) {
  const Model& m = problem.model;
  std::vector<std::pair<JointLatch, double>> opened;  // latch, key target
  for (const JointLatch& l : problem.latches)
    for (const JointGoalSpec& g : problem.joint_goals)
      if (g.joint == l.latched_joint && std::abs(g.value - l.closed_value) - g.tolerance > l.play) {
        const int ki = m.qIndex(l.key_joint);
        opened.push_back({l, std::clamp(l.unlatch_angle + l.direction * options.latch_key_margin, m.lowerLimits()[ki],
                                        m.upperLimits()[ki])});
        break;
      }
  return opened;
}

/// The problem with each opened latch's key as an extra joint goal held at its target (the goal IK and the
/// closed-chain projection keep every goal joint at its value).
inline PlanningProblem withHeldLatchKeys(const PlanningProblem& problem,
                                         const std::vector<std::pair<JointLatch, double>>& opened) {
  PlanningProblem held = problem;
  for (const auto& [l, key] : opened) held.joint_goals.push_back({l.key_joint, key, 0.0});
  return held;
}

/// Where an act on a closed chain ends when the base follows the object (followingActSeeds(),
/// followingDrivePlacement()): `q` the start with the goal joints set, `shift` the horizontal shift of the first
/// closed chain's link from its fixed pose at q, `T_world_flange` the UR flange where that link is at its fixed pose
/// (the joints after the flange as in q), `ref` the arm's joints at q.
struct FollowingFrame {
  Eigen::VectorXd q;                                          ///< the start with the goal joints set
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();            ///< the closed chain link's shift from its pose (m)
  Eigen::Isometry3d T_world_flange = Eigen::Isometry3d::Identity();  ///< the flange that holds the chain closed
  Eigen::Matrix<double, 6, 1> ref = Eigen::Matrix<double, 6, 1>::Zero();  ///< the arm's joints at q
};

/// The FollowingFrame of `problem` (a closed chain, a UR arm of geometry g; d a workspace of its model).
inline FollowingFrame followingFrame(const PlanningProblem& problem, const UrIkGeometry& g, Data& d) {
  const Model& m = problem.model;
  FollowingFrame f;
  f.q = problem.start;
  for (const JointGoalSpec& goal : problem.joint_goals) f.q[m.qIndex(goal.joint)] = goal.value;
  forwardKinematics(m, d, f.q);
  const ClosedChainSpec& cc = problem.closed_chains.front();
  const Eigen::Isometry3d& T_tip = d.link_poses[m.linkIndex(cc.link)];
  f.shift = (cc.pose.translation() - T_tip.translation()).head<2>();
  f.T_world_flange = cc.pose * (d.link_poses[g.flange_link].inverse() * T_tip).inverse();
  for (int i = 0; i < 6; ++i) f.ref[i] = f.q[g.q_index[i]];
  return f;
}

/// The arm of base placement c (its base joints set) that puts the flange at f.T_world_flange: the collision-free
/// closed-form solution (solveUrIk()) nearest f.ref, within the model's limits if `within_limits`; empty if none.
inline Eigen::VectorXd nearestFollowingArm(const Model& m, const UrIkGeometry& g, Data& d, CollisionScene& scene,
                                           const FollowingFrame& f, Eigen::VectorXd c, bool within_limits) {
  forwardKinematics(m, d, c);
  const UrIkResult ik = solveUrIk(g, d.link_poses[g.base_link].inverse() * f.T_world_flange, f.ref);
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd chosen;
  for (const UrIkSolution& sol : ik.solutions) {
    for (int i = 0; i < 6; ++i) c[g.q_index[i]] = sol.q[i];
    if (within_limits && ((c.array() < m.lowerLimits().array()).any() || (c.array() > m.upperLimits().array()).any()))
      continue;
    forwardKinematics(m, d, c);
    scene.update(m, d);
    if (scene.isColliding(0.0)) continue;
    if (const double dist = (sol.q - f.ref).squaredNorm(); dist < best) best = dist, chosen = c;
  }
  return chosen;
}

/// Goal seeds of an act on a closed chain in which the base follows the object (PlannerOptions::act_follow_seeds):
/// `problem` with its goal joints (and held latch keys) as joint goals; the start with the goal joints set, the base
/// moved by f times the horizontal shift of the first closed chain's link from its fixed pose (f = 1, 0.9, ..., 0.2),
/// the arm the collision-free closed-form solution nearest the start's arm. At most `count`, in that order; none
/// without a planar base, a closed chain or a UR arm (urIkGeometry()), or once `deadline` has passed; the seconds
/// spent are added to `clock` if given.
inline std::vector<Eigen::VectorXd> followingActSeeds(const PlanningProblem& problem, CollisionScene& scene, int count,
                                                      std::chrono::steady_clock::time_point deadline,
                                                      double* clock = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Eigen::VectorXd> seeds;
  auto done = [&]() {
    if (clock) *clock += secondsSince(t0);
    return seeds;
  };
  const Model& m = problem.model;
  int ix = -1, iy = -1, iyaw = -1;
  planarBaseIndices(problem, ix, iy, iyaw);
  if (count <= 0 || ix < 0 || iy < 0 || iyaw < 0 || problem.closed_chains.empty()) return done();
  UrIkGeometry g;
  try {
    g = urIkGeometry(m);
  } catch (const InvalidArgument&) {
    return done();  // not a UR arm
  }
  Data d(m);
  const FollowingFrame f = followingFrame(problem, g, d);
  for (int k = 10; k >= 2 && static_cast<int>(seeds.size()) < count && !pastDeadline(deadline); --k) {
    Eigen::VectorXd c = f.q;
    c[ix] += 0.1 * k * f.shift.x();
    c[iy] += 0.1 * k * f.shift.y();
    if (Eigen::VectorXd chosen = nearestFollowingArm(m, g, d, scene, f, c, false); chosen.size() > 0)
      seeds.push_back(std::move(chosen));
  }
  return done();
}

/// The velocity weights of Eq. (1), one per joint of the chain: `velocity_weight` (`base_velocity_weight` on the first
/// two base joints).
inline Eigen::VectorXd velocityWeightsOf(const PlanningProblem& problem, const PlannerOptions& options) {
  const Model& m = problem.model;
  Eigen::VectorXd wv = Eigen::VectorXd::Constant(m.nq(), options.velocity_weight);
  for (std::size_t b = 0; b < problem.base_joints.size() && b < 2; ++b)
    if (m.hasJoint(problem.base_joints[b])) wv[m.qIndex(problem.base_joints[b])] = options.base_velocity_weight;
  return wv;
}

/// The smoothness cost of Eq. (1): `velocity_weight` per joint (`base_velocity_weight` on the first two base
/// joints) and `acceleration_weight`.
inline SmoothnessCost smoothnessCostOf(const PlanningProblem& problem, const PlannerOptions& options,
                                       const TrajectoryLayout& layout) {
  return SmoothnessCost(layout, velocityWeightsOf(problem, options),
                        Eigen::VectorXd::Constant(problem.model.nq(), options.acceleration_weight));
}

/// The smoothness tension of a trajectory (T x n): the largest \f$2\|W_{vel}(q_{t+1} - q_t)\|\f$ over its steps,
/// with the velocity weights of Eq. (1) (velocityWeightsOf()). It is the gradient of Eq. (1)'s velocity part at the
/// last waypoint, and the pull on an inner waypoint where the path bends by a right angle: about the multiplier of a
/// goal or contact row that holds such a waypoint (PlannerOptions::motion_penalty_factor). 0 for fewer than 2 rows.
inline double smoothnessTension(const PlanningProblem& problem, const PlannerOptions& options,
                                const Eigen::MatrixXd& trajectory) {
  const Eigen::VectorXd w = velocityWeightsOf(problem, options);
  double tension = 0.0;
  for (Eigen::Index t = 0; t + 1 < trajectory.rows(); ++t)
    tension = std::max(tension, 2.0 * w.cwiseProduct((trajectory.row(t + 1) - trajectory.row(t)).transpose()).norm());
  return tension;
}

/// The hard linear rows of the per-step velocity and acceleration limits of Eq. (5).
struct MotionLimitRows {
  LinearTerm velocity;      ///< |q_{t+1} - q_t| <= velocity limit
  LinearTerm acceleration;  ///< |q_{t-1} - 2 q_t + q_{t+1}| <= acceleration limit
};

/// The rows of Eq. (5). The QP meets its rows only to its tolerance, so the limits shrink by that much margin
/// (at most 10 %): the validated limits stay the user's (a row met to 1e-3 would otherwise fail the 1e-4
/// validation).
inline MotionLimitRows motionLimitRows(const PlannerOptions& options, const TrajectoryLayout& layout, int n) {
  const double row_margin = 2.0 * (options.sco.qp.eps_abs + options.sco.qp.eps_rel);
  auto shrunk = [&](double limit) { return limit - std::min(row_margin, 0.1 * limit); };
  return {velocityLimits(layout, Eigen::VectorXd::Constant(n, shrunk(options.velocity_limit))),
          accelerationLimits(layout, Eigen::VectorXd::Constant(n, shrunk(options.acceleration_limit)))};
}

/// The tolerances of the final check: `options.validation` with the planner's motion limits of Eq. (5).
inline ValidationOptions plannerValidationOptions(const PlannerOptions& options) {
  ValidationOptions vopt = options.validation;
  vopt.velocity_limit = options.velocity_limit;
  vopt.acceleration_limit = options.acceleration_limit;
  vopt.base = options.base;
  return vopt;
}

/// What plan() fixes before its attempts; the steps of one attempt read it.
struct PlanContext {
  const PlanningProblem& problem;  ///< the problem as given (the SCO problem and the validation)
  const PlanningProblem& held;     ///< the problem with opened latches' keys held (goal IK, projection)
  const PlannerOptions& options;   ///< settings
  const TrajectoryLayout& layout;  ///< T x n variables
  const Eigen::VectorXd& lb;       ///< lower bounds of Eq. (4), q_1 fixed
  const Eigen::VectorXd& ub;       ///< upper bounds of Eq. (4), q_1 fixed
  const SmoothnessCost& cost;      ///< Eq. (1)
  const MotionLimitRows& motion;   ///< Eq. (5)
  const ValidationOptions& vopt;   ///< tolerances of the final check
  const std::vector<std::pair<JointLatch, double>>& opened;  ///< latches the goal opens, key targets
  CollisionScene& scene;                                     ///< the problem's collision scene
  const std::shared_ptr<PlanningClock>& clock;               ///< time in kinematics and collision queries
  std::chrono::steady_clock::time_point t_start;             ///< when plan() started
  std::chrono::steady_clock::time_point deadline;            ///< t_start + time_limit
  std::chrono::steady_clock::time_point validation_deadline;  ///< deadline + 10 % (at most 1 s)
};

/// What a step of an attempt of plan() decided: go on, try the next attempt, stop with a status, or accept the
/// plan (validated).
struct AttemptStep {
  enum Kind { Proceed, Retry, Stop, Accept } kind = Proceed;  ///< what plan() does next
  PlanStatus status = PlanStatus::Success;                    ///< for Stop: the status returned
  std::string reason;                                         ///< for Stop: the reason returned
};

inline double driveActPlacementScore(const PlanContext& c, const Eigen::VectorXd& q, double own, double below);

/// The largest defect (initialTrajectoryDefect() at \f$d_{safe}\f$: m and rad summed over the waypoints) of the
/// straight drive toward the following placement that followingDrivePlacement() accepts: the closed chain's error
/// after the projection, about 1e-7 per waypoint when the drive keeps it, and no contact within \f$d_{safe}\f$.
inline constexpr double kFollowingDriveDefect = 1e-4;

/// The goal placement of an act on a closed chain with a DifferentialDrive base in which the base follows the object
/// along its own heading: the start with the goal joints set, the base moved straight (its yaw kept) by the part along
/// its heading of the horizontal shift s of the first closed chain's link (as in followingActSeeds(), the shift the
/// goal joints give it from where the hand holds it), the arm the collision-free closed-form solution (solveUrIk())
/// nearest the start's arm, which takes up the rest of s. Accepted if the straight drive to it (the initial trajectory
/// the attempt makes, scored by driveActPlacementScore()) keeps \f$d_{safe}\f$ and the closed chain within
/// kFollowingDriveDefect in sum: a drawer pulled along (or nearly along) the base's heading, which the base backs out
/// straight while the arm keeps (nearly) its joints, a drive the optimizer converges from in one or two steps. False
/// (q untouched) otherwise, and without a UR arm or a planar base: the goal search runs.
inline bool followingDrivePlacement(const PlanContext& c, Eigen::VectorXd& q) {
  const PlanningProblem& problem = c.held;
  const Model& m = problem.model;
  int ix = -1, iy = -1, iyaw = -1;
  planarBaseIndices(problem, ix, iy, iyaw);
  if (ix < 0 || problem.closed_chains.empty()) return false;
  UrIkGeometry g;
  try {
    g = urIkGeometry(m);
  } catch (const InvalidArgument&) {
    return false;  // not a UR arm
  }
  Data d(m);
  const FollowingFrame f = followingFrame(problem, g, d);
  const Eigen::Vector2d heading(std::cos(f.q[iyaw]), std::sin(f.q[iyaw]));
  const double along = f.shift.dot(heading);
  Eigen::VectorXd c0 = f.q;
  c0[ix] += along * heading.x();
  c0[iy] += along * heading.y();
  const Eigen::VectorXd chosen = nearestFollowingArm(m, g, d, c.scene, f, c0, true);
  if (chosen.size() == 0) return false;
  if (!(driveActPlacementScore(c, chosen, 0.0, kFollowingDriveDefect) < kFollowingDriveDefect)) return false;
  q = chosen;
  return true;
}

/// The goal of PlannerOptions::goal_hint for `c.held` (found = false without one): goalConfiguration() with the hint as
/// its only seed (GoalIkOptions::seeds; no drawn seeds, no fallback seeds, no hooks, the first solution kept), so the
/// configuration returned meets the goal and the clearance as a searched one does.
inline GoalConfigurationResult hintedGoal(const PlanContext& c, const GoalIkOptions& ik) {
  GoalConfigurationResult none;
  if (!c.options.goal_hint) return none;
  Eigen::VectorXd h = c.options.goal_hint(c.held);
  if (h.size() != c.held.model.nq() || !h.allFinite()) return none;
  GoalIkOptions one = ik;
  one.seeds = {std::move(h)};
  one.max_attempts = 0;
  one.facing_attempts = 0;
  one.keep_solutions = 1;
  one.fallback_seeds.clear();
  one.fallback_seed_source = nullptr;
  one.score = nullptr;
  one.score_below = nullptr;
  one.variants = nullptr;
  one.try_unperturbed_seed = true;
  return goalConfiguration(c.held, c.scene, one, c.deadline);
}

/// Step 1 of an attempt: the goal configuration by IK (Interpolated and A* inits; the next attempt draws other
/// seeds) and the initial trajectory toward it (A* base path, straight interpolation, or stationary).
inline AttemptStep goalAndInitialTrajectory(const PlanContext& c, int attempt, GoalIkOptions& ikopt, PlanResult& res,
                                            Eigen::MatrixXd& init) {
  const PlannerOptions& options = c.options;
  const int T = options.steps, attempts = std::max(1, options.attempts);
  if (options.init == InitMethod::Stationary) {
    init = stationaryInitialization(c.problem.start, T);
    return {};
  }
  // an act on a closed chain with a holonomic base: goal placements in which the base follows the object, for the
  // first attempt's goal search (PlannerOptions::act_follow_seeds), made only if the goal search tries them (their
  // time is the goal search's)
  if (attempt == 0 && options.base.model == BaseModel::Holonomic && ikopt.fallback_seeds.empty() &&
      !ikopt.fallback_seed_source && !c.problem.closed_chains.empty() && options.act_follow_seeds > 0)
    ikopt.fallback_seed_source = [&c]() {
      return followingActSeeds(c.held, c.scene, c.options.act_follow_seeds, c.deadline);
    };
  // a differential-drive base holding an object on a closed chain: first the placement in which the base follows the
  // object (a drawer pulled along the base's heading), taken without the goal search when its straight drive keeps
  // d_safe and the closed chain (followingDrivePlacement())
  if (attempt == 0 && options.base.model == BaseModel::DifferentialDrive && !c.problem.closed_chains.empty() &&
      ikopt.try_unperturbed_seed) {
    const auto tf = std::chrono::steady_clock::now();
    Eigen::VectorXd q;
    const bool follow = followingDrivePlacement(c, q);
    res.timing.ik += secondsSince(tf);
    if (follow) {
      ikopt.seed += 1000;                  // as after a goal search: the next attempt draws other seeds ...
      ikopt.try_unperturbed_seed = false;  // ... and none that repeats this attempt's goal configuration
      res.goal_configuration = q;
      init = interpolatedInitialization(c.problem.start, q, T);
      driveInitialization(c.problem, {}, options.base, options.velocity_limit, init);
      return {};
    }
  }
  // the caller's goal (PlannerOptions::goal_hint) on the first attempt, else the goal search
  GoalConfigurationResult goal;
  if (attempt == 0 && ikopt.try_unperturbed_seed) goal = hintedGoal(c, ikopt);
  if (!goal.found && !goal.timed_out) {
    res.timing.ik += goal.time;
    goal = goalConfiguration(c.held, c.scene, ikopt, c.deadline);
  }
  res.timing.ik += goal.time;
  if (goal.timed_out) return {AttemptStep::Stop, PlanStatus::TimeLimit, "goal configuration: " + goal.reason};
  ikopt.seed += 1000;                  // the next attempt draws other seeds ...
  ikopt.try_unperturbed_seed = false;  // ... and none that repeats this attempt's goal configuration
  if (!goal.found) {
    if (attempt + 1 < attempts) return {AttemptStep::Retry, PlanStatus::Success, ""};
    return {AttemptStep::Stop, PlanStatus::GoalUnreachable, "goal configuration: " + goal.reason};
  }
  res.goal_configuration = goal.q;
  if (options.init == InitMethod::AStar) {
    const AStarInitResult a = astarInitialization(c.problem, goal.q, T, options.grid);
    res.timing.astar += a.time;
    init = a.trajectory;  // interpolated if A* found no path (reason kept below)
    res.base_path = a.base_path;
    if (!a.found) res.reason = a.reason + " (fell back to interpolation); ";
  } else {
    init = interpolatedInitialization(c.problem.start, goal.q, T);
  }
  // a differential-drive base drives the path (a straight one without A*); holding an object on a closed chain
  // (an act), the straight drive to the goal placement: the A* path ignores the arm and the object, and every turn
  // in place swings the held handle around the base
  if (options.base.model == BaseModel::DifferentialDrive)
    driveInitialization(c.problem, c.problem.closed_chains.empty() ? res.base_path : std::vector<Eigen::Vector2d>{},
                        options.base, options.velocity_limit, init);
  return {};
}

/// Step 2 of an attempt: fit the initial trajectory to the constraints it can meet directly: a stationary one aims
/// its joint goals (Eq. (3)) linearly, every entry is clamped to the bounds (Eq. (4)), an opened latch's key turns
/// before its latched joint moves (scheduleLatchInitialization()), and the waypoints are projected onto the
/// closed chain (Eq. (2), if `project_closed_chain_init`).
inline void fitInitialTrajectory(const PlanContext& c, Eigen::MatrixXd& init, PlanResult& res) {
  const PlanningProblem& problem = c.problem;
  const PlannerOptions& options = c.options;
  const Model& m = problem.model;
  const int n = m.nq(), T = options.steps;
  for (const JointGoalSpec& g : problem.joint_goals) {  // aim the last waypoint at the goal values
    const int qi = m.qIndex(g.joint);
    for (int t = 1; t < T; ++t)
      if (options.init == InitMethod::Stationary)
        init(t, qi) = problem.start[qi] + (g.value - problem.start[qi]) * t / (T - 1.0);
  }
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < n; ++j) init(t, j) = std::clamp(init(t, j), c.lb[t * n + j], c.ub[t * n + j]);
  for (const auto& [l, key] : c.opened)  // the key turned before the latched joint moves
    scheduleLatchInitialization(l, m, init, key, options.latch_key_step);
  if (options.project_closed_chain_init && !problem.closed_chains.empty()) {
    const auto tp = std::chrono::steady_clock::now();
    // a differential-drive base drives in step with the object, the arm alone takes up the closed chain
    if (options.base.model != BaseModel::DifferentialDrive ||
        closedChainDriveInitialization(c.held, init, 1.0, c.deadline) < 0)
      projectOntoClosedChain(c.held, init, 1.0, c.deadline, {}, closedChainBaseWeight(c.held));
    res.timing.ik += secondsSince(tp);
  }
}

/// The costs of the SCO problem: the smoothness of Eq. (1) and, if `goal_attraction_weight` > 0 and a goal
/// configuration q_g is known, w ||q_T - q_g||^2.
inline void addCosts(const PlanContext& c, const Eigen::VectorXd& goal_configuration, ScoProblem& sp) {
  const int N = c.layout.size(), T = c.layout.steps, n = c.layout.dof;
  sp.addQuadraticCost(c.cost.hessian(), Eigen::VectorXd::Zero(N), 0.0, "smoothness");
  if (c.options.goal_attraction_weight > 0.0 && goal_configuration.size() == n) {
    // w ||q_T - q_g||^2 = 1/2 q_T' (2w I) q_T - 2w q_g' q_T + w ||q_g||^2
    const double w = c.options.goal_attraction_weight;
    Triplets pt;
    Eigen::VectorXd qa = Eigen::VectorXd::Zero(N);
    for (int j = 0; j < n; ++j) {
      pt.emplace_back(c.layout.index(T - 1, j), c.layout.index(T - 1, j), 2.0 * w);
      qa[c.layout.index(T - 1, j)] = -2.0 * w * goal_configuration[j];
    }
    Eigen::SparseMatrix<double> Pa(N, N);
    Pa.setFromTriplets(pt.begin(), pt.end());
    sp.addQuadraticCost(Pa, qa, w * goal_configuration.squaredNorm(), "goal_attraction");
  }
}

/// The factor of the initial penalties of the per-waypoint constraints and the joint goals at T = `options.steps`:
/// \f$(T_{ref} / T)^2\f$ below T_ref = `penalty_reference_steps`, else 1 (see that option).
inline double penaltyScale(const PlannerOptions& options) {
  const int ref = options.penalty_reference_steps;
  if (ref <= 0 || options.steps >= ref) return 1.0;
  const double r = static_cast<double>(ref) / options.steps;
  return r * r;
}

/// The rows of a DifferentialDrive base (base_model.hpp), l1-penalized with `options.base.penalty`: no side slip per
/// step (LateralSlipTerm, converged at a quarter of the validation's `lateral_slip_tolerance`) and its finite motion
/// limits (BaseMotionTerm, at half the `motion_tolerance`).
inline void addBaseModelConstraints(const PlanContext& c, ScoProblem& sp) {
  const Model& m = c.problem.model;
  const std::vector<std::string>& b = c.problem.base_joints;  // checked by checkPlanInput()
  const int ix = m.qIndex(b[0]), iy = m.qIndex(b[1]), iyaw = m.qIndex(b[2]), N = c.layout.size();
  const double mu = penaltyScale(c.options) * c.options.base.penalty;
  ScoConstraintTerm slip = wrapTerm(std::make_shared<LateralSlipTerm>(c.layout, ix, iy, iyaw), mu, N, nullptr);
  slip.tolerance = 0.25 * c.vopt.lateral_slip_tolerance;
  sp.addConstraint(std::move(slip));
  auto limits = std::make_shared<BaseMotionTerm>(c.layout, ix, iy, iyaw, c.options.base);
  if (limits->rowsPerStep() == 0) return;
  ScoConstraintTerm lt = wrapTerm(limits, mu, N, nullptr);
  lt.tolerance = 0.5 * c.vopt.motion_tolerance;
  sp.addConstraint(std::move(lt));
}

/// The constraints of the SCO problem: velocity and acceleration limits (Eq. (5)) as hard linear rows; closed
/// chains (Eq. (2)), joint and pose goals (Eq. (3)), joint latches (LatchTerm) and collisions (Eqs. (6), (7),
/// sampled by SceneContactSource until `deadline`) as l1-penalized constraints. The pose goals and the collision term
/// start at least at `motion_penalty_factor` times `tension` (the initial trajectory's smoothnessTension()).
inline void addConstraints(const PlanContext& c, ScoProblem& sp, double tension) {
  const PlanningProblem& problem = c.problem;
  const PlannerOptions& options = c.options;
  const Model& m = problem.model;
  const TrajectoryLayout& layout = c.layout;
  const int N = layout.size();
  const double k = penaltyScale(options);  // per-waypoint rows, joint goals: (T_ref / T)^2 below the reference T
  const double held = options.motion_penalty_factor * tension;  // what holds a long motion's goal and contacts
  const LinearTerm& vel = c.motion.velocity;
  const LinearTerm& acc = c.motion.acceleration;
  if (vel.rows() > 0) sp.addLinearConstraint(toSparse(vel, N), vel.lower(), vel.upper(), vel.name());
  if (acc.rows() > 0) sp.addLinearConstraint(toSparse(acc, N), acc.lower(), acc.upper(), acc.name());
  for (const ClosedChainSpec& cc : problem.closed_chains) {
    ScoConstraintTerm t = wrapTerm(std::shared_ptr<NonlinearTerm>(closedChainTerm(m, layout, cc.link, cc.pose)),
                                   k * options.closed_chain_penalty, N, &c.clock->kinematics);
    t.tolerance = options.closed_chain_tolerance_fraction * c.vopt.closed_chain_tolerance;
    sp.addConstraint(std::move(t));
  }
  for (const JointGoalSpec& g : problem.joint_goals)
    sp.addConstraint(
        wrapLinearSoft(jointGoal(m, layout, g.joint, g.value, g.tolerance), k * options.joint_goal_penalty, N));
  for (const PoseGoalSpec& g : problem.pose_goals) {
    ScoConstraintTerm t = wrapTerm(std::shared_ptr<NonlinearTerm>(poseGoalTerm(m, layout, g.link, g.pose, g.weights)),
                                   std::max(options.pose_goal_penalty, held), N, &c.clock->kinematics);
    t.tolerance = options.pose_goal_tolerance_fraction * g.tolerance;
    sp.addConstraint(std::move(t));
  }
  for (const JointLatch& l : problem.latches) {
    ScoConstraintTerm t =
        wrapTerm(std::make_shared<LatchTerm>(m, layout, l, true), k * options.latch_penalty, N, nullptr);
    t.tolerance = 0.5 * c.vopt.latch_tolerance;
    sp.addConstraint(std::move(t));
  }
  if (options.base.model == BaseModel::DifferentialDrive) addBaseModelConstraints(c, sp);
  SceneContactSource contacts(c.scene, options.collision_resolution, options.collision_max_substeps, c.clock,
                              kContactLookahead, options.collision_chunks, options.threads);
  contacts.setDeadline(c.deadline);
  auto coll = std::make_shared<CollisionTerm>(m, layout, contacts, options.safety_distance, options.collision_buffer);
  ScoConstraintTerm ct = wrapTerm(coll, std::max(k * options.collision_penalty, held), N, nullptr);
  ct.tolerance = options.collision_tolerance_fraction * options.safety_distance;
  sp.addConstraint(std::move(ct));
}

/// Step 3 of an attempt: the SCO problem over the bounds of Eq. (4) (q_1 fixed), its costs and constraints; `init`
/// (the initial trajectory, T x n) sets the penalties of a long motion (PlannerOptions::motion_penalty_factor).
inline ScoProblem scoProblem(const PlanContext& c, const Eigen::VectorXd& goal_configuration,
                             const Eigen::MatrixXd& init) {
  ScoProblem sp;
  sp.setVariables(c.layout.size(), c.lb, c.ub);
  addCosts(c, goal_configuration, sp);
  addConstraints(c, sp, smoothnessTension(c.problem, c.options, init));
  return sp;
}

/// Step 4 of an attempt: solve the SCO problem from the initial trajectory within what is left of `time_limit`.
/// The warm-start attempt of replan() may start from a smaller trust box and stop at a larger predicted gain
/// (`trust_box` > 0 and `improve_frac` >= 0 replace the settings; the defaults keep the options').
inline void solveScoProblem(const PlanContext& c, const ScoProblem& sp, const Eigen::MatrixXd& init, PlanResult& res,
                            double trust_box = 0.0, double improve_frac = -1.0) {
  ScoSettings ss = c.options.sco;
  if (trust_box > 0.0) ss.initial_trust_box_size = trust_box;
  if (improve_frac >= 0.0) ss.feasible_improve_frac = improve_frac;
  ss.max_time = std::min(ss.max_time, std::max(1e-3, c.options.time_limit - secondsSince(c.t_start)));
  res.sco = solveSco(sp, flatten(init), ss);
  res.timing.qp += res.sco.qp_time;
}

/// Step 5 of an attempt: judge the SCO run. Bad input or a failed QP setup stops with InvalidProblem; a run that
/// never accepted a step (its x is the initialization) is retried or stops, never a Success.
inline AttemptStep judgeScoRun(const PlanContext& c, int attempt, PlanResult& res) {
  const int attempts = std::max(1, c.options.attempts);
  if (res.sco.status == ScoStatus::InvalidInput)
    return {AttemptStep::Stop, PlanStatus::InvalidProblem, "SCO: " + res.sco.reason};
  if (res.sco.status == ScoStatus::QpFailure && res.sco.reason.find("QP setup failed") != std::string::npos)
    return {AttemptStep::Stop, PlanStatus::InvalidProblem, "SCO (check options.sco.qp): " + res.sco.reason};
  res.trajectory = unflatten(res.sco.x, c.layout);
  if (scoDidNotOptimize(res.sco)) {  // x is the initialization: never a Success
    res.reason += cat("attempt ", attempt + 1, ": SCO ", toString(res.sco.status), " before any accepted step (",
                      res.sco.reason, "); ");
    if (res.sco.status == ScoStatus::TimeLimit || pastDeadline(c.deadline))
      return {AttemptStep::Stop, PlanStatus::TimeLimit, res.reason};
    if (attempt + 1 < attempts) return {AttemptStep::Retry, PlanStatus::Success, ""};
    return {AttemptStep::Stop, PlanStatus::NotConverged, res.reason};
  }
  return {};
}

/// Step 6 of an attempt: validate the optimized trajectory with validatePlan() (Eqs. (2)-(7)); a valid one is
/// accepted, an invalid one noted in the reason and retried, unless the time limit is reached.
inline AttemptStep validateAttempt(const PlanContext& c, int attempt, PlanResult& res) {
  const auto tv = std::chrono::steady_clock::now();
  res.validation = validatePlan(c.problem, res.trajectory, c.scene, c.vopt, c.validation_deadline, c.options.threads);
  res.timing.validation += secondsSince(tv);
  res.worst_violation = res.validation.worst;
  res.timing.kinematics = c.clock->kinematics;
  res.timing.collision = c.clock->collision;
  if (res.validation.valid) return {AttemptStep::Accept, PlanStatus::Success, ""};
  res.reason += cat("attempt ", attempt + 1, " (SCO ", toString(res.sco.status), ") failed validation: ",
                    res.validation.reason, "; ");
  if (res.sco.status == ScoStatus::TimeLimit || secondsSince(c.t_start) >= c.options.time_limit)
    return {AttemptStep::Stop, PlanStatus::TimeLimit,
            cat(res.reason, "SCO ", toString(res.sco.status), "; validation failed:\n", res.validation.reason)};
  return {};
}

/// The trajectory in the full scene model's joints (when the chain maps onto it).
inline void fillModelTrajectory(const PlanningProblem& problem, int T, PlanResult& res) {
  if (problem.chain.nq() != problem.model.nq() || problem.model_joint_names.empty()) return;
  res.model_joint_names = problem.model_joint_names;
  res.model_trajectory.resize(T, problem.chain.q_passive.size());
  for (int t = 0; t < T; ++t)
    res.model_trajectory.row(t) = problem.chain.toModelQ(res.trajectory.row(t).transpose()).transpose();
}

}  // namespace detail

/// @brief Plan a trajectory on the VKC from the problem's start to its goal.
///
/// Steps: check the options (validatePlannerOptions()) and the problem (validatePlanningProblem(); goal joints
/// in the chain and inside their limits); check the start (limits, closed chain, collision); find a goal
/// configuration by IK (Interpolated and A* inits; a latch whose latched joint the goal opens has its key held
/// `latch_key_margin` past its unlatch value there); build the initial trajectory (for such a latch, rescheduled by
/// scheduleLatchInitialization(): the key turns first, then the latched joint moves); build
/// the SCO problem — cost Eq. (1), joint limits Eq. (4) as bounds with \f$q_1\f$ fixed, velocity and acceleration
/// limits Eq. (5) as hard linear rows, closed chain Eq. (2), goals Eq. (3), collisions Eqs. (6), (7) and the
/// problem's joint latches (LatchTerm, swept rows) as \f$\ell_1\f$-penalized constraints — and solve it; validate the result with validatePlan(). On a failed
/// validation, retry with the next goal configuration (up to `attempts`). An SCO run that stopped on QP failures
/// or the time limit before accepting any step never gives Success (its result is the unoptimized
/// initialization). Never throws: bad input gives PlanStatus::InvalidProblem with the reason naming the option or
/// item; iteration and time limits always apply: the IK, the closed-chain projection, the optimizer's collision
/// sampling, the QP solves and the validation all read the clock, so plan() returns PlanStatus::TimeLimit soon
/// after `time_limit` (the validation of a finished optimization may use 10 % more, at most 1 s).
/// @note Implements the planner of Sec. II and IV of the paper (Eqs. (1)-(7)).
/// @param problem the problem.
/// @param options settings.
/// @return status, trajectory, diagnostics and time split.
inline PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options = {});

namespace detail {

/// A warm start of plan() (replan.hpp): an initial trajectory (T x n, starting at the problem's start) and the goal
/// configuration the goal attraction pulls the last waypoint to (empty: none).
struct WarmStart {
  Eigen::MatrixXd trajectory;          ///< the initial trajectory of the first attempt
  Eigen::VectorXd goal_configuration;  ///< its goal configuration (size n or empty)
  bool fallback = true;                ///< on a failed validation, go on with the attempts of plan()
  double trust_box = 0.0;              ///< the warm attempt's initial trust box (0: the options')
  double improve_frac = -1.0;          ///< the warm attempt's ScoSettings::feasible_improve_frac (< 0: the options')
};

/// Step 1-2 of the warm-start attempt: the given trajectory, clamped to the bounds (Eq. (4)) and projected onto the
/// closed chain (Eq. (2), if `project_closed_chain_init`), and its goal configuration.
inline void warmInitialTrajectory(const PlanContext& c, const WarmStart& warm, PlanResult& res, Eigen::MatrixXd& init) {
  const int n = c.layout.dof, T = c.layout.steps;
  init = warm.trajectory;
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < n; ++j) init(t, j) = std::clamp(init(t, j), c.lb[t * n + j], c.ub[t * n + j]);
  res.goal_configuration = warm.goal_configuration;
  if (c.options.project_closed_chain_init && !c.problem.closed_chains.empty()) {
    const auto tp = std::chrono::steady_clock::now();
    projectOntoClosedChain(c.held, init, 1.0, c.deadline);
    res.timing.ik += secondsSince(tp);
  }
}

/// The rank of a goal placement `q` of an act on a closed chain with a DifferentialDrive base: `own` (the caller's
/// GoalIkOptions::score) plus initialTrajectoryDefect() at \f$d_{safe}\f$ of the initial trajectory toward it (the
/// straight drive, fitted as an attempt fits it). `below` bounds the work: a placement whose rank is at least
/// `below` gets a lower bound of it that is >= `below` (the waypoints are summed coarse to fine and the sum stops
/// there; every term is >= 0); one below it, its rank, summed in the waypoints' order as initialTrajectoryDefect()
/// sums it.
inline double driveActPlacementScore(const PlanContext& c, const Eigen::VectorXd& q, double own, double below) {
  if (own >= below) return own;
  const PlanningProblem& problem = c.problem;
  const Model& m = problem.model;
  Eigen::MatrixXd init = interpolatedInitialization(problem.start, q, c.options.steps);
  driveInitialization(problem, {}, c.options.base, c.options.velocity_limit, init);
  PlanResult scratch;
  fitInitialTrajectory(c, init, scratch);
  const double margin = c.options.safety_distance;
  const int T = static_cast<int>(init.rows());
  // each waypoint's terms in initialTrajectoryDefect()'s order: the contacts within d_safe, the closed chains' errors
  std::vector<std::vector<double>> terms(static_cast<std::size_t>(T));
  Data data(m);
  std::vector<Contact> contacts;
  double bound = 0.0;
  for (int t : coarseToFineWaypoints(T)) {
    std::vector<double>& w = terms[static_cast<std::size_t>(t)];
    forwardKinematics(m, data, init.row(t).transpose());
    c.scene.update(m, data);
    c.scene.contacts(margin, contacts);
    for (const Contact& k : contacts) w.push_back(margin - k.distance);
    for (const ClosedChainSpec& cc : problem.closed_chains)
      if (m.hasLink(cc.link))
        w.push_back(poseError<double>(cc.pose, data.link_poses[m.linkIndex(cc.link)]).cwiseAbs().maxCoeff());
    for (double x : w) bound += x;
    if (own + bound >= below) return std::max(own + bound, below);
  }
  double defect = 0.0;
  for (const std::vector<double>& w : terms)
    for (double x : w) defect += x;
  return own + defect;
}

/// plan(), optionally warm-started: with `warm`, attempt 0 optimizes warm->trajectory (no IK, no A*) and the
/// attempts of plan() follow only if it fails validation. (Over 80 lines: the checks, the goal search's options per
/// base model and the attempt loop share the context `ctx`; every step of an attempt is a named function above.)
inline PlanResult planImpl(const PlanningProblem& problem, const PlannerOptions& options, const WarmStart* warm) {
  const auto t_start = std::chrono::steady_clock::now();
  PlanResult res;
  auto finish = [&](PlanStatus s, std::string why) {
    res.status = s;
    res.reason = std::move(why);
    res.timing.total = detail::secondsSince(t_start);
    return res;
  };
  try {
    const Model& m = problem.model;
    const int n = m.nq(), T = options.steps;
    res.joint_names = m.qNames();
    if (detail::PlanCheck c = detail::checkPlanInput(problem, options); c.status != PlanStatus::Success)
      return finish(c.status, c.reason);
    const auto deadline = detail::deadlineAfter(t_start, options.time_limit);
    const auto validation_deadline =
        detail::deadlineAfter(t_start, options.time_limit + std::min(1.0, 0.1 * options.time_limit));
    CollisionScene scene = makeCollisionScene(problem);
    if (detail::PlanCheck c = detail::checkStart(problem, options, scene); c.status != PlanStatus::Success)
      return finish(c.status, c.reason);

    // what every attempt shares: cost Eq. (1), rows Eq. (5), bounds Eq. (4), latches the goal opens
    const TrajectoryLayout layout{T, n};
    const SmoothnessCost cost = detail::smoothnessCostOf(problem, options, layout);
    const detail::MotionLimitRows motion = detail::motionLimitRows(options, layout, n);
    Eigen::VectorXd lb, ub;
    variableBounds(m, problem.start, T, lb, ub);
    const ValidationOptions vopt = detail::plannerValidationOptions(options);
    const std::vector<std::pair<JointLatch, double>> opened = detail::latchesOpenedByGoal(problem, options);
    PlanningProblem held_copy;
    if (!opened.empty()) held_copy = detail::withHeldLatchKeys(problem, opened);
    const PlanningProblem& held = opened.empty() ? problem : held_copy;
    const auto clock = std::make_shared<PlanningClock>();
    const detail::PlanContext ctx{problem, held, options, layout, lb,    ub,      cost,    motion,
                                  vopt,    opened, scene, clock,  t_start, deadline, validation_deadline};

    GoalIkOptions ikopt = options.ik;
    // a differential-drive base can only push or pull along its heading: its goal placements face the target
    if (options.base.model == BaseModel::DifferentialDrive) {
      ikopt.face_target = true;
      // holding an object on a closed chain (an act), the goal placement is judged by the initial trajectory that
      // leads to it (the straight drive in step with the object): the one least in collision (within d_safe) and off
      // the closed chain (initialTrajectoryDefect()) among up to kDriveActGoalSolutions placements, plus the caller's
      // score (ik.score); such placements are rare among the drawn seeds, so at least kDriveActGoalAttempts of them
      if (!problem.closed_chains.empty()) {
        ikopt.keep_solutions = std::max(ikopt.keep_solutions, kDriveActGoalSolutions);
        ikopt.max_attempts = std::max(ikopt.max_attempts, kDriveActGoalAttempts);
        // the search scores the placements in turn, each bounded by the least score so far (GoalIkOptions::
        // score_below), and keeps the first of the least: one that cannot beat it is not scored out
        const auto caller = ikopt.score;
        ikopt.score_below = [&ctx, caller](const Eigen::VectorXd& q, double below) {
          return detail::driveActPlacementScore(ctx, q, caller ? caller(q) : 0.0, below);
        };
        ikopt.score = [&ctx, caller](const Eigen::VectorXd& q) {
          return detail::driveActPlacementScore(ctx, q, caller ? caller(q) : 0.0,
                                                std::numeric_limits<double>::infinity());
        };
      }
    }
    const int attempts = std::max(1, options.attempts);
    // attempt -1: the warm start (replan()), if any; then the attempts of plan()
    const int last = warm && !warm->fallback ? 0 : attempts;
    for (int attempt = warm ? -1 : 0; attempt < last; ++attempt) {
      res.attempts = attempt + 1 + (warm ? 1 : 0);
      if (options.time_limit - detail::secondsSince(t_start) <= 0)
        return finish(PlanStatus::TimeLimit, "time limit reached before the optimization");
      Eigen::MatrixXd init;
      if (attempt < 0) {
        detail::warmInitialTrajectory(ctx, *warm, res, init);
      } else {
        detail::AttemptStep step = detail::goalAndInitialTrajectory(ctx, attempt, ikopt, res, init);
        if (step.kind == detail::AttemptStep::Retry) continue;
        if (step.kind == detail::AttemptStep::Stop) return finish(step.status, step.reason);
        detail::fitInitialTrajectory(ctx, init, res);
      }
      res.initial_trajectory = init;
      if (detail::pastDeadline(deadline))
        return finish(PlanStatus::TimeLimit, res.reason + "time limit reached while initializing (attempt " +
                                                 std::to_string(attempt + 1) + ")");
      detail::solveScoProblem(ctx, detail::scoProblem(ctx, res.goal_configuration, init), init, res,
                              attempt < 0 ? warm->trust_box : 0.0, attempt < 0 ? warm->improve_frac : -1.0);
      detail::AttemptStep step = detail::judgeScoRun(ctx, attempt, res);
      if (step.kind == detail::AttemptStep::Retry) continue;
      if (step.kind == detail::AttemptStep::Stop) return finish(step.status, step.reason);
      step = detail::validateAttempt(ctx, attempt, res);
      if (step.kind == detail::AttemptStep::Accept) break;
      if (step.kind == detail::AttemptStep::Stop) return finish(step.status, step.reason);
    }
    detail::fillModelTrajectory(problem, T, res);
    if (!res.validation.valid)
      return finish(PlanStatus::NotConverged, detail::cat(res.reason, "SCO ", toString(res.sco.status), " (",
                                                          res.sco.reason, "); validation failed:\n",
                                                          res.validation.reason));
    return finish(PlanStatus::Success, res.reason);
  } catch (const detail::PlanningTimeLimit& e) {
    return finish(PlanStatus::TimeLimit, res.reason + e.what());
  } catch (const std::exception& e) {
    return finish(PlanStatus::InvalidProblem, e.what());
  }
}

}  // namespace detail

inline PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) {
  return detail::planImpl(problem, options, nullptr);
}

}  // namespace vkc
