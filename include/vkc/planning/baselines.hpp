/// @file
/// @brief The paper's two baselines (Sec. IV-C), which plan the base and the arm separately: B1 — an A* base path
/// between two given base poses, the arm found by IK to the handle at every waypoint; B2 — B1 plus a per-step
/// refinement of the object's and the arm's poses that avoids collisions.
///
/// The arm at every act-stage waypoint comes from the closed-form UR IK (kinematics/ur_ik.hpp; the authors' analytic
/// UR IK), the solution nearest the previous waypoint's arm kept, so the arm moves continuously; a latched object
/// (the door) has its key (the lever) turned past its unlatch value before the latched joint moves, as the planner
/// does (scheduleLatchInitialization()).
///
/// Unlike the VKC planner, the baselines need intermediate goals: where the base stands when the hand reaches the
/// handle and where it stands when the object is open. As the paper states it (Sec. IV-C), they are drawn from
/// hand-given regions (the pink and green areas of Fig. 4e/4m; BaselineOptions::reach_region and final_region, from
/// a scene task's "reach" and "final" regions with withTaskRegions()): the first draw from which the analytic arm IK
/// reaches the handle collision-free. Without regions they are found, as in the authors' code, by whole-chain IK
/// from seeded restarts (collision-free, the nearest kept): goalConfiguration() of the reach stage and of the act
/// stage. Every baseline trajectory is judged by the same independent validatePlan() as the VKC planner's.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/kinematics/inverse_kinematics.hpp"
#include "vkc/kinematics/ur_ik.hpp"
#include "vkc/planning/initialization.hpp"
#include "vkc/planning/latch.hpp"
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

/// @brief How B2 refines the object's step at a waypoint where the arm IK fails or its solution collides (Sec.
/// IV-C: "the manipulated object and the manipulator's poses are further refined at each time step to avoid
/// collisions"). The step is f times the plain one, (goal - current) / (steps left); f starts at 1 and stays in
/// [0, steps left] (the object never moves back or past its goal).
enum class B2Refinement {
  /// f = 1, 1 + nudge, 1 - nudge, 1 + 2 nudge, 1 - 2 nudge, ...: the first collision-free IK solution either way (the
  /// door pushed on out of the base's way, or held back while the base catches up).
  Both,
  /// The authors' sampleArmPose2 (src/vkc_example/src/utils.cpp): f grows by `nudge` after a try whose IK solution
  /// collides and shrinks by it after a try without one; it can oscillate between the two.
  Authors,
  /// f = 1, 1 - nudge, 1 - 2 nudge, ... down to 0 (holding the object): the behaviour before 0.4.
  Shrink
};

/// @brief Name of a B2 refinement.
/// @param r the refinement.
/// @return "Both", "Authors" or "Shrink".
inline const char* toString(B2Refinement r) {
  return r == B2Refinement::Both ? "Both" : r == B2Refinement::Authors ? "Authors" : "Shrink";
}

/// @brief How the baselines find the arm at each act-stage waypoint.
enum class BaselineArmSolver {
  /// The closed-form UR IK (solveUrIk(), all 8 branches), the solution nearest the previous waypoint's arm in the
  /// plain Euclidean joint distance (nearestUrIkSolution()): the authors' analytic UR IK (Sec. IV-C). Needs the
  /// chain to hold a UR arm with the joint names of ur5eJointNames() (the act stage refuses others, naming the joint).
  AnalyticUr,
  /// Numerical IK (solveIk()) from the previous arm pose, then from perturbed seeds (`arm_ik_seeds`,
  /// `arm_seed_noise`): for arms that are not a UR; it may switch branch between waypoints (a jump of about a radian).
  Numerical
};

/// @brief Name of an arm solver.
/// @param s the solver.
/// @return "AnalyticUr" or "Numerical".
inline const char* toString(BaselineArmSolver s) { return s == BaselineArmSolver::AnalyticUr ? "AnalyticUr" : "Numerical"; }

