// Test helpers for the collision module: small programmatic models with collision geometry.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "vkc/collision/collision.hpp"

namespace vkc::testing {

/// FCL's own boolean collision test of two geometries at two poses (libccd), the oracle of the penetration tests.
inline bool fclColliding(const std::shared_ptr<fcl::CollisionGeometryd>& a, const Eigen::Isometry3d& ta,
                         const std::shared_ptr<fcl::CollisionGeometryd>& b, const Eigen::Isometry3d& tb) {
  fcl::CollisionObjectd oa(a, ta), ob(b, tb);
  fcl::CollisionRequestd req;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd res;
  fcl::collide(&oa, &ob, req, res);
  return res.isCollision();
}

/// A random rigid pose: uniform-ish rotation, translation in [-spread, spread]^3.
inline Eigen::Isometry3d randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond qr(u(rng), u(rng), u(rng), u(rng));
  qr.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qr.toRotationMatrix();
  T.translation() << spread * u(rng), spread * u(rng), spread * u(rng);
  return T;
}

inline Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0.0, double pitch = 0.0, double roll = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() << x, y, z;
  return T;
}

inline JointSpec joint(const std::string& name, JointType type, const std::string& parent, const std::string& child,
                       const Eigen::Isometry3d& origin, const Eigen::Vector3d& axis, double lo = -3.0,
                       double hi = 3.0) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.origin = origin;
  j.axis = axis;
  if (type == JointType::Prismatic && !std::isfinite(lo)) {
    j.limits.lower = lo;
    j.limits.upper = hi;
  } else {
    j.limits.lower = lo;
    j.limits.upper = hi;
  }
  j.limits.velocity = 1.0;
  return j;
}

/// A shape on a free body: world -> x, y, z prismatic -> yaw, pitch, roll revolute -> "body" carrying the shape.
/// q = (x, y, z, yaw, pitch, roll); the body pose is pose(x, y, z, yaw, pitch, roll).
inline Model floatingShape(const Shape& shape, const std::string& body = "body") {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<LinkSpec> links{{"world", {}, {}}, {"px", {}, {}}, {"py", {}, {}}, {"pz", {}, {}},
                              {"ryaw", {}, {}},  {"rpitch", {}, {}}, {body, {Geometry{shape, Eigen::Isometry3d::Identity(), ""}}, {}}};
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  std::vector<JointSpec> joints{
      joint("jx", JointType::Prismatic, "world", "px", I, Eigen::Vector3d::UnitX(), -inf, inf),
      joint("jy", JointType::Prismatic, "px", "py", I, Eigen::Vector3d::UnitY(), -inf, inf),
      joint("jz", JointType::Prismatic, "py", "pz", I, Eigen::Vector3d::UnitZ(), -inf, inf),
      joint("jyaw", JointType::Revolute, "pz", "ryaw", I, Eigen::Vector3d::UnitZ()),
      joint("jpitch", JointType::Revolute, "ryaw", "rpitch", I, Eigen::Vector3d::UnitY()),
      joint("jroll", JointType::Revolute, "rpitch", body, I, Eigen::Vector3d::UnitX())};
  return Model("floating_" + body, links, joints);
}

inline Eigen::VectorXd poseQ(double x, double y, double z, double yaw = 0.0, double pitch = 0.0, double roll = 0.0) {
  Eigen::VectorXd q(6);
  q << x, y, z, yaw, pitch, roll;
  return q;
}

/// A 5-DoF arm on a fixed base with generic (non axis-aligned) geometry, plus a fixed "camera" link on the
/// forearm (to test adjacency across fixed joints):
/// base (box) -yaw-> shoulder (cylinder) -pitch-> upper_arm (capsule) -pitch-> forearm (box, rotated about its
/// axis) -fixed-> camera (sphere) ; forearm -pitch-> wrist (cylinder) -roll-> hand (sphere + box).
inline Model testArm() {
  auto g = [](const Shape& s, const Eigen::Isometry3d& o) { return Geometry{s, o, ""}; };
  std::vector<LinkSpec> links{
      {"world", {}, {}},
      {"base", {g(Shape::box(0.4, 0.36, 0.3), pose(0, 0, 0.15))}, {}},
      {"shoulder", {g(Shape::cylinder(0.08, 0.16), pose(0, 0, 0.0))}, {}},
      {"upper_arm", {g(Shape::capsule(0.06, 0.38), pose(0.0, 0.0, 0.25))}, {}},
      {"forearm", {g(Shape::box(0.09, 0.07, 0.34), pose(0.0, 0.0, 0.2, 0.0, 0.0, 0.0) * pose(0, 0, 0, 0.37))}, {}},
      {"camera", {g(Shape::sphere(0.035), Eigen::Isometry3d::Identity())}, {}},
      {"wrist", {g(Shape::cylinder(0.045, 0.1), pose(0, 0, 0.05))}, {}},
      {"hand", {g(Shape::sphere(0.05), pose(0, 0, 0.05)), g(Shape::box(0.12, 0.03, 0.08), pose(0, 0, 0.12, 0.2))}, {}},
  };
  const Eigen::Vector3d Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  std::vector<JointSpec> joints{
      joint("base_mount", JointType::Fixed, "world", "base", Eigen::Isometry3d::Identity(), Z),
      joint("j_yaw", JointType::Revolute, "base", "shoulder", pose(0, 0, 0.38), Z, -3.0, 3.0),
      joint("j_shoulder", JointType::Revolute, "shoulder", "upper_arm", pose(0, 0, 0.0), Y, -2.0, 2.0),
      joint("j_elbow", JointType::Revolute, "upper_arm", "forearm", pose(0, 0, 0.5), Y, -2.6, 2.6),
      joint("camera_mount", JointType::Fixed, "forearm", "camera", pose(0.07, 0.0, 0.15), Z),
      joint("j_wrist", JointType::Revolute, "forearm", "wrist", pose(0, 0, 0.4), Y, -2.0, 2.0),
      joint("j_roll", JointType::Revolute, "wrist", "hand", pose(0, 0, 0.1), Z, -3.0, 3.0),
  };
  return Model("test_arm", links, joints);
}

/// Obstacles around the test arm: a slightly rotated table, a tilted post, a ball.
inline void addArmObstacles(CollisionScene& scene) {
  scene.addObstacle("table", Shape::box(0.6, 1.0, 0.05), pose(0.65, 0.05, 0.55, 0.13, 0.02, -0.03));
  scene.addObstacle("post", Shape::cylinder(0.05, 1.2), pose(-0.3, 0.55, 0.6, 0.0, 0.08, 0.05));
  scene.addObstacle("ball", Shape::sphere(0.12), pose(0.1, -0.6, 0.9));
}

using PairKey = std::tuple<int, int, int, int, int>;
inline PairKey keyOf(const Contact& c) { return {c.link_a, c.link_b, c.obstacle, c.geom_a, c.geom_b}; }

/// Signed distance of one geometry pair at q (large threshold; nan if not reported).
inline double pairDistanceAt(const Model& model, Data& data, CollisionScene& scene, const Eigen::VectorXd& q,
                             const PairKey& key) {
  forwardKinematics(model, data, q);
  scene.update(model, data);
  for (const Contact& c : scene.contacts(10.0))
    if (keyOf(c) == key) return c.distance;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace vkc::testing
