/// @file
/// @brief Validation of a trajectory independent of the optimizer: dense collision check of the interpolated
/// motion, joint limits, per-step velocity and acceleration limits, closed-chain error and goal errors.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/collision/swept.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/planning/base_model.hpp"
#include "vkc/planning/problem.hpp"
#include "vkc/planning/trajectory_terms.hpp"

namespace vkc {

/// @brief Tolerances of validatePlan().
struct ValidationOptions {
  double collision_step = 0.01;          ///< largest motion of any geometry point between checked states (m)
  double penetration_tolerance = 0.0;    ///< signed distances below minus this count as collisions (m)
  double limit_tolerance = 1e-6;         ///< allowed excess over joint limits (Eq. (4))
  double velocity_limit = 0.5;           ///< per-step velocity limit \f$\xi_{vel}\f$ (Eq. (5))
  double acceleration_limit = 0.3;       ///< per-step acceleration limit \f$\xi_{acc}\f$ (Eq. (5))
  double motion_tolerance = 1e-4;        ///< allowed excess over the velocity / acceleration limits
  double closed_chain_tolerance = 1e-2;  ///< largest closed-chain pose-error component at a waypoint (m, rad)
  double goal_tolerance_slack = 1e-6;    ///< added to each joint goal's tolerance
  /// Largest latch value g (latch.hpp) accepted at any checked state (rad or m, the joints' unit). The
  /// interpolated motion is sampled so that neither latch joint moves more than this between samples, so a
  /// passed check bounds g by twice this along the whole motion.
  double latch_tolerance = 1e-3;
  /// The base model the trajectory must respect (base_model.hpp); plan() copies PlannerOptions::base here. For a
  /// DifferentialDrive base the lateral slip of every step and its motion limits are checked.
  BaseModelOptions base;
  /// Largest lateral slip \f$|s_t|\f$ accepted per step of a DifferentialDrive base (m): the distance from a
  /// waypoint to the nearest position the arc from the previous pose with the two headings reaches.
  double lateral_slip_tolerance = 1e-3;
};

/// @brief Check every field of ValidationOptions.
///
/// Rules: latch_tolerance in [1e-6, 1] (a finer one multiplies the samples of the latch check); collision_step
/// finite and in [1e-4, 1] m (finer steps multiply the states of the dense check of
/// Eqs. (6), (7)); base as validateBaseModelOptions(); lateral_slip_tolerance finite and > 0; velocity_limit and acceleration_limit (Eq. (5)) and closed_chain_tolerance (Eq. (2)) finite and
/// > 0; penetration_tolerance, limit_tolerance, motion_tolerance and goal_tolerance_slack finite and >= 0.
/// @param options the options.
/// @param prefix prepended to the field name in the message (e.g. "options.validation.").
/// @return empty when valid, else `<prefix><field>: expected ..., got <value>` for the first invalid field.
inline std::string validateValidationOptions(const ValidationOptions& options,
                                             const std::string& prefix = "validation.") {
  auto bad = [&](const char* name, double v, const char* expected) {
    return detail::cat(prefix, name, ": expected ", expected, ", got ", v);
  };
  auto posFinite = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto nonNegFinite = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (!(options.collision_step >= 1e-4 && options.collision_step <= 1.0))
    return bad("collision_step", options.collision_step, "a step in [1e-4, 1] m");
  if (!nonNegFinite(options.penetration_tolerance))
    return bad("penetration_tolerance", options.penetration_tolerance, "a finite value >= 0");
  if (!nonNegFinite(options.limit_tolerance)) return bad("limit_tolerance", options.limit_tolerance, "a finite value >= 0");
  if (!posFinite(options.velocity_limit)) return bad("velocity_limit", options.velocity_limit, "a finite value > 0");
  if (!posFinite(options.acceleration_limit))
    return bad("acceleration_limit", options.acceleration_limit, "a finite value > 0");
  if (!nonNegFinite(options.motion_tolerance))
    return bad("motion_tolerance", options.motion_tolerance, "a finite value >= 0");
  if (!posFinite(options.closed_chain_tolerance))
    return bad("closed_chain_tolerance", options.closed_chain_tolerance, "a finite value > 0");
  if (!nonNegFinite(options.goal_tolerance_slack))
    return bad("goal_tolerance_slack", options.goal_tolerance_slack, "a finite value >= 0");
  if (!(options.latch_tolerance >= 1e-6 && options.latch_tolerance <= 1.0))
    return bad("latch_tolerance", options.latch_tolerance, "a value in [1e-6, 1] (rad or m)");
  if (!posFinite(options.lateral_slip_tolerance))
    return bad("lateral_slip_tolerance", options.lateral_slip_tolerance, "a finite value > 0 (m)");
  return validateBaseModelOptions(options.base, prefix + "base.");
}

/// @brief What validatePlan() found.
struct ValidationReport {
  bool valid = false;  ///< every check holds
  std::string reason;  ///< the failed checks, one per line (empty when valid)
  /// Worst violation per ConstraintType (indexed by static_cast<int>(type)): excess over the limit for limits,
  /// error beyond nothing for closed chains (the raw largest error), excess over the tolerance for goals,
  /// penetration depth for collisions (0 when collision-free).
  std::array<double, kNumConstraintTypes> worst{};
  double min_distance = std::numeric_limits<double>::infinity();  ///< distance of the first colliding pair (m)
  int collision_step = -1;          ///< segment of the first collision (-1: none)
  double collision_fraction = 0.0;  ///< its interpolation fraction
  std::string collision_pair;       ///< the colliding pair "a - b"
  int checked_states = 0;           ///< states at which something was evaluated (TrajectoryCheck::states_checked)
  /// DifferentialDrive base: the largest lateral slip \f$|s_t|\f$ of a step (m; 0 otherwise; also in `worst`).
  double max_lateral_slip = 0.0;
  /// DifferentialDrive base: the largest distance between a step's arc (what the base drives) and the straight
  /// segment of the joint-space interpolation the collision check samples (m): \f$\tfrac12 |v_t| \tan(|\Delta\theta_t| / 4)\f$,
  /// the arc's sagitta; the collision check's clearance covers it while it stays below \f$d_{safe}\f$.
  double max_arc_deviation = 0.0;
  /// Set by validatePlan() once every check has run to its end (not cut by its deadline): the report is then its
  /// full verdict on the trajectory with `options`, and a caller holding the same problem, trajectory and options
  /// may reuse it instead of checking again (validateSequence() does, for each stage's own validation).
  bool complete = false;
  ValidationOptions options;  ///< the tolerances validatePlan() checked with
};

/// @brief Whether two sets of validation tolerances are equal field by field (base model included), so that
/// validatePlan() gives the same verdict with either.
/// @param a one set.
/// @param b the other.
/// @return true if every field is equal (a NaN field is unequal to everything).
inline bool sameValidationOptions(const ValidationOptions& a, const ValidationOptions& b) {
  // a field added to ValidationOptions or BaseModelOptions must be compared here: the size check reminds
  static_assert(sizeof(ValidationOptions) == 10 * sizeof(double) + sizeof(BaseModelOptions) &&
                    sizeof(BaseModelOptions) == 6 * sizeof(double),
                "sameValidationOptions: compare the new field of ValidationOptions / BaseModelOptions");
  auto base = [](const BaseModelOptions& o) {
    return std::make_tuple(o.model, o.max_forward_step, o.max_backward_step, o.max_yaw_step, o.min_turning_radius,
                           o.penalty);
  };
  auto fields = [](const ValidationOptions& o) {
    return std::make_tuple(o.collision_step, o.penetration_tolerance, o.limit_tolerance, o.velocity_limit,
                           o.acceleration_limit, o.motion_tolerance, o.closed_chain_tolerance, o.goal_tolerance_slack,
                           o.latch_tolerance, o.lateral_slip_tolerance);
  };
  return fields(a) == fields(b) && base(a.base) == base(b.base);
}

namespace detail {

/// worst[t] = max(worst[t], e), keeping a NaN (std::max drops it: NaN > x is false): NaN is the worst value.
inline void worsenViolation(ValidationReport& rep, ConstraintType t, double e) {
  double& w = rep.worst[static_cast<int>(t)];
  if (!(e <= w)) w = e;
}

/// Whether the worst violation of type t is above `limit` (a NaN is).
inline bool violationExceeds(const ValidationReport& rep, ConstraintType t, double limit) {
  return !(rep.worst[static_cast<int>(t)] <= limit);
}

/// Joint limits, Eq. (4), at every waypoint.
inline void validateJointLimits(const Model& m, const Eigen::MatrixXd& trajectory, const ValidationOptions& options,
                                ValidationReport& rep, std::ostringstream& why) {
  const int T = static_cast<int>(trajectory.rows()), n = m.nq();
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < n; ++j) {
      worsenViolation(rep, ConstraintType::JointLimit,
                      std::max(m.lowerLimits()[j] - trajectory(t, j), trajectory(t, j) - m.upperLimits()[j]));
    }
  if (violationExceeds(rep, ConstraintType::JointLimit, options.limit_tolerance))
    why << "joint limits exceeded by " << rep.worst[static_cast<int>(ConstraintType::JointLimit)] << "\n";
}

/// Per-step velocity and acceleration limits, Eq. (5).
inline void validateMotionLimits(const Eigen::MatrixXd& trajectory, const ValidationOptions& options,
                                 ValidationReport& rep, std::ostringstream& why) {
  const int T = static_cast<int>(trajectory.rows()), n = static_cast<int>(trajectory.cols());
  for (int t = 0; t + 1 < T; ++t)
    for (int j = 0; j < n; ++j) {
      const double v = std::abs(trajectory(t + 1, j) - trajectory(t, j)) - options.velocity_limit;
      worsenViolation(rep, ConstraintType::Velocity, v);
      if (t >= 1) {
        const double a = std::abs(trajectory(t - 1, j) - 2 * trajectory(t, j) + trajectory(t + 1, j)) -
                         options.acceleration_limit;
        worsenViolation(rep, ConstraintType::Acceleration, a);
      }
    }
  if (violationExceeds(rep, ConstraintType::Velocity, options.motion_tolerance))
    why << "velocity limit exceeded by " << rep.worst[static_cast<int>(ConstraintType::Velocity)] << "\n";
  if (violationExceeds(rep, ConstraintType::Acceleration, options.motion_tolerance))
    why << "acceleration limit exceeded by " << rep.worst[static_cast<int>(ConstraintType::Acceleration)] << "\n";
}

/// Closed chains, Eq. (2), at every waypoint (largest pose-error component, m or rad).
inline void validateClosedChains(const PlanningProblem& problem, const Eigen::MatrixXd& trajectory,
                                 const ValidationOptions& options, Data& data, ValidationReport& rep,
                                 std::ostringstream& why) {
  const Model& m = problem.model;
  const int T = static_cast<int>(trajectory.rows());
  for (const ClosedChainSpec& c : problem.closed_chains) {
    const int l = m.linkIndex(c.link);
    for (int t = 0; t < T; ++t) {
      forwardKinematics(m, data, trajectory.row(t).transpose());
      const double e = poseError<double>(c.pose, data.link_poses[l]).cwiseAbs().maxCoeff<Eigen::PropagateNaN>();
      worsenViolation(rep, ConstraintType::ClosedChain, e);
    }
  }
  if (violationExceeds(rep, ConstraintType::ClosedChain, options.closed_chain_tolerance))
    why << "closed-chain error " << rep.worst[static_cast<int>(ConstraintType::ClosedChain)] << " above "
        << options.closed_chain_tolerance << "\n";
}

/// Joint and pose goals, Eq. (3), at the last waypoint.
inline void validateGoals(const PlanningProblem& problem, const Eigen::MatrixXd& trajectory,
                          const ValidationOptions& options, Data& data, ValidationReport& rep,
                          std::ostringstream& why) {
  const Model& m = problem.model;
  const int T = static_cast<int>(trajectory.rows());
  for (const JointGoalSpec& g : problem.joint_goals) {
    const double e = std::abs(trajectory(T - 1, m.qIndex(g.joint)) - g.value) - g.tolerance;
    worsenViolation(rep, ConstraintType::JointGoal, e);
    if (!(e <= options.goal_tolerance_slack))
      why << "joint goal '" << g.joint << "' missed: " << trajectory(T - 1, m.qIndex(g.joint)) << " vs " << g.value
          << " +- " << g.tolerance << "\n";
  }
  for (const PoseGoalSpec& g : problem.pose_goals) {
    forwardKinematics(m, data, trajectory.row(T - 1).transpose());
    const Vector6<double> e = poseError<double>(g.pose, data.link_poses[m.linkIndex(g.link)]);
    const double err = (g.weights.cwiseProduct(e)).cwiseAbs().maxCoeff<Eigen::PropagateNaN>() - g.tolerance;
    worsenViolation(rep, ConstraintType::PoseGoal, err);
    if (!(err <= 0)) why << "pose goal '" << g.link << "' missed by " << err << "\n";
  }
}

/// Joint latches (latch.hpp): the value g at every waypoint and at substeps of each straight segment, so dense that
/// neither latch joint moves more than `latch_tolerance` between samples; the worst sample is reported.
inline void validateLatches(const PlanningProblem& problem, const Eigen::MatrixXd& trajectory,
                            const ValidationOptions& options, ValidationReport& rep, std::ostringstream& why) {
  const Model& m = problem.model;
  const int T = static_cast<int>(trajectory.rows());
  for (const JointLatch& l : problem.latches) {
    const int hi = m.qIndex(l.latched_joint), ki = m.qIndex(l.key_joint);
    auto at_state = [&](int t, double f, int j) {  // joint j at fraction f of segment t (f = 0: waypoint t)
      return f > 0.0 ? (1 - f) * trajectory(t, j) + f * trajectory(t + 1, j) : trajectory(t, j);
    };
    double worst_g = -std::numeric_limits<double>::infinity(), worst_f = 0.0;
    int worst_t = 0;
    for (int t = 0; t < T; ++t) {
      int subs = 1;
      if (t + 1 < T) {
        const double move = std::max(std::abs(trajectory(t + 1, hi) - trajectory(t, hi)),
                                     std::abs(trajectory(t + 1, ki) - trajectory(t, ki)));
        const double c = std::ceil(move / options.latch_tolerance);
        subs = c >= 1.0 ? static_cast<int>(std::min(c, 1e5)) : 1;  // a NaN motion: the waypoint only
      }
      for (int s = 0; s < subs; ++s) {
        const double f = static_cast<double>(s) / subs;
        const double g = latchBranches(l, at_state(t, f, hi), at_state(t, f, ki)).value();
        if (!(g <= worst_g)) worst_g = g, worst_t = t, worst_f = f;  // a NaN is the worst
      }
    }
    worsenViolation(rep, ConstraintType::Latch, worst_g);
    if (!(worst_g <= options.latch_tolerance))
      why << "latch '" << l.name << "' violated by " << worst_g << " (tolerance " << options.latch_tolerance
          << ") at waypoint " << worst_t << " + " << worst_f << " toward the next: '" << l.latched_joint
          << "' = " << at_state(worst_t, worst_f, hi) << " is more than its play " << l.play
          << " from its closed value " << l.closed_value << " while '" << l.key_joint << "' = "
          << at_state(worst_t, worst_f, ki) << " is not past its unlatch value " << l.unlatch_angle << "\n";
  }
}

/// The base of a DifferentialDrive problem (base_model.hpp): the lateral slip of every step (exact for the step's
/// arc, see the file's comment: one value per step bounds the whole step) within `lateral_slip_tolerance`, and
/// the forward / backward, yaw-rate and turning-radius limits of `options.base` within `motion_tolerance`.
inline void validateBaseModel(const PlanningProblem& problem, const Eigen::MatrixXd& trajectory,
                              const ValidationOptions& options, ValidationReport& rep, std::ostringstream& why) {
  if (options.base.model != BaseModel::DifferentialDrive) return;
  const Model& m = problem.model;
  for (std::size_t b = 0; b < 3; ++b)
    if (problem.base_joints.size() != 3 || !m.hasJoint(problem.base_joints[b]) ||
        m.jointQIndex(m.jointIndex(problem.base_joints[b])) < 0) {
      why << "base: a DifferentialDrive base needs the three planar base joints of problem.base_joints in the chain '"
          << m.name() << "'\n";
      return;
    }
  const int ix = m.qIndex(problem.base_joints[0]), iy = m.qIndex(problem.base_joints[1]),
            iyaw = m.qIndex(problem.base_joints[2]);
  const BaseModelOptions& o = options.base;
  int worst_t = -1;
  double worst_motion = 0.0;
  for (int t = 0; t + 1 < trajectory.rows(); ++t) {
    const BaseStep b = baseStep({trajectory(t, ix), trajectory(t, iy), trajectory(t, iyaw)},
                                {trajectory(t + 1, ix), trajectory(t + 1, iy), trajectory(t + 1, iyaw)});
    if (!(std::abs(b.slip) <= rep.max_lateral_slip)) rep.max_lateral_slip = std::abs(b.slip), worst_t = t;
    rep.max_arc_deviation = std::max(rep.max_arc_deviation, 0.5 * std::abs(b.forward) * std::tan(std::abs(b.yaw) / 4));
    double e = std::max({b.forward - o.max_forward_step, -b.forward - o.max_backward_step,
                         std::abs(b.yaw) - o.max_yaw_step});
    if (o.min_turning_radius > 0.0) e = std::max(e, o.min_turning_radius * std::abs(b.yaw) - std::abs(b.forward));
    if (!(e <= worst_motion)) worst_motion = e;
  }
  worsenViolation(rep, ConstraintType::LateralSlip, rep.max_lateral_slip);
  worsenViolation(rep, ConstraintType::BaseMotion, worst_motion);
  if (!(rep.max_lateral_slip <= options.lateral_slip_tolerance))
    why << "lateral slip " << rep.max_lateral_slip << " m of the differential-drive base at step " << worst_t
        << " -> " << worst_t + 1 << " above " << options.lateral_slip_tolerance << "\n";
  if (violationExceeds(rep, ConstraintType::BaseMotion, options.motion_tolerance))
    why << "differential-drive base limits (forward / backward step, yaw step, turning radius) exceeded by "
        << worst_motion << "\n";
}

/// Collisions, Eqs. (6), (7): the collision module's validator, as dense as every geometry point moving
/// <= `collision_step` (m) between checked states; stops at `deadline`. Returns false if the deadline cut it short.
inline bool validateCollisions(const Model& m, Data& data, CollisionScene& scene, const Eigen::MatrixXd& trajectory,
                               const ValidationOptions& options, std::chrono::steady_clock::time_point deadline,
                               int threads, ValidationReport& rep, std::ostringstream& why) {
  const TrajectoryCheck tc = validateTrajectory(m, data, scene, trajectory, options.collision_step,
                                                options.penetration_tolerance, deadline, threads);
  rep.checked_states = tc.states_checked;
  if (!tc.collision_free) {
    rep.collision_step = tc.step;
    rep.collision_fraction = tc.fraction;
    if (tc.contact) {
      rep.collision_pair = tc.contact->name_a + " - " + tc.contact->name_b;
      rep.min_distance = tc.contact->distance;
      rep.worst[static_cast<int>(ConstraintType::Collision)] = -tc.contact->distance;
    }
    why << tc.reason << "\n";
  }
  return !tc.timed_out;
}

}  // namespace detail

