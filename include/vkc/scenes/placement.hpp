/// @file
/// @brief Where things rest in a scene: a scene object's bounding box, and a placement of one object anywhere on the
/// top of another (what "put it on the dining table" means).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "vkc/core/exceptions.hpp"
#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/model/data.hpp"
#include "vkc/planning/actions.hpp"
#include "vkc/scenes/scene.hpp"

namespace vkc {

/// @brief The world-aligned bounding box of a scene object's collision geometry, at its initial joint values.
/// @param object the scene object (its URDF is loaded).
/// @return the box (empty if the object has no collision geometry).
inline Eigen::AlignedBox3d sceneObjectBounds(const SceneObject& object) {
  const Model m = loadUrdf(object.urdf);
  Eigen::VectorXd q = m.neutralConfiguration();
  for (const auto& [joint, value] : object.initial_joint_values) q[m.qIndex(joint)] = value;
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