/// @brief Settings of the baselines (the authors' values where they exist).
struct BaselineOptions {
  int steps = 30;                 ///< T, waypoints per stage (the authors: 30)
  GridOptions grid;               ///< A* grid of the base path
  GoalIkOptions ik;               ///< whole-chain IK of the intermediate base poses
  BaselineArmSolver arm_solver = BaselineArmSolver::AnalyticUr;  ///< the arm IK of the act stage
  /// AnalyticUr arm IK tolerances. A target within `singular_epsilon` (|sin theta5|) of the wrist singularity keeps
  /// theta6 at the previous waypoint's value (continuity, a pose error below 4e-4 against the validation's 1e-2):
  /// the grasps that the whole-chain IK finds for the door and the drawer lie very close to it, where the exact
  /// branch swings theta4 and theta6 with the noise in the target's orientation. Lower it toward UrIkOptions'
  /// 1e-10 for exact solutions.
  UrIkOptions ur_ik = {1e-4, 1e-7};
  /// The act stage's arm at each waypoint: the collision-free analytic solution nearest the previous arm among all
  /// of them, as the authors' sampleArmPose1/2 (src/vkc_example/src/utils.cpp) pick it; B1 then fails at a
  /// waypoint where every solution collides. The branch may switch between waypoints, a jump that validatePlan()
  /// reports against Eq. (5). Off: the nearest solution only (B1 takes it, colliding or not; B2 only if it is
  /// free), the behaviour before 0.4.
  bool arm_any_free_solution = true;
  int arm_ik_seeds = 8;           ///< Numerical arm IK: attempts per waypoint (the previous arm pose, then perturbed seeds)
  double arm_seed_noise = 0.3;    ///< Numerical arm IK: std. dev. of the perturbation of later seeds (rad)
  /// Turn a latch's key before its latched joint moves when the goal opens it (the door's lever before its hinge),
  /// as the VKC planner does; off, the key stays at its start value and a latched goal fails validation.
  bool schedule_latches = true;
  /// How far past its unlatch value the key is turned (rad or m), as PlannerOptions::latch_key_margin.
  double latch_key_margin = 0.1;
  /// Largest key change per waypoint of the latch schedule (rad or m), as PlannerOptions::latch_key_step.
  double latch_key_step = 0.25;
  /// The reach stage (and, in action sequences, every stage that is not an operate's act) by trajectory
  /// optimization: the planner of Sec. III-C on the robot alone, A*-initialized, with the stage's goal and the
  /// intermediate base pose (the drawn reach base pose) as goals, so that "the A*-based trajectory initialization
  /// plans the mobile base's motion" (Sec. IV-C) to the hand-given base pose and the optimizer keeps it
  /// collision-free. false: the A* initialization itself, validated as is (the behaviour before this option).
  bool optimize_reach = true;
  /// The act stage's A* base path (planBaselineAct() on its own, the action sequences' stage planner, or
  /// `optimize_act_base` off) avoids the object at its goal (the door open at its target angle), as the authors
  /// plan the act's base motion with the door at its target (run_baseline1/2, src/vkc_example/src/
  /// benchmark_env_node.cpp). Off by default: unoptimized, that path hugs the inflated door frame, and the base
  /// then sweeps through the jambs; turn it on to compare. false: the static obstacles only, the object ignored.
  bool act_path_avoids_open_object = false;
  /// planTaskBaseline(): the act stage's base motion planned like the authors' moveBase() (a goto of the base
  /// alone, A*-initialized trajectory optimization, src/vkc_example/src/benchmark_env_node.cpp): the planner of
  /// Sec. III-C on the robot alone, the object held at its goal (the door open; at its start where the robot at the
  /// grasp overlaps it there: the drawer closed, as the authors plan it) and the arm at the reach stage's
  /// start (the authors' arm_init), the open base pose as its goal; only its base joints are used. A failed plan
  /// fails the act (the authors' try ends when that plan does not converge). false, and planBaselineAct() called
  /// on its own: the A* path (`act_path_avoids_open_object`), not optimized.
  bool optimize_act_base = true;
  /// The act stage's base timing: of the m waypoints in which the base moves, waypoint k is at fraction (k / m)^lag
  /// of the base path (in [0.25, 8]). 1: uniform in time, as the authors' (one waypoint of their base trajectory per
  /// door step). Above 1 the base lags behind the object and catches up at the end, e.g. waits for a door to swing
  /// open before it enters the doorway; a measurement knob, not the authors'.
  double act_base_lag = 1.0;
  /// B2: the fraction of a step by which each try of the refinement (`b2_refinement`) changes the object's step.
  double nudge = 0.1;
  /// B2: tries per step (the authors: 100).
  int max_nudges = 100;
  /// B2: how the object's step is refined while the arm IK fails or collides (the paper: "refined at each time step
  /// to avoid collisions"). Both: the default.
  B2Refinement b2_refinement = B2Refinement::Both;
  double velocity_limit = 0.5;     ///< per-step velocity limit of the validation (Eq. (5)), as the planner's
  double acceleration_limit = 0.3; ///< per-step acceleration limit of the validation (Eq. (5)), as the planner's
  ValidationOptions validation;   ///< tolerances of validatePlan() (velocity / acceleration limits from above)
  unsigned int seed = 5;          ///< seed of the arm-seed perturbations
  /// Wall-time limit (s; +infinity: none) of planBaselineReach() and planBaselineAct() each, and of
  /// planTaskBaseline() as a whole; past it they return PlanStatus::TimeLimit.
  double time_limit = 10.0;
  /// The hand-given region the reach base pose is sampled from (Sec. IV-C: "sampling from feasible regions that
  /// are empirically found", the pink areas of Fig. 4e/4m). Empty: the reach base pose comes from whole-chain IK
  /// (goalConfiguration()). withTaskRegions() fills it from a scene task's "reach" region.
  std::optional<BaseRegion> reach_region;
  /// The hand-given region the final ("open") base pose is sampled from (the green areas of Fig. 4e/4m). Empty:
  /// whole-chain IK. withTaskRegions() fills it from a scene task's "final" region.
  std::optional<BaseRegion> final_region;
  /// Draws per region: the first base pose from which the analytic arm IK reaches the handle collision-free is
  /// used; when none of them does, the stage fails with GoalUnreachable. Raise it for a small feasible part.
  int region_draws = 20;
  /// A region with `free_yaw`: the base yaw is drawn uniformly within +- this of the region's `yaw` (rad, at most
  /// pi: any heading); without `free_yaw` the yaw is the region's `yaw` exactly.
  double region_yaw_spread = M_PI;
  /// Seed of the std::mt19937 of the region draws (the reach stage: this seed; the act stage: this seed + 1). Vary
  /// it per trial for independent intermediate base poses.
  unsigned int region_seed = 15;
};

/// @brief A base pose (x, y, yaw) drawn uniformly from a region (Sec. IV-C's hand-given intermediate base poses):
/// (x, y) uniform in the rectangle of half sizes `half_extent` about `center`, its axes turned by `yaw`; the yaw
/// `yaw` itself, or, with `free_yaw`, uniform in [yaw - yaw_spread, yaw + yaw_spread].
/// @param region the region (world x, y in m, yaw in rad).
/// @param rng the random engine (advanced by three draws).
/// @param yaw_spread half width of the yaw interval of a region with `free_yaw` (rad).
/// @return (x, y, yaw).
inline Eigen::Vector3d sampleBaseRegion(const BaseRegion& region, std::mt19937& rng, double yaw_spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = u(rng) * region.half_extent.x(), b = u(rng) * region.half_extent.y(), w = u(rng);
  const double c = std::cos(region.yaw), s = std::sin(region.yaw);
  const Eigen::Vector2d p = region.center + Eigen::Vector2d(c * a - s * b, s * a + c * b);
  return {p.x(), p.y(), region.free_yaw ? region.yaw + w * yaw_spread : region.yaw};
}

/// @brief Whether a base pose lies in a region, as sampleBaseRegion() draws them (the yaw compared modulo 2 pi).
/// @param region the region.
/// @param base (x, y, yaw) (m, m, rad).
/// @param yaw_spread as sampleBaseRegion().
/// @param slack tolerance on the sides and on the yaw (m, rad).
/// @return true if inside.
inline bool inBaseRegion(const BaseRegion& region, const Eigen::Vector3d& base, double yaw_spread,
                         double slack = 1e-9) {
  const double c = std::cos(region.yaw), s = std::sin(region.yaw);
  const Eigen::Vector2d d = base.head<2>() - region.center;
  const double a = c * d.x() + s * d.y(), b = -s * d.x() + c * d.y();
  const double dyaw = std::abs(std::remainder(base.z() - region.yaw, 2.0 * M_PI));
  return std::abs(a) <= region.half_extent.x() + slack && std::abs(b) <= region.half_extent.y() + slack &&
         dyaw <= (region.free_yaw ? yaw_spread : 0.0) + slack;
}

/// @brief The options with a scene task's hand-given base regions (SceneTask::regions, a scene file's task key
/// "regions"): "reach" becomes `reach_region`, "final" becomes `final_region`; a missing name leaves that field
/// as it was (so whole-chain IK stays for it). The VKC planner never reads these (Sec. IV-C).
/// @param options the options to start from.
/// @param task the scene task.
/// @return the options with the regions set.
inline BaselineOptions withTaskRegions(BaselineOptions options, const SceneTask& task) {
  if (auto it = task.regions.find("reach"); it != task.regions.end()) options.reach_region = it->second;
  if (auto it = task.regions.find("final"); it != task.regions.end()) options.final_region = it->second;
  return options;
}

