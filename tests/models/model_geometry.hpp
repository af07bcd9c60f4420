/// @file
/// @brief Test helpers for tests/models: world bounding boxes of collision geometry, planar footprint overlap,
/// FCL distances between links, and the UR5e DH product used as an oracle.
#pragma once

#include <fcl/narrowphase/distance.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vkc/io/urdf.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/model/data.hpp"
#include "vkc/model/model.hpp"

namespace vkc::testing {

/// q with the named joints set and every other joint at 0.
inline Eigen::VectorXd config(const Model& m, const std::map<std::string, double>& values) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  for (const auto& [j, v] : values) q[m.qIndex(j)] = v;
  return q;
}

/// World-axis-aligned bounding box of one primitive placed at `pose` (exact for boxes, cylinders, spheres).
inline Eigen::AlignedBox3d worldAabb(const Shape& s, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d R = pose.linear();
  Eigen::Vector3d half;
  switch (s.type) {
    case ShapeType::Box:
      half = R.cwiseAbs() * (0.5 * s.size);
      break;
    case ShapeType::Cylinder:
    case ShapeType::Capsule: {
      const Eigen::Vector3d a = R.col(2);
      const double hl = 0.5 * s.length;
      for (int i = 0; i < 3; ++i) {
        const double radial = s.type == ShapeType::Capsule ? s.radius : s.radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
        half[i] = radial + hl * std::abs(a[i]);
      }
      break;
    }
    case ShapeType::Sphere:
      half = Eigen::Vector3d::Constant(s.radius);
      break;
    default: {
      Eigen::AlignedBox3d b;
      for (const auto& v : s.mesh->vertices) b.extend(pose * v);
      return b;
    }
  }
  return Eigen::AlignedBox3d(pose.translation() - half, pose.translation() + half);
}

/// One placed collision primitive: which model/link it belongs to, its world pose and box.
struct PlacedGeometry {
  std::string owner;   ///< object or obstacle name
  std::string link;    ///< link name ("" for obstacles)
  Shape shape;
  Eigen::Isometry3d pose;
  Eigen::AlignedBox3d box;
};

/// Every collision primitive of a model at configuration q, with the root placed at `root_pose`.
inline std::vector<PlacedGeometry> placedGeometry(const Model& model, const Eigen::VectorXd& q,
                                                  const Eigen::Isometry3d& root_pose, const std::string& owner) {
  Data data(model);
  forwardKinematics(model, data, q);
  std::vector<PlacedGeometry> out;
  for (int i = 0; i < model.nlinks(); ++i) {
    for (const Geometry& g : model.link(i).collision) {
      const Eigen::Isometry3d pose = root_pose * data.link_poses[i] * g.origin;
      out.push_back({owner, model.link(i).name, g.shape, pose, worldAabb(g.shape, pose)});
    }
  }
  return out;
}

/// Overlap depth of two boxes (the smallest penetration over the axes; <= 0 means separate or touching).
inline double overlapDepth(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Eigen::Vector3d lo = a.min().cwiseMax(b.min());
  const Eigen::Vector3d hi = a.max().cwiseMin(b.max());
  return (hi - lo).minCoeff();
}

/// Whether the rectangle centred at c with half sizes h rotated by yaw overlaps the 2-D box [lo, hi]
/// (separating axis test; touching counts as separate, within tol).
inline bool rectangleOverlapsBox(const Eigen::Vector2d& c, const Eigen::Vector2d& h, double yaw,
                                 const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double tol = 1e-9) {
  const Eigen::Rotation2Dd R(yaw);
  const Eigen::Matrix2d M = R.toRotationMatrix();
  const Eigen::Vector2d bc = 0.5 * (lo + hi), bh = 0.5 * (hi - lo);
  // Axes of the box (world x, y) and of the rectangle.
  const Eigen::Vector2d axes[4] = {Eigen::Vector2d::UnitX(), Eigen::Vector2d::UnitY(), M.col(0), M.col(1)};
  for (const auto& ax : axes) {
    const double r_rect = h.x() * std::abs(ax.dot(M.col(0))) + h.y() * std::abs(ax.dot(M.col(1)));
    const double r_box = bh.x() * std::abs(ax.x()) + bh.y() * std::abs(ax.y());
    if (std::abs(ax.dot(c - bc)) >= r_rect + r_box - tol) return false;
  }
  return true;
}

/// An FCL shape for a vkc primitive.
inline std::shared_ptr<fcl::CollisionGeometryd> fclShape(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeType::Cylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(s.radius);
    case ShapeType::Capsule: return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    default: return nullptr;
  }
}

/// Signed-ish distance between two placed primitives (FCL; 0 or negative when they overlap).
inline double fclDistance(const PlacedGeometry& a, const PlacedGeometry& b) {
  fcl::CollisionObjectd oa(fclShape(a.shape), a.pose.linear(), a.pose.translation());
  fcl::CollisionObjectd ob(fclShape(b.shape), b.pose.linear(), b.pose.translation());
  fcl::DistanceRequestd req;
  req.enable_signed_distance = true;
  fcl::DistanceResultd res;
  fcl::distance(&oa, &ob, req, res);
  return res.min_distance;
}

/// The UR5e standard-DH product T_0_6(theta) from UR's published parameters (the oracle for the URDF).
inline Eigen::Isometry3d ur5eDh(const Eigen::Matrix<double, 6, 1>& theta) {
  const double d[6] = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
  const double alpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(theta[i]), st = std::sin(theta[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, a[i] * ct,  //
        st, ct * ca, -ct * sa, a[i] * st,   //
        0, sa, ca, d[i],                    //
        0, 0, 0, 1;
    T = T * Eigen::Isometry3d(A);
  }
  return T;
}

}  // namespace vkc::testing
