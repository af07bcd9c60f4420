/// @file
/// @brief Joint latches: a coupling between two joints of one object, such as a door whose hinge cannot open
/// until its lever is turned ("rotating the doorknob and pushing to open a door (two revolute joints)", Sec. IV-C
/// of the paper).
///
/// A latch is a property of the object model (declared with its catalogue entry, ObjectInfo::latches, and in the
/// comment of its URDF). Its condition is a disjunction over the two joint values \f$h\f$ (the latched joint)
/// and \f$k\f$ (the key joint):
/// \f[ |h - h_{closed}| \le \text{play} \quad\lor\quad s\,(k - k_{unlatch}) \ge 0, \f]
/// with \f$s = \pm 1\f$ the direction in which the key releases. It is written as ONE inequality
/// \f[ g(h, k) = \min\big(a(h),\, b(k)\big) \le 0,\qquad a = |h - h_{closed}| - \text{play},\quad
///     b = s\,(k_{unlatch} - k), \f]
/// (both branches in the joint's own unit, rad for the door), which the trajectory optimizer treats like the
/// other inequality rows (trajectory_terms.hpp: LatchTerm) and validatePlan() checks densely.
///
/// This header is plain data and scalar math (no kinematics), so that object descriptions can declare latches.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief A latch between two joints of one object: the latched joint may leave its closed value by more than
/// `play` only while the key joint is past `unlatch_angle` in `direction`.
///
/// The door of Sec. IV-C: latched joint `door_hinge` (closed at 0), key joint `door_handle_joint`, released once
/// the lever is pressed down past 0.5 rad, play 0.01 rad (the door rattles in its strike). Change `play` for a
/// looser or tighter strike, `unlatch_angle` for a lever with a longer or shorter throw.
struct JointLatch {
  std::string name;              ///< name in reports and messages, e.g. "door_latch"
  std::string latched_joint;     ///< the joint the latch holds (the door hinge)
  std::string key_joint;         ///< the joint that releases it (the lever)
  double closed_value = 0.0;     ///< the latched joint's closed value \f$h_{closed}\f$ (rad or m)
  double play = 0.01;            ///< how far the latched joint may leave `closed_value` while latched (>= 0)
  double unlatch_angle = 0.5;    ///< key value \f$k_{unlatch}\f$ past which the latch is open (rad or m)
  int direction = +1;            ///< +1: open when key >= unlatch_angle; -1: open when key <= unlatch_angle
};

/// @brief The two branches of a latch's condition at one configuration.
struct LatchBranches {
  double latched = 0.0;  ///< \f$a = |h - h_{closed}| - \text{play}\f$: <= 0 while the latched joint is closed
  double key = 0.0;      ///< \f$b = s\,(k_{unlatch} - k)\f$: <= 0 once the key is past its unlatch value
  /// @brief The latch value \f$g = \min(a, b)\f$ (<= 0: the latch condition holds).
  /// @return g.
  double value() const { return std::min(latched, key); }
};

/// @brief The branches of a latch at joint values h (latched joint) and k (key joint).
/// @param latch the latch.
/// @param h the latched joint's value.
/// @param k the key joint's value.
/// @return a and b; their minimum is the constraint value g of the file comment.
inline LatchBranches latchBranches(const JointLatch& latch, double h, double k) {
  return {std::abs(h - latch.closed_value) - latch.play, latch.direction * (latch.unlatch_angle - k)};
}

/// @brief Check a latch against the model whose joints it names.
///
/// Rules: `latched_joint` and `key_joint` name two different movable joints of `model`; `closed_value`,
/// `play` and `unlatch_angle` are finite; `play` >= 0; `direction` is +1 or -1; `closed_value` lies within the
/// latched joint's limits and `unlatch_angle` within the key joint's (else the latch could never open).
/// @param latch the latch.
/// @param model the model (an object's own model, a scene model or a chain).
/// @param item how the caller names the latch in messages, e.g. "latches[0]".
/// @return empty when valid, else `<item>.<field>: <what is wrong>` naming the latch and the joint.
inline std::string validateJointLatch(const JointLatch& latch, const Model& model, const std::string& item) {
  using detail::cat;
  const std::string who = cat(" (latch '", latch.name, "' of model '", model.name(), "')");
  auto movable = [&](const std::string& j) { return model.hasJoint(j) && model.jointQIndex(model.jointIndex(j)) >= 0; };
  if (!movable(latch.latched_joint))
    return cat(item, ".latched_joint: '", latch.latched_joint, "' is not a movable joint", who);
  if (!movable(latch.key_joint)) return cat(item, ".key_joint: '", latch.key_joint, "' is not a movable joint", who);
  if (latch.key_joint == latch.latched_joint)
    return cat(item, ".key_joint: '", latch.key_joint, "' is also the latched joint; expected two joints", who);
  if (!std::isfinite(latch.closed_value))
    return cat(item, ".closed_value: expected a finite value, got ", latch.closed_value, who);
  if (!(latch.play >= 0.0 && std::isfinite(latch.play)))
    return cat(item, ".play: expected a finite value >= 0, got ", latch.play, who);
  if (!std::isfinite(latch.unlatch_angle))
    return cat(item, ".unlatch_angle: expected a finite value, got ", latch.unlatch_angle, who);
  if (latch.direction != 1 && latch.direction != -1)
    return cat(item, ".direction: expected +1 or -1, got ", latch.direction, who);
  const int hi = model.qIndex(latch.latched_joint), ki = model.qIndex(latch.key_joint);
  if (latch.closed_value < model.lowerLimits()[hi] - 1e-9 || latch.closed_value > model.upperLimits()[hi] + 1e-9)
    return cat(item, ".closed_value: ", latch.closed_value, " is outside the limits [", model.lowerLimits()[hi], ", ",
               model.upperLimits()[hi], "] of '", latch.latched_joint, "'", who);
  if (latch.unlatch_angle < model.lowerLimits()[ki] - 1e-9 || latch.unlatch_angle > model.upperLimits()[ki] + 1e-9)
    return cat(item, ".unlatch_angle: ", latch.unlatch_angle, " is outside the limits [", model.lowerLimits()[ki],
               ", ", model.upperLimits()[ki], "] of '", latch.key_joint, "' (the latch could never open)", who);
  return {};
}