/// @brief Check every field of BaselineOptions (the grid, IK and validation parts with validateGridOptions(),
///   validateGoalIkOptions() and validateValidationOptions()).
///
/// Rules: steps in [3, kMaxPlanSteps]; ur_ik.singular_epsilon in [0, 1); ur_ik.verify_tolerance finite and > 0;
/// arm_ik_seeds in [1, 1000]; arm_seed_noise finite and >= 0; nudge in (0, 1];
/// max_nudges in [0, 1000]; latch_key_margin finite and >= 0; latch_key_step finite and > 0; velocity_limit and
/// acceleration_limit (Eq. (5)) finite and > 0; time_limit > 0 (+infinity: none); region_draws in [1, 100000];
/// region_yaw_spread in [0, pi]; act_base_lag in [0.25, 8]; reach_region and final_region, when set, with a finite center and yaw and half sizes
/// >= 0.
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
  if (!(o.ur_ik.singular_epsilon >= 0.0 && o.ur_ik.singular_epsilon < 1.0))
    return bad("ur_ik.singular_epsilon", o.ur_ik.singular_epsilon, "a value in [0, 1)");
  if (!(o.ur_ik.verify_tolerance > 0.0 && std::isfinite(o.ur_ik.verify_tolerance)))
    return bad("ur_ik.verify_tolerance", o.ur_ik.verify_tolerance, "a finite value > 0 (m, rad)");
  if (!(o.latch_key_margin >= 0.0 && std::isfinite(o.latch_key_margin)))
    return bad("latch_key_margin", o.latch_key_margin, "a finite value >= 0 (rad or m)");
  if (!(o.latch_key_step > 0.0 && std::isfinite(o.latch_key_step)))
    return bad("latch_key_step", o.latch_key_step, "a finite value > 0 (rad or m)");
  if (!(o.time_limit > 0.0)) return bad("time_limit", o.time_limit, "a value > 0 in seconds (+infinity: no limit)");
  if (o.region_draws < 1 || o.region_draws > 100000)
    return bad("region_draws", o.region_draws, "a count in [1, 100000]");
  if (!(o.act_base_lag >= 0.25 && o.act_base_lag <= 8.0))
    return bad("act_base_lag", o.act_base_lag, "an exponent in [0.25, 8]");
  if (!(o.region_yaw_spread >= 0.0 && o.region_yaw_spread <= M_PI))
    return bad("region_yaw_spread", o.region_yaw_spread, "a value in [0, pi] (rad)");
  for (const auto& [name, r] : {std::pair{"reach_region", &o.reach_region}, std::pair{"final_region", &o.final_region}})
    if (*r && !((*r)->center.allFinite() && (*r)->half_extent.allFinite() && ((*r)->half_extent.array() >= 0.0).all() &&
                std::isfinite((*r)->yaw)))
      return detail::cat("options.", name, ": expected a finite center and yaw and half sizes >= 0, got center (",
                         (*r)->center.x(), ", ", (*r)->center.y(), "), half_extent (", (*r)->half_extent.x(), ", ",
                         (*r)->half_extent.y(), "), yaw ", (*r)->yaw);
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
  /// Waypoints at which the chain collides, checked at the waypoints only (the validation's penetration
  /// tolerance): the authors' own success test checks only these (their sampleArmPose1/2 test each waypoint's
  /// state), where validatePlan() also checks the motion between waypoints and the limits of Eq. (5). -1: not
  /// counted (the stage ended before it was judged).
  int colliding_waypoints = -1;
  ValidationReport validation;  ///< the independent check
  double planning_time = 0.0;   ///< seconds
  /// Which draw of the hand-given region (BaselineOptions::reach_region or final_region) gave the intermediate
  /// base pose (0-based); -1: no region, whole-chain IK.
  int region_draw = -1;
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
  {
    Data d(problem.model);
    r.colliding_waypoints = 0;
    for (int t = 0; t < r.trajectory.rows(); ++t) {
      forwardKinematics(problem.model, d, Eigen::VectorXd(r.trajectory.row(t).transpose()));
      scene.update(problem.model, d);
      if (scene.isColliding(o.validation.penetration_tolerance)) ++r.colliding_waypoints;
    }
  }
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

/// The q indices of the base joints x, y, yaw (problem.base_joints); throws naming a missing one.
inline std::array<int, 3> baselineBaseIndices(const PlanningProblem& problem) {
  const Model& m = problem.model;
  check(problem.base_joints.size() == 3, "baseline regions: expected three base joints (x, y, yaw), got ",
        problem.base_joints.size());
  std::array<int, 3> idx{};
  for (int k = 0; k < 3; ++k) {
    const std::string& b = problem.base_joints[k];
    check(m.hasJoint(b) && m.jointQIndex(m.jointIndex(b)) >= 0, "baseline regions: base joint '", b,
          "' is not in the chain");
    idx[k] = m.qIndex(b);
  }
  return idx;
}

/// Of the analytic IK solutions r (the arm joints g.q_index), the collision-free one nearest q's arm: written into
/// q (its other joints held). False, with q unchanged, if every solution collides or there is none.
inline bool baselineFreeUrSolution(const Model& m, Data& d, CollisionScene& scene, const UrIkGeometry& g,
                                   const UrIkResult& r, Eigen::VectorXd& q) {
  Eigen::Matrix<double, 6, 1> ref;
  for (int i = 0; i < 6; ++i) ref[i] = q[g.q_index[i]];
  std::vector<UrIkSolution> left = r.solutions;
  while (!left.empty()) {
    const int k = nearestUrIkSolution(left, ref);
    Eigen::VectorXd c = q;
    for (int i = 0; i < 6; ++i) c[g.q_index[i]] = left[k].q[i];
    forwardKinematics(m, d, c);
    scene.update(m, d);
    if (!scene.isColliding(0.0)) {
      q = c;
      return true;
    }
    left.erase(left.begin() + k);
  }
  return false;
}

/// The reach base pose drawn from `options.reach_region` (Sec. IV-C): per draw the base at a sampleBaseRegion()
/// pose, the arm by the analytic UR IK with the hand at the problem's first pose goal, the collision-free solution
/// nearest the start's arm; the first draw that has one. Without a region: goalConfiguration() (whole-chain IK).
inline GoalConfigurationResult baselineReachBasePose(const PlanningProblem& problem, CollisionScene& scene,
                                                     const BaselineOptions& options,
                                                     std::chrono::steady_clock::time_point deadline, int& draw) {
  draw = -1;
  if (!options.reach_region) return goalConfiguration(problem, scene, options.ik, deadline);
  const Model& m = problem.model;
  Data d(m);
  const UrIkGeometry g = urIkGeometry(m);
  const std::array<int, 3> bi = baselineBaseIndices(problem);
  const PoseGoalSpec& goal = problem.pose_goals.front();
  const Eigen::Isometry3d F = urFlangeToLink(m, g, goal.link);
  std::mt19937 rng(options.region_seed);
  GoalConfigurationResult out;
  for (int k = 0; k < options.region_draws; ++k) {
    if (pastDeadline(deadline)) {
      out.timed_out = true;
      out.reason = cat("time limit reached after ", k, " draws from the reach region");
      return out;
    }
    const Eigen::Vector3d b = sampleBaseRegion(*options.reach_region, rng, options.region_yaw_spread);
    Eigen::VectorXd q = problem.start;
    for (int i = 0; i < 3; ++i) q[bi[i]] = b[i];
    forwardKinematics(m, d, q);
    const Eigen::Isometry3d U(d.link_poses[g.base_link].matrix());
    Eigen::Matrix<double, 6, 1> ref;
    for (int i = 0; i < 6; ++i) ref[i] = q[g.q_index[i]];
    const UrIkResult r = solveUrIkForLink(g, U.inverse() * goal.pose, F, ref, options.ur_ik);
    ++out.attempts;
    if (baselineFreeUrSolution(m, d, scene, g, r, q)) {
      out.found = true;
      out.q = q;
      draw = k;
      return out;
    }
  }
  out.q = problem.start;
  out.reason = cat("none of ", options.region_draws, " base poses drawn from the reach region (centre (",
                   options.reach_region->center.x(), ", ", options.reach_region->center.y(),
                   ")) has a collision-free analytic arm IK solution to the grasp");
  return out;
}

