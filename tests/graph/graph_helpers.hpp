// Helpers shared by the graph tests: random posts, random configurations, FK by link name, pose comparison,
// a small UR5e-like arm and a door, all built from specs (no URDF).
#pragma once

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "../common/random_model.hpp"
#include "vkc/core/se3.hpp"
#include "vkc/graph/graph.hpp"
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/jacobian.hpp"

namespace graph_test {

using vkc::JointSpec;
using vkc::JointType;
using vkc::LinkSpec;
using vkc::Model;

inline Eigen::Isometry3d randomPose(std::mt19937& rng, double trans = 0.5) {
  std::uniform_real_distribution<double> u(-trans, trans);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond quat(g(rng), g(rng), g(rng), g(rng));
  quat.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quat.toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

/// The random tree of tests/common with random posts B on about half of the joints (URDF has none).
inline Model randomModel(std::mt19937& rng, int n_joints, bool branches, const std::string& name = "random_tree") {
  Model m = vkc::testing::randomTree(rng, n_joints, branches).model;
  std::vector<JointSpec> joints = m.joints();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& j : joints)
    if (u(rng) < 0.5) j.post = randomPose(rng);
  return Model(name, m.links(), joints);
}

/// A random configuration inside the limits (continuous joints in [-pi, pi]).
inline Eigen::VectorXd randomQ(const Model& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.nq());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < m.nq(); ++i) {
    double lo = m.lowerLimits()[i], hi = m.upperLimits()[i];
    if (!std::isfinite(lo)) lo = -M_PI;
    if (!std::isfinite(hi)) hi = M_PI;
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

/// World pose of every link, by name.
inline std::map<std::string, Eigen::Isometry3d> fkByName(const Model& m, const Eigen::VectorXd& q) {
  vkc::Data d(m);
  vkc::forwardKinematics(m, d, q);
  std::map<std::string, Eigen::Isometry3d> out;
  for (int i = 0; i < m.nlinks(); ++i) out[m.link(i).name] = d.link_poses[i];
  return out;
}

inline double poseDiff(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

/// Central finite-difference geometric Jacobian [linear; angular] of a link origin.
inline Eigen::MatrixXd fdJacobian(const Model& m, const Eigen::VectorXd& q, int link, double h = 1e-6) {
  Eigen::MatrixXd J(6, m.nq());
  vkc::Data d(m);
  for (int i = 0; i < m.nq(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    vkc::forwardKinematics(m, d, qp);
    const Eigen::Isometry3d Tp = d.link_poses[link];
    vkc::forwardKinematics(m, d, qm);
    const Eigen::Isometry3d Tm = d.link_poses[link];
    J.block<3, 1>(0, i) = (Tp.translation() - Tm.translation()) / (2 * h);
    J.block<3, 1>(3, i) = vkc::logSO3((Tp.linear() * Tm.linear().transpose()).eval()) / (2 * h);
  }
  return J;
}

inline JointSpec joint(const std::string& name, JointType type, const std::string& parent, const std::string& child,
                       const Eigen::Isometry3d& origin, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(),
                       double lo = -M_PI, double hi = M_PI) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.origin = origin;
  j.axis = axis;
  j.limits.lower = lo;
  j.limits.upper = hi;
  j.limits.velocity = 1.0;
  return j;
}

inline Eigen::Isometry3d xyzRpy(double x, double y, double z, double r, double p, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// A UR5e-like arm (Universal Robots DH values) on a small base link: links base_link .. tool0, 6 revolute joints.
inline Model ur5eArm() {
  const double h = M_PI / 2;
  std::vector<LinkSpec> links;
  for (const char* n : {"base_link", "arm_base", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
                        "wrist_2_link", "wrist_3_link", "tool0"})
    links.push_back(LinkSpec{n, {}, {}});
  std::vector<JointSpec> j;
  j.push_back(joint("arm_mount", JointType::Fixed, "base_link", "arm_base", xyzRpy(0.2, 0, 0.4, 0, 0, 0)));
  j.push_back(joint("shoulder_pan_joint", JointType::Revolute, "arm_base", "shoulder_link", xyzRpy(0, 0, 0.1625, 0, 0, 0),
                    Eigen::Vector3d::UnitZ(), -2 * M_PI, 2 * M_PI));
  j.push_back(joint("shoulder_lift_joint", JointType::Revolute, "shoulder_link", "upper_arm_link",
                    xyzRpy(0, 0, 0, h, 0, 0), Eigen::Vector3d::UnitZ(), -2 * M_PI, 2 * M_PI));
  j.push_back(joint("elbow_joint", JointType::Revolute, "upper_arm_link", "forearm_link", xyzRpy(-0.425, 0, 0, 0, 0, 0)));
  j.push_back(joint("wrist_1_joint", JointType::Revolute, "forearm_link", "wrist_1_link",
                    xyzRpy(-0.3922, 0, 0.1333, 0, 0, 0), Eigen::Vector3d::UnitZ(), -2 * M_PI, 2 * M_PI));
  j.push_back(joint("wrist_2_joint", JointType::Revolute, "wrist_1_link", "wrist_2_link", xyzRpy(0, -0.0997, 0, h, 0, 0),
                    Eigen::Vector3d::UnitZ(), -2 * M_PI, 2 * M_PI));
  j.push_back(joint("wrist_3_joint", JointType::Revolute, "wrist_2_link", "wrist_3_link", xyzRpy(0, 0.0996, 0, -h, 0, 0),
                    Eigen::Vector3d::UnitZ(), -2 * M_PI, 2 * M_PI));
  j.push_back(joint("tool0_joint", JointType::Fixed, "wrist_3_link", "tool0", xyzRpy(0, 0, 0, 0, 0, 0)));
  return Model("ur5e_on_base", links, j);
}

/// A door: frame (root) -> door_hinge (revolute z, 0..pi/2) -> door -> handle_joint (fixed) -> handle.
inline Model doorModel() {
  std::vector<LinkSpec> links{{"frame", {}, {}}, {"door", {}, {}}, {"handle", {}, {}}};
  std::vector<JointSpec> j;
  j.push_back(joint("door_hinge", JointType::Revolute, "frame", "door", xyzRpy(0, 0, 1.0, 0, 0, 0),
                    Eigen::Vector3d::UnitZ(), 0.0, M_PI / 2));
  j.push_back(joint("handle_joint", JointType::Fixed, "door", "handle", xyzRpy(0.8, -0.05, 0.0, 0, 0, -M_PI / 2)));
  return Model("door", links, j);
}

/// Damped Gauss-Newton on the chain joints except `held`, driving every closed-chain error of `chain` to zero.
/// Returns the final max-norm residual.
inline double solveClosedChain(const Model& m, const vkc::Chain& chain, Eigen::VectorXd& q_chain, int held,
                               int iterations = 100) {
  vkc::Data d(m);
  double res = 0.0;
  const int nc = static_cast<int>(chain.closed_chains.size());
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXd qm = chain.toModelQ(q_chain);
    vkc::forwardKinematics(m, d, qm);
    Eigen::VectorXd e(6 * nc);
    Eigen::MatrixXd J(6 * nc, chain.nq());
    for (int c = 0; c < nc; ++c) {
      const auto& cl = chain.closed_chains[c];
      e.segment<6>(6 * c) = vkc::closedChainError(cl, d);
      const Eigen::Matrix<double, 6, Eigen::Dynamic> Jl = vkc::linkJacobian(m, d, cl.link_index);
      J.block(6 * c, 0, 6, chain.nq()) =
          vkc::poseErrorJacobian(vkc::Transform3<double>(cl.T_world_link), d.link_poses[cl.link_index]) *
          chain.gatherColumns(Jl);
    }
    res = e.cwiseAbs().maxCoeff();
    if (res < 1e-13) break;
    J.col(held).setZero();
    const Eigen::MatrixXd JJt = J * J.transpose() + 1e-12 * Eigen::MatrixXd::Identity(6 * nc, 6 * nc);
    q_chain -= J.transpose() * JJt.ldlt().solve(e);
  }
  return res;
}

}  // namespace graph_test
