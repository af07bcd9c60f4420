/// @file
/// @brief VkcState: the whole scene (robot on its virtual base + objects) as one model, its q, and what every
///   object is (its own links and joints, resting or attached, grasp, closed-chain anchor).
///
/// @note The value type behind Sec. III-A of the paper: attach() and detach() (attach.hpp) build the VKC of
///   Fig. 2 from it; extractChain() (chain.hpp) takes the serial chain out of it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/graph/reroot.hpp"
#include "vkc/graph/virtual_base.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief How an object's base is held when it rests in the scene.
enum class BaseMount {
  Anchored,  ///< its base belongs to the environment (door frame, drawer cabinet): attaching it closes the chain,
             ///< its root's world pose must stay fixed (Eq. (2) of the paper)
  Free       ///< it merely rests where it is (cup, stick): attaching it carries the whole object away
};

/// @brief The virtual joint of an attachment: how the grasped link moves relative to the end effector.
///
/// The attachment transform is \f$T_{ee,grasp}(q) = T_{ee,grasp}\,\mathrm{Motion}(\text{axis}, q)\f$ with the axis
/// in the grasp link's frame, so at q = 0 the grasp link sits exactly at \f$T_{ee,grasp}\f$.
/// @note Sec. III-A c) of the paper: fixed for a rigid grasp, revolute for a cylindrical handle.
struct VirtualJoint {
  JointType type = JointType::Fixed;               ///< Fixed (rigid grasp), Revolute/Continuous or Prismatic
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< motion axis in the grasp link's frame (movable types)
  JointLimits limits;                              ///< position/velocity limits (movable types)
  std::string name;                                ///< joint name; empty gives "<object>_attach"

  /// @brief A rigid grasp.
  /// @return the virtual joint.
  static VirtualJoint fixed() { return VirtualJoint{}; }
  /// @brief A grasp that lets the object turn about an axis of the grasp frame (cylindrical handle).
  /// @param axis rotation axis in the grasp link's frame.
  /// @param lower lower limit (rad).
  /// @param upper upper limit (rad).
  /// @param velocity velocity limit (rad/s).
  /// @return the virtual joint.
  static VirtualJoint revolute(const Eigen::Vector3d& axis, double lower = -M_PI, double upper = M_PI,
                               double velocity = 1.0) {
    VirtualJoint v;
    v.type = JointType::Revolute;
    v.axis = axis;
    v.limits.lower = lower;
    v.limits.upper = upper;
    v.limits.velocity = velocity;
    return v;
  }
  /// @brief A grasp that lets the object slide along an axis of the grasp frame.
  /// @param axis sliding axis in the grasp link's frame.
  /// @param lower lower limit (m).
  /// @param upper upper limit (m).
  /// @param velocity velocity limit (m/s).
  /// @return the virtual joint.
  static VirtualJoint prismatic(const Eigen::Vector3d& axis, double lower, double upper, double velocity = 1.0) {
    VirtualJoint v;
    v.type = JointType::Prismatic;
    v.axis = axis;
    v.limits.lower = lower;
    v.limits.upper = upper;
    v.limits.velocity = velocity;
    return v;
  }
};

/// @brief One object of the scene: where its links and joints are in the combined model and how it is held.
///
/// Names: every link and joint of the object appears in the combined model as `prefix + original name`.
/// While it rests, the object is in its original form, fixed by the joint `mount_joint` to `parent_link`.
/// While attached, it hangs from `parent_link` (an end effector, or a link of another attached object) by the
/// virtual joint `attach_joint`, rerooted at `grasp_link`; its own joints keep their names and values.
struct VkcObject {
  std::string name;                 ///< object name, unique in the scene
  Model original;                   ///< the object's model as given to addObject() (never inverted)
  std::string prefix;               ///< prepended to the object's link and joint names in the combined model
  std::vector<std::string> links;   ///< combined names of its links, in the order of `original.links()`
  std::vector<std::string> joints;  ///< combined names of its joints, in the order of `original.joints()`
  std::string root_link;            ///< combined name of its original root link
  BaseMount mount = BaseMount::Free;  ///< how its base is held when it rests
  std::string mount_joint;          ///< name of the fixed joint that holds it while it rests
  bool attached = false;            ///< whether it is part of a chain (attached to a link)
  std::string parent_link;          ///< resting: the link it is fixed to; attached: the link it hangs from (ee)
  Eigen::Isometry3d T_parent_root = Eigen::Isometry3d::Identity();  ///< resting: pose of `root_link` in `parent_link`
  std::string grasp_link;           ///< attached: combined name of the grasped link (root of the inverted object)
  Eigen::Isometry3d T_parent_grasp = Eigen::Isometry3d::Identity();  ///< attached: \f$T_{ee,grasp}\f$ at q = 0
  std::string attach_joint;         ///< attached: name of the virtual joint from `parent_link` to `grasp_link`
  bool closed_chain = false;        ///< attached and Anchored: `root_link` must keep `T_world_root` (Eq. (2))
  Eigen::Isometry3d T_world_root = Eigen::Isometry3d::Identity();  ///< world pose of `root_link` recorded at attach
  std::string rest_parent;          ///< attached: the link it was fixed to before attach
  Eigen::Isometry3d T_rest_parent_root = Eigen::Isometry3d::Identity();  ///< attached: its pose there before attach

