/// @file
/// @brief Attach an object to an end effector (building the VKC) and detach it again.
///
/// @note Implements steps b) and c) of Sec. III-A of the paper and records the closed-chain constraint of Eq. (2).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "vkc/core/detail/normalize.hpp"
#include "vkc/core/exceptions.hpp"
#include "vkc/graph/detail/tree_edit.hpp"
#include "vkc/graph/reroot.hpp"
#include "vkc/graph/vkc_state.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"

namespace vkc {

namespace detail {

/// The combined name of an object's grasp link given either its own name or its combined name.
inline std::string resolveObjectLink(const VkcObject& o, const std::string& link, const char* what) {
  if (o.original.hasLink(link)) return o.prefix + link;
  if (o.ownsLink(link)) return link;
  std::string known;
  for (const auto& l : o.original.links()) known += (known.empty() ? "'" : ", '") + l.name + "'";
  check(false, what, ": link '", link, "' is not a link of object '", o.name, "' (its links: ", known, ")");
  return {};
}

/// The object's joints in their original form, with combined names.
inline std::vector<JointSpec> originalJointsRenamed(const VkcObject& o) {
  std::vector<JointSpec> out = o.original.joints();
  for (JointSpec& j : out) {
    j.name = o.prefix + j.name;
    j.parent = o.prefix + j.parent;
    j.child = o.prefix + j.child;
  }
  return out;
}

}  // namespace detail

/// @brief Attach an object to a link (the end effector): the object is rerooted at its grasp link and hangs from
///   the link by a virtual joint; the result is the VKC of Fig. 2 of the paper.
///
/// Steps: the object's mount joint is removed; every object joint on the path from the grasp link to the object's
/// root is reversed (reverseJoint(): no link frame moves, names/values/limits kept); a virtual joint
/// `ee_link -> grasp link` with transform \f$T_{ee,grasp}\,\mathrm{Motion}(\text{axis}, q_v)\f$ is added, its
/// value starting at 0. By default \f$T_{ee,grasp}\f$ is taken from the current world poses,
/// \f$T_{w,ee}^{-1}T_{w,grasp}\f$, so attaching never moves anything. With an explicit `T_ee_grasp` the object
/// (and what hangs from it) is moved to that grasp.
///
/// `ee_link` may be a robot link or a link of another attached object (robot -> stick -> marker: tool use).
/// Objects fixed to or attached to this object's links stay with it (side branches keep their parent).
/// For an Anchored object (door frame, cabinet) the object's root link and its world pose before the attach are
/// recorded (`closed_chain`, `T_world_root`): the closed-chain constraint
/// \f${}^{w}_{b}T^{O}_{1:T} - {}^{w}_{b}T^{O} = 0\f$ of Eq. (2); extractChain() hands it to the planner.
/// @note Implements Sec. III-A b) and c) of the paper.
/// @param state the scene (not modified).
/// @param ee_link combined name of the link the object is attached to.
/// @param object the object's name.
/// @param grasp_link the grasped link, by the object's own link name (or its combined name).
/// @param T_ee_grasp pose of the grasp link in the ee frame at virtual joint value 0; std::nullopt: current poses.
/// @param joint the virtual joint (fixed, revolute or prismatic about an axis of the grasp frame) and its name.
/// @return the new scene with the object attached; q keeps every joint value (by name), the virtual joint at 0.
/// @throws vkc::InvalidArgument for an unknown object or ee link, a grasp link not in the object, an object that
///   is already attached, an ee link that hangs from the object itself, a clashing virtual joint name, or a
///   movable virtual joint whose axis is zero or not finite (any other axis is normalized, however large or small
///   its entries).
inline VkcState attach(const VkcState& state, const std::string& ee_link, const std::string& object,
                       const std::string& grasp_link,
                       const std::optional<Eigen::Isometry3d>& T_ee_grasp = std::nullopt,
                       const VirtualJoint& joint = VirtualJoint::fixed()) {
  const int oi = state.objectIndex(object);
  const VkcObject& o = state.objects[oi];
  check(!o.attached, "attach: object '", object, "' is already attached (to link '", o.parent_link,
        "' by joint '", o.attach_joint, "'); detach it first");
  check(state.model.hasLink(ee_link), "attach: unknown end-effector link '", ee_link, "' (model '",
        state.model.name(), "')");
  const std::string grasp = detail::resolveObjectLink(o, grasp_link, "attach");
  const Model& M = state.model;
  const int ee = M.linkIndex(ee_link), root = M.linkIndex(o.root_link), g = M.linkIndex(grasp);
  check(!M.isAncestor(root, ee), "attach: cannot attach object '", object, "' to link '", ee_link,
        "': that link belongs to or hangs from the object itself (it would close a loop)");
  // Normalized by its largest entry first (detail::robustNormalize): an axis such as (0, 0, 1e200) is valid.
  Eigen::Vector3d unit_axis = Eigen::Vector3d::UnitZ();
  check(joint.type == JointType::Fixed || detail::robustNormalize(joint.axis, unit_axis), "attach: object '", object,
        "': virtual joint axis: expected a finite non-zero 3-vector, got [", joint.axis.transpose(), "]");
  const std::string jname = joint.name.empty() ? object + "_attach" : joint.name;
  check(!M.hasJoint(jname), "attach: object '", object, "': virtual joint name '", jname, "' is already used");
  if (T_ee_grasp) check(T_ee_grasp->matrix().allFinite(), "attach: object '", object, "': T_ee_grasp is not finite");

  Data data(M);
  forwardKinematics(M, data, state.q);
  const Eigen::Isometry3d T = T_ee_grasp ? *T_ee_grasp : Eigen::Isometry3d(data.link_poses[ee].inverse() * data.link_poses[g]);

  std::vector<JointSpec> joints = M.joints();
  const int mj = detail::findJoint(joints, o.mount_joint);
  check(mj >= 0, "attach: object '", object, "': mount joint '", o.mount_joint, "' is missing from the model");
  joints.erase(joints.begin() + mj);
  detail::reversePathInPlace(joints, grasp, o.root_link);
  JointSpec vj;
  vj.name = jname;
  vj.type = joint.type;
  vj.parent = ee_link;
  vj.child = grasp;
  vj.origin = T;
  vj.axis = unit_axis;
  vj.limits = joint.limits;
  joints.push_back(vj);

  VkcState s = state;
  s.model = Model(M.name(), M.links(), std::move(joints));
  Eigen::VectorXd q_default = s.model.neutralConfiguration();
  if (joint.type != JointType::Fixed) q_default[s.model.qIndex(jname)] = 0.0;
  s.q = transferConfiguration(M, state.q, s.model, q_default);

  VkcObject& r = s.objects[oi];
  r.attached = true;
  r.rest_parent = o.parent_link;
  r.T_rest_parent_root = o.T_parent_root;
  r.parent_link = ee_link;
  r.T_parent_root = Eigen::Isometry3d::Identity();
  r.grasp_link = grasp;
  r.T_parent_grasp = T;
  r.attach_joint = jname;
  r.closed_chain = o.mount == BaseMount::Anchored;
  r.T_world_root = data.link_poses[root];
  return s;
}

/// @brief Detach an object: it leaves the chain and is fixed, in its original (un-inverted) form, to the world or
///   to a container link, at its current pose.
///
/// The virtual joint is removed, the object's own joints get back their original description (with their current
/// values: names are kept), and a fixed mount joint holds the object's root at its current pose in the
/// container. Whatever hangs from the object (an object attached to it, a cup in a drawer) stays with it.
/// No link moves.
/// @param state the scene (not modified).
/// @param object the object's name.
/// @param container_link combined name of the link to fix it to; empty means the world link.
/// @return the new scene with the object resting; the closed-chain record is cleared.
/// @throws vkc::InvalidArgument for an unknown object or container link, an object that is not attached, or a
///   container that belongs to or hangs from the object.
inline VkcState detach(const VkcState& state, const std::string& object, const std::string& container_link = "") {
  const int oi = state.objectIndex(object);
  const VkcObject& o = state.objects[oi];
  check(o.attached, "detach: object '", object, "' is not attached (it rests on link '", o.parent_link, "')");
  const std::string container = container_link.empty() ? state.world_link : container_link;
  const Model& M = state.model;
  check(M.hasLink(container), "detach: object '", object, "': unknown container link '", container, "'");
  const int c = M.linkIndex(container), g = M.linkIndex(o.grasp_link), root = M.linkIndex(o.root_link);
  check(!M.isAncestor(g, c), "detach: object '", object, "' cannot be fixed to link '", container,
        "': that link belongs to or hangs from the object itself");

  Data data(M);
  forwardKinematics(M, data, state.q);
  const Eigen::Isometry3d T_c_root = data.link_poses[c].inverse() * data.link_poses[root];

  std::vector<JointSpec> joints = M.joints();
  const int aj = detail::findJoint(joints, o.attach_joint);
  check(aj >= 0, "detach: object '", object, "': virtual joint '", o.attach_joint, "' is missing from the model");
  joints.erase(joints.begin() + aj);
  for (const JointSpec& orig : detail::originalJointsRenamed(o)) {
    const int j = detail::findJoint(joints, orig.name);
    check(j >= 0, "detach: object '", object, "': joint '", orig.name, "' is missing from the model");
    joints[j] = orig;
  }
  JointSpec mount;
  mount.name = o.mount_joint;
  mount.type = JointType::Fixed;
  mount.parent = container;
  mount.child = o.root_link;
  mount.origin = T_c_root;
  joints.push_back(mount);

  VkcState s = state;
  s.model = Model(M.name(), M.links(), std::move(joints));
  s.q = transferConfiguration(M, state.q, s.model);
  VkcObject& r = s.objects[oi];
  r.attached = false;
  r.parent_link = container;
  r.T_parent_root = T_c_root;
  r.grasp_link.clear();
  r.T_parent_grasp.setIdentity();
  r.attach_joint.clear();
  r.closed_chain = false;
  r.T_world_root.setIdentity();
  r.rest_parent.clear();
  r.T_rest_parent_root.setIdentity();
  return s;
}

}  // namespace vkc