/// @brief Check a trajectory against every constraint of the problem, independently of the optimizer.
///
/// Collision: the collision module's validateTrajectory(): the result of checking every segment so that no geometry
/// point moves more than `collision_step` between checked states (allowed-collision matrix applied), obtained by
/// conservative advancement (only the states and pairs that distance bounds cannot prove free are evaluated). Closed chains are checked
/// at the waypoints. Latches (latch.hpp): the value g is checked at every waypoint and at substeps of the straight
/// joint-space motion between them, so dense that neither latch joint moves more than `latch_tolerance` between
/// two samples; the first violation is reported by the latch's name, with the state and both joint values.
/// A DifferentialDrive base (`options.base`): the lateral slip of every step (base_model.hpp) within
/// `lateral_slip_tolerance` and its motion limits. Success means all checks hold.
/// @param problem the problem (model, goals, closed chains).
/// @param trajectory T x n trajectory.
/// @param scene the problem's collision scene (updated in place).
/// A NaN error counts as a violation (NaN is the worst value of its type).
/// @param options tolerances.
/// @param deadline the collision check stops once the steady clock passes it (the report is then invalid, its
///   reason says so).
/// @param threads threads of the collision check (validateTrajectory(), >= 1; more than one shares its segments
///   among them, each over its own copy of the scene): the verdict and the reason are the same for every count, only
///   ValidationReport::checked_states differs.
/// @return the report.
/// @throws vkc::InvalidArgument for a trajectory of the wrong size or threads < 1.
inline ValidationReport validatePlan(
    const PlanningProblem& problem, const Eigen::MatrixXd& trajectory, CollisionScene& scene,
    const ValidationOptions& options = {},
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(), int threads = 1) {
  const Model& m = problem.model;
  check(trajectory.cols() == m.nq() && trajectory.rows() >= 1, "validatePlan: trajectory is ",
        trajectory.rows(), " x ", trajectory.cols(), ", expected T x ", m.nq());
  check(threads >= 1, "validatePlan: threads must be >= 1, got ", threads);
  ValidationReport rep;
  std::ostringstream why;
  detail::validateJointLimits(m, trajectory, options, rep, why);
  detail::validateMotionLimits(trajectory, options, rep, why);
  Data data(m);
  detail::validateClosedChains(problem, trajectory, options, data, rep, why);
  detail::validateGoals(problem, trajectory, options, data, rep, why);
  detail::validateLatches(problem, trajectory, options, rep, why);
  detail::validateBaseModel(problem, trajectory, options, rep, why);
  const bool finished = detail::validateCollisions(m, data, scene, trajectory, options, deadline, threads, rep, why);
  rep.reason = why.str();
  rep.valid = rep.reason.empty();
  rep.complete = finished;
  rep.options = options;
  return rep;
}

}  // namespace vkc