  /// @brief Combined name of one of the object's links.
  /// @param original_name the link name in the object's own model.
  /// @return `prefix + original_name`.
  /// @throws vkc::InvalidArgument naming the link if the object has no such link.
  std::string linkName(const std::string& original_name) const {
    check(original.hasLink(original_name), "object '", name, "' has no link named '", original_name, "'");
    return prefix + original_name;
  }
  /// @brief Combined name of one of the object's joints.
  /// @param original_name the joint name in the object's own model.
  /// @return `prefix + original_name`.
  /// @throws vkc::InvalidArgument naming the joint if the object has no such joint.
  std::string jointName(const std::string& original_name) const {
    check(original.hasJoint(original_name), "object '", name, "' has no joint named '", original_name, "'");
    return prefix + original_name;
  }
  /// @brief Whether a combined link name is one of this object's links.
  /// @param combined_name a link name in the combined model.
  /// @return true if it belongs to this object.
  bool ownsLink(const std::string& combined_name) const {
    for (const auto& l : links)
      if (l == combined_name) return true;
    return false;
  }
  /// @brief Whether a combined joint name is one of this object's own joints (not the mount or attach joint).
  /// @param combined_name a joint name in the combined model.
  /// @return true if it belongs to this object.
  bool ownsJoint(const std::string& combined_name) const {
    for (const auto& j : joints)
      if (j == combined_name) return true;
    return false;
  }
};

/// @brief A joint value of an object in the object's own terms ("door_hinge = 1.2 rad").
struct ObjectJointValue {
  std::string object;         ///< object name
  std::string joint;          ///< joint name in the object's own model
  std::string combined_name;  ///< joint name in the combined model
  JointType type = JointType::Fixed;  ///< joint type (rad for revolute/continuous, m for prismatic)
  double value = 0.0;         ///< current value
};

/// @brief The whole scene as one kinematic tree rooted at the world, its configuration, and its objects.
///
/// A value type: every graph operation (addObject(), attach(), detach()) returns a new VkcState and leaves
/// its input untouched. `model` and `q` always belong together (`q.size() == model.nq()`).
struct VkcState {
  Model model;                          ///< the combined model (root: `world_link`)
  Eigen::VectorXd q = Eigen::VectorXd::Zero(0);  ///< configuration of `model`
  std::string world_link = "world";     ///< name of the root link
  std::string robot_name;               ///< name of the robot model
  std::string base_link;                ///< the robot's base link ("" if the scene has no virtual base)
  std::vector<std::string> base_joints;  ///< names of the virtual base joints (x, y, yaw), empty if none
  std::vector<std::string> robot_joints;  ///< names of the robot's own joints (arm, wheels, gripper, ...)
  std::vector<VkcObject> objects;     ///< the objects, in the order they were added

