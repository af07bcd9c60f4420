/// @file
/// @brief The planning problem on a VKC: the chain as a model whose q is the chain q, the start, the goals, the
/// closed-chain links and the static obstacles; built by hand or from a graph::VkcState.
#pragma once

#include <Eigen/Geometry>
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
  std::vector<JointRole> roles;                 ///< role of every q entry (empty: derived from base_joints)
  std::vector<std::string> base_joints = {"base_x", "base_y", "base_yaw"};  ///< virtual base joint names
  // Mapping back to the scene (filled by problemFromVkcState()):
  Chain chain;                                  ///< the graph chain (empty if built by hand)
  std::vector<std::string> model_joint_names;   ///< names of the full scene model's q (empty if built by hand)
};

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
/// @param state the scene after attach() (e.g. the robot holding the door handle).
/// @param tip_link the chain's tip (for an Anchored object: its old root, e.g. the door frame).
/// @return the problem, start = the scene's chain configuration.
/// @throws vkc::InvalidArgument for an unknown tip link.
inline PlanningProblem problemFromVkcState(const VkcState& state, const std::string& tip_link) {
  PlanningProblem p;
  p.chain = extractChain(state, tip_link);
  p.model = freezeJoints(state.model, state.q, p.chain.joints);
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