/// @brief The same latch in a combined model's joint names (addObject() prefixes an object's joint names).
/// @param latch the latch in the object's own joint names.
/// @param prefix the object's name prefix (VkcObject::prefix; "" keeps the names).
/// @return the renamed latch.
inline JointLatch prefixedLatch(JointLatch latch, const std::string& prefix) {
  latch.latched_joint = prefix + latch.latched_joint;
  latch.key_joint = prefix + latch.key_joint;
  return latch;
}

/// @brief The swept latch value of the straight joint-space segment from (h0, k0) to (h1, k1):
/// \f$\min(\max(a_0, a_1), \max(b_0, b_1))\f$ (<= 0: both ends latched-closed or both ends released, so the
/// whole segment satisfies the latch; see LatchTerm).
/// @param latch the latch.
/// @param h0 latched joint at the segment's start.
/// @param k0 key joint at the segment's start.
/// @param h1 latched joint at its end.
/// @param k1 key joint at its end.
/// @return the value.
inline double latchSegmentValue(const JointLatch& latch, double h0, double k0, double h1, double k1) {
  const LatchBranches b0 = latchBranches(latch, h0, k0), b1 = latchBranches(latch, h1, k1);
  return std::min(std::max(b0.latched, b1.latched), std::max(b0.key, b1.key));
}

/// @brief Reschedule an initial trajectory so that it turns the key before the latched joint moves.
///
/// If every segment of `trajectory` already satisfies the swept latch (latchSegmentValue() <= 0), nothing
/// changes. Otherwise the key joint goes linearly from its start value to `key_target` over the first m
/// waypoints (m = ceil(|key_target - k_1| / key_step), at least 1, at most T - 2) and stays there, while the
/// latched joint stays at its start value through waypoint m (0-based) and then follows its original profile compressed
/// into the remaining waypoints. Other joints are not touched (the planner then moves the initialization onto the
/// closed chain of Eq. (2) with both latch joints held).
/// @param latch the latch (its joints are columns of `model`).
/// @param model the chain.
/// @param trajectory T x n initial trajectory, changed in place (row 0, the start, never changes).
/// @param key_target where the key is turned to (past the unlatch value; clamped to the key joint's limits).
/// @param key_step largest key change per waypoint in the schedule (> 0).
/// @return whether the trajectory was changed.
/// @throws vkc::InvalidArgument for a bad latch, a trajectory with the wrong number of columns or key_step <= 0.
inline bool scheduleLatchInitialization(const JointLatch& latch, const Model& model, Eigen::MatrixXd& trajectory,
                                        double key_target, double key_step) {
  if (std::string e = validateJointLatch(latch, model, "latch"); !e.empty())
    throw InvalidArgument("scheduleLatchInitialization: " + e);
  check(trajectory.cols() == model.nq(), "scheduleLatchInitialization: trajectory has ", trajectory.cols(),
        " columns, expected the chain's nq = ", model.nq());
  check(key_step > 0.0 && std::isfinite(key_step), "scheduleLatchInitialization: key_step must be finite and > 0, got ",
        key_step);
  const int T = static_cast<int>(trajectory.rows());
  const int hi = model.qIndex(latch.latched_joint), ki = model.qIndex(latch.key_joint);
  bool ok = true;
  for (int t = 0; t + 1 < T && ok; ++t)
    ok = latchSegmentValue(latch, trajectory(t, hi), trajectory(t, ki), trajectory(t + 1, hi),
                           trajectory(t + 1, ki)) <= 0.0;
  if (ok || T < 3) return false;
  const double kt = std::clamp(key_target, model.lowerLimits()[ki], model.upperLimits()[ki]);
  const double k0 = trajectory(0, ki);
  const int m = std::clamp(static_cast<int>(std::ceil(std::abs(kt - k0) / key_step)), 1, T - 2);
  const Eigen::VectorXd h = trajectory.col(hi);
  for (int t = 1; t < T; ++t) {
    trajectory(t, ki) = t <= m ? k0 + (kt - k0) * t / m : kt;
    if (t <= m) {
      trajectory(t, hi) = h[0];
    } else {  // the original profile at the fractional index s
      const double s = static_cast<double>(t - m) / (T - 1 - m) * (T - 1);
      const int i = std::min(static_cast<int>(s), T - 2);
      trajectory(t, hi) = h[i] + (s - i) * (h[i + 1] - h[i]);
    }
  }
  return true;
}

}  // namespace vkc
