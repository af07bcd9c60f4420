/// @file
/// @brief The paper's two baselines (Sec. IV-C), which plan the base and the arm separately: B1 — an A* base path
/// between two given base poses, the arm found by IK to the handle at every waypoint; B2 — B1 plus a per-step
/// refinement of the object's and the arm's poses that avoids collisions.
///
/// Unlike the VKC planner, the baselines need intermediate goals: where the base stands when the hand reaches the
/// handle and where it stands when the object is open. As in the authors' code these are found by whole-chain IK
/// from seeded restarts (collision-free, the nearest kept): goalConfiguration() of the reach stage and of the act
/// stage. Every baseline trajectory is judged by the same independent validatePlan() as the VKC planner's.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/planning/initialization.hpp"
#include "vkc/planning/planner.hpp"
#include "vkc/planning/problem.hpp"
#include "vkc/planning/tasks.hpp"
#include "vkc/planning/validation.hpp"

namespace vkc {

/// @brief Which baseline of Sec. IV-C.
enum class BaselineMethod {
  B1,  ///< A* base path, then arm IK to the handle at every waypoint; the object joint advances target / (T - 1)
  B2   ///< B1 with the object increment and the arm pose refined at each step to avoid collisions
};

/// @brief Name of a baseline.
/// @param m the baseline.
/// @return "B1" or "B2".
inline const char* toString(BaselineMethod m) { return m == BaselineMethod::B1 ? "B1" : "B2"; }

/// @brief Settings of the baselines (the authors' values where they exist).
struct BaselineOptions {
  int steps = 30;                 ///< T, waypoints per stage (the authors: 30)
  GridOptions grid;               ///< A* grid of the base path
  GoalIkOptions ik;               ///< whole-chain IK of the intermediate base poses
  int arm_ik_seeds = 8;           ///< arm IK attempts per waypoint: the previous arm pose, then perturbed seeds
  double arm_seed_noise = 0.3;    ///< std. dev. of the perturbation of later arm IK seeds (rad)
  double nudge = 0.1;             ///< B2: on collision the object increment shrinks by this fraction per try
  int max_nudges = 10;            ///< B2: tries per step (increment x 1, 0.9, ..., down to holding the object)
  double velocity_limit = 0.5;     ///< per-step velocity limit of the validation (Eq. (5)), as the planner's
  double acceleration_limit = 0.3; ///< per-step acceleration limit of the validation (Eq. (5)), as the planner's
  ValidationOptions validation;   ///< tolerances of validatePlan() (velocity / acceleration limits from above)
  unsigned int seed = 5;          ///< seed of the arm-seed perturbations
  /// Wall-time limit (s; +infinity: none) of planBaselineReach() and planBaselineAct() each, and of
  /// planTaskBaseline() as a whole; past it they return PlanStatus::TimeLimit.
  double time_limit = 10.0;
};

/// @brief Check every field of BaselineOptions (the grid, IK and validation parts with validateGridOptions(),
///   validateGoalIkOptions() and validateValidationOptions()).
///
/// Rules: steps in [3, kMaxPlanSteps]; arm_ik_seeds in [1, 1000]; arm_seed_noise finite and >= 0; nudge in (0, 1];
/// max_nudges in [0, 1000]; velocity_limit and acceleration_limit (Eq. (5)) finite and > 0; time_limit > 0
/// (+infinity: none).
/// @param options the options.
/// @return empty when valid, else `options.<field>: expected ..., got <value>` for the first invalid field.
inline std::string validateBaselineOptions(const BaselineOptions& options) {
  const BaselineOptions& o = options;
  auto bad = [](const char* name, double v, const char* expected) {
    return detail::cat("options.", name, ": expected ", expected, ", got ", v);
  };
  if (o.steps < 3 || o.steps > kMaxPlanSteps) return bad("steps", o.steps, "T in [3, 10000]");
  if (o.arm_ik_seeds < 1 || o.arm_ik_seeds > 1000) return bad("arm_ik_seeds", o.arm_ik_seeds, "a count in [1, 1000]");
  if (!(o.arm_seed_noise >= 0.0 && std::isfinite(o.arm_seed_noise)))
    return bad("arm_seed_noise", o.arm_seed_noise, "a finite value >= 0 (rad)");
  if (!(o.nudge > 0.0 && o.nudge <= 1.0)) return bad("nudge", o.nudge, "a fraction in (0, 1]");
  if (o.max_nudges < 0 || o.max_nudges > 1000) return bad("max_nudges", o.max_nudges, "a count in [0, 1000]");
  if (!(o.time_limit > 0.0)) return bad("time_limit", o.time_limit, "a value > 0 in seconds (+infinity: no limit)");
  if (std::string e = validateGridOptions(o.grid, "options.grid."); !e.empty()) return e;
  if (std::string e = validateGoalIkOptions(o.ik, "options.ik."); !e.empty()) return e;
  ValidationOptions v = o.validation;
  v.velocity_limit = o.velocity_limit;  // as the baselines use them
  v.acceleration_limit = o.acceleration_limit;
  return validateValidationOptions(v, "options.validation.");
}

/// @brief Result of one baseline stage.
struct BaselineResult {
  PlanStatus status = PlanStatus::InvalidProblem;  ///< Success only if validatePlan() passed
  std::string reason;                               ///< what failed (step, IK or collision, validation)
  Eigen::MatrixXd trajectory;                       ///< T x n chain trajectory (empty on early failure)
  Eigen::MatrixXd model_trajectory;                 ///< T x N trajectory of the full scene model (if known)
  std::vector<std::string> model_joint_names;       ///< the scene model's joint names
  Eigen::VectorXd goal_configuration;               ///< the intermediate goal (base pose and arm) used
  std::vector<Eigen::Vector2d> base_path;           ///< the A* base path
  int failed_step = -1;                             ///< first waypoint without an IK solution (-1: none)
  bool steps_feasible = false;  ///< every waypoint had an IK solution (and, for B2, a collision-free one)
  ValidationReport validation;  ///< the independent check
  double planning_time = 0.0;   ///< seconds
};

namespace detail {

inline void baselineModelTrajectory(const PlanningProblem& problem, BaselineResult& r) {
  if (problem.chain.nq() != problem.model.nq() || problem.model_joint_names.empty() || r.trajectory.rows() == 0)
    return;
  r.model_joint_names = problem.model_joint_names;
  r.model_trajectory.resize(r.trajectory.rows(), problem.chain.q_passive.size());
  for (int t = 0; t < r.trajectory.rows(); ++t)
    r.model_trajectory.row(t) = problem.chain.toModelQ(r.trajectory.row(t).transpose()).transpose();
}

inline BaselineResult baselineFinish(const PlanningProblem& problem, std::chrono::steady_clock::time_point t0,
                                     PlanStatus s, std::string why, BaselineResult& r) {
  r.status = s;
  r.reason = std::move(why);
  baselineModelTrajectory(problem, r);
  r.planning_time = secondsSince(t0);
  return r;
}

// The input checks of both stages: options and problem (InvalidProblem), steps.
inline std::string baselineInputError(const PlanningProblem& problem, const BaselineOptions& options) {
  if (std::string e = validateBaselineOptions(options); !e.empty()) return e;
  return validatePlanningProblem(problem);
}

// Validate the finished trajectory with the planner's validatePlan() (the options' motion limits) and finish.
inline BaselineResult baselineJudge(const PlanningProblem& problem, CollisionScene& scene, const BaselineOptions& o,
                                    std::chrono::steady_clock::time_point t0, BaselineResult& r) {
  ValidationOptions v = o.validation;
  v.velocity_limit = o.velocity_limit;
  v.acceleration_limit = o.acceleration_limit;
  r.validation = validatePlan(problem, r.trajectory, scene, v,
                              deadlineAfter(t0, o.time_limit + std::min(1.0, 0.1 * o.time_limit)));
  if (!r.validation.valid && secondsSince(t0) >= o.time_limit)
    return baselineFinish(problem, t0, PlanStatus::TimeLimit, r.reason + "validation: " + r.validation.reason, r);
  if (!r.validation.valid)
    return baselineFinish(problem, t0, PlanStatus::NotConverged,
                          r.reason + "validation failed:\n" + r.validation.reason, r);
  return baselineFinish(problem, t0, PlanStatus::Success, r.reason, r);
}

}  // namespace detail

/// @brief The baselines' reach stage: A* base path from the start to the reach base pose, arm interpolated.
///
/// The reach base pose (an intermediate goal the VKC planner does not need) is the whole-chain IK solution of the
/// problem's first pose goal (hand at the handle), collision-free, nearest of the seeded restarts. The motion is
/// astarInitialization() itself, validated as is (no optimization); B1 and B2 share this stage.
/// @param problem the reach problem (a pose goal, no closed chain), e.g. from stageProblem().
/// @param options settings.
/// @return the stage; status GoalUnreachable when no reach base pose is found.
inline BaselineResult planBaselineReach(const PlanningProblem& problem, const BaselineOptions& options = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  BaselineResult r;
  auto done = [&](PlanStatus s, std::string why) { return detail::baselineFinish(problem, t0, s, std::move(why), r); };
  try {
    if (problem.pose_goals.empty())
      return done(PlanStatus::InvalidProblem, "baseline reach: expected a pose goal (the hand at the handle)");
    if (std::string e = detail::baselineInputError(problem, options); !e.empty())
      return done(PlanStatus::InvalidProblem, e);
    const auto deadline = detail::deadlineAfter(t0, options.time_limit);
    CollisionScene scene = makeCollisionScene(problem);
    const GoalConfigurationResult g = goalConfiguration(problem, scene, options.ik, deadline);
    if (g.timed_out) return done(PlanStatus::TimeLimit, "reach base pose: " + g.reason);
    if (!g.found) return done(PlanStatus::GoalUnreachable, "reach base pose: " + g.reason);
    r.goal_configuration = g.q;
    const AStarInitResult a = astarInitialization(problem, g.q, options.steps, options.grid);
    if (detail::pastDeadline(deadline)) return done(PlanStatus::TimeLimit, "time limit reached after the A* base path");
    r.trajectory = a.trajectory;
    r.base_path = a.base_path;
    r.steps_feasible = a.found;
    if (!a.found) r.reason = a.reason + " (straight base line used); ";
    return detail::baselineJudge(problem, scene, options, t0, r);
  } catch (const std::exception& e) {
    return done(PlanStatus::InvalidProblem, e.what());
  }
}

namespace detail {

/// The input checks of the act stage: a closed chain, exactly one joint goal on a chain joint, then the options and
/// the problem (baselineInputError()).
inline PlanCheck baselineActInputCheck(const PlanningProblem& problem, const BaselineOptions& options) {
  const Model& m = problem.model;
  if (problem.closed_chains.empty())
    return {PlanStatus::InvalidProblem, "baseline act: expected a closed chain (the object's fixed root)"};
  if (problem.joint_goals.size() != 1)
    return {PlanStatus::InvalidProblem,
            cat("baseline act: expected exactly one joint goal, got ", problem.joint_goals.size())};
  const JointGoalSpec& goal = problem.joint_goals.front();
  if (!m.hasJoint(goal.joint) || m.jointQIndex(m.jointIndex(goal.joint)) < 0)
    return {PlanStatus::GoalJointNotInChain, cat("goal joint '", goal.joint, "' is not in the chain")};
  if (std::string e = baselineInputError(problem, options); !e.empty()) return {PlanStatus::InvalidProblem, e};
  return {};
}

/// The arm IK of the act stage: the arm joints only, solved for the closed chain's link at its fixed pose, from
/// the given state and then from arm seeds perturbed by `arm_seed_noise` (rad), up to `arm_ik_seeds` tries.
class BaselineArmIk {
 public:
  BaselineArmIk(const PlanningProblem& problem, CollisionScene& scene, const BaselineOptions& options,
                const std::vector<bool>& arm_mask, std::chrono::steady_clock::time_point deadline)
      : m_(problem.model), scene_(scene), options_(options), arm_mask_(arm_mask), data_(m_),
        frame_(m_.linkIndex(problem.closed_chains.front().link)), target_(problem.closed_chains.front().pose),
        rng_(options.seed), noise_(0.0, options.arm_seed_noise) {
    ik_.mask = arm_mask;
    ik_.tolerance = 1e-5;
    ik_.max_iterations = 100;
    ik_.max_restarts = 0;
    ik_.deadline = deadline;
  }