// The planner settings of the baselines' optimized stages (the reach, the act's base motion): T = steps,
// A*-initialized, no pull toward an IK configuration, one attempt, the baselines' limits, grid, IK and validation,
// and what is left of the time limit.
inline PlannerOptions baselinePlannerOptions(const BaselineOptions& o, int steps,
                                             std::chrono::steady_clock::time_point deadline) {
  PlannerOptions po;
  po.steps = steps;
  po.init = InitMethod::AStar;
  po.grid = o.grid;
  po.ik = o.ik;
  po.velocity_limit = o.velocity_limit;
  po.acceleration_limit = o.acceleration_limit;
  po.validation = o.validation;
  po.goal_attraction_weight = 0.0;
  po.attempts = 1;
  po.time_limit = std::max(secondsUntil(deadline), 1e-3);
  return po;
}

// The reach stage by the planner of Sec. III-C: the stage's own goals plus the intermediate base pose (the base
// joints of r.goal_configuration) as joint goals, A*-initialized, no pull; judged by baselineJudge() against
// `problem` itself, like the unoptimized stage.
inline BaselineResult baselineOptimizedReach(const PlanningProblem& problem, CollisionScene& scene,
                                             const BaselineOptions& o, std::chrono::steady_clock::time_point t0,
                                             std::chrono::steady_clock::time_point deadline, BaselineResult& r) {
  PlanningProblem p = problem;
  const std::vector<std::string> names = problem.model.qNames();
  for (int i : baselineBaseIndices(problem))
    p.joint_goals.push_back({names[static_cast<std::size_t>(i)], r.goal_configuration[i], 1e-3});
  const PlannerOptions po = baselinePlannerOptions(o, o.steps, deadline);
  const PlanResult pr = plan(p, po);
  r.trajectory = pr.trajectory;
  r.base_path = pr.base_path;
  r.steps_feasible = pr.trajectory.rows() > 0;
  if (pr.trajectory.rows() == 0)
    return baselineFinish(problem, t0, pr.status, "reach by trajectory optimization: " + pr.reason, r);
  if (pr.status != PlanStatus::Success) r.reason = "reach by trajectory optimization: " + pr.reason + "; ";
  return baselineJudge(problem, scene, o, t0, r);
}

}  // namespace detail

/// @brief The baselines' reach stage: A* base path from the start to the reach base pose, arm interpolated.
///
/// The reach base pose (an intermediate goal the VKC planner does not need): with `options.reach_region`, drawn
/// from that hand-given region (Sec. IV-C, the pink areas of Fig. 4e/4m), the first of `region_draws` draws from
/// which the analytic UR arm IK puts the hand at the problem's first pose goal collision-free (that solution, the
/// one nearest the start's arm); without it, the whole-chain IK solution of that goal, collision-free, nearest of
/// the seeded restarts. The motion: with `optimize_reach` (the default), the planner of Sec. III-C on the robot
/// alone, A*-initialized, with that intermediate configuration as its goal; otherwise astarInitialization() itself,
/// validated as is. B1 and B2 share this stage.
/// @param problem the reach problem (a pose goal, no closed chain), e.g. from stageProblem().
/// @param options settings.
/// @return the stage (`region_draw`: the draw used); status GoalUnreachable when no reach base pose is found.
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
    const GoalConfigurationResult g = detail::baselineReachBasePose(problem, scene, options, deadline, r.region_draw);
    if (g.timed_out) return done(PlanStatus::TimeLimit, "reach base pose: " + g.reason);
    if (!g.found) return done(PlanStatus::GoalUnreachable, "reach base pose: " + g.reason);
    r.goal_configuration = g.q;
    if (options.optimize_reach) return detail::baselineOptimizedReach(problem, scene, options, t0, deadline, r);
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

