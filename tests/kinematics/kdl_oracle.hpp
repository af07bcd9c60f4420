// Test helper: KDL as the oracle for forward kinematics and Jacobians, built from the same URDF text.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

#include "vkc/model/model.hpp"

namespace vkc::testing {

/// The KDL chain from a model's root to one of its links, with the map from KDL joint index to vkc q index.
struct KdlChain {
  KDL::Chain chain;
  std::vector<int> q_index;  ///< KDL joint k -> index in vkc's q

  KdlChain(const KDL::Tree& tree, const vkc::Model& model, int link) {
    if (!tree.getChain(model.link(0).name, model.link(link).name, chain))
      throw std::runtime_error("KDL: no chain to " + model.link(link).name);
    for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
      const KDL::Joint& j = chain.getSegment(s).getJoint();
      if (j.getType() != KDL::Joint::None) q_index.push_back(model.qIndex(j.getName()));
    }
  }
  KDL::JntArray joints(const Eigen::VectorXd& q) const {
    KDL::JntArray a(chain.getNrOfJoints());
    for (std::size_t k = 0; k < q_index.size(); ++k) a(k) = q[q_index[k]];
    return a;
  }
  Eigen::Isometry3d fk(const Eigen::VectorXd& q) const {
    KDL::ChainFkSolverPos_recursive solver(chain);
    KDL::Frame f;
    solver.JntToCart(joints(q), f);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      T.translation()(r) = f.p(r);
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
    }
    return T;
  }
  /// KDL's Jacobian at the tip origin (world axes, [linear; angular]), spread into vkc's q columns.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Eigen::VectorXd& q, int nq,
                                                    const Eigen::Vector3d& ref_shift = Eigen::Vector3d::Zero()) const {
    KDL::ChainJntToJacSolver solver(chain);
    KDL::Jacobian jac(chain.getNrOfJoints());
    solver.JntToJac(joints(q), jac);
    if (!ref_shift.isZero(0.0)) jac.changeRefPoint(KDL::Vector(ref_shift.x(), ref_shift.y(), ref_shift.z()));
    Eigen::Matrix<double, 6, Eigen::Dynamic> J = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nq);
    for (std::size_t k = 0; k < q_index.size(); ++k) J.col(q_index[k]) = jac.data.col(k);
    return J;
  }
};

inline KDL::Tree kdlTree(const std::string& urdf) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(urdf, tree)) throw std::runtime_error("kdl_parser rejected the URDF");
  return tree;
}

}  // namespace vkc::testing