  /// @brief Whether an object of that name exists.
  /// @param name object name.
  /// @return true if it exists.
  bool hasObject(const std::string& name) const { return objectIndex(name, false) >= 0; }
  /// @brief The object of that name.
  /// @param name object name.
  /// @return its record.
  /// @throws vkc::InvalidArgument naming the object if there is none.
  const VkcObject& object(const std::string& name) const { return objects[objectIndex(name, true)]; }
  /// @brief Index of an object in `objects`.
  /// @param name object name.
  /// @param required throw if absent (else return -1).
  /// @return the index or -1.
  int objectIndex(const std::string& name, bool required = true) const {
    for (int i = 0; i < static_cast<int>(objects.size()); ++i)
      if (objects[i].name == name) return i;
    if (required) {
      std::string known;
      for (const auto& o : objects) known += (known.empty() ? "'" : ", '") + o.name + "'";
      check(false, "VKC: no object named '", name, "' (objects: ", known.empty() ? "none" : known, ")");
    }
    return -1;
  }
  /// @brief The object that owns a link of the combined model, or nullptr for robot/world links.
  /// @param link combined link name.
  /// @return the owner or nullptr.
  const VkcObject* linkOwner(const std::string& link) const {
    for (const auto& o : objects)
      if (o.ownsLink(link)) return &o;
    return nullptr;
  }
  /// @brief Current value of a movable joint of the combined model.
  /// @param joint_name joint name in the combined model.
  /// @return its value in `q`.
  /// @throws vkc::InvalidArgument if there is no such movable joint.
  double jointValue(const std::string& joint_name) const { return q[model.qIndex(joint_name)]; }
  /// @brief The same scene at another configuration.
  /// @param q_new configuration of `model` (size nq, finite).
  /// @return the new state.
  /// @throws vkc::InvalidArgument if the size is wrong or an entry is not finite.
  template <typename Derived>
  VkcState withConfiguration(const Eigen::MatrixBase<Derived>& q_new) const {
    model.checkConfiguration(q_new, "VkcState::withConfiguration: q");
    VkcState s = *this;
    s.q = q_new;
    return s;
  }
  /// @brief The same scene with one joint moved.
  /// @param joint_name joint name in the combined model.
  /// @param value the new value: finite and within the joint's position limits (inclusive; continuous joints
  ///   have none).
  /// @return the new state.
  /// @throws vkc::InvalidArgument naming the joint if there is no such movable joint, or naming the joint, the
  ///   value and the limits if the value is not finite or lies outside the limits.
  VkcState withJointValue(const std::string& joint_name, double value) const {
    const int i = model.qIndex(joint_name);
    check(std::isfinite(value), "VkcState::withJointValue: joint '", joint_name, "': expected a finite value, got ",
          value);
    const double lo = model.lowerLimits()[i], hi = model.upperLimits()[i];
    check(value >= lo && value <= hi, "VkcState::withJointValue: joint '", joint_name, "': value ", value,
          " is outside its limits [", lo, ", ", hi, "]");
    VkcState s = *this;
    s.q[i] = value;
    return s;
  }
  /// @brief World pose of a link at the current q.
  /// @param link combined link name.
  /// @return the link frame's pose in the world.
  /// @throws vkc::InvalidArgument naming the link if it is unknown.
  Eigen::Isometry3d linkPose(const std::string& link) const {
    check(model.hasLink(link), "VKC: no link named '", link, "' in model '", model.name(), "'");
    Data data(model);
    forwardKinematics(model, data, q);
    return data.link_poses[model.linkIndex(link)];
  }
};

/// @brief A scene holding only a robot that already has its own world root (no virtual base is added).
/// @param world_model the model, rooted at its world link.
/// @param q its configuration (empty: neutral configuration).
/// @return the state; every joint counts as a robot joint.
inline VkcState makeVkcState(const Model& world_model, const Eigen::VectorXd& q = Eigen::VectorXd()) {
  VkcState s;
  s.model = world_model;
  s.q = q.size() == 0 ? world_model.neutralConfiguration() : q;
  world_model.checkConfiguration(s.q, "makeVkcState: q");
  s.world_link = world_model.link(0).name;
  s.robot_name = world_model.name();
  for (const JointSpec& j : world_model.joints()) s.robot_joints.push_back(j.name);
  return s;
}

/// @brief The robot on a virtual base (addVirtualBase()) as a scene without objects.
/// @param robot the robot model.
/// @param base_link the robot link that moves on the ground plane.
/// @param options names, limits and height of the virtual base.
/// @param q_robot the robot's configuration in its own q order (empty: neutral); the base starts at 0.
/// @return the state.
/// @throws vkc::InvalidArgument as addVirtualBase(), or if q_robot has the wrong size.
/// @note Sec. III-A d) of the paper.
inline VkcState makeVkcState(const Model& robot, const std::string& base_link,
                             const VirtualBaseOptions& options = VirtualBaseOptions{},
                             const Eigen::VectorXd& q_robot = Eigen::VectorXd()) {
  VkcState s;
  s.model = addVirtualBase(robot, base_link, options);
  const Eigen::VectorXd qr = q_robot.size() == 0 ? robot.neutralConfiguration() : q_robot;
  s.q = transferConfiguration(robot, qr, s.model);
  s.world_link = options.world_link;
  s.robot_name = robot.name();
  s.base_link = base_link;
  s.base_joints = {options.x_joint, options.y_joint, options.yaw_joint};
  for (const JointSpec& j : robot.joints()) s.robot_joints.push_back(j.name);
  return s;
}

/// @brief How addObject() places an object.
struct ObjectOptions {
  std::string parent_link;             ///< link the object's root is fixed to; empty means the world link
  BaseMount mount = BaseMount::Anchored;  ///< Anchored (door frame, cabinet) or Free (cup, stick)
  std::string prefix;                  ///< prepended to the object's link and joint names ("" keeps them)
  Eigen::VectorXd q;                   ///< the object's joint values in its own q order (empty: neutral)
  std::string mount_joint;             ///< name of the fixed mount joint; empty gives "<object>_mount"
};

