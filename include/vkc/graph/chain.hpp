/// @file
/// @brief The serial chain from the world to a tip link: the joints a planner moves, and the map to the full q.
///
/// @note The serial VKC \f$\mathcal{C}^V_n\f$ of Sec. II/III of the paper, with the closed-chain links of Eq. (2).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/graph/vkc_state.hpp"
#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief What a chain joint belongs to.
enum class JointRole {
  Base,        ///< a virtual base joint (x, y, yaw)
  Arm,         ///< a joint of the robot itself (arm, torso, ...)
  Attachment,  ///< the virtual joint between an end effector and a grasped link
  Object,      ///< a joint of a manipulated object (e.g. the door hinge)
  Other        ///< unknown (chain extracted from a bare Model)
};

/// @brief Name of a joint role, for messages and pictures.
/// @param role the role.
/// @return "base", "arm", "attachment", "object" or "other".
inline const char* toString(JointRole role) {
  switch (role) {
    case JointRole::Base: return "base";
    case JointRole::Arm: return "arm";
    case JointRole::Attachment: return "attachment";
    case JointRole::Object: return "object";
    case JointRole::Other: return "other";
  }
  return "unknown";
}

/// @brief A link whose world pose must stay fixed: the old root of an attached Anchored object (Eq. (2)).
struct ClosedChainLink {
  std::string object;       ///< the object it belongs to
  std::string link;         ///< its combined link name
  int link_index = -1;      ///< its index in the combined model
  Eigen::Isometry3d T_world_link = Eigen::Isometry3d::Identity();  ///< the world pose it must keep
  bool on_chain = false;    ///< whether it lies on the chain's path (the usual case: it is the tip)
};

/// @brief The serial chain from the root (world) to a tip link of a model, and the map between the chain's q
///   and the full model's q.
///
/// The chain's q holds the movable joints on the path, root first. Joints off the path are passive: toModelQ()
/// fills them from `q_passive` (the full configuration the chain was extracted at), or from a given full q.
struct Chain {
  std::string tip_link;          ///< name of the tip link
  int tip_index = -1;            ///< index of the tip link in the model
  std::vector<int> links;        ///< link indices on the path, root first, tip last
  std::vector<int> path_joints;  ///< every joint on the path (fixed ones too), root first
  std::vector<int> joints;       ///< the chain's movable joints (model joint indices), root first
  std::vector<int> q_indices;    ///< model q index of each chain joint
  std::vector<std::string> joint_names;  ///< name of each chain joint
  std::vector<JointRole> roles;  ///< role of each chain joint
  Eigen::VectorXd lower;         ///< lower position limits of the chain joints
  Eigen::VectorXd upper;         ///< upper position limits of the chain joints
  Eigen::VectorXd velocity;      ///< velocity limits of the chain joints
  Eigen::VectorXd q_passive;     ///< full model configuration the passive joints are held at
  std::vector<ClosedChainLink> closed_chains;  ///< links whose world pose must stay fixed (Eq. (2))

  /// @brief Number of chain joints.
  /// @return the size of the chain's q.
  int nq() const { return static_cast<int>(joints.size()); }

  /// @brief Position in the chain's q of a joint, by name.
  /// @param joint_name the joint's name.
  /// @return its index in the chain's q.
  /// @throws vkc::InvalidArgument naming the joint if it is not a chain joint.
  int indexOf(const std::string& joint_name) const {
    for (int i = 0; i < nq(); ++i)
      if (joint_names[i] == joint_name) return i;
    check(false, "chain to '", tip_link, "': joint '", joint_name, "' is not one of its movable joints");
    return -1;
  }

  /// @brief Scatter a chain configuration into a full model configuration.
  /// @param q_chain chain configuration (size nq()).
  /// @param q_model_base full configuration that provides the passive joints (size of the model's nq).
  /// @return `q_model_base` with the chain joints overwritten.
  /// @throws vkc::InvalidArgument if a size is wrong.
  template <typename D1, typename D2>
  Eigen::VectorXd toModelQ(const Eigen::MatrixBase<D1>& q_chain, const Eigen::MatrixBase<D2>& q_model_base) const {
    check(q_chain.size() == nq(), "chain to '", tip_link, "': q_chain has size ", q_chain.size(), ", expected ", nq());
    check(q_model_base.size() == q_passive.size(), "chain to '", tip_link, "': model q has size ",
          q_model_base.size(), ", expected ", q_passive.size());
    Eigen::VectorXd q = q_model_base;
    for (int i = 0; i < nq(); ++i) q[q_indices[i]] = q_chain[i];
    return q;
  }
  /// @brief Scatter a chain configuration into a full configuration, passive joints at `q_passive`.
  /// @param q_chain chain configuration (size nq()).
  /// @return the full model configuration.
  template <typename D1>
  Eigen::VectorXd toModelQ(const Eigen::MatrixBase<D1>& q_chain) const {
    return toModelQ(q_chain, q_passive);
  }
  /// @brief Gather the chain joints out of a full model configuration.
  /// @param q_model full configuration.
  /// @return the chain configuration (size nq()).
  /// @throws vkc::InvalidArgument if the size is wrong.
  template <typename D>
  Eigen::VectorXd fromModelQ(const Eigen::MatrixBase<D>& q_model) const {
    check(q_model.size() == q_passive.size(), "chain to '", tip_link, "': model q has size ", q_model.size(),
          ", expected ", q_passive.size());
    Eigen::VectorXd q(nq());
    for (int i = 0; i < nq(); ++i) q[i] = q_model[q_indices[i]];
    return q;
  }
  /// @brief The columns of a model Jacobian (rows x model nq) that belong to the chain joints.
  /// @param J_model a Jacobian with respect to the full q.
  /// @return the Jacobian with respect to the chain's q (rows x nq()).
  /// @throws vkc::InvalidArgument if the column count is wrong.
  template <typename D>
  Eigen::Matrix<typename D::Scalar, D::RowsAtCompileTime, Eigen::Dynamic> gatherColumns(
      const Eigen::MatrixBase<D>& J_model) const {
    check(J_model.cols() == q_passive.size(), "chain to '", tip_link, "': Jacobian has ", J_model.cols(),
          " columns, expected the model's nq = ", q_passive.size());
    Eigen::Matrix<typename D::Scalar, D::RowsAtCompileTime, Eigen::Dynamic> J(J_model.rows(), nq());
    for (int i = 0; i < nq(); ++i) J.col(i) = J_model.col(q_indices[i]);
    return J;
  }
};

