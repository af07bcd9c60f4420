/// @file
/// @brief The planning problem on a VKC: the chain as a model whose q is the chain q, the start, the goals, the
/// closed-chain links and the static obstacles; built by hand or from a graph::VkcState.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "vkc/collision/collision_scene.hpp"
#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/graph/chain.hpp"
#include "vkc/graph/vkc_state.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/model/model.hpp"
#include "vkc/planning/latch.hpp"

namespace vkc {

/// @brief A joint-space goal of Eq. (3): a chain joint at a value (within a tolerance) at the last waypoint.
struct JointGoalSpec {
  std::string joint;        ///< the joint's name (must be a chain joint)
  double value = 0.0;       ///< goal value g (rad or m)
  double tolerance = 0.05;  ///< \f$|q_{T} - g| \le\f$ tolerance (the authors' 0.05)
};

/// @brief A Cartesian goal of Eq. (3): the pose of a link at the last waypoint, per-component weights.
struct PoseGoalSpec {
  std::string link;                                          ///< the goal link (e.g. the end effector)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();    ///< goal world pose
  Vector6<double> weights = Vector6<double>::Ones();         ///< [x, y, z, rx, ry, rz]; 0 frees a component
  double tolerance = 1e-2;                                   ///< largest weighted error component at success
};

/// @brief A link whose world pose is fixed over the whole trajectory: the closed chain of Eq. (2).
struct ClosedChainSpec {
  std::string link;                                        ///< the object's old root (door frame, cabinet)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< the world pose it keeps
};

/// @brief Everything the planner needs: chain model, start, goals, closed chains, obstacles, allowed pairs.
///
/// `model` is the chain as a model whose q IS the chain q (every movable joint is a planning variable; joints
/// off the chain have been frozen into fixed joints: see freezePassiveJoints()). Links off the chain keep
/// their geometry and move with their parents.
struct PlanningProblem {
  Model model;                                  ///< the chain (all joints active)
  Eigen::VectorXd start;                        ///< start configuration \f$q_1\f$ (size model.nq())
  std::vector<JointGoalSpec> joint_goals;       ///< joint goals (Eq. (3))
  std::vector<PoseGoalSpec> pose_goals;         ///< Cartesian goals (Eq. (3))
  std::vector<ClosedChainSpec> closed_chains;   ///< closed-chain links (Eq. (2))
  std::vector<StaticObstacle> obstacles;        ///< static obstacles (Eq. (6))
  std::vector<std::pair<std::string, std::string>> allowed_pairs;  ///< link/obstacle name pairs never checked
  /// Joint latches between two chain joints (latch.hpp), e.g. the door's hinge held until its lever is turned;
  /// problemFromVkcState() keeps the scene latches whose two joints are both on the chain.
  std::vector<JointLatch> latches;
  std::vector<JointRole> roles;                 ///< role of every q entry (empty: derived from base_joints)
  std::vector<std::string> base_joints = {"base_x", "base_y", "base_yaw"};  ///< virtual base joint names
  // Mapping back to the scene (filled by problemFromVkcState()):
  Chain chain;                                  ///< the graph chain (empty if built by hand)
  std::vector<std::string> model_joint_names;   ///< names of the full scene model's q (empty if built by hand)
};

namespace detail {

// "" if T is a finite rigid transform (rotation orthonormal with det +1 within 1e-6), else what is wrong.
inline std::string rigidTransformError(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return "expected finite values, got NaN or infinity";
  const Eigen::Matrix3d R = T.linear();
  const double e = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(e <= 1e-6)) return cat("expected an orthonormal rotation, got |R'R - I| = ", e, " (> 1e-6)");
  if (!(R.determinant() > 0)) return "expected a rotation, got a reflection (det R < 0)";
  return {};
}

}  // namespace detail