/// @brief Put an object model into the scene, its root fixed at a pose in a link (the world or a container).
/// @param state the scene (not modified).
/// @param name the object's name (unique in the scene).
/// @param object the object's model; its root is the link that gets fixed (e.g. the door frame).
/// @param T_parent_root pose of the object's root link in the parent link's frame.
/// @param options parent link, mount kind, name prefix, joint values, mount joint name.
/// @return the new scene; the object rests (not attached), in its original form.
/// @throws vkc::InvalidArgument for a duplicate object name, an unknown parent link, a link or joint name of the
///   object that clashes with the scene (use `options.prefix`), or joint values of the wrong size.
inline VkcState addObject(const VkcState& state, const std::string& name, const Model& object,
                          const Eigen::Isometry3d& T_parent_root, const ObjectOptions& options = ObjectOptions{}) {
  check(!name.empty(), "addObject: the object name is empty");
  check(!state.hasObject(name), "addObject: the scene already has an object named '", name, "'");
  const std::string parent = options.parent_link.empty() ? state.world_link : options.parent_link;
  check(state.model.hasLink(parent), "addObject: object '", name, "': unknown parent link '", parent, "'");
  check(T_parent_root.matrix().allFinite(), "addObject: object '", name, "': pose is not finite");
  const Eigen::VectorXd q_obj = options.q.size() == 0 ? object.neutralConfiguration() : options.q;
  object.checkConfiguration(q_obj, "addObject: object '" + name + "' joint values");

  VkcObject rec;
  rec.name = name;
  rec.original = object;
  rec.prefix = options.prefix;
  rec.mount = options.mount;
  rec.mount_joint = options.mount_joint.empty() ? name + "_mount" : options.mount_joint;
  rec.parent_link = parent;
  rec.T_parent_root = T_parent_root;
  rec.root_link = options.prefix + object.link(object.rootLink()).name;

  std::vector<LinkSpec> links = state.model.links();
  std::vector<JointSpec> joints = state.model.joints();
  for (LinkSpec l : object.links()) {
    l.name = options.prefix + l.name;
    check(!state.model.hasLink(l.name), "addObject: object '", name, "': link name '", l.name,
          "' is already used in the scene (give the object a prefix)");
    rec.links.push_back(l.name);
    links.push_back(std::move(l));
  }
  for (JointSpec j : object.joints()) {
    j.name = options.prefix + j.name;
    j.parent = options.prefix + j.parent;
    j.child = options.prefix + j.child;
    check(!state.model.hasJoint(j.name), "addObject: object '", name, "': joint name '", j.name,
          "' is already used in the scene (give the object a prefix)");
    rec.joints.push_back(j.name);
    joints.push_back(std::move(j));
  }
  check(!state.model.hasJoint(rec.mount_joint) && !rec.ownsJoint(rec.mount_joint), "addObject: object '", name,
        "': mount joint name '", rec.mount_joint, "' is already used");
  JointSpec mount;
  mount.name = rec.mount_joint;
  mount.type = JointType::Fixed;
  mount.parent = parent;
  mount.child = rec.root_link;
  mount.origin = T_parent_root;
  joints.push_back(mount);

  VkcState s = state;
  s.model = Model(state.model.name(), std::move(links), std::move(joints));
  s.q = transferConfiguration(state.model, state.q, s.model);
  for (int i = 0; i < object.nq(); ++i)
    s.q[s.model.qIndex(options.prefix + object.joint(object.qJoint(i)).name)] = q_obj[i];
  s.objects.push_back(std::move(rec));
  return s;
}

/// @brief The joint values of an object in its own terms ("door_hinge = 1.2 rad"), in the object's q order.
/// @param state the scene.
/// @param object the object's name.
/// @return one entry per movable joint of the object.
/// @throws vkc::InvalidArgument naming the object if it is unknown.
inline std::vector<ObjectJointValue> objectJointValues(const VkcState& state, const std::string& object) {
  const VkcObject& o = state.object(object);
  std::vector<ObjectJointValue> out;
  for (int i = 0; i < o.original.nq(); ++i) {
    const JointSpec& j = o.original.joint(o.original.qJoint(i));
    out.push_back(ObjectJointValue{o.name, j.name, o.prefix + j.name, j.type, state.jointValue(o.prefix + j.name)});
  }
  return out;
}

/// @brief The configuration of an object in its own model's q order (for FK on `VkcObject::original`).
/// @param state the scene.
/// @param object the object's name.
/// @return a vector of size `original.nq()`.
/// @throws vkc::InvalidArgument naming the object if it is unknown.
inline Eigen::VectorXd objectConfiguration(const VkcState& state, const std::string& object) {
  const VkcObject& o = state.object(object);
  Eigen::VectorXd q(o.original.nq());
  for (int i = 0; i < o.original.nq(); ++i) q[i] = state.jointValue(o.prefix + o.original.joint(o.original.qJoint(i)).name);
  return q;
}

}  // namespace vkc
