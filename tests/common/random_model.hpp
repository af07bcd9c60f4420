/// @file
/// @brief Test helper: seeded random kinematic trees, as a vkc::Model and as the same tree in URDF text.
///
/// Used by the model, kinematics and graph tests for property tests (FK against KDL, reroot round trips, ...).
///
/// Usage:
/// @code
///   std::mt19937 rng(42);
///   vkc::testing::RandomTree t = vkc::testing::randomTree(rng, 12, true);
///   // t.model is the tree; t.urdf is the same tree as URDF text; vkc::parseUrdf(t.urdf) gives a model with the
///   // same link/joint/q order and the same numbers (all values are written with 17 significant digits).
/// @endcode
///
/// What is generated (all from `rng`, nothing else):
/// - links `link_0` (the root) ... `link_<n>`; every 4th link is named `arm/link_<k>` (names with '/');
/// - joint k (k = 0 .. n-1) is named `joint_<k>` and creates link k + 1. Its parent is link k (a chain) or,
///   when `branches` is true, a uniformly random earlier link (a tree with branches);
/// - joint types uniformly among fixed, revolute, continuous, prismatic;
/// - random unit axes (sometimes exactly negative coordinate axes), origins with xyz in [-0.5, 0.5] and rpy in
///   [-pi, pi]; revolute limits with lower in [-3, 0) and upper in (0, 3]; prismatic in [-1, 0) and (0, 1];
///   velocity in [0.5, 3]; effort 10; continuous joints have no <limit> in the URDF;
/// - every second link gets a collision box (and a visual box) at a random pose.
/// In the URDF, all `<link>` elements come after all `<joint>` elements (joints listed before their links).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/model/model.hpp"

namespace vkc::testing {

/// @brief One random tree in two forms that describe the same kinematics.
struct RandomTree {
  vkc::Model model;  ///< the tree as a model (joints in creation order, so joint k creates link k + 1)
  std::string urdf;  ///< the same tree as URDF text
};

namespace detail {

/// URDF rotation convention: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Eigen::Matrix3d rpyToMatrix(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

struct RandomPose {
  Eigen::Vector3d xyz, rpy;
  Eigen::Isometry3d iso() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rpyToMatrix(rpy.x(), rpy.y(), rpy.z());
    T.translation() = xyz;
    return T;
  }
};

inline RandomPose randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5), a(-M_PI, M_PI);
  return RandomPose{Eigen::Vector3d(u(rng), u(rng), u(rng)), Eigen::Vector3d(a(rng), a(rng), a(rng))};
}

inline std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << std::setprecision(17) << v.x() << ' ' << v.y() << ' ' << v.z();
  return os.str();
}

inline std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

inline std::string originXml(const RandomPose& p) {
  return "<origin xyz=\"" + vec(p.xyz) + "\" rpy=\"" + vec(p.rpy) + "\"/>";
}

}  // namespace detail

/// @brief A seeded random kinematic tree as a vkc::Model and as URDF text (same tree).
/// @param rng the random generator (advanced by the call); the same seed gives the same tree.
/// @param n_joints number of joints (>= 0); there are n_joints + 1 links.
/// @param branches false: a serial chain; true: each joint's parent link is a random earlier link.
/// @return the model and the URDF.
inline RandomTree randomTree(std::mt19937& rng, int n_joints, bool branches) {
  using vkc::JointSpec;
  using vkc::JointType;
  using vkc::LinkSpec;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<LinkSpec> links(n_joints + 1);
  for (int i = 0; i <= n_joints; ++i)
    links[i].name = (i % 4 == 3 ? "arm/link_" : "link_") + std::to_string(i);

  std::ostringstream links_xml, joints_xml;
  for (int i = 0; i <= n_joints; ++i) {
    links_xml << "  <link name=\"" << links[i].name << "\">\n";
    if (i % 2 == 1) {
      const detail::RandomPose p = detail::randomPose(rng);
      const Eigen::Vector3d size(0.05 + 0.2 * unit(rng), 0.05 + 0.2 * unit(rng), 0.05 + 0.2 * unit(rng));
      vkc::Geometry g;
      g.shape = vkc::Shape::box(size.x(), size.y(), size.z());
      g.origin = p.iso();
      links[i].collision.push_back(g);
      links[i].visual.push_back(g);
      const std::string geom = "      " + detail::originXml(p) + "\n      <geometry><box size=\"" +
                               detail::vec(size) + "\"/></geometry>\n";
      links_xml << "    <visual>\n" << geom << "    </visual>\n";
      links_xml << "    <collision>\n" << geom << "    </collision>\n";
    }
    links_xml << "  </link>\n";
  }

  std::vector<JointSpec> joints(n_joints);
  const JointType types[] = {JointType::Fixed, JointType::Revolute, JointType::Continuous, JointType::Prismatic};
  for (int k = 0; k < n_joints; ++k) {
    JointSpec& js = joints[k];
    js.name = "joint_" + std::to_string(k);
    const int parent = branches ? std::uniform_int_distribution<int>(0, k)(rng) : k;
    js.parent = links[parent].name;
    js.child = links[k + 1].name;
    js.type = types[std::uniform_int_distribution<int>(0, 3)(rng)];
    const detail::RandomPose p = detail::randomPose(rng);
    js.origin = p.iso();
    Eigen::Vector3d axis;
    if (unit(rng) < 0.25) {
      axis = Eigen::Vector3d::Zero();
      axis[std::uniform_int_distribution<int>(0, 2)(rng)] = unit(rng) < 0.5 ? -1.0 : 1.0;
    } else {
      do axis = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      while (axis.norm() < 1e-3);
      axis.normalize();
    }
    js.axis = axis;
    joints_xml << "  <joint name=\"" << js.name << "\" type=\"" << vkc::toString(js.type) << "\">\n"
               << "    <parent link=\"" << js.parent << "\"/>\n    <child link=\"" << js.child << "\"/>\n"
               << "    " << detail::originXml(p) << "\n";
    if (js.type != JointType::Fixed) joints_xml << "    <axis xyz=\"" << detail::vec(axis) << "\"/>\n";
    if (js.type == JointType::Revolute || js.type == JointType::Prismatic) {
      const double range = js.type == JointType::Revolute ? 3.0 : 1.0;
      js.limits.lower = -range * (0.05 + 0.95 * unit(rng));
      js.limits.upper = range * (0.05 + 0.95 * unit(rng));
      js.limits.velocity = 0.5 + 2.5 * unit(rng);
      js.limits.effort = 10.0;
      joints_xml << "    <limit lower=\"" << detail::num(js.limits.lower) << "\" upper=\""
                 << detail::num(js.limits.upper) << "\" velocity=\"" << detail::num(js.limits.velocity)
                 << "\" effort=\"10\"/>\n";
    }
    joints_xml << "  </joint>\n";
  }
  RandomTree t;
  t.urdf = "<?xml version=\"1.0\"?>\n<robot name=\"random_tree\">\n" + joints_xml.str() + links_xml.str() +
           "</robot>\n";
  t.model = vkc::Model("random_tree", std::move(links), std::move(joints));
  return t;
}

}  // namespace vkc::testing