/// @brief Check a planning problem before planning: sizes, finiteness, names and goal semantics.
///
/// Rules: the model has at least one movable joint (nq >= 1: the trajectory has variables); `start` has size nq
/// and finite entries; there is at least one goal. Joint goals (Eq. (3)): a movable joint of the model, a finite
/// value and a finite tolerance >= 0; two goals on the same joint must overlap (|g_1 - g_2| <= tol_1 + tol_2),
/// else they conflict. Pose goals (Eq. (3)): a link of the model, a finite pose whose rotation is orthonormal
/// within 1e-6 with determinant +1, weights finite and >= 0, not all zero, a tolerance finite and > 0 (0 cannot
/// be met by an iterative solve). Closed chains (Eq. (2)): a link of the model and a pose like a pose goal's.
/// Obstacles (Eq. (6)): a pose like a pose goal's. `roles`: empty or one per q entry. Latches: as
/// validateJointLatch() with the chain as the model (`latches[i].key_joint`, ...).
/// Limits, the closed chain and collisions at the start are not checked here (plan() gives them their own
/// statuses).
/// @param problem the problem.
/// @return empty when valid, else `<item>: <what is wrong>` with the item named as in the struct (e.g.
///   `pose_goals[0].weights`), and the joint or link.
inline std::string validatePlanningProblem(const PlanningProblem& problem) {
  using detail::cat;
  const Model& m = problem.model;
  const int n = m.nq();
  if (n < 1) return cat("model: '", m.name(), "' has no movable joint (nq = 0); expected at least one to plan for");
  if (problem.start.size() != n)
    return cat("start: has size ", problem.start.size(), ", expected the chain's nq = ", n);
  if (!problem.start.allFinite()) return "start: expected finite values, got NaN or infinity";
  if (problem.joint_goals.empty() && problem.pose_goals.empty())
    return "joint_goals, pose_goals: the problem has no goal (expected a joint or a pose goal)";
  if (!problem.roles.empty() && static_cast<int>(problem.roles.size()) != n)
    return cat("roles: has ", problem.roles.size(), " entries, expected none or nq = ", n);
  for (std::size_t i = 0; i < problem.joint_goals.size(); ++i) {
    const JointGoalSpec& g = problem.joint_goals[i];
    const std::string item = cat("joint_goals[", i, "]");
    if (!m.hasJoint(g.joint) || m.jointQIndex(m.jointIndex(g.joint)) < 0)
      return cat(item, ".joint: '", g.joint, "' is not a movable joint of the chain '", m.name(), "'");
    if (!std::isfinite(g.value)) return cat(item, ".value: expected a finite value, got ", g.value, " (joint '", g.joint, "')");
    if (!(g.tolerance >= 0.0 && std::isfinite(g.tolerance)))
      return cat(item, ".tolerance: expected a finite value >= 0, got ", g.tolerance, " (joint '", g.joint, "')");
    for (std::size_t k = 0; k < i; ++k) {
      const JointGoalSpec& h = problem.joint_goals[k];
      if (h.joint == g.joint && !(std::abs(h.value - g.value) <= h.tolerance + g.tolerance))
        return cat(item, ": conflicting goals for joint '", g.joint, "': ", g.value, " +- ", g.tolerance,
                   " here and ", h.value, " +- ", h.tolerance, " in joint_goals[", k, "] (no value meets both)");
    }
  }
  for (std::size_t i = 0; i < problem.pose_goals.size(); ++i) {
    const PoseGoalSpec& g = problem.pose_goals[i];
    const std::string item = cat("pose_goals[", i, "]");
    if (!m.hasLink(g.link)) return cat(item, ".link: '", g.link, "' is not in the chain");
    if (std::string e = detail::rigidTransformError(g.pose); !e.empty())
      return cat(item, ".pose: ", e, " (link '", g.link, "')");
    if (!g.weights.allFinite() || (g.weights.array() < 0.0).any() || !(g.weights.maxCoeff() > 0.0))
      return cat(item, ".weights: expected finite values >= 0, not all zero, got [", g.weights.transpose(),
                 "] (link '", g.link, "')");
    if (!(g.tolerance > 0.0 && std::isfinite(g.tolerance)))
      return cat(item, ".tolerance: expected a finite value > 0, got ", g.tolerance, " (link '", g.link, "')");
  }
  for (std::size_t i = 0; i < problem.closed_chains.size(); ++i) {
    const ClosedChainSpec& c = problem.closed_chains[i];
    const std::string item = cat("closed_chains[", i, "]");
    if (!m.hasLink(c.link)) return cat(item, ".link: '", c.link, "' is not in the chain");
    if (std::string e = detail::rigidTransformError(c.pose); !e.empty())
      return cat(item, ".pose: ", e, " (link '", c.link, "')");
  }
  for (std::size_t i = 0; i < problem.obstacles.size(); ++i)
    if (std::string e = detail::rigidTransformError(problem.obstacles[i].pose); !e.empty())
      return cat("obstacles[", i, "].pose: ", e, " (obstacle '", problem.obstacles[i].name, "')");
  for (std::size_t i = 0; i < problem.latches.size(); ++i)
    if (std::string e = validateJointLatch(problem.latches[i], m, cat("latches[", i, "]")); !e.empty()) return e;
  return {};
}

/// @brief A model with every movable joint outside `keep` frozen (turned fixed) at its value in `q_model`.
///
/// Joint j becomes fixed with origin \f$A\,\mathrm{Motion}(q_j)\,B\f$, so every link stays exactly where it was
/// at `q_model`; the remaining movable joints keep their names, limits and order.
/// @param model the full model.
/// @param q_model its configuration (holds the frozen values).
/// @param keep model joint indices that stay movable.
/// @return the reduced model (same links, same names).
inline Model freezeJoints(const Model& model, const Eigen::VectorXd& q_model, const std::vector<int>& keep) {
  model.checkConfiguration(q_model, "freezeJoints: q");
  std::vector<bool> kept(model.njoints(), false);
  for (int j : keep) {
    check(j >= 0 && j < model.njoints(), "freezeJoints: joint index ", j, " out of range");
    kept[j] = true;
  }
  std::vector<JointSpec> joints = model.joints();
  for (int j = 0; j < model.njoints(); ++j) {
    const int qi = model.jointQIndex(j);
    if (qi < 0 || kept[j]) continue;
    JointSpec& js = joints[j];
    js.origin = js.origin * jointMotion<double>(js.type, js.axis, q_model[qi]) * js.post;
    js.post = Eigen::Isometry3d::Identity();
    js.type = JointType::Fixed;
  }
  return Model(model.name(), model.links(), std::move(joints));
}

