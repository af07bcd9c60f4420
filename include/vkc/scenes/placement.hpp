/// @file
/// @brief A scene object's model as planning uses it (its fixed joints frozen), its bounding box, and a placement of
/// one object anywhere on the top of another (what "put it on the dining table" means).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/model/data.hpp"
#include "vkc/planning/actions.hpp"
#include "vkc/planning/problem.hpp"
#include "vkc/scenes/scene.hpp"

namespace vkc {

/// @brief A scene object's model as planning uses it: its URDF with the joints of SceneObject::fixed_joints frozen
/// (freezeJoints()) at their initial values, and its initial configuration.
/// @param object the scene object.
/// @return the model and its configuration (SceneObject::initial_joint_values; 0 for joints not listed).
/// @throws vkc::InvalidArgument naming the object and the joint for an unknown or non-movable joint name.
inline std::pair<Model, Eigen::VectorXd> loadSceneObjectModel(const SceneObject& object) {
  Model m = loadUrdf(object.urdf);
  auto movable = [&](const std::string& joint, const char* what) {
    const int j = m.hasJoint(joint) ? m.jointIndex(joint) : -1;
    check(j >= 0 && m.jointQIndex(j) >= 0, "scene object '", object.name, "': ", what, " '", joint,
          "' is not a movable joint of its model ", object.urdf);
    return j;
  };
  Eigen::VectorXd q = m.neutralConfiguration();
  for (const auto& [joint, value] : object.initial_joint_values)
    q[m.jointQIndex(movable(joint, "initial joint value of"))] = value;
  if (object.fixed_joints.empty()) return {std::move(m), std::move(q)};
  std::vector<int> keep;
  std::vector<bool> fixed(m.njoints(), false);
  for (const std::string& joint : object.fixed_joints) fixed[movable(joint, "fixed joint")] = true;
  for (int j = 0; j < m.njoints(); ++j)
    if (m.jointQIndex(j) >= 0 && !fixed[j]) keep.push_back(j);
  Model frozen = freezeJoints(m, q, keep);
  Eigen::VectorXd q_frozen(frozen.nq());
  for (int j = 0; j < frozen.njoints(); ++j)
    if (frozen.jointQIndex(j) >= 0) q_frozen[frozen.jointQIndex(j)] = q[m.jointQIndex(j)];
  return {std::move(frozen), std::move(q_frozen)};
}

/// @brief The world-aligned bounding box of a scene object's collision geometry, at its initial joint values.
/// @param object the scene object (its model is loaded with loadSceneObjectModel()).
/// @return the box (empty if the object has no collision geometry).
inline Eigen::AlignedBox3d sceneObjectBounds(const SceneObject& object) {
  const auto [m, q] = loadSceneObjectModel(object);
  Data d(m);
  forwardKinematics(m, d, q);
  Eigen::AlignedBox3d box;
  for (int l = 0; l < static_cast<int>(m.links().size()); ++l)
    for (const Geometry& g : m.link(l).collision) {
      const Eigen::Isometry3d T = object.pose * d.link_poses[l] * g.origin;
      const Shape& sh = g.shape;
      if (sh.type == ShapeType::Box) {
        for (int i = 0; i < 8; ++i)
          box.extend(T * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * sh.size.x(), (i & 2 ? 0.5 : -0.5) * sh.size.y(),
                                         (i & 4 ? 0.5 : -0.5) * sh.size.z()));
      } else if (sh.type == ShapeType::Mesh) {
        for (const Eigen::Vector3d& v : sh.mesh->vertices) box.extend(T * v);
      } else {  // sphere, cylinder, capsule: the box of a sphere of their circumradius
        const double r = sh.radius + 0.5 * sh.length;
        box.extend(T.translation() - Eigen::Vector3d::Constant(r));
        box.extend(T.translation() + Eigen::Vector3d::Constant(r));
      }
    }
  return box;
}

/// @brief A placement of `object` on the top of `support`, anywhere on it with free yaw: the region is the top's
/// bounding box shrunk by `margin` on every side, the object resting on the top face with its current attitude.
///
/// This is what "place it on the dining table" means without a hand-given pose: Place picks the reachable pose
/// of the region (see Placement).
/// @param scene the scene.
/// @param object the object to place (a Free object of the scene).
/// @param support the object it goes on (its highest collision face is the top).
/// @param margin distance kept from the top's edges (m, >= 0).
/// @return the placement.
/// @throws vkc::InvalidArgument naming the object or support if either is unknown or has no geometry.
inline Placement placementOn(const Scene& scene, const std::string& object, const std::string& support,
                             double margin = 0.15) {
  check(margin >= 0.0, "placementOn: margin must be >= 0, got ", margin);
  const SceneObject& o = sceneObject(scene, object);
  const SceneObject& s = sceneObject(scene, support);
  const Eigen::AlignedBox3d ob = sceneObjectBounds(o), sb = sceneObjectBounds(s);
  check(!ob.isEmpty(), "placementOn: object '", object, "' has no collision geometry");
  check(!sb.isEmpty(), "placementOn: support '", support, "' has no collision geometry");
  Placement p;
  p.pose = o.pose;
  p.pose.translation() = Eigen::Vector3d(sb.center().x(), sb.center().y(),
                                         sb.max().z() + (o.pose.translation().z() - ob.min().z()));
  p.half_extent = (0.5 * sb.sizes().head<2>().array() - margin).max(0.0).matrix();
  p.free_yaw = true;
  p.support = support;
  return p;
}

}  // namespace vkc