/// The arm IK of the act stage: the arm joints only, solved so that the closed chain's link sits at its fixed pose
/// (Eq. (2)) with the base and object joints held.
/// - AnalyticUr: the hand target follows from the chain itself, since the transform from the flange to the
///   closed-chain link depends on the object joints only: \f$W^* = P F(q)^{-1} W(q)\f$ (P the link's fixed pose, F
///   and W the link's and the flange's poses at q); solveUrIk() in `ur_base_link`, the solution nearest q's arm.
/// - Numerical: solveIk() from q, then from arm seeds perturbed by `arm_seed_noise` (rad), up to `arm_ik_seeds` tries.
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
    if (options.arm_solver == BaselineArmSolver::AnalyticUr) ur_ = urIkGeometry(m_);
  }

  /// Whether state q collides (scene updated to it).
  bool collides(const Eigen::VectorXd& q) {
    forwardKinematics(m_, data_, q);
    scene_.update(m_, data_);
    return scene_.isColliding(0.0);
  }

  /// Solve from q (base and object joints held); with `need_free` only a collision-free solution counts.
  bool solve(const Eigen::VectorXd& q, bool need_free, Eigen::VectorXd& out) {
    last_colliding_ = false;
    if (options_.arm_solver == BaselineArmSolver::AnalyticUr) return solveAnalytic(q, need_free, out);
    const int n = m_.nq();
    for (int k = 0; k < std::max(1, options_.arm_ik_seeds); ++k) {
      Eigen::VectorXd s = q;
      if (k > 0)
        for (int i = 0; i < n; ++i)
          if (arm_mask_[i]) s[i] = std::clamp(q[i] + noise_(rng_), m_.lowerLimits()[i], m_.upperLimits()[i]);
      const IkResult ir = solveIk(m_, data_, frame_, target_, s, ik_);
      if (ir.status != IkStatus::Converged) continue;
      if (need_free && collides(ir.q)) {
        last_colliding_ = true;
        continue;
      }
      out = ir.q;
      return true;
    }
    last_reason_ = "no numerical IK solution";
    return false;
  }

  /// Solve from q (base and object joints held) for any collision-free arm: AnalyticUr: of all the analytic
  /// solutions, the collision-free one nearest q's arm (not only the nearest); Numerical: solve(q, true, out).
  bool solveAnyFree(const Eigen::VectorXd& q, Eigen::VectorXd& out) {
    if (options_.arm_solver != BaselineArmSolver::AnalyticUr) return solve(q, true, out);
    last_colliding_ = false;
    out = q;
    const UrIkResult r = analyticSolutions(q);
    if (baselineFreeUrSolution(m_, data_, scene_, ur_, r, out)) return true;
    last_colliding_ = !r.solutions.empty();
    last_reason_ = last_colliding_ ? "every analytic IK solution collides" + deepestContactOfNearest(q, r)
                                   : "no analytic IK solution";
    return false;
  }

  /// Why the last solve() failed.
  const std::string& lastReason() const { return last_reason_; }
  /// Whether the last failed solve() had an IK solution that only failed the collision test.
  bool lastFoundColliding() const { return last_colliding_; }

 private:
  UrIkResult analyticSolutions(const Eigen::VectorXd& q) {
    forwardKinematics(m_, data_, q);
    const Eigen::Isometry3d W(data_.link_poses[ur_.flange_link].matrix()), F(data_.link_poses[frame_].matrix()),
        U(data_.link_poses[ur_.base_link].matrix());
    Eigen::Matrix<double, 6, 1> ref;
    for (int i = 0; i < 6; ++i) ref[i] = q[ur_.q_index[i]];
    return solveUrIk(ur_, U.inverse() * target_ * F.inverse() * W, ref, options_.ur_ik);
  }

  // " (the nearest: A - B, d m deep)": the deepest pair of the analytic solution nearest q's arm, for the reason.
  std::string deepestContactOfNearest(const Eigen::VectorXd& q, const UrIkResult& r) {
    Eigen::Matrix<double, 6, 1> ref;
    for (int i = 0; i < 6; ++i) ref[i] = q[ur_.q_index[i]];
    const int k = nearestUrIkSolution(r.solutions, ref);
    if (k < 0) return "";
    Eigen::VectorXd c = q;
    for (int i = 0; i < 6; ++i) c[ur_.q_index[i]] = r.solutions[k].q[i];
    forwardKinematics(m_, data_, c);
    scene_.update(m_, data_);
    const std::vector<Contact> contacts = scene_.contacts(0.0);
    if (contacts.empty()) return "";
    const Contact& d = *std::min_element(contacts.begin(), contacts.end(),
                                         [](const Contact& a, const Contact& b) { return a.distance < b.distance; });
    return cat(" (the nearest: ", d.name_a, " - ", d.name_b, ", ", -d.distance, " m deep)");
  }

  bool solveAnalytic(const Eigen::VectorXd& q, bool need_free, Eigen::VectorXd& out) {
    Eigen::Matrix<double, 6, 1> ref;
    for (int i = 0; i < 6; ++i) ref[i] = q[ur_.q_index[i]];
    const UrIkResult r = analyticSolutions(q);
    const int k = nearestUrIkSolution(r.solutions, ref);
    if (k < 0) {
      last_reason_ = toString(r.status);
      return false;
    }
    out = q;
    for (int i = 0; i < 6; ++i) out[ur_.q_index[i]] = r.solutions[k].q[i];
    if (need_free && collides(out)) {
      last_colliding_ = true;
      last_reason_ = "the nearest analytic IK solution collides";
      return false;
    }
    return true;
  }

  const Model& m_;
  CollisionScene& scene_;
  const BaselineOptions& options_;
  const std::vector<bool>& arm_mask_;
  Data data_;
  int frame_;
  const Eigen::Isometry3d& target_;
  IkOptions ik_;
  UrIkGeometry ur_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
  std::string last_reason_;
  bool last_colliding_ = false;
};

/// What the act stage sets per waypoint, besides the arm: the base on its path and the object joints' schedule.
struct BaselineActSchedule {
  Eigen::MatrixXd base;    ///< T x n: the A* trajectory (its Base columns are used)
  Eigen::MatrixXd object;  ///< T x n: the start, the goal joint linear to its goal, latch keys turned first
  std::vector<int> keys;   ///< q indices of the latch keys the schedule turns
  int goal_index = -1;     ///< q index of the goal joint
  double goal_value = 0.0; ///< its goal
  int first_move = 1;      ///< first waypoint at which the goal joint leaves its start (after the keys turned)
};

/// The base path held at its start through waypoint m and then compressed into the remaining waypoints (linear
/// interpolation at the fractional index ((t - m) / (T - 1 - m))^lag (T - 1)), the time warp
/// scheduleLatchInitialization() gives the latched joint: the base waits while the key turns (m = 0: no wait);
/// lag (BaselineOptions::act_base_lag) 1 moves it uniformly after that.
inline void baselineHoldBase(Eigen::MatrixXd& base, int m, double lag = 1.0) {
  const int T = static_cast<int>(base.rows());
  m = std::max(m, 0);
  if (T < 3 || m > T - 2 || (m == 0 && lag == 1.0)) return;
  const Eigen::MatrixXd b = base;
  for (int t = 1; t < T; ++t) {
    if (t <= m) {
      base.row(t) = b.row(0);
      continue;
    }
    const double s = std::pow(static_cast<double>(t - m) / (T - 1 - m), lag) * (T - 1);
    const int i = std::min(static_cast<int>(s), T - 2);
    base.row(t) = b.row(i) + (s - i) * (b.row(i + 1) - b.row(i));
  }
}

/// The object schedule: the goal joint linear from its start to its goal over the T waypoints (B1's profile), and,
/// with `schedule_latches`, every latch the goal opens rescheduled by scheduleLatchInitialization() (the key to
/// `latch_key_margin` past its unlatch value, at most `latch_key_step` per waypoint, the goal joint held until then)
/// and the base held with it (baselineHoldBase()), so that neither pushes the latched door before it is released.
inline void baselineObjectSchedule(const PlanningProblem& problem, const BaselineOptions& options,
                                   const std::vector<std::pair<JointLatch, double>>& opened, BaselineActSchedule& s) {
  const Model& m = problem.model;
  const int T = options.steps, gi = s.goal_index;
  s.object = problem.start.transpose().replicate(T, 1);
  for (int t = 1; t < T; ++t) s.object(t, gi) = problem.start[gi] + (s.goal_value - problem.start[gi]) * t / (T - 1.0);
  for (const auto& [l, key] : opened) {
    scheduleLatchInitialization(l, m, s.object, key, options.latch_key_step);
    s.keys.push_back(m.qIndex(l.key_joint));
  }
  s.first_move = 1;
  while (s.first_move < T - 1 && s.object(s.first_move, gi) == problem.start[gi]) ++s.first_move;
  baselineHoldBase(s.base, opened.empty() ? 0 : s.first_move - 1, options.act_base_lag);
}

