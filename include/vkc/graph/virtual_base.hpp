/// @file
/// @brief The virtual base: world -> prismatic x -> prismatic y -> revolute yaw -> robot base.
///
/// @note Implements step d) "Virtual Base Frame" of Sec. III-A of the paper.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/graph/reroot.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief Names, limits and height of the virtual base added by addVirtualBase().
///
/// Defaults: x and y within \f$\pm 10\f$ m at up to 1 m/s, yaw within \f$\pm\pi\f$ at up to 1 rad/s, base link
/// at height 0 above the world. (The authors' code used \f$\pm 10\f$ m and \f$\pm 3.14\f$ rad; their velocity
/// limits are not stated in the paper: set yours.) The yaw joint is revolute, not continuous, so the
/// planner sees finite bounds; widen `yaw` if a task needs more than one half turn either way.
struct VirtualBaseOptions {
  std::string world_link = "world";  ///< name of the new root link (the world frame)
  std::string x_joint = "base_x";    ///< prismatic joint along world x
  std::string y_joint = "base_y";    ///< prismatic joint along world y
  std::string yaw_joint = "base_yaw";  ///< revolute joint about world z, its child is the robot's base link
  std::string x_link = "base_x_link";  ///< massless virtual link between the x and y joints
  std::string y_link = "base_y_link";  ///< massless virtual link between the y and yaw joints
  JointLimits x{-10.0, 10.0, 1.0, std::numeric_limits<double>::infinity()};  ///< limits of base_x (m, m/s)
  JointLimits y{-10.0, 10.0, 1.0, std::numeric_limits<double>::infinity()};  ///< limits of base_y (m, m/s)
  JointLimits yaw{-M_PI, M_PI, 1.0, std::numeric_limits<double>::infinity()};  ///< limits of base_yaw (rad, rad/s)
  double z_offset = 0.0;  ///< height of the base link frame above the world frame (m)
};

namespace detail {

/// The joints of a virtual base at the root of a model, or an empty list: the root link and the next two links carry
/// no geometry and have one child each, and the three joints below the root are prismatic along x, prismatic along
/// y and revolute (or continuous) about z, in that order (the structure addVirtualBase() builds, under any names).
inline std::vector<std::string> virtualBaseJoints(const Model& model) {
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  std::vector<std::string> names;
  int link = model.rootLink();
  for (int k = 0; k < 3; ++k) {
    const LinkSpec& l = model.link(link);
    if (!l.collision.empty() || !l.visual.empty() || model.childLinks(link).size() != 1) return {};
    link = model.childLinks(link)[0];
    const JointSpec& j = model.joint(model.parentJoint(link));
    const bool type_ok = k < 2 ? j.type == JointType::Prismatic
                               : (j.type == JointType::Revolute || j.type == JointType::Continuous);
    if (!type_ok || !(std::abs(j.axis.dot(axes[k])) > 1.0 - 1e-9)) return {};
    names.push_back(j.name);
  }
  return names;
}

}  // namespace detail

/// @brief The robot on a virtual planar base: world --x--> --y--> --yaw--> base_link --> rest of the robot.
///
/// The world pose of `base_link` is \f$\mathrm{Trans}(x, y, z_{off})\,\mathrm{Rot}_z(\psi)\f$ for base joint
/// values \f$(x, y, \psi)\f$. If `base_link` is not the robot's root, the robot is first rerooted at it
/// (reroot()): the joints above it are reversed and keep their names, values and limits. The three base
/// joints come first in q (q order: base_x, base_y, base_yaw, then the robot's joints in topological order).
/// @note Implements Sec. III-A d) of the paper ("two perpendicular prismatic joints and a revolute joint").
/// @param robot the robot model (not modified).
/// @param base_link the link that moves on the ground plane (e.g. "base_link").
/// @param options names, limits and height of the virtual base.
/// @return the new model, rooted at `options.world_link`, with the robot's name.
/// @throws vkc::InvalidArgument if `base_link` is unknown, if the robot already has a virtual base (its root is
///   followed by prismatic x, prismatic y and revolute z joints on geometry-free links, whatever their names: a
///   second base would stack three more joints), or if a virtual base name clashes with a robot link/joint name.
inline Model addVirtualBase(const Model& robot, const std::string& base_link,
                            const VirtualBaseOptions& options = VirtualBaseOptions{}) {
  if (const std::vector<std::string> vb = detail::virtualBaseJoints(robot); !vb.empty())
    check(false, "addVirtualBase: robot '", robot.name(), "' already has a virtual base (joints '", vb[0], "', '",
          vb[1], "', '", vb[2], "' below its root link '", robot.link(robot.rootLink()).name,
          "'); add the virtual base only once");
  check(robot.hasLink(base_link), "addVirtualBase: robot '", robot.name(), "' has no link named '", base_link,
        "' (the base link)");
  for (const std::string* n : {&options.world_link, &options.x_link, &options.y_link})
    check(!robot.hasLink(*n), "addVirtualBase: robot '", robot.name(), "' already has a link named '", *n,
          "' (a virtual base name); rename it in VirtualBaseOptions");
  for (const std::string* n : {&options.x_joint, &options.y_joint, &options.yaw_joint})
    check(!robot.hasJoint(*n), "addVirtualBase: robot '", robot.name(), "' already has a joint named '", *n,
          "' (a virtual base name); rename it in VirtualBaseOptions");
  check(std::isfinite(options.z_offset), "addVirtualBase: z_offset must be finite, got ", options.z_offset);
  const Model rooted = robot.rootLink() == robot.linkIndex(base_link) ? robot : reroot(robot, base_link);

  std::vector<LinkSpec> links;
  links.push_back(LinkSpec{options.world_link, {}, {}});
  links.push_back(LinkSpec{options.x_link, {}, {}});
  links.push_back(LinkSpec{options.y_link, {}, {}});
  for (const LinkSpec& l : rooted.links()) links.push_back(l);

  std::vector<JointSpec> joints;
  JointSpec jx;
  jx.name = options.x_joint;
  jx.type = JointType::Prismatic;
  jx.parent = options.world_link;
  jx.child = options.x_link;
  jx.axis = Eigen::Vector3d::UnitX();
  jx.limits = options.x;
  JointSpec jy = jx;
  jy.name = options.y_joint;
  jy.parent = options.x_link;
  jy.child = options.y_link;
  jy.axis = Eigen::Vector3d::UnitY();
  jy.limits = options.y;
  JointSpec jyaw = jx;
  jyaw.name = options.yaw_joint;
  jyaw.type = JointType::Revolute;
  jyaw.parent = options.y_link;
  jyaw.child = base_link;
  jyaw.axis = Eigen::Vector3d::UnitZ();
  jyaw.origin = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, options.z_offset));
  jyaw.limits = options.yaw;
  joints.push_back(jx);
  joints.push_back(jy);
  joints.push_back(jyaw);
  for (const JointSpec& j : rooted.joints()) joints.push_back(j);
  return Model(robot.name(), std::move(links), std::move(joints));
}

}  // namespace vkc