/// @brief The chain from the root of a model to a tip link; every role is JointRole::Other, no closed chains.
/// @param model the model.
/// @param tip_link name of the tip link.
/// @param q_model full configuration the passive joints are held at (size model.nq()).
/// @return the chain.
/// @throws vkc::InvalidArgument naming the link if it is unknown, or if q has the wrong size.
template <typename D>
Chain extractChain(const Model& model, const std::string& tip_link, const Eigen::MatrixBase<D>& q_model) {
  check(model.hasLink(tip_link), "extractChain: model '", model.name(), "' has no link named '", tip_link, "'");
  model.checkConfiguration(q_model, "extractChain: q");
  Chain c;
  c.tip_link = tip_link;
  c.tip_index = model.linkIndex(tip_link);
  for (int k = c.tip_index; k >= 0; k = model.parentLink(k)) c.links.insert(c.links.begin(), k);
  for (std::size_t i = 1; i < c.links.size(); ++i) {
    const int j = model.parentJoint(c.links[i]);
    c.path_joints.push_back(j);
    if (model.jointQIndex(j) < 0) continue;
    c.joints.push_back(j);
    c.q_indices.push_back(model.jointQIndex(j));
    c.joint_names.push_back(model.joint(j).name);
    c.roles.push_back(JointRole::Other);
  }
  c.lower.resize(c.nq());
  c.upper.resize(c.nq());
  c.velocity.resize(c.nq());
  for (int i = 0; i < c.nq(); ++i) {
    c.lower[i] = model.lowerLimits()[c.q_indices[i]];
    c.upper[i] = model.upperLimits()[c.q_indices[i]];
    c.velocity[i] = model.velocityLimits()[c.q_indices[i]];
  }
  c.q_passive = q_model;
  return c;
}

/// @brief The chain from the world to a tip link of a scene, with joint roles and the closed-chain links.
///
/// Roles: the virtual base joints are Base, virtual attach joints Attachment, the objects' own joints Object, the
/// rest Arm. `closed_chains` lists the old root link of every attached Anchored object with the world pose
/// recorded by attach() (whether or not it lies on this chain: a planner must hold it either way).
/// For the door of Fig. 2 the tip is the door frame: `extractChain(state, state.object("door").root_link)`.
/// @note The serial VKC of Sec. III-A of the paper and the closed-chain constraint of Eq. (2).
/// @param state the scene.
/// @param tip_link combined name of the tip link.
/// @return the chain, passive joints held at `state.q`.
/// @throws vkc::InvalidArgument naming the link if it is unknown.
inline Chain extractChain(const VkcState& state, const std::string& tip_link) {
  Chain c = extractChain(state.model, tip_link, state.q);
  for (int i = 0; i < c.nq(); ++i) {
    const std::string& n = c.joint_names[i];
    JointRole role = JointRole::Arm;
    for (const auto& b : state.base_joints)
      if (b == n) role = JointRole::Base;
    for (const auto& o : state.objects) {
      if (o.attached && o.attach_joint == n) role = JointRole::Attachment;
      if (o.ownsJoint(n)) role = JointRole::Object;
    }
    c.roles[i] = role;
  }
  for (const auto& o : state.objects) {
    if (!o.attached || !o.closed_chain) continue;
    ClosedChainLink cl;
    cl.object = o.name;
    cl.link = o.root_link;
    cl.link_index = state.model.linkIndex(o.root_link);
    cl.T_world_link = o.T_world_root;
    for (int l : c.links)
      if (l == cl.link_index) cl.on_chain = true;
    c.closed_chains.push_back(cl);
  }
  return c;
}

/// @brief The 6-D error of a closed-chain link against its recorded world pose (zero when Eq. (2) holds).
/// @note The residual \f$h_{chain}\f$ of Eq. (2) of the paper, as poseError() [translation; rotation vector].
/// @param link the closed-chain link (from Chain::closed_chains).
/// @param data workspace of the combined model after forwardKinematics().
/// @return poseError(T_world_link, current pose).
inline Vector6<double> closedChainError(const ClosedChainLink& link, const Data& data) {
  check(link.link_index >= 0 && link.link_index < static_cast<int>(data.link_poses.size()),
        "closedChainError: link '", link.link, "' index ", link.link_index, " out of range for this data");
  return poseError(Transform3<double>(link.T_world_link), data.link_poses[link.link_index]);
}

}  // namespace vkc