/// The problem with every link of the object (a link below a chain joint of role Object, with its fixed children)
/// added as a static obstacle where it is at configuration q: the act's A* base path then avoids the object at its
/// goal (BaselineOptions::act_path_avoids_open_object). The obstacles are only seen by the A* grid.
inline PlanningProblem baselineWithObjectAt(const PlanningProblem& problem, const Eigen::VectorXd& q,
                                            const std::vector<JointRole>& roles) {
  PlanningProblem p = problem;
  const Model& m = problem.model;
  Data d(m);
  forwardKinematics(m, d, q);
  std::vector<bool> object(static_cast<std::size_t>(m.nlinks()), false);
  for (int i = 1; i < m.nlinks(); ++i) {
    const int qi = m.jointQIndex(m.parentJoint(i));
    object[i] = object[m.parentLink(i)] || (qi >= 0 && roles[qi] == JointRole::Object);
    const LinkSpec& link = m.links()[i];
    if (object[i] && !link.collision.empty())
      p.obstacles.push_back({"baseline_object_at_goal_" + link.name, Eigen::Isometry3d(d.link_poses[i].matrix()),
                             link.collision});
  }
  return p;
}

/// One waypoint t of the act stage: the base on its path, the latch keys on their schedule, the goal joint one step
/// toward the goal, the arm by IK. B1 takes the scheduled goal-joint value and any IK solution; B2 steps the goal
/// joint from the previous waypoint by the rest over the steps left (held before `first_move`) and, while a try
/// fails, changes the step by `nudge` of it as BaselineOptions::b2_refinement says. q is left at the last state
/// tried.
inline bool baselineActWaypoint(BaselineMethod method, const BaselineOptions& options,
                                const std::vector<JointRole>& roles, const BaselineActSchedule& s, int t,
                                const Eigen::VectorXd& prev, BaselineArmIk& arm_ik, Eigen::VectorXd& q,
                                Eigen::VectorXd& sol) {
  const int n = static_cast<int>(prev.size()), T = options.steps, gi = s.goal_index;
  q = prev;
  for (int i = 0; i < n; ++i)
    if (roles[i] == JointRole::Base) q[i] = s.base(t, i);
  for (int k : s.keys) q[k] = s.object(t, k);
  bool ok = false;
  if (method == BaselineMethod::B1) {
    q[gi] = s.object(t, gi);
    ok = options.arm_any_free_solution ? arm_ik.solveAnyFree(q, sol) : arm_ik.solve(q, false, sol);
  } else {
    const double inc = t < s.first_move ? 0.0 : (s.goal_value - prev[gi]) / (T - t);
    // f scales the step; f = T - t reaches the goal, f = 0 holds the object
    const double f_max = static_cast<double>(T - t);
    double f = 1.0;
    for (int k = 0; k <= options.max_nudges && !ok; ++k) {
      if (options.b2_refinement == B2Refinement::Both && k > 0) {  // 1, 1 + v, 1 - v, 1 + 2v, 1 - 2v, ...
        const double d = ((k + 1) / 2) * options.nudge * (k % 2 == 1 ? 1.0 : -1.0);
        if (1.0 + d < 0.0 && 1.0 + ((k + 2) / 2) * options.nudge > f_max) break;  // both ways exhausted
        if (1.0 + d < 0.0 || 1.0 + d > f_max) continue;
        f = 1.0 + d;
      }
      q[gi] = prev[gi] + f * inc;
      ok = options.arm_any_free_solution ? arm_ik.solveAnyFree(q, sol) : arm_ik.solve(q, true, sol);
      if (ok || inc == 0.0) break;
      if (options.b2_refinement == B2Refinement::Authors)
        f = std::clamp(f + (arm_ik.lastFoundColliding() ? options.nudge : -options.nudge), 0.0, f_max);
      else if (options.b2_refinement == B2Refinement::Shrink)
        f = std::max(0.0, f - options.nudge);
    }
  }
  return ok;
}

/// The act stage's arm mask (the chain's Arm joints); empty when there are none.
inline std::vector<bool> baselineArmMask(const std::vector<JointRole>& roles) {
  std::vector<bool> mask(roles.size(), false);
  bool any = false;
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (roles[i] == JointRole::Arm) mask[i] = any = true;
  return any ? mask : std::vector<bool>{};
}

/// The latches the act stage's goal opens, with their key targets (as the planner's latchesOpenedByGoal() with the
/// baseline's margin); none without `schedule_latches`.
inline std::vector<std::pair<JointLatch, double>> baselineOpenedLatches(const PlanningProblem& problem,
                                                                        const BaselineOptions& options) {
  if (!options.schedule_latches) return {};
  PlannerOptions po;
  po.latch_key_margin = options.latch_key_margin;
  return latchesOpenedByGoal(problem, po);
}

/// The "open" base pose of the act stage: with `options.final_region`, per draw the base at a sampleBaseRegion()
/// pose, the object at its goal and every opened latch's key at its turned value, the arm by the act stage's IK
/// (BaselineArmIk::solveAnyFree(): the collision-free solution nearest the grasp arm); the first draw that has
/// one. Without a region: goalConfiguration() (whole-chain IK) with the keys held turned.
inline GoalConfigurationResult baselineOpenBasePose(const PlanningProblem& problem, CollisionScene& scene,
                                                    const BaselineOptions& options,
                                                    const std::vector<std::pair<JointLatch, double>>& opened,
                                                    BaselineArmIk& arm_ik,
                                                    std::chrono::steady_clock::time_point deadline, int& draw) {
  draw = -1;
  if (!options.final_region)
    return goalConfiguration(opened.empty() ? problem : withHeldLatchKeys(problem, opened), scene, options.ik,
                             deadline);
  const Model& m = problem.model;
  const std::array<int, 3> bi = baselineBaseIndices(problem);
  Eigen::VectorXd q = problem.start;
  for (const JointGoalSpec& jg : problem.joint_goals) {
    const int i = m.qIndex(jg.joint);
    q[i] = std::clamp(jg.value, m.lowerLimits()[i], m.upperLimits()[i]);
  }
  for (const auto& [l, key] : opened) q[m.qIndex(l.key_joint)] = key;
  std::mt19937 rng(options.region_seed + 1);
  GoalConfigurationResult out;
  for (int k = 0; k < options.region_draws; ++k) {
    if (pastDeadline(deadline)) {
      out.timed_out = true;
      out.reason = cat("time limit reached after ", k, " draws from the final region");
      return out;
    }
    const Eigen::Vector3d b = sampleBaseRegion(*options.final_region, rng, options.region_yaw_spread);
    for (int i = 0; i < 3; ++i) q[bi[i]] = b[i];
    ++out.attempts;
    if (arm_ik.solveAnyFree(q, out.q)) {
      out.found = true;
      draw = k;
      return out;
    }
  }
  out.q = q;
  out.reason = cat("none of ", options.region_draws, " base poses drawn from the final region (centre (",
                   options.final_region->center.x(), ", ", options.final_region->center.y(),
                   ")) has a collision-free arm IK solution to the handle at the goal");
  return out;
}

}  // namespace detail

