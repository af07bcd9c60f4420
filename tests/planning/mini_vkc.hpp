/// @file
/// @brief Test helper: a small programmatic "VKC": virtual base (x, y, yaw), a 3-joint arm and a door-like object
/// attached at the tip (inverted hinge ending at the door frame). All joints are active.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "vkc/model/model.hpp"
#include "vkc/planning/problem.hpp"

namespace vkc::testing {

inline JointSpec miniJoint(const std::string& name, JointType type, const std::string& parent,
                           const std::string& child, const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis,
                           double lo, double hi) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.origin = Eigen::Isometry3d::Identity();
  j.origin.translation() = xyz;
  j.axis = axis;
  j.limits.lower = lo;
  j.limits.upper = hi;
  j.limits.velocity = 1.0;
  return j;
}

/// world -> x -> y -> yaw -> base -> shoulder(z) -> elbow(y) -> wrist(x) -> tip -> hinge(z, reversed-like) -> frame
inline Model miniVkc() {
  std::vector<LinkSpec> links;
  for (const char* n : {"world", "vx", "vy", "base", "upper", "fore", "hand", "tip", "door", "frame"})
    links.push_back(LinkSpec{n, {}, {}});
  links[3].collision.push_back(Geometry{Shape::sphere(0.3), Eigen::Isometry3d::Identity(), "base"});
  Geometry g{Shape::sphere(0.05), Eigen::Isometry3d::Identity(), "hand"};
  links[6].collision.push_back(g);
  using E = Eigen::Vector3d;
  std::vector<JointSpec> joints{
      miniJoint("base_x", JointType::Prismatic, "world", "vx", E::Zero(), E::UnitX(), -10, 10),
      miniJoint("base_y", JointType::Prismatic, "vx", "vy", E::Zero(), E::UnitY(), -10, 10),
      miniJoint("base_yaw", JointType::Revolute, "vy", "base", E(0, 0, 0.1), E::UnitZ(), -3.14, 3.14),
      miniJoint("shoulder", JointType::Revolute, "base", "upper", E(0.1, 0, 0.3), E::UnitZ(), -3, 3),
      miniJoint("elbow", JointType::Revolute, "upper", "fore", E(0.4, 0, 0.1), E(0, 1, 0.2), -2.5, 2.5),
      miniJoint("wrist", JointType::Revolute, "fore", "hand", E(0.35, 0.05, 0), E::UnitX(), -3, 3),
      miniJoint("grasp", JointType::Fixed, "hand", "tip", E(0.1, 0, 0), E::UnitX(), 0, 0),
      miniJoint("handle", JointType::Revolute, "tip", "door", E(0, 0.1, 0), E::UnitX(), -1.5, 1.5),
      miniJoint("hinge", JointType::Revolute, "door", "frame", E(0, -0.6, 0), -E::UnitZ(), -1.6, 1.6)};
  return Model("mini_vkc", links, joints);
}

/// A random configuration inside the limits (base x, y in [-1, 1]).
inline Eigen::VectorXd randomConfiguration(const Model& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) {
    const double lo = std::max(m.lowerLimits()[i], -1.0), hi = std::min(m.upperLimits()[i], 1.0);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// The mini VKC with a joint goal (the shoulder to 1 rad, tolerance 0.05) from the elbow at 0.5 rad, no closed chain
/// (fast: Stationary init unless a test asks for another).
inline PlanningProblem miniJointGoalProblem() {
  PlanningProblem p;
  p.model = miniVkc();
  p.start = Eigen::VectorXd::Zero(p.model.nq());
  p.start[p.model.qIndex("elbow")] = 0.5;
  p.joint_goals.push_back({"shoulder", 1.0, 0.05});
  return p;
}

}  // namespace vkc::testing