/// @brief The planning problem of a scene and chain: the chain's joints are the variables, every other joint is
/// frozen at the scene's configuration, and every closed chain of the chain's objects is held (Eq. (2)).
///
/// Goals are left empty (add them to the result). Roles come from the chain.
///
/// Latches (latch.hpp), given in the scene model's joint names: a latch whose two joints are both on the chain
/// goes into `latches` (the optimizer and the validation enforce it). A latch whose latched joint is on the chain
/// but whose key joint is frozen off it cannot be released in this problem: if the key is not past its unlatch
/// value and the latched joint starts within its play, the latched joint's limits become
/// [closed - play, closed + play] (intersected with its own), so no chain can push a latched door open. Latches
/// whose latched joint is frozen are dropped (they constrain nothing here).
/// @param state the scene after attach() (e.g. the robot holding the door handle).
/// @param tip_link the chain's tip (for an Anchored object: its old root, e.g. the door frame).
/// @param latches the scene's latches (e.g. TaskSetup::latches), in `state.model`'s joint names.
/// @return the problem, start = the scene's chain configuration.
/// @throws vkc::InvalidArgument for an unknown tip link, or for a latch that validateJointLatch() refuses
///   against the scene model (the message names `latches[i]`, the field and the joint).
inline PlanningProblem problemFromVkcState(const VkcState& state, const std::string& tip_link,
                                           const std::vector<JointLatch>& latches = {}) {
  PlanningProblem p;
  p.chain = extractChain(state, tip_link);
  p.model = freezeJoints(state.model, state.q, p.chain.joints);
  std::vector<JointSpec> limited;  // the chain's joints, if a frozen key locks a latched joint
  for (std::size_t i = 0; i < latches.size(); ++i) {
    const JointLatch& l = latches[i];
    if (std::string e = validateJointLatch(l, state.model, detail::cat("latches[", i, "]")); !e.empty())
      throw InvalidArgument("problemFromVkcState: " + e);
    auto movable = [&](const std::string& j) { return p.model.jointQIndex(p.model.jointIndex(j)) >= 0; };
    if (!movable(l.latched_joint)) continue;
    if (movable(l.key_joint)) {
      p.latches.push_back(l);
      continue;
    }
    const LatchBranches b = latchBranches(l, state.jointValue(l.latched_joint), state.jointValue(l.key_joint));
    if (b.key <= 0.0 || b.latched > 0.0) continue;  // released, or already open: nothing to lock
    if (limited.empty()) limited = p.model.joints();
    JointLimits& lim = limited[p.model.jointIndex(l.latched_joint)].limits;
    lim.lower = std::max(lim.lower, l.closed_value - l.play);
    lim.upper = std::min(lim.upper, l.closed_value + l.play);
  }
  if (!limited.empty()) p.model = Model(p.model.name(), p.model.links(), std::move(limited));
  p.start = p.chain.fromModelQ(state.q);
  p.roles = p.chain.roles;
  p.base_joints = state.base_joints;
  p.model_joint_names = state.model.qNames();
  for (const ClosedChainLink& c : p.chain.closed_chains) p.closed_chains.push_back({c.link, c.T_world_link});
  return p;
}

/// @brief The role of every q entry of a problem (the problem's `roles`, or Base for base_joints, else Arm).
/// @param problem the problem.
/// @return one role per chain joint.
inline std::vector<JointRole> jointRoles(const PlanningProblem& problem) {
  if (static_cast<int>(problem.roles.size()) == problem.model.nq()) return problem.roles;
  std::vector<JointRole> roles(problem.model.nq(), JointRole::Arm);
  for (const std::string& b : problem.base_joints)
    if (problem.model.hasJoint(b) && problem.model.jointQIndex(problem.model.jointIndex(b)) >= 0)
      roles[problem.model.qIndex(b)] = JointRole::Base;
  return roles;
}

/// @brief The collision scene of a problem: the chain's links, the obstacles, the allowed pairs.
/// @param problem the problem.
/// @return the scene (links at the identity until updated).
/// @throws vkc::InvalidArgument for an unknown name in an allowed pair or a bad obstacle.
inline CollisionScene makeCollisionScene(const PlanningProblem& problem) {
  CollisionScene scene(problem.model);
  for (const StaticObstacle& o : problem.obstacles) scene.addObstacle(o);
  for (const auto& pr : problem.allowed_pairs) scene.allowedCollisions().allow(pr.first, pr.second);
  return scene;
}

}  // namespace vkc