/// @brief The baselines' act stage on a VKC problem with a closed chain and one object-joint goal.
///
/// 1. The "open" base pose (intermediate goal): with `options.final_region`, drawn from that hand-given region
///    (Sec. IV-C, the green areas of Fig. 4e/4m), the first of `region_draws` draws from which the arm IK holds the
///    handle with the object at its goal collision-free; without it, whole-chain IK with the object at its goal
///    value (and every latch key the goal opens at its turned value), hand on the handle, frame in place,
///    collision-free (goalConfiguration()).
/// 2. The base alone: the A* base path from the start's base pose to it, resampled to T waypoints (yaw
///    interpolated), on the static obstacles (with `act_path_avoids_open_object`, also the object at its goal, as
///    the authors plan it with the door open; planTaskBaseline() plans this motion instead, `optimize_act_base`) —
///    the base never reacts to the arm or to the moving object.
/// 3. The object schedule: a latch the goal opens (the door's) has its key (the lever) turned first, to
///    `latch_key_margin` past its unlatch value at `latch_key_step` per waypoint, the latched joint and the base
///    held until then (scheduleLatchInitialization(); the base path then runs in the remaining waypoints).
/// 4. Per waypoint t, with the base fixed on the path: the object joint value — B1: its schedule (start + (goal -
///    start) t / (T-1) without a latch); B2: current + (goal - current) / (steps left), refined while the arm IK
///    fails or its solution collides (BaselineOptions::b2_refinement) — and the arm (the chain's Arm joints only) by
///    IK so that the closed chain of Eq. (2) holds (the hand on the handle). With BaselineArmSolver::AnalyticUr (the
///    default, Sec. IV-C's analytic UR IK) and `arm_any_free_solution` (the default) the arm is the collision-free
///    solution nearest the previous waypoint's arm; without it the nearest solution, which B1 takes colliding or not.
/// A waypoint without an IK solution ends the stage (status NotConverged, `failed_step`); otherwise validatePlan()
/// decides, with the same tolerances as for the VKC planner.
/// @param problem the act problem (closed chain, one joint goal on an Object joint), e.g. from stageProblem().
/// @param method B1 or B2.
/// @param options settings.
/// @return the stage (`region_draw`: the draw of the final region used); InvalidProblem naming the joint when
///   AnalyticUr is asked for an arm that is not a UR.
inline BaselineResult planBaselineAct(const PlanningProblem& problem, BaselineMethod method,
                                      const BaselineOptions& options = {});