  /// Whether state q collides (scene updated to it).
  bool collides(const Eigen::VectorXd& q) {
    forwardKinematics(m_, data_, q);
    scene_.update(m_, data_);
    return scene_.isColliding(0.0);
  }

  /// Solve from q (base and object joints held); with `need_free` only a collision-free solution counts.
  bool solve(const Eigen::VectorXd& q, bool need_free, Eigen::VectorXd& out) {
    const int n = m_.nq();
    for (int k = 0; k < std::max(1, options_.arm_ik_seeds); ++k) {
      Eigen::VectorXd s = q;
      if (k > 0)
        for (int i = 0; i < n; ++i)
          if (arm_mask_[i]) s[i] = std::clamp(q[i] + noise_(rng_), m_.lowerLimits()[i], m_.upperLimits()[i]);
      const IkResult ir = solveIk(m_, data_, frame_, target_, s, ik_);
      if (ir.status != IkStatus::Converged) continue;
      if (need_free && collides(ir.q)) continue;
      out = ir.q;
      return true;
    }
    return false;
  }

 private:
  const Model& m_;
  CollisionScene& scene_;
  const BaselineOptions& options_;
  const std::vector<bool>& arm_mask_;
  Data data_;
  int frame_;
  const Eigen::Isometry3d& target_;
  IkOptions ik_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
};

/// One waypoint t of the act stage: the base on its path, the object joint (index gi) one step toward the goal, the
/// arm by IK. B1 steps the object joint linearly from its start value and takes any IK solution; B2 steps it from
/// the previous waypoint and, on collision, shrinks the step by `nudge` per try. q is left at the last state tried.
inline bool baselineActWaypoint(BaselineMethod method, const BaselineOptions& options,
                                const std::vector<JointRole>& roles, const Eigen::MatrixXd& base_path, int gi,
                                double start_value, double goal_value, int t, const Eigen::VectorXd& prev,
                                BaselineArmIk& arm_ik, Eigen::VectorXd& q, Eigen::VectorXd& sol) {
  const int n = static_cast<int>(prev.size()), T = options.steps;
  q = prev;
  for (int i = 0; i < n; ++i)
    if (roles[i] == JointRole::Base) q[i] = base_path(t, i);
  bool ok = false;
  if (method == BaselineMethod::B1) {
    q[gi] = start_value + (goal_value - start_value) * t / (T - 1.0);
    ok = arm_ik.solve(q, false, sol);
  } else {
    const double inc = (goal_value - prev[gi]) / (T - t);
    for (int k = 0; k <= options.max_nudges && !ok; ++k) {
      const double f = std::max(0.0, 1.0 - k * options.nudge);
      q[gi] = prev[gi] + f * inc;
      ok = arm_ik.solve(q, true, sol);
    }
  }
  return ok;
}

}  // namespace detail

/// @brief The baselines' act stage on a VKC problem with a closed chain and one object-joint goal.
///
/// 1. The "open" base pose (intermediate goal): whole-chain IK with the object at its goal value, hand on the
///    handle, frame in place, collision-free (goalConfiguration()).
/// 2. The base alone: the A* base path from the start's base pose to it, resampled to T waypoints (yaw
///    interpolated) — the base never reacts to the arm or the object.
/// 3. Per waypoint t, with the base fixed on the path: the object joint value — B1: start + (goal - start) t / (T-1);
///    B2: current + (goal - current) / (steps left), shrunk by `nudge` per try while the arm IK fails or the pose
///    collides — and the arm (the chain's Arm joints only) by IK so that the closed chain of Eq. (2) holds (the
///    hand on the handle), from the previous arm pose first (least change), then from perturbed seeds. B1 takes
///    the first converged solution, collision or not; B2 the first collision-free one.
/// A waypoint without an IK solution ends the stage (status NotConverged, `failed_step`); otherwise validatePlan()
/// decides, with the same tolerances as for the VKC planner.
/// @param problem the act problem (closed chain, one joint goal on an Object joint), e.g. from stageProblem().
/// @param method B1 or B2.
/// @param options settings.
/// @return the stage.
inline BaselineResult planBaselineAct(const PlanningProblem& problem, BaselineMethod method,
                                      const BaselineOptions& options = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  BaselineResult r;
  auto done = [&](PlanStatus s, std::string why) { return detail::baselineFinish(problem, t0, s, std::move(why), r); };
  try {
    const Model& m = problem.model;
    const int n = m.nq(), T = options.steps;
    if (detail::PlanCheck c = detail::baselineActInputCheck(problem, options); c.status != PlanStatus::Success)
      return done(c.status, c.reason);
    const JointGoalSpec& goal = problem.joint_goals.front();
    const auto deadline = detail::deadlineAfter(t0, options.time_limit);
    const int gi = m.qIndex(goal.joint);
    const std::vector<JointRole> roles = jointRoles(problem);
    std::vector<bool> arm_mask(n, false);
    int arm_count = 0;
    for (int i = 0; i < n; ++i)
      if (roles[i] == JointRole::Arm) arm_mask[i] = true, ++arm_count;
    if (arm_count == 0) return done(PlanStatus::InvalidProblem, "baseline act: the chain has no Arm joints");

    CollisionScene scene = makeCollisionScene(problem);
    // 1.-2. the "open" base pose and the base path
    const GoalConfigurationResult g = goalConfiguration(problem, scene, options.ik, deadline);
    if (g.timed_out) return done(PlanStatus::TimeLimit, "open base pose: " + g.reason);
    if (!g.found) return done(PlanStatus::GoalUnreachable, "open base pose: " + g.reason);
    r.goal_configuration = g.q;
    const AStarInitResult a = astarInitialization(problem, g.q, T, options.grid);
    r.base_path = a.base_path;
    if (!a.found) r.reason = a.reason + " (straight base line used); ";

    // 3. object joint and arm per waypoint
    detail::BaselineArmIk arm_ik(problem, scene, options, arm_mask, deadline);
    r.trajectory.resize(T, n);
    r.trajectory.row(0) = problem.start.transpose();
    Eigen::VectorXd prev = problem.start, q, sol;
    for (int t = 1; t < T; ++t) {
      if (detail::pastDeadline(deadline))
        return done(PlanStatus::TimeLimit, detail::cat(r.reason, toString(method), ": time limit reached at waypoint ", t));
      if (!detail::baselineActWaypoint(method, options, roles, a.trajectory, gi, problem.start[gi], goal.value, t, prev,
                                       arm_ik, q, sol)) {
        r.failed_step = t;
        r.trajectory.conservativeResize(t, n);
        return done(PlanStatus::NotConverged,
                    detail::cat(r.reason, toString(method), ": no ",
                                method == BaselineMethod::B2 ? "collision-free " : "", "arm IK solution at waypoint ",
                                t, " (", goal.joint, " = ", q[gi], ")"));
      }
      r.trajectory.row(t) = sol.transpose();
      prev = sol;
    }
    r.steps_feasible = true;
    return detail::baselineJudge(problem, scene, options, t0, r);
  } catch (const std::exception& e) {
    return done(PlanStatus::InvalidProblem, e.what());
  }
}

/// @brief Result of planTaskBaseline(): both stages and the whole motion in the scene's own joint names.
struct BaselineTaskResult {
  PlanStatus status = PlanStatus::InvalidProblem;  ///< Success only if both stages validated
  std::string reason;                               ///< which stage failed and why
  BaselineMethod method = BaselineMethod::B1;       ///< the baseline
  BaselineResult reach;                             ///< stage 1: A* base path to the reach base pose
  BaselineResult act;                               ///< stage 2: base path to the open base pose + arm IK
  VkcState grasped;                                 ///< the VKC after attach (stage 2's start)
  Eigen::MatrixXd trajectory;                       ///< both stages, robot + object joints (2T - 1 rows)
  std::vector<std::string> joint_names;             ///< columns of `trajectory`
  std::vector<JointRole> roles;                     ///< role of each column
  double planning_time = 0.0;                       ///< seconds, both stages
};

/// @brief A Sec. IV-C task by a baseline: planBaselineReach(), attach, planBaselineAct().
///
/// The same setup, goal, validation and trajectory layout as planTask(), so the metrics compare directly. Both
/// stages together keep `options.time_limit` (PlanStatus::TimeLimit).
/// @param setup the task (from setupTask()).
/// @param method B1 or B2.
/// @param options settings.
/// @return both stages, the combined motion and the status.
inline BaselineTaskResult planTaskBaseline(const TaskSetup& setup, BaselineMethod method,
                                           const BaselineOptions& options = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  BaselineTaskResult r;
  r.method = method;
  auto done = [&](PlanStatus s, std::string why) {
    r.status = s;
    r.reason = std::move(why);
    r.planning_time = detail::secondsSince(t0);
    return r;
  };
  if (!setup.ok) return done(PlanStatus::StartInCollision, setup.reason);
  if (std::string e = validateBaselineOptions(options); !e.empty()) return done(PlanStatus::InvalidProblem, e);
  try {
    const auto deadline = detail::deadlineAfter(t0, options.time_limit);
    BaselineOptions stage = options;
    auto cut = [&]() {  // each stage within what is left of the task's time limit
      stage.time_limit = std::min(options.time_limit, std::max(detail::secondsUntil(deadline), 1e-6));
      return stage;
    };
    detail::taskColumns(setup, r.joint_names, r.roles);
    r.reach = planBaselineReach(reachProblem(setup), cut());
    r.trajectory = detail::gatherColumns(r.joint_names, r.reach.model_trajectory, r.reach.model_joint_names);
    if (r.reach.status != PlanStatus::Success) return done(r.reach.status, "reach stage: " + r.reach.reason);
    r.grasped = graspedState(setup, r.reach.model_trajectory.row(r.reach.model_trajectory.rows() - 1).transpose());
    r.act = planBaselineAct(actProblem(setup, r.grasped), method, cut());
    r.trajectory = detail::joinStages(
        r.trajectory, detail::gatherColumns(r.joint_names, r.act.model_trajectory, r.act.model_joint_names));
    if (r.act.status != PlanStatus::Success) return done(r.act.status, "act stage: " + r.act.reason);
    return done(PlanStatus::Success, "");
  } catch (const std::exception& e) {
    return done(PlanStatus::InvalidProblem, e.what());
  }
}

}  // namespace vkc