namespace detail {

/// Plans the act stage's base motion: T rows of (x, y, yaw) from the act's start base pose to `to`; empty, with
/// `why` set, when it fails. planTaskBaseline() gives one (baselineBaseMotion()); planBaselineAct() has none.
using BaselineBasePlanner = std::function<Eigen::MatrixXd(const Eigen::Vector3d& to, int steps,
                                                          std::chrono::steady_clock::time_point deadline,
                                                          std::string& why)>;

/// planBaselineAct() with the base motion from `base_planner` (null: the A* path).
inline BaselineResult planBaselineActImpl(const PlanningProblem& problem, BaselineMethod method,
                                          const BaselineOptions& options, const BaselineBasePlanner* base_planner) {
  const auto t0 = std::chrono::steady_clock::now();
  BaselineResult r;
  auto done = [&](PlanStatus s, std::string why) { return detail::baselineFinish(problem, t0, s, std::move(why), r); };
  try {
    const int n = problem.model.nq(), T = options.steps;
    if (detail::PlanCheck c = detail::baselineActInputCheck(problem, options); c.status != PlanStatus::Success)
      return done(c.status, c.reason);
    const auto deadline = detail::deadlineAfter(t0, options.time_limit);
    const std::vector<JointRole> roles = jointRoles(problem);
    const std::vector<bool> arm_mask = detail::baselineArmMask(roles);
    if (arm_mask.empty()) return done(PlanStatus::InvalidProblem, "baseline act: the chain has no Arm joints");
    CollisionScene scene = makeCollisionScene(problem);
    detail::BaselineArmIk arm_ik(problem, scene, options, arm_mask, deadline);  // AnalyticUr: throws for a non-UR arm

    // 1.-2. the "open" base pose (latch keys turned) and the base path
    const auto opened = detail::baselineOpenedLatches(problem, options);
    const GoalConfigurationResult g =
        detail::baselineOpenBasePose(problem, scene, options, opened, arm_ik, deadline, r.region_draw);
    if (g.timed_out) return done(PlanStatus::TimeLimit, "open base pose: " + g.reason);
    if (!g.found) return done(PlanStatus::GoalUnreachable, "open base pose: " + g.reason);
    r.goal_configuration = g.q;
    detail::BaselineActSchedule s;
    s.goal_index = problem.model.qIndex(problem.joint_goals.front().joint);
    s.goal_value = problem.joint_goals.front().value;
    if (base_planner) {  // the base alone, planned with the object at its goal (the authors' moveBase())
      const std::array<int, 3> bi = detail::baselineBaseIndices(problem);
      std::string why;
      const Eigen::MatrixXd b = (*base_planner)(Eigen::Vector3d(g.q[bi[0]], g.q[bi[1]], g.q[bi[2]]), T, deadline, why);
      if (b.rows() != T)
        return done(detail::pastDeadline(deadline) ? PlanStatus::TimeLimit : PlanStatus::NotConverged,
                    "act base motion (the base alone, the object at its goal): " + why);
      s.base = interpolatedInitialization(problem.start, g.q, T);
      for (int t = 0; t < T; ++t) {
        for (int k = 0; k < 3; ++k) s.base(t, bi[k]) = b(t, k);
        r.base_path.emplace_back(b(t, 0), b(t, 1));
      }
    } else {
      const AStarInitResult a = astarInitialization(
          options.act_path_avoids_open_object ? detail::baselineWithObjectAt(problem, g.q, roles) : problem, g.q, T,
          options.grid);
      s.base = a.trajectory;
      r.base_path = a.base_path;
      if (!a.found) r.reason = a.reason + " (straight base line used); ";
    }
    detail::baselineObjectSchedule(problem, options, opened, s);  // 3.

    // 4. object joints and arm per waypoint
    r.trajectory.resize(T, n);
    r.trajectory.row(0) = problem.start.transpose();
    Eigen::VectorXd prev = problem.start, q, sol;
    for (int t = 1; t < T; ++t) {
      if (detail::pastDeadline(deadline))
        return done(PlanStatus::TimeLimit, detail::cat(r.reason, toString(method), ": time limit reached at waypoint ", t));
      if (!detail::baselineActWaypoint(method, options, roles, s, t, prev, arm_ik, q, sol)) {
        r.failed_step = t;
        r.trajectory.conservativeResize(t, n);
        return done(PlanStatus::NotConverged,
                    detail::cat(r.reason, toString(method), ": no ",
                                method == BaselineMethod::B2 ? "collision-free " : "", "arm IK solution at waypoint ",
                                t, " (", problem.joint_goals.front().joint, " = ", q[s.goal_index], "; ",
                                arm_ik.lastReason(), ")"));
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

/// The authors' act-stage base motion (BaselineOptions::optimize_act_base): the task's robot alone with the object
/// held at its goal (at its start where the robot at the grasp overlaps it there, e.g. a drawer pulled out), the
/// base at the grasp (`q_grasp`, the scene model's configuration at the end of the reach) and the arm as at the
/// reach's start (`q_start`); planned by
/// plan() (A*-initialized, no pull, one attempt) to the base pose `to` with the arm held (joint goals at its start
/// values). Returns the T rows of its base joints (x, y, yaw), or an empty matrix with `why`.
inline Eigen::MatrixXd baselineBaseMotion(const TaskSetup& setup, const Eigen::VectorXd& q_start,
                                          const Eigen::VectorXd& q_grasp, const BaselineOptions& o,
                                          const Eigen::Vector3d& to, int steps,
                                          std::chrono::steady_clock::time_point deadline, std::string& why) {
  const Model& fm = setup.state.model;
  Eigen::VectorXd q = q_grasp;
  for (const std::string& a : setup.robot.arm_joints) q[fm.qIndex(a)] = q_start[fm.qIndex(a)];
  const Eigen::VectorXd q_closed = q;
  for (const JointGoalSpec& g : setup.goals)
    if (fm.hasJoint(g.joint) && fm.jointQIndex(fm.jointIndex(g.joint)) >= 0) q[fm.qIndex(g.joint)] = g.value;
  PlanningProblem p = stageProblem(setup, setup.state.withConfiguration(q), setup.robot.ee_link);
  {  // where the object at its goal overlaps the robot at the grasp (a drawer pulled out), the object at its
     // start instead, as the authors plan the drawer's base motion (the door: open; the drawer: closed)
    CollisionScene cs = makeCollisionScene(p);
    Data d(p.model);
    forwardKinematics(p.model, d, p.start);
    cs.update(p.model, d);
    if (cs.isColliding(o.validation.penetration_tolerance))
      p = stageProblem(setup, setup.state.withConfiguration(q_closed), setup.robot.ee_link);
  }
  const std::array<int, 3> bi = baselineBaseIndices(p);
  const std::vector<std::string> names = p.model.qNames();
  for (int k = 0; k < 3; ++k) p.joint_goals.push_back({names[static_cast<std::size_t>(bi[k])], to[k], 1e-3});
  for (const std::string& a : setup.robot.arm_joints) p.joint_goals.push_back({a, p.start[p.model.qIndex(a)], 1e-3});
  const PlannerOptions po = baselinePlannerOptions(o, steps, deadline);
  const PlanResult pr = plan(p, po);
  if (pr.status != PlanStatus::Success || pr.trajectory.rows() != steps) {
    why = cat(toString(pr.status), ": ", pr.reason);
    return {};
  }
  Eigen::MatrixXd b(steps, 3);
  for (int t = 0; t < steps; ++t)
    for (int k = 0; k < 3; ++k) b(t, k) = pr.trajectory(t, bi[k]);
  return b;
}

}  // namespace detail

inline BaselineResult planBaselineAct(const PlanningProblem& problem, BaselineMethod method,
                                      const BaselineOptions& options) {
  return detail::planBaselineActImpl(problem, method, options, nullptr);
}

/// @brief A stage planner for action sequences (SequenceSetup::stage_planner) that plans each stage as a baseline:
/// a stage on a closed chain with one joint goal (an operate's act) by planBaselineAct(), every other stage (reach,
/// lift, carry, lower, retreat, use, goto: pose goals) by planBaselineReach(), an A* base path to a whole-chain IK
/// goal configuration with the arm interpolated, not optimized. The intermediate base poses come from whole-chain
/// IK (the regions of `options` are not used: they belong to one task's reach and final stages); each stage's time
/// limit and IK seed are the stage's PlannerOptions' (a retry of an action varies the seed).
/// @param method B1 or B2 (B2 refines the act stage's steps against collisions; the other stages are B1's).
/// @param options the baselines' settings.
/// @return the planner: a PlanResult with the baseline's trajectory, status, reason and validation.
inline std::function<PlanResult(const PlanningProblem&, const PlannerOptions&)> baselineStagePlanner(
    BaselineMethod method, BaselineOptions options) {
  options.reach_region.reset();
  options.final_region.reset();
  return [method, options](const PlanningProblem& problem, const PlannerOptions& stage) {
    BaselineOptions o = options;
    o.time_limit = std::min(o.time_limit, stage.time_limit);
    o.ik.seed = stage.ik.seed;
    o.ik.try_unperturbed_seed = stage.ik.try_unperturbed_seed;
    const bool act = !problem.closed_chains.empty() && problem.joint_goals.size() == 1;
    const BaselineResult b = act ? planBaselineAct(problem, method, o) : planBaselineReach(problem, o);
    PlanResult r;
    r.status = b.status;
    r.reason = b.reason;
    r.trajectory = b.trajectory;
    r.joint_names = problem.model.qNames();
    r.model_trajectory = b.model_trajectory;
    r.model_joint_names = b.model_joint_names;
    r.goal_configuration = b.goal_configuration;
    r.base_path = b.base_path;
    r.validation = b.validation;
    r.worst_violation = b.validation.worst;
    r.attempts = 1;
    r.timing.total = b.planning_time;
    return r;
  };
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
/// With `options.optimize_act_base` (the default) the act's base motion is planned as the authors' moveBase():
/// the robot alone with the object held at its goal and the arm as at the reach's start, by plan() to the open
/// base pose (detail::baselineBaseMotion()); the act then follows it waypoint by waypoint.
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
    auto cut = [&]() -> const BaselineOptions& {  // each stage within what is left of the task's time limit
      stage.time_limit = std::min(options.time_limit, std::max(detail::secondsUntil(deadline), 1e-6));
      return stage;
    };
    detail::taskColumns(setup, r.joint_names, r.roles);
    r.reach = planBaselineReach(reachProblem(setup), cut());
    r.trajectory = detail::gatherColumns(r.joint_names, r.reach.model_trajectory, r.reach.model_joint_names);
    if (r.reach.status != PlanStatus::Success) return done(r.reach.status, "reach stage: " + r.reach.reason);
    r.grasped = graspedState(setup, r.reach.model_trajectory.row(r.reach.model_trajectory.rows() - 1).transpose());
    const Eigen::VectorXd q_start = r.reach.model_trajectory.row(0).transpose(),
                          q_grasp = r.reach.model_trajectory.row(r.reach.model_trajectory.rows() - 1).transpose();
    const detail::BaselineBasePlanner base_planner = [&](const Eigen::Vector3d& to, int steps,
                                                         std::chrono::steady_clock::time_point d, std::string& why) {
      return detail::baselineBaseMotion(setup, q_start, q_grasp, options, to, steps, d, why);
    };
    r.act = detail::planBaselineActImpl(actProblem(setup, r.grasped), method, cut(),
                                        options.optimize_act_base ? &base_planner : nullptr);
    r.trajectory = detail::joinStages(
        r.trajectory, detail::gatherColumns(r.joint_names, r.act.model_trajectory, r.act.model_joint_names));
    if (r.act.status != PlanStatus::Success) return done(r.act.status, "act stage: " + r.act.reason);
    return done(PlanStatus::Success, "");
  } catch (const std::exception& e) {
    return done(PlanStatus::InvalidProblem, e.what());
  }
}

}  // namespace vkc
